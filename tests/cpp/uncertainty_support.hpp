// Shared helpers of the uncertainty tests (test_uncertainty.cpp, test_uncertainty_properties.cpp,
// test_uncertainty_compounding.cpp): random covariances and elements, the perturbation of an
// element on either side, relative differences of matrices, and the fixture of the exact properties.
#pragma once

#include <kinema/geometry/uncertainty.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "group_samples.hpp"
#include "test_support.hpp"

namespace kinema::test {

inline constexpr Perturbation kSides[] = {Perturbation::right, Perturbation::left};

template <int N>
using Mat = Eigen::Matrix<double, N, N>;
template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

// A random covariance with standard deviations in [σ/2, σ] and a random correlation (the Gram
// matrix of N random vectors, plus N·I to keep it well conditioned, scaled to unit diagonal).
template <int N>
Mat<N> random_covariance(double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> uniform(0.5, 1.0);
  Mat<N> A;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) A(i, j) = normal(rng);
  const Mat<N> gram = A * A.transpose() + double(N) * Mat<N>::Identity();
  Vec<N> scale;
  for (int i = 0; i < N; ++i) scale(i) = sigma * uniform(rng) / std::sqrt(gram(i, i));
  const Mat<N> cov = scale.asDiagonal() * gram * scale.asDiagonal();
  return 0.5 * (cov + cov.transpose());
}

template <class G>
G perturbed(const G& X, const typename G::Tangent& xi, Perturbation side) {
  return side == Perturbation::right ? X.plus(xi) : X.lplus(xi);
}
template <class G>
typename G::Tangent perturbation_about(const G& X, const G& mean, Perturbation side) {
  return side == Perturbation::right ? X.minus(mean) : X.lminus(mean);
}

// A random element: rotation angle in [angle_min, angle_max], translation norm in [0.5, 2].
template <class G>
G random_element(std::mt19937_64& rng, double angle_min, double angle_max) {
  std::uniform_real_distribution<double> angle(angle_min, angle_max), translation(0.5, 2.0);
  return G::exp(GroupSamples<G>::tangent(angle(rng), translation(rng), rng));
}

// Relative difference of two matrices, in double.
template <class A, class B>
double relative_difference(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  const auto ad = a.template cast<double>().eval();
  const auto bd = b.template cast<double>().eval();
  return (ad - bd).norm() / std::max(bd.norm(), 1e-300);
}

// ---- the exact properties (test_uncertainty_properties.cpp, test_uncertainty_compounding.cpp) -----

// The typed suite of the exact properties, over every group of group_list.hpp in double and float;
// its tests are in two files, so that the two halves compile in parallel.
template <class G>
class UncertaintyProperties : public ::testing::Test {};

template <class G>
using CovOf = TangentCovariance<G>;

template <class G>
CovOf<G> random_cov_of(double sigma, std::mt19937_64& rng) {
  return random_covariance<G::DoF>(sigma, rng).template cast<typename G::Scalar>();
}

// The elements the exact properties run at: the special elements of group_samples.hpp with
// translations up to 1 (where Ad's conditioning stays moderate) and random ones.
template <class G>
std::vector<G> property_elements(std::uint64_t salt) {
  std::vector<G> out;
  for (const G& X : special_and_random_elements<G>(sample_count(200), salt))
    if (translation_scale(X) <= 1.0 + 1e-9) out.push_back(X);
  return out;
}

}  // namespace kinema::test
