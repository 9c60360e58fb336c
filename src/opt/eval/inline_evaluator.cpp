#include "opt/eval/inline_evaluator.hpp"

#include <utility>

#include "opt/eval/batch_book.hpp"

namespace kicklab::opt {

InlineEvaluator::InlineEvaluator(TrialFunction trial) : trial_(std::move(trial)) {}

std::optional<BatchResult> InlineEvaluator::evaluate(const std::vector<Candidate>& candidates,
                                                     std::uint64_t run_seed, const std::atomic<bool>* stop) {
  constexpr int in_process = 0;
  BatchBook book(candidates, run_seed, /*max_attempts=*/1);
  std::uint64_t ticket = 0;
  while (!book.complete()) {
    if (stop != nullptr && stop->load()) return std::nullopt;
    wire::TrialJob job;
    const std::size_t index = book.start_next(in_process, ++ticket, job);
    const wire::TrialReply reply = wire::run_job(trial_, job);
    if (reply.ok)
      book.succeed(index, reply.outcome, reply.seconds);
    else
      book.fail(index, "it threw: " + reply.error);
  }
  return book.result();
}

}  // namespace kicklab::opt
