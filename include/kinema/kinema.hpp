// kinema: rotations, rigid transformations and their Lie groups. The umbrella header.
#pragma once

#include "kinema/core/lie_group_base.hpp"
#include "kinema/core/scalar.hpp"
#include "kinema/core/series.hpp"
#include "kinema/geometry.hpp"
#include "kinema/rotation/euler.hpp"
#include "kinema/rotation/matrix.hpp"
#include "kinema/rotation/quaternion.hpp"
#include "kinema/rotation/skew.hpp"
#include "kinema/se2.hpp"
#include "kinema/se3.hpp"
#include "kinema/so2.hpp"
#include "kinema/so3.hpp"
