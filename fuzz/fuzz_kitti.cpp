// libFuzzer target: parse_kitti on arbitrary bytes; what parses must satisfy the invariants and
// survive a write/read round trip.
#include "fuzz_common.hpp"
#include "kinema/io/kitti.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kinema;
  auto in = fuzz::as_stream(data, size);
  std::vector<SE3d> poses;
  try {
    poses = io::parse_kitti(in, "fuzz.kitti");
  } catch (const io::ParseError&) {
    return 0;
  }
  fuzz::check(!poses.empty(), "no poses returned without an error");
  for (const SE3d& T : poses) {
    fuzz::check_pose(T);
    const Eigen::Matrix3d R = T.rotation_matrix();
    fuzz::check((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12,
                "returned rotation is not orthonormal");
    fuzz::check(R.determinant() > 0, "returned rotation has det < 0");
  }
  std::stringstream ss;
  io::write_kitti(ss, poses);
  std::vector<SE3d> back;
  try {
    back = io::parse_kitti(ss, "roundtrip.kitti");
  } catch (const io::ParseError& e) {
    fuzz::violated(e.what());
  }
  fuzz::check(back.size() == poses.size(), "round trip changed the number of poses");
  for (std::size_t k = 0; k < poses.size(); ++k)
    fuzz::check(back[k].translation() == poses[k].translation(), "round trip changed a translation");
  return 0;
}
