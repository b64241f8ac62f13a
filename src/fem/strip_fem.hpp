// Linear-triangle FEM on a structured periodic strip (docs/model.md §9): the unwrapped gap,
// x ∈ [0, circumference) periodic, node columns at x_i and node rows at y_j, both chosen
// per solve (uniform columns unless the caller moves them). Solves
//   ∇·(A ∇p) = ψ   (A = diag(a_x, a_y)),  weak form  ∫∇N·A∇p dA = −∫ N ψ dA,
// with Dirichlet rows, inactive rows outside the band, and optionally p ≥ p_cav as a
// complementarity problem (docs/model.md §3.2). Assembly uses one sparsity pattern over every
// node, fixed for the object's life. The factorised system holds only the band's interior
// rows (Dirichlet rows are eliminated, cavitated nodes become identity rows); since the
// structured pattern is the same for every band of the same height, its symbolic
// factorisation is computed once per height and cached (a snapped mesh sees a few dozen
// heights per revolution, a mapped mesh one). Numbered row by row, the system's half
// bandwidth is n_theta + 1: up to kMaxDenseBandwidth it is factorised as a dense band
// (BandLdlt, refactorised only from the first changed row when the active set changes),
// above it by Eigen's sparse LDLᵀ with AMD ordering, which has less fill on fine meshes.
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "fem/band_ldlt.hpp"

namespace pg::fem {

/// Largest half bandwidth factorised as a dense band (measured, docs/performance.md: the
/// band is faster at 40 and 80 elements around, AMD at 160).
inline constexpr int kMaxDenseBandwidth = 120;

/// Per-triangle input of one assembly, filled by the caller (film/):
/// kx = ∫_T a_x dA, ky = ∫_T a_y dA (the P1 gradients are constant on T), and
/// f[a] = −∫_T N_a ψ dA, the element load vector of vertex a.
struct TriangleInput {
  double kx = 0;
  double ky = 0;
  std::array<double, 3> f{};
};

enum class NodeStatus : std::uint8_t { kFree, kDirichlet, kInactive, kCavitated };

/// Statistics of the last solve.
struct SolveStats {
  int factorizations = 0;  // numeric factorisations (a solve whose matrix is unchanged reuses one)
  int active_set_iterations = 0;
  int cavitated_nodes = 0;
};

class PeriodicStripFem {
 public:
  /// n_theta elements (and nodes) around, n_rows node rows along. Systems whose half
  /// bandwidth exceeds max_dense_bandwidth are factorised sparse (tests force either path).
  PeriodicStripFem(int n_theta, int n_rows, double circumference,
                   int max_dense_bandwidth = kMaxDenseBandwidth);

  int n_theta() const { return n_theta_; }
  int n_rows() const { return n_rows_; }
  int num_nodes() const { return n_theta_ * n_rows_; }
  int num_triangles() const { return 2 * n_theta_ * (n_rows_ - 1); }
  /// Width of quad column i (between node columns i and i+1, the last one wrapping round).
  double dx(int i) const { return col_dx_[static_cast<std::size_t>(i)]; }
  static int triangle_column(int t, int n_theta) { return (t / 2) % n_theta; }
  int node(int i, int j) const { return j * n_theta_ + ((i % n_theta_) + n_theta_) % n_theta_; }

  /// Triangle t = 2 (j n_theta + i) + k lies in band j (between rows j and j+1), quad
  /// column i; k = 0: vertices (i,j), (i+1,j), (i+1,j+1); k = 1: (i,j), (i+1,j+1), (i,j+1).
  const std::array<int, 3>& triangle_nodes(int t) const {
    return triangle_nodes_[static_cast<std::size_t>(t)];
  }
  static int triangle_band(int t, int n_theta) { return (t / 2) / n_theta; }

  /// Gradients of the three barycentric functions of triangle kind k (0 or 1) for a quad
  /// of size dx × dy: returns {gx[3], gy[3]}.
  static std::array<std::array<double, 3>, 2> gradients(int k, double dx, double dy);

  /// Sets the active band: node rows lo..hi are the gap, rows lo and hi Dirichlet with
  /// pressures p_lo and p_hi, rows outside inactive. Keeps a previous cavitated set inside
  /// the band for warm starts (clear_cavitation() to drop it).
  void set_band(int row_lo, int row_hi, double p_lo, double p_hi);
  /// Builds the system (pattern, symbolic factorisation, vectors) for bands with this many
  /// interior rows now, so that a later set_band() of that height allocates nothing. Bands
  /// of a height not prepared are built on first use.
  void prepare_band(int interior_rows);
  void clear_cavitation();
  /// Takes the cavitated set of another strip of the same size as this one's warm start.
  /// Allocation-free.
  void copy_cavitation(const PeriodicStripFem& from);
  /// The cavitated set, one flag per node, into `set` (resized to the node count: allocates
  /// only on first use), and back as the warm start (as copy_cavitation(); allocation-free).
  void save_cavitation(std::vector<char>& set) const;
  void restore_cavitation(const std::vector<char>& set);
  int row_lo() const { return row_lo_; }
  int row_hi() const { return row_hi_; }

  /// Element inputs, indexed by triangle; only triangles in bands row_lo..row_hi−1 are read.
  std::vector<TriangleInput>& inputs() { return inputs_; }
  const std::vector<TriangleInput>& inputs() const { return inputs_; }

  /// Node row positions (y_j, increasing); the caller sets them before assemble().
  std::vector<double>& row_y() { return row_y_; }
  const std::vector<double>& row_y() const { return row_y_; }

  /// Moves the node columns to x (n_theta positions, strictly increasing,
  /// x_{n−1} < x_0 + circumference) before assemble(); they start uniform,
  /// x_i = i circumference / n_theta. Allocation-free; throws pg::SolverError if x is not
  /// increasing.
  void set_columns(const std::vector<double>& x);

  /// Assembles K and F over the band from inputs() and row_y(). Allocation-free.
  void assemble();

  /// Linear solve with the Dirichlet rows (cavitation "none"). Throws pg::SolverError.
  void solve_linear();
  /// Factorises the constrained system of the current K and cavitated set, the unknown left
  /// as it is: solve_sensitivity() after an unknown found another way (the coupled film's
  /// full system). Allocation-free. Throws pg::SolverError.
  void refactorize();

  /// Reynolds cavitation: p ≥ p_cav, r = Kp − F ≥ 0, (p − p_cav) r = 0 on free nodes, by a
  /// primal–dual active-set method warm-started from the previous cavitated set.
  /// Throws pg::SolverError if it does not settle within max_iterations.
  void solve_complementarity(double p_cav, int max_iterations);

  /// Solves K_ff x_f = r_f with the factorisation of the last solve, for a right-hand side
  /// whose constrained entries (Dirichlet, cavitated) are zero: the derivative of the
  /// pressure with respect to a parameter that enters only the element loads, at a fixed
  /// active set. Constrained entries of x are 0. Allocation-free.
  void solve_sensitivity(const Eigen::VectorXd& rhs, Eigen::VectorXd& x);

  /// Nodal pressures of the last solve (inactive nodes hold 0).
  const Eigen::VectorXd& pressure() const { return p_; }
  Eigen::VectorXd& pressure_mut() { return p_; }
  NodeStatus status(int node) const { return status_[static_cast<std::size_t>(node)]; }

  /// Residual (K p − F)_i of the unconstrained system summed over a node row: the
  /// consistent boundary flux ∮ N (A∇p)·n_out ds through that row (docs/model.md §6).
  double row_reaction(int row) const;

  /// (K p − F)_i at one node: the complementarity multiplier at cavitated nodes.
  double node_residual(int node) const;

  const SolveStats& stats() const { return stats_; }

  /// The unconstrained stiffness K (full symmetric pattern, all nodes) and load vector F of
  /// the last assemble().
  const Eigen::SparseMatrix<double>& stiffness() const { return k_full_; }
  const Eigen::VectorXd& load_vector() const { return f_full_; }
  /// Marks a node of the band's interior cavitated (held at p_cav) or free, for a caller
  /// that solves the complementarity problem itself (the coupled film's full-system Newton,
  /// which then writes pressure_mut()); the next solve starts from this set.
  void set_cavitated(int node, bool cavitated, double p_cav);

  /// The matrix and right-hand side of the last factorisation (for benchmarks and tests).
  const Eigen::SparseMatrix<double>& constrained_matrix() const { return band_->k; }
  const Eigen::VectorXd& constrained_rhs() const { return band_->f; }

  /// Numeric factorisations since construction: a changed count means a changed matrix
  /// (a new geometry or a new active set), so sensitivities must be recomputed.
  long total_factorizations() const { return total_factorizations_; }

  /// Number of distinct band heights analysed so far (symbolic factorisations).
  int symbolic_factorizations() const { return symbolic_count_; }

  /// Whether the current band's system is factorised as a dense band (else sparse AMD).
  bool dense_band() const { return band_ != nullptr && band_->dense; }

 private:
  // The factorised system for bands of one height: interior rows only.
  struct BandSystem {
    Eigen::SparseMatrix<double> k;
    std::vector<int> rel_pos;  // per local entry: its position within the full column
    bool dense = false;        // factorised by `band` (else by `ldlt`)
    BandLdlt band;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
    Eigen::VectorXd f;
    Eigen::VectorXd p;
    Eigen::VectorXd s;        // sensitivity right-hand side
    Eigen::VectorXd ds;       // sensitivity solution
    bool factorized = false;  // ldlt holds the factorisation of the current values of k
  };
  BandSystem& band_system(int interior_rows);
  // Writes the constrained band matrix and right-hand side; returns the first local row
  // whose matrix values changed since the last factorisation (0 if there is none to reuse,
  // the system size if nothing changed: the factorisation is then reused).
  int apply_constraints();
  void factorize_and_solve(int first_changed_row);
  // x ← K⁻¹ x with the current factorisation.
  void solve_in_place(Eigen::VectorXd& x);

  int n_theta_;
  int n_rows_;
  double circumference_;
  int max_dense_bandwidth_;
  Eigen::SparseMatrix<double> k_full_;  // unconstrained stiffness, full symmetric pattern
  std::vector<int> value_index_;        // 9 per triangle: position of (a,b) in the values
  std::vector<std::array<int, 3>> triangle_nodes_;  // vertices of each triangle
  Eigen::VectorXd f_full_;
  std::vector<std::unique_ptr<BandSystem>> bands_;  // by number of interior rows
  BandSystem* band_ = nullptr;
  int symbolic_count_ = 0;
  long total_factorizations_ = 0;
  Eigen::VectorXd p_;
  Eigen::VectorXd p_keep_;    // refactorize(): the unknown across the solve
  Eigen::VectorXd bc_value_;  // value of constrained nodes
  std::vector<NodeStatus> status_;
  // A warm start's flag for node i (copy_cavitation, restore_cavitation): cavitated, or freed
  // if it was cavitated; the next set_band() keeps it only inside the band.
  void adopt_cavitated(std::size_t i, bool cavitated);
  std::vector<TriangleInput> inputs_;
  std::vector<double> row_y_;
  std::vector<double> col_dx_;  // width of each quad column
  int row_lo_ = 0;
  int row_hi_ = 0;
  SolveStats stats_;
};

}  // namespace pg::fem
