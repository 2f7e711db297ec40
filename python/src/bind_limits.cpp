// Python bindings of the power and force limits and of damping by design (ControllerOptions::limits,
// ::damping_design): plain option records, checked by the controller's constructor like the C++ ones.
#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

#include "arrays.hpp"
#include "bindings.hpp"
#include "compliant/control/controller_options.hpp"
#include "option_properties.hpp"

namespace py = pybind11;

namespace compliant::python {

void bindLimits(py::module_& m) {
  py::class_<PowerForceLimits> limits(m, "PowerForceLimits",
                                      "Limits on the task spring's pull, the tool speed and the energy a gain rise "
                                      "injects (control/power_force_limits.hpp); inf = off, the default.");
  limits.def(py::init<>())
      .def(
          "copy", [](const PowerForceLimits& l) { return PowerForceLimits(l); }, "An independent copy.");
  defineOptionProperties(limits, powerForceLimitTable());

  py::class_<DampingDesignOptions> design(m, "DampingDesignOptions",
                                          "Damping from ratios and the arm's inertia instead of the gains' D "
                                          "(control/damping_design.hpp); off by default.");
  design.def(py::init<>())
      .def(
          "copy", [](const DampingDesignOptions& d) { return DampingDesignOptions(d); }, "An independent copy.");
  defineOptionProperties(design, dampingDesignOptionTable());
}

}  // namespace compliant::python
