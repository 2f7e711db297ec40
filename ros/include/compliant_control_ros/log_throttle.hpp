// RefusalThrottle: rate limit for the logs of refused input, per reason class, so that a flood of bad
// input (alternating reasons or not) cannot flood /rosout. A reason's class is its input ("setpoint",
// "command", ...) and its text with the varying parts taken out (numbers, quoted names), so "joint 'a': NaN"
// and "joint 'b': NaN" are one class and "NaN" and "wrong size" two. The first refusal of a class is logged
// at once, then at most one line per `period` for that class, carrying the count of refusals of the class
// that were not logged since; and at most `max_lines` lines per `period` per input over all its classes.
// One per arm; non-real-time, single thread (the arm's).
#pragma once

#include <cctype>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

namespace compliant::ros_bridge {

class RefusalThrottle {
 public:
  explicit RefusalThrottle(double period = 1.0, int max_lines = 10) : period_(period), max_lines_(max_lines) {}

  // A refusal on `input` for `reason` at time `now` [s, a monotonic clock]. True: log it now; `suppressed`
  // is the number of refusals of its class not logged since that class's last line. False: counted only.
  bool admit(const std::string& input, const std::string& reason, double now, std::uint64_t& suppressed) {
    if (classes_.size() > kMaxClasses) classes_.clear();  // bounded memory, whatever the input
    Entry& e = classes_[input + ": " + classOf(reason)];
    Budget& b = inputs_[input];
    if (now - b.window_start >= period_) {
      b.window_start = now;
      b.lines = 0;
    }
    if (now - e.last < period_ || b.lines >= max_lines_) {
      ++e.suppressed;
      return false;
    }
    ++b.lines;
    suppressed = e.suppressed;
    e.suppressed = 0;
    e.last = now;
    return true;
  }

  // The class of a reason: the text without digits, signs, decimal points and what is between quotes.
  static std::string classOf(const std::string& reason) {
    std::string c;
    bool quoted = false;
    for (const char ch : reason) {
      if (ch == '\'') {
        quoted = !quoted;
        c += ch;
      } else if (!quoted && !std::isdigit(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-' && ch != '+' &&
                 ch != 'e') {
        c += ch;
      }
    }
    return c;
  }

 private:
  static constexpr std::size_t kMaxClasses = 256;
  struct Entry {
    double last = -std::numeric_limits<double>::infinity();  // [s] time of the class's last line
    std::uint64_t suppressed = 0;
  };
  struct Budget {
    double window_start = -std::numeric_limits<double>::infinity();
    int lines = 0;
  };
  double period_;  // [s]
  int max_lines_;
  std::map<std::string, Entry> classes_;
  std::map<std::string, Budget> inputs_;
};

}  // namespace compliant::ros_bridge
