// compliant_replay: runs the compliant law over a recorded sequence of robot states and writes the
// commanded torque with every term of the law, so gains can be tuned offline from logged data.
//
//   compliant_replay --config config/gen3.yaml --input states.csv --output torques.csv [--arm arm]
//                    [--profile combined]
//
// Input CSV, one row per cycle (n = joints of the arm):
//   time, q_des_1..n, dq_des_1..n, q_1..n, dq_1..n, tau_J_1..n
// A header line is optional: the first row is a header only if none of its cells is a number; otherwise it
// is data, and a bad cell in it is reported like in any other row. An output that cannot be written (full
// disk, closed pipe) is an error naming the file and the system's reason, with exit status 1.
// Output CSV: time, tau_1..n, tau_joint_1..n, tau_task_1..n, tau_friction_1..n, gravity_1..n,
//             theta_n_1..n, dtheta_n_1..n, status
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/setup/controller_setup.hpp"

namespace {

using compliant::ControlOutput;

void writeHeader(std::ostream& out, std::size_t n) {
  out << "time";
  for (const char* name : {"tau", "tau_joint", "tau_task", "tau_friction", "gravity", "theta_n", "dtheta_n"}) {
    for (std::size_t i = 1; i <= n; ++i) out << ',' << name << '_' << i;
  }
  out << ",status\n";
}

void writeRow(std::ostream& out, double time, const ControlOutput& o, const compliant::FrictionObserver& obs) {
  out << time;
  for (const Eigen::VectorXd* v : {&o.tau, &o.tau_joint, &o.tau_task, &o.tau_friction, &o.gravity,
                                   &obs.nominalPosition(), &obs.nominalVelocity()}) {
    for (Eigen::Index i = 0; i < v->size(); ++i) out << ',' << (*v)[i];
  }
  out << ',' << compliant::toString(o.status) << '\n';
}

// True when the whole cell (surrounding blanks aside) is a number.
bool isNumber(const std::string& cell) {
  try {
    std::size_t used = 0;
    (void)std::stod(cell, &used);
    return cell.find_first_not_of(" \t\r", used) == std::string::npos;
  } catch (const std::exception&) {
    return false;
  }
}

// A header row: no cell of it is a number.
bool isHeader(const std::string& line) {
  std::stringstream cells(line);
  std::string cell;
  while (std::getline(cells, cell, ',')) {
    if (isNumber(cell)) return false;
  }
  return true;
}

// Throws when `out` has failed: the file and the reason (errno as the failed write left it).
void checkWritten(const std::ostream& out, const std::string& path, int error) {
  if (out) return;
  throw std::runtime_error("cannot write output '" + path + "': " +
                           (error != 0 ? std::string(std::strerror(error)) + " (errno " + std::to_string(error) + ")"
                                       : std::string("write failed")));
}

// Parses one CSV row into `values`; returns false with a reason.
bool parseRow(const std::string& line, std::vector<double>& values, std::string& reason) {
  values.clear();
  std::stringstream cells(line);
  std::string cell;
  while (std::getline(cells, cell, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(cell, &used));
      if (cell.find_first_not_of(" \t\r", used) != std::string::npos) throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      reason = "column " + std::to_string(values.size() + 1) + " is not a number: '" + cell + "'";
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Replay recorded robot states through the compliant controller"};
  std::string config, input, output, arm_name, profile;
  app.add_option("--config", config, "controller YAML (urdf, arms, options, profiles)")->required();
  app.add_option("--input", input, "states CSV: time, q_des, dq_des, q, dq, tau_J")->required();
  app.add_option("--output", output, "torques CSV to write")->required();
  app.add_option("--arm", arm_name, "arm of the configuration (default: the first)");
  app.add_option("--profile", profile, "gain profile (default: the configuration's initial profile)");
  CLI11_PARSE(app, argc, argv);

  try {
    const compliant::ControllerSetup setup = compliant::loadControllerSetup(config);
    const compliant::ArmSetup& arm = arm_name.empty() ? setup.arms.front() : setup.arm(arm_name);
    compliant::CompliantController controller(arm.model, arm.options,
                                              arm.profile(profile.empty() ? arm.initial_profile : profile));
    const auto n = static_cast<Eigen::Index>(arm.model.dof());
    const std::size_t columns = 1 + 5 * static_cast<std::size_t>(n);

    std::ifstream in(input);
    if (!in) throw std::runtime_error("cannot open input '" + input + "'");
    errno = 0;
    std::ofstream out(output);
    checkWritten(out, output, errno);
    out.precision(10);
    writeHeader(out, static_cast<std::size_t>(n));

    compliant::JointState state(n);
    compliant::JointTarget target(n);
    std::vector<double> v;
    std::string line, reason;
    double previous_time = 0.0;
    std::size_t line_number = 0, rows = 0;
    bool first = true;
    while (std::getline(in, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const bool header = first && isHeader(line);
      first = false;
      if (header) continue;
      if (!parseRow(line, v, reason)) {
        throw std::runtime_error(input + ":" + std::to_string(line_number) + ": " + reason);
      }
      if (v.size() != columns) {
        throw std::runtime_error(input + ":" + std::to_string(line_number) + ": expected " + std::to_string(columns) +
                                 " columns (time + 5 × " + std::to_string(n) + " joints), got " +
                                 std::to_string(v.size()));
      }
      const double time = v[0];
      if (rows > 0 && !(time > previous_time)) {
        throw std::runtime_error(input + ":" + std::to_string(line_number) + ": time " + std::to_string(time) +
                                 " does not increase (previous " + std::to_string(previous_time) + ")");
      }
      for (Eigen::Index i = 0; i < n; ++i) {
        target.q[i] = v[1 + i];
        target.dq[i] = v[1 + n + i];
        state.q[i] = v[1 + 2 * n + i];
        state.dq[i] = v[1 + 3 * n + i];
        state.tau_J[i] = v[1 + 4 * n + i];
      }
      const double dt = rows == 0 ? arm.options.nominal_period : time - previous_time;
      const ControlOutput& o = controller.update(state, target, dt);
      errno = 0;  // what a failed write of this row leaves here is its reason
      writeRow(out, time, o, controller.observer());
      checkWritten(out, output, errno);
      previous_time = time;
      ++rows;
    }
    errno = 0;
    out.close();  // flushes: a full disk shows here at the latest
    checkWritten(out, output, errno);
    std::cout << "replayed " << rows << " rows of " << input << " through arm '" << arm.name << "' → " << output << " ("
              << controller.faultCount() << " faulty rows)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "compliant_replay: " << e.what() << '\n';
    return 1;
  }
}
