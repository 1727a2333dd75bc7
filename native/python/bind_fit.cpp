// Bindings of the non-rigid fit (fit/nonrigid_fit.h): the template registration that places the
// feature points. numpy in, numpy out; the GIL is released while it computes.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "bindings.h"
#include "fit/nonrigid_fit.h"

namespace py = pybind11;

namespace fapmuscle::bind {
namespace {

template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

RowPoints points_of(CArray<double> a, const char* what) {
  const py::buffer_info b = a.request();
  if (b.ndim != 2 || b.shape[1] != 3)
    throw py::value_error(std::string(what) + ": expected an (n, 3) array");
  return Eigen::Map<const RowPoints>(static_cast<const double*>(b.ptr), b.shape[0], 3);
}

// Each setting by name, so Python reads the defaults from here and sets any of them.
template <typename F>
void for_each_setting(NonrigidFitSettings& s, F&& f) {
  f("similarity_iterations", s.similarity_iterations);
  f("stiffness_start", s.stiffness_start);
  f("stiffness_end", s.stiffness_end);
  f("stiffness_steps", s.stiffness_steps);
  f("iterations_per_step", s.iterations_per_step);
  f("reject_distance_start", s.reject_distance_start);
  f("reject_distance_end", s.reject_distance_end);
  f("reject_angle_deg", s.reject_angle_deg);
  f("landmark_weight_start", s.landmark_weight_start);
  f("landmark_weight_end", s.landmark_weight_end);
  f("max_scale", s.max_scale);
  f("rim_weight", s.rim_weight);
}

NonrigidFitSettings settings_from(const py::dict& given) {
  NonrigidFitSettings s;
  py::dict left = given.attr("copy")();
  for_each_setting(s, [&](const char* name, auto& value) {
    if (!left.contains(name)) return;
    value = left[name].cast<std::decay_t<decltype(value)>>();
    left.attr("pop")(name);
  });
  if (py::len(left))
    throw py::value_error("fit settings: unknown setting " +
                          py::str(py::list(left.attr("keys")())[0]).cast<std::string>());
  return s;
}

class NonrigidFit {
 public:
  NonrigidFit(CArray<double> tv, std::vector<std::vector<int>> tp, CArray<double> gv,
              std::vector<std::vector<int>> gp, std::vector<bool> mask, const py::dict& settings) {
    const RowPoints t = points_of(tv, "template vertices"), g = points_of(gv, "target vertices");
    const NonrigidFitSettings s = settings_from(settings);
    std::vector<char> m(mask.begin(), mask.end());
    py::gil_scoped_release release;
    nonrigid_fit_precomputation(t, tp, m, g, gp, s, data_);
  }

  py::dict solve(const std::vector<py::tuple>& landmarks, const py::object& start) const {
    return run(landmarks, start, false);
  }
  py::dict align(const std::vector<py::tuple>& landmarks, const py::object& start) const {
    return run(landmarks, start, true);
  }

 private:
  py::dict run(const std::vector<py::tuple>& landmarks, const py::object& start_given,
               bool similarity_only) const {
    RowPoints start;
    if (!start_given.is_none()) start = points_of(start_given.cast<CArray<double>>(), "fit start");
    const RowPoints* from = start_given.is_none() ? nullptr : &start;
    std::vector<FitLandmark> lms;
    for (const py::tuple& l : landmarks) {
      if (l.size() != 4)
        throw py::value_error("fit landmark: expected (template vertex, (x, y, z), weight, fixed)");
      FitLandmark f;
      f.vertex = l[0].cast<int>();
      const auto co = l[1].cast<std::vector<double>>();
      if (co.size() != 3) throw py::value_error("fit landmark: the target needs 3 coordinates");
      f.target = Eigen::Vector3d(co[0], co[1], co[2]);
      f.weight = l[2].cast<double>();
      f.fixed = l[3].cast<bool>();
      lms.push_back(f);
    }
    NonrigidFitReport report;
    RowPoints x;
    {
      py::gil_scoped_release release;
      x = similarity_only ? similarity_fit(data_, lms, report, from)
                          : nonrigid_fit_solve(data_, lms, report, from);
    }
    py::array_t<double> out({x.rows(), Eigen::Index(3)});
    std::copy(x.data(), x.data() + x.size(), out.mutable_data());
    py::dict d;
    d["vertices"] = out;
    d["residual"] = report.residual;
    d["accepted"] = report.accepted;
    d["coverage"] = report.coverage;
    d["iterations"] = report.iterations;
    d["similarity_scale"] = report.similarity_scale;
    return d;
  }

  NonrigidFitData data_;
};

}  // namespace

void bind_fit(py::module_& m) {
  m.def(
      "nearest_vertices",
      [](CArray<double> points, CArray<double> queries, double max_distance) {
        const RowPoints p = points_of(points, "points"), q = points_of(queries, "queries");
        if (p.rows() == 0) throw py::value_error("nearest_vertices: no points");
        py::array_t<long> index(q.rows());
        py::array_t<double> dist(q.rows());
        long* pi = index.mutable_data();
        double* pd = dist.mutable_data();
        {
          py::gil_scoped_release release;
          // a cell near the points' spacing: the bounding box shared among them
          const double extent = (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm();
          const PointGrid grid(p, std::max(extent / std::cbrt(double(p.rows())), 1e-12));
          for (Eigen::Index k = 0; k < q.rows(); ++k) {
            const int v = grid.nearest(q.row(k).transpose(), max_distance);
            pi[k] = v;
            pd[k] = v < 0 ? std::numeric_limits<double>::infinity() : (p.row(v) - q.row(k)).norm();
          }
        }
        return py::make_tuple(index, dist);
      },
      py::arg("points"), py::arg("queries"),
      py::arg("max_distance") = std::numeric_limits<double>::infinity(),
      "For each query (Q, 3): the index of the nearest of points (P, 3) within max_distance\n"
      "(-1: none) and its distance (inf: none).");
  m.def(
      "fit_settings",
      [] {
        NonrigidFitSettings s;
        py::dict d;
        for_each_setting(s, [&](const char* name, auto& value) { d[name] = value; });
        return d;
      },
      "The non-rigid fit's settings and their defaults (fit/nonrigid_fit.h documents each).");
  py::class_<NonrigidFit>(m, "NonrigidFit",
                          "Registers a template surface onto a target: similarity ICP, then an\n"
                          "as-similar-as-possible ICP with decreasing stiffness.")
      .def(py::init<CArray<double>, std::vector<std::vector<int>>, CArray<double>,
                    std::vector<std::vector<int>>, std::vector<bool>, const py::dict&>(),
           py::arg("template_vertices"), py::arg("template_polygons"), py::arg("target_vertices"),
           py::arg("target_polygons"), py::arg("data_mask") = std::vector<bool>{},
           py::arg("settings") = py::dict())
      .def("solve", &NonrigidFit::solve, py::arg("landmarks") = std::vector<py::tuple>{},
           py::arg("start") = py::none(),
           "landmarks: [(template vertex, (x, y, z), weight, fixed)]; start: (T, 3) positions to\n"
           "begin from (None: the template as given). Returns {vertices (T, 3),\n"
           "residual, accepted, coverage, iterations, similarity_scale}.")
      .def("align", &NonrigidFit::align, py::arg("landmarks") = std::vector<py::tuple>{},
           py::arg("start") = py::none(),
           "The similarity stage alone; returns what solve returns.");
}

}  // namespace fapmuscle::bind
