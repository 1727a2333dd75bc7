#include "rig/high_level.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fap/fap_names.h"

namespace fapmuscle {

namespace {

// Lip FAPs are given for the inner lip and copied to the outer lip (8.x) with the same value,
// left/right pairs with the same value; `sym` expands both.
std::vector<FapAmount> sym(std::initializer_list<FapAmount> base) {
  std::vector<FapAmount> out;
  auto push = [&](int fap, double v) {
    for (auto& [f, x] : out)
      if (f == fap) {
        x = v;
        return;
      }
    out.emplace_back(fap, v);
  };
  for (auto [fap, v] : base) {
    push(fap, v);
    const FapInfo& info = fap_info(fap);
    if (info.mirror) push(info.mirror, v);
    if (info.counterpart && fap < kLowerTMidlipO) {
      push(info.counterpart, v);
      const FapInfo& outer = fap_info(info.counterpart);
      if (outer.mirror) push(outer.mirror, v);
    }
  }
  return out;
}

// Visemes. Values in FAPU at full weight. open_jaw in MNS; lip heights in MNS, positive = toward
// the mouth's middle line; corner stretch in MW, negative = rounding; push in MNS, positive =
// forward; tongue in MW/MNS.
const std::array<std::vector<FapAmount>, kNumVisemes>& visemes() {
  static const std::array<std::vector<FapAmount>, kNumVisemes> t = {{
      {},  // 0 none
      // 1 p b m
      sym({{kOpenJaw, 20},
           {kLowerTMidlip, 90},
           {kRaiseBMidlip, 110},
           {kLowerTLipLm, 70},
           {kRaiseBLipLm, 90}}),
      // 2 f v
      sym({{kOpenJaw, 90},
           {kRaiseBMidlip, 260},
           {kRaiseBLipLm, 220},
           {kPushBLip, -120},
           {kLowerTMidlip, -40},
           {kLowerTLipLm, -30}}),
      // 3 th dh
      sym({{kOpenJaw, 160},
           {kThrustTongueTip, 300},
           {kRaiseTongueTip, 120},
           {kStretchLCornerlip, 40}}),
      // 4 t d
      sym({{kOpenJaw, 150},
           {kRaiseTongueTip, 260},
           {kStretchLCornerlip, 60},
           {kLowerTMidlip, -30}}),
      // 5 k g
      sym({{kOpenJaw, 220}, {kRaiseTongue, 220}, {kStretchLCornerlip, 40}}),
      // 6 ch jh sh zh
      sym({{kOpenJaw, 110},
           {kPushBLip, 160},
           {kPushTLip, 160},
           {kStretchLCornerlip, -90},
           {kLowerTMidlip, -40},
           {kRaiseBMidlip, -40}}),
      // 7 s z
      sym({{kOpenJaw, 60}, {kStretchLCornerlip, 80}, {kLowerTMidlip, -20}, {kRaiseLCornerlip, 20}}),
      // 8 n l
      sym({{kOpenJaw, 160}, {kRaiseTongueTip, 260}, {kStretchLCornerlip, 40}}),
      // 9 r
      sym({{kOpenJaw, 130}, {kPushBLip, 110}, {kPushTLip, 110}, {kStretchLCornerlip, -70}}),
      // 10 a
      sym({{kOpenJaw, 520}, {kLowerTMidlip, -60}, {kStretchLCornerlip, 40}, {kLowerTLipLm, -40}}),
      // 11 e
      sym({{kOpenJaw, 260},
           {kStretchLCornerlip, 130},
           {kRaiseLCornerlip, 40},
           {kLowerTMidlip, -40}}),
      // 12 i
      sym({{kOpenJaw, 120},
           {kStretchLCornerlip, 190},
           {kRaiseLCornerlip, 60},
           {kLowerTMidlip, -30}}),
      // 13 o
      sym({{kOpenJaw, 360}, {kStretchLCornerlip, -180}, {kPushBLip, 160}, {kPushTLip, 160}}),
      // 14 u
      sym({{kOpenJaw, 150},
           {kStretchLCornerlip, -250},
           {kPushBLip, 260},
           {kPushTLip, 260},
           {kLowerTMidlip, 30},
           {kRaiseBMidlip, 30}}),
  }};
  return t;
}

// Expressions at intensity 63. Brow travel stays within about twice what real tracks send (the
// Xface and Greta files reach 70-100 ENS): larger values drag the lids off the eyeballs.
// Brows in ENS, + up; squeeze in ES, + toward the midline; eyelids in IRISD, + closing; cheeks
// in ES/ENS; corners raise in MNS, + up; nose in ENS.
const std::array<std::vector<FapAmount>, kNumExpressions>& expressions() {
  static const std::array<std::vector<FapAmount>, kNumExpressions> t = {{
      {},  // 0 neutral
      // 1 joy: corners up and out, cheeks lifted, lower lids pushed up, lips parted a little
      // 2 sadness: corners down, inner brows up and together, upper lids lowered
      sym({{kRaiseLCornerlip, 260},
           {kStretchLCornerlip, 180},
           {kLiftLCheek, 180},
           {kCloseBLEyelid, 140},
           {kOpenJaw, 60},
           {kLowerTMidlip, -50}}),
      // 3 anger: brows down and together, lids narrowed, lips pressed, nostrils flared
      sym({{kRaiseLCornerlip, -200},
           {kRaiseLIEyebrow, 150},
           {kRaiseLMEyebrow, 40},
           {kRaiseLOEyebrow, -40},
           {kSqueezeLEyebrow, 50},
           {kCloseTLEyelid, 160},
           {kRaiseBMidlip, 60}}),
      sym({{kRaiseLIEyebrow, -150},
           {kRaiseLMEyebrow, -120},
           {kRaiseLOEyebrow, -60},
           {kSqueezeLEyebrow, 90},
           {kCloseTLEyelid, -80},
           {kCloseBLEyelid, 160},
           {kLowerTMidlip, 60},
           {kRaiseBMidlip, 80},
           {kStretchLCornerlip, -60},
           {kStretchLNose, 90}}),
      // 4 fear: brows up and together, eyes wide, jaw dropped, lips stretched
      // 5 disgust: upper lip raised, nose wrinkled, brows lowered, lower lids up
      sym({{kRaiseLIEyebrow, 180},
           {kRaiseLMEyebrow, 130},
           {kRaiseLOEyebrow, 70},
           {kSqueezeLEyebrow, 60},
           {kCloseTLEyelid, -150},
           {kOpenJaw, 200},
           {kStretchLCornerlip, 150},
           {kRaiseLCornerlip, -90}}),
      sym({{kLowerTMidlip, -200},
           {kLowerTLipLm, -150},
           {kRaiseNose, 140},
           {kStretchLNose, 90},
           {kRaiseLIEyebrow, -90},
           {kRaiseLMEyebrow, -60},
           {kCloseBLEyelid, 200},
           {kRaiseLCornerlip, -100},
           {kLiftLCheek, 100}}),
      // 6 surprise: brows high, eyes wide, jaw dropped
      sym({{kRaiseLIEyebrow, 220},
           {kRaiseLMEyebrow, 210},
           {kRaiseLOEyebrow, 170},
           {kCloseTLEyelid, -150},
           {kCloseBLEyelid, -60},
           {kOpenJaw, 420},
           {kStretchLCornerlip, -50}}),
  }};
  return t;
}

double weight(double x, const char* what) {
  if (!(x >= 0 && x <= 63))
    throw std::invalid_argument(std::string(what) + " " + std::to_string(x) + " is not in 0..63");
  return x / 63.0;
}

int select(double x, int n, const char* what) {
  const int s = static_cast<int>(std::lround(x));
  if (!(x >= 0 && s < n && std::abs(x - s) < 1e-9))
    throw std::invalid_argument(std::string(what) + " " + std::to_string(x) + " is not in 0.." +
                                std::to_string(n - 1));
  return s;
}

void add(const std::vector<FapAmount>& c, double w, double* faps) {
  if (w == 0) return;
  for (auto [fap, v] : c) faps[fap - 1] += w * v;
}

}  // namespace

const std::vector<FapAmount>& viseme_composition(int viseme) {
  if (viseme < 0 || viseme >= kNumVisemes)
    throw std::out_of_range("viseme " + std::to_string(viseme) + " is not in 0..14");
  return visemes()[viseme];
}

void add_high_level(const double* viseme, const double* expression, double* faps) {
  if (viseme) {
    const int s1 = select(viseme[0], kNumVisemes, "viseme_select1");
    const int s2 = select(viseme[1], kNumVisemes, "viseme_select2");
    const double b = weight(viseme[2], "viseme_blend");
    add(visemes()[s1], b, faps);
    add(visemes()[s2], 1.0 - b, faps);
  }
  if (expression) {
    const int s1 = select(expression[0], kNumExpressions, "expression_select1");
    const double i1 = weight(expression[1], "expression_intensity1");
    const int s2 = select(expression[2], kNumExpressions, "expression_select2");
    const double i2 = weight(expression[3], "expression_intensity2");
    add(expressions()[s1], i1, faps);
    add(expressions()[s2], i2, faps);
  }
}

}  // namespace fapmuscle
