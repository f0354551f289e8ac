// The command evaluator's identity: a pure function of the resolved spec that covers everything
// that decides the program's input and the outputs required of it (docs/spec.md, "Evaluator
// identity"), and nothing that does not.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <string>
#include <vector>

#include "engine/problem/command/command_evaluator.h"

namespace rotorstudy::problem {
namespace {

struct Declaration {
  CommandSpec command;
  std::vector<DesignVariable> variables = {{"a", 0.0, 1.0, "m", ""}, {"b", 0.0, 1.0, "m", ""}};
  std::vector<OutputSpec> outputs = {{"f", "-", ""}};

  Declaration() {
    command.argv = {"python3", "model.py"};
    command.version = "2";
    command.working_directory = "/models";
  }
  std::string Identity() const {
    return CommandEvaluator(command, DesignSpace(variables), outputs).Identity();
  }
};

TEST(CommandIdentity, NamesItsVersionAndIsStable) {
  const Declaration d;
  EXPECT_EQ(d.Identity().rfind("command:v2;", 0), 0u) << d.Identity();
  EXPECT_EQ(d.Identity(), Declaration().Identity());
  EXPECT_EQ(d.Identity(),
            "command:v2;argv=[\"python3\",\"model.py\"];version=\"2\";cwd=\"/models\";"
            "variables=[\"a\",\"b\"];outputs=[\"f\"];"
            "env=[\"HOME\",\"LANG\",\"LC_ALL\",\"PATH\",\"TMPDIR\",\"TZ\"]");
}

TEST(CommandIdentity, ChangesWithWhatTheProgramSeesOrMustReport) {
  const std::string base = Declaration().Identity();
  std::vector<Declaration> changed(8);
  changed[0].command.argv.push_back("--fast");
  changed[1].command.version = "3";
  changed[2].command.working_directory = "/other";
  std::swap(changed[3].variables[0], changed[3].variables[1]);  // (b, a)
  changed[4].variables[1].name = "c";
  changed[5].outputs.push_back({"h", "-", ""});
  changed[6].command.env.push_back("PYTHONPATH");
  changed[7].command.env = {"PATH"};
  for (std::size_t i = 0; i < changed.size(); ++i) {
    EXPECT_NE(changed[i].Identity(), base) << "change " << i;
  }
  // A version that looks like more fields cannot collide with them.
  Declaration tricky;
  tricky.command.version = "2\";cwd=\"/models";
  tricky.command.working_directory = "";
  EXPECT_NE(tricky.Identity(), base);
}

TEST(CommandIdentity, IgnoresWhatTheProgramDoesNotSee) {
  const std::string base = Declaration().Identity();
  Declaration d;
  d.variables[0].upper = 2.0;  // bounds, units and descriptions are not sent to the program
  d.variables[1].units = "kg";
  d.variables[1].description = "mass";
  d.outputs[0].units = "N";
  d.command.timeout_s = 5;  // a timeout only makes a run fail, and failures are not reused
  std::reverse(d.command.env.begin(), d.command.env.end());  // a set of names
  EXPECT_EQ(d.Identity(), base);
  // The worker's values of the listed variables are not part of it (they differ by host).
  setenv("TZ", "Europe/Berlin", 1);
  EXPECT_EQ(Declaration().Identity(), base);
  unsetenv("TZ");
  EXPECT_EQ(Declaration().Identity(), base);
}

}  // namespace
}  // namespace rotorstudy::problem
