// An untagged SE3d does not silently become a tagged pose: the conversion is explicit.
// expect: conversion from .*SE3<double>.* to .*Pose<World, Body>
#include "frames_common.hpp"

int main() {
  kinema::SE3d T;
  kinema::Pose<World, Body> bad = T;
  (void)bad;
  return 0;
}
