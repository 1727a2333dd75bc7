#include "rig/fap_support.h"

#include "fap/fap_names.h"

namespace fapmuscle {

FapSupport fap_support(std::map<int, std::string> muscle_failures, const FaceDpa& dpa,
                       const FaceLandmarks& marks) {
  FapSupport out;
  out.unsupported = std::move(muscle_failures);
  auto unsupported = [&](int fap, const std::string& why) {
    if (!out.unsupported.count(fap))
      out.unsupported[fap] = "FAP " + std::to_string(fap) + " (" + fap_info(fap).name + "): " + why;
  };
  for (Fap fap : {kOpenJaw, kThrustJaw, kShiftJaw})
    if (!dpa.jaw.ok()) unsupported(fap, dpa.jaw.problem());
  if (!(marks.unit(Fapu::MW) > 0)) unsupported(kShiftJaw, marks.unit_problem(Fapu::MW));
  for (int s = 0; s < 2; ++s) {
    const char* part = s == 0 ? "eyeball_l" : "eyeball_r";
    if (!dpa.eye[s].lids_ok()) {
      unsupported(sided(kCloseTLEyelid, s), dpa.eye[s].lid_problem());
      unsupported(sided(kCloseBLEyelid, s), dpa.eye[s].lid_problem());
    }
    if (dpa.ball_part[s] < 0) {
      for (Fap fap : {kYawLEyeball, kPitchLEyeball, kThrustLEyeball, kDilateLPupil})
        unsupported(sided(fap, s), std::string("no ") + part + " part");
    } else {
      if (!(marks.unit(Fapu::ES) > 0))
        unsupported(sided(kThrustLEyeball, s), marks.unit_problem(Fapu::ES));
      if (!dpa.ball[s].has_iris)
        unsupported(sided(kDilateLPupil, s),
                    std::string("no iris/pupil found on the ") + part + " part");
      if (!(marks.unit(Fapu::IRISD) > 0))
        unsupported(sided(kDilateLPupil, s), marks.unit_problem(Fapu::IRISD));
    }
  }
  for (int fap = kShiftTongueTip; fap <= kTongueRoll; ++fap) {
    if (dpa.tongue_part < 0) unsupported(fap, "no tongue part");
    const Fapu u = fap_info(fap).unit;
    if (u != Fapu::AU && !(marks.unit(u) > 0)) unsupported(fap, marks.unit_problem(u));
  }
  for (int fap = kFirstLowLevel; fap <= kNumFaps; ++fap)
    out.active[fap - 1] = !out.unsupported.count(fap);
  return out;
}

}  // namespace fapmuscle
