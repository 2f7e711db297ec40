// compliant_sim: runs the simulated Frank scenarios.
//   compliant_sim list [--dir scenarios]
//   compliant_sim run scenarios/NAME.yaml --out DIR [--render] [--no-plots] [--quiet]
#include <dirent.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>
#include <algorithm>

#include "control/config_loader.hpp"
#include "model/robot_model.hpp"
#include "sim/scenario_runner.hpp"

namespace {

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
  bool quiet = false;
  const std::string path = argv[2];
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      opt.out_dir = argv[++i];
    } else if (a == "--render") {
      opt.render = true;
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
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "compliant_sim: " << e.what() << "\n";
    return 1;
  }
}
