// Bindings of the rig: REGIONS, RigSettings, FaceRig (docs/ARCHITECTURE.md "Rig").
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>

#include "bindings.h"
#include "rig/face_rig.h"
#include "rig/fap_coupling.h"
#include "rig/high_level.h"
#include "rig/muscle_placement.h"
#include "rig/polygon_check.h"
#include "rig/skin_factor.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fapmuscle::bind {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

MatX3 to_matx3(const py::handle& obj, const std::string& what) {
  Array a;
  try {
    a = Array::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw std::invalid_argument(what + " must be an (n, 3) array of numbers");
  MatX3 m(a.shape(0), 3);
  std::copy(a.data(), a.data() + a.size(), m.data());
  return m;
}

std::vector<std::vector<int>> to_polys(const py::handle& obj, const std::string& what) {
  std::vector<std::vector<int>> out;
  size_t i = 0;
  for (const py::handle& p : obj) {
    std::vector<int> poly;
    try {
      for (const py::handle& v : p) poly.push_back(py::cast<int>(v));
    } catch (const py::cast_error&) {
      throw std::invalid_argument(what + " polygon " + std::to_string(i) +
                                  " is not a list of vertex indices");
    }
    out.push_back(std::move(poly));
    ++i;
  }
  return out;
}

Vec3 to_vec3(const py::handle& obj, const std::string& what) {
  std::vector<double> v;
  try {
    v = py::cast<std::vector<double>>(obj);
  } catch (const py::cast_error&) {
  }
  if (v.size() != 3) throw std::invalid_argument(what + " must be 3 numbers (x, y, z)");
  return Vec3(v[0], v[1], v[2]);
}

std::map<std::string, FeaturePointInput> to_points(const py::dict& d) {
  std::map<std::string, FeaturePointInput> out;
  for (auto [k, v] : d) {
    const std::string id = py::str(k);
    FeaturePointInput fp;
    const std::string who = "feature point " + id;
    if (py::isinstance<py::dict>(v)) {  // the generator's {"vertex", "co", "object"} form
      py::dict e = py::reinterpret_borrow<py::dict>(v);
      const bool skin = !e.contains("object") || py::str(e["object"]).cast<std::string>() == "skin";
      const int vi =
          skin && e.contains("vertex") && !e["vertex"].is_none() ? py::cast<int>(e["vertex"]) : -1;
      if (vi >= 0)
        fp.vertex = vi;  // vertex -1: a point off the skin, given by its position
      else if (e.contains("co"))
        fp.co = to_vec3(e["co"], who + " co");
      else
        throw std::invalid_argument(who + ": needs \"vertex\" or \"co\"");
    } else if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__")) {
      fp.vertex = py::cast<int>(v);
      if (fp.vertex < 0)
        throw std::invalid_argument(who + ": vertex " + std::to_string(fp.vertex) + " is negative");
    } else {
      fp.co = to_vec3(v, who);
    }
    out[id] = fp;
  }
  return out;
}

py::array view(const MatX3& m, py::handle owner) {
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(m.rows()), py::ssize_t(3)},
              {py::ssize_t(3 * sizeof(double)), py::ssize_t(sizeof(double))}, m.data(), owner);
  a.attr("setflags")("write"_a = false);
  return a;
}

const double* optional_fields(const py::object& o, int n, std::vector<double>& store,
                              const char* what) {
  if (o.is_none()) return nullptr;
  store = py::cast<std::vector<double>>(o);
  if (static_cast<int>(store.size()) != n)
    throw std::invalid_argument(std::string(what) + " must have " + std::to_string(n) +
                                " fields, got " + std::to_string(store.size()));
  return store.data();
}

py::dict region_dict(const RegionSettings& r) {
  return py::dict("k_s"_a = r.k_s, "k_d"_a = r.k_d, "k_b"_a = r.k_b, "rest_scale"_a = r.rest_scale,
                  "muscle_gain"_a = r.muscle_gain);
}

void set_region_fields(RegionSettings& r, const py::dict& kw, const std::string& name) {
  for (auto [k, v] : kw) {
    const std::string key = py::str(k);
    const double x = py::cast<double>(v);
    if (key == "k_s")
      r.k_s = x;
    else if (key == "k_d")
      r.k_d = x;
    else if (key == "k_b")
      r.k_b = x;
    else if (key == "rest_scale")
      r.rest_scale = x;
    else if (key == "muscle_gain")
      r.muscle_gain = x;
    else
      throw std::invalid_argument("region '" + name + "': unknown parameter '" + key +
                                  "' (k_s, k_d, k_b, rest_scale, muscle_gain)");
  }
}

// The flat scalar settings, by name, for to_dict/from_dict.
struct Field {
  const char* name;
  double RigSettings::*d = nullptr;
  int RigSettings::*i = nullptr;
  bool RigSettings::*b = nullptr;
};
const Field kFields[] = {{"data_weight", &RigSettings::data_weight},
                         {"max_iterations", nullptr, &RigSettings::max_iterations},
                         {"anderson_window", nullptr, &RigSettings::anderson_window},
                         {"tolerance", &RigSettings::tolerance},
                         {"free_radius", &RigSettings::free_radius},
                         {"skin_solve", nullptr, nullptr, &RigSettings::skin_solve},
                         {"faps_from_neutral", nullptr, nullptr, &RigSettings::faps_from_neutral},
                         {"fold_rounds", nullptr, &RigSettings::fold_rounds},
                         {"fold_rings", nullptr, &RigSettings::fold_rings},
                         {"fold_locality", &RigSettings::fold_locality},
                         {"fold_saturation_steps", nullptr, &RigSettings::fold_saturation_steps}};

#define FM_MUSCLE_FIELDS(X) \
  X(zone_angle)             \
  X(lever)                  \
  X(spread)                 \
  X(lip_radius)             \
  X(chin_radius)            \
  X(brow_radius)            \
  X(cheek_radius)           \
  X(nose_radius)            \
  X(ear_radius)             \
  X(midline_band) X(paired_band) X(region_fade) X(wide_scale) X(lip_split) X(paired_reach)
#define FM_DPA_FIELDS(X) \
  X(jaw_cheek_falloff)   \
  X(jaw_neck_falloff) X(eyelid_reach) X(upper_lid_crease) X(lower_lid_crease) X(neck_falloff)

py::dict settings_to_dict(const RigSettings& s) {
  py::dict d, regions, muscles, dpa;
  for (int i = 0; i < kNumRegions; ++i) regions[kRegionNames[i]] = region_dict(s.regions[i]);
  d["regions"] = regions;
  for (const Field& f : kFields) {
    if (f.d) d[f.name] = s.*(f.d);
    if (f.i) d[f.name] = s.*(f.i);
    if (f.b) d[f.name] = s.*(f.b);
  }
#define X(n) muscles[#n] = s.muscles.n;
  FM_MUSCLE_FIELDS(X)
#undef X
  muscles["ring"] = s.muscles.ring;
  muscles["push_insertions"] = s.muscles.push_insertions;
#define X(n) dpa[#n] = s.dpa.n;
  FM_DPA_FIELDS(X)
#undef X
  const auto& p = s.dpa.jaw_pivot;
  dpa["jaw_pivot"] =
      std::isfinite(p[0]) ? py::object(py::make_tuple(p[0], p[1], p[2])) : py::none();
  d["muscles"] = muscles;
  d["dpa"] = dpa;
  return d;
}

RigSettings settings_from_dict(const py::dict& d) {
  RigSettings s;
  for (auto [k, v] : d) {
    const std::string key = py::str(k);
    if (key == "regions") {
      for (auto [rk, rv] : py::cast<py::dict>(v)) {
        const std::string name = py::str(rk);
        set_region_fields(s.regions[RigSettings::region_index(name)], py::cast<py::dict>(rv), name);
      }
      continue;
    }
    if (key == "muscles") {
      for (auto [mk, mv] : py::cast<py::dict>(v)) {
        const std::string n = py::str(mk);
        bool found = false;
#define X(f) \
  if (n == #f) s.muscles.f = py::cast<double>(mv), found = true;
        FM_MUSCLE_FIELDS(X)
#undef X
        if (n == "ring") s.muscles.ring = py::cast<int>(mv), found = true;
        if (n == "push_insertions") s.muscles.push_insertions = py::cast<int>(mv), found = true;
        if (!found) throw std::invalid_argument("RigSettings: unknown muscles setting '" + n + "'");
      }
      continue;
    }
    if (key == "dpa") {
      for (auto [mk, mv] : py::cast<py::dict>(v)) {
        const std::string n = py::str(mk);
        bool found = false;
#define X(f) \
  if (n == #f) s.dpa.f = py::cast<double>(mv), found = true;
        FM_DPA_FIELDS(X)
#undef X
        if (n == "jaw_pivot") {
          found = true;
          if (!mv.is_none()) {
            const Vec3 p = to_vec3(mv, "dpa.jaw_pivot");
            s.dpa.jaw_pivot = {p.x(), p.y(), p.z()};
          }
        }
        if (!found) throw std::invalid_argument("RigSettings: unknown dpa setting '" + n + "'");
      }
      continue;
    }
    bool found = false;
    for (const Field& f : kFields)
      if (key == f.name) {
        if (f.d) s.*(f.d) = py::cast<double>(v);
        if (f.i) s.*(f.i) = py::cast<int>(v);
        if (f.b) s.*(f.b) = py::cast<bool>(v);
        found = true;
      }
    if (!found) throw std::invalid_argument("RigSettings: unknown setting '" + key + "'");
  }
  s.validate();
  return s;
}

py::dict muscle_dict(const Muscle& m) {
  return py::dict("fap"_a = m.fap, "v1"_a = py::make_tuple(m.v1.x(), m.v1.y(), m.v1.z()),
                  "v2"_a = py::make_tuple(m.v2.x(), m.v2.y(), m.v2.z()), "phi"_a = m.phi,
                  "rs"_a = m.rs, "rf"_a = m.rf, "k"_a = m.k, "gain"_a = m.gain);
}

void set_muscles(FaceRig& rig, const py::list& list) {
  std::vector<Muscle> ms = rig.muscles();
  if (list.size() != ms.size())
    throw std::invalid_argument("muscles: got " + std::to_string(list.size()) +
                                " entries, the rig has " + std::to_string(ms.size()));
  for (size_t i = 0; i < ms.size(); ++i) {
    py::dict d = py::cast<py::dict>(list[i]);
    Muscle& m = ms[i];
    const std::string who = "muscle " + std::to_string(i);
    if (d.contains("fap")) m.fap = py::cast<int>(d["fap"]);
    if (d.contains("v1")) m.v1 = to_vec3(d["v1"], who + " v1");
    if (d.contains("v2")) m.v2 = to_vec3(d["v2"], who + " v2");
    if (d.contains("phi")) m.phi = py::cast<double>(d["phi"]);
    if (d.contains("rs")) m.rs = py::cast<double>(d["rs"]);
    if (d.contains("rf")) m.rf = py::cast<double>(d["rf"]);
    if (d.contains("gain")) m.gain = py::cast<double>(d["gain"]);
  }
  py::gil_scoped_release release;
  rig.set_muscles(ms);
}

py::dict outputs(const FaceRig& rig, py::handle owner) {
  py::dict d;
  d["skin"] = view(rig.skin(), owner);
  for (int i = 0; i < rig.part_count(); ++i)
    d[py::str(rig.part_name(i))] = view(rig.part(i), owner);
  return d;
}

std::unique_ptr<FaceRig> make_rig(const py::object& vertices, const py::object& polygons,
                                  const py::dict& feature_points, const py::object& regions,
                                  const py::object& parts, const py::object& settings) {
  MatX3 v = to_matx3(vertices, "vertices");
  auto polys = to_polys(polygons, "skin");
  auto points = to_points(feature_points);
  Eigen::VectorXi reg;
  if (!regions.is_none()) {
    auto a = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(regions);
    if (!a || a.ndim() != 1)
      throw std::invalid_argument("regions must be an (n,) array of region ids");
    reg = Eigen::Map<const Eigen::VectorXi>(a.data(), a.shape(0));
  }
  std::vector<RigPart> ps;
  if (!parts.is_none()) {
    for (auto [k, val] : py::cast<py::dict>(parts)) {
      RigPart p;
      p.name = py::str(k);
      py::tuple t = py::cast<py::tuple>(val);
      if (t.size() != 2)
        throw std::invalid_argument("part '" + p.name + "' must be (vertices, polygons)");
      p.rest = to_matx3(t[0], "part '" + p.name + "' vertices");
      p.polys = t[1].is_none() ? std::vector<std::vector<int>>{}
                               : to_polys(t[1], "part '" + p.name + "'");
      ps.push_back(std::move(p));
    }
  }
  RigSettings s = settings.is_none() ? RigSettings{} : py::cast<RigSettings>(settings);
  py::gil_scoped_release release;
  return std::make_unique<FaceRig>(v, std::move(polys), points, reg, std::move(ps), s);
}

// What a reimplementation of a frame (native/bench's numpy and scipy peers) needs of the core's
// own constants, so that it reads them instead of copying them.
void bind_frame_constants(py::module_& m) {
  m.def("wide_blend", &wide_blend, "amount"_a, "radius"_a,
        "Share (0..1) of a FAP's wide field at a displacement `amount` for a field of radius R");
  m.attr("COUPLING_DAMPING") = FapCoupling{}.damping;
  m.attr("COUPLING_MAX_SCALE") = FapCoupling{}.max_scale;
  // Which kernel the skin's global step runs on this CPU (both give the same bits).
  m.attr("SOLVE_KERNEL") = skin::Ldlt3::wide_supported() ? "wide (AVX2)" : "portable";
}

}  // namespace

void bind_rig(py::module_& m) {
  bind_frame_constants(m);
  py::list regions;
  for (const char* n : kRegionNames) regions.append(n);
  m.attr("REGIONS") = regions;
  m.attr("PARTS") = py::tuple(py::cast(part_names()));
  m.def(
      "check_polygons",
      [](const py::object& polygons, int n, const std::string& what, bool repeats) {
        auto polys = to_polys(polygons, what);
        check_polygons(polys, n, what.empty() ? what : what + " ", repeats);
        return polys;
      },
      "polygons"_a, "n"_a, "what"_a = "", "repeats"_a = false,
      "The polygons as lists of ints, checked as the rig checks them: ValueError naming the\n"
      "first with fewer than 3 corners, a vertex outside 0..n-1 or (unless repeats) a vertex used\n"
      "twice. what: what they are, for the message (e.g. 'skin').");

  py::class_<RegionSettings>(m, "RegionSettings",
                             "Skin springs and muscle gain of one face region.")
      .def(py::init<>())
      .def_readwrite("k_s", &RegionSettings::k_s, "stretch springs on mesh edges (eq. 4)")
      .def_readwrite("k_d", &RegionSettings::k_d, "anti-distortion on quad diagonals (eq. 5)")
      .def_readwrite("k_b", &RegionSettings::k_b, "anti-bending along virtual threads (eq. 6)")
      .def_readwrite("rest_scale", &RegionSettings::rest_scale,
                     "rest length = neutral length * rest_scale")
      .def_readwrite("muscle_gain", &RegionSettings::muscle_gain,
                     "scales muscle pull on this region's skin (feature points still land exactly)")
      .def("to_dict", &region_dict)
      .def("__repr__", [](const RegionSettings& r) {
        return "RegionSettings(" + py::str(region_dict(r)).cast<std::string>() + ")";
      });

  py::class_<MuscleSettings>(m, "MuscleSettings", "Shape of the subdivided muscle vectors.")
      .def(py::init<>())
#define X(n) .def_readwrite(#n, &MuscleSettings::n)
          FM_MUSCLE_FIELDS(X)
#undef X
      .def_readwrite("ring", &MuscleSettings::ring)
      .def_readwrite("push_insertions", &MuscleSettings::push_insertions);

  py::class_<DpaSettings>(m, "DpaSettings", "Jaw, eyelid and head settings of the DPA.")
      .def(py::init<>())
#define X(n) .def_readwrite(#n, &DpaSettings::n)
          FM_DPA_FIELDS(X)
#undef X
      .def_property(
          "jaw_pivot",
          [](const DpaSettings& s) -> py::object {
            if (!std::isfinite(s.jaw_pivot[0])) return py::none();
            return py::make_tuple(s.jaw_pivot[0], s.jaw_pivot[1], s.jaw_pivot[2]);
          },
          [](DpaSettings& s, const py::object& p) {
            if (p.is_none()) {
              s.jaw_pivot = DpaSettings{}.jaw_pivot;
              return;
            }
            const Vec3 v = to_vec3(p, "jaw_pivot");
            s.jaw_pivot = {v.x(), v.y(), v.z()};
          },
          "jaw pivot (x, y, z), or None to estimate it from the feature points");

  py::class_<RigSettings>(m, "RigSettings",
                          "Everything tunable on a FaceRig: per-region skin and muscle gain\n"
                          "(regions[name]), muscle shapes (muscles), DPA (dpa), solver settings.")
      .def(py::init<>())
      .def_property_readonly(
          "regions",
          [](py::object self) {
            RigSettings& s = self.cast<RigSettings&>();
            py::dict d;
            for (int i = 0; i < kNumRegions; ++i)
              d[kRegionNames[i]] =
                  py::cast(&s.regions[i], py::return_value_policy::reference_internal, self);
            return d;
          },
          "dict region name -> RegionSettings (live: edits change these settings)")
      .def(
          "set_region",
          [](RigSettings& s, const std::string& name, py::kwargs kw) {
            set_region_fields(s.regions[RigSettings::region_index(name)], kw, name);
          },
          "name"_a, "set_region(name, k_s=.., k_d=.., k_b=.., rest_scale=.., muscle_gain=..)")
      .def_readwrite("muscles", &RigSettings::muscles)
      .def_readwrite("dpa", &RigSettings::dpa)
      .def_readwrite("data_weight", &RigSettings::data_weight,
                     "pull of muscle-driven skin toward the muscles' target")
      .def_readwrite("max_iterations", &RigSettings::max_iterations,
                     "local/global iterations per frame at most")
      .def_readwrite("anderson_window", &RigSettings::anderson_window,
                     "Anderson acceleration: each step extrapolated from the last this many\n"
                     "(one raising the energy replaced by the plain step); 0: plain iteration")
      .def_readwrite("tolerance", &RigSettings::tolerance,
                     "a frame stops when the largest vertex step falls below this x the\n"
                     "rest bounding-box diagonal")
      .def_readwrite("free_radius", &RigSettings::free_radius,
                     "solve skin within this surface distance (x bbox diagonal) of driven skin")
      .def_readwrite("skin_solve", &RigSettings::skin_solve,
                     "False: muscle and DPA targets without the skin energy")
      .def_readwrite("faps_from_neutral", &RigSettings::faps_from_neutral,
                     "True: a FAP sent gives its point's displacement from the neutral face (the\n"
                     "standard's definition), the jaw's carry of the lower lip taken off; False:\n"
                     "FAPs add to the jaw's motion, as Xface's player does")
      .def_readwrite("fold_rounds", &RigSettings::fold_rounds,
                     "fold relaxation rounds per frame (0: only count folded polygons)")
      .def_readwrite("fold_rings", &RigSettings::fold_rings,
                     "rings around folded polygons smoothed in the first relaxation round")
      .def_readwrite("fold_locality", &RigSettings::fold_locality,
                     "past this fraction of a FAP's range, relaxation may move still skin")
      .def_readwrite("fold_saturation_steps", &RigSettings::fold_saturation_steps,
                     "past fold_locality, a FAP saturates at the largest value that alone folds\n"
                     "nothing, found once per rig in this many bisection steps (0: off)")
      .def("to_dict", &settings_to_dict)
      .def_static("from_dict", &settings_from_dict, "d"_a)
      .def("validate", &RigSettings::validate);

  py::class_<FaceRig>(
      m, "FaceRig", "A face rigged once (muscles, DPA, factored skin solver), evaluated per frame.")
      .def(py::init(&make_rig), "vertices"_a, "polygons"_a, "feature_points"_a,
           "regions"_a = py::none(), "parts"_a = py::none(), "settings"_a = py::none(),
           "vertices (N,3) float64 Blender axes; polygons: lists of vertex indices;\n"
           "feature_points: FDP id -> skin vertex index or (x, y, z); regions (N,) int ids or\n"
           "None (derived); parts: name -> (verts (M,3), polygons), names from PARTS;\n"
           "settings: RigSettings or None.")
      .def(
          "evaluate",
          [](py::object self, const py::object& faps, const py::object& viseme,
             const py::object& expression, bool copy) {
            FaceRig& rig = self.cast<FaceRig&>();
            std::vector<double> f = py::cast<std::vector<double>>(faps);
            if (f.size() != static_cast<size_t>(kNumFaps))
              throw std::invalid_argument("faps must have 68 values (FAP i+1 at index i), got " +
                                          std::to_string(f.size()));
            std::vector<double> vs, es;
            const double* v = optional_fields(viseme, kVisemeFields, vs, "viseme");
            const double* e = optional_fields(expression, kExpressionFields, es, "expression");
            if (!copy) {
              {
                py::gil_scoped_release release;
                rig.evaluate(f.data(), v, e);
              }
              return outputs(rig, self);
            }
            py::dict d;
            Array skin({static_cast<py::ssize_t>(rig.vertex_count()), py::ssize_t(3)});
            d["skin"] = skin;
            std::vector<double*> ptrs;
            for (int i = 0; i < rig.part_count(); ++i) {
              Array a({static_cast<py::ssize_t>(rig.part_vertex_count(i)), py::ssize_t(3)});
              ptrs.push_back(a.mutable_data());
              d[py::str(rig.part_name(i))] = a;
            }
            double* s = skin.mutable_data();
            {
              py::gil_scoped_release release;
              rig.evaluate_into(f.data(), v, e, s, ptrs);
            }
            return d;
          },
          "faps"_a, "viseme"_a = py::none(), "expression"_a = py::none(), "copy"_a = false,
          "One frame -> dict name -> (n, 3) positions ('skin' and each part). copy=False:\n"
          "read-only views of the rig's buffers, which the rig's next evaluate (from any\n"
          "thread) overwrites: one thread at a time per rig. copy=True: arrays of their own,\n"
          "copied under the rig's lock, safe while other threads evaluate the same rig.")
      .def(
          "evaluate_track",
          [](FaceRig& rig, const FapTrack& track) {
            Array out({static_cast<py::ssize_t>(track.frames),
                       static_cast<py::ssize_t>(rig.vertex_count()), py::ssize_t(3)});
            double* p = out.mutable_data();
            {
              py::gil_scoped_release release;
              rig.evaluate_track(track, p, {});
            }
            return out;
          },
          "track"_a,
          "All frames in order, each warm-started from the previous one -> (frames, N, 3) skin.")
      .def(
          "evaluate_track_parts",
          [](FaceRig& rig, const FapTrack& track) {
            Array skin({static_cast<py::ssize_t>(track.frames),
                        static_cast<py::ssize_t>(rig.vertex_count()), py::ssize_t(3)});
            std::vector<Array> parts;
            std::vector<double*> ptrs;
            for (int i = 0; i < rig.part_count(); ++i) {
              parts.emplace_back(std::vector<py::ssize_t>{
                  track.frames, static_cast<py::ssize_t>(rig.part_vertex_count(i)), 3});
              ptrs.push_back(parts.back().mutable_data());
            }
            double* s = skin.mutable_data();
            {
              py::gil_scoped_release release;
              rig.evaluate_track(track, s, ptrs);
            }
            py::dict d;
            d["skin"] = skin;
            for (int i = 0; i < rig.part_count(); ++i) d[py::str(rig.part_name(i))] = parts[i];
            return d;
          },
          "track"_a,
          "Like evaluate_track, for the skin and every part: dict name -> (frames, n, 3).")
      .def_property_readonly("fapu",
                             [](const FaceRig& r) {
                               const FapuValues& f = r.fapu();
                               return py::dict("MNS"_a = f.MNS, "MW"_a = f.MW, "ES"_a = f.ES,
                                               "ENS"_a = f.ENS, "IRISD"_a = f.IRISD, "AU"_a = f.AU);
                             })
      .def_property_readonly("unsupported_faps", &FaceRig::unsupported,
                             "dict FAP number -> why this rig cannot show it")
      .def_property(
          "muscles",
          [](const FaceRig& r) {
            std::vector<Muscle> muscles;
            {
              py::gil_scoped_release release;  // waits while another thread evaluates
              muscles = r.muscles();
            }
            py::list l;
            for (const Muscle& m : muscles) l.append(muscle_dict(m));
            return l;
          },
          &set_muscles,
          "list of dicts fap, v1, v2, phi, rs, rf, k, gain; assign an edited list (same\n"
          "order) to change phi, rs, rf, gain, v1, v2: k is renormalised per FAP")
      .def("set_muscles", &set_muscles, "muscles"_a)
      .def(
          "fold_limit",
          [](FaceRig& r, int fap, bool positive) -> py::object {
            double v;
            {
              py::gil_scoped_release release;
              v = r.fold_limit(fap, positive);
            }
            if (std::isinf(v)) return py::none();
            return py::float_(positive ? v : -v);
          },
          "fap"_a, "positive"_a = true,
          "the value (FAPU) past which this FAP saturates on the positive or negative side of\n"
          "its range: where it alone would start to fold the skin, at most the range end;\n"
          "None if it never does (found on first use: a few solves)")
      .def(
          "jaw_relative",
          [](FaceRig& r, const py::array_t<double, py::array::c_style | py::array::forcecast>& f) {
            if (f.ndim() != 2 || f.shape(1) != kNumFaps)
              throw std::invalid_argument("jaw_relative: values must be (frames, 68)");
            py::array_t<double> out({f.shape(0), static_cast<py::ssize_t>(kNumFaps)});
            const double* in = f.data();
            double* o = out.mutable_data();
            {
              py::gil_scoped_release release;
              for (py::ssize_t i = 0; i < f.shape(0); ++i)
                r.jaw_relative(in + i * kNumFaps, o + i * kNumFaps);
            }
            return out;
          },
          "values"_a,
          "(frames, 68) low-level values as the muscle fields get them: each FAP sent on skin\n"
          "the jaw carries less the jaw's carry (faps_from_neutral); a linear mix of one-FAP\n"
          "shapes is weighted by these")
      .def_property_readonly(
          "last_report",
          [](const FaceRig& r) {
            FaceRig::FrameReport last;
            {
              py::gil_scoped_release release;  // waits while another thread evaluates
              last = r.last_frame();
            }
            const SolveReport& rep = last.solve;
            const FoldReport& folds = last.folds;
            return py::dict("iterations"_a = rep.iterations, "energy"_a = rep.energy,
                            "anderson_rejected"_a = rep.anderson_rejected,
                            "folds_found"_a = folds.found, "folds_left"_a = folds.left,
                            "fold_rounds"_a = folds.rounds, "saturation"_a = folds.saturation,
                            "saturated_faps"_a = last.saturated);
          })
      .def_property(
          "jaw_pivot",
          [](const FaceRig& r) {
            Vec3 p;
            {
              py::gil_scoped_release release;
              p = r.jaw_pivot();
            }
            return py::make_tuple(p.x(), p.y(), p.z());
          },
          [](FaceRig& r, const py::object& p) { r.set_jaw_pivot(to_vec3(p, "jaw_pivot")); })
      .def("set_jaw_pivot",
           [](FaceRig& r, const py::object& p) { r.set_jaw_pivot(to_vec3(p, "jaw_pivot")); })
      .def_property_readonly("eye_centers",
                             [](const FaceRig& r) {
                               std::map<std::string, Vec3> centers;
                               {
                                 py::gil_scoped_release release;
                                 centers = r.eye_centers();
                               }
                               py::dict d;
                               for (const auto& [k, c] : centers)
                                 d[py::str(k)] = py::make_tuple(c.x(), c.y(), c.z());
                               return d;
                             })
      .def(
          "set_eye_center",
          [](FaceRig& r, const std::string& part, const py::object& p) {
            r.set_eye_center(part, to_vec3(p, "eye center"));
          },
          "part"_a, "center"_a,
          "Move the centre eyeball_l/eyeball_r turns about and its lids slide about (x, y, z)")
      .def_property_readonly("vertex_count", &FaceRig::vertex_count);
}

}  // namespace fapmuscle::bind
