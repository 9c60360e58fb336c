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
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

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

class KickDistanceTask : public OptimizationTask {
 public:
  std::string_view name() const override { return "kick-distance"; }
  opt::TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) override;
  std::string format_params(const opt::SearchSpace& space, const std::vector<double>& x) const override;
  // One kick of the parameters x (the task file's full space, in its order).
  virtual KickDistanceResult run(const std::vector<double>& x, std::uint64_t seed) = 0;
};

// The task of a task file whose task = "kick-distance" (OptError naming the file for a bad setting).
std::unique_ptr<KickDistanceTask> make_kick_distance_task(const opt::TaskFile& file);

}  // namespace kicklab::tasks
