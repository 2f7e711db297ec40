// Ctrl-C for the long calls of the binding (FrankSim.step, run_scenario), which run with the GIL released:
// Python runs its signal handlers only when it gets the interpreter back, so these calls look every few
// thousand periods themselves.
#pragma once

#include <pybind11/pybind11.h>

namespace compliant::python {

// Runs Python's signal handlers (the GIL taken back briefly); a handler's exception (KeyboardInterrupt)
// propagates as error_already_set through the caller's C++ frames, which are exception-safe.
inline void checkSignals() {
  pybind11::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
}

}  // namespace compliant::python
