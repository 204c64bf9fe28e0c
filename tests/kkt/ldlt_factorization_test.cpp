// The sparse LDL^T against dense references (Eigen's eigenvalues) on
// KKT-shaped matrices: the inertia exact, solves to 1e-12 after refinement.
#include "kkt/ldlt_factorization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "kkt/analysis_cache.hpp"
#include "kkt/blas_update.hpp"
#include "kkt/front_kernels.hpp"
#include "kkt/ruiz_scaling.hpp"
#include "tests/kkt/kkt_matrices.hpp"

namespace cavopt::kkt {
namespace {

using testing::DenseInertia;
using testing::KktShape;
using testing::MakeKkt;

// The lower triangle of a dense symmetric matrix, its diagonal always kept.
SparseSymmetric FromDense(const Eigen::MatrixXd& d) {
  std::vector<int> rows, cols;
  std::vector<double> vals;
  for (int j = 0; j < d.cols(); ++j)
    for (int i = j; i < d.rows(); ++i)
      if (d(i, j) != 0.0 || i == j) {
        rows.push_back(i);
        cols.push_back(j);
        vals.push_back(d(i, j));
      }
  SparseSymmetric a;
  EXPECT_TRUE(SparseSymmetric::FromTriplets(static_cast<int>(d.rows()), rows, cols, vals, &a,
                                            nullptr, nullptr));
  return a;
}

// Factorizes `a`, checks the inertia against the eigenvalues (which must be
// clearly away from zero: the reference is unambiguous) and the refined
// solve of a random right-hand side.
void ExpectExact(const SparseSymmetric& a, const LdltOptions& options = {},
                 FactorizationSummary* out = nullptr) {
  LdltFactorization f;
  std::string why;
  ASSERT_TRUE(f.Analyze(a, options, &why)) << why;
  ASSERT_TRUE(f.Factorize(a.values));
  const Eigen::MatrixXd dense = a.ToDense();
  int pos, neg, zero;
  double smallest;
  const double norm = dense.cwiseAbs().rowwise().sum().maxCoeff();
  DenseInertia(dense, 1e-12 * norm, &pos, &neg, &zero, &smallest);
  ASSERT_EQ(zero, 0) << "test matrix too close to singular for a reference";
  EXPECT_EQ(f.GetInertia().positive, pos);
  EXPECT_EQ(f.GetInertia().negative, neg);
  EXPECT_EQ(f.GetInertia().zero, 0);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.n, -1.0, 2.0).array().sin();
  Eigen::VectorXd x;
  EXPECT_LE(SolveRefined(a, f, b, &x, 1e-14, 10), 1e-12);
  if (out) *out = f.Summary();
}

TEST(LdltFactorization, RandomKktMatricesInertiaAndSolve) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    KktShape s;
    s.seed = seed;
    s.segments = 2 + seed % 4;
    s.nodes = 3 + seed % 5;
    s.vars_per_node = 2 + seed % 3;
    s.constraint_diagonal = (seed % 2) ? 0.0 : -1e-8;
    SCOPED_TRACE(seed);
    ExpectExact(MakeKkt(s).a);
  }
}

TEST(LdltFactorization, LargeFrontsFactorInBlocks) {
  // One global segment of 30 nodes: fronts of more than 100 fully summed
  // columns, several pivot blocks each; with and without pairs (delays
  // across block boundaries).
  for (bool pairs : {true, false}) {
    KktShape s;
    s.segments = 1;
    s.nodes = 30;
    s.vars_per_node = 4;
    s.hessian_shift = pairs ? 1.0 : 1e-2;
    LdltOptions o;
    o.symbolic.pair_zero_diagonals = pairs;
    FactorizationSummary sum;
    SCOPED_TRACE(pairs);
    ExpectExact(MakeKkt(s).a, o, &sum);
    EXPECT_GT(sum.largest_front, 100);
  }
}

TEST(LdltFactorization, ZeroConstraintDiagonalNeedsTwoByTwoPivots) {
  KktShape s;
  s.constraint_diagonal = 0.0;
  s.hessian_shift = 1e-3;  // small Hessian diagonal: 1x1 pivots on the rows fail
  FactorizationSummary sum;
  ExpectExact(MakeKkt(s).a, {}, &sum);
  EXPECT_GT(sum.two_by_two, 0);
}

TEST(LdltFactorization, IndefiniteHessianGivesWrongInertiaExactly) {
  // A Hessian with negative curvature: more negative eigenvalues than
  // constraints, the case Ipopt's inertia correction must see.
  for (double shift : {-0.5, -2.0, -5.0}) {
    KktShape s;
    s.hessian_shift = shift;
    s.seed = 7;
    const testing::KktMatrix k = MakeKkt(s);
    LdltFactorization f;
    ASSERT_TRUE(f.Analyze(k.a, {}, nullptr));
    ASSERT_TRUE(f.Factorize(k.a.values));
    EXPECT_GT(f.GetInertia().negative, k.constraints) << shift;
    ExpectExact(k.a);
  }
}

TEST(LdltFactorization, DelayedPivotsKeepTheInertia) {
  // Natural order with the constraint rows first: their zero diagonals come
  // first in their fronts and must be delayed.
  KktShape s;
  s.segments = 3;
  const testing::KktMatrix k = MakeKkt(s);
  const int n = k.a.n;
  std::vector<int> rows, cols, newidx(n);
  for (int i = 0; i < n; ++i)
    newidx[i] = i < k.primal ? i + k.constraints : i - k.primal;  // constraints first
  std::vector<double> vals;
  for (int j = 0; j < n; ++j)
    for (int p = k.a.col_ptr[j]; p < k.a.col_ptr[j + 1]; ++p) {
      rows.push_back(newidx[k.a.row_idx[p]]);
      cols.push_back(newidx[j]);
      vals.push_back(k.a.values[p]);
    }
  SparseSymmetric a;
  ASSERT_TRUE(SparseSymmetric::FromTriplets(n, rows, cols, vals, &a, nullptr, nullptr));
  LdltOptions o;
  o.symbolic.ordering = SymbolicOptions::Ordering::kNatural;
  o.symbolic.amalgamation = 1;
  o.symbolic.pair_zero_diagonals = false;  // pairs would keep them together
  FactorizationSummary sum;
  ExpectExact(a, o, &sum);
  EXPECT_GT(sum.delayed_pivots, 0);
  EXPECT_GT(sum.flops, sum.predicted_flops);  // delays cost
}

TEST(LdltFactorization, ZeroDiagonalPairsAvoidDelays) {
  KktShape s;
  s.segments = 6;
  s.hessian_shift = 1e-3;
  const testing::KktMatrix k = MakeKkt(s);
  LdltOptions unpaired;
  unpaired.symbolic.pair_zero_diagonals = false;
  FactorizationSummary with, without;
  ExpectExact(k.a, {}, &with);
  ExpectExact(k.a, unpaired, &without);
  EXPECT_LT(with.delayed_pivots, without.delayed_pivots);
}

TEST(LdltFactorization, NearlySingularIsStillExact) {
  // Two constraint rows that differ by 1e-4 relative: an eigenvalue of
  // order 1e-8 (squared difference) against entries of order 1, condition
  // ~1e9; still clearly signed.
  KktShape s;
  s.border = false;
  s.constraint_diagonal = 0.0;
  testing::KktMatrix k = MakeKkt(s);
  Eigen::MatrixXd d = k.a.ToDense();
  const int r1 = k.primal, r2 = k.primal + 1;
  for (int j = 0; j < k.primal; ++j) {
    d(r2, j) = d(r1, j) * (1 + 1e-4 * std::sin(j + 1.0));
    d(j, r2) = d(r2, j);
  }
  const SparseSymmetric a = FromDense(d);
  ExpectExact(a);
}

TEST(LdltFactorization, SingularMatricesReportZeroPivots) {
  // A constraint row of zeros (and a zero diagonal): exactly one zero
  // eigenvalue; the rest of the inertia as the dense reference says.
  KktShape s;
  s.constraint_diagonal = 0.0;
  testing::KktMatrix k = MakeKkt(s);
  SparseSymmetric a = k.a;
  const int dead = k.primal + 2;
  for (int j = 0; j < a.n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p)
      if (a.row_idx[p] == dead || j == dead) a.values[p] = 0.0;
  LdltFactorization f;
  ASSERT_TRUE(f.Analyze(a, {}, nullptr));
  ASSERT_TRUE(f.Factorize(a.values));
  int pos, neg, zero;
  DenseInertia(a.ToDense(), 1e-10, &pos, &neg, &zero);
  EXPECT_EQ(zero, 1);
  EXPECT_EQ(f.GetInertia(), (Inertia{pos, neg, zero}));

  // A duplicated constraint row: rank deficient in exact arithmetic, found
  // with a zero-pivot tolerance above the rounding of the elimination.
  testing::KktMatrix k2 = MakeKkt(s);
  Eigen::MatrixXd d = k2.a.ToDense();
  const int r1 = k2.primal, r2 = k2.primal + 3;
  for (int j = 0; j < k2.primal; ++j) d(r2, j) = d(j, r2) = d(r1, j);
  const SparseSymmetric a2 = FromDense(d);
  LdltOptions o;
  o.zero_pivot_tolerance = 1e-12;
  LdltFactorization f2;
  ASSERT_TRUE(f2.Analyze(a2, o, nullptr));
  ASSERT_TRUE(f2.Factorize(a2.values));
  DenseInertia(d, 1e-10, &pos, &neg, &zero);
  EXPECT_EQ(zero, 1);
  EXPECT_EQ(f2.GetInertia(), (Inertia{pos, neg, zero}));
  // A consistent right-hand side (in the range) is still solved.
  Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(a2.n, 1.0, 2.0), b;
  a2.Multiply(xs, &b);
  Eigen::VectorXd x;
  EXPECT_LE(SolveRefined(a2, f2, b, &x, 1e-14, 10), 1e-12);
}

TEST(LdltFactorization, SymbolicReusedAcrossValues) {
  KktShape s;
  s.seed = 3;
  testing::KktMatrix k = MakeKkt(s);
  LdltFactorization f;
  ASSERT_TRUE(f.Analyze(k.a, {}, nullptr));
  for (double shift : {1.0, -1.0, 1e-6, 10.0}) {
    SparseSymmetric a = k.a;
    for (int j = 0; j < k.primal; ++j) a.values[a.col_ptr[j]] += shift;  // diagonal first in a column
    ASSERT_TRUE(f.Factorize(a.values));
    int pos, neg, zero;
    DenseInertia(a.ToDense(), 1e-12, &pos, &neg, &zero);
    EXPECT_EQ(f.GetInertia(), (Inertia{pos, neg, zero})) << shift;
    Eigen::VectorXd b = Eigen::VectorXd::Ones(a.n), x;
    EXPECT_LE(SolveRefined(a, f, b, &x, 1e-14, 10), 1e-12) << shift;
  }
}

TEST(LdltFactorization, Deterministic) {
  KktShape s;
  s.segments = 6;
  s.seed = 11;
  const testing::KktMatrix k = MakeKkt(s);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(k.a.n, 0.5, 3.0);
  Eigen::VectorXd first;
  for (int rep = 0; rep < 3; ++rep) {
    LdltFactorization f;
    ASSERT_TRUE(f.Analyze(k.a, {}, nullptr));
    ASSERT_TRUE(f.Factorize(k.a.values));
    ASSERT_TRUE(f.Factorize(k.a.values));  // a second factorization in the same object
    Eigen::VectorXd x = b;
    f.Solve(&x);
    if (rep == 0) first = x;
    else EXPECT_EQ(std::memcmp(x.data(), first.data(), sizeof(double) * x.size()), 0);
  }
}

TEST(LdltFactorization, OptionsNameTheField) {
  LdltOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.pivot_threshold = 0.7;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("pivot_threshold"), std::string::npos);
  o = {};
  o.symbolic.amalgamation = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("amalgamation"), std::string::npos);
}

TEST(LdltFactorization, AmdFillBelowNatural) {
  KktShape s;
  s.segments = 8;
  const testing::KktMatrix k = MakeKkt(s);
  LdltOptions natural;
  natural.symbolic.ordering = SymbolicOptions::Ordering::kNatural;
  LdltFactorization fa, fn;
  ASSERT_TRUE(fa.Analyze(k.a, {}, nullptr));
  ASSERT_TRUE(fn.Analyze(k.a, natural, nullptr));
  EXPECT_LT(fa.Symbolic().flops, fn.Symbolic().flops);
}

// The equilibration and the zero-diagonal pairing of the analysis.

// Column j's largest |entry| (both triangles).
std::vector<double> RowMax(const SparseSymmetric& a) {
  std::vector<double> m(a.n, 0.0);
  for (int j = 0; j < a.n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) {
      m[j] = std::max(m[j], std::abs(a.values[p]));
      m[a.row_idx[p]] = std::max(m[a.row_idx[p]], std::abs(a.values[p]));
    }
  return m;
}

TEST(RuizScaling, RowMaximaNearOneAndScaledIsSas) {
  KktShape s;
  s.seed = 3;
  SparseSymmetric a = MakeKkt(s).a;
  // Badly scaled: row i times 10^(i mod 7 - 3), symmetrically.
  std::vector<double> d(a.n);
  for (int i = 0; i < a.n; ++i) d[i] = std::pow(10.0, i % 7 - 3);
  for (int j = 0; j < a.n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p) a.values[p] *= d[a.row_idx[p]] * d[j];
  std::vector<double> scale;
  SparseSymmetric sas;
  RuizScale(a, 20, &scale, &sas);
  for (double m : RowMax(sas)) EXPECT_NEAR(m, 1.0, 0.1);
  for (int j = 0; j < a.n; ++j)
    for (int p = a.col_ptr[j]; p < a.col_ptr[j + 1]; ++p)
      EXPECT_NEAR(sas.values[p], scale[a.row_idx[p]] * a.values[p] * scale[j],
                  1e-14 * std::abs(sas.values[p]) + 1e-300);
}

// A KKT matrix with an inequality: its slack s (diagonal sigma, tiny) is
// coupled only to its row d (zero diagonal) by -1; the row also touches a
// variable with a much larger entry. The pairing must give d its slack
// (else s is a lone tiny pivot, delayed), and leave no row unpaired.
TEST(ZeroDiagonalPairs, SlackGoesWithItsRowAndEveryRowIsPaired) {
  KktShape shape;
  shape.seed = 5;
  const testing::KktMatrix k = MakeKkt(shape);
  const int n0 = k.a.n;
  std::vector<int> rows, cols;
  std::vector<double> vals;
  for (int j = 0; j < n0; ++j)
    for (int p = k.a.col_ptr[j]; p < k.a.col_ptr[j + 1]; ++p) {
      rows.push_back(k.a.row_idx[p]);
      cols.push_back(j);
      vals.push_back(k.a.values[p]);
    }
  const int slack = n0, row = n0 + 1;
  rows.insert(rows.end(), {slack, row, row, row});
  cols.insert(cols.end(), {slack, slack, 0, row});
  vals.insert(vals.end(), {1e-9, -1.0, 50.0, 0.0});
  SparseSymmetric a;
  ASSERT_TRUE(SparseSymmetric::FromTriplets(n0 + 2, rows, cols, vals, &a, nullptr, nullptr));
  SymbolicAnalysis s;
  std::string why;
  ASSERT_TRUE(SymbolicAnalysis::Analyze(a, {}, &s, &why)) << why;
  EXPECT_EQ(s.pairs, k.constraints + 1);  // every constraint row, and the new one
  // A pair is consecutive in the order, zero-diagonal column first.
  EXPECT_EQ(s.inverse[slack], s.inverse[row] + 1);

  LdltFactorization f;
  ASSERT_TRUE(f.Analyze(a, {}, &why)) << why;
  ASSERT_TRUE(f.Factorize(a.values));
  EXPECT_EQ(f.Summary().delayed_pivots, 0);
}

// The front kernel's loops and products against plain references, on
// sizes that are not multiples of the vector width, both sides of the
// BLAS cut-off.
TEST(FrontKernels, LoopsMatchReference) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n : {0, 1, 3, 4, 7, 33, 130}) {
    std::vector<double> x(n), x2(n), y(n);
    for (int i = 0; i < n; ++i) x[i] = u(rng), x2[i] = u(rng), y[i] = u(rng);
    double ref = 0;
    for (double v : x) ref = std::max(ref, std::abs(v));
    EXPECT_EQ(AbsMax(n, x.data()), ref) << n;
    std::vector<double> z = y, w = y;
    AxpyMinus(n, 0.7, x.data(), z.data());
    Axpy2Minus(n, 0.7, x.data(), -1.3, x2.data(), w.data());
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(z[i], y[i] - 0.7 * x[i], 1e-14);
      EXPECT_NEAR(w[i], y[i] - 0.7 * x[i] + 1.3 * x2[i], 1e-14);
    }
  }
}

TEST(FrontKernels, ProductsMatchEigen) {
  for (int size : {3, 20, 70}) {  // below and above the BLAS cut-off
    const int m = size + 5, n = size, k = size / 2 + 1;
    Eigen::MatrixXd a = Eigen::MatrixXd::Random(m, k), b = Eigen::MatrixXd::Random(n, k);
    Eigen::MatrixXd c = Eigen::MatrixXd::Random(m, n), ref = c - a * b.transpose();
    Eigen::MatrixXd full = c;
    GemmMinusAbt(m, n, k, a.data(), m, b.data(), n, full.data(), m);
    EXPECT_LE((full - ref).cwiseAbs().maxCoeff(), 1e-12) << size;
    // The trapezoid: m x n with m >= n, B has m rows here (C's own rows).
    Eigen::MatrixXd bt = Eigen::MatrixXd::Random(m, k);
    Eigen::MatrixXd lower = Eigen::MatrixXd::Random(m, n);
    const Eigen::MatrixXd lower_ref = lower - a * bt.topRows(n).transpose();
    GemmMinusAbtLower(m, n, k, a.data(), m, bt.data(), m, lower.data(), m);
    for (int j = 0; j < n; ++j)
      for (int i = j; i < m; ++i) EXPECT_NEAR(lower(i, j), lower_ref(i, j), 1e-12);
  }
}

// A second factorization object on the same pattern and pairs reuses the
// cache's analysis and gets exactly the factors a fresh analysis gives; a
// change of pattern or of pairs is analyzed anew; without a cache nothing is
// reused.
TEST(AnalysisCache, ReusedOnlyWhenIdenticalAndChangesNoResult) {
  AnalysisCache cache;
  KktShape shape;
  shape.seed = 11;
  const SparseSymmetric a = MakeKkt(shape).a;
  std::string why;
  LdltFactorization first, second, uncached;
  first.SetAnalysisCache(&cache);
  second.SetAnalysisCache(&cache);
  ASSERT_TRUE(uncached.Analyze(a, {}, &why)) << why;
  EXPECT_FALSE(uncached.Summary().analysis_reused);
  EXPECT_EQ(cache.Size(), 0);
  ASSERT_TRUE(first.Analyze(a, {}, &why)) << why;
  EXPECT_FALSE(first.Summary().analysis_reused);
  ASSERT_TRUE(second.Analyze(a, {}, &why)) << why;
  EXPECT_TRUE(second.Summary().analysis_reused);
  EXPECT_EQ(first.Symbolic().perm, second.Symbolic().perm);
  EXPECT_EQ(first.Symbolic().first, second.Symbolic().first);
  ASSERT_TRUE(first.Factorize(a.values));
  ASSERT_TRUE(second.Factorize(a.values));
  Eigen::VectorXd x1 = Eigen::VectorXd::Ones(a.n), x2 = x1;
  first.Solve(&x1);
  second.Solve(&x2);
  EXPECT_EQ(x1, x2);  // bit for bit
  // Another pattern: one more node per segment.
  shape.nodes += 1;
  LdltFactorization other;
  other.SetAnalysisCache(&cache);
  ASSERT_TRUE(other.Analyze(MakeKkt(shape).a, {}, &why));
  EXPECT_FALSE(other.Summary().analysis_reused);
  // The same pattern, other options: analyzed anew.
  LdltOptions o;
  o.symbolic.amalgamation = 4;
  LdltFactorization third;
  third.SetAnalysisCache(&cache);
  ASSERT_TRUE(third.Analyze(a, o, &why));
  EXPECT_FALSE(third.Summary().analysis_reused);
  EXPECT_EQ(cache.Size(), 3);
  // A second uncached object analyzes again and gets the same analysis.
  LdltFactorization uncached2;
  ASSERT_TRUE(uncached2.Analyze(a, {}, &why));
  EXPECT_FALSE(uncached2.Summary().analysis_reused);
  EXPECT_EQ(uncached2.Symbolic().perm, first.Symbolic().perm);
}

}  // namespace
}  // namespace cavopt::kkt
