#pragma once
// The run machinery shared by `kicklab optimize` and the experiments: a task file (by path or task name)
// read, the searched subset chosen (--class), initial values taken from a previous run (--from), the task
// and the optimizer built, and the run folder's own files (task.toml, search.json) written, so that one
// class of the kick experiment is the same run as `kicklab optimize kick-distance --class C1`.
#include <cstdint>
#include <filesystem>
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
// The task names with a file under <data>/opt/tasks ("kick-distance", "leg-swing", ...).
std::vector<std::string> task_file_names();

struct TaskRunRequest {
  std::filesystem::path task_file;      // a new run; empty with resume
  std::filesystem::path resume;         // the folder of a run to continue; empty for a new run
  std::optional<std::string> subset;    // --class (nullopt: the file's `subset`, else every parameter)
  std::filesystem::path from;           // --from: a run folder or summary.json ("" none)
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

// The task file's text with top-level `key = ...` lines replaced (comments kept), e.g. the optimizer
// chosen by --optimizer. A key not in the text is appended before the first table.
std::string replace_top_level(const std::string& text, const std::string& origin,
                              const std::vector<std::pair<std::string, std::string>>& key_values);

}  // namespace kicklab::experiments
