// compliant_sim: runs the simulated Frank scenarios.
//   compliant_sim list [--dir DIR] [--data-dir DIR]
//   compliant_sim run SCENARIO.yaml --out DIR [--seeds N] [--preset NAME] [--config FILE] [--render]
//                 [--no-plots] [--quiet] [--data-dir DIR]
//
// --seeds N: N plant draws (seed 1..N), DIR/seed_<k>/ each one run's files, DIR/metrics.json the mean,
// NAME_p95 and NAME_worst of every metric over the seeds (scenario_runner.hpp: runSeeds). Plots and
// snapshots are of seed 1. --preset: the plant preset for this run (ideal, realistic or a stress preset:
// soft_springs, stick_slip, large_offsets, stress), replacing the file's (every
// realistic-effect key of the file is reset to the preset's value; sim/README.md). --config: the controller
// configuration instead of the scenario's (a path; else relative to the data directory, e.g.
// config/paper_code.yaml, the paper's published controller as a baseline).
//
// Data (models/, config/, scenarios/, tools/plot_run.py): --data-dir, else $COMPLIANT_DATA_DIR, else
// <dir of this executable>/../share/compliant_control (installed), else <dir of this executable>/share/
// compliant_control (the build tree, where CMake links those folders to the sources). A scenario's
// config/ and models/ paths are relative to it; SCENARIO may also be a name in its scenarios/.
//
// The library prints nothing: the app draws the runner's progress on stderr (on a terminal), prints the
// notes and metrics, and calls tools/plot_run.py with /usr/bin/python3 (never the first python3 on PATH).
//
// --render: PNG snapshots DIR/snapshot_{start,middle,end}_{CAMERA}.png of the first run, from every camera of
// the MJCF ("overview", "insertion"), headless (EGL, sim/renderer.hpp). The runner keeps its plant to itself,
// so the app rebuilds the scene after the run: a MujocoPlant with the scenario's plant options, the arms' joint
// angles logged in DIR/log.csv at those moments and, for pin insertion, the hole block moved as the run's note
// says. The pin is rigid in the gripper and the block static, so positions are all a picture needs. Without
// EGL the app says so and carries on: the run's results are written either way.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "compliant/model/robot_model.hpp"
#include "compliant/setup/controller_setup.hpp"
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
std::vector<LoggedPose> readLoggedPoses(const std::string& path, int run,
                                        const std::vector<compliant::ArmDescription>& arms) {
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
  std::cerr
      << "compliant_sim: --render: built without EGL/libpng (libegl-dev libopengl-dev libpng-dev); no snapshots\n";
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

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";  // Debian's, with python3-matplotlib

// The data directory (see the top of this file); throws std::runtime_error when none is found.
fs::path findDataDir(const std::string& option) {
  auto holdsData = [](const fs::path& p) { return fs::is_directory(p / "config") && fs::is_directory(p / "models"); };
  auto given = [&](const fs::path& p, const std::string& how) {
    if (!holdsData(p)) throw std::runtime_error(how + " " + p.string() + ": expected config/ and models/ in it");
    return p;
  };
  if (!option.empty()) return given(option, "--data-dir");
  if (const char* env = std::getenv("COMPLIANT_DATA_DIR"); env && *env) return given(env, "COMPLIANT_DATA_DIR");
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& p : {exe_dir / ".." / "share" / "compliant_control", exe_dir / "share" / "compliant_control"})
    if (!ec && holdsData(p)) return fs::weakly_canonical(p);
  throw std::runtime_error("no data directory next to " + exe_dir.string() +
                           " (share/compliant_control); give --data-dir DIR or COMPLIANT_DATA_DIR");
}

// SCENARIO as given, else DATA/scenarios/SCENARIO[.yaml].
std::string findScenario(const std::string& given, const fs::path& data) {
  if (fs::exists(given)) return given;
  for (const std::string& name : {given, given + ".yaml"})
    if (fs::exists(data / "scenarios" / name)) return (data / "scenarios" / name).string();
  return given;  // loadScenario names it in its error
}

// The runner's progress as a bar on stderr, redrawn at most every 0.1 s; only on a terminal.
class ProgressBar {
 public:
  void operator()(const compliant::RunProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() <= 0.1) return;
    last_ = now;
    const int width = 40, fill = static_cast<int>(p.fraction * width);
    std::fprintf(stderr, "\r%s [%s%s] %3d%%  run %zu/%zu", p.scenario->name.c_str(), std::string(fill, '#').c_str(),
                 std::string(width - fill, '.').c_str(), static_cast<int>(p.fraction * 100), p.run + 1, p.runs);
    if (p.seeds > 0) std::fprintf(stderr, "  seed %zu/%zu", p.seed, p.seeds);
    std::fflush(stderr);
    drawn_ = true;
  }
  void clear() const {
    if (drawn_) std::fprintf(stderr, "\r%-80s\r", "");
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  bool drawn_ = false;
};

// tools/plot_run.py DIR --title TITLE. Returns a note when it could not plot, else "".
std::string plot(const fs::path& data, const std::string& dir, const std::string& title) {
  const std::string script = (data / "tools" / "plot_run.py").string();
  if (!fs::exists(script)) return "plots: " + script + " not found; skipped";
  std::vector<std::string> args = {kPython, script, dir, "--title", title};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  if (posix_spawn(&pid, kPython, nullptr, nullptr, argv.data(), environ) != 0 || waitpid(pid, &status, 0) != pid ||
      !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return "plots: tools/plot_run.py failed (see above)";
  return "";
}

int usage() {
  std::cerr << "usage: compliant_sim list [--dir DIR] [--data-dir DIR]\n"
               "       compliant_sim run SCENARIO.yaml --out DIR [--seeds N] [--preset NAME] [--config FILE]\n"
               "                         [--render] [--no-plots] [--quiet] [--data-dir DIR]\n";
  return 2;
}

int list(const fs::path& dir, const fs::path& data) {
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") files.push_back(e.path().filename().string());
  if (ec) {
    std::cerr << "compliant_sim: cannot open " << dir.string() << "\n";
    return 1;
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      const compliant::Scenario s = compliant::loadScenario((dir / f).string(), data.string());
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
  if (cmd != "list" && (cmd != "run" || argc < 3)) return usage();
  compliant::RunnerOptions opt;
  std::string data_option, list_dir, path;
  bool quiet = false, render = false, plots = true;
  int seeds = 0;
  std::string preset, config;
  for (int i = cmd == "run" ? 3 : 2; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--data-dir" && has_value) {
      data_option = argv[++i];
    } else if (cmd == "list" && a == "--dir" && has_value) {
      list_dir = argv[++i];
    } else if (cmd == "run" && a == "--out" && has_value) {
      opt.out_dir = argv[++i];
    } else if (cmd == "run" && a == "--seeds" && has_value) {
      seeds = std::atoi(argv[++i]);
      if (seeds < 1) {
        std::cerr << "compliant_sim: --seeds: expected a whole number >= 1, got '" << argv[i] << "'\n";
        return usage();
      }
    } else if (cmd == "run" && a == "--preset" && has_value) {
      preset = argv[++i];
    } else if (cmd == "run" && a == "--config" && has_value) {
      config = argv[++i];
    } else if (cmd == "run" && a == "--render") {
      render = true;  // done here, after the run (see the top of this file), not by the runner
    } else if (cmd == "run" && a == "--no-plots") {
      plots = false;
    } else if (cmd == "run" && a == "--quiet") {
      quiet = true;
    } else {
      std::cerr << "compliant_sim: unknown argument '" << a << "'\n";
      return usage();
    }
  }
  try {
    const fs::path data = findDataDir(data_option);
    if (cmd == "list") return list(list_dir.empty() ? data / "scenarios" : fs::path(list_dir), data);
    if (opt.out_dir.empty()) {
      std::cerr << "compliant_sim: run needs --out DIR\n";
      return usage();
    }
    compliant::Scenario s = compliant::loadScenario(findScenario(argv[2], data), data.string());
    if (!preset.empty()) {
      compliant::applyPlantPreset(s.plant, compliant::plantPresetFromString(preset));
      s.plant.preset = preset;
    }
    if (!config.empty()) s.controller_config = fs::exists(config) ? config : (data / config).string();
    ProgressBar bar;
    if (!quiet && isatty(STDERR_FILENO)) opt.progress = [&bar](const compliant::RunProgress& p) { bar(p); };
    compliant::RunReport rep = seeds > 0 ? compliant::runSeeds(s, seeds, opt) : compliant::runScenario(s, opt);
    bar.clear();
    // Plots and snapshots from the one run's files, or seed 1's.
    const std::string run_dir = seeds > 0 ? opt.out_dir + "/seed_1" : opt.out_dir;
    if (seeds > 0 && render) s.plant.draw_seed = 1;  // the robot of seed 1
    if (plots) {
      const std::string note = plot(data, run_dir, s.name);
      if (!note.empty()) rep.notes.push_back(note);
    }
    if (!quiet) {
      for (const auto& n : rep.notes) std::cout << "  " << n << "\n";
      std::cout << s.name << ":\n";
      for (const auto& m : rep.metrics) std::printf("  %-32s %12.5g\n", m.first.c_str(), m.second);
      std::cout << "wrote " << opt.out_dir << "/metrics.json, " << run_dir << "/log.csv\n";
    }
    if (render) {
      compliant::RunReport first = rep;  // seed 1's notes without their "seed 1: " prefix
      if (seeds > 0) {
        first.notes.clear();
        for (const auto& n : rep.notes)
          if (n.rfind("seed 1: ", 0) == 0) first.notes.push_back(n.substr(8));
      }
      const int n = renderSnapshots(s, first, run_dir);
      if (n > 0 && !quiet) std::cout << "wrote " << n << " snapshots " << run_dir << "/snapshot_*.png\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "compliant_sim: " << e.what() << "\n";
    return 1;
  }
}
