#include "core/jet.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cavopt {
namespace {

// f(x, y, z) = exp(-x) sin(y) / sqrt(z) + pow(x y, 3.15) - 2 / (x + z) + cos(z)
template <class T>
T F(const T& x, const T& y, const T& z) {
  using std::cos;
  using std::exp;
  using std::pow;
  using std::sin;
  using std::sqrt;
  return exp(-x) * sin(y) / sqrt(z) + pow(x * y, 3.15) - 2.0 / (x + z) + cos(z) - 1.0 + x;
}

TEST(Jet, GradientAndHessianMatchFiniteDifferences) {
  using J = Jet2<3>;
  const double p[3] = {0.7, 1.3, 2.1};
  const J f = F(J::Variable(p[0], 0), J::Variable(p[1], 1), J::Variable(p[2], 2));
  EXPECT_DOUBLE_EQ(f.v, F(p[0], p[1], p[2]));
  auto eval = [](const double* q) { return F(q[0], q[1], q[2]); };
  const double h = 1e-4;
  for (int i = 0; i < 3; ++i) {
    double a[3] = {p[0], p[1], p[2]}, b[3] = {p[0], p[1], p[2]};
    a[i] += h;
    b[i] -= h;
    EXPECT_NEAR(f.g[i], (eval(a) - eval(b)) / (2 * h), 1e-7);
    for (int j = 0; j < 3; ++j) {
      double pp[3] = {p[0], p[1], p[2]}, pm[3], mp[3], mm[3];
      std::copy(pp, pp + 3, pm);
      std::copy(pp, pp + 3, mp);
      std::copy(pp, pp + 3, mm);
      pp[i] += h; pp[j] += h;
      pm[i] += h; pm[j] -= h;
      mp[i] -= h; mp[j] += h;
      mm[i] -= h; mm[j] -= h;
      const double fd = (eval(pp) - eval(pm) - eval(mp) + eval(mm)) / (4 * h * h);
      EXPECT_NEAR(f.Hess(i, j), fd, 1e-5 * (1 + std::abs(fd))) << i << "," << j;
    }
  }
  // The first-order Jet agrees with the second-order one.
  using J1 = Jet1<3>;
  const J1 g = F(J1::Variable(p[0], 0), J1::Variable(p[1], 1), J1::Variable(p[2], 2));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(g.g[i], f.g[i]);
}

}  // namespace
}  // namespace cavopt
