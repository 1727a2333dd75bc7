// FAPU (face animation parameter units) from feature-point positions.
#pragma once

#include <array>
#include <map>
#include <string>

namespace fapmuscle {

/// The size of ONE unit of each FAPU, in mesh units: the neutral-face distance / 1024, and
/// AU = 1e-5 rad.
struct FapuValues {
  double MNS = 0, MW = 0, ES = 0, ENS = 0, IRISD = 0, AU = 1e-5;
};

constexpr double kFapuDivisor = 1024.0;
constexpr double kAngleUnit = 1e-5;

/// FAPU from feature points (FDP id -> position, Blender axes: +X the face's left, +Z up):
///   IRISD = mean over the eyes given of |3.1.z - 3.3.z| and |3.2.z - 3.4.z|
///   ES    = |3.5.x - 3.6.x|             (pupil centres)
///   ENS   = |eye.z - 9.15.z|            (eye = mean of 3.5, 3.6 z)
///   MNS   = |9.15.z - 2.2.z|
///   MW    = |8.3.x - 8.4.x|             (outer lip corners)
/// each / 1024. Throws std::invalid_argument naming the unit and the missing point, or when a
/// distance is zero.
FapuValues fapu_from_points(const std::map<std::string, std::array<double, 3>>& points);

}  // namespace fapmuscle
