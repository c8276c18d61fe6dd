// A tagged pose does not silently lose its frames either.
// expect: conversion from .*Pose<World, Body>.* to .*SE3<double>
#include "frames_common.hpp"

int main() {
  kinema::Pose<World, Body> T_WB;
  kinema::SE3d bad = T_WB;
  (void)bad;
  return 0;
}
