// High-level FAPs: the 14 visemes (FAP 1) and 6 expressions (FAP 2) as compositions of low-level
// FAPs, one data table each (high_level.cpp), so they move the same muscles and DPA as a stream's
// own low-level values and combine with them in the same frame (values add).
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "fap/fap_table.h"

namespace fapmuscle {

/// One low-level FAP and its value (FAPU) at full weight.
using FapAmount = std::pair<int, double>;

/// Low-level composition of viseme 0..14 (0 = none: empty).
const std::vector<FapAmount>& viseme_composition(int viseme);

/// Adds the high-level FAPs of one frame to the 68 low-level values (index i = FAP i+1).
/// viseme: select1, select2, blend in 0..63 — weights blend/63 for select1 and 1 - blend/63 for
/// select2 (a single Greta viseme decodes as select1 == select2, blend 63: full weight).
/// expression: select1, intensity1, select2, intensity2 — each expression scaled by
/// intensity/63. nullptr: none. Throws std::invalid_argument for a select out of range or a
/// blend/intensity outside 0..63.
void add_high_level(const double* viseme, const double* expression, double* faps);

}  // namespace fapmuscle
