// Uncertainty propagation (geometry/uncertainty.hpp, docs/uncertainty.md), the exact properties
// over every group of group_list.hpp in double and float, first half: the side conversion, left
// propagation against right propagation converted, and known answers at every element (special
// elements near π included). The fourth-order compounding, bad input and ceres::Jet are in
// test_uncertainty_compounding.cpp, the Monte Carlo comparisons in test_uncertainty.cpp.
#include <kinema/geometry/uncertainty.hpp>

#include <Eigen/Eigenvalues>
#include <vector>

#include "group_list.hpp"
#include "uncertainty_support.hpp"

using namespace kinema;
using namespace kinema::test;

namespace {

TYPED_TEST_SUITE(UncertaintyProperties, test::AllGroups, test::GroupNames);

// Converting a covariance to the other side and back returns it; the left covariance is Ad Σ Adᵀ.
TYPED_TEST(UncertaintyProperties, SideConversionRoundTrips) {
  using G = TypeParam;
  using S = typename G::Scalar;
  auto rng = test::make_rng(7010);
  const double tol = 100 * test::eps<S>();
  for (const G& X : property_elements<G>(7011)) {
    const CovOf<G> right = random_cov_of<G>(0.1, rng);
    const CovOf<G> left = covariance_right_to_left(X, right);
    EXPECT_LT(relative_difference(left, X.Adjoint() * right * X.Adjoint().transpose()), tol);
    EXPECT_LT(relative_difference(covariance_left_to_right(X, left), right), tol);
    EXPECT_LT(relative_difference(convert_covariance(X, left, Perturbation::left, Perturbation::right), right), tol);
    EXPECT_EQ(convert_covariance(X, right, Perturbation::right, Perturbation::right), right);
    EXPECT_TRUE(test::first_bitwise_difference(left, CovOf<G>(left.transpose())).empty()) << "not symmetric";
  }
}

// Propagating on the left equals propagating on the right and converting: for every operation, the
// inputs' covariances converted to the left, propagated with the left Jacobians, give the right
// result converted to the left (group outputs) or the right result itself (vector outputs).
TYPED_TEST(UncertaintyProperties, LeftPropagationIsRightPropagationConverted) {
  using G = TypeParam;
  using S = typename G::Scalar;
  constexpr int P = G::Dim;
  using PointCov = Eigen::Matrix<S, P, P>;
  auto rng = test::make_rng(7020);
  const double tol = 2000 * test::eps<S>();
  const std::vector<G> elements = property_elements<G>(7021);
  for (size_t k = 0; k < elements.size(); ++k) {
    const G& a = elements[k];
    const G& b = elements[(k * 7 + 3) % elements.size()];
    const CovOf<G> Sa = random_cov_of<G>(0.1, rng), Sb = random_cov_of<G>(0.1, rng);
    const CovOf<G> Sab = CovOf<G>(0.3 * Sa * Sb / (Sa.norm() + Sb.norm()));  // a small cross term
    const CovOf<G> La = covariance_right_to_left(a, Sa), Lb = covariance_right_to_left(b, Sb);
    const CovOf<G> Lab = a.Adjoint() * Sab * b.Adjoint().transpose();
    auto check = [&](const auto& right, const auto& left, const char* what) {
      EXPECT_LT(relative_difference(covariance_right_to_left(right.mean, right.covariance), left.covariance), tol)
          << what << " at element " << k;
    };
    check(propagate_compose(a, Sa, b, Sb), propagate_compose(a, La, b, Lb, Perturbation::left), "compose");
    check(propagate_compose(a, Sa, b, Sb, Sab), propagate_compose(a, La, b, Lb, Lab, Perturbation::left),
          "compose (correlated)");
    check(propagate_inverse(a, Sa), propagate_inverse(a, La, Perturbation::left), "inverse");
    check(propagate_between(a, Sa, b, Sb), propagate_between(a, La, b, Lb, Perturbation::left), "between");
    check(propagate_between(a, Sa, b, Sb, Sab), propagate_between(a, La, b, Lb, Lab, Perturbation::left),
          "between (correlated)");
    // interpolate where Log(a⁻¹ b) is away from its cut
    const G c = a.plus(test::GroupSamples<G>::tangent(1.0, 0.5, rng));
    const CovOf<G> Lc = covariance_right_to_left(c, Sb), Lac = a.Adjoint() * Sab * c.Adjoint().transpose();
    check(propagate_interpolate(a, Sa, c, Sb, S(0.3)), propagate_interpolate(a, La, c, Lc, S(0.3), Perturbation::left),
          "interpolate");
    check(propagate_interpolate(a, Sa, c, Sb, S(1.7), Sab),
          propagate_interpolate(a, La, c, Lc, S(1.7), Lac, Perturbation::left), "interpolate (correlated)");
    const typename G::Tangent tau = test::GroupSamples<G>::tangent(1.2, 0.7, rng);
    check(propagate_exp<G>(tau, Sa), propagate_exp<G>(tau, Sa, Perturbation::left), "exp");
    // vector outputs: the same covariance from either side
    EXPECT_LT(relative_difference(propagate_log(c, covariance_left_to_right(c, Lc)).covariance,
                                  propagate_log(c, Lc, Perturbation::left).covariance),
              tol);
    const typename G::Point p = G::Point::Constant(S(0.7));
    const PointCov Sp = PointCov::Identity() * S(0.01);
    EXPECT_LT(relative_difference(propagate_act(a, Sa, p, Sp).covariance,
                                  propagate_act(a, La, p, Sp, Perturbation::left).covariance),
              tol);
  }
}

// Known answers that hold at every element: the inverse of the inverse gives back the covariance;
// a certain identity changes nothing; the relative pose of an element with itself (perfectly
// correlated, Σ_ab = Σ) is certain; log after exp gives back the covariance of τ; every result is
// exactly symmetric; the correlated overloads with a zero cross term equal the independent ones.
TYPED_TEST(UncertaintyProperties, KnownAnswersAtEveryElement) {
  using G = TypeParam;
  using S = typename G::Scalar;
  auto rng = test::make_rng(7030);
  const double tol = 1000 * test::eps<S>();
  const CovOf<G> zero = CovOf<G>::Zero();
  for (const G& X : property_elements<G>(7031))
    for (Perturbation side : kSides) {
      const CovOf<G> Sigma = random_cov_of<G>(0.1, rng);
      const auto inv = propagate_inverse(X, Sigma, side);
      EXPECT_LT(relative_difference(propagate_inverse(inv.mean, inv.covariance, side).covariance, Sigma), tol);
      EXPECT_LT(relative_difference(propagate_compose(X, Sigma, G::identity(), zero, side).covariance, Sigma), tol);
      EXPECT_LT(relative_difference(propagate_compose(G::identity(), zero, X, Sigma, side).covariance, Sigma), tol);
      const auto self = propagate_between(X, Sigma, X, Sigma, Sigma, side);
      EXPECT_LT(double(self.covariance.template cast<double>().norm()),
                tol * double(Sigma.template cast<double>().norm()));
      for (const auto& r : {propagate_compose(X, Sigma, X, Sigma, side), propagate_between(X, Sigma, X, Sigma, side),
                            propagate_inverse(X, Sigma, side)}) {
        EXPECT_TRUE(test::first_bitwise_difference(r.covariance, CovOf<G>(r.covariance.transpose())).empty());
        EXPECT_GE(double(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.covariance.template cast<double>())
                             .eigenvalues()
                             .minCoeff()),
                  -tol * double(r.covariance.template cast<double>().norm()));
      }
      const auto independent = propagate_compose(X, Sigma, X.inverse(), Sigma, side);
      const auto with_zero_cross = propagate_compose(X, Sigma, X.inverse(), Sigma, zero, side);
      EXPECT_TRUE(test::first_bitwise_difference(independent.covariance, with_zero_cross.covariance).empty());
    }
  // log ∘ exp on the tangent: Jr⁻¹(τ) Jr(τ) = I
  for (double angle : {0.0, 1e-8, 0.5, 2.0, 3.0}) {
    const typename G::Tangent tau = test::GroupSamples<G>::tangent(angle, 0.5, rng);
    const CovOf<G> Sigma = random_cov_of<G>(0.1, rng);
    for (Perturbation side : kSides) {
      const auto X = propagate_exp<G>(tau, Sigma, side);
      EXPECT_LT(relative_difference(propagate_log(X.mean, X.covariance, side).covariance, Sigma), 10 * tol)
          << "angle " << angle;
    }
  }
}

}  // namespace
