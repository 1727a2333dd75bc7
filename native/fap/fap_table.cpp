#include "fap_table.h"

#include <stdexcept>

#include "fap_names.h"

namespace fapmuscle {
namespace {

using F = Fapu;
using K = FapKind;
constexpr int X = 0, Y = 1, Z = 2;

// Facts from ../shared/mpeg4 (Xface, Greta, Candide-3). Where sources disagree:
// FAP 15 in MW (Xface, Greta), FAP 19 in IRISD (Xface's MNS is a bug), AU = 1e-5 rad.
// Directions in Blender axes: up +Z, forward -Y, the face's left +X.
// Rotations: sign is the right-hand sense about `axis` that turns the part the named way.
// Unidirectional FAPs are those whose range starts at 0 (open_jaw, thrust_jaw).
constexpr std::array<FapInfo, kNumFaps> kTable{{
    {1, "viseme", F::None, false, "", K::HighLevel, 0, 0, "", 1, 0, 0, 0, 14},
    {2, "expression", F::None, false, "", K::HighLevel, 0, 0, "", 1, 0, 0, 0, 6},
    {3, "open_jaw", F::MNS, false, "2.1", K::Translation, Z, -1, "down", 2, 0, 0, 0, 1080},
    {4, "lower_t_midlip", F::MNS, true, "2.2", K::Translation, Z, -1, "down", 2, 0, 51, -600, 600},
    {5, "raise_b_midlip", F::MNS, true, "2.3", K::Translation, Z, +1, "up", 2, 0, 52, -1860, 1860},
    {6, "stretch_l_cornerlip", F::MW, true, "2.4", K::Translation, X, +1, "left", 2, 7, 53, -600, 600},
    {7, "stretch_r_cornerlip", F::MW, true, "2.5", K::Translation, X, -1, "right", 2, 6, 54, -600, 600},
    {8, "lower_t_lip_lm", F::MNS, true, "2.6", K::Translation, Z, -1, "down", 2, 9, 55, -600, 600},
    {9, "lower_t_lip_rm", F::MNS, true, "2.7", K::Translation, Z, -1, "down", 2, 8, 56, -600, 600},
    {10, "raise_b_lip_lm", F::MNS, true, "2.8", K::Translation, Z, +1, "up", 2, 11, 57, -1860, 1860},
    {11, "raise_b_lip_rm", F::MNS, true, "2.9", K::Translation, Z, +1, "up", 2, 10, 58, -1860, 1860},
    {12, "raise_l_cornerlip", F::MNS, true, "2.4", K::Translation, Z, +1, "up", 2, 13, 59, -600, 600},
    {13, "raise_r_cornerlip", F::MNS, true, "2.5", K::Translation, Z, +1, "up", 2, 12, 60, -600, 600},
    {14, "thrust_jaw", F::MNS, false, "2.1", K::Translation, Y, -1, "forward", 2, 0, 0, 0, 600},
    {15, "shift_jaw", F::MW, true, "2.1", K::Translation, X, -1, "right", 2, 0, 0, -1080, 1080},
    {16, "push_b_lip", F::MNS, true, "2.3", K::Translation, Y, -1, "forward", 2, 0, 0, -1080, 1080},
    {17, "push_t_lip", F::MNS, true, "2.2", K::Translation, Y, -1, "forward", 2, 0, 0, -1080, 1080},
    {18, "depress_chin", F::MNS, true, "2.10", K::Translation, Z, +1, "up", 2, 0, 0, -420, 420},
    {19, "close_t_l_eyelid", F::IRISD, true, "3.1", K::Translation, Z, -1, "down", 3, 20, 0, -1080, 1080},
    {20, "close_t_r_eyelid", F::IRISD, true, "3.2", K::Translation, Z, -1, "down", 3, 19, 0, -1080, 1080},
    {21, "close_b_l_eyelid", F::IRISD, true, "3.3", K::Translation, Z, +1, "up", 3, 22, 0, -600, 600},
    {22, "close_b_r_eyelid", F::IRISD, true, "3.4", K::Translation, Z, +1, "up", 3, 21, 0, -600, 600},
    // Yaw about +Z: a positive angle turns the gaze (-Y) toward the face's left (+X).
    {23, "yaw_l_eyeball", F::AU, true, "3.5", K::Rotation, Z, +1, "left", 3, 24, 0, -153600, 153600},
    {24, "yaw_r_eyeball", F::AU, true, "3.6", K::Rotation, Z, +1, "left", 3, 23, 0, -153600, 153600},
    // Pitch about +X: a positive angle turns the gaze (-Y) down (-Z).
    {25, "pitch_l_eyeball", F::AU, true, "3.5", K::Rotation, X, +1, "down", 3, 26, 0, -115200, 115200},
    {26, "pitch_r_eyeball", F::AU, true, "3.6", K::Rotation, X, +1, "down", 3, 25, 0, -115200, 115200},
    {27, "thrust_l_eyeball", F::ES, true, "3.5", K::Translation, Y, -1, "forward", 3, 28, 0, -600, 600},
    {28, "thrust_r_eyeball", F::ES, true, "3.6", K::Translation, Y, -1, "forward", 3, 27, 0, -600, 600},
    {29, "dilate_l_pupil", F::IRISD, true, "3.5", K::Scale, 0, +1, "growing", 3, 30, 0, -600, 600},
    {30, "dilate_r_pupil", F::IRISD, true, "3.6", K::Scale, 0, +1, "growing", 3, 29, 0, -600, 600},
    {31, "raise_l_i_eyebrow", F::ENS, true, "4.1", K::Translation, Z, +1, "up", 4, 32, 0, -900, 900},
    {32, "raise_r_i_eyebrow", F::ENS, true, "4.2", K::Translation, Z, +1, "up", 4, 31, 0, -900, 900},
    {33, "raise_l_m_eyebrow", F::ENS, true, "4.3", K::Translation, Z, +1, "up", 4, 34, 0, -900, 900},
    {34, "raise_r_m_eyebrow", F::ENS, true, "4.4", K::Translation, Z, +1, "up", 4, 33, 0, -900, 900},
    {35, "raise_l_o_eyebrow", F::ENS, true, "4.5", K::Translation, Z, +1, "up", 4, 36, 0, -900, 900},
    {36, "raise_r_o_eyebrow", F::ENS, true, "4.6", K::Translation, Z, +1, "up", 4, 35, 0, -900, 900},
    // Squeeze moves each inner brow toward the midline.
    {37, "squeeze_l_eyebrow", F::ES, true, "4.1", K::Translation, X, -1, "right", 4, 38, 0, -900, 900},
    {38, "squeeze_r_eyebrow", F::ES, true, "4.2", K::Translation, X, +1, "left", 4, 37, 0, -900, 900},
    {39, "puff_l_cheek", F::ES, true, "5.1", K::Translation, X, +1, "left", 5, 40, 0, -900, 900},
    {40, "puff_r_cheek", F::ES, true, "5.2", K::Translation, X, -1, "right", 5, 39, 0, -900, 900},
    {41, "lift_l_cheek", F::ENS, true, "5.3", K::Translation, Z, +1, "up", 5, 42, 0, -900, 900},
    {42, "lift_r_cheek", F::ENS, true, "5.4", K::Translation, Z, +1, "up", 5, 41, 0, -900, 900},
    {43, "shift_tongue_tip", F::MW, true, "6.1", K::Translation, X, -1, "right", 6, 0, 0, -1080, 1080},
    {44, "raise_tongue_tip", F::MNS, true, "6.1", K::Translation, Z, +1, "up", 6, 0, 0, -1080, 1080},
    {45, "thrust_tongue_tip", F::MW, true, "6.1", K::Translation, Y, -1, "forward", 6, 0, 0, -1080, 1080},
    {46, "raise_tongue", F::MNS, true, "6.2", K::Translation, Z, +1, "up", 6, 0, 0, -1080, 1080},
    {47, "tongue_roll", F::AU, true, "6.3", K::Rotation, Y, +1, "concave upward", 6, 0, 0, -300, 300},
    // Head rotations about 7.1: pitch nods down, yaw turns to the face's left, roll tilts
    // the top of the head toward the face's right (-X).
    {48, "head_pitch", F::AU, true, "7.1", K::Rotation, X, +1, "down", 7, 0, 0, -1860, 1860},
    {49, "head_yaw", F::AU, true, "7.1", K::Rotation, Z, +1, "left", 7, 0, 0, -1860, 1860},
    {50, "head_roll", F::AU, true, "7.1", K::Rotation, Y, -1, "right", 7, 0, 0, -1860, 1860},
    {51, "lower_t_midlip_o", F::MNS, true, "8.1", K::Translation, Z, -1, "down", 8, 0, 4, -600, 600},
    {52, "raise_b_midlip_o", F::MNS, true, "8.2", K::Translation, Z, +1, "up", 8, 0, 5, -1860, 1860},
    {53, "stretch_l_cornerlip_o", F::MW, true, "8.3", K::Translation, X, +1, "left", 8, 54, 6, -600, 600},
    {54, "stretch_r_cornerlip_o", F::MW, true, "8.4", K::Translation, X, -1, "right", 8, 53, 7, -600, 600},
    {55, "lower_t_lip_lm_o", F::MNS, true, "8.5", K::Translation, Z, -1, "down", 8, 56, 8, -600, 600},
    {56, "lower_t_lip_rm_o", F::MNS, true, "8.6", K::Translation, Z, -1, "down", 8, 55, 9, -600, 600},
    {57, "raise_b_lip_lm_o", F::MNS, true, "8.7", K::Translation, Z, +1, "up", 8, 58, 10, -1860, 1860},
    {58, "raise_b_lip_rm_o", F::MNS, true, "8.8", K::Translation, Z, +1, "up", 8, 57, 11, -1860, 1860},
    {59, "raise_l_cornerlip_o", F::MNS, true, "8.3", K::Translation, Z, +1, "up", 8, 60, 12, -600, 600},
    {60, "raise_r_cornerlip_o", F::MNS, true, "8.4", K::Translation, Z, +1, "up", 8, 59, 13, -600, 600},
    {61, "stretch_l_nose", F::ENS, true, "9.1", K::Translation, X, +1, "left", 9, 62, 0, -540, 540},
    {62, "stretch_r_nose", F::ENS, true, "9.2", K::Translation, X, -1, "right", 9, 61, 0, -540, 540},
    {63, "raise_nose", F::ENS, true, "9.3", K::Translation, Z, +1, "up", 9, 0, 0, -680, 680},
    {64, "bend_nose", F::ENS, true, "9.3", K::Translation, X, -1, "right", 9, 0, 0, -900, 900},
    {65, "raise_l_ear", F::ENS, true, "10.1", K::Translation, Z, +1, "up", 10, 66, 0, -900, 900},
    {66, "raise_r_ear", F::ENS, true, "10.2", K::Translation, Z, +1, "up", 10, 65, 0, -900, 900},
    {67, "pull_l_ear", F::ENS, true, "10.1", K::Translation, X, +1, "left", 10, 68, 0, -900, 900},
    {68, "pull_r_ear", F::ENS, true, "10.2", K::Translation, X, -1, "right", 10, 67, 0, -900, 900},
}};

constexpr bool same_text(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}

// The names of fap_names.h are the table's, row by row.
constexpr bool names_match_table() {
#define FAPMUSCLE_FAP_ROW(camel, name) {k##camel, #name},
  constexpr struct {
    Fap fap;
    const char* name;
  } kNamed[] = {FAPMUSCLE_FAPS(FAPMUSCLE_FAP_ROW)};
#undef FAPMUSCLE_FAP_ROW
  for (const auto& n : kNamed)
    if (kTable[n.fap - 1].number != n.fap || !same_text(kTable[n.fap - 1].name, n.name))
      return false;
  return sizeof(kNamed) / sizeof(kNamed[0]) == kNumFaps;
}
static_assert(names_match_table(), "fap_names.h: a name does not match the table");

constexpr const char* kVisemes[kNumVisemes] = {
    "none", "p_b_m", "f_v", "th_dh", "t_d", "k_g", "ch_jh_sh_zh", "s_z",
    "n_l",  "r",     "a",   "e",     "i",   "o",   "u"};
constexpr const char* kExpressions[kNumExpressions] = {
    "neutral", "joy", "sadness", "anger", "fear", "disgust", "surprise"};
constexpr const char* kGroups[10] = {
    "visemes and expressions", "jaw, chin, inner lips", "eyeballs, pupils, eyelids",
    "eyebrows",                "cheeks",                "tongue",
    "head rotation",           "outer lips",            "nose",
    "ears"};

}  // namespace

const std::array<FapInfo, kNumFaps>& fap_table() { return kTable; }

const FapInfo& fap_info(int number) {
  if (number < 1 || number > kNumFaps)
    throw std::out_of_range("FAP number " + std::to_string(number) + " is not in 1..68");
  return kTable[number - 1];
}

const char* fapu_name(Fapu unit) {
  switch (unit) {
    case Fapu::MNS: return "MNS";
    case Fapu::MW: return "MW";
    case Fapu::ES: return "ES";
    case Fapu::ENS: return "ENS";
    case Fapu::IRISD: return "IRISD";
    case Fapu::AU: return "AU";
    case Fapu::None: break;
  }
  return "";
}

const char* viseme_name(int viseme) {
  if (viseme < 0 || viseme >= kNumVisemes)
    throw std::out_of_range("viseme " + std::to_string(viseme) + " is not in 0..14");
  return kVisemes[viseme];
}

const char* expression_name(int expression) {
  if (expression < 0 || expression >= kNumExpressions)
    throw std::out_of_range("expression " + std::to_string(expression) + " is not in 0..6");
  return kExpressions[expression];
}

const char* fap_group_name(int group) {
  if (group < 1 || group > 10)
    throw std::out_of_range("FAP group " + std::to_string(group) + " is not in 1..10");
  return kGroups[group - 1];
}

}  // namespace fapmuscle
