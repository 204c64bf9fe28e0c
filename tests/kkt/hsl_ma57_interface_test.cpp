// The MA57-shaped entry points, called as Ipopt 3.11's MA57 interface calls
// them (1-based triplets with duplicates, Ipopt-sized arrays).
#include "kkt/hsl_ma57_interface.hpp"

#include <gtest/gtest.h>

#include "tests/kkt/kkt_matrices.hpp"

namespace cavopt::kkt {
namespace {

struct Triplets {
  int n = 0;
  std::vector<int> irn, jcn;
  std::vector<double> a;
};

// The lower triangle of `m` as 1-based triplets, each diagonal split in two
// duplicates (Ipopt passes the Hessian and its shifts separately).
Triplets ToTriplets(const SparseSymmetric& m) {
  Triplets t;
  t.n = m.n;
  for (int j = 0; j < m.n; ++j)
    for (int p = m.col_ptr[j]; p < m.col_ptr[j + 1]; ++p) {
      const int i = m.row_idx[p];
      const double v = m.values[p];
      if (i == j) {
        t.irn.insert(t.irn.end(), {i + 1, i + 1});
        t.jcn.insert(t.jcn.end(), {j + 1, j + 1});
        t.a.insert(t.a.end(), {0.25 * v, 0.75 * v});
      } else {
        t.irn.push_back(j + 1);  // upper triangle: either is accepted
        t.jcn.push_back(i + 1);
        t.a.push_back(v);
      }
    }
  return t;
}

struct Ipopt57 {  // the arrays Ipopt's interface keeps
  double cntl[5];
  int icntl[20], info[40];
  double rinfo[20];
  int lkeep = 0, lfact = 0, lifact = 0;
  std::vector<int> keep, iwork, ifact;
  std::vector<double> fact;
};

void AnalyzeAndFactor(Triplets& t, Ipopt57* s) {
  Ma57id(s->cntl, s->icntl);
  s->cntl[0] = 1e-8;  // Ipopt's ma57_pivtol
  int n = t.n, ne = static_cast<int>(t.a.size());
  s->lkeep = 5 * n + ne + std::max(n, ne) + 42;
  s->keep.assign(s->lkeep, 0);
  s->iwork.assign(5 * n, 0);
  Ma57ad(&n, &ne, t.irn.data(), t.jcn.data(), &s->lkeep, s->keep.data(), s->iwork.data(),
         s->icntl, s->info, s->rinfo);
  s->lfact = static_cast<int>(s->info[8] * 1.05);
  s->lifact = static_cast<int>(s->info[9] * 1.05);
  s->fact.assign(std::max(1, s->lfact), 0.0);
  s->ifact.assign(std::max(1, s->lifact), 0);
  Ma57bd(&n, &ne, t.a.data(), s->fact.data(), &s->lfact, s->ifact.data(), &s->lifact, &s->lkeep,
         s->keep.data(), s->iwork.data(), s->icntl, s->cntl, s->info, s->rinfo);
}

TEST(HslMa57Interface, FactorsSolvesAndReportsInertiaLikeMa57) {
  testing::KktShape shape;
  shape.hessian_shift = -0.5;  // some negative curvature
  const testing::KktMatrix k = testing::MakeKkt(shape);
  Triplets t = ToTriplets(k.a);
  Ma57Context context;
  Ipopt57 s;
  AnalyzeAndFactor(t, &s);
  ASSERT_EQ(s.info[0], 0);
  int pos, neg, zero;
  testing::DenseInertia(k.a.ToDense(), 1e-12, &pos, &neg, &zero);
  ASSERT_EQ(zero, 0);
  EXPECT_EQ(s.info[23], neg);  // INFO(24)
  EXPECT_EQ(s.info[24], k.a.n);  // INFO(25): full rank

  Eigen::VectorXd x_true = Eigen::VectorXd::LinSpaced(k.a.n, -1, 1), b;
  k.a.Multiply(x_true, &b);
  Eigen::MatrixXd rhs(k.a.n, 2);
  rhs.col(0) = b;
  rhs.col(1) = 2 * b;
  int job = 1, n = k.a.n, nrhs = 2, lrhs = n, lwork = n * nrhs;
  std::vector<double> work(lwork);
  Ma57cd(&job, &n, s.fact.data(), &s.lfact, s.ifact.data(), &s.lifact, &nrhs, rhs.data(), &lrhs,
         work.data(), &lwork, s.iwork.data(), s.icntl, s.info);
  ASSERT_EQ(s.info[0], 0);
  EXPECT_LE((rhs.col(0) - x_true).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_LE((rhs.col(1) - 2 * x_true).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_EQ(context.Counts().analyses, 1);
  EXPECT_EQ(context.Counts().factorizations, 1);
  EXPECT_EQ(context.Counts().solves, 1);
}

TEST(HslMa57Interface, SingularIsInfoFour) {
  testing::KktShape shape;
  testing::KktMatrix k = testing::MakeKkt(shape);
  const int dead = k.primal;
  for (int j = 0; j < k.a.n; ++j)
    for (int p = k.a.col_ptr[j]; p < k.a.col_ptr[j + 1]; ++p)
      if (k.a.row_idx[p] == dead || j == dead) k.a.values[p] = 0.0;
  Triplets t = ToTriplets(k.a);
  Ma57Context context;
  Ipopt57 s;
  AnalyzeAndFactor(t, &s);
  EXPECT_EQ(s.info[0], 4);
  EXPECT_EQ(s.info[24], k.a.n - 1);
  EXPECT_EQ(context.Counts().singular, 1);
}

TEST(HslMa57Interface, WithoutContextEveryCallFails) {
  const testing::KktMatrix k = testing::MakeKkt({});
  Triplets t = ToTriplets(k.a);
  Ipopt57 s;
  AnalyzeAndFactor(t, &s);
  EXPECT_LT(s.info[0], 0);
  EXPECT_GE(s.lifact, 1);  // Ipopt can still allocate
}

TEST(HslMa57Interface, HandlesFromAnotherContextAreRejected) {
  const testing::KktMatrix k = testing::MakeKkt({});
  Triplets t = ToTriplets(k.a);
  Ipopt57 s;
  {
    Ma57Context first;
    AnalyzeAndFactor(t, &s);
    ASSERT_EQ(s.info[0], 0);
  }
  Ma57Context second;
  int n = t.n, ne = static_cast<int>(t.a.size());
  Ma57bd(&n, &ne, t.a.data(), s.fact.data(), &s.lfact, s.ifact.data(), &s.lifact, &s.lkeep,
         s.keep.data(), s.iwork.data(), s.icntl, s.cntl, s.info, s.rinfo);
  EXPECT_LT(s.info[0], 0);
}

// ma57cd refines on the factorized matrix: the solution Ipopt sees has a
// residual near rounding even where the threshold lets the factors grow
// (a badly scaled KKT matrix, the default floor).
TEST(HslMa57Interface, SolvesAreRefinedToRounding) {
  testing::KktShape shape;
  shape.segments = 3;
  shape.nodes = 6;
  shape.hessian_shift = 1e-6;  // tiny pivots beside O(1) Jacobian entries
  shape.seed = 4;
  const testing::KktMatrix k = testing::MakeKkt(shape);
  Triplets t = ToTriplets(k.a);
  Ma57Context context;
  Ipopt57 s;
  AnalyzeAndFactor(t, &s);
  ASSERT_EQ(s.info[0], 0);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(k.a.n, -2, 3).array().cos(), x = b, ax;
  int job = 1, n = k.a.n, nrhs = 1, lrhs = n, lwork = n;
  std::vector<double> work(lwork);
  Ma57cd(&job, &n, s.fact.data(), &s.lfact, s.ifact.data(), &s.lifact, &nrhs, x.data(), &lrhs,
         work.data(), &lwork, s.iwork.data(), s.icntl, s.info);
  ASSERT_EQ(s.info[0], 0);
  k.a.Multiply(x, &ax);
  const double norm_a = k.a.ToDense().cwiseAbs().rowwise().sum().maxCoeff();
  EXPECT_LE((b - ax).lpNorm<Eigen::Infinity>() /
                (norm_a * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>()),
            1e-14);
}

// Ipopt's IncreaseQuality raises CNTL(1) from 1e-8 towards 1e-4; each raise
// must raise the threshold actually used above the floor (else Ipopt
// refactorizes to the same factors): at Ipopt's last raise (100 x the
// floor) more pivots wait than at the first, and the inertia stays exact.
TEST(HslMa57Interface, QualityRaisesTightenTheThreshold) {
  testing::KktShape shape;
  shape.segments = 2;
  shape.nodes = 8;
  shape.hessian_shift = 1e-3;
  shape.seed = 9;
  const testing::KktMatrix k = testing::MakeKkt(shape);
  LdltOptions o;
  o.pivot_threshold = 1e-4;
  Ma57Context context(o);
  int pos, neg, zero;
  testing::DenseInertia(k.a.ToDense(), 1e-12, &pos, &neg, &zero);
  ASSERT_EQ(zero, 0);
  std::vector<int> delayed;
  for (double pivtol : {1e-8, 1e-6, 3.16e-5, 1e-4}) {
    Triplets t = ToTriplets(k.a);
    Ipopt57 s;
    AnalyzeAndFactor(t, &s);
    s.cntl[0] = pivtol;
    int n = t.n, ne = static_cast<int>(t.a.size());
    Ma57bd(&n, &ne, t.a.data(), s.fact.data(), &s.lfact, s.ifact.data(), &s.lifact, &s.lkeep,
           s.keep.data(), s.iwork.data(), s.icntl, s.cntl, s.info, s.rinfo);
    ASSERT_EQ(s.info[0], 0);
    delayed.push_back(s.info[22]);
    EXPECT_EQ(s.info[23], neg) << pivtol;
  }
  EXPECT_GT(delayed.back(), delayed.front());
}

}  // namespace
}  // namespace cavopt::kkt
