#include "elastic/surface_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::elastic {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// ∫ of the two hats of a segment [ta, ta + h] over its part [alpha, beta], divided by `width`:
// the left node's and the right node's shares.
void hat_shares(double ta, double h, double alpha, double beta, double width, double& left,
                double& right) {
  const double xa = (alpha - ta) / h;
  const double xb = (beta - ta) / h;
  const double half_sq = 0.5 * (xb * xb - xa * xa);
  left = h * ((xb - xa) - half_sq) / width;
  right = h * half_sq / width;
}

// i mod n in [0, n); n ≥ 1 (the grid and the film have at least one column).
int wrap(int i, int n) { return n <= 0 ? 0 : ((i % n) + n) % n; }

// Adds column `col` (unwrapped index) to row r's touched range [first, first + count).
void touch(std::vector<int>& first, std::vector<int>& count, int r, int col) {
  if (count[r] == 0) {
    first[r] = col;
    count[r] = 1;
    return;
  }
  const int lo = std::min(first[r], col);
  const int hi = std::max(first[r] + count[r] - 1, col);
  first[r] = lo;
  count[r] = hi - lo + 1;
}

}  // namespace

SurfaceTransfer::SurfaceTransfer(const SurfaceGrid& grid, int max_theta, int max_rows)
    : grid_(grid),
      max_theta_(max_theta),
      max_rows_(max_rows),
      w_theta_(static_cast<std::size_t>(grid.n_theta) * max_theta),
      first_theta_(grid.n_theta),
      count_theta_(grid.n_theta),
      w_s_(static_cast<std::size_t>(grid.n_axial) * max_rows),
      before_(grid.n_axial),
      after_(grid.n_axial),
      first_s_(grid.n_axial),
      count_s_(grid.n_axial),
      rows_(static_cast<std::size_t>(max_rows) * grid.n_theta),
      theta_begin_(grid.n_theta + 1),
      theta_index_(2 * (static_cast<std::size_t>(max_theta) + grid.n_theta) + 4),
      theta_weight_(theta_index_.size()),
      s_begin_(grid.n_axial + 1),
      s_index_(2 * (static_cast<std::size_t>(max_rows) + grid.n_axial) + 4),
      s_weight_(s_index_.size()),
      col0_(max_theta),
      col1_(max_theta),
      colf_(max_theta) {}

void SurfaceTransfer::check(std::span<const double> theta, std::span<const double> s) const {
  if (theta.size() < 2 || static_cast<int>(theta.size()) > max_theta_ || s.size() < 2 ||
      static_cast<int>(s.size()) > max_rows_) {
    throw SolverError(
        fmt::format("elastic transfer: a film of {} × {} nodes for a transfer sized for {} × {}",
                    theta.size(), s.size(), max_theta_, max_rows_));
  }
}

void SurfaceTransfer::to_patches(std::span<const double> theta, std::span<const double> s,
                                 std::span<const double> p, double p_before, double p_after,
                                 std::span<double> patch_p) {
  check(theta, s);
  const int nt = static_cast<int>(theta.size());
  const int nr = static_cast<int>(s.size());
  const int gk = grid_.n_theta;
  const int gl = grid_.n_axial;
  const double dth = grid_.dtheta();
  const double ds = grid_.ds();

  // θ: segment i runs from theta[i] to theta[i + 1] (the last wraps to theta[0] + 2π); patch k
  // is met as [k Δθ, (k + 1) Δθ] and, past 2π, as its copy shifted by 2π.
  std::fill(count_theta_.begin(), count_theta_.end(), 0);
  for (int i = 0; i < nt; ++i) {
    const double ta = theta[i];
    const double tb = i + 1 < nt ? theta[i + 1] : theta[0] + kTwoPi;
    const double h = tb - ta;
    for (int ku = static_cast<int>(std::floor(ta / dth)); ku * dth < tb; ++ku) {
      const double alpha = std::max(ta, ku * dth);
      const double beta = std::min(tb, (ku + 1) * dth);
      if (beta <= alpha) continue;
      double left = 0;
      double right = 0;
      hat_shares(ta, h, alpha, beta, dth, left, right);
      const int k = ku % gk;
      // A patch's columns are kept as one contiguous range of unwrapped indices: past 2π
      // (the wrap segment meeting patch k's copy) they count from −1, so the patch that
      // straddles the seam reads columns nt − 1, 0, 1, ... as −1, 0, 1, ...
      const int ci = ku >= gk ? i - nt : i;
      const int cj = ci + 1;
      double* row = &w_theta_[static_cast<std::size_t>(k) * max_theta_];
      if (count_theta_[k] == 0) std::fill_n(row, nt, 0.0);
      row[wrap(ci, nt)] += left;
      row[wrap(cj, nt)] += right;
      touch(first_theta_, count_theta_, k, ci);
      touch(first_theta_, count_theta_, k, cj);
    }
  }

  // s: rows j .. j + 1 bound segment j; before the first row and after the last the pressure is
  // the given constant.
  std::fill(count_s_.begin(), count_s_.end(), 0);
  for (int l = 0; l < gl; ++l) {
    const double lo = l * ds;
    const double hi = (l + 1) * ds;
    before_[l] = std::clamp(std::min(hi, s.front()) - lo, 0.0, ds) / ds;
    after_[l] = std::clamp(hi - std::max(lo, s.back()), 0.0, ds) / ds;
  }
  for (int j = 0; j + 1 < nr; ++j) {
    const double ta = s[j];
    const double h = s[j + 1] - ta;
    const int l0 = std::max(0, static_cast<int>(std::floor(ta / ds)));
    for (int l = l0; l < gl && l * ds < s[j + 1]; ++l) {
      const double alpha = std::max(ta, l * ds);
      const double beta = std::min(s[j + 1], (l + 1) * ds);
      if (beta <= alpha) continue;
      double left = 0;
      double right = 0;
      hat_shares(ta, h, alpha, beta, ds, left, right);
      double* row = &w_s_[static_cast<std::size_t>(l) * max_rows_];
      if (count_s_[l] == 0) std::fill_n(row, nr, 0.0);
      row[j] += left;
      row[j + 1] += right;
      touch(first_s_, count_s_, l, j);
      touch(first_s_, count_s_, l, j + 1);
    }
  }

  // The weights as flat lists (column or row index, weight) per patch, so the products below
  // run without index arithmetic.
  std::size_t e = 0;
  for (int k = 0; k < gk; ++k) {
    theta_begin_[k] = e;
    const double* w = &w_theta_[static_cast<std::size_t>(k) * max_theta_];
    for (int c = 0; c < count_theta_[k]; ++c) {
      const int i = wrap(first_theta_[k] + c, nt);
      if (w[i] == 0.0) continue;
      theta_index_[e] = i;
      theta_weight_[e] = w[i];
      ++e;
    }
  }
  theta_begin_[gk] = e;
  e = 0;
  for (int l = 0; l < gl; ++l) {
    s_begin_[l] = e;
    const double* w = &w_s_[static_cast<std::size_t>(l) * max_rows_];
    for (int c = 0; c < count_s_[l]; ++c) {
      const int j = first_s_[l] + c;
      if (w[j] == 0.0) continue;
      s_index_[e] = j;
      s_weight_[e] = w[j];
      ++e;
    }
  }
  s_begin_[gl] = e;

  // rows_[j][k] = Σ_i W_θ[k][i] p[j][i], then patch[l][k] = Σ_j W_s[l][j] rows_[j][k] + the
  // constants' fractions.
  for (int j = 0; j < nr; ++j) {
    const double* pj = &p[static_cast<std::size_t>(j) * nt];
    double* out = &rows_[static_cast<std::size_t>(j) * gk];
    for (int k = 0; k < gk; ++k) {
      double acc = 0;
      for (std::size_t q = theta_begin_[k]; q < theta_begin_[k + 1]; ++q) {
        acc += theta_weight_[q] * pj[theta_index_[q]];
      }
      out[k] = acc;
    }
  }
  for (int l = 0; l < gl; ++l) {
    double* out = &patch_p[static_cast<std::size_t>(l) * gk];
    const double outside = before_[l] * p_before + after_[l] * p_after;
    for (int k = 0; k < gk; ++k) out[k] = outside;
    for (std::size_t q = s_begin_[l]; q < s_begin_[l + 1]; ++q) {
      const double w = s_weight_[q];
      const double* r = &rows_[static_cast<std::size_t>(s_index_[q]) * gk];
      for (int k = 0; k < gk; ++k) out[k] += w * r[k];
    }
  }
}

void SurfaceTransfer::to_film(std::span<const double> delta, std::span<const double> theta,
                              std::span<const double> s, std::span<double> film) {
  check(theta, s);
  const int nt = static_cast<int>(theta.size());
  const int gk = grid_.n_theta;
  const int gl = grid_.n_axial;
  // Per column: the two patch columns around it and the weight of the second.
  for (int i = 0; i < nt; ++i) {
    const double u = theta[i] / grid_.dtheta() - 0.5;
    const double fl = std::floor(u);
    col0_[i] = wrap(static_cast<int>(fl), gk);
    col1_[i] = wrap(col0_[i] + 1, gk);
    colf_[i] = u - fl;
  }
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double v = s[j] / grid_.ds() - 0.5;
    int l0 = 0;
    double g = 0;
    if (v >= gl - 1) {
      l0 = gl - 2;
      g = 1;
    } else if (v > 0) {
      l0 = static_cast<int>(v);
      g = v - l0;
    }
    const double* r0 = &delta[static_cast<std::size_t>(l0) * gk];
    const double* r1 = r0 + gk;
    double* out = &film[j * nt];
    for (int i = 0; i < nt; ++i) {
      const double f = colf_[i];
      const double a = (1 - f) * r0[col0_[i]] + f * r0[col1_[i]];
      const double b = (1 - f) * r1[col0_[i]] + f * r1[col1_[i]];
      out[i] = (1 - g) * a + g * b;
    }
  }
}

}  // namespace pg::elastic
