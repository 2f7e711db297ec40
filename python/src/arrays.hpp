// numpy ↔ Eigen at the binding's boundary (non-real-time). Every array argument is checked here, with an
// error that names the argument and says what was expected:
//   ValueError "q: expected shape (7,), got (6,)"     TypeError "q: expected real numbers, got complex128"
// A float64 C-contiguous array is used in place (an Eigen::Map over its buffer, no copy); other real dtypes
// (signed and unsigned integers, float16/32, longdouble) and sequences of numbers are converted to float64 once.
// bool arrays are refused (TypeError): True as 1 rad is a bug in the caller, never an intent. Outputs are
// float64 numpy arrays.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>

namespace compliant::python {

namespace py = pybind11;

// A float64 view of a Python array argument; keeps the (possibly converted) array alive.
class VectorArg {
 public:
  // Checks dtype and shape (n,); n < 0 accepts any length.
  VectorArg(const py::handle& obj, const char* name, Eigen::Index n);
  Eigen::Map<const Eigen::VectorXd> map() const { return {data_, size_}; }
  Eigen::Index size() const { return size_; }
  // Raises ValueError "<name>[j] is not finite" for the first NaN / Inf.
  const VectorArg& requireFinite() const;

 private:
  py::array_t<double, py::array::c_style | py::array::forcecast> array_;
  const char* name_;
  const double* data_ = nullptr;
  Eigen::Index size_ = 0;
};

// A float64 (rows × cols) matrix argument, row-major as numpy writes it; rows/cols < 0: any.
Eigen::MatrixXd matrixArg(const py::handle& obj, const char* name, Eigen::Index rows, Eigen::Index cols);

// A unit quaternion (w, x, y, z) argument, normalised; ValueError when not finite or of norm ~0.
Eigen::Quaterniond quaternionArg(const py::handle& obj, const char* name);

// A count argument (step(n)): a Python integer (or numpy integer) >= 0. TypeError "<name>: expected an
// integer, got float" for a float, bool or anything else, ValueError "<name>: expected >= 0, got -1".
std::size_t countArg(const py::handle& obj, const char* name);
// A run index / seed argument: an integer in [0, 2^31); None passes as std::nullopt. Errors as countArg's.
std::optional<int> seedArg(const py::handle& obj, const char* name);

// Copies into new numpy arrays (the caller owns them; nothing aliases C++ storage that may change).
py::array_t<double> toNumpy(const Eigen::Ref<const Eigen::VectorXd>& v);
py::array_t<double> matrixToNumpy(const Eigen::Ref<const Eigen::MatrixXd>& m);
// {"position": (3,), "quaternion": (4,) w, x, y, z, "matrix": (4, 4)}
py::dict poseDict(const Eigen::Isometry3d& pose);

}  // namespace compliant::python
