#include "rig/skin_ordering.h"

#include <algorithm>

namespace fapmuscle::skin {
namespace {

constexpr int kLeafSize = 16;  // below this, natural order (fill inside a leaf is small)

struct Dissector {
  const std::vector<int>& offset;
  const std::vector<int>& adjacent;
  const MatX3& positions;
  std::vector<int> side;  // per node: 0 / 1 half of the current split, 2 separator, -1 outside
  std::vector<int> order;

  // Splits nodes at the median along axis: a (lower half), b (upper half minus the separator),
  // sep (the upper-half nodes adjacent to the lower half).
  void split(std::vector<int> nodes, int axis, std::vector<int>& a, std::vector<int>& b,
             std::vector<int>& sep) {
    const size_t mid = nodes.size() / 2;
    std::nth_element(nodes.begin(), nodes.begin() + mid, nodes.end(), [&](int p, int q) {
      return positions(p, axis) != positions(q, axis) ? positions(p, axis) < positions(q, axis)
                                                      : p < q;
    });
    for (size_t i = 0; i < nodes.size(); ++i) side[nodes[i]] = i < mid ? 0 : 1;
    a.assign(nodes.begin(), nodes.begin() + mid);
    for (size_t i = mid; i < nodes.size(); ++i) {
      const int v = nodes[i];
      bool touches = false;
      for (int k = offset[v]; k < offset[v + 1] && !touches; ++k) touches = side[adjacent[k]] == 0;
      (touches ? sep : b).push_back(v);
    }
    for (int v : nodes) side[v] = -1;
  }

  // Orders nodes (modified in place) into order[begin, begin + nodes.size()).
  void dissect(std::vector<int>& nodes, size_t begin) {
    if (nodes.size() <= static_cast<size_t>(kLeafSize)) {
      std::sort(nodes.begin(), nodes.end());
      std::copy(nodes.begin(), nodes.end(), order.begin() + begin);
      return;
    }
    Eigen::RowVector3d lo = positions.row(nodes[0]), hi = lo;
    for (int v : nodes) lo = lo.cwiseMin(positions.row(v)), hi = hi.cwiseMax(positions.row(v));
    // Try the two longest axes; keep the split with the smaller separator. (The system couples
    // vertices two apart along threads, so the separator is thinner across some directions.)
    int axes[3] = {0, 1, 2};
    const Eigen::RowVector3d extent = hi - lo;
    std::sort(axes, axes + 3, [&](int p, int q) { return extent[p] > extent[q]; });
    std::vector<int> a, b, sep;
    for (int t = 0; t < 2; ++t) {
      std::vector<int> ta, tb, tsep;
      split(nodes, axes[t], ta, tb, tsep);
      if (t == 0 || (!ta.empty() && !tb.empty() && tsep.size() < sep.size()) || a.empty() ||
          b.empty()) {
        a.swap(ta), b.swap(tb), sep.swap(tsep);
      }
      if (extent[axes[1]] < 0.5 * extent[axes[0]]) break;  // elongated: cut across the long axis
    }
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
