// Frame tags shared by the compile-fail snippets.
#pragma once
#include <kinema/frames.hpp>

struct World {};
struct Body {};
struct Camera {};
struct Lidar {};
