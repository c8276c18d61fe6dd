// Pose<World, Body> * Pose<Camera, Lidar>: the inner frames Body and Camera differ.
// expect: static assertion failed: kinema frame mismatch
// expect: inner_frames_must_match<Body, Camera>
#include "frames_common.hpp"

int main() {
  kinema::Pose<World, Body> T_WB;
  kinema::Pose<Camera, Lidar> T_CL;
  auto bad = T_WB * T_CL;
  (void)bad;
  return 0;
}
