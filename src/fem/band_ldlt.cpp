#include "fem/band_ldlt.hpp"

#include <algorithm>
#include <array>
#include <cstring>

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

// Rows are factorised in blocks of kBlock. Row i's left-looking update is a chain of short
// dot products (each needs the previous one's result), so one row at a time is bound by
// the latency of the additions. The rows of a block update their columns left of the block
// together: for each column k < i0 the kBlock dots share the row L(k, ·) and are
// independent, which keeps kBlock chains in flight. The columns inside the block, and the
// division by the pivots, follow row by row.
namespace {
constexpr int kBlock = 4;

// Two doubles, a GCC/Clang vector extension: SSE2 on any x86-64, NEON on AArch64.
using Pair = double __attribute__((vector_size(16)));
Pair load_pair(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// out[j] = Σ_t a[j][t] q[t] for the kBlock rows: one pair accumulator per row (kBlock
// independent chains), then the odd element left over.
void dot_block(const double* q, const std::array<const double*, kBlock>& a, int len,
               std::array<double, kBlock>& out) {
  std::array<Pair, kBlock> acc{};
  int t = 0;
  for (; t + 2 <= len; t += 2) {
    const Pair qt = load_pair(q + t);
    for (std::size_t j = 0; j < kBlock; ++j) acc[j] += load_pair(a[j] + t) * qt;
  }
  for (std::size_t j = 0; j < kBlock; ++j) {
    double r = acc[j][0] + acc[j][1];
    if (t < len) r += a[j][t] * q[t];
    out[j] = r;
  }
}
}  // namespace

bool BandLdlt::factorize(const Eigen::SparseMatrix<double>& a, int first_row) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* values = a.valuePtr();
  std::array<double, kBlock> diag{};
  // Blocks start at multiples of kBlock, so that a partial refactorisation repeats exactly
  // the arithmetic of a full one.
  for (int i0 = std::max(0, first_row) / kBlock * kBlock; i0 < n_; i0 += kBlock) {
    const int nb = std::min(kBlock, n_ - i0);
    // Row i left of the diagonal = column i above it (a is stored symmetric).
    for (int j = 0; j < nb; ++j) {
      const int i = i0 + j;
      double* li = row(i);
      const int oi = i - b_;  // column of li[0]
      std::fill(li, li + b_, 0.0);
      diag[static_cast<std::size_t>(j)] = 0.0;
      for (int k = outer[i]; k < outer[i + 1]; ++k) {
        const int r = inner[k];
        if (r < i) {
          li[r - oi] = values[k];
        } else if (r == i) {
          diag[static_cast<std::size_t>(j)] = values[k];
        }
      }
    }
    // Left-looking: li[k − oi] becomes w_k = L(i,k) d_k = A(i,k) − Σ_{m<k} w_m L(k,m), here
    // for the columns k < i0 left of the block. Row j takes part from k = i0 + j − b on and
    // sums over m ≥ s_j = max(0, i0 + j − b).
    const int last = i0 + nb - 1;
    const int s_last = std::max(0, last - b_);
    for (int k = std::max(0, i0 - b_); k < i0; ++k) {
      const double* lk = row(k);
      const int ok = k - b_;  // column of lk[0]
      if (nb == kBlock && k >= last - b_) {
        // Every row takes part: the joint sum over m ∈ [s_last, k), then each row's few
        // terms m ∈ [s_j, s_last).
        std::array<const double*, kBlock> rows{};
        for (int j = 0; j < kBlock; ++j) {
          rows[static_cast<std::size_t>(j)] = row(i0 + j) + (s_last - (i0 + j - b_));
        }
        std::array<double, kBlock> sums{};
        dot_block(lk + (s_last - ok), rows, k - s_last, sums);
        for (int j = 0; j < kBlock; ++j) {
          const int i = i0 + j;
          double* li = row(i);
          const int oi = i - b_;
          double sum = sums[static_cast<std::size_t>(j)];
          for (int m = std::max(0, oi); m < s_last; ++m) sum += li[m - oi] * lk[m - ok];
          li[k - oi] -= sum;
        }
      } else {
        for (int j = 0; j < nb; ++j) {
          const int i = i0 + j;
          const int oi = i - b_;
          if (k < oi) continue;
          double* li = row(i);
          const int sj = std::max(0, oi);
          li[k - oi] -= dot(li + (sj - oi), lk + (sj - ok), k - sj);
        }
      }
    }
    // The columns inside the block and the pivots, row by row.
    for (int j = 0; j < nb; ++j) {
      const int i = i0 + j;
      double* li = row(i);
      const int oi = i - b_;
      const int k0 = std::max(0, oi);
      for (int k = std::max(i0, k0); k < i; ++k) {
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
      d_[i] = diag[static_cast<std::size_t>(j)] - sum;
      if (!(d_[i] > 0.0)) return false;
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
