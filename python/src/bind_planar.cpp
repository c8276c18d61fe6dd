// SO(2) and SE(2): the generic Lie-group API.
#include "binding.hpp"

namespace kinema::python {

void bind_planar(nb::module_& m) {
  bind_group<kinema::SO2>(m, "so2");
  bind_group<kinema::SE2>(m, "se2");
}

}  // namespace kinema::python
