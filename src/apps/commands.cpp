#include "apps/commands.hpp"

namespace kicklab::apps {

void register_server_command(CLI::App& app);  // cmd_server.cpp
void register_bench_command(CLI::App& app);   // cmd_bench.cpp

void register_commands(CLI::App& app) {
  register_server_command(app);
  register_bench_command(app);
}

}  // namespace kicklab::apps
