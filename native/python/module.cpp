#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "fapmuscle native core: MPEG-4 FAP streams, subdivided muscles, skin energy";
  m.attr("__version__") = FAPMUSCLE_VERSION;
  m.attr("PYTHON_VERSION") = PY_VERSION;  // the Python this module was built for
  fapmuscle::bind::bind_table(m);
  fapmuscle::bind::bind_fap(m);
  fapmuscle::bind::bind_rig(m);
  fapmuscle::bind::bind_rig_regions(m);
  fapmuscle::bind::bind_bake(m);
  fapmuscle::bind::bind_fit(m);
}
