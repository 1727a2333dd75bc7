// Face regions: the one list of region names. Spring constants and muscle gain are set per region.
#pragma once

#include <array>

namespace fapmuscle {

constexpr int kNumRegions = 10;

/// Region ids as stored per vertex (int). Order is part of the file formats: append only.
enum Region : int {
  kOther = 0,
  kLips,
  kCheeks,
  kForehead,
  kBrows,
  kEyelids,
  kNose,
  kJaw,
  kChin,
  kNeck,
};

constexpr std::array<const char*, kNumRegions> kRegionNames = {
    "other", "lips", "cheeks", "forehead", "brows", "eyelids", "nose", "jaw", "chin", "neck"};

}  // namespace fapmuscle
