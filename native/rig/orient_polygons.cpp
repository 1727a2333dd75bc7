#include "rig/orient_polygons.h"

#include <algorithm>
#include <cstdint>

namespace fapmuscle {

namespace {

struct Side {
  uint64_t key;  // (min vertex, max vertex)
  int poly;
  bool forward;  // runs min -> max in this polygon
};

}  // namespace

OrientResult orient_polygons(std::vector<std::vector<int>>& polys) {
  OrientResult out;
  const int np = static_cast<int>(polys.size());
  std::vector<Side> sides;
  for (int p = 0; p < np; ++p)
    for (size_t i = 0; i < polys[p].size(); ++i) {
      const int a = polys[p][i], b = polys[p][(i + 1) % polys[p].size()];
      const uint64_t lo = static_cast<uint32_t>(std::min(a, b)),
                     hi = static_cast<uint32_t>(std::max(a, b));
      sides.push_back({lo << 32 | hi, p, a < b});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.key != y.key ? x.key < y.key : x.poly < y.poly;
  });
  // Neighbours across manifold edges, with whether the two run the edge the same way.
  std::vector<std::vector<std::pair<int, bool>>> nb(np);
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    if (j - i == 2 && sides[i].poly != sides[i + 1].poly) {  // (a repeated vertex: reported later)
      const bool same = sides[i].forward == sides[i + 1].forward;
      nb[sides[i].poly].push_back({sides[i + 1].poly, same});
      nb[sides[i + 1].poly].push_back({sides[i].poly, same});
    }
    i = j;
  }
  // Breadth first over each piece: flip[p] says whether p must be reversed.
  std::vector<int> flip(np, -1), piece;
  for (int seed = 0; seed < np; ++seed) {
    if (flip[seed] >= 0) continue;
    piece.assign(1, seed);
    flip[seed] = 0;
    for (size_t h = 0; h < piece.size(); ++h) {
      const int p = piece[h];
      for (const auto& [q, same] : nb[p]) {
        const int want = flip[p] ^ (same ? 1 : 0);
        if (flip[q] < 0) {
          flip[q] = want;
          piece.push_back(q);
        } else if (flip[q] != want && out.problem.empty()) {
          out.problem = "polygons " + std::to_string(p) + " and " + std::to_string(q) +
                        " cannot be given one orientation (the surface is not orientable)";
        }
      }
    }
    // Keep the winding most of the piece already has (a consistent mesh is left as it is).
    int flips = 0;
    for (int p : piece) flips += flip[p];
    const int all = 2 * flips > static_cast<int>(piece.size()) ? 1 : 0;
    for (int p : piece)
      if (flip[p] ^ all) {
        std::reverse(polys[p].begin(), polys[p].end());
        ++out.flipped;
      }
  }
  return out;
}

}  // namespace fapmuscle
