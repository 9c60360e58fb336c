// The run loop (src/opt/run/run.hpp) with a stand-in optimizer and evaluator: one history line per
// evaluation, a checkpoint after every tell, exact resume after a stop mid-batch, the history cut back to
// the checkpoint, the summary and best.params, and the folder's refusals.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#include "opt/run/run.hpp"
#include "opt/run/run_folder.hpp"
#include "stand_ins.hpp"
#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
using kicklab::opt::OptError;
using kicklab::opt::Parameter;
using kicklab::opt::RunConfig;
using kicklab::opt::RunSummary;
using kicklab::opt::SearchSpace;
using kicklab::opt::testing::HookedEvaluator;
using kicklab::opt::testing::noisy_sphere;
using kicklab::opt::testing::RandomSearch;
namespace run_folder = kicklab::opt::run_folder;

const SearchSpace& space() {
  static const SearchSpace s({{"a", -1.0, 1.0, 0.0}, {"b", -2.0, 2.0, 1.0}});
  return s;
}

std::string params_text(const SearchSpace& s, const std::vector<double>& x) {
  std::string t;
  for (std::size_t i = 0; i < s.size(); ++i) t += s[i].name + " = " + std::to_string(x[i]) + "\n";
  return t;
}

std::vector<nlohmann::json> history(const fs::path& folder) {
  std::ifstream in(folder / "history.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

// The history without its wall-clock fields (time_s, trial seconds), which differ between runs.
std::vector<nlohmann::json> timeless(std::vector<nlohmann::json> lines) {
  for (auto& l : lines) {
    l.erase("time_s");
    for (auto& t : l["trials"]) t.erase("seconds");
  }
  return lines;
}

struct Fixture {
  fs::path folder;
  explicit Fixture(const std::string& name) : folder(kicklab::testing::unique_temp_path(name)) {
    fs::remove_all(folder);
  }
  ~Fixture() { fs::remove_all(folder); }
};

RunConfig config(const fs::path& folder, long max_evaluations, bool resume = false) {
  RunConfig c;
  c.folder = folder;
  c.seed = 11;
  c.max_evaluations = max_evaluations;
  c.resume = resume;
  c.command_line = resume ? "kicklab optimize --resume x" : "kicklab optimize task.toml";
  c.progress = false;
  return c;
}

TEST(RunLoop, OneHistoryLinePerEvaluationEachIdOnce) {
  Fixture f("run-history");
  RandomSearch opt(space(), 3, 2, 5);
  HookedEvaluator eval(noisy_sphere);
  std::atomic<bool> stop{false};
  const RunSummary s = kicklab::opt::run_optimization(opt, eval, space(), config(f.folder, 10), params_text, stop);
  // Whole batches: the 4th batch of 3 passes 10, and every candidate asked is evaluated and told.
  EXPECT_EQ(s.evaluations, 12);
  EXPECT_EQ(s.stopped, "max-evaluations");
  const auto lines = history(f.folder);
  ASSERT_EQ(lines.size(), 12u);
  std::set<std::uint64_t> ids;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["eval"].get<long>(), static_cast<long>(i));
    ids.insert(lines[i]["id"].get<std::uint64_t>());
    ASSERT_EQ(lines[i]["trials"].size(), 2u);
    for (int t = 0; t < 2; ++t) {
      EXPECT_EQ(lines[i]["trials"][t]["seed"].get<std::uint64_t>(),
                kicklab::opt::trial_seed(11, lines[i]["id"].get<std::uint64_t>(), t));
    }
    EXPECT_TRUE(lines[i]["x"].contains("a") && lines[i]["x"].contains("b"));
    EXPECT_EQ(lines[i]["info"]["told"].get<long>(), static_cast<long>(i));
  }
  EXPECT_EQ(ids.size(), 12u);
  const auto ck = run_folder::read_checkpoint(f.folder);
  EXPECT_EQ(ck.evaluations, 12);
  EXPECT_EQ(ck.batches, 4);
  EXPECT_EQ(ck.seed, 11u);
  EXPECT_EQ(ck.optimizer, opt.save());
  std::ifstream command(f.folder / "command.txt");
  std::string first;
  std::getline(command, first);
  EXPECT_EQ(first, "kicklab optimize task.toml");
}

TEST(RunLoop, CheckpointAfterEveryTell) {
  Fixture f("run-checkpoint");
  RandomSearch opt(space(), 4, 1, 6);
  HookedEvaluator eval(noisy_sphere);
  std::vector<long> seen;
  eval.before_batch = [&](int batch) {
    // Before batch b is evaluated, the folder holds exactly the b batches told so far.
    const auto ck = run_folder::read_checkpoint(f.folder);
    EXPECT_EQ(ck.batches, batch);
    EXPECT_EQ(ck.evaluations, 4L * batch);
    EXPECT_EQ(history(f.folder).size(), static_cast<std::size_t>(4 * batch));
    seen.push_back(ck.evaluations);
  };
  std::atomic<bool> stop{false};
  kicklab::opt::run_optimization(opt, eval, space(), config(f.folder, 20), params_text, stop);
  EXPECT_EQ(seen, (std::vector<long>{0, 4, 8, 12, 16}));
  EXPECT_EQ(run_folder::read_checkpoint(f.folder).evaluations, 20);
}

TEST(RunLoop, ResumeAfterStopMidBatchEndsInTheUninterruptedState) {
  Fixture whole("run-whole"), cut("run-cut");
  std::atomic<bool> no_stop{false};
  RandomSearch ref(space(), 3, 2, 9);
  HookedEvaluator ref_eval(noisy_sphere);
  const RunSummary ref_summary =
      kicklab::opt::run_optimization(ref, ref_eval, space(), config(whole.folder, 15), params_text, no_stop);

  // The stop arrives after the 15th trial: within the 3rd batch (trials 12..17), which is abandoned.
  std::atomic<bool> stop{false};
  {
    RandomSearch first(space(), 3, 2, 9);
    HookedEvaluator eval(noisy_sphere);
    eval.after_trial = [&](long n) {
      if (n == 14) stop = true;
    };
    const RunSummary s =
        kicklab::opt::run_optimization(first, eval, space(), config(cut.folder, 15), params_text, stop);
    EXPECT_EQ(s.stopped, "interrupted");
    EXPECT_EQ(s.evaluations, 6);
    EXPECT_EQ(history(cut.folder).size(), 6u);
    EXPECT_EQ(run_folder::read_checkpoint(cut.folder).evaluations, 6);
  }
  stop = false;
  RandomSearch resumed(space(), 3, 2, 9);  // rebuilt as `kicklab optimize --resume` does, then restored
  HookedEvaluator eval(noisy_sphere);
  const RunSummary s =
      kicklab::opt::run_optimization(resumed, eval, space(), config(cut.folder, 15, true), params_text, stop);
  EXPECT_EQ(s.stopped, ref_summary.stopped);
  EXPECT_EQ(s.evaluations, ref_summary.evaluations);
  EXPECT_EQ(s.best, ref_summary.best);
  EXPECT_EQ(s.best_fitness, ref_summary.best_fitness);
  EXPECT_EQ(resumed.save(), ref.save());
  EXPECT_EQ(timeless(history(cut.folder)), timeless(history(whole.folder)));
  EXPECT_EQ(run_folder::read_checkpoint(cut.folder).optimizer, run_folder::read_checkpoint(whole.folder).optimizer);
  // command.txt: the first command, then one line per resume.
  std::ifstream command(cut.folder / "command.txt");
  std::vector<std::string> commands;
  for (std::string l; std::getline(command, l);) commands.push_back(l);
  EXPECT_EQ(commands, (std::vector<std::string>{"kicklab optimize task.toml", "kicklab optimize --resume x"}));
}

TEST(RunLoop, ResumeDropsHistoryBeyondTheCheckpoint) {
  Fixture whole("run-whole2"), cut("run-cut2");
  std::atomic<bool> stop{false};
  RandomSearch ref(space(), 2, 1, 3);
  HookedEvaluator ref_eval(noisy_sphere);
  kicklab::opt::run_optimization(ref, ref_eval, space(), config(whole.folder, 8), params_text, stop);
  {
    RandomSearch first(space(), 2, 1, 3);
    HookedEvaluator eval(noisy_sphere);
    kicklab::opt::run_optimization(first, eval, space(), config(cut.folder, 4), params_text, stop);
  }
  // A crash between the history's append and the checkpoint's rename: one whole line and half a line more.
  {
    std::ofstream out(cut.folder / "history.jsonl", std::ios::app);
    out << R"({"eval": 4, "id": 99, "x": {}, "trials": []})" << "\n" << R"({"eval": 5, "id")";
  }
  ASSERT_EQ(run_folder::read_checkpoint(cut.folder).evaluations, 4);
  RandomSearch resumed(space(), 2, 1, 3);
  HookedEvaluator eval(noisy_sphere);
  kicklab::opt::run_optimization(resumed, eval, space(), config(cut.folder, 8, true), params_text, stop);
  const auto lines = history(cut.folder);
  ASSERT_EQ(lines.size(), 8u);
  EXPECT_EQ(timeless(lines), timeless(history(whole.folder)));
  EXPECT_EQ(resumed.save(), ref.save());
}

TEST(RunLoop, HistoryShorterThanTheCheckpointIsAnError) {
  Fixture f("run-short");
  std::atomic<bool> stop{false};
  RandomSearch first(space(), 2, 1, 3);
  HookedEvaluator eval(noisy_sphere);
  kicklab::opt::run_optimization(first, eval, space(), config(f.folder, 4), params_text, stop);
  std::ofstream(f.folder / "history.jsonl", std::ios::trunc) << "{}\n";
  RandomSearch resumed(space(), 2, 1, 3);
  EXPECT_THROW(
      kicklab::opt::run_optimization(resumed, eval, space(), config(f.folder, 8, true), params_text, stop),
      OptError);
}

TEST(RunLoop, SummaryAndBestParams) {
  Fixture f("run-summary");
  RandomSearch opt(space(), 3, 1, 4, 9);  // the optimizer itself is done after 9
  HookedEvaluator eval(noisy_sphere);
  std::atomic<bool> stop{false};
  const RunSummary s = kicklab::opt::run_optimization(opt, eval, space(), config(f.folder, 0), params_text, stop);
  EXPECT_EQ(s.stopped, "done");
  EXPECT_EQ(s.evaluations, 9);
  EXPECT_EQ(s.best, opt.best());
  EXPECT_EQ(s.best_fitness, opt.best_fitness());
  const nlohmann::json summary = run_folder::read_json(f.folder / "summary.json");
  EXPECT_EQ(summary["stopped"], "done");
  EXPECT_EQ(summary["evaluations"].get<long>(), 9);
  EXPECT_EQ(summary["best_fitness"].get<double>(), opt.best_fitness());  // 17 digits round-trip exactly
  EXPECT_EQ(summary["best"]["a"].get<double>(), opt.best()[0]);
  EXPECT_EQ(summary["best"]["b"].get<double>(), opt.best()[1]);
  EXPECT_EQ(run_folder::read_text(f.folder / "best.params"), params_text(space(), opt.best()));
  // The last history line's best so far is the summary's.
  EXPECT_EQ(history(f.folder).back()["best_fitness"].get<double>(), opt.best_fitness());
  // No temporary file is left beside the atomically written ones.
  for (const auto& e : fs::directory_iterator(f.folder)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(RunLoop, StopBeforeTheFirstBatchStillResumes) {
  Fixture whole("run-whole3"), cut("run-cut3");
  std::atomic<bool> stop{true};
  RandomSearch first(space(), 2, 1, 8);
  HookedEvaluator eval(noisy_sphere);
  const RunSummary s = kicklab::opt::run_optimization(first, eval, space(), config(cut.folder, 6), params_text, stop);
  EXPECT_EQ(s.stopped, "interrupted");
  EXPECT_EQ(s.evaluations, 0);
  EXPECT_EQ(history(cut.folder).size(), 0u);
  stop = false;
  RandomSearch resumed(space(), 2, 1, 8);
  kicklab::opt::run_optimization(resumed, eval, space(), config(cut.folder, 6, true), params_text, stop);
  RandomSearch ref(space(), 2, 1, 8);
  HookedEvaluator ref_eval(noisy_sphere);
  kicklab::opt::run_optimization(ref, ref_eval, space(), config(whole.folder, 6), params_text, stop);
  EXPECT_EQ(resumed.save(), ref.save());
  EXPECT_EQ(timeless(history(cut.folder)), timeless(history(whole.folder)));
}

TEST(RunLoop, RefusesAnExistingRunAndAWrongSeed) {
  Fixture f("run-refuse");
  std::atomic<bool> stop{false};
  RandomSearch opt(space(), 2, 1, 3);
  HookedEvaluator eval(noisy_sphere);
  kicklab::opt::run_optimization(opt, eval, space(), config(f.folder, 2), params_text, stop);
  RandomSearch again(space(), 2, 1, 3);
  EXPECT_THROW(kicklab::opt::run_optimization(again, eval, space(), config(f.folder, 2), params_text, stop), OptError);
  RunConfig wrong = config(f.folder, 4, true);
  wrong.seed = 12;
  EXPECT_THROW(kicklab::opt::run_optimization(again, eval, space(), wrong, params_text, stop), OptError);
  Fixture none("run-none");
  EXPECT_THROW(kicklab::opt::run_optimization(again, eval, space(), config(none.folder, 4, true), params_text, stop),
               OptError);
}

TEST(RunLoop, BudgetStopsBetweenBatches) {
  Fixture f("run-budget");
  RandomSearch opt(space(), 2, 1, 3);
  HookedEvaluator eval([](const std::vector<double>& x, std::uint64_t seed) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return noisy_sphere(x, seed);
  });
  RunConfig c = config(f.folder, 0);
  c.budget_s = 0.2;
  std::atomic<bool> stop{false};
  const RunSummary s = kicklab::opt::run_optimization(opt, eval, space(), c, params_text, stop);
  EXPECT_EQ(s.stopped, "budget");
  // 40 ms per batch: about 5 batches in 0.2 s; the check between batches lets at most one more start.
  EXPECT_GE(s.evaluations, 4);
  EXPECT_LE(s.evaluations, 14);
  EXPECT_GE(s.seconds, 0.2);
  EXPECT_EQ(history(f.folder).size(), static_cast<std::size_t>(s.evaluations));
}

}  // namespace
