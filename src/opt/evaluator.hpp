#pragma once
// Evaluators run candidates' trials: in this process (tests), on J local worker processes, or on MPI ranks.
// A trial is a pure function of the candidate's parameters and a seed (a task's scenario on its own
// in-process simulator), so any worker may run any trial and a trial given to a second worker after the
// first died gives the same outcome.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "opt/optimizer.hpp"

namespace kicklab::opt {

// One trial: deterministic in (x, seed); may throw (a trial error is reported, not a crash of the run).
using TrialFunction = std::function<TrialOutcome(const std::vector<double>& x, std::uint64_t seed)>;
// A trial that also takes the evaluator's context (MpiEvaluator::set_context): workers that serve one task
// after another (an experiment's stages) build each task from its context, e.g. the stage's task file.
using ContextTrialFunction =
    std::function<TrialOutcome(const std::string& context, const std::vector<double>& x, std::uint64_t seed)>;
// A plain trial as a context trial that ignores its context (one task for the whole run).
inline ContextTrialFunction ignoring_context(TrialFunction trial) {
  return [trial = std::move(trial)](const std::string&, const std::vector<double>& x, std::uint64_t seed) {
    return trial(x, seed);
  };
}

// The seed of trial `trial` of candidate `candidate_id` in a run seeded `run_seed` (splitmix64 of the three):
// the same in every evaluator, so where a trial runs never changes its outcome.
std::uint64_t trial_seed(std::uint64_t run_seed, std::uint64_t candidate_id, int trial);

// Where a trial ran and how long it took (for the history and the progress line).
struct TrialRecord {
  int worker = 0;         // 0: in process; 1..J local workers; MPI rank
  double seconds = 0.0;   // wall time of the trial
  int attempts = 1;       // >1 when a worker died or timed out and the trial was given to another
};

struct BatchResult {
  std::vector<Evaluation> evaluations;           // one per candidate, in the order given
  std::vector<std::vector<TrialRecord>> records;  // [candidate][trial]
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Runs every trial of every candidate (trial seeds from trial_seed(run_seed, ...)); returns when all
  // are done, or std::nullopt soon after `stop` turns true (the batch is abandoned: trials in flight are
  // cancelled or their results dropped). Throws OptError when no worker is left or a trial keeps failing
  // on every worker (its message names the candidate, trial and error).
  virtual std::optional<BatchResult> evaluate(const std::vector<Candidate>& candidates, std::uint64_t run_seed,
                                              const std::atomic<bool>* stop = nullptr) = 0;
  virtual int workers() const = 0;
};

}  // namespace kicklab::opt
