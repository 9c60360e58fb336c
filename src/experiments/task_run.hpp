#pragma once
// The run machinery shared by `kicklab optimize` and the experiments: a task file (by path or task name)
// read, the searched subset chosen (--class), initial values taken from a previous run (--from), the task
// and the optimizer built, and the run folder's own files (task.toml, search.json) written, so that one
// class of the kick experiment is the same run as `kicklab optimize kick-distance --class C1`.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "opt/evaluator.hpp"
#include "opt/optimizer.hpp"
#include "opt/run/run.hpp"
#include "opt/run/subspace.hpp"
#include "opt/task_file.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::experiments {

// A task file path, or a task name: `kick-distance` -> <data>/opt/tasks/kick_distance.toml ('-' -> '_').
// OptError naming what was asked and listing the task files there when it is neither.
std::filesystem::path resolve_task_file(const std::string& name_or_path);
// Where the shipped task files are: <data>/opt/tasks.
std::filesystem::path tasks_folder();
// The task names with a file under <data>/opt/tasks ("kick-distance", "leg-swing", ...).
std::vector<std::string> task_file_names();

struct TaskRunRequest {
  std::filesystem::path task_file;      // a new run; empty with resume
  std::string task_text;                // "" the task file's; else this text, named task_file in errors (an
                                        // experiment's stage: the file with settings changed)
  std::filesystem::path resume;         // the folder of a run to continue; empty for a new run
  std::optional<std::string> subset;    // --class (nullopt: the file's `subset`, else every parameter)
  std::filesystem::path from;           // --from: a run folder or summary.json ("" none)
  std::map<std::string, double> initial;  // initial values by name, after `from` (an experiment's choice)
  std::string initial_origin;           // names `initial` in errors
  std::string optimizer;                // "" the file's
  int trials = 0;                       // 0 the file's
  std::uint64_t seed = 1;               // ignored on resume (the checkpoint's)
};

struct PreparedRun {
  opt::TaskFile file;                   // space = the full space, initial values after --from
  std::string text;                     // the task file's text (a new run), for task.toml
  opt::SubspaceSearch search;
  int trials = 1;
  std::string optimizer_name;
  std::uint64_t seed = 1;
  std::string from;
  std::shared_ptr<tasks::OptimizationTask> task;
  std::unique_ptr<opt::Optimizer> optimizer;  // over search.searched

  // The trial of the optimizer's x: expanded to the task's full x, then the task's trial.
  opt::TrialFunction trial() const;
  // best.params of the optimizer's x (the task's format of the full x).
  opt::ParamsWriter params_writer() const;
  // What search.json holds.
  nlohmann::json record() const;
};

// Throws OptError (bad file, class, --from, optimizer or setting), naming what and where.
PreparedRun prepare_task_run(const TaskRunRequest& request);

// A new run's own files: task.toml (the file's text with the optimizer and trials lines saying what the
// run used) and search.json. Refuses a folder that already holds a run.
void write_run_files(const PreparedRun& run, const std::filesystem::path& folder);

// One optimization of an experiment (a class of kick-table4, a stage of walk-progression) in its own run
// folder, as `kicklab optimize` runs it: new, resumed from the folder's checkpoint, or read back when it
// finished before (stage_finished), so that an interrupted experiment continues where it stopped.
struct StageRequest {
  std::filesystem::path folder;
  TaskRunRequest request;     // a new run's (the folder's checkpoint decides whether it resumes instead)
  long max_evaluations = 0;   // 0: none
  double budget_s = 0.0;      // wall seconds; 0: none
  int jobs = 1;               // local worker processes
  std::string label;          // the progress line's prefix
  std::string command_line;
  bool progress = true;
  // An evaluator shared by the stages (MPI ranks serving a whole experiment) and how to tell it the stage's
  // context (stage_context); nullptr: `jobs` local workers for this stage.
  opt::Evaluator* evaluator = nullptr;
  std::function<void(const std::string&)> set_context;
  // Confirmation (0 candidates: none): a noisy task's best is its luckiest evaluation, so the stage's result
  // is instead the best mean of the run's `confirm_candidates` best candidates, each evaluated again on
  // `confirm_trials` fresh seeds (never the run's). Written to the folder's confirmed.json (the candidates,
  // their means and successes, and "params", readable by --from / read_run_params); read back when it holds
  // the same counts.
  int confirm_candidates = 0;
  int confirm_trials = 0;
};

struct StageOutcome {
  opt::TaskFile file;                    // the run's task.toml
  std::map<std::string, double> params;  // the best, every parameter of the task by name
  double best_fitness = 0.0;
  long evaluations = 0;
  int trials = 0;
  std::string stopped;                   // the summary's ("done", "max-evaluations", "budget")
  bool interrupted = false;              // stopped by the stop flag: nothing else is set
  // With confirmation: `params` are the confirmed candidate's; its mean over the fresh seeds.
  bool confirmed = false;
  std::uint64_t confirmed_id = 0;
  double confirmed_fitness = 0.0;
  int confirmed_successes = 0;          // of confirm_trials
};

// confirmed.json of a stage folder: where a confirmed stage's result is (for --from of the next stage).
std::filesystem::path confirmed_file(const std::filesystem::path& folder);

// The folder's summary says the run ended (not interrupted) by its optimizer, a budget, or after at least
// `max_evaluations` candidates.
bool stage_finished(const std::filesystem::path& folder, long max_evaluations);
// Throws OptError for bad input; plots the run (opt/plot) when it has enough for a plot.
StageOutcome run_stage(const StageRequest& stage, const std::atomic<bool>& stop);

// What a worker needs to run a stage's trials: its run folder's task.toml and search.json (as JSON text),
// sent with each job by a shared evaluator (MpiEvaluator::set_context).
std::string stage_context(const std::filesystem::path& folder);
// A worker's trial of any stage: the task built from the context (once per context, then kept), then its
// trial. OptError for a malformed context.
opt::ContextTrialFunction stage_trials();

// The task file's text with top-level `key = ...` lines replaced (comments kept), e.g. the optimizer
// chosen by --optimizer. A key not in the text is appended before the first table.
std::string replace_top_level(const std::string& text, const std::string& origin,
                              const std::vector<std::pair<std::string, std::string>>& key_values);
// The same in the table [`table`] (a key's value may span lines: all of them are replaced); a key not in it
// is added after its header. OptError when the text has no such table.
std::string replace_in_table(const std::string& text, const std::string& origin, const std::string& table,
                             const std::vector<std::pair<std::string, std::string>>& key_values);

}  // namespace kicklab::experiments
