#pragma once
// Walk runs on the embedded simulator (issue 6): one kicklab agent of a given type stands at a start spot
// and then runs a task behaviour (a scripted sequence of walk commands, or any agent::Behavior: goToTarget,
// a random-target course) for a given time with vision noise on. The simulator's ground truth gives the
// torso's track and whether the robot fell: what the walk tests assert and `kicklab bench walk` prints.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agent/behavior/behavior.hpp"
#include "agent/motion/motion_request.hpp"

namespace kicklab::tasks {

// A walk command held for `duration` s; after the last segment the robot is asked to stand.
struct WalkSegment {
  double duration = 0.0;
  agent::WalkCommand command;
};

// The training-only behaviour that plays segments in order (time from its first cycle).
class ScriptedWalk : public agent::Behavior {
 public:
  explicit ScriptedWalk(std::vector<WalkSegment> segments) : segments_(std::move(segments)) {}
  std::string_view name() const override { return "ScriptedWalk"; }
  bool is_ready(const agent::BehaviorInput&) const override { return true; }
  bool execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) override;

 private:
  std::vector<WalkSegment> segments_;
  double time_ = 0.0;
};

// `seconds` of seeded random commands for `set`: each held for U(1, 2) s; each of forward, side and turn is
// 0 with probability 1/3, else U(-1, 1); one segment in five is a stop (all zero).
std::vector<WalkSegment> random_walk_segments(std::uint64_t seed, double seconds, const std::string& set);

struct WalkRunConfig {
  int robot_type = 0;
  std::uint64_t seed = 1;
  bool noise = true;                 // vision and beam noise
  double settle_time = 1.0;          // s standing at the start before the task begins
  double duration = 10.0;            // s the task runs
  Eigen::Vector2d start = Eigen::Vector2d(-4.0, 0.0);  // m, field frame
  double start_heading_deg = 0.0;    // 0 = facing the opponents' goal (+x)
  // Seeded variations of the start (uniform in +-spread), so that seeds differ in more than vision noise:
  // the physics is deterministic, but where and when the walk starts changes every contact after.
  double start_spread = 0.0;          // m, each of x and y
  double heading_spread_deg = 0.0;
  double settle_spread = 0.0;         // s
  bool stop_after_fall = true;        // end the run 1 s after a fall (false: run on, the agent gets up)
  std::optional<Eigen::Vector2d> ball;  // m, field frame: the ball at rest there from the start of the settle
  // Makes the task behaviour (called once per run); ScriptedWalk for a list of segments.
  std::function<std::unique_ptr<agent::Behavior>()> task;
  std::vector<std::filesystem::path> walk_files;  // extra walk parameter layers (agent::AgentConfig)
  std::map<std::string, std::string> walk_set_layers;  // set name -> TOML text on that set only
  std::filesystem::path data_dir;
};

struct WalkSample {
  double time = 0.0;  // s since the task began
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, field frame, torso
  double heading = 0.0;                                // rad, unwrapped (continuous over turns)
  double torso_height = 0.0;                           // m
  double up_z = 1.0;                                   // world z of the torso's up axis (1 = upright)
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();      // m, field frame, the ball's ground truth
};

struct WalkRunResult {
  bool fell = false;
  double fall_time = 0.0;            // s since the task began (when fell)
  std::vector<WalkSample> track;     // every cycle of the task (until the fall, then 1 s more)
  long ik_unreachable_cycles = 0;    // cycles the walk asked for a foot pose out of reach
  int getups_started = 0;            // get-ups the agent started (falls it detected)
  // Self-collision fouls the referee called on the robot during the task (each freezes joints for 1 s),
  // and the body pairs (model body names, "a/b") it saw colliding in them.
  int self_collisions = 0;
  std::vector<std::string> self_collision_pairs;
};

WalkRunResult run_walk(const WalkRunConfig& config);

// A run's figures: displacement over a window of the track.
double forward_distance(const WalkRunResult& run, double from, double to);  // m along the heading at `from`
double side_distance(const WalkRunResult& run, double from, double to);     // m, + = left of that heading
double turned(const WalkRunResult& run, double from, double to);            // rad, + = counter-clockwise

}  // namespace kicklab::tasks
