#pragma once
// One optimization run: the ask -> evaluate -> tell loop with its run folder, anytime stop and resume.
//
// The run folder (printed at the end) holds:
//   command.txt      the command line that started the run (and one line per --resume after it)
//   task.toml        a copy of the task file, so the run can be resumed and read without the original
//   history.jsonl    one line per evaluated candidate, written at tell() (never for a batch cut short):
//     {"eval": 0-based count, "id": candidate id, "x": {"<name>": value, ...},
//      "trials": [{"value": v, "success": true, "seed": s, "worker": w, "seconds": t, "attempts": a}, ...],
//      "fitness": f, "info": {optimizer's verdict info}, "best_fitness": best so far, "time_s": since start}
//   checkpoint.json  {"optimizer": save(), "evaluations": n, "batches": b, "elapsed_s": t, "seed": s},
//                    written after every tell() (atomically: written beside, then renamed)
//   best.params      the best parameters in the task's own format (OptimizationTask::format_params),
//                    rewritten whenever the best changes and at the end
//   summary.json     {"best_fitness", "best": {"<name>": value}, "evaluations", "seconds", "stopped": why}
//                    and, for a search of a subset (RunConfig::subspace): "subset", "searched": [names],
//                    "fixed": {held name: value}, "params": {every name: value} (the task's full x)
//   search.json      what was searched (subspace.hpp; written by the caller, read back on --resume)
// A history line of a subset search has "x" = the searched parameters only and "fixed" = the held ones.
//
// Stop: a SIGINT/SIGTERM (or the stop flag) ends the run after the batch in flight is abandoned; the
// checkpoint and history stay those of the last tell(), so --resume asks that batch again with the same
// generator state, and an interrupted + resumed run ends in the same state as an uninterrupted one.
// On resume, history lines beyond the checkpoint's count (a crash between the two writes) are dropped.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "opt/evaluator.hpp"
#include "opt/optimizer.hpp"
#include "opt/run/subspace.hpp"
#include "opt/space.hpp"

namespace kicklab::opt {

struct RunConfig {
  std::filesystem::path folder;   // created (or, with resume, read back)
  std::uint64_t seed = 1;         // trial seeds derive from it (trial_seed)
  long max_evaluations = 0;       // candidates; 0: until the optimizer is done (or stopped)
  double budget_s = 0.0;          // wall seconds; 0: none
  bool resume = false;
  std::string command_line;
  bool progress = true;           // the progress line on a terminal (never when stderr is not a tty)
  std::string label;              // the progress line's prefix (an experiment's class name); "" none
  // The search of a subset: `space` given to run_optimization is subspace->searched; the held values go
  // into the history and summary (nullptr: a search of every parameter, nothing more is written).
  const SubspaceSearch* subspace = nullptr;
};

struct RunSummary {
  std::vector<double> best;
  double best_fitness = 0.0;
  long evaluations = 0;
  double seconds = 0.0;
  std::string stopped;  // "done", "max-evaluations", "budget", "interrupted"
};

// Writes best.params: the task's format of the best parameters.
using ParamsWriter = std::function<std::string(const SearchSpace&, const std::vector<double>& x)>;

// `stop` is polled between trials; install_stop_signals() wires SIGINT/SIGTERM to it.
RunSummary run_optimization(Optimizer& optimizer, Evaluator& evaluator, const SearchSpace& space,
                            const RunConfig& config, const ParamsWriter& write_params,
                            const std::atomic<bool>& stop);
const std::atomic<bool>& install_stop_signals();

}  // namespace kicklab::opt
