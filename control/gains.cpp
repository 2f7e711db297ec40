// The gain rules of gains.hpp: one check for every door a gain set comes through. It runs in the loop too (a
// gain command the controller receives), so it never allocates: the table is walked by reference, the
// eigenvalues come from a fixed-size solver and the reason goes into GainCheck's own buffers.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "compliant/control/gains.hpp"

namespace compliant {
namespace {

using Field = OptionField<GainSet>;

// Fills `check` as a refusal of `f` (element `index`, -1 for the whole field) with a printf-style detail.
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
bool refuse(GainCheck& check, const Field& f, int index, double value, const char* fmt, ...) {
  check.ok = false;
  check.field = f.name;
  check.key = f.key;
  check.index = index;
  check.value = value;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(check.detail, sizeof check.detail, fmt, args);
  va_end(args);
  if (index >= 0) {
    std::snprintf(check.reason, sizeof check.reason, "%s[%d]: %s", f.name, index, check.detail);
  } else {
    std::snprintf(check.reason, sizeof check.reason, "%s: %s", f.name, check.detail);
  }
  return false;
}

bool inRange(const Field& f, double v) { return std::isfinite(v) && v >= f.lo && v <= f.hi; }

bool checkValue(GainCheck& check, const Field& f, int index, double v) {
  if (!std::isfinite(v)) return refuse(check, f, index, v, "%g is not finite", v);
  if (!inRange(f, v)) return refuse(check, f, index, v, "%g is outside [%g, %g]", v, f.lo, f.hi);
  return true;
}

bool checkVector(GainCheck& check, const Field& f, const Eigen::VectorXd& v, Eigen::Index n) {
  if (v.size() != n) {
    return refuse(check, f, -1, static_cast<double>(v.size()), "expected %ld entries (one per joint), got %ld",
                  static_cast<long>(n), static_cast<long>(v.size()));
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (!checkValue(check, f, static_cast<int>(i), v[i])) return false;
  return true;
}

// Symmetric positive semi-definite, every eigenvalue within the row's range. The tolerances are relative to the
// matrix's size, so that a diagonal read from a file, or a PSD matrix rounded once, passes.
bool checkMatrix(GainCheck& check, const Field& f, const Matrix6d& m) {
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      if (!std::isfinite(m(r, c)))
        return refuse(check, f, -1, m(r, c), "element (%d, %d) = %g is not finite", r, c, m(r, c));
    }
  }
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  for (int r = 0; r < 6; ++r) {
    for (int c = r + 1; c < 6; ++c) {
      if (std::abs(m(r, c) - m(c, r)) > 1e-9 * scale)
        return refuse(check, f, -1, m(r, c), "not symmetric: (%d, %d) = %g but (%d, %d) = %g", r, c, m(r, c), c, r,
                      m(c, r));
    }
  }
  // Fixed-size: the solver's storage lives on the stack (no allocation, even in the loop).
  const Eigen::SelfAdjointEigenSolver<Matrix6d> solver(m, Eigen::EigenvaluesOnly);
  const Vector6d& eigen = solver.eigenvalues();  // ascending
  if (eigen[0] < f.lo - 1e-9 * scale)
    return refuse(check, f, -1, eigen[0], "not positive semi-definite (eigenvalue %g)", eigen[0]);
  if (eigen[5] > f.hi) return refuse(check, f, -1, eigen[5], "eigenvalue %g is outside [%g, %g]", eigen[5], f.lo, f.hi);
  return true;
}

// L_i > 0 needs L_i < L_p²/2 and, with the compensation on (L > 0), L_i < L·L_p (gains.hpp).
bool checkObserverStability(GainCheck& check, const Field& integral_row, const GainSet& g) {
  for (Eigen::Index i = 0; i < g.observer_integral.size(); ++i) {
    const double L = g.observer_gain[i], Lp = g.observer_proportional[i], Li = g.observer_integral[i];
    if (Li <= 0.0) continue;
    const double kim = 0.5 * Lp * Lp;
    if (!(Li < kim)) {
      return refuse(check, integral_row, static_cast<int>(i), Li,
                    "must be below Lp²/2 = %g for a stable friction observer (Lp = %g), got %g", kim, Lp, Li);
    }
    if (L > 0.0 && !(Li < L * Lp)) {
      return refuse(check, integral_row, static_cast<int>(i), Li,
                    "must be below L·Lp = %g for a stable friction observer (L = %g, Lp = %g), got %g", L * Lp, L, Lp,
                    Li);
    }
  }
  return true;
}

}  // namespace

GainCheck checkGains(const GainSet& g, Eigen::Index n) {
  GainCheck check;
  const Field* integral_row = nullptr;
  for (const Field& f : gainTable()) {
    bool ok = true;
    switch (f.kind) {
      case OptionKind::kJointVector: ok = checkVector(check, f, g.*f.vector, n); break;
      case OptionKind::kMatrix6: ok = checkMatrix(check, f, g.*f.matrix6); break;
      case OptionKind::kDouble: ok = checkValue(check, f, -1, g.*f.real); break;
      default: break;
    }
    if (!ok) return check;
    if (f.vector == &GainSet::observer_integral) integral_row = &f;
  }
  if (integral_row != nullptr) checkObserverStability(check, *integral_row, g);
  return check;
}

}  // namespace compliant
