// Option tables: each options struct (ControllerOptions, GainSet, PlantOptions, ...) is described once, by one
// array of field descriptors — its name, the key files use, kind, unit, accepted range, group and a one-line
// doc — and every reader (the YAML loaders, the Python bindings, dynamic_reconfigure, docs/options.md) walks
// that array instead of keeping its own list. The default of a field is whatever a default-constructed struct
// holds; the table never repeats it. Adding an option to a struct is adding its row.
//
// A row reaches its field through a typed member pointer (one per kind); an enumeration is read and written
// as its int value with the names of `choices`. Set-up only: nothing here runs in the cycle.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "compliant/core/spatial.hpp"

namespace compliant {

enum class OptionKind {
  kDouble,
  kInt,  // int or std::uint32_t
  kBool,
  kEnum,         // written as one of `choices`' names
  kJointVector,  // one value per joint (n), or one value meaning n copies; empty = the struct's default
  kVector6,      // 6 values, or one meaning 6 copies
  kMatrix6,      // 6 values (the diagonal) or 36 (row-major, symmetric)
  kString,
  kSection,  // a nested map read by its own table or by hand (no accessor)
};
inline const char* toString(OptionKind kind) {
  switch (kind) {
    case OptionKind::kDouble: return "number";
    case OptionKind::kInt: return "integer";
    case OptionKind::kBool: return "bool";
    case OptionKind::kEnum: return "choice";
    case OptionKind::kJointVector: return "per joint";
    case OptionKind::kVector6: return "6 values";
    case OptionKind::kMatrix6: return "6x6";
    case OptionKind::kString: return "text";
    case OptionKind::kSection: return "map";
  }
  return "?";
}

struct OptionChoice {
  const char* name;
  int value;
};

template <class S>
struct OptionField {
  const char* name = "";  // the C++ field (and the Python attribute)
  const char* key = "";   // the key in a file: `name`, or another spelling ("observer.window" = a sub-map)
  OptionKind kind = OptionKind::kDouble;
  const char* unit = "";                                 // SI unit of the field ("" = none)
  double lo = -std::numeric_limits<double>::infinity();  // accepted range of the value (each element),
  double hi = std::numeric_limits<double>::infinity();   // in the unit of the file's key (see scale)
  const char* group = "";
  const char* doc = "";
  bool required = false;              // the file must give it
  double scale = 1.0;                 // field = scale · file value (a key in mm or µs for a field in m or s)
  std::vector<OptionChoice> choices;  // kEnum

  double S::*real = nullptr;
  int S::*integer = nullptr;
  std::uint32_t S::*count = nullptr;
  bool S::*flag = nullptr;
  Eigen::VectorXd S::*vector = nullptr;
  Vector6d S::*vector6 = nullptr;
  Matrix6d S::*matrix6 = nullptr;
  std::string S::*text = nullptr;
  int (*get_enum)(const S&) = nullptr;
  void (*set_enum)(S&, int) = nullptr;

  // Chained modifiers, so that a row reads as one line.
  OptionField& at(const char* file_key) {
    key = file_key;
    return *this;
  }
  OptionField& in(const char* group_name) {
    group = group_name;
    return *this;
  }
  OptionField& mandatory() {
    required = true;
    return *this;
  }
  OptionField& scaled(double factor) {
    scale = factor;
    return *this;
  }

  double getNumber(const S& s) const {
    if (real != nullptr) return s.*real;
    if (integer != nullptr) return s.*integer;
    if (count != nullptr) return s.*count;
    if (flag != nullptr) return s.*flag ? 1.0 : 0.0;
    return get_enum != nullptr ? get_enum(s) : 0.0;
  }
  void setNumber(S& s, double v) const {
    if (real != nullptr) s.*real = v;
    if (integer != nullptr) s.*integer = static_cast<int>(v);
    if (count != nullptr) s.*count = static_cast<std::uint32_t>(v);
    if (flag != nullptr) s.*flag = v != 0.0;
  }
  const char* choiceName(int value) const {
    for (const OptionChoice& c : choices)
      if (c.value == value) return c.name;
    return "?";
  }
  std::string choiceList() const {  // "a, b, c", sorted as the table lists them
    std::string out;
    for (const OptionChoice& c : choices) out += (out.empty() ? "" : ", ") + std::string(c.name);
    return out;
  }
  bool numeric() const { return kind == OptionKind::kDouble || kind == OptionKind::kInt || kind == OptionKind::kBool; }
};

template <class S>
using OptionTable = std::vector<OptionField<S>>;

// Row builders: the member pointer's type picks the kind.
template <class S>
OptionField<S> option(const char* name, double S::*m, const char* unit, double lo, double hi, const char* doc) {
  OptionField<S> f;
  f.name = f.key = name;
  f.kind = OptionKind::kDouble;
  f.unit = unit;
  f.lo = lo;
  f.hi = hi;
  f.doc = doc;
  f.real = m;
  return f;
}
template <class S>
OptionField<S> option(const char* name, int S::*m, const char* unit, double lo, double hi, const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), unit, lo, hi, doc);
  f.kind = OptionKind::kInt;
  f.integer = m;
  return f;
}
template <class S>
OptionField<S> option(const char* name, std::uint32_t S::*m, const char* unit, double lo, double hi, const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), unit, lo, hi, doc);
  f.kind = OptionKind::kInt;
  f.count = m;
  return f;
}
template <class S>
OptionField<S> option(const char* name, bool S::*m, const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), "", 0, 1, doc);
  f.kind = OptionKind::kBool;
  f.flag = m;
  return f;
}
template <class S>
OptionField<S> option(const char* name, std::string S::*m, const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), "", 0, 0, doc);
  f.kind = OptionKind::kString;
  f.text = m;
  return f;
}
template <class S>
OptionField<S> option(const char* name, Eigen::VectorXd S::*m, const char* unit, double lo, double hi,
                      const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), unit, lo, hi, doc);
  f.kind = OptionKind::kJointVector;
  f.vector = m;
  return f;
}
template <class S>
OptionField<S> option(const char* name, Vector6d S::*m, const char* unit, double lo, double hi, const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), unit, lo, hi, doc);
  f.kind = OptionKind::kVector6;
  f.vector6 = m;
  return f;
}
template <class S>
OptionField<S> option(const char* name, Matrix6d S::*m, const char* unit, double lo, double hi, const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), unit, lo, hi, doc);
  f.kind = OptionKind::kMatrix6;
  f.matrix6 = m;
  return f;
}
// A nested map (a sub-struct, a list of payloads) that its reader handles itself.
template <class S>
OptionField<S> section(const char* name, const char* doc) {
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), "", 0, 0, doc);
  f.kind = OptionKind::kSection;
  return f;
}

namespace detail {
template <class M>
struct MemberOf;
template <class S, class T>
struct MemberOf<T S::*> {
  using Struct = S;
  using Type = T;
};
}  // namespace detail

// An enumeration (or a bool spelled as two words): choice<&S::field>("key", {{"a", int(E::kA)}, ...}, doc).
template <auto Member>
OptionField<typename detail::MemberOf<decltype(Member)>::Struct> choice(const char* name,
                                                                        std::initializer_list<OptionChoice> choices,
                                                                        const char* doc) {
  using S = typename detail::MemberOf<decltype(Member)>::Struct;
  using E = typename detail::MemberOf<decltype(Member)>::Type;
  OptionField<S> f = option<S>(name, static_cast<double S::*>(nullptr), "", 0, 0, doc);
  f.kind = OptionKind::kEnum;
  f.choices = choices;
  f.get_enum = [](const S& s) { return static_cast<int>(s.*Member); };
  f.set_enum = [](S& s, int v) { s.*Member = static_cast<E>(v); };
  return f;
}

template <class S>
const OptionField<S>* findOption(const OptionTable<S>& table, const std::string& name) {
  for (const OptionField<S>& f : table)
    if (name == f.name || name == f.key) return &f;
  return nullptr;
}

// A number as the docs show it: "inf", "-inf", or the shortest of %g.
inline std::string formatOptionNumber(double v) {
  if (v == std::numeric_limits<double>::infinity()) return "inf";
  if (v == -std::numeric_limits<double>::infinity()) return "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// "[lo, hi]" of a numeric or vector field, "" for the kinds without a range.
template <class S>
std::string describeRange(const OptionField<S>& f) {
  switch (f.kind) {
    case OptionKind::kBool:
    case OptionKind::kEnum:
    case OptionKind::kString:
    case OptionKind::kSection: return "";
    default: return "[" + formatOptionNumber(f.lo) + ", " + formatOptionNumber(f.hi) + "]";
  }
}

}  // namespace compliant
