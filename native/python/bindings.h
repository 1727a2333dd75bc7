// Each area of the core adds its bindings to the one module `_core` from its own file.
#pragma once

#include <pybind11/pybind11.h>

namespace fapmuscle::bind {
void bind_table(pybind11::module_& m);  // bind_table.cpp
void bind_fap(pybind11::module_& m);    // bind_fap.cpp
void bind_rig(pybind11::module_& m);    // bind_rig.cpp
void bind_bake(pybind11::module_& m);   // bind_bake.cpp
void bind_fit(pybind11::module_& m);    // bind_fit.cpp
void bind_rig_regions(pybind11::module_& m);  // bind_rig_regions.cpp (after bind_rig)
}  // namespace fapmuscle::bind
