#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and is registered here.
#include <CLI/CLI.hpp>

namespace kicklab::apps {

void register_commands(CLI::App& app);
// `kicklab bench walk` (cmd_bench_walk.cpp), registered by the bench command.
void register_bench_walk_command(CLI::App& bench);
// `kicklab bench opt` (cmd_bench_opt.cpp), registered by the bench command.
void register_bench_opt_command(CLI::App& bench);
// `kicklab bench kick` (cmd_bench_kick.cpp), registered by the bench command.
void register_bench_kick_command(CLI::App& bench);

// Ends a subcommand's callback with its exit code: a non-zero code is thrown as CLI::RuntimeError, which
// main's CLI11_PARSE turns into the process's exit code (no global state).
inline void finish(int code) {
  if (code != 0) throw CLI::RuntimeError(code);
}

}  // namespace kicklab::apps
