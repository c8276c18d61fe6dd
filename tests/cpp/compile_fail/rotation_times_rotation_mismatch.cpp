// Rotation<World, Body> * Rotation<World, Body>: composing R_WB with R_WB (should be R_BC).
// expect: static assertion failed: kinema frame mismatch
// expect: inner_frames_must_match<Body, World>
#include "frames_common.hpp"

int main() {
  kinema::Rotation<World, Body> R_WB;
  auto bad = R_WB * R_WB;
  (void)bad;
  return 0;
}
