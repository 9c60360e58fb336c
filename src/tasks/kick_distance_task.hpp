#pragma once
// The "kick-distance" optimization task (issue 8; Jouandeau & Hugel 2014, paper 000): a kicklab Nao
// stands next to the ball as the paper assumes and plays the parametrised three-position kick once
// (agent/motion/param_kick) through its own motion layer; after the ball has stopped, the outcome is the
// ball's final position relative to where the robot started: longitudinal (along the robot's start
// heading), lateral (to its left) and the distance. A trial succeeds when the robot has not fallen before
// the ball left its foot; a failed trial's value is 0 (so optimizers that ignore failure see no kick).
//
// The search space is the kick's parameters by the names of Tables II-III (degrees and metres, as the
// paper writes them): backward position xToe0 zToe0 angT0 angFS0, strike xToe zToe angT1 angFS1, forward
// xToe2 zToe2 angT2 angFS2. A task file lists all twelve; its [subsets] name the paper's classes C1 (the
// six angles), C2 (xToe, zToe) and C3 (the eight), the others held at their `initial` values.
//
// Seed: the ball's spot gets a seeded offset and the simulator and agent take the seed (noise on), so the
// k trials of one candidate differ as the paper's did.
//
// The candidate reaches the kick as the agent's parameter layer (AgentConfig::param_overlay): a [param_kick]
// table of the searched names (format_params writes the same text, for `--params`). One trial: the robot
// appears, is moved to (start_x, start_y) facing +x and stands (the crouched stand) for settle_time_s; the
// ball is put at a fixed spot relative to the kicking foot, whatever the candidate, as the paper's robot is
// placed by the ball: where the expert's toe (Table II, the agent's defaults) sweeps forward fastest at the
// ball's height, found once by a kick without a ball (ball_spot()), its back touching the toe there (plus
// ball_gap_m along the toe's motion and the seeded offset of +-ball_spread_m in x and y); then the agent's
// behaviour asks for the kick once. A candidate whose strike (C2's xToe, zToe) misses the spot kicks air. The ball has left the foot
// once it is leave_distance_m from its spot; a fall (the torso centre below fall_height_m: not a tilt, as the
// backward position itself leans the torso 50 degrees) before that fails the trial. Once the kick is over and the ball is leave_distance_m away the robot is removed (it cannot reach the
// ball any more, and the ball alone costs nothing to simulate); the trial ends when the ball's speed is below
// stop_speed_mps, it has left the field, or max_roll_s after the kick's end.
//
// [settings] (every key required; unknown key = OptError naming the file):
//   robot_type, kick_leg ("right"|"left"), start_x, start_y, settle_time_s, ball_gap_m, ball_spread_m,
//   leave_distance_m, stop_speed_mps, max_roll_s, fall_height_m, follow_s, fast_physics (bool: sim PhysicsMode::Fast,
//   the same physics on fewer ODE rows, sim/fast_joint_groups.hpp)
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agent/motion/param_kick/param_kick.hpp"
#include "opt/task_file.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::tasks {

// What one kick measured (the experiment's Table IV and Fig. 6 read all of it).
struct KickDistanceResult {
  double longitudinal = 0.0;  // m, the ball's final position along the robot's start heading
  double lateral = 0.0;       // m, to the robot's left (+)
  double distance = 0.0;      // m, from the robot's start (the fitness)
  bool fell = false;          // fell before the ball left the foot (a failed trial)
  bool fell_after = false;    // fell after the ball had left (still a success, as in the paper)
  bool touched = false;       // the kicking foot moved the ball at all
  double kick_s = 0.0;        // s of simulated time the kick took (Table I: 2.04)
  double trial_s = 0.0;       // s of simulated time of the whole trial
};

// One simulated cycle of a kick, in the kicking foot's ground frame at the start (G: x right, y forward, z up;
// origin the kicking sole centre on the ground): for diagnostics and the tests of where the toe goes.
struct KickTraceSample {
  double t = 0.0;                            // s since the kick was asked for
  Eigen::Vector3d toe = Eigen::Vector3d::Zero();   // the kicking toe tip
  Eigen::Vector3d ball = Eigen::Vector3d::Zero();  // the ball's centre
  double torso_z = 0.0;                      // m, the torso centre's height
  Eigen::Vector3d planned_toe = Eigen::Vector3d::Zero();  // where the candidate's plan puts the toe then
  double torso_yaw = 0.0, support_yaw = 0.0;  // rad, counter-clockwise from G's +y
};

struct KickDistanceSettings {
  int robot_type = 0;
  std::string kick_leg = "right";
  double start_x = 0.0, start_y = 0.0;
  double settle_time_s = 0.0;
  double ball_gap_m = 0.0, ball_spread_m = 0.0;
  double leave_distance_m = 0.0;
  double stop_speed_mps = 0.0;
  double max_roll_s = 0.0;
  double fall_height_m = 0.0;
  double follow_s = 0.0;  // s after the kick's end before an untouched ball ends the trial
  bool fast_physics = true;

  // The task file's [settings]; OptError naming `origin` and the key.
  static KickDistanceSettings from_toml(const toml::table& settings, const std::string& origin);
};

class KickDistanceTask : public OptimizationTask {
 public:
  // `parameters`: the search space's names in order, each one of the kick's twelve (param_kick_names()).
  KickDistanceTask(KickDistanceSettings settings, std::vector<std::string> parameters,
                   std::filesystem::path data_dir = {});
  std::string_view name() const override { return "kick-distance"; }
  opt::TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) override;
  std::string format_params(const opt::SearchSpace& space, const std::vector<double>& x) const override;
  // One kick of the parameters x (the task file's full space, in its order).
  KickDistanceResult run(const std::vector<double>& x, std::uint64_t seed);
  // The agent parameter layer of x (a [param_kick] table of the searched names).
  std::string parameter_layer(const std::vector<double>& x) const;
  const KickDistanceSettings& settings() const { return settings_; }
  // When set, run() appends one sample per cycle from the kick's start until the robot is removed.
  void set_trace(std::vector<KickTraceSample>* trace) { trace_ = trace; }
  // The ball's centre on the ground in G (before the seeded offset): where the expert's toe moves fastest
  // forward at the ball's height in a kick without a ball (simulated once, seed 1, then kept). OptError when
  // the expert's toe never gets there.
  const Eigen::Vector3d& ball_spot();

 private:
  KickDistanceSettings settings_;
  std::vector<std::string> parameters_;
  std::filesystem::path data_dir_;
  // One kick with the agent parameter layer `layer`; the ball at spot_g (G, plus the seeded offset) or,
  // when null, out of the way.
  KickDistanceResult simulate(const std::string& layer, std::uint64_t seed, const Eigen::Vector3d* spot_g,
                              std::vector<KickTraceSample>* trace);

  agent::ParamKickParams expert_kick_;  // the agent's defaults (Table II)
  std::optional<Eigen::Vector3d> ball_spot_;
  double backward_end_ = 0.0;   // s, the kick's backward position (from the last simulated plan)
  double ball_radius_ = 0.042;  // m, the simulator's (set by simulate)
  std::vector<KickTraceSample>* trace_ = nullptr;
};

// The task of a task file whose task = "kick-distance" (OptError naming the file for a bad setting).
std::unique_ptr<KickDistanceTask> make_kick_distance_task(const opt::TaskFile& file);

}  // namespace kicklab::tasks
