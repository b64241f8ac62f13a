// Dense-band LDLᵀ factorisation of a symmetric matrix (docs/model.md §9: the Reynolds matrix of
// the periodic strip). Numbered row by row along the gap, the strip's matrix has half
// bandwidth n_theta + 1 and its factor fills that band completely, so a dense band with
// contiguous rows beats a general sparse LDLᵀ at the mesh sizes of interest (measured in
// docs/performance.md, bench/film_bench.cpp BM_BareFactorizeSolve: factorise + solve 270 µs
// against 707 µs for Eigen's SimplicialLDLT with AMD at 40 × 40). Rows are computed
// left-looking, each from the rows above it, four at a time through a small column-major
// workspace (band_ldlt.cpp), so a matrix that differs from the factorised one only from
// row m on is refactorised from the block holding row m on: the cavitation active set
// changes a few rows at a time.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

namespace pg::fem {

class BandLdlt {
 public:
  /// Prepares storage for matrices with a's pattern: symmetric, both triangles stored.
  /// Allocates; factorize() and solve_in_place() then do not.
  void analyze(const Eigen::SparseMatrix<double>& a);

  /// Factorises a (same pattern as analyze()), reusing rows < first_row of the previous
  /// factorisation, which must be of a matrix equal to a in those rows. Returns false if a
  /// pivot is not positive (a is not positive definite); the factor is then invalid.
  bool factorize(const Eigen::SparseMatrix<double>& a, int first_row = 0);

  /// x ← A⁻¹ x with the last factorisation.
  void solve_in_place(Eigen::VectorXd& x) const;

  int size() const { return n_; }
  int bandwidth() const { return b_; }
  const Eigen::VectorXd& vectorD() const { return d_; }

  /// Half bandwidth of a's lower triangle: max (row − column).
  static int half_bandwidth(const Eigen::SparseMatrix<double>& a);

 private:
  // Row i holds L(i, i − b .. i − 1) at l_[i b + (k − (i − b))]; entries left of column 0
  // stay zero, so every row has the same length and the loops need no bounds.
  double* row(int i) { return l_.data() + static_cast<std::size_t>(i) * b_; }
  const double* row(int i) const { return l_.data() + static_cast<std::size_t>(i) * b_; }

  int n_ = 0;
  int b_ = 0;
  std::vector<double> l_;
  Eigen::VectorXd d_;
  Eigen::VectorXd d_inv_;      // 1 / d_
  std::vector<double> block_;  // the rows of one block, column-major (band_ldlt.cpp)
};

}  // namespace pg::fem
