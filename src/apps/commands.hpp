#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and is registered here.
#include <CLI/CLI.hpp>

namespace kicklab::apps {

void register_commands(CLI::App& app);
// The exit code set by the subcommand that ran (0 unless it failed).
int exit_code();
void set_exit_code(int code);

}  // namespace kicklab::apps
