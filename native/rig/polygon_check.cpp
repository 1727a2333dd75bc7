#include "rig/polygon_check.h"

#include <stdexcept>

namespace fapmuscle {

void check_polygons(const std::vector<std::vector<int>>& polys, int n, const std::string& who,
                    bool repeats) {
  for (size_t p = 0; p < polys.size(); ++p) {
    const std::vector<int>& poly = polys[p];
    const std::string name = who + "polygon " + std::to_string(p);
    if (poly.size() < 3)
      throw std::invalid_argument(name + " has " + std::to_string(poly.size()) +
                                  " corners, expected 3 or more");
    for (size_t c = 0; c < poly.size(); ++c) {
      if (poly[c] < 0 || poly[c] >= n)
        throw std::invalid_argument(name + " uses vertex " + std::to_string(poly[c]) +
                                    ", expected 0.." + std::to_string(n - 1));
      for (size_t d = 0; d < c && !repeats; ++d)
        if (poly[d] == poly[c])
          throw std::invalid_argument(name + " uses vertex " + std::to_string(poly[c]) + " twice");
    }
  }
}

}  // namespace fapmuscle
