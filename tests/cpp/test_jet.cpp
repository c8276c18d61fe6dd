// SO(3) instantiated with ceres::Jet: it compiles, computes the same values as double, and its
// derivatives are right (checked against closed forms here; the full Jacobian set is checked
// against Jets in the Jacobian tests).
#include <ceres/jet.h>
#include <kinema/so3.hpp>

#include "test_support.hpp"

using namespace kinema;
using kinema::test::max_abs_diff;
using Jet = ceres::Jet<double, 3>;
using SO3j = SO3<Jet>;
using V3j = Eigen::Matrix<Jet, 3, 1>;

namespace {
V3j seed(const Eigen::Vector3d& v) {
  V3j out;
  for (int i = 0; i < 3; ++i) out(i) = Jet(v(i), i);
  return out;
}
Eigen::Vector3d values(const V3j& v) { return Eigen::Vector3d(v(0).a, v(1).a, v(2).a); }
Eigen::Matrix3d derivatives(const V3j& v) {
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) J.row(i) = v(i).v.transpose();
  return J;
}
}  // namespace

TEST(Jet, SO3ExpComposeActLogMatchDouble) {
  auto rng = test::make_rng(50);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d w = test::random_unit_vector<double>(rng) * (0.1 + 3.0 * n / 200);
    const SO3d Rd = SO3d::exp(w);
    const SO3j Rj = SO3j::exp(seed(w));
    const SO3d Sd = SO3d::random(rng);
    const SO3j Sj = Sd.cast<Jet>();
    const Eigen::Vector3d p = Eigen::Vector3d::Random();
    EXPECT_LT(max_abs_diff(values((Rj * Sj).log()), (Rd * Sd).log()), 1e-14);
    EXPECT_LT(max_abs_diff(values(Rj * p.cast<Jet>()), Rd * p), 1e-14);
    EXPECT_LT(max_abs_diff(values(Rj.log()), w), 1e-14);
    // d log(exp(w)) / dw = I
    EXPECT_LT(max_abs_diff(derivatives(Rj.log()), Eigen::Matrix3d::Identity()), 1e-12);
  }
}

TEST(Jet, DerivativeOfExpAtIdentityIsExact) {
  // d/dθ (Exp(θ) p) at θ = 0 is −hat(p): the series branch keeps Jets exact at 0.
  const Eigen::Vector3d p(0.3, -1.2, 2.0);
  const SO3j R = SO3j::exp(seed(Eigen::Vector3d::Zero()));
  const V3j Rp = R * p.cast<Jet>();
  EXPECT_LT(max_abs_diff(derivatives(Rp), -hat(p)), 1e-15);
  // and the log of it differentiates to the identity
  EXPECT_LT(max_abs_diff(derivatives(R.log()), Eigen::Matrix3d::Identity()), 1e-15);
}
