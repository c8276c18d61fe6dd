// Control: the correct uses compile (so the failures below fail for the frame check alone).
// expect-success
#include "frames_common.hpp"

int main() {
  kinema::Pose<World, Body> T_WB;
  kinema::Pose<Body, Camera> T_BC;
  kinema::Pose<World, Camera> T_WC = T_WB * T_BC;
  kinema::Pose<Camera, World> T_CW = T_WC.inverse();
  kinema::Point<World> p_W = T_WC * kinema::Point<Camera>(1, 2, 3);
  kinema::Vector<World> v_W = T_WB.rotation() * kinema::Vector<Body>(1, 0, 0);
  kinema::Pose<Body, Camera> again = T_WB.between(T_WC);
  (void)T_CW;
  (void)(p_W + v_W);
  (void)again;
  return 0;
}
