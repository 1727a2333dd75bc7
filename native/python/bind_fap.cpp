#include "bindings.h"

namespace fapmuscle::bind {

void bind_fap(pybind11::module_&) {}

}  // namespace fapmuscle::bind
