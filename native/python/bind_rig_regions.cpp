// FaceRig.regions: the region id of every skin vertex as the rig uses it (given, or derived from
// the feature points), so that the add-on can show the regions as vertex groups to paint.
#include <pybind11/numpy.h>

#include <algorithm>

#include "bindings.h"
#include "rig/face_rig.h"

namespace py = pybind11;

namespace fapmuscle::bind {

void bind_rig_regions(py::module_& m) {
  auto cls = py::reinterpret_borrow<py::class_<FaceRig>>(m.attr("FaceRig"));
  cls.def_property_readonly(
      "regions",
      [](const FaceRig& r) {
        const Eigen::VectorXi& reg = r.regions();
        py::array_t<int> a(reg.size());
        std::copy(reg.data(), reg.data() + reg.size(), a.mutable_data());
        return a;
      },
      "(n,) int32: the region of each skin vertex (an index into REGIONS), as given or derived");
}

}  // namespace fapmuscle::bind
