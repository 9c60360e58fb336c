// The ask/tell contract, bounds, determinism and checkpoints of CmaEs.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "opt/cmaes/cmaes.hpp"
#include "test_functions.hpp"

namespace kicklab::opt {
namespace {

using testing::box;
using testing::evaluate;
using testing::sphere;

TEST(CmaEsContract, AskTellAlternateAndIdsMustMatch) {
  CmaEs es(box(3, -1.0, 1.0, 0.5), CmaEsSettings{}, 1, 7);
  EXPECT_THROW(es.tell({}), OptError);  // no ask yet
  const std::vector<Candidate> batch = es.ask();
  ASSERT_EQ(batch.size(), 7u);  // 4 + floor(3 ln 3)
  EXPECT_THROW(es.ask(), OptError);
  std::vector<Evaluation> results = evaluate(batch, sphere);

  std::vector<Evaluation> missing(results.begin(), results.end() - 1);
  EXPECT_THROW(es.tell(missing), OptError);
  std::vector<Evaluation> extra = results;
  extra.push_back(results.front());
  extra.back().candidate.id = 9999;
  EXPECT_THROW(es.tell(extra), OptError);
  std::vector<Evaluation> stranger = results;
  stranger.back().candidate.id = 9999;
  EXPECT_THROW(es.tell(stranger), OptError);
  std::vector<Evaluation> twice = results;
  twice.back() = twice.front();
  EXPECT_THROW(es.tell(twice), OptError);
  std::vector<Evaluation> no_outcome = results;
  no_outcome[2].outcomes.clear();
  EXPECT_THROW(es.tell(no_outcome), OptError);

  // The rejected tells changed nothing: the right one (in another order) is taken.
  std::reverse(results.begin(), results.end());
  const std::vector<Verdict> verdicts = es.tell(results);
  ASSERT_EQ(verdicts.size(), results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(verdicts[i].id, results[i].candidate.id);
    EXPECT_DOUBLE_EQ(verdicts[i].fitness, results[i].outcomes.front().value);
    EXPECT_EQ(verdicts[i].info.at("generation").get<int>(), 0);
    EXPECT_EQ(verdicts[i].info.at("restart").get<int>(), 0);
    EXPECT_DOUBLE_EQ(verdicts[i].info.at("sigma").get<double>(), 0.3);
  }
  const double best_told = std::max_element(results.begin(), results.end(), [](const Evaluation& a, const Evaluation& b) {
                             return a.outcomes[0].value < b.outcomes[0].value;
                           })->outcomes[0].value;
  EXPECT_DOUBLE_EQ(es.best_fitness(), best_told);
  EXPECT_EQ(es.generation(), 1);
  const std::vector<Candidate> next = es.ask();
  EXPECT_EQ(next.front().id, batch.back().id + 1);
}

TEST(CmaEsContract, FitnessIsTheMeanOfTheTrials) {
  CmaEs es(box(2, -1.0, 1.0, 0.0), CmaEsSettings{}, 3, 1);
  const std::vector<Candidate> batch = es.ask();
  ASSERT_EQ(batch.front().trials, 3);
  std::vector<Evaluation> results;
  for (const Candidate& c : batch) results.push_back({c, {{1.0, true}, {2.0, false}, {6.0, true}}});
  for (const Verdict& v : es.tell(results)) EXPECT_DOUBLE_EQ(v.fitness, 3.0);
  std::vector<Evaluation> short_results;
  for (const Candidate& c : es.ask()) short_results.push_back({c, {{1.0, true}}});
  EXPECT_THROW(es.tell(short_results), OptError);
}

// A start on the box's corner, a step as wide as the box and the optimum outside it: every candidate is
// still inside, and the search ends on the boundary.
void expect_inside(BoundsHandling bounds) {
  const SearchSpace space = box(4, 1.0, 3.0, 1.0);
  CmaEsSettings settings;
  settings.sigma0 = 1.0;
  settings.bounds = bounds;
  CmaEs es(space, settings, 1, 3);
  long outside = 0;
  for (int g = 0; g < 200 && !es.done(); ++g) {
    const std::vector<Candidate> batch = es.ask();
    for (const Candidate& c : batch) outside += space.contains(c.x) ? 0 : 1;
    es.tell(evaluate(batch, sphere));
  }
  EXPECT_EQ(outside, 0);
  for (double v : es.best()) EXPECT_NEAR(v, 1.0, 1e-3);
}

TEST(CmaEsBounds, ResampledCandidatesStayInside) { expect_inside(BoundsHandling::Resample); }
TEST(CmaEsBounds, ClippedCandidatesStayInside) { expect_inside(BoundsHandling::Clip); }

std::vector<std::vector<double>> asks(CmaEs& es, int generations) {
  std::vector<std::vector<double>> xs;
  for (int g = 0; g < generations; ++g) {
    const std::vector<Candidate> batch = es.ask();
    for (const Candidate& c : batch) xs.push_back(c.x);
    es.tell(evaluate(batch, testing::rosenbrock));
  }
  return xs;
}

TEST(CmaEsDeterminism, SameSeedSameAsks) {
  const SearchSpace space = box(5, -5.0, 5.0, 2.0);
  CmaEs a(space, CmaEsSettings{}, 1, 42);
  CmaEs b(space, CmaEsSettings{}, 1, 42);
  CmaEs c(space, CmaEsSettings{}, 1, 43);
  const auto xa = asks(a, 30);
  EXPECT_EQ(xa, asks(b, 30));
  EXPECT_NE(xa, asks(c, 30));
}

TEST(CmaEsCheckpoint, RestoreMidRunContinuesIdentically) {
  const SearchSpace space = box(6, -5.0, 5.0, 2.0);
  CmaEsSettings settings;
  settings.restarts = 2;
  CmaEs a(space, settings, 1, 5);
  asks(a, 25);
  // Through text, as a checkpoint file: 17 significant digits give back the same doubles.
  const std::string text = a.save().dump();
  CmaEs b(space, settings, 1, 999);
  b.restore(nlohmann::json::parse(text));
  EXPECT_EQ(b.save().dump(), text);
  EXPECT_EQ(asks(a, 40), asks(b, 40));
  EXPECT_EQ(a.save(), b.save());
  EXPECT_EQ(a.best(), b.best());

  // Saved with a batch pending: the restored optimizer takes that batch's results.
  const std::vector<Candidate> pending = a.ask();
  CmaEs c(space, settings, 1, 1);
  c.restore(nlohmann::json::parse(a.save().dump()));
  EXPECT_THROW(c.ask(), OptError);
  a.tell(evaluate(pending, testing::rosenbrock));
  c.tell(evaluate(pending, testing::rosenbrock));
  EXPECT_EQ(asks(a, 10), asks(c, 10));
}

TEST(CmaEsCheckpoint, RestoreChecksNameAndDimension) {
  CmaEs a(box(3, -1.0, 1.0, 0.0), CmaEsSettings{}, 1, 1);
  nlohmann::json state = a.save();
  EXPECT_EQ(state.at("best_fitness"), "-inf");  // JSON has no infinity
  CmaEs other_dimension(box(4, -1.0, 1.0, 0.0), CmaEsSettings{}, 1, 1);
  EXPECT_THROW(other_dimension.restore(state), OptError);
  nlohmann::json clop = state;
  clop["optimizer"] = "clop";
  EXPECT_THROW(a.restore(clop), OptError);
  nlohmann::json broken = state;
  broken["C"] = nlohmann::json::array();
  EXPECT_THROW(a.restore(broken), OptError);
  EXPECT_EQ(a.save(), state);  // a failed restore leaves the optimizer as it was
}

TEST(CmaEsBudget, MaxEvaluationsCutsTheLastGeneration) {
  CmaEsSettings settings;
  settings.max_evaluations = 25;
  CmaEs es(box(10, -5.0, 5.0, 2.0), settings, 1, 1);
  long asked = 0;
  while (!es.done()) {
    const std::vector<Candidate> batch = es.ask();
    asked += static_cast<long>(batch.size());
    es.tell(evaluate(batch, sphere));
  }
  EXPECT_EQ(asked, 25);
  EXPECT_EQ(es.stop_reason(), "max_evaluations");
  EXPECT_TRUE(es.ask().empty());
}

}  // namespace
}  // namespace kicklab::opt

namespace kicklab::opt {
namespace {

// Without a budget the run ends by itself once converged: Hansen's TolFun/TolX with the defaults.
TEST(CmaEsStop, SphereStopsOnToleranceOnceConverged) {
  CmaEs es(testing::box(10, -5.0, 5.0, 3.0), CmaEsSettings{}, 1, 4);
  const testing::RunResult r = testing::minimize(es, testing::sphere, 0.0, 100000);
  EXPECT_TRUE(es.done());
  EXPECT_TRUE(es.stop_reason() == "ftol" || es.stop_reason() == "xtol") << es.stop_reason();
  EXPECT_LT(r.best_f, 1e-10);
  EXPECT_LT(r.evaluations, 6000);
  EXPECT_GT(r.evaluations, 1500);  // not before the sphere's ~1500 evaluations to 1e-8
  std::cout << "sphere stopped by " << es.stop_reason() << " after " << r.evaluations << " evaluations, f "
            << r.best_f << "\n";
}

}  // namespace
}  // namespace kicklab::opt
