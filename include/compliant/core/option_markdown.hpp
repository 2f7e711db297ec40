// An option table as a markdown table (docs/options.md is generated from every table this way; a test keeps the
// file equal to what the tables say). Non-real-time.
#pragma once

#include <string>

#include "compliant/core/option_table.hpp"

namespace compliant {

// A field's default, as held by a default-constructed struct, in the unit of its file key.
template <class S>
std::string describeDefault(const OptionField<S>& f, const S& defaults) {
  const auto list = [](const auto& v) {
    std::string out;
    for (Eigen::Index i = 0; i < v.size(); ++i) out += (i == 0 ? "" : ", ") + formatOptionNumber(v[i]);
    return "[" + out + "]";
  };
  const auto uniform = [&](const auto& v) {
    return (v.array() == v[0]).all() ? formatOptionNumber(v[0]) + " each" : list(v);
  };
  switch (f.kind) {
    case OptionKind::kDouble:
    case OptionKind::kInt: return formatOptionNumber(f.getNumber(defaults) / f.scale);
    case OptionKind::kBool: return f.getNumber(defaults) != 0.0 ? "true" : "false";
    case OptionKind::kEnum: return f.choiceName(f.get_enum(defaults));
    case OptionKind::kJointVector: {
      const Eigen::VectorXd& v = defaults.*f.vector;
      return v.size() == 0 ? "(see doc)" : uniform(v);
    }
    case OptionKind::kVector6: return uniform(defaults.*f.vector6);
    case OptionKind::kMatrix6: {
      const Matrix6d& m = defaults.*f.matrix6;
      if (m.isZero(0.0)) return "0";
      return "diag " + uniform(Eigen::VectorXd(m.diagonal()));
    }
    case OptionKind::kString: return (defaults.*f.text).empty() ? "\"\"" : "`" + defaults.*f.text + "`";
    case OptionKind::kSection: return "(a map)";
  }
  return "";
}

// "| key | kind | unit | default | range | doc |" rows (with a group column when `grouped`).
template <class S>
std::string optionTableMarkdown(const OptionTable<S>& table, bool grouped = false) {
  const S defaults = S();  // what a default-constructed struct holds
  std::string out = grouped ? "| group | key | kind | unit | default | range | doc |\n|---|---|---|---|---|---|---|\n"
                            : "| key | kind | unit | default | range | doc |\n|---|---|---|---|---|---|\n";
  for (const OptionField<S>& f : table) {
    std::string key = "`" + std::string(f.key) + "`";
    if (std::string(f.key) != f.name) key += " (field `" + std::string(f.name) + "`)";
    if (f.required) key += " (required)";
    std::string doc = f.doc;
    if (f.kind == OptionKind::kEnum) doc += "; one of " + f.choiceList();
    for (std::size_t at = doc.find('|'); at != std::string::npos; at = doc.find('|', at + 2)) doc.replace(at, 1, "\\|");
    if (grouped) out += "| " + std::string(f.group) + " ";
    out += "| " + key + " | " + toString(f.kind) + " | " + f.unit + " | " + describeDefault(f, defaults) + " | " +
           describeRange(f) + " | " + doc + " |\n";
  }
  return out;
}

}  // namespace compliant
