#include "rig/high_level.h"

#include <cmath>
#include <stdexcept>
#include <string>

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
    if (info.counterpart && fap < 51) {
      push(info.counterpart, v);
      const FapInfo& outer = fap_info(info.counterpart);
      if (outer.mirror) push(outer.mirror, v);
    }
  }
  return out;
}

// Visemes. Values in FAPU at full weight. open_jaw (3) in MNS; lip heights (4, 5, 8-11) in MNS,
// positive = toward the mouth's middle line; corner stretch (6) in MW, negative = rounding;
// push (16, 17) in MNS, positive = forward; tongue (43-46) in MW/MNS.
const std::array<std::vector<FapAmount>, kNumVisemes>& visemes() {
  static const std::array<std::vector<FapAmount>, kNumVisemes> t = {{
      {},                                                                   // 0 none
      sym({{3, 20}, {4, 90}, {5, 110}, {8, 70}, {10, 90}}),                 // 1 p b m
      sym({{3, 90}, {5, 260}, {10, 220}, {16, -120}, {4, -40}, {8, -30}}),  // 2 f v
      sym({{3, 160}, {45, 300}, {44, 120}, {6, 40}}),                       // 3 th dh
      sym({{3, 150}, {44, 260}, {6, 60}, {4, -30}}),                        // 4 t d
      sym({{3, 220}, {46, 220}, {6, 40}}),                                  // 5 k g
      sym({{3, 110}, {16, 160}, {17, 160}, {6, -90}, {4, -40}, {5, -40}}),  // 6 ch jh sh zh
      sym({{3, 60}, {6, 80}, {4, -20}, {12, 20}}),                          // 7 s z
      sym({{3, 160}, {44, 260}, {6, 40}}),                                  // 8 n l
      sym({{3, 130}, {16, 110}, {17, 110}, {6, -70}}),                      // 9 r
      sym({{3, 520}, {4, -60}, {6, 40}, {8, -40}}),                         // 10 a
      sym({{3, 260}, {6, 130}, {12, 40}, {4, -40}}),                        // 11 e
      sym({{3, 120}, {6, 190}, {12, 60}, {4, -30}}),                        // 12 i
      sym({{3, 360}, {6, -180}, {16, 160}, {17, 160}}),                     // 13 o
      sym({{3, 150}, {6, -250}, {16, 260}, {17, 260}, {4, 30}, {5, 30}}),   // 14 u
  }};
  return t;
}

// Expressions at intensity 63. Brow travel stays within about twice what real tracks send (the
// Xface and Greta files reach 70-100 ENS): larger values drag the lids off the eyeballs.
// Brows (31-36) in ENS, + up; squeeze (37, 38) in ES, + toward the
// midline; eyelids (19-22) in IRISD, + closing; cheeks (39-42) in ES/ENS; corners raise (12) in
// MNS, + up; nose (61-63) in ENS.
const std::array<std::vector<FapAmount>, kNumExpressions>& expressions() {
  static const std::array<std::vector<FapAmount>, kNumExpressions> t = {{
      {},  // 0 neutral
      // 1 joy: corners up and out, cheeks lifted, lower lids pushed up, lips parted a little
      sym({{12, 260}, {6, 180}, {41, 180}, {21, 140}, {3, 60}, {4, -50}}),
      // 2 sadness: corners down, inner brows up and together, upper lids lowered
      sym({{12, -200}, {31, 150}, {33, 40}, {35, -40}, {37, 50}, {19, 160}, {5, 60}}),
      // 3 anger: brows down and together, lids narrowed, lips pressed, nostrils flared
      sym({{31, -150},
           {33, -120},
           {35, -60},
           {37, 90},
           {19, -80},
           {21, 160},
           {4, 60},
           {5, 80},
           {6, -60},
           {61, 90}}),
      // 4 fear: brows up and together, eyes wide, jaw dropped, lips stretched
      sym({{31, 180}, {33, 130}, {35, 70}, {37, 60}, {19, -150}, {3, 200}, {6, 150}, {12, -90}}),
      // 5 disgust: upper lip raised, nose wrinkled, brows lowered, lower lids up
      sym({{4, -200},
           {8, -150},
           {63, 140},
           {61, 90},
           {31, -90},
           {33, -60},
           {21, 200},
           {12, -100},
           {41, 100}}),
      // 6 surprise: brows high, eyes wide, jaw dropped
      sym({{31, 220}, {33, 210}, {35, 170}, {19, -150}, {21, -60}, {3, 420}, {6, -50}}),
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
