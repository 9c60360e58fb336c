#pragma once
// The bookkeeping of one batch for the parallel evaluators: which trials wait, which run where, which are
// done. Each (candidate, trial) is recorded done exactly once (a second result for it is a logic error and
// throws), a failed attempt goes back to the front of the queue until max_attempts is reached, and then
// the batch fails with an OptError naming the candidate, the trial and the last error.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "opt/eval/trial_wire.hpp"
#include "opt/evaluator.hpp"

namespace kicklab::opt {

class BatchBook {
 public:
  BatchBook(const std::vector<Candidate>& candidates, std::uint64_t run_seed, int max_attempts);

  bool complete() const { return done_ == trials_.size(); }
  bool has_waiting() const { return !waiting_.empty(); }
  std::size_t trial_count() const { return trials_.size(); }

  // Takes the next waiting trial, counts an attempt on `worker` and returns its index and job.
  std::size_t start_next(int worker, std::uint64_t ticket, wire::TrialJob& job);
  // The attempt never reached a worker (the worker was found dead before): not counted, back in front.
  void unstart(std::size_t index);
  void succeed(std::size_t index, const TrialOutcome& outcome, double seconds);
  // The attempt failed (the trial threw, its worker died or timed out): retried, or OptError after
  // max_attempts attempts.
  void fail(std::size_t index, const std::string& why);

  BatchResult result() const;

 private:
  struct Trial {
    std::size_t candidate = 0;
    int number = 0;
    std::uint64_t seed = 0;
    bool done = false;
    TrialOutcome outcome;
    TrialRecord record;
  };
  const std::vector<Candidate>& candidates_;
  int max_attempts_;
  std::vector<Trial> trials_;
  std::deque<std::size_t> waiting_;
  std::size_t done_ = 0;
};

}  // namespace kicklab::opt
