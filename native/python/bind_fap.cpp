// Bindings of the FAP layer: FapTrack with numpy views, decoder, encoder, resampling, FAPU, .fdp.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cerrno>
#include <cstring>

#include "bindings.h"
#include "fap/fap_decode.h"
#include "fap/fap_encode.h"
#include "fap/fap_resample.h"
#include "fap/fap_track_check.h"
#include "fap/fapu.h"
#include "fap/fdp_reader.h"

namespace py = pybind11;
using namespace py::literals;

namespace fapmuscle::bind {
namespace {

PyObject* g_format_error = nullptr;  // the Python class FapFormatError (a ValueError)

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const FapFormatError& e) {
    py::object cls = py::reinterpret_borrow<py::object>(g_format_error);
    py::object exc = cls(e.what());
    exc.attr("file") = e.file();
    exc.attr("line") = e.line();
    exc.attr("reason") = e.reason();
    PyErr_SetObject(g_format_error, exc.ptr());
  } catch (const FapIoError& e) {
    PyObject* type = e.error_number() == ENOENT ? PyExc_FileNotFoundError : PyExc_OSError;
    py::object exc = py::reinterpret_borrow<py::object>(type)(
        e.error_number(), e.error_number() ? std::strerror(e.error_number()) : e.what(), e.path());
    PyErr_SetObject(type, exc.ptr());
  }
}

template <typename T>
py::array view(py::object self, std::vector<T>& data, int frames, int cols, const char* dtype) {
  std::vector<py::ssize_t> shape{frames, cols}, strides{cols * py::ssize_t(sizeof(T)), sizeof(T)};
  if (cols == 0) shape = {frames}, strides = {sizeof(T)};
  return py::array(py::dtype(dtype), shape, strides, data.data(), self);
}

template <typename T>
void assign(std::vector<T>& dst, py::handle src, int frames, int cols, const char* field) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(src);
  if (!a) throw std::invalid_argument(std::string(field) + ": expected an array");
  bool ok = cols ? (a.ndim() == 2 && a.shape(0) == frames && a.shape(1) == cols)
                 : (a.ndim() == 1 && a.shape(0) == frames);
  if (!ok) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i)
      shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw std::invalid_argument(std::string(field) + " has shape " + shape + "), expected (" +
                                std::to_string(frames) +
                                (cols ? ", " + std::to_string(cols) : ",") + ")");
  }
  dst.assign(a.data(), a.data() + a.size());
}

FapTrack make_track(double fps, py::handle values, py::handle mask, py::handle viseme,
                    py::handle expression, std::string version, std::string name,
                    py::handle frame_numbers) {
  auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!v || v.ndim() != 2 || v.shape(1) != kNumFaps)
    throw std::invalid_argument("values: expected an array of shape (frames, 68)");
  FapTrack t;
  t.fps = fps;
  t.version = std::move(version);
  t.name = std::move(name);
  t.resize(static_cast<int>(v.shape(0)));
  assign(t.values, values, t.frames, kNumFaps, "values");
  if (!viseme.is_none()) assign(t.viseme, viseme, t.frames, kVisemeFields, "viseme");
  if (!expression.is_none())
    assign(t.expression, expression, t.frames, kExpressionFields, "expression");
  if (mask.is_none()) {
    // Every low-level FAP in every frame; FAP 1/2 when their sub-fields were given.
    for (int f = 0; f < t.frames; ++f) {
      std::uint8_t* m = &t.mask[static_cast<size_t>(f) * kNumFaps];
      std::fill(m + 2, m + kNumFaps, 1);
      m[0] = !viseme.is_none();
      m[1] = !expression.is_none();
    }
  } else {
    auto a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(mask);
    std::vector<std::uint8_t> m;
    if (!a) throw std::invalid_argument("mask: expected an array");
    assign(m, py::array_t<std::uint8_t>(a), t.frames, kNumFaps, "mask");
    t.mask = std::move(m);
  }
  if (!frame_numbers.is_none())
    assign(t.frame_numbers, frame_numbers, t.frames, 0, "frame_numbers");
  check_track_values(t);
  return t;
}

DecodeOptions options(bool fill_pairs, bool fill_mirror, bool strict_frames) {
  DecodeOptions o;
  o.fill_pairs = fill_pairs;
  o.fill_mirror = fill_mirror;
  o.strict_frame_count = strict_frames;
  return o;
}

bool tracks_equal(const FapTrack& a, const FapTrack& b) {
  return a.version == b.version && a.name == b.name && a.fps == b.fps && a.frames == b.frames &&
         a.values == b.values && a.mask == b.mask && a.viseme == b.viseme &&
         a.expression == b.expression && a.frame_numbers == b.frame_numbers;
}

py::dict fapu_dict(const FapuValues& f) {
  return py::dict("MNS"_a = f.MNS, "MW"_a = f.MW, "ES"_a = f.ES, "ENS"_a = f.ENS,
                  "IRISD"_a = f.IRISD, "AU"_a = f.AU);
}

}  // namespace

void bind_fap(py::module_& m) {
  static py::exception<FapFormatError> fmt(m, "FapFormatError", PyExc_ValueError);
  g_format_error = fmt.ptr();
  fmt.doc() =
      "A malformed .fap/.fdp file: str() is 'file:line: reason'; attributes file, line, reason.";
  py::register_exception_translator(&translate);

  py::class_<FapTrack>(m, "FapTrack",
                       "A decoded FAP stream. values (frames, 68) float64: column i is FAP i+1 in "
                       "FAPU (columns 0, 1 unused);\nmask (frames, 68) bool: transmitted in that "
                       "frame; viseme (frames, 3): select1, select2, blend;\nexpression (frames, "
                       "4): select1, intensity1, select2, intensity2 (0..63); frame_numbers.\nThe "
                       "arrays are views of the track's own storage.")
      .def(py::init(&make_track), "fps"_a, "values"_a, "mask"_a = py::none(),
           "viseme"_a = py::none(), "expression"_a = py::none(), "version"_a = "2.1",
           "name"_a = "track", "frame_numbers"_a = py::none(),
           "Builds a track; mask=None transmits every low-level FAP in every frame (and FAP 1/2 "
           "when viseme/expression are given). Raises ValueError on bad shapes or values.")
      .def_property(
          "version", [](const FapTrack& t) { return t.version; },
          [](FapTrack& t, std::string v) {
            if (v != "2.0" && v != "2.1")
              throw std::invalid_argument("version must be \"2.0\" or \"2.1\", not \"" + v + "\"");
            t.version = std::move(v);
          })
      .def_readwrite("name", &FapTrack::name)
      .def_property(
          "fps", [](const FapTrack& t) { return t.fps; },
          [](FapTrack& t, double fps) {
            if (!(fps > 0) || !std::isfinite(fps))
              throw std::invalid_argument("fps must be a positive number");
            t.fps = fps;
          })
      .def_readonly("frames", &FapTrack::frames)
      .def_property(
          "values",
          [](py::object self) {
            auto& t = self.cast<FapTrack&>();
            return view(self, t.values, t.frames, kNumFaps, "float64");
          },
          [](FapTrack& t, py::handle a) { assign(t.values, a, t.frames, kNumFaps, "values"); })
      .def_property(
          "mask",
          [](py::object self) {
            auto& t = self.cast<FapTrack&>();
            return view(self, t.mask, t.frames, kNumFaps, "bool");
          },
          [](FapTrack& t, py::handle a) {
            auto b = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(a);
            if (!b) throw std::invalid_argument("mask: expected an array");
            assign(t.mask, py::array_t<std::uint8_t>(b), t.frames, kNumFaps, "mask");
          })
      .def_property(
          "viseme",
          [](py::object self) {
            auto& t = self.cast<FapTrack&>();
            return view(self, t.viseme, t.frames, kVisemeFields, "float64");
          },
          [](FapTrack& t, py::handle a) { assign(t.viseme, a, t.frames, kVisemeFields, "viseme"); })
      .def_property(
          "expression",
          [](py::object self) {
            auto& t = self.cast<FapTrack&>();
            return view(self, t.expression, t.frames, kExpressionFields, "float64");
          },
          [](FapTrack& t, py::handle a) {
            assign(t.expression, a, t.frames, kExpressionFields, "expression");
          })
      .def_property(
          "frame_numbers",
          [](py::object self) {
            auto& t = self.cast<FapTrack&>();
            return view(self, t.frame_numbers, t.frames, 0, "int64");
          },
          [](FapTrack& t, py::handle a) {
            assign(t.frame_numbers, a, t.frames, 0, "frame_numbers");
          })
      .def(
          "resample",
          [](const FapTrack& t, double fps) {
            py::gil_scoped_release nogil;
            return resample(t, fps);
          },
          "fps"_a,
          "The track at another frame rate: low-level values, viseme blend and expression "
          "intensities\ninterpolated linearly, viseme/expression selects from the nearest frame.")
      .def("copy", [](const FapTrack& t) { return FapTrack(t); })
      .def("__len__", [](const FapTrack& t) { return t.frames; })
      .def("__eq__", &tracks_equal, py::is_operator())
      .def("__repr__", [](const FapTrack& t) {
        return "FapTrack(version='" + t.version + "', name='" + t.name +
               "', fps=" + py::repr(py::float_(t.fps)).cast<std::string>() +
               ", frames=" + std::to_string(t.frames) + ")";
      });

  m.def(
      "decode_fap",
      [](const std::string& path, bool fill_pairs, bool fill_mirror, bool strict_frames) {
        py::gil_scoped_release nogil;
        return decode_fap_file(path, options(fill_pairs, fill_mirror, strict_frames));
      },
      "path"_a, "fill_pairs"_a = true, "fill_mirror"_a = false, "strict_frames"_a = true,
      "Decodes an ASCII .fap file. fill_pairs copies inner<->outer lip FAPs a frame gives one "
      "side of\n(as Xface), fill_mirror left<->right ones; strict_frames makes a header frame "
      "count that\ndisagrees with the file an error. Raises FapFormatError 'file:line: reason', "
      "OSError.");
  m.def(
      "decode_fap_text",
      [](std::string_view text, const std::string& name, bool fill_pairs, bool fill_mirror,
         bool strict_frames) {  // a view: str's UTF-8 buffer is used without a copy
        py::gil_scoped_release nogil;
        return decode_fap_text(text, name, options(fill_pairs, fill_mirror, strict_frames));
      },
      "text"_a, "name"_a = "<text>", "fill_pairs"_a = true, "fill_mirror"_a = false,
      "strict_frames"_a = true, "Decodes .fap text; `name` is used in error messages.");
  m.def(
      "encode_fap",
      [](const FapTrack& t) {
        std::string s;
        {
          py::gil_scoped_release nogil;
          s = encode_fap(t);
        }
        return s;
      },
      "track"_a, "The track as .fap text (68-token masks, integers where values are whole).");
  m.def(
      "write_fap",
      [](const FapTrack& t, const std::string& path) {
        py::gil_scoped_release nogil;
        write_fap_file(t, path);
      },
      "track"_a, "path"_a, "Writes encode_fap(track) to path.");
  m.def(
      "resample",
      [](const FapTrack& t, double fps) {
        py::gil_scoped_release nogil;
        return resample(t, fps);
      },
      "track"_a, "fps"_a, "track.resample(fps).");
  m.def(
      "fapu_from_points",
      [](const std::map<std::string, std::array<double, 3>>& points) {
        return fapu_dict(fapu_from_points(points));
      },
      "points"_a,
      "FAPU from feature points {'3.5': (x, y, z), ...} in Blender axes: the size of ONE unit "
      "(distance / 1024)\nfor MNS, MW, ES, ENS, IRISD, and AU = 1e-5. Needs 3.1-3.4 (one eye at "
      "least), 3.5, 3.6, 9.15, 2.2, 8.3, 8.4.");
  m.def(
      "read_fdp",
      [](const std::string& path) {
        FdpFile f;
        {
          py::gil_scoped_release nogil;
          f = read_fdp_file(path);
        }
        py::dict fp, by_mesh;
        for (const FdpPoint& p : f.points) {
          if (!by_mesh.contains(p.mesh)) by_mesh[py::str(p.mesh)] = py::dict();
          py::dict d = by_mesh[py::str(p.mesh)];
          if (!d.contains(p.name)) d[py::str(p.name)] = p.index;
          if (p.mesh == f.skin_mesh && !fp.contains(p.name)) fp[py::str(p.name)] = p.index;
        }
        py::list points;
        for (const FdpPoint& p : f.points) {
          py::list infl;
          for (const FdpInfluence& i : p.influences)
            infl.append(py::dict("fap"_a = i.fap, "type"_a = i.type, "weight"_a = i.weight));
          points.append(py::dict("name"_a = p.name, "mesh"_a = p.mesh, "index"_a = p.index,
                                 "indices"_a = p.indices, "influences"_a = infl));
        }
        py::dict fapu0;
        for (const auto& [k, v] : f.fapu0) fapu0[py::str(k)] = v;
        return py::dict("version"_a = f.version, "fapu"_a = fapu_dict(f.fapu), "fapu0"_a = fapu0,
                        "skin_mesh"_a = f.skin_mesh, "feature_points"_a = fp,
                        "feature_points_by_mesh"_a = by_mesh, "points"_a = points,
                        "translation"_a = f.translation, "rotation"_a = f.rotation);
      },
      "path"_a,
      "Reads Xface's .fdp XML: fapu (size of one unit, distance / 1024; AU 1e-5), fapu0 (the "
      "file's\ndistances), feature_points (FDP id -> vertex index on skin_mesh, the mesh most "
      "points lie on),\nfeature_points_by_mesh, points (every <fdp>: name, mesh, index, indices, "
      "influences with\n1-based FAP numbers), translation (x, y, z), rotation (angle, x, y, z). "
      "Raises FapFormatError.");
}

}  // namespace fapmuscle::bind
