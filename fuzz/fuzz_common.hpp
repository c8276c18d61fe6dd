// Shared by the libFuzzer targets: the input as a stream, and the invariants every parsed pose
// must satisfy. A reader may throw kinema::io::ParseError and nothing else; anything else (another
// exception, a crash, a sanitizer report, a leak, a failed invariant) is a finding.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "kinema/se3.hpp"

namespace kinema::fuzz {

inline std::istringstream as_stream(const std::uint8_t* data, std::size_t size) {
  return std::istringstream(std::string(reinterpret_cast<const char*>(data), size));
}

[[noreturn]] inline void violated(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

inline void check(bool ok, const char* what) {
  if (!ok) violated(what);
}

// Finite translation, unit quaternion (the readers normalise what they accept).
inline void check_pose(const SE3d& T) {
  check(T.translation().allFinite(), "non-finite translation accepted");
  check(T.rotation().quaternion().coeffs().allFinite(), "non-finite quaternion accepted");
  check(std::abs(T.rotation().quaternion().norm() - 1.0) < 1e-12, "non-unit quaternion returned");
}

}  // namespace kinema::fuzz
