// Point<World> + Vector<Body>: adding coordinates expressed in different frames.
// expect: static assertion failed: kinema frame mismatch
// expect: operands_must_share_a_frame<World, Body>
#include "frames_common.hpp"

int main() {
  kinema::Point<World> p_W(1, 2, 3);
  kinema::Vector<Body> v_B(0, 0, 1);
  auto bad = p_W + v_B;
  (void)bad;
  return 0;
}
