#pragma once
// The kick-distance task (tasks/kick_distance_task.hpp) for the experiment and `kicklab bench kick`, and
// its test kicks run in parallel: each kick measured by KickDistanceTask::run (the whole result, not just
// the trial's fitness), spread over J forked worker processes (the simulator is per process; a fork after
// the task is built gives each worker its own copy), results back over pipes.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "opt/task_file.hpp"
#include "tasks/kick_distance_task.hpp"

namespace kicklab::experiments {

// make_kick_distance_task(file) (OptError naming the file for a task file of another task).
std::shared_ptr<tasks::KickDistanceTask> make_kick_task(const opt::TaskFile& file);

using KickFunction = std::function<tasks::KickDistanceResult(const std::vector<double>& x, std::uint64_t seed)>;

struct KickJob {
  std::vector<double> x;  // the task's full x
  std::uint64_t seed = 0;
};

struct MeasuredKick {
  tasks::KickDistanceResult result;
  double wall_s = 0.0;  // wall time of the kick in its worker
};

// Runs every job on `workers` processes (1: still one forked process, so a crash in a kick is reported,
// not fatal). Results in the jobs' order. `done(n)` is called in this process as results arrive.
// Throws opt::OptError when a kick throws (its message) or a worker dies (the kicks it had not reported);
// returns an empty vector soon after `stop` turns true (workers killed).
std::vector<MeasuredKick> run_kicks(const KickFunction& kick, const std::vector<KickJob>& jobs, int workers,
                                    const std::atomic<bool>* stop = nullptr,
                                    const std::function<void(std::size_t)>& done = {});

}  // namespace kicklab::experiments
