// Uncertainty propagation (geometry/uncertainty.hpp, docs/uncertainty.md), the exact properties
// over every group of group_list.hpp in double and float, second half (the first is
// test_uncertainty_properties.cpp): the fourth-order compounding's limits and bad input; with
// ceres::Jet where Ceres is installed.
#include <kinema/geometry/uncertainty.hpp>

#include <limits>
#include <stdexcept>
#include <string>

#include "group_list.hpp"
#include "uncertainty_support.hpp"

#ifdef KINEMA_HAVE_CERES
#include <ceres/jet.h>
#endif

using namespace kinema;
using namespace kinema::test;

namespace {

TYPED_TEST_SUITE(UncertaintyProperties, test::AllGroups, test::GroupNames);

// The fourth-order compounding reduces to first order for a commutative group and for a certain
// factor, and its extra terms scale as σ⁴.
TYPED_TEST(UncertaintyProperties, FourthOrderCompounding) {
  using G = TypeParam;
  using S = typename G::Scalar;
  auto rng = test::make_rng(7040);
  const double tol = 1000 * test::eps<S>();
  const CovOf<G> zero = CovOf<G>::Zero();
  for (const G& X : property_elements<G>(7041))
    for (Perturbation side : kSides) {
      const CovOf<G> A = random_cov_of<G>(0.1, rng), B = random_cov_of<G>(0.1, rng);
      const auto first = propagate_compose(X, A, X.inverse(), B, side);
      const auto fourth = propagate_compose_fourth_order(X, A, X.inverse(), B, side);
      EXPECT_EQ(fourth.mean.storage(), first.mean.storage());
      const bool commutative = G::adjoint(G::Tangent::Ones()).norm() == S(0);
      if (commutative) {
        EXPECT_LT(relative_difference(fourth.covariance, first.covariance), tol);
      } else {
        EXPECT_GT(relative_difference(fourth.covariance, first.covariance), 1e-4);
      }
      // one factor certain: E[ad_u B ad_uᵀ] = 0 and the ad² terms vanish with it
      EXPECT_LT(relative_difference(propagate_compose_fourth_order(X, zero, X, B, side).covariance,
                                    propagate_compose(X, zero, X, B, side).covariance),
                tol);
      EXPECT_LT(relative_difference(propagate_compose_fourth_order(X, A, X, zero, side).covariance,
                                    propagate_compose(X, A, X, zero, side).covariance),
                tol);
    }
  // The correction of compound_covariance_fourth_order is of degree 2 in the covariances: scaling
  // both by k scales the correction by k².
  if (G::adjoint(G::Tangent::Ones()).norm() > S(0)) {
    const CovOf<G> A = random_cov_of<G>(0.1, rng), B = random_cov_of<G>(0.1, rng);
    const CovOf<G> d1 = compound_covariance_fourth_order<G>(A, B) - A - B;
    const CovOf<G> d2 = compound_covariance_fourth_order<G>(CovOf<G>(S(3) * A), CovOf<G>(S(3) * B)) - S(3) * (A + B);
    // d1 is of size σ⁴ ~ 1e-4 of σ² terms: its rounding is relative to those
    const double scaling_tol = std::is_same_v<S, float> ? 1e-2 : 1e-10;
    EXPECT_LT(relative_difference(d2, CovOf<G>(S(9) * d1)), scaling_tol);
  }
}

// Bad input: a non-symmetric, an indefinite or a non-finite covariance, a non-finite point, tangent
// vector or interpolation parameter throw std::invalid_argument naming the function and the problem.
TYPED_TEST(UncertaintyProperties, BadInputIsRejectedWithAMessage) {
  using G = TypeParam;
  using S = typename G::Scalar;
  constexpr int D = G::DoF;
  auto rng = test::make_rng(7050);
  const G X = random_element<G>(rng, 0.2, 2.5);
  const CovOf<G> good = random_cov_of<G>(0.1, rng);
  CovOf<G> asymmetric = good, indefinite = good, nonfinite = good;
  if constexpr (D > 1) asymmetric(0, D - 1) += S(0.01);
  indefinite(0, 0) = -S(0.01);
  nonfinite(D - 1, D - 1) = std::numeric_limits<S>::quiet_NaN();
  auto expect_message = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no exception; expected one saying \"" << needle << "\"";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  if constexpr (D > 1)
    expect_message([&] { propagate_compose(X, asymmetric, X, good); },
                   "propagate_compose: the covariance of the first input is not symmetric");
  expect_message([&] { propagate_between(X, good, X, indefinite); },
                 "propagate_between: the covariance of the second input is not positive semidefinite");
  expect_message([&] { propagate_inverse(X, nonfinite); }, "propagate_inverse: the covariance has a non-finite entry");
  expect_message([&] { propagate_log(X, indefinite); }, "propagate_log: the covariance is not positive semidefinite");
  expect_message([&] { covariance_right_to_left(X, nonfinite); }, "covariance_right_to_left: the covariance has");
  expect_message([&] { covariance_left_to_right(X, indefinite); }, "covariance_left_to_right: the covariance is not");
  expect_message([&] { propagate_compose_fourth_order(X, good, X, indefinite); },
                 "propagate_compose_fourth_order: the covariance of the second input is not positive");
  typename G::Tangent tau = G::Tangent::Zero();
  tau(0) = std::numeric_limits<S>::infinity();
  expect_message([&] { propagate_exp<G>(tau, good); }, "propagate_exp: the tangent vector has a non-finite entry");
  expect_message([&] { propagate_exp<G>(G::Tangent::Zero(), indefinite); },
                 "propagate_exp: the covariance of the tangent vector is not positive semidefinite");
  using PointCov = Eigen::Matrix<S, G::Dim, G::Dim>;
  typename G::Point p = G::Point::Zero();
  expect_message([&] { propagate_act(X, good, p, PointCov(-PointCov::Identity())); },
                 "propagate_act: the covariance of the point is not positive semidefinite");
  p(0) = std::numeric_limits<S>::quiet_NaN();
  expect_message([&] { propagate_act(X, good, p, PointCov::Zero()); },
                 "propagate_act: the point has a non-finite entry");
  expect_message([&] { propagate_interpolate(X, good, X, good, std::numeric_limits<S>::quiet_NaN()); },
                 "propagate_interpolate: the interpolation parameter t is");
  // correlated inputs: each marginal is fine, the joint covariance is not (|correlation| > 1)
  expect_message([&] { propagate_compose(X, good, X, good, CovOf<G>(S(2) * good)); },
                 "propagate_compose: the joint covariance");
  // a zero covariance (a certain input) is fine
  EXPECT_EQ(propagate_inverse(X, CovOf<G>::Zero()).covariance, CovOf<G>::Zero());
}

#ifdef KINEMA_HAVE_CERES
// The propagation is templated on the scalar: with ceres::Jet its values are those in double.
template <class G>
class UncertaintyJet : public ::testing::Test {};
TYPED_TEST_SUITE(UncertaintyJet, test::DoubleGroups, test::GroupNames);

TYPED_TEST(UncertaintyJet, JetScalarsGiveTheDoubleValues) {
  using G = TypeParam;
  using J = ceres::Jet<double, 2>;
  using GJ = typename LieGroupTraits<G>::template Rebind<J>;
  auto rng = test::make_rng(7060);
  const G a = random_element<G>(rng, 0.2, 2.5), b = random_element<G>(rng, 0.2, 2.5);
  const Mat<G::DoF> Sa = random_covariance<G::DoF>(0.1, rng), Sb = random_covariance<G::DoF>(0.1, rng);
  for (Perturbation side : kSides) {
    const auto d = propagate_compose_fourth_order(a, Sa, b, Sb, side);
    const auto j =
        propagate_compose_fourth_order(a.template cast<J>(), TangentCovariance<GJ>(Sa.template cast<J>()),
                                       b.template cast<J>(), TangentCovariance<GJ>(Sb.template cast<J>()), side);
    const Mat<G::DoF> values = j.covariance.unaryExpr([](const J& x) { return x.a; });
    EXPECT_LT(relative_difference(values, d.covariance), 1e-14);
    const auto between = propagate_between(a.template cast<J>(), TangentCovariance<GJ>(Sa.template cast<J>()),
                                           b.template cast<J>(), TangentCovariance<GJ>(Sb.template cast<J>()), side);
    const Mat<G::DoF> between_values = between.covariance.unaryExpr([](const J& x) { return x.a; });
    EXPECT_LT(relative_difference(between_values, propagate_between(a, Sa, b, Sb, side).covariance), 1e-14);
  }
}
#endif

}  // namespace
