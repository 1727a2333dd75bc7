#include "bindings.h"

namespace fapmuscle::bind {

void bind_rig(pybind11::module_&) {}

}  // namespace fapmuscle::bind
