// Pose<World, Body>.between(Pose<Camera, Lidar>): T_BW * T_CL needs World == Camera.
// expect: static assertion failed: kinema frame mismatch
// expect: outer_frames_must_match<World, Camera>
#include "frames_common.hpp"

int main() {
  kinema::Pose<World, Body> T_WB;
  kinema::Pose<Camera, Lidar> T_CL;
  auto bad = T_WB.between(T_CL);
  (void)bad;
  return 0;
}
