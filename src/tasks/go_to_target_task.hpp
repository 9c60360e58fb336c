#pragma once
// The "go-to-target" walk optimization task (issue 9; UT Austin Villa 2011, paper 001 section 4.2): an
// obstacle course of target positions that a kicklab Nao of one robot type walks with GoToTarget, as UT's
// goToTarget subtask did. The candidate is a layer of walk parameters (the release's names and units,
// data/params/walk/) on one walk set, `learned_set`; the behaviour may use the sets `walk_sets` (the
// goToTarget task: the base set "initial" only; the sprint task: "initial" and "sprint", the first held).
//
// The course (seeded: each trial's seed gives its own): from the start, legs one after another until
// duration_s, each drawn with the probabilities of [settings]:
//   quick  a target quick_distance_m away (uniform in the range) in a random direction from the previous
//          target, held only quick_leg_s (uniform): the target changes before it is reached (reaction);
//   long   a target long_distance_m away, held long_leg_s: the straight-line speed;
//   stop   no target for stop_s: the robot is asked to stand where it is (stops at different times);
//   spin   (optional, spin_probability) turning in place at the full command, left or right, for spin_s with
//          the base set (walk_sets' first): scores nothing, but a fall costs fall_penalty_m, so a set that
//          cannot turn on the spot (what the agent does facing the ball) does not win on speed alone.
// Targets lie within +-half_length, +-half_width of the field's centre (drawn again when not). The agent
// always walks and turns toward its current target at the same time (GoToTarget with no final heading).
//
// Fitness (ground truth of the torso, per leg, over the part of the leg before the run ended):
//   + progress: a target leg's distance to its target at the leg's start minus at its end (m);
//   - stop_weight x the path the torso travels during a stop leg after its first stop_grace_s (m): the walk
//     needs a step or two to stop; moving on after that is instability;
//   - fall_penalty_m once for a fall (the run ends 1 s after it, so the legs after it give nothing).
// A trial succeeds when the robot did not fall. The fitness is in metres: a fall costs as much as
// fall_penalty_m of progress.
//
// [settings] (every key required; an unknown key is an OptError naming the file):
//   robot_type, learned_set, walk_sets (array of set names), duration_s, start_x, start_y, start_spread_m,
//   heading_spread_deg, settle_time_s, half_length, half_width, quick_probability, long_probability (the
//   rest: stops), quick_leg_s, long_leg_s, stop_s, quick_distance_m, long_distance_m (each [min, max]),
//   stop_grace_s, stop_weight, fall_penalty_m, noise (bool); optional: held_layers (set name -> TOML text
//   layered last on that held set, task_settings.hpp: what `experiment walk-progression` holds fixed),
//   spin_probability (default 0: quick + long + spin <= 1, the rest stops) and spin_s (default [1.5, 3.0]),
//   check_walks (default 0, at most 7) and check_s (default 10).
//
// Check walks (optional, check_walks > 0): after the course, that many of the walks the install rule times
// (tasks/walk_speed.hpp kInstallWalks: forward at the full command, backward, sideways, turning in place,
// random commands), drawn without repeats from the trial's seed, each from standstill for check_s with the
// learned set; each fall costs fall_penalty_m and fails the trial. The course alone let sets win that fell
// in a third of the other walks, and without the forward walk a set learned with the others fell in 6 of 10
// full-speed starts (issue 9); with the check the search pays for what `walk-progression --install`
// refuses.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "opt/task_file.hpp"
#include "tasks/opt_task.hpp"
#include "tasks/walk_speed.hpp"
#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {

struct GoToTargetSettings {
  int robot_type = 0;
  std::string learned_set = "initial";
  std::vector<std::string> walk_sets = {"initial"};
  std::map<std::string, std::string> held_layers;  // held set -> its layer (an earlier stage's result)
  double duration_s = 0.0;
  double start_x = 0.0, start_y = 0.0, start_spread_m = 0.0, heading_spread_deg = 0.0;
  double settle_time_s = 0.0;
  double half_length = 0.0, half_width = 0.0;
  double quick_probability = 0.0, long_probability = 0.0, spin_probability = 0.0;
  std::array<double, 2> quick_leg_s{}, long_leg_s{}, stop_s{}, spin_s{1.5, 3.0};
  std::array<double, 2> quick_distance_m{}, long_distance_m{};
  double stop_grace_s = 0.0, stop_weight = 0.0, fall_penalty_m = 0.0;
  bool noise = true;
  int check_walks = 0;
  double check_s = 10.0;

  static GoToTargetSettings from_toml(const toml::table& settings, const std::string& origin);
};

// One leg of the course: a target held until `end` (s since the task began), or a stop.
struct CourseLeg {
  enum class Kind { Quick, Long, Stop, Spin };
  Kind kind = Kind::Quick;
  double start = 0.0, end = 0.0;                     // s since the task began
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // field frame (unused for a stop or a spin)
  double turn = 0.0;                                 // a spin's command: +1 counter-clockwise, -1 clockwise
};

// The seeded course: legs covering [0, duration_s).
std::vector<CourseLeg> make_target_course(const GoToTargetSettings& settings, std::uint64_t seed);

struct GoToTargetResult {
  double fitness = 0.0;
  double progress_m = 0.0;    // summed over the target legs
  double stop_moved_m = 0.0;  // summed over the stop legs, after their grace time
  bool fell = false;                // on the course
  int check_runs = 0, check_falls = 0;
  std::vector<std::string> check_fell;  // "turn left seed 7", ... one per check walk that fell
  std::vector<CourseLeg> legs;
  WalkRunResult walk;
};

// The fitness of a walk run over a course (the rules above).
GoToTargetResult score_target_course(const GoToTargetSettings& settings, std::vector<CourseLeg> legs,
                                     WalkRunResult walk);
// The check walks of a trial's seed (check_walks of them, distinct, in order).
std::vector<OtherWalk> draw_check_walks(const GoToTargetSettings& settings, std::uint64_t seed);

class GoToTargetTask : public OptimizationTask {
 public:
  // `parameters`: the search space's names, walk parameter keys, and their initial values (checked with
  // them: OptError for a key the walk does not have, a value it cannot walk with, a set the data has not).
  GoToTargetTask(GoToTargetSettings settings, std::vector<std::string> parameters, const std::vector<double>& initial,
                 std::filesystem::path data_dir = {});
  std::string_view name() const override { return "go-to-target"; }
  opt::TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) override;
  std::string format_params(const opt::SearchSpace& space, const std::vector<double>& x) const override;
  GoToTargetResult run(const std::vector<double>& x, std::uint64_t seed) const;
  // The walk layer of x on the learned set (release names and units).
  std::string walk_layer(const std::vector<double>& x) const;
  const GoToTargetSettings& settings() const { return settings_; }

 private:
  GoToTargetSettings settings_;
  std::vector<std::string> parameters_;
  std::filesystem::path data_dir_;
};

std::unique_ptr<GoToTargetTask> make_go_to_target_task(const opt::TaskFile& file);

// The walk layers of a candidate: the held sets' layers and `layer` on `learned_set`.
std::map<std::string, std::string> walk_task_layers(const std::map<std::string, std::string>& held_layers,
                                                    const std::string& learned_set, const std::string& layer);
// The walk sets of a type loaded once with `layers` (walk_task_layers), and every name of `walk_sets` a set:
// a walk task's candidate checked before its first trial. OptError ("<task>: ...") otherwise.
void check_walk_candidate(const std::string& task, int robot_type, const std::filesystem::path& data_dir,
                          const std::map<std::string, std::string>& layers,
                          const std::vector<std::string>& walk_sets);
// A walk task's candidate as the walk layer of its learned set: "name = value" lines of the space's names
// (std::invalid_argument for an x of another size).
std::string walk_candidate_layer(std::string_view task, const std::vector<std::string>& names,
                                 const std::vector<double>& x);
// best.params of a walk task: the layer with a comment saying which set of which type it is.
std::string walk_set_params(std::string_view task, const std::string& set, int robot_type,
                            const opt::SearchSpace& space, const std::vector<double>& x);

}  // namespace kicklab::tasks
