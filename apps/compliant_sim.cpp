// compliant_sim: runs the simulated Frank scenarios.
//   compliant_sim list [--dir scenarios]
//   compliant_sim run scenarios/NAME.yaml --out DIR [--render] [--no-plots] [--quiet]
//
// --render: PNG snapshots DIR/snapshot_{start,middle,end}_{CAMERA}.png of the first run, from every camera of
// the MJCF ("overview", "insertion"), headless (EGL, sim/renderer.hpp). The runner keeps its plant to itself,
// so the app rebuilds the scene after the run: a MujocoPlant with the scenario's plant options, the arms' joint
// angles logged in DIR/log.csv at those moments and, for pin insertion, the hole block moved as the run's note
// says. The pin is rigid in the gripper and the block static, so positions are all a picture needs. Without
// EGL the app says so and carries on: the run's results are written either way.
#include <dirent.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "compliant/setup/controller_setup.hpp"
#include "compliant/model/robot_model.hpp"
#include "compliant/sim/mujoco_plant.hpp"
#ifdef COMPLIANT_HAVE_RENDERER
#include "compliant/sim/renderer.hpp"
#endif
#include "compliant/sim/scenario_runner.hpp"

namespace {

// One logged row: time and the measured joint angles per arm.
struct LoggedPose {
  double t = 0.0;
  std::vector<Eigen::VectorXd> q;  // per plant arm
};

// The rows of run `run` in DIR/log.csv (columns run, t, <arm>.q.<j>). Empty if the file or columns are missing.
std::vector<LoggedPose> readLoggedPoses(const std::string& path, int run, const std::vector<compliant::ArmDescription>& arms) {
  std::vector<LoggedPose> rows;
  std::ifstream f(path);
  std::string line;
  if (!f || !std::getline(f, line)) return rows;
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) header.push_back(c);
  }
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_run = column("run"), c_t = column("t");
  std::vector<std::vector<int>> c_q(arms.size());
  for (std::size_t i = 0; i < arms.size(); ++i) {
    for (std::size_t j = 0; j < arms[i].joint_names.size(); ++j) {
      c_q[i].push_back(column(arms[i].name + ".q." + std::to_string(j)));
      if (c_q[i].back() < 0) return rows;
    }
  }
  if (c_run < 0 || c_t < 0) return rows;
  std::vector<double> v;
  while (std::getline(f, line)) {
    v.clear();
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::atof(c.c_str()));
    if (v.size() < header.size()) continue;
    const int r = static_cast<int>(v[c_run]);
    if (r < run) continue;
    if (r > run) break;
    LoggedPose p;
    p.t = v[c_t];
    for (std::size_t i = 0; i < arms.size(); ++i) {
      p.q.emplace_back(static_cast<Eigen::Index>(c_q[i].size()));
      for (std::size_t j = 0; j < c_q[i].size(); ++j) p.q.back()[static_cast<Eigen::Index>(j)] = v[c_q[i][j]];
    }
    rows.push_back(std::move(p));
  }
  return rows;
}

// "run R: hole moved by (x, y) mm" (the runner's note for a pin-insertion run) → offset [m].
bool holeOffset(const std::vector<std::string>& notes, int run, Eigen::Vector3d& offset) {
  const std::string prefix = "run " + std::to_string(run) + ": hole moved by (";
  for (const auto& n : notes) {
    if (n.rfind(prefix, 0) != 0) continue;
    double x = 0.0, y = 0.0;
    if (std::sscanf(n.c_str() + prefix.size(), "%lf, %lf", &x, &y) == 2) {
      offset = Eigen::Vector3d(x * 1e-3, y * 1e-3, 0.0);
      return true;
    }
  }
  return false;
}

// --render. Returns the number of PNGs written; prints a notice (and writes none) when it cannot render.
int renderSnapshots(const compliant::Scenario& s, const compliant::RunReport& rep, const std::string& dir) {
  std::vector<compliant::ArmDescription> arms;
  const compliant::ControllerSetup setup = compliant::loadControllerSetup(s.controller_config);
  for (const auto& a : setup.arms) arms.push_back({a.name, a.model.jointNames()});
  compliant::MujocoPlant plant(s.plant, arms);
  const std::vector<LoggedPose> rows = readLoggedPoses(dir + "/log.csv", 0, arms);
  if (rows.empty()) {
    std::cerr << "compliant_sim: --render: no joint angles in " << dir << "/log.csv; no snapshots\n";
    return 0;
  }
#ifndef COMPLIANT_HAVE_RENDERER
  (void)s;
  (void)rep;
  std::cerr << "compliant_sim: --render: built without EGL/libpng (libegl-dev libopengl-dev libpng-dev); no snapshots\n";
  return 0;
#else
  std::unique_ptr<compliant::Renderer> renderer;
  try {
    renderer = std::make_unique<compliant::Renderer>(plant.model());
  } catch (const compliant::RenderError& e) {
    std::cerr << "compliant_sim: --render: cannot render headless (" << e.what()
              << "); no snapshots, the run's results are complete\n";
    return 0;
  }
  Eigen::Vector3d hole = Eigen::Vector3d::Zero();
  const bool moved = s.has_pin_insertion && holeOffset(rep.notes, 0, hole);
  const double t_mid = 0.5 * (rows.front().t + rows.back().t);
  const LoggedPose* middle = &rows.front();
  for (const auto& r : rows)
    if (std::abs(r.t - t_mid) < std::abs(middle->t - t_mid)) middle = &r;
  const std::pair<const char*, const LoggedPose*> moments[] = {
      {"start", &rows.front()}, {"middle", middle}, {"end", &rows.back()}};
  int written = 0;
  for (const auto& m : moments) {
    plant.reset(s.keyframe, m.second->q);  // positions, zero velocity, mj_forward
    if (moved) plant.offsetBody(s.pin.hole_body, hole);
    for (int c = 0; c < plant.model()->ncam; ++c) {
      const char* cam = mj_id2name(plant.model(), mjOBJ_CAMERA, c);
      if (!cam) continue;
      const std::string file = dir + "/snapshot_" + m.first + "_" + cam + ".png";
      try {
        renderer->snapshot(plant.data(), file, cam);
        ++written;
      } catch (const compliant::RenderError& e) {
        std::cerr << "compliant_sim: --render: " << e.what() << "\n";
      }
    }
  }
  return written;
#endif
}

int usage() {
  std::cerr << "usage: compliant_sim list [--dir DIR]\n"
               "       compliant_sim run SCENARIO.yaml --out DIR [--render] [--no-plots] [--quiet]\n";
  return 2;
}

int list(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  if (!d) {
    std::cerr << "compliant_sim: cannot open " << dir << "\n";
    return 1;
  }
  std::vector<std::string> files;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n.size() > 5 && n.compare(n.size() - 5, 5, ".yaml") == 0) files.push_back(n);
  }
  closedir(d);
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      const compliant::Scenario s = compliant::loadScenario(dir + "/" + f);
      std::printf("%-22s %6.1f s x %-3zu  %s\n", s.name.c_str(), s.duration,
                  static_cast<std::size_t>(s.repetitions) * std::max<std::size_t>(1, s.variants.size()),
                  s.description.c_str());
    } catch (const std::exception& e) {
      std::printf("%-22s (invalid: %s)\n", f.c_str(), e.what());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  if (cmd == "list") {
    std::string dir = std::string(COMPLIANT_SOURCE_DIR) + "/scenarios";
    for (int i = 2; i + 1 < argc; ++i)
      if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
    return list(dir);
  }
  if (cmd != "run" || argc < 3) return usage();
  compliant::RunnerOptions opt;
  opt.progress = true;
  bool quiet = false, render = false;
  const std::string path = argv[2];
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      opt.out_dir = argv[++i];
    } else if (a == "--render") {
      render = true;  // done here, after the run (see the top of this file), not by the runner
    } else if (a == "--no-plots") {
      opt.plots = false;
    } else if (a == "--quiet") {
      quiet = true;
      opt.progress = false;
    } else {
      std::cerr << "compliant_sim: unknown argument '" << a << "'\n";
      return usage();
    }
  }
  if (opt.out_dir.empty()) {
    std::cerr << "compliant_sim: run needs --out DIR\n";
    return usage();
  }
  try {
    // Paths inside the scenario (config/, models/) are relative to the repository.
    const compliant::Scenario s = compliant::loadScenario(path, COMPLIANT_SOURCE_DIR);
    const compliant::RunReport rep = compliant::runScenario(s, opt);
    if (!quiet) {
      for (const auto& n : rep.notes) std::cout << "  " << n << "\n";
      std::cout << s.name << ":\n";
      for (const auto& m : rep.metrics) std::printf("  %-32s %12.5g\n", m.first.c_str(), m.second);
      std::cout << "wrote " << opt.out_dir << "/metrics.json, " << opt.out_dir << "/log.csv\n";
    }
    if (render) {
      const int n = renderSnapshots(s, rep, opt.out_dir);
      if (n > 0 && !quiet) std::cout << "wrote " << n << " snapshots " << opt.out_dir << "/snapshot_*.png\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "compliant_sim: " << e.what() << "\n";
    return 1;
  }
}
