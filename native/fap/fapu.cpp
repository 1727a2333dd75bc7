#include "fap/fapu.h"

#include <cmath>
#include <stdexcept>

namespace fapmuscle {
namespace {

using Points = std::map<std::string, std::array<double, 3>>;

const std::array<double, 3>& need(const Points& p, const char* id, const char* unit) {
  auto it = p.find(id);
  if (it == p.end())
    throw std::invalid_argument(std::string("FAPU ") + unit + " needs feature point " + id);
  for (double c : it->second)
    if (!std::isfinite(c))
      throw std::invalid_argument(std::string("feature point ") + id + " is not finite");
  return it->second;
}

double unit(double distance, const char* name) {
  if (!(distance > 0))
    throw std::invalid_argument(std::string("FAPU ") + name +
                                ": the feature points coincide (distance 0)");
  return distance / kFapuDivisor;
}

}  // namespace

FapuValues fapu_from_points(const Points& p) {
  constexpr int X = 0, Z = 2;
  FapuValues f;
  // IRISD: either eye's eyelid pair is enough; both are averaged.
  double sum = 0;
  int eyes = 0;
  for (auto [top, bottom] : {std::pair{"3.1", "3.3"}, std::pair{"3.2", "3.4"}}) {
    if (p.count(top) && p.count(bottom)) {
      sum += std::fabs(need(p, top, "IRISD")[Z] - need(p, bottom, "IRISD")[Z]);
      ++eyes;
    }
  }
  if (eyes == 0) need(p, p.count("3.1") ? "3.3" : "3.1", "IRISD");  // throws, naming a point
  f.IRISD = unit(sum / eyes, "IRISD");
  const auto& l = need(p, "3.5", "ES");
  const auto& r = need(p, "3.6", "ES");
  f.ES = unit(std::fabs(l[X] - r[X]), "ES");
  const auto& nose = need(p, "9.15", "ENS");
  f.ENS = unit(std::fabs(0.5 * (l[Z] + r[Z]) - nose[Z]), "ENS");
  f.MNS = unit(std::fabs(nose[Z] - need(p, "2.2", "MNS")[Z]), "MNS");
  f.MW = unit(std::fabs(need(p, "8.3", "MW")[X] - need(p, "8.4", "MW")[X]), "MW");
  f.AU = kAngleUnit;
  return f;
}

}  // namespace fapmuscle
