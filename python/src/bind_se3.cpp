// SE(3): the generic Lie-group API (SciPy's RigidTransform names are composed in Python).
#include "binding.hpp"

namespace kinema::python {

void bind_se3(nb::module_& m) { bind_group<kinema::SE3>(m, "se3"); }

}  // namespace kinema::python
