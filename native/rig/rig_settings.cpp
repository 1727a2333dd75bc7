#include "rig/rig_settings.h"

#include <cmath>
#include <stdexcept>

namespace fapmuscle {

int RigSettings::region_index(const std::string& name) {
  for (int i = 0; i < kNumRegions; ++i)
    if (name == kRegionNames[i]) return i;
  std::string known;
  for (const char* n : kRegionNames) known += std::string(known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown region '" + name + "' (regions: " + known + ")");
}

SkinSettings RigSettings::skin_settings() const {
  SkinSettings s;
  for (int i = 0; i < kNumRegions; ++i) s.regions[i] = regions[i];
  s.data_weight = data_weight;
  s.max_iterations = max_iterations;
  s.anderson_window = anderson_window;
  s.tolerance = tolerance;
  s.free_radius = free_radius;
  return s;
}

namespace {
void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("RigSettings: " + what);
}
}  // namespace

void RigSettings::validate() const {
  for (int i = 0; i < kNumRegions; ++i) {
    const RegionSettings& r = regions[i];
    const std::string n = std::string("region '") + kRegionNames[i] + "': ";
    check(std::isfinite(r.k_s) && r.k_s >= 0, n + "k_s must be >= 0");
    check(std::isfinite(r.k_d) && r.k_d >= 0, n + "k_d must be >= 0");
    check(std::isfinite(r.k_b) && r.k_b >= 0, n + "k_b must be >= 0");
    check(std::isfinite(r.rest_scale) && r.rest_scale > 0, n + "rest_scale must be > 0");
    check(std::isfinite(r.muscle_gain) && r.muscle_gain >= 0, n + "muscle_gain must be >= 0");
  }
  const MuscleSettings& m = muscles;
  check(m.zone_angle > 0 && m.zone_angle < 2 * M_PI, "muscles.zone_angle must be in (0, 2 pi)");
  check(m.lever > 0, "muscles.lever must be > 0");
  check(m.spread >= 0 && m.spread < 1, "muscles.spread must be in [0, 1)");
  check(m.ring >= 0 && m.ring <= 16, "muscles.ring must be in 0..16");
  check(m.push_insertions >= 0 && m.push_insertions <= 8,
        "muscles.push_insertions must be in 0..8");
  for (double r :
       {m.lip_radius, m.chin_radius, m.brow_radius, m.cheek_radius, m.nose_radius, m.ear_radius})
    check(r > 0 && std::isfinite(r), "muscle radii must be > 0");
  check(m.midline_band >= 0, "muscles.midline_band must be >= 0");
  check(m.paired_band >= 0 && std::isfinite(m.paired_band),
        "muscles.paired_band must be finite and >= 0");
  check(m.region_fade >= 0 && std::isfinite(m.region_fade),
        "muscles.region_fade must be finite and >= 0");
  check(std::isfinite(m.wide_scale), "muscles.wide_scale must be finite");
  check(m.lip_split >= 0 && std::isfinite(m.lip_split),
        "muscles.lip_split must be finite and >= 0");
  check(m.paired_reach >= 0 && std::isfinite(m.paired_reach),
        "muscles.paired_reach must be finite and >= 0");
  check(dpa.jaw_cheek_falloff > 0 && dpa.jaw_neck_falloff > 0 && dpa.neck_falloff > 0,
        "dpa falloffs must be > 0");
  check(dpa.eyelid_reach > 1, "dpa.eyelid_reach must be > 1");
  check(dpa.upper_lid_crease > 0 && dpa.upper_lid_crease <= 180,
        "dpa.upper_lid_crease must be in (0, 180] degrees");
  check(dpa.lower_lid_crease > 0 && dpa.lower_lid_crease <= 180,
        "dpa.lower_lid_crease must be in (0, 180] degrees");
  check(data_weight > 0 && std::isfinite(data_weight), "data_weight must be > 0");
  check(max_iterations >= 1, "max_iterations must be >= 1");
  check(anderson_window >= 0 && anderson_window <= kMaxAndersonWindow,
        "anderson_window must be in 0.." + std::to_string(kMaxAndersonWindow));
  check(tolerance > 0, "tolerance must be > 0");
  check(fold_rounds >= 0 && fold_rounds <= 100, "fold_rounds must be in 0..100");
  check(fold_rings >= 0 && fold_rings <= 1000, "fold_rings must be in 0..1000");
  check(fold_locality >= 0, "fold_locality must be >= 0 (a fraction of each FAP's range)");
  check(fold_saturation_steps >= 0 && fold_saturation_steps <= 30,
        "fold_saturation_steps must be in 0..30");
  check(free_radius >= 0 && std::isfinite(free_radius), "free_radius must be >= 0");
}

}  // namespace fapmuscle
