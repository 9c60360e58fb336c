#include "opt/eval/batch_book.hpp"

#include <stdexcept>

#include "opt/space.hpp"

namespace kicklab::opt {

BatchBook::BatchBook(const std::vector<Candidate>& candidates, std::uint64_t run_seed, int max_attempts)
    : candidates_(candidates), max_attempts_(max_attempts) {
  if (max_attempts < 1) throw OptError("evaluator: max_attempts must be >= 1");
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (candidates[c].trials < 1)
      throw OptError("evaluator: candidate " + std::to_string(candidates[c].id) + " asks for " +
                     std::to_string(candidates[c].trials) + " trials");
    for (int t = 0; t < candidates[c].trials; ++t) {
      Trial trial;
      trial.candidate = c;
      trial.number = t;
      trial.seed = trial_seed(run_seed, candidates[c].id, t);
      trial.record.attempts = 0;
      waiting_.push_back(trials_.size());
      trials_.push_back(trial);
    }
  }
}

std::size_t BatchBook::start_next(int worker, std::uint64_t ticket, wire::TrialJob& job) {
  const std::size_t index = waiting_.front();
  waiting_.pop_front();
  Trial& trial = trials_[index];
  ++trial.record.attempts;
  trial.record.worker = worker;
  job.ticket = ticket;
  job.seed = trial.seed;
  job.x = candidates_[trial.candidate].x;
  return index;
}

void BatchBook::unstart(std::size_t index) {
  --trials_[index].record.attempts;
  waiting_.push_front(index);
}

void BatchBook::succeed(std::size_t index, const TrialOutcome& outcome, double seconds) {
  Trial& trial = trials_[index];
  if (trial.done) throw std::logic_error("evaluator: a trial was recorded twice");
  trial.done = true;
  trial.outcome = outcome;
  trial.record.seconds = seconds;
  ++done_;
}

void BatchBook::fail(std::size_t index, const std::string& why) {
  const Trial& trial = trials_[index];
  if (trial.record.attempts >= max_attempts_)
    throw OptError("evaluator: trial " + std::to_string(trial.number) + " of candidate " +
                   std::to_string(candidates_[trial.candidate].id) + " failed " +
                   std::to_string(trial.record.attempts) + " times; last: " + why);
  waiting_.push_front(index);
}

BatchResult BatchBook::result() const {
  BatchResult result;
  result.evaluations.resize(candidates_.size());
  result.records.resize(candidates_.size());
  for (std::size_t c = 0; c < candidates_.size(); ++c) {
    result.evaluations[c].candidate = candidates_[c];
    result.evaluations[c].outcomes.resize(static_cast<std::size_t>(candidates_[c].trials));
    result.records[c].resize(static_cast<std::size_t>(candidates_[c].trials));
  }
  for (const Trial& trial : trials_) {
    const auto t = static_cast<std::size_t>(trial.number);
    result.evaluations[trial.candidate].outcomes[t] = trial.outcome;
    result.records[trial.candidate][t] = trial.record;
  }
  return result;
}

}  // namespace kicklab::opt
