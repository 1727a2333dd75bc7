#include "rig/muscle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fapmuscle {

double muscle_radial(double d, double rs, double rf) {
  double h;
  if (d <= 0.0)
    h = 1.0;
  else if (d <= rs)
    h = 1.0 - d / rs;
  else if (d <= rf)
    h = (d - rs) / (rf - rs);
  else
    return 0.0;
  return std::cos(0.5 * M_PI * h);
}

double muscle_angular(double theta, double phi) {
  const double half = 0.5 * phi;
  if (theta >= half) return 0.0;
  return std::cos(0.5 * M_PI * theta / half);
}

double muscle_influence(const Muscle& m, const Vec3& p, Vec3* pull) {
  const Vec3 q = p - m.v1;
  const double d = q.norm();
  if (d >= m.rf || d <= 0.0) return 0.0;
  const Vec3 axis = (m.v2 - m.v1).normalized();
  const double c = std::clamp(q.dot(axis) / d, -1.0, 1.0);
  const double influence = muscle_radial(d, m.rs, m.rf) * muscle_angular(std::acos(c), m.phi);
  if (pull) *pull = -q / d;
  return influence;
}

Vec3 muscle_displacement(const Muscle& m, const Vec3& p, double value) {
  Vec3 pull;
  const double s = muscle_influence(m, p, &pull);
  if (s == 0.0) return Vec3::Zero();
  return (value * m.k * s) * pull;
}

void check_muscle(const Muscle& m) {
  const std::string who = "muscle of FAP " + std::to_string(m.fap) + ": ";
  if (!(m.phi > 0.0 && m.phi < 2.0 * M_PI))
    throw std::invalid_argument(who + "zone angle phi must be in (0, 2 pi), got " +
                                std::to_string(m.phi));
  if (!(m.rs > 0.0 && m.rf > m.rs && std::isfinite(m.rf)))
    throw std::invalid_argument(who + "falloff needs 0 < rs < rf, got rs=" + std::to_string(m.rs) +
                                " rf=" + std::to_string(m.rf));
  if (!((m.v2 - m.v1).norm() > 0.0) || !m.v1.allFinite() || !m.v2.allFinite())
    throw std::invalid_argument(who + "v1 and v2 must be distinct finite points");
  if (!std::isfinite(m.k) || !std::isfinite(m.gain))
    throw std::invalid_argument(who + "k and gain must be finite");
}

}  // namespace fapmuscle
