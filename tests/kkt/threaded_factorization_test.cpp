// The numeric phase on several threads (kkt/subtree_partition.hpp,
// kkt/worker_threads.hpp): the subtrees split as the partition promises,
// and the factors, the inertia and every solve the same bits as on one
// thread, delays and an indefinite Hessian included.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "kkt/ldlt_factorization.hpp"
#include "kkt/ruiz_scaling.hpp"
#include "kkt/subtree_partition.hpp"
#include "kkt/worker_threads.hpp"
#include "tests/kkt/kkt_matrices.hpp"

namespace cavopt::kkt {
namespace {

using testing::KktShape;
using testing::MakeKkt;

SymbolicAnalysis Analysis(const SparseSymmetric& a) {
  SymbolicAnalysis s;
  std::string why;
  EXPECT_TRUE(SymbolicAnalysis::Analyze(a, {}, &s, &why)) << why;
  return s;
}

TEST(SubtreePartition, EveryFrontOnceSubtreesContiguousAndTheTopClosedUpward) {
  KktShape shape;
  shape.segments = 24;
  shape.nodes = 7;
  shape.seed = 3;
  const SymbolicAnalysis s = Analysis(MakeKkt(shape).a);
  const int nf = s.NumFronts();
  for (int threads : {2, 3, 4}) {
    const SubtreePartition p = PartitionSubtrees(s, threads);
    ASSERT_FALSE(p.roots.empty()) << threads << " threads: a 24-segment chain splits";
    EXPECT_GT(p.PredictedSpeedup(), 1.2) << threads;
    std::vector<int> seen(nf, 0);
    for (int r : p.roots) {
      const int first = r - p.subtree_size[r] + 1;
      for (int f = first; f <= r; ++f) {
        ++seen[f];
        // Contiguous: every front of the range has r as an ancestor.
        int a = f;
        while (a != -1 && a != r) a = s.parent[a];
        EXPECT_EQ(a, r) << "front " << f << " is not below root " << r;
      }
    }
    for (int f : p.top) {
      ++seen[f];
      if (s.parent[f] != -1) {  // a top front's parent is a top front
        EXPECT_TRUE(std::find(p.top.begin(), p.top.end(), s.parent[f]) != p.top.end());
      }
    }
    for (int f = 0; f < nf; ++f) EXPECT_EQ(seen[f], 1) << "front " << f;
    EXPECT_NEAR(p.total_flops, s.flops, 1e-9 * s.flops);
  }
  const SubtreePartition one = PartitionSubtrees(s, 1);
  EXPECT_TRUE(one.roots.empty());
  EXPECT_EQ(static_cast<int>(one.top.size()), nf);
}

// Factorizes `a` with `threads` threads: its inertia, summary and the solves
// of a few right-hand sides.
struct Outcome {
  Inertia inertia;
  FactorizationSummary summary;
  std::vector<Eigen::VectorXd> x;
  bool split = false;
};
Outcome FactorAndSolve(const SparseSymmetric& a, int threads, double threshold = 0.01) {
  LdltOptions o;
  o.threads = threads;
  o.pivot_threshold = threshold;
  LdltFactorization f;
  std::string why;
  Outcome out;
  EXPECT_TRUE(f.Analyze(a, o, &why)) << why;
  out.split = !f.Partition().roots.empty();
  for (int rep = 0; rep < 2; ++rep) EXPECT_TRUE(f.Factorize(a.values));  // buffers reused
  out.inertia = f.GetInertia();
  out.summary = f.Summary();
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.n, -1.0 - k, 2.0 + k).array().sin();
    f.Solve(&b);
    out.x.push_back(b);
  }
  return out;
}

void ExpectSameBits(const Outcome& one, const Outcome& many) {
  EXPECT_EQ(one.inertia, many.inertia);
  EXPECT_EQ(one.summary.flops, many.summary.flops);
  EXPECT_EQ(one.summary.delayed_pivots, many.summary.delayed_pivots);
  EXPECT_EQ(one.summary.two_by_two, many.summary.two_by_two);
  EXPECT_EQ(one.summary.factor_nonzeros, many.summary.factor_nonzeros);
  EXPECT_EQ(one.summary.largest_front, many.summary.largest_front);
  ASSERT_EQ(one.x.size(), many.x.size());
  for (size_t k = 0; k < one.x.size(); ++k)
    EXPECT_EQ(std::memcmp(one.x[k].data(), many.x[k].data(), sizeof(double) * one.x[k].size()), 0)
        << "solve " << k;
}

TEST(ThreadedFactorization, TheSameBitsOnAnyNumberOfThreads) {
  for (unsigned seed : {1u, 2u, 3u}) {
    KktShape shape;
    shape.segments = 20;
    shape.nodes = 6;
    shape.seed = seed;
    const SparseSymmetric a = MakeKkt(shape).a;
    const Outcome one = FactorAndSolve(a, 1);
    EXPECT_FALSE(one.split);
    for (int threads : {2, 3}) {
      const Outcome many = FactorAndSolve(a, threads);
      EXPECT_TRUE(many.split) << "the test must run subtrees in parallel";
      ExpectSameBits(one, many);
    }
  }
}

TEST(ThreadedFactorization, DelaysAndAnIndefiniteHessianGiveTheSameBits) {
  KktShape shape;
  shape.segments = 20;
  shape.nodes = 6;
  shape.hessian_shift = -0.8;  // indefinite H: negative pivots, 2x2 pivots
  shape.seed = 7;
  const SparseSymmetric a = MakeKkt(shape).a;
  const Outcome one = FactorAndSolve(a, 1, 0.5);  // the strictest threshold delays most
  ASSERT_GT(one.summary.delayed_pivots, 0) << "the test must delay pivots across fronts";
  const Outcome two = FactorAndSolve(a, 2, 0.5);
  EXPECT_TRUE(two.split);
  ExpectSameBits(one, two);
}

TEST(ThreadedFactorization, AGivenSetOfThreadsIsUsedAndTheSameBitsResult) {
  KktShape shape;
  shape.segments = 16;
  shape.nodes = 6;
  const SparseSymmetric a = MakeKkt(shape).a;
  WorkerThreads workers(1);
  LdltFactorization f;
  f.SetWorkers(&workers);
  ASSERT_TRUE(f.Analyze(a, {}, nullptr));  // LdltOptions::threads = 1, the workers win
  EXPECT_EQ(f.Partition().threads, 2);
  EXPECT_FALSE(f.Partition().roots.empty());
  ASSERT_TRUE(f.Factorize(a.values));
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(a.n, 0.5, 3.0);
  f.Solve(&x);
  Outcome one = FactorAndSolve(a, 1);
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(a.n, 0.5, 3.0);
  LdltFactorization g;
  ASSERT_TRUE(g.Analyze(a, {}, nullptr));
  ASSERT_TRUE(g.Factorize(a.values));
  g.Solve(&y);
  EXPECT_EQ(std::memcmp(x.data(), y.data(), sizeof(double) * x.size()), 0);
  EXPECT_EQ(f.GetInertia(), one.inertia);
}

TEST(RuizScaling, OnSeveralThreadsTheSameBits) {
  KktShape shape;
  shape.segments = 12;
  shape.seed = 9;
  const SparseSymmetric a = MakeKkt(shape).a;
  std::vector<double> scale1, scaled1, work1, scale3, scaled3, work3;
  RuizScale(a.n, a.col_ptr, a.row_idx, a.values, 3, &scale1, &scaled1, &work1);
  WorkerThreads workers(2);
  RuizScale(a.n, a.col_ptr, a.row_idx, a.values, 3, &scale3, &scaled3, &work3, &workers);
  EXPECT_EQ(scale1, scale3);
  EXPECT_EQ(scaled1, scaled3);
  EXPECT_NE(scale1, std::vector<double>(a.n, 1.0)) << "the test matrix must need scaling";
}

TEST(WorkerThreads, EveryIndexRunsOnceEachTimeAndErrorsReachTheCaller) {
  WorkerThreads w(2);
  EXPECT_EQ(w.Helpers(), 2);
  for (int round = 0; round < 200; ++round) {
    std::vector<std::atomic<int>> calls(3);
    w.Run([&](int t) { calls[t].fetch_add(1); });
    for (int t = 0; t < 3; ++t) ASSERT_EQ(calls[t].load(), 1) << "round " << round << " index " << t;
  }
  EXPECT_THROW(w.Run([](int t) {
                 if (t == 2) throw std::runtime_error("helper failed");
               }),
               std::runtime_error);
  EXPECT_THROW(w.Run([](int t) {
                 if (t == 0) throw std::runtime_error("caller failed");
               }),
               std::runtime_error);
  std::atomic<int> after{0};
  w.Run([&](int) { after.fetch_add(1); });  // still serves after an error
  EXPECT_EQ(after.load(), 3);
  WorkerThreads none(0);
  int only = -1;
  none.Run([&](int t) { only = t; });
  EXPECT_EQ(only, 0);
}

TEST(LdltOptions, ThreadsOutOfRangeAreNamed) {
  LdltOptions o;
  o.threads = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos) << why;
}

}  // namespace
}  // namespace cavopt::kkt
