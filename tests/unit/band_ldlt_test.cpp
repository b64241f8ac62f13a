// fem/BandLdlt: the dense-band LDLᵀ against Eigen's sparse LDLᵀ, its partial
// refactorisation, and its use in the strip solver (both factorisation paths agree).
#include "fem/band_ldlt.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>
#include <utility>
#include <vector>

#include "fem/strip_fem.hpp"

namespace fem = pg::fem;
using SpMat = Eigen::SparseMatrix<double>;

namespace {
// The strip's stencil (5-point plus one diagonal, periodic around) with random positive
// couplings: a weighted graph Laplacian plus a positive shift, so symmetric positive
// definite with a condition number of order 10².
SpMat strip_matrix(int nt, int nr, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> w(0.2, 2.0);
  auto id = [&](int i, int j) { return j * nt + ((i % nt) + nt) % nt; };
  std::vector<Eigen::Triplet<double>> tr;
  std::vector<double> diag(static_cast<std::size_t>(nt * nr), 0.1);
  auto couple = [&](int a, int b) {
    const double c = w(gen);
    tr.emplace_back(a, b, -c);
    tr.emplace_back(b, a, -c);
    diag[static_cast<std::size_t>(a)] += c;
    diag[static_cast<std::size_t>(b)] += c;
  };
  for (int j = 0; j < nr; ++j) {
    for (int i = 0; i < nt; ++i) {
      couple(id(i, j), id(i + 1, j));
      if (j + 1 < nr) {
        couple(id(i, j), id(i, j + 1));
        couple(id(i, j), id(i + 1, j + 1));
      }
    }
  }
  for (int a = 0; a < nt * nr; ++a) tr.emplace_back(a, a, diag[static_cast<std::size_t>(a)]);
  SpMat k(nt * nr, nt * nr);
  k.setFromTriplets(tr.begin(), tr.end());
  k.makeCompressed();
  return k;
}

// Turns node a into an identity row and column (as a cavitated node), keeping the pattern.
void make_identity(SpMat& k, int a) {
  for (int c = 0; c < k.outerSize(); ++c) {
    for (SpMat::InnerIterator it(k, c); it; ++it) {
      if (it.row() == a || it.col() == a) it.valueRef() = it.row() == it.col() ? 1.0 : 0.0;
    }
  }
}
}  // namespace

namespace {
// The band factor of k against Eigen's sparse LDLᵀ in the same (natural) ordering: the same
// D, and a solve with a small residual. Both are backward stable on these well-conditioned
// matrices (condition number of order 10²), so agreement to 1e-12 relative is round-off.
void expect_matches_sparse_ldlt(const SpMat& k, const fem::BandLdlt& band) {
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::NaturalOrdering<int>> ref(k);
  ASSERT_EQ(ref.info(), Eigen::Success);
  EXPECT_LT((band.vectorD() - ref.vectorD()).cwiseAbs().maxCoeff(),
            1e-12 * ref.vectorD().cwiseAbs().maxCoeff());
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(k.rows(), -1.0, 2.0);
  Eigen::VectorXd x = f;
  band.solve_in_place(x);
  const Eigen::VectorXd x_ref = ref.solve(f);
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-12 * x_ref.cwiseAbs().maxCoeff());
  EXPECT_LT((k * x - f).cwiseAbs().maxCoeff(), 1e-12 * f.cwiseAbs().maxCoeff());
}
}  // namespace

TEST(BandLdlt, MatchesSparseLdltOnAStripMatrix) {
  const SpMat k = strip_matrix(12, 7, 1);
  fem::BandLdlt band;
  band.analyze(k);
  EXPECT_EQ(band.bandwidth(), 12 + 1);  // (i, j) couples to (i + 1, j + 1)
  ASSERT_TRUE(band.factorize(k));
  expect_matches_sparse_ldlt(k, band);
}

TEST(BandLdlt, PartialRefactorisationEqualsAFullOne) {
  SpMat k = strip_matrix(10, 6, 2);
  fem::BandLdlt partial;
  partial.analyze(k);
  ASSERT_TRUE(partial.factorize(k));
  // Rows 0..33 keep their values; node 34 becomes an identity row (a new cavitated node),
  // which changes rows 34 on of the factor.
  make_identity(k, 34);
  ASSERT_TRUE(partial.factorize(k, 34));
  fem::BandLdlt full;
  full.analyze(k);
  ASSERT_TRUE(full.factorize(k));
  // The same arithmetic in the same order for every recomputed row, on identical kept
  // rows: the factors are equal exactly, not just to round-off.
  EXPECT_EQ(partial.vectorD(), full.vectorD());
  Eigen::VectorXd a = Eigen::VectorXd::Ones(k.rows());
  Eigen::VectorXd b = a;
  partial.solve_in_place(a);
  full.solve_in_place(b);
  EXPECT_EQ(a, b);
  EXPECT_DOUBLE_EQ(a[34], 1.0);  // the identity row
}

TEST(BandLdlt, MatchesSparseLdltForEveryBlockRemainderAndNarrowBands) {
  // The factorisation works on blocks of rows (fem/band_ldlt.cpp): sizes that leave 1, 2
  // and 3 rows in the last block, and bands narrower than, equal to and wider than a block.
  for (const auto& [nt, nr] : std::vector<std::pair<int, int>>{
           {1, 9}, {2, 7}, {3, 5}, {4, 6}, {5, 5}, {7, 3}, {9, 4}, {11, 3}}) {
    SCOPED_TRACE(::testing::Message() << nt << " x " << nr);
    const SpMat k = strip_matrix(nt, nr, 5);
    fem::BandLdlt band;
    band.analyze(k);
    ASSERT_TRUE(band.factorize(k));
    expect_matches_sparse_ldlt(k, band);
  }
}

TEST(BandLdlt, PartialRefactorisationFromAnyRowEqualsAFullOne) {
  // A first changed row inside a block: the partial refactorisation restarts at the
  // block's first row, so it repeats a full factorisation's arithmetic exactly.
  for (int changed : {0, 1, 13, 22, 23, 41, 59}) {
    SCOPED_TRACE(changed);
    SpMat k = strip_matrix(10, 6, 6);
    fem::BandLdlt partial;
    partial.analyze(k);
    ASSERT_TRUE(partial.factorize(k));
    make_identity(k, changed);
    ASSERT_TRUE(partial.factorize(k, changed));
    fem::BandLdlt full;
    full.analyze(k);
    ASSERT_TRUE(full.factorize(k));
    EXPECT_EQ(partial.vectorD(), full.vectorD());
  }
}

TEST(BandLdlt, NonPositivePivotIsReported) {
  SpMat k = strip_matrix(6, 4, 3);
  k.coeffRef(9, 9) = -5.0;  // indefinite
  fem::BandLdlt band;
  band.analyze(k);
  EXPECT_FALSE(band.factorize(k));
}

TEST(StripFem, DenseBandAndSparseFactorisationsAgree) {
  // Same problem, both factorisation paths: a cavitating solve (several active-set
  // iterations, so partial refactorisations on the dense path) and a sensitivity solve.
  const int nt = 24;
  const int nr = 10;
  fem::PeriodicStripFem dense(nt, nr, 1.0);
  fem::PeriodicStripFem sparse(nt, nr, 1.0, /*max_dense_bandwidth=*/0);
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> k(0.5e-3, 1.5e-3);  // p = O(1)
  std::uniform_real_distribution<double> f(-1.0, 0.6);
  for (int t = 0; t < dense.num_triangles(); ++t) {
    const fem::TriangleInput in{k(gen), k(gen), {f(gen), f(gen), f(gen)}};
    dense.inputs()[static_cast<std::size_t>(t)] = in;
    sparse.inputs()[static_cast<std::size_t>(t)] = in;
  }
  for (auto* m : {&dense, &sparse}) {
    for (int j = 0; j < nr; ++j) m->row_y()[static_cast<std::size_t>(j)] = 0.1 * j + 0.004 * j * j;
    m->set_band(0, nr - 1, 0.05, 0.1);
    m->assemble();
    m->solve_complementarity(0.0, 50);
  }
  EXPECT_TRUE(dense.dense_band());
  EXPECT_FALSE(sparse.dense_band());
  ASSERT_GT(dense.stats().cavitated_nodes, 0);
  ASSERT_GT(dense.stats().active_set_iterations, 1);
  EXPECT_EQ(dense.stats().cavitated_nodes, sparse.stats().cavitated_nodes);
  EXPECT_EQ(dense.stats().active_set_iterations, sparse.stats().active_set_iterations);
  // Different orderings (natural against AMD): round-off apart, 1e-12 of the scale.
  const double scale = sparse.pressure().cwiseAbs().maxCoeff();
  EXPECT_LT((dense.pressure() - sparse.pressure()).cwiseAbs().maxCoeff(), 1e-12 * scale);
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(dense.num_nodes());
  Eigen::VectorXd xd(dense.num_nodes());
  Eigen::VectorXd xs(dense.num_nodes());
  dense.solve_sensitivity(rhs, xd);
  sparse.solve_sensitivity(rhs, xs);
  EXPECT_LT((xd - xs).cwiseAbs().maxCoeff(), 1e-12 * xs.cwiseAbs().maxCoeff());
}
