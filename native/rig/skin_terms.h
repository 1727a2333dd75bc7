// The skin energy terms (paper eq. 4-6, as read in docs/model.md "Skin"), one inline function each.
//
// Every elastic term has the projective-dynamics form  w/2 (|A p| - r)^2 : A p is a difference
// vector of 2 or 3 vertices, r its rest magnitude and w = k / L^2 with L the rest length that makes
// the term dimensionless. Its nearest zero-energy point is A p rescaled to length r (the local
// step).
//   stretch (eq. 4), A p = p1 - p2, r = L = rest_scale * |p1* - p2*|:
//       k_s/2 (|p1 - p2| / L - 1)^2
//   diagonal (eq. 5, see below), the same form on each quad diagonal with k_d.
//   bend (eq. 6, see below), A p = p1 - 2 p2 + p3, r = rest_scale * |p1* - 2 p2* + p3*|,
//       L = mean rest segment length: k_b/2 ((|p1 - 2 p2 + p3| - r) / L)^2
// Eq. 5 as printed multiplies the two diagonals' stretch terms; a product of squares is flat to
// fourth order at rest (zero gradient and zero Hessian) so it resists nothing near rest and makes a
// degenerate system. We sum the two diagonal stretch terms instead (each diagonal is a spring).
// Eq. 6 as printed compares the two segments' stretch ratios, which a bend at equal lengths leaves
// at zero; the second difference grows with the bend angle, so it does resist bending.
#pragma once

#include <Eigen/Core>

namespace fapmuscle::skin {

using Vec3 = Eigen::Vector3d;

/// w/2 (|a - b| - r)^2; adds its gradient to ga, gb when given.
inline double spring_energy(const Vec3& a, const Vec3& b, double w, double r, Vec3* ga = nullptr,
                            Vec3* gb = nullptr) {
  const Vec3 d = a - b;
  const double len = d.norm();
  const double e = len - r;
  if (ga || gb) {
    // At len == 0 the gradient is undefined unless r == 0 (then it is w d = 0).
    const Vec3 g = len > 0.0 ? Vec3(w * e / len * d) : Vec3::Zero();
    if (ga) *ga += g;
    if (gb) *gb -= g;
  }
  return 0.5 * w * e * e;
}

/// w/2 (|a - 2b + c| - r)^2; adds its gradient to ga, gb, gc when given.
inline double bend_energy(const Vec3& a, const Vec3& b, const Vec3& c, double w, double r,
                          Vec3* ga = nullptr, Vec3* gb = nullptr, Vec3* gc = nullptr) {
  const Vec3 d = a - 2.0 * b + c;
  const double len = d.norm();
  const double e = len - r;
  if (ga || gb || gc) {
    const Vec3 g = len > 0.0 ? Vec3(w * e / len * d) : Vec3::Zero();
    if (ga) *ga += g;
    if (gb) *gb -= 2.0 * g;
    if (gc) *gc += g;
  }
  return 0.5 * w * e * e;
}

/// m/2 |x - t|^2; adds its gradient to gx when given.
inline double data_energy(const Vec3& x, const Vec3& t, double m, Vec3* gx = nullptr) {
  const Vec3 d = x - t;
  if (gx) *gx += m * d;
  return 0.5 * m * d.squaredNorm();
}

/// The local step: the zero-energy point nearest to difference vector d with rest magnitude r.
/// fallback: direction to use when d vanishes (the rest direction).
inline Vec3 project_to_length(const Vec3& d, double r, const Vec3& fallback) {
  const double len = d.norm();
  if (len > 1e-300) return (r / len) * d;
  return r * fallback;
}

}  // namespace fapmuscle::skin
