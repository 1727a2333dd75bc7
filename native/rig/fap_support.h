// Which FAPs a rig can show, and why not the others: a muscle FAP whose muscles could not be
// placed, a DPA FAP whose feature points, part or FAPU the face lacks.
#pragma once

#include <array>
#include <map>
#include <string>

#include "rig/face_dpa.h"

namespace fapmuscle {

struct FapSupport {
  std::map<int, std::string> unsupported;  ///< FAP number -> why this rig cannot show it
  std::array<char, kNumFaps> active{};     ///< FAP i+1 is a low-level FAP the rig shows
};

/// Inputs: muscle_failures (FAP -> why its muscles were not placed), dpa, marks.
/// Output: the support, the first reason found kept per FAP.
FapSupport fap_support(std::map<int, std::string> muscle_failures, const FaceDpa& dpa,
                       const FaceLandmarks& marks);

}  // namespace fapmuscle
