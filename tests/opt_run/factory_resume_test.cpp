// The optimizers by name (factory.hpp) through the run loop: each real optimizer, stopped in the middle of
// a batch and resumed from its run folder, ends in the same state with the same history as an
// uninterrupted run with the same seed (the contract resume rests on), and bad names/settings are errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "opt/run/factory.hpp"
#include "opt/run/progress.hpp"
#include "opt/run/run.hpp"
#include "opt/run/run_folder.hpp"
#include "stand_ins.hpp"
#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
using kicklab::opt::OptError;
using kicklab::opt::RunConfig;
using kicklab::opt::SearchSpace;
using kicklab::opt::testing::HookedEvaluator;
using kicklab::opt::testing::noisy_sphere;
namespace run_folder = kicklab::opt::run_folder;

const SearchSpace& space() {
  static const SearchSpace s({{"a", -1.0, 1.0, -0.5}, {"b", -2.0, 2.0, 1.0}, {"c", 0.0, 10.0, 2.0}});
  return s;
}

std::string params_text(const SearchSpace&, const std::vector<double>& x) {
  return nlohmann::json(x).dump() + "\n";
}

std::vector<std::string> history_without_time(const fs::path& folder) {
  std::ifstream in(folder / "history.jsonl");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("time_s");
    for (auto& t : j["trials"]) t.erase("seconds");
    lines.push_back(j.dump());
  }
  return lines;
}

RunConfig config(const fs::path& folder, long max_evaluations, bool resume) {
  RunConfig c;
  c.folder = folder;
  c.seed = 21;
  c.max_evaluations = max_evaluations;
  c.resume = resume;
  c.command_line = "test";
  c.progress = false;
  return c;
}

class FactoryResume : public ::testing::TestWithParam<std::string> {};

TEST_P(FactoryResume, StoppedAndResumedEqualsUninterrupted) {
  const std::string name = GetParam();
  const int trials = 2;
  const long max_evaluations = 40;
  const fs::path whole = kicklab::testing::unique_temp_path("factory-whole-" + name);
  const fs::path cut = kicklab::testing::unique_temp_path("factory-cut-" + name);
  fs::remove_all(whole);
  fs::remove_all(cut);
  // CLOP's default outcomes are win/loss; the sphere's are real values.
  const toml::table settings = name == "clop" ? toml::parse("outcome = \"real\"\nbatch = 3\n") : toml::table{};
  const auto make = [&] { return kicklab::opt::make_optimizer(name, space(), settings, trials, 21, "test"); };

  std::atomic<bool> no_stop{false};
  auto ref = make();
  HookedEvaluator ref_eval(noisy_sphere);
  const auto ref_summary =
      kicklab::opt::run_optimization(*ref, ref_eval, space(), config(whole, max_evaluations, false), params_text, no_stop);
  ASSERT_GE(ref_summary.evaluations, max_evaluations);

  // Stop twice (after 13 trials of the first session, 15 of the second: within a batch of every
  // optimizer here), then resume to the end.
  std::atomic<bool> stop{false};
  long stops = 0;
  for (long stop_after : {13L, 15L}) {
    auto opt = make();
    HookedEvaluator eval(noisy_sphere);
    eval.after_trial = [&, stop_after](long n) {
      if (n + 1 == stop_after) stop = true;
    };
    const auto s = kicklab::opt::run_optimization(*opt, eval, space(), config(cut, max_evaluations, stops > 0),
                                                  params_text, stop);
    EXPECT_EQ(s.stopped, "interrupted");
    stop = false;
    ++stops;
  }
  auto resumed = make();
  HookedEvaluator eval(noisy_sphere);
  const auto s = kicklab::opt::run_optimization(*resumed, eval, space(), config(cut, max_evaluations, true),
                                                params_text, stop);
  EXPECT_EQ(s.evaluations, ref_summary.evaluations);
  EXPECT_EQ(s.best, ref_summary.best);
  EXPECT_EQ(s.best_fitness, ref_summary.best_fitness);
  EXPECT_EQ(s.stopped, ref_summary.stopped);
  EXPECT_EQ(resumed->save(), ref->save());
  EXPECT_EQ(history_without_time(cut), history_without_time(whole));
  fs::remove_all(whole);
  fs::remove_all(cut);
}

INSTANTIATE_TEST_SUITE_P(Optimizers, FactoryResume, ::testing::Values("cmaes", "clop", "evolution"));

TEST(Factory, NamesAndErrors) {
  EXPECT_EQ(kicklab::opt::optimizer_names(), (std::vector<std::string>{"clop", "cmaes", "evolution"}));
  const toml::table none;
  try {
    kicklab::opt::make_optimizer("nelder-mead", space(), none, 1, 1, "tasks/x.toml");
    FAIL() << "no error";
  } catch (const OptError& e) {
    EXPECT_NE(std::string(e.what()).find("tasks/x.toml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nelder-mead"), std::string::npos) << e.what();
  }
  const toml::table bad = toml::parse("no_such_key = 1\n");
  for (const std::string& name : kicklab::opt::optimizer_names()) {
    EXPECT_THROW(kicklab::opt::make_optimizer(name, space(), bad, 1, 1, "tasks/x.toml"), OptError) << name;
    auto o = kicklab::opt::make_optimizer(name, space(), none, 3, 1, "tasks/x.toml");
    EXPECT_EQ(o->name(), name);
    const auto batch = o->ask();
    ASSERT_FALSE(batch.empty()) << name;
    EXPECT_EQ(batch.front().trials, 3) << name;
  }
}

TEST(Progress, LineShowsRateEtaAndBest) {
  kicklab::opt::ProgressState p;
  p.evaluations = 50;
  p.session_evaluations = 20;
  p.session_s = 10.0;
  p.elapsed_s = 40.0;
  p.max_evaluations = 100;
  p.best_fitness = 2.5;
  p.has_best = true;
  // 2 evaluations/s, 50 to go: 25 s.
  EXPECT_EQ(kicklab::opt::progress_line(p), "eval 50/100  2.00/s  ETA 25s  elapsed 40s  best 2.5");
  p.budget_s = 50.0;  // the budget ends first: 10 s left
  EXPECT_EQ(kicklab::opt::progress_line(p), "eval 50/100  2.00/s  ETA 10s  elapsed 40s  best 2.5");
  p.max_evaluations = 0;
  p.budget_s = 0.0;
  p.has_best = false;
  p.elapsed_s = 125.0;
  EXPECT_EQ(kicklab::opt::progress_line(p), "eval 50  2.00/s  elapsed 2m05s");
}

}  // namespace
