#include "arrays.hpp"

#include <cmath>
#include <sstream>

namespace compliant::python {

namespace {

std::string shapeText(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

// Real dtypes only: numpy would turn complex into its real part and strings into numbers.
py::array realArray(const py::handle& obj, const char* name) {
  py::array a = py::array::ensure(obj);
  if (!a)
    throw py::type_error(std::string(name) + ": expected an array of real numbers, got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  const char kind = a.dtype().kind();
  if (kind == 'b')
    throw py::type_error(std::string(name) + ": expected real numbers, got bool (convert it explicitly if meant)");
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(std::string(name) + ": expected real numbers, got " + std::string(py::str(a.dtype())));
  return a;
}

}  // namespace

VectorArg::VectorArg(const py::handle& obj, const char* name, Eigen::Index n) : name_(name) {
  const py::array a = realArray(obj, name);
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n)) {
    std::ostringstream s;
    s << name << ": expected shape (" << (n >= 0 ? std::to_string(n) : std::string("n")) << ",), got " << shapeText(a);
    throw py::value_error(s.str());
  }
  array_ = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  data_ = array_.data();
  size_ = static_cast<Eigen::Index>(array_.shape(0));
}

const VectorArg& VectorArg::requireFinite() const {
  for (Eigen::Index j = 0; j < size_; ++j)
    if (!std::isfinite(data_[j]))
      throw py::value_error(std::string(name_) + "[" + std::to_string(j) + "] is not finite (" +
                            std::to_string(data_[j]) + ")");
  return *this;
}

Eigen::MatrixXd matrixArg(const py::handle& obj, const char* name, Eigen::Index rows, Eigen::Index cols) {
  const py::array a = realArray(obj, name);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    std::ostringstream s;
    s << name << ": expected shape (" << (rows >= 0 ? std::to_string(rows) : std::string("m")) << ", "
      << (cols >= 0 ? std::to_string(cols) : std::string("n")) << "), got " << shapeText(a);
    throw py::value_error(s.str());
  }
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(d.data(), d.shape(0), d.shape(1));
}

Eigen::Quaterniond quaternionArg(const py::handle& obj, const char* name) {
  const VectorArg v(obj, name, 4);
  v.requireFinite();
  const Eigen::Vector4d w = v.map();
  if (w.norm() < 1e-9) throw py::value_error(std::string(name) + ": expected a unit quaternion (w, x, y, z), got zero");
  return Eigen::Quaterniond(w[0], w[1], w[2], w[3]).normalized();
}

namespace {

std::string typeName(const py::handle& obj) { return py::str(py::type::handle_of(obj).attr("__name__")); }

// An integer argument as a Python int (operator.index semantics: int and numpy integers, not float or bool).
py::int_ integerArg(const py::handle& obj, const char* name) {
  if (PyBool_Check(obj.ptr()) || !PyIndex_Check(obj.ptr()))
    throw py::type_error(std::string(name) + ": expected an integer, got " + typeName(obj));
  return py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
}

}  // namespace

std::size_t countArg(const py::handle& obj, const char* name) {
  const py::int_ v = integerArg(obj, name);
  if (PyObject_RichCompareBool(v.ptr(), py::int_(0).ptr(), Py_LT) == 1)
    throw py::value_error(std::string(name) + ": expected an integer >= 0, got " + std::string(py::str(py::handle(v))));
  const unsigned long long n = PyLong_AsUnsignedLongLong(v.ptr());
  if (PyErr_Occurred()) throw py::error_already_set();  // OverflowError beyond 2^64
  return static_cast<std::size_t>(n);
}

std::optional<int> seedArg(const py::handle& obj, const char* name) {
  if (obj.is_none()) return std::nullopt;
  const py::int_ v = integerArg(obj, name);
  const long long s = PyLong_AsLongLong(v.ptr());
  if ((s == -1 && PyErr_Occurred()) || s < 0 || s > 2147483647LL) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + ": expected an integer in [0, 2**31), got " +
                          std::string(py::str(py::handle(v))));
  }
  return static_cast<int>(s);
}

py::array_t<double> toNumpy(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(v.size());
  Eigen::Map<Eigen::VectorXd>(out.mutable_data(), v.size()) = v;
  return out;
}

py::array_t<double> matrixToNumpy(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(out.mutable_data(), m.rows(), m.cols()) = m;
  return out;
}

py::dict poseDict(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  py::dict d;
  d["position"] = toNumpy(Eigen::VectorXd(pose.translation()));
  d["quaternion"] = toNumpy(Eigen::VectorXd(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())));
  d["matrix"] = matrixToNumpy(Eigen::MatrixXd(pose.matrix()));
  return d;
}

}  // namespace compliant::python
