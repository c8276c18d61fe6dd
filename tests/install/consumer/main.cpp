#include <kinema/kinema.hpp>

#include <cmath>
#include <iostream>

int main() {
  const kinema::SO3d R = kinema::SO3d::exp(Eigen::Vector3d(0.1, -0.2, 0.3));
  const Eigen::Vector3d back = R.log();
  const bool ok = (back - Eigen::Vector3d(0.1, -0.2, 0.3)).norm() < 1e-15;
  std::cout << "consumer: log(exp(v)) = " << back.transpose() << (ok ? " ok" : " WRONG") << "\n";
  return ok ? 0 : 1;
}
