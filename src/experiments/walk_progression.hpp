#pragma once
// UT Austin Villa's walk optimization progression (paper 001 section 4.2, Fig. 2) on kicklab's simulator:
// `kicklab experiment walk-progression`. For each robot type, three CMA-ES runs one after another, each
// through the same run machinery as `kicklab optimize` (experiments/task_run.hpp):
//
//   goToTarget   go_to_target.toml: the goToTarget course learns the agent's base set ("initial": what the
//                agent walks with by default; the paper's T replaces its I), starting from the type's own
//                values of that set (data/params/walk, clamped into the task's ranges);
//   sprint       sprint.toml: the same course learns the "sprint" set (used within 15 degrees of the target
//                heading) from goToTarget's best, with goToTarget's best held on "initial";
//   positioning  drive_ball_to_goal.toml: driveBallToGoal2 learns the "positioning" set (within 0.8 m of the
//                ball) from goToTarget's best, with goToTarget's and sprint's bests held.
//
// A stage holds an earlier stage's set through its task file's settings.held_layers (the text of that
// stage's best, written into the stage's own task.toml, so each run folder is complete on its own).
// Then every set is timed as the paper times it (tasks/walk_speed.hpp: forward over 10 s from standstill,
// `speed_runs` runs, falls counted): "initial" as the data has it before the progression, and the three
// learned sets with the layers of the stages that made them.
//
// The experiment folder:
//   type<N>/goToTarget/ type<N>/sprint/ type<N>/positioning/   the stages' run folders (history, summary, plots)
//   walk/type<N>/initial.toml sprint.toml positioning.toml      the learned sets as walk parameter layers,
//                                                              each with the command that made it
//   sets.csv, results.json                                     the timed sets beside the paper's 0.64 / 0.71 m/s
// With `games` > 0, the paper's game comparisons (section 4.2) follow: GoToTarget against Initial and Final
// against GoToTarget, `games` games each through `kicklab match --games` (data/teams/dribble.toml's agents,
// every player dribbling the ball toward the goal, differing only in their walk):
//   agents/initial/ agents/goToTarget/ agents/final/            the agents' walk layers (type<N>/<set>.toml):
//                                                              Initial the values before the progression,
//                                                              GoToTarget its set, Final all three
//   teams/initial.toml goToTarget.toml final.toml               their team files (walk_sets, walk_layers)
//   games.csv                                                  goal difference and its standard error
// With `install`, the learned sets are also written to data/params/walk/type<N>/ (the agent's walk from then
// on; keys of an existing file there that the stage did not search are kept).
// A folder holding an interrupted experiment is continued: finished stages are read back, an interrupted
// one resumes from its checkpoint, the timing runs again (same seeds).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/game_comparison.hpp"
#include "opt/evaluator.hpp"
#include "opt/task_file.hpp"

namespace kicklab::experiments {

struct WalkProgressionOptions {
  std::vector<int> types{0};
  long iterations = 3000;         // candidates per stage; 0: until the optimizer or the budget ends it
  double budget_s = 0.0;          // wall seconds for the whole experiment (every type); 0: none
  int trials = 0;                 // per candidate; 0: each task file's
  int jobs = 0;                   // local worker processes; 0: every core
  std::uint64_t seed = 1;
  // Each stage's result: the best mean of its confirm_candidates best candidates on confirm_trials fresh
  // seeds (task_run.hpp's confirmation), what the next stages hold and start from; 0: the run's best.
  int confirm_candidates = 5;
  int confirm_trials = 10;
  int speed_runs = 10;            // timing runs per set
  double speed_window_s = 10.0;   // the paper's ten seconds
  std::filesystem::path out;      // default runs/walk-progression-<date>-<time>-s<seed>
  bool install = false;           // also write the learned sets into install_dir/type<N>/ (those that fell
                                  // in no timing run and no other walk, unless force_install)
  bool force_install = false;
  std::filesystem::path install_dir;  // default <data>/params/walk
  int games = 0;                  // games per comparison (0: none)
  int game_jobs = 0;              // games at the same time; 0: every core
  double half_time_s = 0.0;       // 0: the rules' (300 s)
  std::filesystem::path executable;  // the kicklab binary that plays the games (/proc/self/exe when empty)
  bool progress = true;
  std::string command_line;
  // Every stage's trials on this evaluator (the MPI ranks of `mpirun ... walk-progression`), told each stage
  // by set_context (task_run.hpp's stage_context); nullptr: `jobs` local workers per stage.
  opt::Evaluator* evaluator = nullptr;
  std::function<void(const std::string&)> set_context;
};

// One stage of the progression.
struct WalkStage {
  const char* name;       // "goToTarget", "sprint", "positioning"
  const char* task_file;  // under <data>/opt/tasks
  const char* set;        // the walk set it learns
  const char* from;       // the stage whose best gives the initial values, or nullptr (the type's set)
};
const std::vector<WalkStage>& walk_stages();

// A timed set: one object of --json's "sets".
struct WalkSetRow {
  std::string set;   // "initial" (before the progression), "goToTarget", "sprint", "positioning"
  int type = 0;
  double forward_10s_mps = 0.0;
  double min_mps = 0.0, max_mps = 0.0;
  int falls = 0;
  int runs = 0;
  // The set's other walks (tasks::walk_robustness: backward, sideways, turning, random commands; speed_runs
  // runs of each over speed_window_s): a set that falls there is not installed without force_install.
  int other_falls = 0;
  int other_runs = 0;
  std::vector<std::string> other_fell;  // "backward seed 3", ...
  bool installed = false;
  double paper_mps = 0.0;  // NaN where the paper gives no number
  double target_mps = 0.0;  // issue 9's sprint target (1.0 type 0, 0.8 others); NaN for the other sets
  std::string stage;        // "" for initial
  double best_fitness = 0.0;  // the stage's (NaN for initial)
  long evaluations = 0;
};


struct WalkProgressionResult {
  std::vector<WalkSetRow> rows;  // empty when interrupted
  std::vector<GameComparison> games;  // with options.games > 0
  std::filesystem::path folder;
  std::vector<std::filesystem::path> installed;  // files written with `install`
  double wall_s = 0.0;
  bool interrupted = false;
};

// Each stage's task file checked (it exists, is the expected task and learns the stage's set). OptError
// naming the file otherwise.
void check_walk_progression_tasks(const WalkProgressionOptions& options);

// Throws opt::OptError for bad input and failures.
WalkProgressionResult run_walk_progression(const WalkProgressionOptions& options, const std::atomic<bool>& stop);

// The text table (ours beside the paper's), the CSV, and {"sets": [...], "wall_s": ...}.
std::string format_walk_sets(const std::vector<WalkSetRow>& rows);
std::string walk_sets_csv(const std::vector<WalkSetRow>& rows);
nlohmann::json walk_sets_json(const std::vector<WalkSetRow>& rows, double wall_s);

// A learned set as a file of data/params/walk/type<N>/: `header` (comment lines), the learned values, then
// the keys of `previous` (the file it replaces, "" none) that are not learned, as they were.
std::string learned_set_file(const std::string& header, const std::string& layer, const std::string& previous,
                             const std::string& origin);
// A TOML basic string of `text` (quoted, escaped).
std::string toml_string(const std::string& text);

}  // namespace kicklab::experiments
