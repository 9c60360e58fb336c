#include "tasks/walk_speed.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {

ForwardSpeed forward_from_standstill(const ForwardSpeedConfig& c) {
  if (c.runs < 1) throw std::invalid_argument("forward_from_standstill: runs must be >= 1");
  if (!(c.window_s > 0.0)) throw std::invalid_argument("forward_from_standstill: window_s must be > 0");
  ForwardSpeed f;
  for (int i = 0; i < c.runs; ++i) {
    WalkRunConfig run;
    run.robot_type = c.robot_type;
    run.seed = c.seed + static_cast<std::uint64_t>(i);
    run.duration = c.window_s;
    run.start_spread = 0.5;
    run.heading_spread_deg = 30.0;
    run.settle_spread = 0.3;
    run.walk_files = c.walk_files;
    run.walk_set_layers = c.walk_set_layers;
    run.data_dir = c.data_dir;
    agent::WalkCommand forward{1.0, 0.0, 0.0};
    forward.set = c.set;
    const std::vector<WalkSegment> segments{{c.window_s, forward}};
    run.task = [segments] { return std::make_unique<ScriptedWalk>(segments); };
    const WalkRunResult r = run_walk(run);
    const double speed = forward_distance(r, 0.0, c.window_s) / c.window_s;
    f.speeds_mps.push_back(speed);
    f.falls += r.fell ? 1 : 0;
  }
  f.runs = c.runs;
  for (double v : f.speeds_mps) f.mean_mps += v;
  f.mean_mps /= static_cast<double>(f.runs);
  f.min_mps = *std::min_element(f.speeds_mps.begin(), f.speeds_mps.end());
  f.max_mps = *std::max_element(f.speeds_mps.begin(), f.speeds_mps.end());
  return f;
}

}  // namespace kicklab::tasks
