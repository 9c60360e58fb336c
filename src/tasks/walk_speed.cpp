#include "tasks/walk_speed.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {

namespace {

void check(const ForwardSpeedConfig& c, const char* what) {
  if (c.runs < 1) throw std::invalid_argument(std::string(what) + ": runs must be >= 1");
  if (!(c.window_s > 0.0)) throw std::invalid_argument(std::string(what) + ": window_s must be > 0");
}

// Run i of the set: `segments` from a seeded start (position +-0.5 m, heading +-30 deg, settle +-0.3 s).
WalkRunResult seeded_run(const ForwardSpeedConfig& c, int i, std::vector<WalkSegment> segments) {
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
  run.task = [segments = std::move(segments)] { return std::make_unique<ScriptedWalk>(segments); };
  return run_walk(run);
}

}  // namespace

ForwardSpeed forward_from_standstill(const ForwardSpeedConfig& c) {
  check(c, "forward_from_standstill");
  ForwardSpeed f;
  for (int i = 0; i < c.runs; ++i) {
    const WalkRunResult r = other_walk_run(c, OtherWalk::Forward, i);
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

std::string_view other_walk_name(OtherWalk walk) {
  switch (walk) {
    case OtherWalk::Backward:
      return "backward";
    case OtherWalk::Left:
      return "left";
    case OtherWalk::Right:
      return "right";
    case OtherWalk::TurnLeft:
      return "turn left";
    case OtherWalk::TurnRight:
      return "turn right";
    case OtherWalk::RandomCommands:
      return "random commands";
    case OtherWalk::Forward:
      return "forward";
  }
  return "?";
}

WalkRunResult other_walk_run(const ForwardSpeedConfig& c, OtherWalk walk, int i) {
  check(c, "other_walk_run");
  const auto full = [&](double forward, double side, double turn) {
    return seeded_run(c, i, {{c.window_s, agent::WalkCommand{forward, side, turn, c.set}}});
  };
  switch (walk) {
    case OtherWalk::Forward:
      return full(1.0, 0.0, 0.0);
    case OtherWalk::Backward:
      return full(-1.0, 0.0, 0.0);
    case OtherWalk::Left:
      return full(0.0, 1.0, 0.0);
    case OtherWalk::Right:
      return full(0.0, -1.0, 0.0);
    case OtherWalk::TurnLeft:
      return full(0.0, 0.0, 1.0);
    case OtherWalk::TurnRight:
      return full(0.0, 0.0, -1.0);
    case OtherWalk::RandomCommands:
      break;
  }
  return seeded_run(c, i, random_walk_segments(c.seed + static_cast<std::uint64_t>(i), c.window_s, c.set));
}

WalkRobustness walk_robustness(const ForwardSpeedConfig& c) {
  check(c, "walk_robustness");
  WalkRobustness w;
  for (int i = 0; i < c.runs; ++i) {
    for (const OtherWalk walk : kOtherWalks) {
      const WalkRunResult r = other_walk_run(c, walk, i);
      ++w.runs;
      w.self_collisions += r.self_collisions;
      if (!r.fell) continue;
      ++w.falls;
      w.fell.push_back(std::string(other_walk_name(walk)) + " seed " +
                       std::to_string(c.seed + static_cast<std::uint64_t>(i)));
    }
  }
  return w;
}

}  // namespace kicklab::tasks
