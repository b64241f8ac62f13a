#include "fem/strip_fem.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::fem {

PeriodicStripFem::PeriodicStripFem(int n_theta, int n_rows, double circumference,
                                   int max_dense_bandwidth)
    : n_theta_(n_theta),
      n_rows_(n_rows),
      circumference_(circumference),
      max_dense_bandwidth_(max_dense_bandwidth) {
  if (n_theta < 3 || n_rows < 2) {
    throw SolverError(fmt::format(
        "FEM strip needs ≥ 3 elements around and ≥ 2 node rows, got {} × {}", n_theta, n_rows));
  }
  const int n = num_nodes();
  // Triangle t = 2 (j n_theta + i) + k: k = 0: (i,j), (i+1,j), (i+1,j+1); k = 1: (i,j),
  // (i+1,j+1), (i,j+1).
  triangle_nodes_.resize(static_cast<std::size_t>(num_triangles()));
  for (int t = 0; t < num_triangles(); ++t) {
    const int q = t / 2;
    const int i = q % n_theta_;
    const int j = q / n_theta_;
    triangle_nodes_[static_cast<std::size_t>(t)] =
        t % 2 == 0 ? std::array<int, 3>{node(i, j), node(i + 1, j), node(i + 1, j + 1)}
                   : std::array<int, 3>{node(i, j), node(i + 1, j + 1), node(i, j + 1)};
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(num_triangles()) * 9);
  for (int t = 0; t < num_triangles(); ++t) {
    const auto v = triangle_nodes(t);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) triplets.emplace_back(v[a], v[b], 0.0);
    }
  }
  // Identity on every diagonal, so that inactive nodes have a stored diagonal.
  for (int i = 0; i < n; ++i) triplets.emplace_back(i, i, 0.0);
  k_full_.resize(n, n);
  k_full_.setFromTriplets(triplets.begin(), triplets.end());
  k_full_.makeCompressed();
  value_index_.resize(static_cast<std::size_t>(num_triangles()) * 9);
  for (int t = 0; t < num_triangles(); ++t) {
    const auto v = triangle_nodes(t);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        // Column v[b], row v[a]: binary search in the column's sorted row indices.
        const int* begin = k_full_.innerIndexPtr() + k_full_.outerIndexPtr()[v[b]];
        const int* end = k_full_.innerIndexPtr() + k_full_.outerIndexPtr()[v[b] + 1];
        const int* pos = std::lower_bound(begin, end, v[a]);
        value_index_[static_cast<std::size_t>(t) * 9 + static_cast<std::size_t>(a * 3 + b)] =
            static_cast<int>(pos - k_full_.innerIndexPtr());
      }
    }
  }
  f_full_ = Eigen::VectorXd::Zero(n);
  p_ = Eigen::VectorXd::Zero(n);
  p_keep_ = Eigen::VectorXd::Zero(n);
  bc_value_ = Eigen::VectorXd::Zero(n);
  status_.assign(static_cast<std::size_t>(n), NodeStatus::kInactive);
  inputs_.assign(static_cast<std::size_t>(num_triangles()), TriangleInput{});
  row_y_.assign(static_cast<std::size_t>(n_rows), 0.0);
  col_dx_.assign(static_cast<std::size_t>(n_theta), circumference / n_theta);
  bands_.resize(static_cast<std::size_t>(n_rows));
}

PeriodicStripFem::BandSystem& PeriodicStripFem::band_system(int interior_rows) {
  auto& slot = bands_[static_cast<std::size_t>(interior_rows)];
  if (slot) return *slot;
  // Build the pattern from the full one at an offset of one row; every interior row has the
  // same column structure, so the relative positions hold for any offset.
  slot = std::make_unique<BandSystem>();
  BandSystem& b = *slot;
  const int n_local = interior_rows * n_theta_;
  const int offset = n_theta_;  // first interior row at full row 1
  std::vector<int> outer(static_cast<std::size_t>(n_local) + 1, 0);
  std::vector<int> inner;
  for (int cl = 0; cl < n_local; ++cl) {
    const int c = cl + offset;
    const int begin = k_full_.outerIndexPtr()[c];
    for (int k = begin; k < k_full_.outerIndexPtr()[c + 1]; ++k) {
      const int rl = k_full_.innerIndexPtr()[k] - offset;
      if (rl < 0 || rl >= n_local) continue;
      inner.push_back(rl);
      b.rel_pos.push_back(k - begin);
    }
    outer[static_cast<std::size_t>(cl) + 1] = static_cast<int>(inner.size());
  }
  std::vector<double> values(inner.size(), 0.0);
  b.k = Eigen::Map<const Eigen::SparseMatrix<double>>(n_local, n_local,
                                                      static_cast<Eigen::Index>(inner.size()),
                                                      outer.data(), inner.data(), values.data());
  b.k.makeCompressed();
  b.f = Eigen::VectorXd::Zero(n_local);
  b.p = Eigen::VectorXd::Zero(n_local);
  b.s = Eigen::VectorXd::Zero(n_local);
  b.ds = Eigen::VectorXd::Zero(n_local);
  b.dense = BandLdlt::half_bandwidth(b.k) <= max_dense_bandwidth_;
  if (b.dense) {
    b.band.analyze(b.k);
  } else {
    b.ldlt.analyzePattern(b.k);
  }
  ++symbolic_count_;
  return b;
}

std::array<std::array<double, 3>, 2> PeriodicStripFem::gradients(int k, double dx, double dy) {
  if (k == 0) return {{{-1.0 / dx, 1.0 / dx, 0.0}, {0.0, -1.0 / dy, 1.0 / dy}}};
  return {{{0.0, 1.0 / dx, -1.0 / dx}, {-1.0 / dy, 0.0, 1.0 / dy}}};
}

void PeriodicStripFem::set_columns(const std::vector<double>& x) {
  if (static_cast<int>(x.size()) != n_theta_) {
    throw SolverError(
        fmt::format("FEM strip: {} column positions for {} columns", x.size(), n_theta_));
  }
  for (int i = 0; i < n_theta_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double width = (i + 1 < n_theta_ ? x[k + 1] : x[0] + circumference_) - x[k];
    if (!(width > 0.0)) {
      throw SolverError(fmt::format(
          "FEM strip: node columns must increase round the strip; column {} has width {:g}", i,
          width));
    }
    col_dx_[k] = width;
  }
}

void PeriodicStripFem::prepare_band(int interior_rows) {
  if (interior_rows < 1 || interior_rows > n_rows_ - 2) {
    throw SolverError(
        fmt::format("FEM band with {} interior rows invalid for {} rows", interior_rows, n_rows_));
  }
  band_system(interior_rows);
}

void PeriodicStripFem::set_band(int row_lo, int row_hi, double p_lo, double p_hi) {
  if (row_lo < 0 || row_hi >= n_rows_ || row_hi - row_lo < 2) {
    throw SolverError(
        fmt::format("FEM band rows {}..{} invalid for {} rows (need ≥ 2 elements along)", row_lo,
                    row_hi, n_rows_));
  }
  row_lo_ = row_lo;
  row_hi_ = row_hi;
  band_ = &band_system(row_hi - row_lo - 1);
  for (int j = 0; j < n_rows_; ++j) {
    for (int i = 0; i < n_theta_; ++i) {
      const auto id = static_cast<std::size_t>(node(i, j));
      if (j == row_lo || j == row_hi) {
        status_[id] = NodeStatus::kDirichlet;
        bc_value_[static_cast<Eigen::Index>(id)] = j == row_lo ? p_lo : p_hi;
      } else if (j < row_lo || j > row_hi) {
        status_[id] = NodeStatus::kInactive;
        bc_value_[static_cast<Eigen::Index>(id)] = 0.0;
      } else if (status_[id] != NodeStatus::kCavitated) {
        status_[id] = NodeStatus::kFree;
      }
    }
  }
}

void PeriodicStripFem::clear_cavitation() {
  for (auto& s : status_) {
    if (s == NodeStatus::kCavitated) s = NodeStatus::kFree;
  }
}

void PeriodicStripFem::set_cavitated(int node, bool cavitated, double p_cav) {
  const auto i = static_cast<std::size_t>(node);
  if (status_[i] != NodeStatus::kFree && status_[i] != NodeStatus::kCavitated) {
    throw SolverError(fmt::format("FEM node {} is not in the band's interior", node));
  }
  status_[i] = cavitated ? NodeStatus::kCavitated : NodeStatus::kFree;
  if (cavitated) bc_value_[static_cast<Eigen::Index>(i)] = p_cav;
}

void PeriodicStripFem::copy_cavitation(const PeriodicStripFem& from) {
  if (from.status_.size() != status_.size()) {
    throw SolverError("FEM strips of different sizes cannot share a cavitated set");
  }
  for (std::size_t i = 0; i < status_.size(); ++i) {
    adopt_cavitated(i, from.status_[i] == NodeStatus::kCavitated);
  }
}

void PeriodicStripFem::adopt_cavitated(std::size_t i, bool cavitated) {
  if (cavitated) {
    status_[i] = NodeStatus::kCavitated;
  } else if (status_[i] == NodeStatus::kCavitated) {
    status_[i] = NodeStatus::kFree;
  }
}

void PeriodicStripFem::save_cavitation(std::vector<char>& set) const {
  set.resize(status_.size());
  for (std::size_t i = 0; i < status_.size(); ++i) {
    set[i] = status_[i] == NodeStatus::kCavitated ? 1 : 0;
  }
}

void PeriodicStripFem::restore_cavitation(const std::vector<char>& set) {
  if (set.size() != status_.size()) {
    throw SolverError("a saved cavitated set of another strip size cannot be restored");
  }
  for (std::size_t i = 0; i < status_.size(); ++i) adopt_cavitated(i, set[i] != 0);
}

void PeriodicStripFem::assemble() {
  double* values = k_full_.valuePtr();
  std::fill(values, values + k_full_.nonZeros(), 0.0);
  f_full_.setZero();
  const int t_begin = 2 * n_theta_ * row_lo_;
  const int t_end = 2 * n_theta_ * row_hi_;
  for (int t = t_begin; t < t_end; ++t) {
    const int band = triangle_band(t, n_theta_);
    const double dy =
        row_y_[static_cast<std::size_t>(band) + 1] - row_y_[static_cast<std::size_t>(band)];
    const auto g = gradients(t % 2, dx(triangle_column(t, n_theta_)), dy);
    const TriangleInput& in = inputs_[static_cast<std::size_t>(t)];
    const int* idx = &value_index_[static_cast<std::size_t>(t) * 9];
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        values[idx[a * 3 + b]] += in.kx * g[0][a] * g[0][b] + in.ky * g[1][a] * g[1][b];
      }
    }
    const auto v = triangle_nodes(t);
    for (int a = 0; a < 3; ++a) f_full_[v[a]] += in.f[a];
  }
}

int PeriodicStripFem::apply_constraints() {
  BandSystem& b = *band_;
  const int offset = (row_lo_ + 1) * n_theta_;
  const int n_local = static_cast<int>(b.f.size());
  int first_changed = b.factorized ? n_local : 0;
  const double* kv = k_full_.valuePtr();
  const int* outer = k_full_.outerIndexPtr();
  const int* rows = k_full_.innerIndexPtr();
  double* bv = b.k.valuePtr();
  const int* b_outer = b.k.outerIndexPtr();
  const int* b_rows = b.k.innerIndexPtr();
  for (int cl = 0; cl < n_local; ++cl) {
    const int c = cl + offset;
    const bool c_free = status_[static_cast<std::size_t>(c)] == NodeStatus::kFree;
    const int base = outer[c];
    for (int k = b_outer[cl]; k < b_outer[cl + 1]; ++k) {
      const int r = b_rows[k] + offset;
      const bool r_free = status_[static_cast<std::size_t>(r)] == NodeStatus::kFree;
      const double value = (r_free && c_free) ? kv[base + b.rel_pos[static_cast<std::size_t>(k)]]
                                              : (r == c ? 1.0 : 0.0);
      // Exact comparison on purpose: the factorisation is reused only for an identical matrix.
      if (bv[k] != value) {
        bv[k] = value;
        // Entry (r, c) and its mirror change rows max(r, c) on of the factor.
        first_changed = std::min(first_changed, std::max(cl, b_rows[k]));
      }
    }
    if (!c_free) {
      b.f[cl] = bc_value_[c];
      continue;
    }
    // Row c (= column c, K symmetric): lift every constrained neighbour to the right-hand side.
    double rhs = f_full_[c];
    for (int k = base; k < outer[c + 1]; ++k) {
      const int r = rows[k];
      if (status_[static_cast<std::size_t>(r)] != NodeStatus::kFree) rhs -= kv[k] * bc_value_[r];
    }
    b.f[cl] = rhs;
  }
  return first_changed;
}

void PeriodicStripFem::solve_in_place(Eigen::VectorXd& x) {
  BandSystem& b = *band_;
  if (b.dense) {
    b.band.solve_in_place(x);
  } else {
    x = b.ldlt.solve(x);
  }
}

void PeriodicStripFem::factorize_and_solve(int first_changed_row) {
  BandSystem& b = *band_;
  if (first_changed_row < static_cast<int>(b.f.size())) {
    b.factorized = false;
    ++stats_.factorizations;
    ++total_factorizations_;
    // The Reynolds matrix is symmetric positive definite; LDLᵀ also factorises indefinite
    // matrices, so a non-positive pivot is checked for explicitly.
    bool positive = false;
    if (b.dense) {
      positive = b.band.factorize(b.k, first_changed_row);
    } else {
      b.ldlt.factorize(b.k);
      positive = b.ldlt.info() == Eigen::Success;
      const auto& pivots = b.ldlt.vectorD();
      for (Eigen::Index i = 0; positive && i < pivots.size(); ++i) positive = pivots[i] > 0.0;
    }
    if (!positive) {
      throw SolverError(
          "Reynolds system: sparse Cholesky factorisation failed (matrix not positive definite; "
          "a non-positive film coefficient?)");
    }
    b.factorized = true;
  }
  b.p = b.f;
  solve_in_place(b.p);
  if (!b.p.allFinite()) {
    throw SolverError("Reynolds system: the solve produced non-finite pressures");
  }
  // Scatter: interior nodes from the solve, constrained nodes their values, inactive 0.
  const int offset = (row_lo_ + 1) * n_theta_;
  for (std::size_t i = 0; i < status_.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    p_[ii] = status_[i] == NodeStatus::kInactive ? 0.0 : bc_value_[ii];
  }
  p_.segment(offset, b.p.size()) = b.p;
}

void PeriodicStripFem::solve_linear() {
  stats_ = {};
  clear_cavitation();
  factorize_and_solve(apply_constraints());
}

void PeriodicStripFem::refactorize() {
  p_keep_ = p_;
  factorize_and_solve(apply_constraints());
  p_ = p_keep_;
}

void PeriodicStripFem::solve_complementarity(double p_cav, int max_iterations) {
  stats_ = {};
  for (std::size_t i = 0; i < status_.size(); ++i) {
    if (status_[i] == NodeStatus::kCavitated) bc_value_[static_cast<Eigen::Index>(i)] = p_cav;
  }
  for (int iter = 1; iter <= max_iterations; ++iter) {
    factorize_and_solve(apply_constraints());
    stats_.active_set_iterations = iter;
    // Scales for the round-off tolerances of the set update.
    double p_scale = 0.0;
    double f_scale = 0.0;
    for (std::size_t i = 0; i < status_.size(); ++i) {
      if (status_[i] == NodeStatus::kInactive) continue;
      p_scale = std::max(p_scale, std::abs(p_[static_cast<Eigen::Index>(i)] - p_cav));
      f_scale = std::max(f_scale, std::abs(f_full_[static_cast<Eigen::Index>(i)]));
    }
    const double p_tol = 1e-12 * p_scale;
    double k_scale = 0.0;
    for (Eigen::Index k = 0; k < k_full_.nonZeros(); ++k) {
      k_scale = std::max(k_scale, std::abs(k_full_.valuePtr()[k]));
    }
    const double r_tol = 1e-12 * (f_scale + k_scale * p_scale);
    bool changed = false;
    int cavitated = 0;
    for (std::size_t i = 0; i < status_.size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      if (status_[i] == NodeStatus::kFree && p_[ii] < p_cav - p_tol) {
        status_[i] = NodeStatus::kCavitated;
        bc_value_[ii] = p_cav;
        changed = true;
      } else if (status_[i] == NodeStatus::kCavitated &&
                 node_residual(static_cast<int>(i)) < -r_tol) {
        status_[i] = NodeStatus::kFree;
        changed = true;
      }
      if (status_[i] == NodeStatus::kCavitated) ++cavitated;
    }
    stats_.cavitated_nodes = cavitated;
    if (!changed) return;
  }
  throw SolverError(
      fmt::format("Reynolds cavitation: the active-set iteration did not settle in {} "
                  "iterations ({} cavitated nodes)",
                  max_iterations, stats_.cavitated_nodes));
}

void PeriodicStripFem::solve_sensitivity(const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
  BandSystem& b = *band_;
  const int offset = (row_lo_ + 1) * n_theta_;
  for (Eigen::Index l = 0; l < b.s.size(); ++l) {
    const auto node = static_cast<std::size_t>(l + offset);
    b.s[l] = status_[node] == NodeStatus::kFree ? rhs[static_cast<Eigen::Index>(node)] : 0.0;
  }
  b.ds = b.s;
  solve_in_place(b.ds);
  x.setZero();
  for (Eigen::Index l = 0; l < b.s.size(); ++l) {
    const auto node = static_cast<std::size_t>(l + offset);
    if (status_[node] == NodeStatus::kFree) x[static_cast<Eigen::Index>(node)] = b.ds[l];
  }
}

double PeriodicStripFem::node_residual(int node) const {
  // Column `node` of the symmetric K equals its row.
  double r = -f_full_[node];
  for (int k = k_full_.outerIndexPtr()[node]; k < k_full_.outerIndexPtr()[node + 1]; ++k) {
    r += k_full_.valuePtr()[k] * p_[k_full_.innerIndexPtr()[k]];
  }
  return r;
}

double PeriodicStripFem::row_reaction(int row) const {
  double sum = 0.0;
  for (int i = 0; i < n_theta_; ++i) sum += node_residual(node(i, row));
  return sum;
}

}  // namespace pg::fem
