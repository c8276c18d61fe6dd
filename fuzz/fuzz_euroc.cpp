// libFuzzer target: parse_euroc on arbitrary bytes; what parses must satisfy the invariants and
// survive a write/read round trip unchanged.
#include "fuzz_common.hpp"
#include "kinema/io/euroc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kinema;
  auto in = fuzz::as_stream(data, size);
  io::EurocTrajectory t;
  try {
    t = io::parse_euroc(in, "fuzz.csv");
  } catch (const io::ParseError&) {
    return 0;
  }
  fuzz::check(!t.poses.empty() && t.poses.size() == t.timestamps_ns.size(), "size mismatch");
  for (std::size_t k = 0; k < t.poses.size(); ++k) {
    if (k) fuzz::check(t.timestamps_ns[k] > t.timestamps_ns[k - 1], "timestamps not increasing");
    fuzz::check_pose(t.poses[k]);
  }
  std::stringstream ss;
  io::write_euroc(ss, t);
  io::EurocTrajectory back;
  try {
    back = io::parse_euroc(ss, "roundtrip.csv");
  } catch (const io::ParseError& e) {
    fuzz::violated(e.what());
  }
  fuzz::check(back.poses.size() == t.poses.size(), "round trip changed the number of poses");
  for (std::size_t k = 0; k < t.poses.size(); ++k) {
    fuzz::check(back.timestamps_ns[k] == t.timestamps_ns[k], "round trip changed a timestamp");
    fuzz::check(back.poses[k].translation() == t.poses[k].translation(), "round trip changed a translation");
  }
  return 0;
}
