// Bindings of the bake helpers: the exact bake's SVD basis, the basis bake's mix error, and the
// rigid fit of separate parts. numpy in, numpy out; the GIL is released while they compute.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <string>

#include "bake/rigid_fit.h"
#include "bake/streaming_basis.h"
#include "bake/svd_basis.h"
#include "bake/vertex_error.h"
#include "bindings.h"

namespace py = pybind11;

namespace fapmuscle::bind {
namespace {

template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

// (F, N, 3) or (F, 3N) -> rows F, cols 3N; `what` names the argument in errors.
std::pair<Eigen::Index, Eigen::Index> frames_shape(const py::buffer_info& b, const char* what) {
  if (b.ndim == 3 && b.shape[2] == 3) return {b.shape[0], b.shape[1] * 3};
  if (b.ndim == 2 && b.shape[1] % 3 == 0) return {b.shape[0], b.shape[1]};
  throw py::value_error(std::string(what) + ": expected shape (frames, vertices, 3)");
}

py::array_t<double> as_points(const RowMatrixXd& m, Eigen::Index rows) {
  py::array_t<double> out({rows, m.cols() / 3, Eigen::Index(3)});
  std::copy(m.data(), m.data() + m.size(), out.mutable_data());
  return out;
}

py::dict basis_dict(const SvdBasis& s) {
  py::dict out;
  out["basis"] = as_points(s.basis, s.basis.rows());
  out["coeffs"] = s.coeffs;
  out["singular_values"] = s.singular_values;
  out["rank"] = s.basis.rows();
  out["guaranteed_bound"] = s.guaranteed_bound;
  out["max_error"] = s.max_error;
  out["mean_error"] = s.mean_error;
  out["bound_met"] = s.bound_met;
  out["capped"] = s.capped;
  return out;
}

py::dict error_dict(const VertexError& e) {
  py::dict d;
  d["frame_max"] = e.frame_max;
  d["max"] = e.max;
  d["sum"] = e.sum;
  d["mean"] = e.mean();
  return d;
}

}  // namespace

void bind_bake(py::module_& m) {
  m.def(
      "svd_basis",
      [](CArray<float> displacements, double bound, int max_rank) {
        const py::buffer_info b = displacements.request();
        const auto [rows, cols] = frames_shape(b, "svd_basis displacements");
        Eigen::Map<const RowMatrixXf> d(static_cast<const float*>(b.ptr), rows, cols);
        SvdBasis s;
        {
          py::gil_scoped_release release;
          s = svd_basis(d, bound, max_rank);
        }
        return basis_dict(s);
      },
      py::arg("displacements"), py::arg("bound"), py::arg("max_rank") = 64,
      "Truncated SVD of per-frame displacements (frames, N, 3) (float32) to a per-vertex error\n"
      "bound in mesh units: the smallest rank <= max_rank whose reconstruction coeffs @ basis\n"
      "puts no vertex of any frame further than `bound` from its input. Returns a dict: basis\n"
      "(K, N, 3), coeffs (frames, K) (each column peaks at +1), singular_values, rank,\n"
      "guaranteed_bound (sigma_{K+1}), max_error and mean_error (measured), bound_met.");
  py::class_<StreamingBasis>(m, "StreamingBasis",
                             "The exact bake's basis built while frames are solved, each frame\n"
                             "seen once: bounded memory for a take of any length. Every frame's\n"
                             "error is measured when it is added.")
      .def(py::init([](Eigen::Index vertices, double bound, int max_rank, int chunk_frames) {
             StreamingBasisSettings s;
             s.bound = bound;
             s.max_rank = max_rank;
             s.chunk_frames = chunk_frames;
             return std::make_unique<StreamingBasis>(3 * vertices, s);
           }),
           py::arg("vertices"), py::arg("bound"),
           py::arg("max_rank") = StreamingBasisSettings{}.max_rank,
           py::arg("chunk_frames") = StreamingBasisSettings{}.chunk_frames,
           "vertices N; bound: largest vertex error in mesh units; at most max_rank shapes;\n"
           "chunk_frames analysed together (more: fewer shapes, more memory).")
      .def(
          "add",
          [](StreamingBasis& sb, CArray<float> displacements) {
            const py::buffer_info b = displacements.request();
            const auto [rows, cols] = frames_shape(b, "StreamingBasis.add displacements");
            Eigen::Map<const RowMatrixXf> d(static_cast<const float*>(b.ptr), rows, cols);
            py::gil_scoped_release release;
            sb.add(d);
          },
          py::arg("displacements"), "Frames (k, N, 3) float32 displacements, in take order.")
      .def(
          "finish",
          [](StreamingBasis& sb) {
            SvdBasis s;
            {
              py::gil_scoped_release release;
              s = sb.finish();
            }
            return basis_dict(s);
          },
          "The basis, once: a dict as svd_basis returns (guaranteed_bound = max_error: every\n"
          "frame was measured).")
      .def_property_readonly("frames", &StreamingBasis::frames)
      .def_property_readonly("rank", &StreamingBasis::rank)
      .def_property_readonly("bytes", &StreamingBasis::bytes, "memory the builder holds now");
  m.def(
      "mix_error",
      [](CArray<double> exact, CArray<double> neutral, CArray<double> basis,
         CArray<double> coeffs) {
        const py::buffer_info be = exact.request(), bn = neutral.request(), bb = basis.request(),
                              bc = coeffs.request();
        const auto [f, cols] = frames_shape(be, "mix_error exact");
        if (bn.size != cols) throw py::value_error("mix_error: neutral must be (vertices, 3)");
        if (bc.ndim != 2 || bc.shape[0] != f)
          throw py::value_error("mix_error: coeffs must be (frames, K) with frames = " +
                                std::to_string(f));
        const Eigen::Index k = bc.shape[1];
        if (bb.size != k * cols)
          throw py::value_error("mix_error: basis must be (K, vertices, 3) with K = " +
                                std::to_string(k));
        Eigen::Map<const RowMatrixXd> me(static_cast<const double*>(be.ptr), f, cols);
        Eigen::Map<const Eigen::VectorXd> mn(static_cast<const double*>(bn.ptr), cols);
        Eigen::Map<const RowMatrixXd> mb(static_cast<const double*>(bb.ptr), k, cols);
        Eigen::Map<const RowMatrixXd> mc(static_cast<const double*>(bc.ptr), f, k);
        VertexError e;
        {
          py::gil_scoped_release release;
          e = mix_error(me, mn, mb, mc);
        }
        return error_dict(e);
      },
      py::arg("exact"), py::arg("neutral"), py::arg("basis"), py::arg("coeffs"),
      "Vertex distances between exact (frames, N, 3) positions and the linear mix\n"
      "neutral + coeffs @ basis (basis (K, N, 3), coeffs (frames, K)). Returns a dict:\n"
      "frame_max (frames,), max, sum, mean.");
  m.def(
      "rigid_fit",
      [](CArray<double> rest, CArray<double> posed) {
        const py::buffer_info br = rest.request(), bp = posed.request();
        if (br.ndim != 2 || br.shape[1] != 3)
          throw py::value_error("rigid_fit: rest must be (vertices, 3)");
        const Eigen::Index n = br.shape[0];
        const bool one = bp.ndim == 2;
        if (!((one && bp.shape[0] == n && bp.shape[1] == 3) ||
              (bp.ndim == 3 && bp.shape[1] == n && bp.shape[2] == 3)))
          throw py::value_error("rigid_fit: posed must be (frames, " + std::to_string(n) +
                                ", 3) like rest");
        const Eigen::Index f = one ? 1 : bp.shape[0];
        using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
        Eigen::Map<const Points> mr(static_cast<const double*>(br.ptr), n, 3);
        const double* pp = static_cast<const double*>(bp.ptr);
        py::array_t<double> rot({f, Eigen::Index(3), Eigen::Index(3)});
        py::array_t<double> trans({f, Eigen::Index(3)});
        py::array_t<double> resid(f);
        double* pr = rot.mutable_data();
        double* pt = trans.mutable_data();
        double* pe = resid.mutable_data();
        {
          py::gil_scoped_release release;
          for (Eigen::Index i = 0; i < f; ++i) {
            const RigidMotion mo = rigid_fit(mr, Eigen::Map<const Points>(pp + i * n * 3, n, 3));
            for (int r = 0; r < 3; ++r)
              for (int c = 0; c < 3; ++c) pr[i * 9 + r * 3 + c] = mo.rotation(r, c);
            for (int r = 0; r < 3; ++r) pt[i * 3 + r] = mo.translation[r];
            pe[i] = mo.max_residual;
          }
        }
        py::dict out;
        out["rotations"] = rot;
        out["translations"] = trans;
        out["max_residual"] = resid;
        return out;
      },
      py::arg("rest"), py::arg("posed"),
      "Least-squares rigid motion (Kabsch) of a part per frame: posed ~= R @ rest + t.\n"
      "rest (M, 3), posed (frames, M, 3) or (M, 3). Returns a dict: rotations (frames, 3, 3),\n"
      "translations (frames, 3), max_residual (frames,) vertex distance left after the fit.");
}

}  // namespace fapmuscle::bind
