// docs/options.md is generated from the option tables (core/option_table.hpp): this test renders every table and
// fails when the file differs, so the reference cannot drift from the code. To regenerate after changing a row:
//   COMPLIANT_WRITE_OPTIONS_DOC=1 build/tests/sim/test_options_doc
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "compliant/control/controller_options.hpp"
#include "compliant/core/option_markdown.hpp"
#include "compliant/sim/plant_options.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

std::string generatedOptionsDoc() {
  std::string d =
      "# Options reference\n\n"
      "Generated from the option tables (control/option_tables.cpp, sim/plant_options.cpp) by\n"
      "`COMPLIANT_WRITE_OPTIONS_DOC=1 build/tests/sim/test_options_doc`; do not edit by hand (the test fails when\n"
      "this file differs from the tables). Each row is read by the YAML loader (config/*.yaml), the scenario\n"
      "reader, the Python bindings (one property per row, named as the field) and, for the gains,\n"
      "dynamic_reconfigure. A range bounds what a file may give (each element of a vector); per joint: n values\n"
      "or one for all; 6x6: 6 values (the diagonal) or 36 (row-major, symmetric). A default \"(see doc)\" is\n"
      "filled in from the robot when the controller is built (completeOptions).\n\n";
  d += "## Controller options (`options:`)\n\n" + optionTableMarkdown(controllerOptionTable(), true);
  d += "\n## Collision (`options.collision:`)\n\n" + optionTableMarkdown(collisionOptionTable());
  d += "\n### Thresholds (`options.collision.thresholds:`)\n\n" + optionTableMarkdown(collisionDetectorOptionTable());
  d += "\n### One threshold set (`thresholds.rest:`, `thresholds.moving:`; default the Gen3's)\n\n" +
       optionTableMarkdown(collisionThresholdTable());
  d += "\n## Power and force limits (`options.limits:`)\n\n" + optionTableMarkdown(powerForceLimitTable());
  d += "\n## Damping design (`options.damping_design:`)\n\n" + optionTableMarkdown(dampingDesignOptionTable());
  d += "\n## Gains (`profiles.<name>:`, `observer_gains:` for L, Lp, Li)\n\n" + optionTableMarkdown(gainTable());
  d += "\n## Plant (a scenario's `plant:`, the Python `FrankSim(plant={...})`)\n\n" +
       optionTableMarkdown(plantOptionTable(), true);
  return d;
}

TEST(OptionsDoc, DocsOptionsMdIsWhatTheTablesSay) {
  const std::string path = test::repoPath("docs/options.md");
  const std::string generated = generatedOptionsDoc();
  if (std::getenv("COMPLIANT_WRITE_OPTIONS_DOC") != nullptr) {
    std::ofstream(path) << generated;
    GTEST_SKIP() << "wrote " << path;
  }
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(text.str(), generated) << path
                                   << " differs from the option tables; regenerate it with "
                                      "COMPLIANT_WRITE_OPTIONS_DOC=1 build/tests/sim/test_options_doc";
}

}  // namespace
}  // namespace compliant
