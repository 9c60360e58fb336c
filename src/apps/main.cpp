// The `kicklab` program: one binary, a subcommand per concern (server, bench, ... as issues add them).
#include <CLI/CLI.hpp>

#include "apps/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"kicklab: RoboCup 3D simulated soccer toolkit (simulator, agent, optimizers)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "kicklab 0.1.0");
  kicklab::apps::register_commands(app);
  CLI11_PARSE(app, argc, argv);  // a subcommand's failure arrives as CLI::RuntimeError(code)
  return 0;
}
