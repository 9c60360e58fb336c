#pragma once
// Usage: InlineEvaluator eval(trial); auto batch = eval.evaluate(candidates, run_seed, &stop);
// Runs every trial in the calling process, candidate by candidate, trial by trial (tests, `--jobs 1`,
// debugging under gdb). A trial that throws ends the batch with an OptError naming the candidate and trial
// at once (a pure trial would throw again). `stop` is checked between trials. TrialRecord.worker = 0.
#include "opt/evaluator.hpp"

namespace kicklab::opt {

class InlineEvaluator : public Evaluator {
 public:
  explicit InlineEvaluator(TrialFunction trial);
  std::optional<BatchResult> evaluate(const std::vector<Candidate>& candidates, std::uint64_t run_seed,
                                      const std::atomic<bool>* stop = nullptr) override;
  int workers() const override { return 1; }

 private:
  TrialFunction trial_;
};

}  // namespace kicklab::opt
