// The 68 MPEG-4 FAPs: the one table every other part of fapmuscle reads.
#pragma once

#include <array>
#include <string>

namespace fapmuscle {

/// Face animation parameter units. Values are the size of one unit:
/// the neutral-face distance / 1024, except AU (an angle, 1e-5 rad).
enum class Fapu { None, MNS, MW, ES, ENS, IRISD, AU };

/// Whether a FAP translates its feature point or rotates a part.
enum class FapKind { HighLevel, Translation, Rotation, Scale };

constexpr int kNumFaps = 68;

/// One row of the table. Axes are Blender's: the face looks along -Y, +Z is up
/// and the face's own left side is at +X.
struct FapInfo {
  int number;            ///< 1..68
  const char* name;      ///< e.g. "open_jaw"
  Fapu unit;             ///< unit of its value
  bool bidirectional;    ///< false: only values >= 0 are meaningful
  const char* fdp;       ///< feature point it moves ("2.1"), "" for none
  FapKind kind;          ///< translation, rotation (AU) or pupil scale
  int axis;              ///< 0 x, 1 y, 2 z: motion axis, or rotation axis
  int sign;              ///< +1/-1: positive value moves along +axis (or rotates +axis)
  const char* direction; ///< the standard's name of the positive direction
  int group;             ///< MPEG-4 FAP group 1..10
  int mirror;            ///< FAP of the other side (0: none)
  int counterpart;       ///< inner <-> outer lip FAP (0: none)
  int range_min;         ///< typical range (Greta's editor), in units
  int range_max;
};

/// Row for FAP `number` (1..68); throws std::out_of_range otherwise.
const FapInfo& fap_info(int number);

/// All 68 rows, index i holds FAP i+1.
const std::array<FapInfo, kNumFaps>& fap_table();

/// "MNS", "MW", ... for a unit.
const char* fapu_name(Fapu unit);

/// Names of the 15 visemes (0..14) and the 7 expressions (0 neutral, 1..6).
constexpr int kNumVisemes = 15;
constexpr int kNumExpressions = 7;
const char* viseme_name(int viseme);
const char* expression_name(int expression);

/// The MPEG-4 name of FAP group 1..10.
const char* fap_group_name(int group);

}  // namespace fapmuscle
