#include "fem/band_ldlt.hpp"

#include <algorithm>

namespace pg::fem {

namespace {
// Σ a[t] q[t] with four partial sums, so that the compiler can pipeline the products
// without reassociating a single sum (which it may not do under strict IEEE semantics).
double dot(const double* a, const double* q, int len) {
  double s0 = 0.0;
  double s1 = 0.0;
  double s2 = 0.0;
  double s3 = 0.0;
  int t = 0;
  for (; t + 4 <= len; t += 4) {
    s0 += a[t] * q[t];
    s1 += a[t + 1] * q[t + 1];
    s2 += a[t + 2] * q[t + 2];
    s3 += a[t + 3] * q[t + 3];
  }
  for (; t < len; ++t) s0 += a[t] * q[t];
  return (s0 + s1) + (s2 + s3);
}
}  // namespace

int BandLdlt::half_bandwidth(const Eigen::SparseMatrix<double>& a) {
  int b = 0;
  for (int c = 0; c < a.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, c); it; ++it) {
      b = std::max(b, static_cast<int>(it.row()) - c);
    }
  }
  return b;
}

void BandLdlt::analyze(const Eigen::SparseMatrix<double>& a) {
  n_ = static_cast<int>(a.rows());
  b_ = std::max(1, half_bandwidth(a));
  l_.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(b_), 0.0);
  d_ = Eigen::VectorXd::Zero(n_);
}

bool BandLdlt::factorize(const Eigen::SparseMatrix<double>& a, int first_row) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* values = a.valuePtr();
  for (int i = std::max(0, first_row); i < n_; ++i) {
    double* li = row(i);
    const int oi = i - b_;  // column of li[0]
    std::fill(li, li + b_, 0.0);
    // Row i left of the diagonal = column i above it (a is stored symmetric).
    double diag = 0.0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const int r = inner[k];
      if (r < i) {
        li[r - oi] = values[k];
      } else if (r == i) {
        diag = values[k];
      }
    }
    // Left-looking: li[k − oi] becomes w_k = L(i,k) d_k = A(i,k) − Σ_{m<k} w_m L(k,m).
    const int k0 = std::max(0, oi);
    for (int k = k0; k < i; ++k) {
      const double* lk = row(k);
      li[k - oi] -= dot(li + (k0 - oi), lk + (k0 - (k - b_)), k - k0);
    }
    // d_i = A(i,i) − Σ w_k² / d_k and L(i,k) = w_k / d_k.
    double sum = 0.0;
    for (int k = k0; k < i; ++k) {
      const double w = li[k - oi];
      const double l = w / d_[k];
      sum += w * l;
      li[k - oi] = l;
    }
    d_[i] = diag - sum;
    if (!(d_[i] > 0.0)) return false;
  }
  return true;
}

void BandLdlt::solve_in_place(Eigen::VectorXd& x) const {
  // L y = x (unit lower), D z = y, Lᵀ x = z.
  for (int i = 0; i < n_; ++i) {
    const int oi = i - b_;
    const int k0 = std::max(0, oi);
    x[i] -= dot(row(i) + (k0 - oi), x.data() + k0, i - k0);
  }
  for (int i = 0; i < n_; ++i) x[i] /= d_[i];
  for (int i = n_ - 1; i >= 0; --i) {
    const int oi = i - b_;
    const int k0 = std::max(0, oi);
    const double* li = row(i) + (k0 - oi);
    const double xi = x[i];
    double* xk = x.data() + k0;
    for (int t = 0; t < i - k0; ++t) xk[t] -= li[t] * xi;
  }
}

}  // namespace pg::fem
