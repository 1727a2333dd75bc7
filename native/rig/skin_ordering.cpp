#include "rig/skin_ordering.h"

#include <algorithm>

namespace fapmuscle::skin {
namespace {

constexpr int kLeafSize = 64;  // below this, natural order (fill inside a leaf is small)

struct Dissector {
  const std::vector<int>& offset;
  const std::vector<int>& adjacent;
  const MatX3& positions;
  std::vector<int> side;  // per node: 0 / 1 half of the current split, 2 separator, -1 outside
  std::vector<int> order;

  // Orders nodes (modified in place) into order[begin, begin + nodes.size()).
  void dissect(std::vector<int>& nodes, size_t begin) {
    if (nodes.size() <= static_cast<size_t>(kLeafSize)) {
      std::sort(nodes.begin(), nodes.end());
      std::copy(nodes.begin(), nodes.end(), order.begin() + begin);
      return;
    }
    Eigen::RowVector3d lo = positions.row(nodes[0]), hi = lo;
    for (int v : nodes) lo = lo.cwiseMin(positions.row(v)), hi = hi.cwiseMax(positions.row(v));
    int axis;
    (hi - lo).maxCoeff(&axis);
    const size_t mid = nodes.size() / 2;
    std::nth_element(nodes.begin(), nodes.begin() + mid, nodes.end(), [&](int a, int b) {
      return positions(a, axis) != positions(b, axis) ? positions(a, axis) < positions(b, axis)
                                                      : a < b;
    });
    for (size_t i = 0; i < nodes.size(); ++i) side[nodes[i]] = i < mid ? 0 : 1;
    std::vector<int> a, b, sep;
    a.reserve(mid), b.reserve(nodes.size() - mid);
    for (size_t i = 0; i < nodes.size(); ++i) {
      const int v = nodes[i];
      if (i < mid) {
        a.push_back(v);
        continue;
      }
      bool touches = false;
      for (int k = offset[v]; k < offset[v + 1] && !touches; ++k) touches = side[adjacent[k]] == 0;
      (touches ? sep : b).push_back(v);
    }
    for (int v : nodes) side[v] = -1;
    if (a.empty() || b.empty()) {  // no useful split (e.g. all nodes at one point)
      std::sort(nodes.begin(), nodes.end());
      std::copy(nodes.begin(), nodes.end(), order.begin() + begin);
      return;
    }
    std::vector<int>().swap(nodes);  // free before recursing
    const size_t na = a.size(), nb = b.size();
    std::copy(sep.begin(), sep.end(), order.begin() + begin + na + nb);
    dissect(a, begin);
    dissect(b, begin + na);
  }
};

}  // namespace

std::vector<int> nested_dissection_order(const std::vector<int>& offset,
                                         const std::vector<int>& adjacent, const MatX3& positions) {
  const int n = static_cast<int>(positions.rows());
  Dissector d{offset, adjacent, positions, std::vector<int>(n, -1), std::vector<int>(n)};
  std::vector<int> all(n);
  for (int v = 0; v < n; ++v) all[v] = v;
  d.dissect(all, 0);
  return d.order;
}

}  // namespace fapmuscle::skin
