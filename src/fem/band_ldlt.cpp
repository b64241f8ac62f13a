#include "fem/band_ldlt.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace pg::fem {

namespace {
constexpr int kBlock = 4;  // rows factorised together (BandLdlt::factorize)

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
  d_inv_ = Eigen::VectorXd::Zero(n_);
  block_.assign(static_cast<std::size_t>(b_ + kBlock) * kBlock, 0.0);
}

// Rows are factorised in blocks of kBlock = 4. Row i's left-looking update is a chain of
// short dot products (each needs the previous one's result), so one row at a time is bound
// by the latency of the additions. A block's rows are instead gathered into a workspace
// transposed to column-major, blk[(c − c0) kBlock + j] = w of row i0 + j at column c
// (c0 = i0 − b, zero outside each row's band), so that updating column k for all four rows
// is one broadcast multiply-add of L(k, m) into four lanes per m, with no horizontal sums;
// even and odd m accumulate separately (four independent chains). Pivots are kept with
// their reciprocals, so the finalisation multiplies instead of dividing.
namespace {
// Two doubles, a GCC/Clang vector extension: SSE2 on any x86-64, NEON on AArch64.
using Pair = double __attribute__((vector_size(16)));
Pair load_pair(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
void store_pair(double* p, Pair v) { std::memcpy(p, &v, sizeof v); }

// col[0..3] −= Σ_t l[t] w[t kBlock .. t kBlock + 3]: column k of the four rows, from row k
// of L (l) and the rows' values at the columns before k (w, column-major). (Eight chains
// instead of four, over four t per pass, measured no faster.)
void update_column(const double* l, const double* w, int len, double* col) {
  Pair lo0{}, hi0{}, lo1{}, hi1{};
  int t = 0;
  for (; t + 2 <= len; t += 2) {
    const Pair l0 = {l[t], l[t]};
    const Pair l1 = {l[t + 1], l[t + 1]};
    const double* w0 = w + static_cast<std::ptrdiff_t>(t) * kBlock;
    lo0 += l0 * load_pair(w0);
    hi0 += l0 * load_pair(w0 + 2);
    lo1 += l1 * load_pair(w0 + kBlock);
    hi1 += l1 * load_pair(w0 + kBlock + 2);
  }
  if (t < len) {
    const Pair l0 = {l[t], l[t]};
    const double* w0 = w + static_cast<std::ptrdiff_t>(t) * kBlock;
    lo0 += l0 * load_pair(w0);
    hi0 += l0 * load_pair(w0 + 2);
  }
  store_pair(col, load_pair(col) - (lo0 + lo1));
  store_pair(col + 2, load_pair(col + 2) - (hi0 + hi1));
}
}  // namespace

bool BandLdlt::factorize(const Eigen::SparseMatrix<double>& a, int first_row) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* values = a.valuePtr();
  std::array<double, kBlock> diag{};
  double* blk = block_.data();
  // Blocks start at multiples of kBlock, so that a partial refactorisation repeats exactly
  // the arithmetic of a full one.
  for (int i0 = std::max(0, first_row) / kBlock * kBlock; i0 < n_; i0 += kBlock) {
    const int nb = std::min(kBlock, n_ - i0);
    const int c0 = i0 - b_;  // column of the workspace's first entry
    auto at = [&](int c) { return blk + static_cast<std::ptrdiff_t>(c - c0) * kBlock; };
    std::fill(block_.begin(), block_.end(), 0.0);
    // Row i left of the diagonal = column i above it (a is stored symmetric).
    for (int j = 0; j < nb; ++j) {
      const int i = i0 + j;
      diag[static_cast<std::size_t>(j)] = 0.0;
      for (int k = outer[i]; k < outer[i + 1]; ++k) {
        const int r = inner[k];
        if (r < i) {
          at(r)[j] = values[k];
        } else if (r == i) {
          diag[static_cast<std::size_t>(j)] = values[k];
        }
      }
    }
    // Left-looking: w_k = L(i,k) d_k = A(i,k) − Σ_{m<k} w_m L(k,m), first for the columns
    // k < i0 left of the block (row k of L final), for the four rows at once. A row's
    // entries left of its band are zero and stay zero.
    const int m0 = std::max(0, c0);
    for (int k = m0; k < i0; ++k) {
      update_column(row(k) + (m0 - (k - b_)), at(m0), k - m0, at(k));
    }
    // Then row by row: finalise row i0 + j (L = w / d, the pivot), and update column
    // i0 + j of the rows after it with the new row of L. The update also writes into the
    // lanes of rows up to i0 + j, at or right of their diagonals, which are never read.
    for (int j = 0; j < nb; ++j) {
      const int i = i0 + j;
      double* li = row(i);
      const int oi = i - b_;  // column of li[0]
      double sum = 0.0;
      for (int c = oi; c < i; ++c) {
        if (c < 0) {
          li[c - oi] = 0.0;
          continue;
        }
        const double w = at(c)[j];
        const double l = w * d_inv_[c];
        sum += w * l;
        li[c - oi] = l;
      }
      d_[i] = diag[static_cast<std::size_t>(j)] - sum;
      if (!(d_[i] > 0.0)) return false;
      d_inv_[i] = 1.0 / d_[i];
      if (j + 1 < nb) {
        const int k0 = std::max(0, oi);
        update_column(li + (k0 - oi), at(k0), i - k0, at(i));
      }
    }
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
  for (int i = 0; i < n_; ++i) x[i] *= d_inv_[i];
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
