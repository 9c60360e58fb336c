// The trial messages keep every double exactly; the inline evaluator's order, errors and stop.
#include <atomic>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "opt/eval/batch_book.hpp"
#include "opt/eval/inline_evaluator.hpp"
#include "opt/eval/trial_wire.hpp"
#include "opt/space.hpp"
#include "synthetic_trials.hpp"

namespace kicklab::opt {
namespace {

TEST(TrialWire, DoublesCrossExactly) {
  const std::vector<double> awkward{0.1, -0.0, std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::max(), std::nextafter(1.0, 2.0), M_PI};
  wire::TrialJob job{42, 0xfedcba9876543210ULL, awkward, ""};
  const wire::TrialJob back = wire::decode_job(wire::encode(job));
  EXPECT_EQ(back.ticket, 42u);
  EXPECT_EQ(back.seed, job.seed);
  ASSERT_EQ(back.x.size(), awkward.size());
  for (std::size_t i = 0; i < awkward.size(); ++i) {
    EXPECT_EQ(back.x[i], awkward[i]);
    EXPECT_EQ(std::signbit(back.x[i]), std::signbit(awkward[i]));
  }
  wire::TrialReply reply{7, false, {1.0 / 3.0, false}, 0.125, "it broke"};
  const wire::TrialReply r = wire::decode_reply(wire::encode(reply));
  EXPECT_EQ(r.ticket, 7u);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.outcome.value, 1.0 / 3.0);
  EXPECT_FALSE(r.outcome.success);
  EXPECT_EQ(r.seconds, 0.125);
  EXPECT_EQ(r.error, "it broke");
}

// A job's context (an experiment stage's task, sent to workers that serve several tasks) crosses whole, and
// run_job hands it to a context trial.
TEST(TrialWire, TheContextCrossesAndReachesTheTrial) {
  wire::TrialJob job{5, 9, {1.5}, std::string("{\"task_text\": \"a = 1\\n\"}\0tail", 29)};
  const wire::TrialJob back = wire::decode_job(wire::encode(job));
  EXPECT_EQ(back.context, job.context);
  EXPECT_EQ(back.x, job.x);
  const wire::TrialReply r = wire::run_job(
      ContextTrialFunction([](const std::string& context, const std::vector<double>& x, std::uint64_t seed) {
        return TrialOutcome{static_cast<double>(context.size()) + x[0] + static_cast<double>(seed), true};
      }),
      back);
  EXPECT_TRUE(r.ok);
  EXPECT_DOUBLE_EQ(r.outcome.value, 29.0 + 1.5 + 9.0);
  EXPECT_EQ(wire::decode_job(wire::encode(wire::TrialJob{1, 2, {3.0}, ""})).context, "");
}

TEST(TrialWire, ATruncatedMessageIsAnError) {
  const std::string bytes = wire::encode(wire::TrialJob{1, 2, {3.0, 4.0}, ""});
  EXPECT_THROW(wire::decode_job(bytes.substr(0, bytes.size() - 1)), OptError);
  EXPECT_THROW(wire::decode_reply(bytes), OptError);  // a job is not a reply
}

TEST(InlineEvaluator, RunsEveryTrialWithItsSeed) {
  const auto candidates = testing::synthetic_candidates(3, 4);
  InlineEvaluator evaluator(testing::synthetic_trial());
  const auto got = evaluator.evaluate(candidates, 5);
  ASSERT_TRUE(got);
  ASSERT_EQ(got->evaluations.size(), 3u);
  for (std::size_t c = 0; c < 3; ++c)
    for (int t = 0; t < 4; ++t) {
      const auto want = testing::synthetic_value(candidates[c].x, trial_seed(5, candidates[c].id, t));
      EXPECT_EQ(got->evaluations[c].outcomes[static_cast<std::size_t>(t)].value, want.value);
      EXPECT_EQ(got->records[c][static_cast<std::size_t>(t)].worker, 0);
      EXPECT_EQ(got->records[c][static_cast<std::size_t>(t)].attempts, 1);
    }
}

TEST(InlineEvaluator, AThrowingTrialIsNamedAndStopIsHeard) {
  const auto candidates = testing::synthetic_candidates(2, 2);
  testing::Faults faults;
  faults.throw_seed = trial_seed(5, candidates[1].id, 0);
  InlineEvaluator throwing(testing::synthetic_trial(faults));
  try {
    throwing.evaluate(candidates, 5);
    FAIL() << "no OptError";
  } catch (const OptError& e) {
    EXPECT_NE(std::string(e.what()).find("trial 0 of candidate 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("synthetic failure"), std::string::npos) << e.what();
  }
  std::atomic<bool> stop{true};
  InlineEvaluator evaluator(testing::synthetic_trial());
  EXPECT_FALSE(evaluator.evaluate(candidates, 5, &stop));
}

TEST(BatchBook, ARecordTwiceIsALogicError) {
  const auto candidates = testing::synthetic_candidates(1, 1);
  BatchBook book(candidates, 1, 2);
  wire::TrialJob job;
  const auto index = book.start_next(1, 1, job);
  book.succeed(index, {1.0, true}, 0.0);
  EXPECT_TRUE(book.complete());
  EXPECT_THROW(book.succeed(index, {1.0, true}, 0.0), std::logic_error);
}

}  // namespace
}  // namespace kicklab::opt
