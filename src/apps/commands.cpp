#include "apps/commands.hpp"

namespace kicklab::apps {

namespace {
int g_exit_code = 0;  // set once by the subcommand that ran; main returns it
}

int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

void register_server_command(CLI::App& app);  // cmd_server.cpp
void register_bench_command(CLI::App& app);   // cmd_bench.cpp

void register_commands(CLI::App& app) {
  register_server_command(app);
  register_bench_command(app);
}

}  // namespace kicklab::apps
