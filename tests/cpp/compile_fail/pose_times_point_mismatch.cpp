// Pose<World, Body> * Point<World>: the point is in World, the pose takes points in Body.
// expect: static assertion failed: kinema frame mismatch
// expect: inner_frames_must_match<Body, World>
#include "frames_common.hpp"

int main() {
  kinema::Pose<World, Body> T_WB;
  kinema::Point<World> p_W(1, 2, 3);
  auto bad = T_WB * p_W;
  (void)bad;
  return 0;
}
