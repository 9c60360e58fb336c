#include "apps/commands.hpp"

namespace kicklab::apps {

namespace {
int g_exit_code = 0;  // set once by the subcommand that ran; main returns it
}

int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

void register_commands(CLI::App& app) {
  (void)app;  // subcommands register here as they land (server, bench)
}

}  // namespace kicklab::apps
