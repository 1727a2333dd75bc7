#include "rig/muscle_edit.h"

#include <stdexcept>
#include <string>

namespace fapmuscle {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("FaceRig: set_muscles: " + what);
}

}  // namespace

std::vector<Muscle> all_muscles(const std::vector<FapField>& fields) {
  std::vector<Muscle> out;
  for (const FapField& f : fields) out.insert(out.end(), f.muscles.begin(), f.muscles.end());
  return out;
}

std::vector<FapField> edited_fields(const PlacementInput& in, const std::vector<FapField>& fields,
                                    const std::vector<Muscle>& muscles) {
  size_t total = 0;
  for (const FapField& f : fields) total += f.muscles.size();
  if (muscles.size() != total)
    fail("got " + std::to_string(muscles.size()) + " muscles, the rig has " +
         std::to_string(total) + " (edit the list muscles returns)");
  std::vector<FapField> out = fields;
  size_t k = 0;
  for (FapField& f : out) {
    bool changed = false;
    for (Muscle& m : f.muscles) {
      const Muscle& e = muscles[k];
      if (e.fap != m.fap)
        fail("muscle " + std::to_string(k) + " belongs to FAP " + std::to_string(m.fap) +
             ", got FAP " + std::to_string(e.fap));
      try {
        check_muscle(e);
      } catch (const std::invalid_argument& err) {
        fail("muscle " + std::to_string(k) + ": " + err.what());
      }
      changed = changed || e.v1 != m.v1 || e.v2 != m.v2 || e.phi != m.phi || e.rs != m.rs ||
                e.rf != m.rf || e.gain != m.gain;
      m.v1 = e.v1, m.v2 = e.v2, m.phi = e.phi, m.rs = e.rs, m.rf = e.rf, m.gain = e.gain;
      ++k;
    }
    if (changed) compute_fap_field(in, f);
  }
  return out;
}

}  // namespace fapmuscle
