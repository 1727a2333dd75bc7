#include "bindings.h"

namespace fapmuscle::bind {

void bind_bake(pybind11::module_&) {}

}  // namespace fapmuscle::bind
