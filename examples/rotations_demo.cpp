// Shows one rotation in every representation kinema offers, and a gimbal-lock case.
#include <kinema/kinema.hpp>

#include <cstdio>
#include <iostream>

using kinema::SO3d;

namespace {
void print_vector(const char* label, const Eigen::VectorXd& v) {
  std::printf("  %-40s", label);
  for (Eigen::Index i = 0; i < v.size(); ++i) std::printf(" % .9f", v(i));
  std::printf("\n");
}
void print_matrix(const char* label, const Eigen::Matrix3d& M) {
  std::printf("  %s\n", label);
  for (int r = 0; r < 3; ++r) std::printf("      [% .9f % .9f % .9f]\n", M(r, 0), M(r, 1), M(r, 2));
}
constexpr double deg = 3.14159265358979323846 / 180.0;
}  // namespace

int main() {
  // The attitude of a body B in the world W: yaw 30°, pitch 20°, roll 10° (aerospace 3-2-1).
  const double roll = 10 * deg, pitch = 20 * deg, yaw = 30 * deg;
  const SO3d R_WB = SO3d::from_rpy(roll, pitch, yaw);

  std::printf("One rotation R_WB (maps body coordinates to world: p_W = R_WB * p_B)\n");
  std::printf("built from roll 10 deg, pitch 20 deg, yaw 30 deg = Rz(yaw) Ry(pitch) Rx(roll)\n\n");
  print_matrix("rotation matrix R_WB:", R_WB.matrix());
  print_vector("quaternion (w, x, y, z):", R_WB.wxyz());
  print_vector("quaternion (x, y, z, w) [Eigen/ROS]:", R_WB.xyzw());
  print_vector("rotation vector (rad):", R_WB.to_rotation_vector());
  const auto aa = R_WB.to_axis_angle();
  print_vector("axis:", aa.axis);
  std::printf("  %-40s % .9f rad = % .6f deg\n", "angle:", aa.angle, aa.angle / deg);
  print_vector("Euler 3-2-1 \"ZYX\" (yaw,pitch,roll) deg:", R_WB.to_euler("ZYX") / deg);
  print_vector("Euler 3-1-3 \"ZXZ\" deg:", R_WB.to_euler("ZXZ") / deg);
  print_vector("roll, pitch, yaw (deg):", R_WB.to_rpy() / deg);
  print_matrix("3-2-1 DCM C_BI = R1(roll) R2(pitch) R3(yaw) (inertial -> body) = R_WB^T:",
               kinema::dcm_321(roll, pitch, yaw));

  std::printf("\nGimbal lock: pitch = 90 deg. Only yaw - roll is determined.\n");
  const SO3d locked = SO3d::from_rpy(25 * deg, 90 * deg, 40 * deg);
  bool lock = false;
  const Eigen::Vector3d ypr = locked.to_euler("ZYX", &lock);
  print_vector("input  (yaw, pitch, roll) deg:", Eigen::Vector3d(40, 90, 25));
  print_vector("to_euler(\"ZYX\") deg:", ypr / deg);
  std::printf("  %-40s %s (third angle set to 0; yaw absorbs yaw - roll = 15 deg)\n",
              "gimbal lock reported:", lock ? "yes" : "no");
  const bool same = SO3d::from_euler("ZYX", ypr).is_approx(locked, 1e-12);
  std::printf("  %-40s %s\n", "same rotation rebuilt from them:", same ? "yes" : "NO");
  return same && lock ? 0 : 1;
}
