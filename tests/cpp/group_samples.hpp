// Per-group sample generators for the generic test suites: tangent vectors with a chosen rotation
// angle and translation scale, and the fixed special elements every group is tested at.
#pragma once

#include <kinema/se2.hpp>
#include <kinema/se3.hpp>
#include <kinema/so2.hpp>
#include <kinema/so3.hpp>

#include "test_support.hpp"

namespace kinema::test {

template <class G>
struct GroupSamples;

template <class S>
struct GroupSamples<SO3<S>> {
  static constexpr const char* name = "SO3";
  static double rotation_angle(const SO3<S>& X) { return double(X.angle()); }
  static typename SO3<S>::Tangent tangent(double angle, double /*translation*/, std::mt19937_64& rng) {
    return random_unit_vector<S>(rng) * S(angle);
  }
};
template <class S>
struct GroupSamples<SO2<S>> {
  static constexpr const char* name = "SO2";
  static double rotation_angle(const SO2<S>& X) { return std::abs(double(X.angle())); }
  static typename SO2<S>::Tangent tangent(double angle, double /*translation*/, std::mt19937_64& rng) {
    return typename SO2<S>::Tangent(S(std::bernoulli_distribution(0.5)(rng) ? angle : -angle));
  }
};
template <class S>
struct GroupSamples<SE3<S>> {
  static constexpr const char* name = "SE3";
  static double rotation_angle(const SE3<S>& X) { return double(X.rotation().angle()); }
  static typename SE3<S>::Tangent tangent(double angle, double translation, std::mt19937_64& rng) {
    const Eigen::Matrix<S, 3, 1> rho = random_unit_vector<S>(rng) * S(translation);
    const Eigen::Matrix<S, 3, 1> theta = random_unit_vector<S>(rng) * S(angle);
    typename SE3<S>::Tangent t;
    t.template head<3>() = rho;
    t.template tail<3>() = theta;
    return t;
  }
};
template <class S>
struct GroupSamples<SE2<S>> {
  static constexpr const char* name = "SE2";
  static double rotation_angle(const SE2<S>& X) { return std::abs(double(X.angle())); }
  static typename SE2<S>::Tangent tangent(double angle, double translation, std::mt19937_64& rng) {
    const Eigen::Matrix<S, 3, 1> u = random_unit_vector<S>(rng);
    const Eigen::Matrix<S, 2, 1> d = u.template head<2>().normalized();
    return typename SE2<S>::Tangent(d(0) * S(translation), d(1) * S(translation),
                                    S(std::bernoulli_distribution(0.5)(rng) ? angle : -angle));
  }
};

// Fixed special elements (identity, tiny angles, near π, large and small translations) followed
// by `n_random` random ones.
template <class G>
std::vector<G> special_and_random_elements(int n_random, std::uint64_t salt) {
  auto rng = make_rng(salt);
  std::vector<G> out{G::identity()};
  for (double a : {1e-12, 1e-8, 1e-5, 0.3, 1.5, kPi - 1e-6, kPi - 1e-3})
    for (double tr : {0.0, 1e-6, 1.0, 1e3}) out.push_back(G::exp(GroupSamples<G>::tangent(a, tr, rng)));
  for (int i = 0; i < n_random; ++i) {
    if constexpr (LieGroupTraits<G>::has_translation)
      out.push_back(G::random(rng, 2.0));
    else
      out.push_back(G::random(rng));
  }
  return out;
}

}  // namespace kinema::test
