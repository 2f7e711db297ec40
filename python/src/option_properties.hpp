// Python properties from an option table (core/option_table.hpp): one property per row, named as the C++ field,
// with a docstring that carries the row's doc, unit and file range, so a new row is a new attribute with no
// binding code. A row the class already binds itself is left to that binding (a typed enum such as
// CollisionReaction, a setter with its own message); sections (sub-structs) are bound as their own classes.
// Vectors are numpy arrays in and out (finite entries); a 6x6 gain is a (6, 6) array; an enumeration without a
// Python enum is its name as a string.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "arrays.hpp"
#include "compliant/core/option_table.hpp"

namespace compliant::python {

// "doc [unit], file range [lo, hi]" (the parts a row has).
template <class S>
std::string optionDocstring(const OptionField<S>& f) {
  std::string doc = f.doc;
  if (*f.unit != '\0') doc += " [" + std::string(f.unit) + "]";
  if (f.kind == OptionKind::kEnum) doc += "; one of " + f.choiceList();
  const std::string range = describeRange(f);
  if (!range.empty())
    doc += "; range " + range + (f.scale != 1.0 ? " in the file's unit (" + std::string(f.key) + ")" : "");
  return doc;
}

template <class S, class... Options>
void defineOptionProperties(py::class_<S, Options...>& cls, const OptionTable<S>& table) {
  for (const OptionField<S>& f : table) {
    if (f.kind == OptionKind::kSection || py::hasattr(cls, f.name)) continue;
    const std::string doc = optionDocstring(f);
    switch (f.kind) {
      case OptionKind::kDouble:
        cls.def_property(
            f.name, [f](const S& s) { return f.getNumber(s); }, [f](S& s, double v) { f.setNumber(s, v); },
            doc.c_str());
        break;
      case OptionKind::kInt:
        cls.def_property(
            f.name, [f](const S& s) { return static_cast<long long>(f.getNumber(s)); },
            [f](S& s, long long v) { f.setNumber(s, static_cast<double>(v)); }, doc.c_str());
        break;
      case OptionKind::kBool:
        cls.def_property(
            f.name, [f](const S& s) { return f.getNumber(s) != 0.0; },
            [f](S& s, bool v) { f.setNumber(s, v ? 1.0 : 0.0); }, doc.c_str());
        break;
      case OptionKind::kEnum:
        cls.def_property(
            f.name, [f](const S& s) { return std::string(f.choiceName(f.get_enum(s))); },
            [f](S& s, const std::string& name) {
              for (const OptionChoice& c : f.choices)
                if (name == c.name) return f.set_enum(s, c.value);
              throw py::value_error(std::string(f.name) + ": expected one of " + f.choiceList() + ", got '" + name +
                                    "'");
            },
            doc.c_str());
        break;
      case OptionKind::kJointVector:
        cls.def_property(
            f.name, [f](const S& s) { return toNumpy(s.*f.vector); },
            [f](S& s, const py::handle& v) { s.*f.vector = VectorArg(v, f.name, -1).requireFinite().map(); },
            doc.c_str());
        break;
      case OptionKind::kVector6:
        cls.def_property(
            f.name, [f](const S& s) { return toNumpy(Eigen::VectorXd(s.*f.vector6)); },
            [f](S& s, const py::handle& v) { s.*f.vector6 = VectorArg(v, f.name, 6).map(); }, doc.c_str());
        break;
      case OptionKind::kMatrix6:
        cls.def_property(
            f.name, [f](const S& s) { return matrixToNumpy(Eigen::MatrixXd(s.*f.matrix6)); },
            [f](S& s, const py::handle& v) { s.*f.matrix6 = matrixArg(v, f.name, 6, 6); }, doc.c_str());
        break;
      case OptionKind::kString:
        cls.def_property(
            f.name, [f](const S& s) { return s.*f.text; }, [f](S& s, const std::string& v) { s.*f.text = v; },
            doc.c_str());
        break;
      case OptionKind::kSection: break;
    }
  }
}

}  // namespace compliant::python
