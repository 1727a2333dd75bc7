// A sparse LDL^T factorisation (Eigen's simplicial one) solved for 3 interleaved right-hand sides,
// its factor stored by supernodes.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

namespace fapmuscle::skin {

/// Factors a sparse SPD matrix once; solve_in_place() then solves K X = B for a #n by 3 row-major
/// B in one pass over the factor (Eigen's own solve walks the factor once per column).
///
/// The factor is kept by fundamental supernodes: runs of consecutive columns whose patterns below
/// the run are the same (the separators of a mesh, where most of the nonzeros are). A run's rows
/// are stored once and its values as a dense block, so a solve reads 8 bytes and a fraction of an
/// index per nonzero instead of 12, and each row's unknowns once per run instead of once per
/// column: the solve is memory-bound on big meshes.
class Ldlt3 {
 public:
  Ldlt3() = default;
  /// How k's rows are ordered for elimination.
  enum class Order {
    kAmd,      ///< Eigen's approximate minimum degree
    kAsGiven,  ///< k is already in a fill-reducing order, e.g. nested_dissection_order()
    kSparser,  ///< whichever of the two gives the factor fewer nonzeros (the symbolic analysis
               ///< of both is cheap next to one numeric factorisation)
  };
  /// Throws std::runtime_error if k is not positive definite.
  explicit Ldlt3(const Eigen::SparseMatrix<double>& k, Order order = Order::kAmd);

  int size() const { return static_cast<int>(diag_inv_.size()); }
  long factor_nonzeros() const { return static_cast<long>(value_.size()); }
  /// Columns per supernode at most: a longer run is split (its parts are runs too), so a run's
  /// sums fit on the stack.
  static constexpr int kMaxWidth = 32;
  /// Supernodes (runs of columns) the factor is stored in.
  int supernodes() const {
    return super_col_.empty() ? 0 : static_cast<int>(super_col_.size()) - 1;
  }

  /// How a solve runs. Both kernels give the same bits; kWide is about twice as fast.
  enum class Kernel {
    kAuto,      ///< kWide where the CPU has AVX2, else kPortable
    kPortable,  ///< three scalar lanes per row, any x86-64 (or other) CPU
    kWide,      ///< each row padded to four lanes, one AVX2 operation per multiply-add
  };
  /// Does this CPU run Kernel::kWide?
  static bool wide_supported();

  /// b: size() x 3 row-major values in, solution out. scratch: at least kScratchPerRow * size()
  /// doubles. kernel kWide needs wide_supported().
  void solve_in_place(double* b, double* scratch, Kernel kernel = Kernel::kAuto) const;
  static constexpr int kScratchPerRow = 4;

 private:
  template <typename Factor>
  void init(const Factor& ldlt);
  void solve_portable(double* b, double* y) const;
  void solve_wide(double* b, double* y) const;

  std::vector<int> perm_;  // row i of K is row perm_[i] of the permuted system
  // The strictly lower factor L by supernodes s: columns [super_col_[s], super_col_[s + 1]), w of
  // them; rows below the run row_[super_row_[s] .. super_row_[s + 1]); values from
  // super_value_[s]: the run's own strictly lower triangle column by column, then the rows below
  // it, w values each (row-major).
  std::vector<int> super_col_, super_row_;
  std::vector<long> super_value_;
  std::vector<int> row_;
  std::vector<double> value_;
  std::vector<double> diag_inv_;  // 1 / D
};

}  // namespace fapmuscle::skin
