// Everything a user can tune on a FaceRig: per-region skin and muscle gain, muscle shapes, solver.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "rig/regions.h"
#include "rig/skin_solver.h"

namespace fapmuscle {

/// One face region: the skin springs (eq. 4-6) plus how strongly muscles pull its skin.
struct RegionSettings : RegionSkin {
  /// Scales every muscle's pull on vertices of this region, relative to the muscle's own feature
  /// point (which always lands where the FAP puts it). 0 keeps muscles out of the region.
  double muscle_gain = 1.0;
};

/// The shape of the subdivided muscle vectors placed around each FAP's feature point.
/// Radii are fractions of the FAPU distance named (MW0 = mouth width, ES0 = eye separation, ...).
struct MuscleSettings {
  double zone_angle = 1.5707963267948966;  ///< phi (eq. 3), the whole cone angle, radians
  double lever = 2.0;   ///< |v1 - v2| = lever * R: a longer lever pulls more in parallel
  double spread = 0.4;  ///< the surrounding vectors' insertions sit spread * R from the point
  int ring = 4;         ///< surrounding vectors per FAP (0: one vector at the point only)
  /// The lip-pushing FAPs' muscles also insert along the lip, this many each way, one R apart:
  /// the orbicularis pushes the whole lip forward, not a patch at its middle (0: none).
  int push_insertions = 2;
  double lip_radius = 0.3;    ///< R of lip and lip-corner FAPs, in MW0
  double chin_radius = 0.45;  ///< R of depress_chin, in MW0
  double brow_radius = 0.3;   ///< R of eyebrow FAPs, in ES0
  double cheek_radius = 0.4;  ///< R of cheek FAPs, in ES0
  double nose_radius = 0.35;  ///< R of nose FAPs, in ENS0
  double ear_radius = 0.6;    ///< R of ear FAPs, in ENS0
  /// A one-sided FAP fades to 0 across this band about the midline, in ES0 ...
  double midline_band = 0.16;
  /// ... and across this one when its mirror FAP moves the same way in the frame (a pucker, a
  /// frown): the two sides' fields then overlap there, so the midline is not creased.
  double paired_band = 0.6;
  /// Skin of a region a FAP may not move (the cheeks for a brow FAP) still follows across the
  /// border, fading to 0 over this many R, so that the field has no step there.
  double region_fade = 0.4;
  /// Large values blend into the same muscles scaled by this about their point, so that big
  /// motions spread wider instead of folding the skin (<= 1: off).
  double wide_scale = 3.5;
  /// Between the corners the lips are told apart along the skin (LipSplit) where the way to the
  /// other lip is this much longer than to a vertex's own, in MW0 (twice the distance to the
  /// nearer corner on the lip's edge); nearer the corners the mouth line's height decides.
  /// 0: by height alone.
  double lip_split = 0.3;
  /// A sideways FAP acting with its mirror (lip corners drawn in, brows squeezed): its wide
  /// field reaches at most this many times its point's distance to the midline, so the two do
  /// not squeeze the middle of the face into a ridge. 0: no limit.
  double paired_reach = 1.0;
};

/// Direct parameterized approach: jaw, eyelids, head.
struct DpaSettings {
  /// Jaw pivot in mesh coordinates; NaN components = estimated from the feature points.
  std::array<double, 3> jaw_pivot{std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::quiet_NaN()};
  double jaw_cheek_falloff = 0.6;  ///< past the mouth corners the jaw weight fades over this, MW0
  double jaw_neck_falloff = 1.5;   ///< below the chin the jaw weight fades over this, in MNS0
  double eyelid_reach = 2.2;       ///< lid skin within reach * eyeball radius follows the lid
  /// Above the upper lid's margin lid skin stops following the lid over this many degrees of
  /// elevation about the eye centre: the lid's crease ...
  double upper_lid_crease = 15.0;
  /// ... and below the lower lid's margin over this many.
  double lower_lid_crease = 70.0;
  double neck_falloff = 1.5;  ///< head rotation fades to 0 over this below 7.1's chin, MNS0
};

struct RigSettings {
  std::array<RegionSettings, kNumRegions> regions{};
  MuscleSettings muscles;
  DpaSettings dpa;
  /// Skin solve (eq. 4-6), defaults from SkinSettings. data_weight: pull of skin a muscle or the
  /// DPA drives toward that target (x its reach, 0..1), relative to one stretch spring of its
  /// edges. High values follow the muscles closely and converge in a few iterations; low values
  /// let the skin energy smooth.
  double data_weight = SkinSettings{}.data_weight;
  /// Local/global iterations per frame at most.
  int max_iterations = SkinSettings{}.max_iterations;
  /// Anderson acceleration of those iterations: extrapolate from the last this many steps, an
  /// extrapolation that raises the energy replaced by the plain step (SkinSettings). 0: plain.
  int anderson_window = SkinSettings{}.anderson_window;
  /// A frame stops when the largest vertex step falls below this x the rest bounding-box diagonal.
  double tolerance = SkinSettings{}.tolerance;
  /// Solve only skin within this surface distance (x the mesh's bounding-box diagonal) of skin a
  /// muscle or DPA drives; farther skin is held at its DPA position. 0: solve every vertex.
  double free_radius = SkinSettings{}.free_radius;
  bool skin_solve = true;  ///< false: muscle + DPA targets as they are, no energy minimisation
  /// A FAP sent gives its feature point's displacement from the neutral face, as ISO/IEC 14496-2
  /// defines FAP values: where the jaw also carries the point (the lower lip), the carry is taken
  /// off (jaw_carry.h). false: FAPs add to the jaw's motion, as Xface's player does.
  bool faps_from_neutral = true;
  /// Fold relaxation (fold_relax.h): rounds per frame (0: only count folded polygons, neither
  /// relax nor saturate) and the rings smoothed around folded polygons in the first round.
  int fold_rounds = 10;
  int fold_rings = 3;
  /// Up to this fraction of its range a FAP's frame is relaxed keeping still the skin it leaves
  /// still (locality first); in a frame with a FAP beyond it, folds left are relaxed once more
  /// with that skin free (a surface without folds first). Infinity: locality first always.
  double fold_locality = 0.5;
  /// Past fold_locality, a FAP saturates at its limit: the largest value that, alone and relaxed
  /// as past fold_locality, folds nothing, found once per rig and side by this many bisection
  /// steps (8: within 1/256 of the range end). 0: no saturation, the feature points land
  /// wherever the values send them, folded or not.
  int fold_saturation_steps = 8;

  /// Region index by name; throws std::invalid_argument naming the unknown region.
  static int region_index(const std::string& name);
  /// The skin solver's view of these settings.
  SkinSettings skin_settings() const;
  /// Throws std::invalid_argument naming the first out-of-range parameter.
  void validate() const;
};

}  // namespace fapmuscle
