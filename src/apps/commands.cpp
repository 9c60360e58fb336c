#include "apps/commands.hpp"

#include <cmath>
#include <exception>

namespace kicklab::apps {

void register_server_command(CLI::App& app);  // cmd_server.cpp
void register_bench_command(CLI::App& app);   // cmd_bench.cpp
void register_match_command(CLI::App& app);   // cmd_match.cpp
void register_player_command(CLI::App& app);  // cmd_player.cpp
void register_replay_command(CLI::App& app);  // cmd_replay.cpp
void register_view_command(CLI::App& app);    // cmd_view.cpp
void register_snapshot_command(CLI::App& app);  // cmd_snapshot.cpp
void register_agent_command(CLI::App& app);     // cmd_agent.cpp
void register_plot_command(CLI::App& app);      // cmd_plot.cpp
void register_optimize_command(CLI::App& app);  // cmd_optimize.cpp
void register_experiment_command(CLI::App& app);  // cmd_experiment.cpp

void register_commands(CLI::App& app) {
  register_server_command(app);
  register_bench_command(app);
  register_match_command(app);
  register_player_command(app);
  register_replay_command(app);
  register_view_command(app);
  register_snapshot_command(app);
  register_agent_command(app);
  register_plot_command(app);
  register_optimize_command(app);
  register_experiment_command(app);
}

std::optional<double> duration_seconds(const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const std::string unit = text.substr(used);
  const double scale = unit.empty() || unit == "s" ? 1.0 : unit == "m" ? 60.0 : unit == "h" ? 3600.0 : -1.0;
  if (scale < 0.0 || !(value > 0.0) || !std::isfinite(value)) return std::nullopt;
  return value * scale;
}

}  // namespace kicklab::apps
