#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and is registered here.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace kicklab::apps {

void register_commands(CLI::App& app);
// `kicklab bench walk` (cmd_bench_walk.cpp), registered by the bench command.
void register_bench_walk_command(CLI::App& bench);
// `kicklab bench opt` (cmd_bench_opt.cpp), registered by the bench command.
void register_bench_opt_command(CLI::App& bench);
// `kicklab bench kick` (cmd_bench_kick.cpp), registered by the bench command.
void register_bench_kick_command(CLI::App& bench);
// `kicklab bench roles` (cmd_bench_roles.cpp), registered by the bench command.
void register_bench_roles_command(CLI::App& bench);

// Ends a subcommand's callback with its exit code: a non-zero code is thrown as CLI::RuntimeError, which
// main's CLI11_PARSE turns into the process's exit code (no global state).
inline void finish(int code) {
  if (code != 0) throw CLI::RuntimeError(code);
}

// A wall-time flag's value: "12h", "90m", "600s" or plain seconds ("600"); nullopt unless it is a finite
// positive duration (the caller names the flag in its usage error).
std::optional<double> duration_seconds(const std::string& text);
inline constexpr const char* kDurationExamples = "12h, 90m, 600s or 600";

// What a benchmark says of the build it measures: NDEBUG is what matters (a build with assertions on is no
// measurement).
#ifdef NDEBUG
inline constexpr const char* kBuildKind = "optimized (NDEBUG)";
#else
inline constexpr const char* kBuildKind = "debug (assertions on: no measurement)";
#endif

}  // namespace kicklab::apps
