#include "rig/face_landmarks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fapmuscle {

namespace {
bool valid_fdp(const std::string& id) {
  const size_t dot = id.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 >= id.size()) return false;
  for (size_t i = 0; i < id.size(); ++i)
    if (i != dot && !std::isdigit(static_cast<unsigned char>(id[i]))) return false;
  const int group = std::stoi(id.substr(0, dot));
  return group >= 2 && group <= 11;
}
}  // namespace

FaceLandmarks::FaceLandmarks(std::map<std::string, FeaturePoint> points)
    : points_(std::move(points)) {
  for (const auto& [id, p] : points_) {
    if (!valid_fdp(id))
      throw std::invalid_argument("feature point '" + id + "': not an FDP id like \"2.1\"");
    if (!p.co.allFinite())
      throw std::invalid_argument("feature point " + id + ": coordinates are not finite");
  }
  compute_fapu();

  // Midline: the points on the symmetry plane, else halfway between symmetric pairs.
  double sum = 0;
  int n = 0;
  for (const char* id : {"2.1", "2.2", "2.3", "2.10", "8.1", "8.2", "9.15", "9.3"})
    if (has(id)) sum += at(id).co.x(), ++n;
  if (n == 0)
    for (auto pair : {std::pair{"3.5", "3.6"}, std::pair{"8.3", "8.4"}, std::pair{"2.4", "2.5"}})
      if (has(pair.first) && has(pair.second))
        sum += 0.5 * (at(pair.first).co.x() + at(pair.second).co.x()), ++n;
  midline_x_ = n ? sum / n : 0.0;

  face_scale_ = 1024.0 * std::max({fapu_.MW, fapu_.ES, fapu_.ENS, fapu_.MNS});
  if (!(face_scale_ > 0)) face_scale_ = 1.0;

  // Mouth line through the middle of each upper/lower lip pair, inner lips first.
  const char* inner[][2] = {
      {"2.5", "2.5"}, {"2.7", "2.9"}, {"2.2", "2.3"}, {"2.6", "2.8"}, {"2.4", "2.4"}};
  const char* outer[][2] = {
      {"8.4", "8.4"}, {"8.6", "8.8"}, {"8.1", "8.2"}, {"8.5", "8.7"}, {"8.3", "8.3"}};
  for (auto* table : {inner, outer}) {
    if (!mouth_.empty()) break;
    for (int i = 0; i < 5; ++i)
      if (has(table[i][0]) && has(table[i][1])) {
        const Vec3 m = 0.5 * (at(table[i][0]).co + at(table[i][1]).co);
        mouth_.emplace_back(m.x(), m.z());
      }
    if (mouth_.size() < 2) mouth_.clear();
  }
  std::sort(mouth_.begin(), mouth_.end());
  if (!mouth_.empty()) mouth_half_width_ = 0.5 * (mouth_.back().first - mouth_.front().first);
}

const FeaturePoint& FaceLandmarks::at(const std::string& fdp) const {
  auto it = points_.find(fdp);
  if (it == points_.end()) throw std::out_of_range("feature point " + fdp + " is not given");
  return it->second;
}

double FaceLandmarks::mouth_z(double x) const {
  if (mouth_.empty()) return -std::numeric_limits<double>::infinity();
  if (x <= mouth_.front().first) return mouth_.front().second;
  if (x >= mouth_.back().first) return mouth_.back().second;
  for (size_t i = 1; i < mouth_.size(); ++i)
    if (x <= mouth_[i].first) {
      const auto [x0, z0] = mouth_[i - 1];
      const auto [x1, z1] = mouth_[i];
      const double t = x1 > x0 ? (x - x0) / (x1 - x0) : 0.0;
      return z0 + t * (z1 - z0);
    }
  return mouth_.back().second;
}

double FaceLandmarks::corner_blur(double x) const {
  const double inset = 0.15 * 1024.0 * unit(Fapu::MW);
  return std::max(0.0, std::abs(x - midline_x_) - (mouth_half_width_ - inset));
}

int FaceLandmarks::lip_side(const std::string& fdp) {
  static const char* upper[] = {"2.2", "2.6", "2.7", "8.1", "8.5", "8.6"};
  static const char* lower[] = {"2.3", "2.8", "2.9", "8.2", "8.7", "8.8"};
  for (const char* u : upper)
    if (fdp == u) return 1;
  for (const char* l : lower)
    if (fdp == l) return -1;
  return 0;
}

namespace {
int unit_slot(Fapu u) { return static_cast<int>(u); }
}  // namespace

double FaceLandmarks::unit(Fapu u) const {
  switch (u) {
    case Fapu::MNS:
      return fapu_.MNS;
    case Fapu::MW:
      return fapu_.MW;
    case Fapu::ES:
      return fapu_.ES;
    case Fapu::ENS:
      return fapu_.ENS;
    case Fapu::IRISD:
      return fapu_.IRISD;
    case Fapu::AU:
      return fapu_.AU;
    case Fapu::None:
      break;
  }
  return 0.0;
}

const std::string& FaceLandmarks::unit_problem(Fapu u) const { return problem_[unit_slot(u)]; }

// The definitions of fap/fapu.h, unit by unit, so that a missing point disables only the FAPs
// measured in that unit instead of the whole rig.
void FaceLandmarks::compute_fapu() {
  auto need = [&](Fapu u, std::initializer_list<const char*> ids) {
    for (const char* id : ids)
      if (!has(id)) {
        problem_[unit_slot(u)] = std::string(fapu_name(u)) + " needs feature point " + id;
        return false;
      }
    return true;
  };
  auto set = [&](Fapu u, double dist, double* out) {
    if (!(dist > 0)) {
      problem_[unit_slot(u)] = std::string(fapu_name(u)) + " measures 0 on this face";
      return;
    }
    *out = dist / kFapuDivisor;
  };
  auto z = [&](const char* id) { return at(id).co.z(); };
  auto x = [&](const char* id) { return at(id).co.x(); };
  {
    double sum = 0;
    int n = 0;
    if (has("3.1") && has("3.3")) sum += std::abs(z("3.1") - z("3.3")), ++n;
    if (has("3.2") && has("3.4")) sum += std::abs(z("3.2") - z("3.4")), ++n;
    if (n)
      set(Fapu::IRISD, sum / n, &fapu_.IRISD);
    else
      problem_[unit_slot(Fapu::IRISD)] = "IRISD needs feature points 3.1 and 3.3 (or 3.2, 3.4)";
  }
  if (need(Fapu::ES, {"3.5", "3.6"})) set(Fapu::ES, std::abs(x("3.5") - x("3.6")), &fapu_.ES);
  if (need(Fapu::ENS, {"3.5", "3.6", "9.15"}))
    set(Fapu::ENS, std::abs(0.5 * (z("3.5") + z("3.6")) - z("9.15")), &fapu_.ENS);
  if (need(Fapu::MNS, {"9.15", "2.2"})) set(Fapu::MNS, std::abs(z("9.15") - z("2.2")), &fapu_.MNS);
  if (need(Fapu::MW, {"8.3", "8.4"})) set(Fapu::MW, std::abs(x("8.3") - x("8.4")), &fapu_.MW);
  fapu_.AU = kAngleUnit;
}

}  // namespace fapmuscle
