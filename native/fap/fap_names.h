// Names for the 68 FAPs, so code says kOpenJaw, not 3 or f[2]. fap_table.cpp checks at compile
// time that the list matches the table's names row by row.
#pragma once

#include "fap/fap_table.h"

namespace fapmuscle {

// X(CamelName, table_name), in table order (FAP 1 first).
#define FAPMUSCLE_FAPS(X)                      \
  X(Viseme, viseme)                            \
  X(Expression, expression)                    \
  X(OpenJaw, open_jaw)                         \
  X(LowerTMidlip, lower_t_midlip)              \
  X(RaiseBMidlip, raise_b_midlip)              \
  X(StretchLCornerlip, stretch_l_cornerlip)    \
  X(StretchRCornerlip, stretch_r_cornerlip)    \
  X(LowerTLipLm, lower_t_lip_lm)               \
  X(LowerTLipRm, lower_t_lip_rm)               \
  X(RaiseBLipLm, raise_b_lip_lm)               \
  X(RaiseBLipRm, raise_b_lip_rm)               \
  X(RaiseLCornerlip, raise_l_cornerlip)        \
  X(RaiseRCornerlip, raise_r_cornerlip)        \
  X(ThrustJaw, thrust_jaw)                     \
  X(ShiftJaw, shift_jaw)                       \
  X(PushBLip, push_b_lip)                      \
  X(PushTLip, push_t_lip)                      \
  X(DepressChin, depress_chin)                 \
  X(CloseTLEyelid, close_t_l_eyelid)           \
  X(CloseTREyelid, close_t_r_eyelid)           \
  X(CloseBLEyelid, close_b_l_eyelid)           \
  X(CloseBREyelid, close_b_r_eyelid)           \
  X(YawLEyeball, yaw_l_eyeball)                \
  X(YawREyeball, yaw_r_eyeball)                \
  X(PitchLEyeball, pitch_l_eyeball)            \
  X(PitchREyeball, pitch_r_eyeball)            \
  X(ThrustLEyeball, thrust_l_eyeball)          \
  X(ThrustREyeball, thrust_r_eyeball)          \
  X(DilateLPupil, dilate_l_pupil)              \
  X(DilateRPupil, dilate_r_pupil)              \
  X(RaiseLIEyebrow, raise_l_i_eyebrow)         \
  X(RaiseRIEyebrow, raise_r_i_eyebrow)         \
  X(RaiseLMEyebrow, raise_l_m_eyebrow)         \
  X(RaiseRMEyebrow, raise_r_m_eyebrow)         \
  X(RaiseLOEyebrow, raise_l_o_eyebrow)         \
  X(RaiseROEyebrow, raise_r_o_eyebrow)         \
  X(SqueezeLEyebrow, squeeze_l_eyebrow)        \
  X(SqueezeREyebrow, squeeze_r_eyebrow)        \
  X(PuffLCheek, puff_l_cheek)                  \
  X(PuffRCheek, puff_r_cheek)                  \
  X(LiftLCheek, lift_l_cheek)                  \
  X(LiftRCheek, lift_r_cheek)                  \
  X(ShiftTongueTip, shift_tongue_tip)          \
  X(RaiseTongueTip, raise_tongue_tip)          \
  X(ThrustTongueTip, thrust_tongue_tip)        \
  X(RaiseTongue, raise_tongue)                 \
  X(TongueRoll, tongue_roll)                   \
  X(HeadPitch, head_pitch)                     \
  X(HeadYaw, head_yaw)                         \
  X(HeadRoll, head_roll)                       \
  X(LowerTMidlipO, lower_t_midlip_o)           \
  X(RaiseBMidlipO, raise_b_midlip_o)           \
  X(StretchLCornerlipO, stretch_l_cornerlip_o) \
  X(StretchRCornerlipO, stretch_r_cornerlip_o) \
  X(LowerTLipLmO, lower_t_lip_lm_o)            \
  X(LowerTLipRmO, lower_t_lip_rm_o)            \
  X(RaiseBLipLmO, raise_b_lip_lm_o)            \
  X(RaiseBLipRmO, raise_b_lip_rm_o)            \
  X(RaiseLCornerlipO, raise_l_cornerlip_o)     \
  X(RaiseRCornerlipO, raise_r_cornerlip_o)     \
  X(StretchLNose, stretch_l_nose)              \
  X(StretchRNose, stretch_r_nose)              \
  X(RaiseNose, raise_nose)                     \
  X(BendNose, bend_nose)                       \
  X(RaiseLEar, raise_l_ear)                    \
  X(RaiseREar, raise_r_ear)                    \
  X(PullLEar, pull_l_ear)                      \
  X(PullREar, pull_r_ear)
enum Fap : int {
  kNoFap = 0,  ///< "none", as FapInfo::mirror and counterpart use it
#define FAPMUSCLE_FAP_ENUM(camel, name) k##camel,
  FAPMUSCLE_FAPS(FAPMUSCLE_FAP_ENUM)
#undef FAPMUSCLE_FAP_ENUM
};
static_assert(kPullREar == kNumFaps, "one name a FAP");

/// The first low-level FAP (FAPs 1 and 2 are the high-level viseme and expression).
constexpr Fap kFirstLowLevel = kOpenJaw;

/// FAP `fap`'s value in an array of 68 (index i holds FAP i+1).
inline double& fap_value(double* faps, Fap fap) { return faps[fap - 1]; }
inline double fap_value(const double* faps, Fap fap) { return faps[fap - 1]; }

/// FAP `left` (a left-side FAP) for side 0, its mirror for side 1.
inline Fap sided(Fap left, int side) {
  return side == 0 ? left : static_cast<Fap>(fap_info(left).mirror);
}

}  // namespace fapmuscle
