// A sparse LDL^T factorisation (Eigen's simplicial one) solved for 3 interleaved right-hand sides.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

namespace fapmuscle::skin {

/// Factors a sparse SPD matrix once; solve_in_place() then solves K X = B for a #n by 3 row-major
/// B in one pass over the factor (Eigen's own solve walks the factor once per column).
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

  /// b: size() x 3 row-major values in, solution out. scratch: at least 3 * size() doubles.
  void solve_in_place(double* b, double* scratch) const;

 private:
  template <typename Factor>
  void init(const Factor& ldlt);

  std::vector<int> perm_;       // row i of K is row perm_[i] of the permuted system
  std::vector<int> col_start_;  // strictly lower factor L, compressed columns
  std::vector<int> row_;
  std::vector<double> value_;
  std::vector<double> diag_inv_;  // 1 / D
};

}  // namespace fapmuscle::skin
