#pragma once
// Optimization tasks: a scenario on the embedded simulator plus a fitness, by name, for `kicklab optimize`
// and the experiments. A task object lives in one process (a local worker or an MPI rank) and may keep its
// simulator between trials, but each trial's outcome depends only on (x, seed): trials start from a fresh
// scene, so any worker can run any trial.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "opt/optimizer.hpp"
#include "opt/space.hpp"
#include "opt/task_file.hpp"

namespace kicklab::tasks {

class OptimizationTask {
 public:
  virtual ~OptimizationTask() = default;
  virtual std::string_view name() const = 0;
  // One trial of the parameters x (in the order of the task file's search space).
  virtual opt::TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) = 0;
  // best.params: the parameters in the form the skill reads (a TOML layer of key = value lines, ...).
  virtual std::string format_params(const opt::SearchSpace& space, const std::vector<double>& x) const = 0;
};

// "name = value" lines at full precision for names[i] = x[i] (as many as the shorter has): the body of the
// parameter layer a task hands its agent and writes to best.params.
std::string parameter_lines(const std::vector<std::string>& names, const std::vector<double>& x);

// A task built for its task file: an OptError from `build` prefixed with the file, any other exception
// with the file and the task's name (the make_*_task functions' errors).
template <class Build>
auto built_for_file(const opt::TaskFile& file, std::string_view task, Build build) -> decltype(build()) {
  try {
    return build();
  } catch (const opt::OptError& e) {
    throw opt::OptError(file.path.string() + ": " + e.what());
  } catch (const std::exception& e) {
    throw opt::OptError(file.path.string() + ": " + std::string(task) + ": " + e.what());
  }
}

// The registered task names (`kicklab optimize --list`).
std::vector<std::string> optimization_task_names();
// The task a task file names, set up from its [settings] (OptError naming the file for an unknown task
// or a bad setting) and checked against its search space (every parameter the task reads is there).
std::unique_ptr<OptimizationTask> make_optimization_task(const opt::TaskFile& file);

}  // namespace kicklab::tasks
