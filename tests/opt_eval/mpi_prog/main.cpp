// test_mpi_eval_prog MODE DIR: rank 0 evaluates a synthetic batch with MpiEvaluator, the other ranks run
// run_mpi_worker; rank 0 prints one line "SUMMARY {json}" (every trial's attempts and rank, and whether
// the values equal the inline evaluator's). MODE: plain | kill (the worker running trial 1 of candidate 3
// is SIGKILLed the first time) | hang (it sleeps far past the timeout the first time) | stop (trials of
// 0.3 s; the first batch is stopped after 0.1 s, then the same batch runs whole) | bench (one candidate of
// bench_trials trivial trials: the cost of a trial's round trip) | late (run without --enable-recovery, so
// the rank that sleeps past the timeout is given up but not killed: its reply comes while later batches
// run and must be dropped).
#include <atomic>
#include <chrono>
#include <thread>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "opt/eval/inline_evaluator.hpp"
#include "opt/eval/mpi_evaluator.hpp"
#include "synthetic_trials.hpp"

namespace {

constexpr std::uint64_t run_seed = 99;
constexpr int candidate_count = 5;
constexpr int trials_per_candidate = 4;
constexpr std::size_t victim_candidate = 2;
constexpr int victim_trial = 1;
constexpr double stop_trial_s = 0.3;
constexpr double stop_after_s = 0.1;
constexpr int bench_trials = 3000;
constexpr double late_hang_s = 2.0;
constexpr double late_wait_s = 10.0;

}  // namespace

int main(int argc, char** argv) {
  using namespace kicklab;
  if (argc != 3) {
    std::cerr << "usage: test_mpi_eval_prog plain|kill|hang DIR\n";
    return 2;
  }
  const std::string mode = argv[1];
  const auto candidates = mode == "bench" ? std::vector<kicklab::opt::Candidate>{{1, {0.5, -0.25}, bench_trials}}
                                          : testing::synthetic_candidates(candidate_count, trials_per_candidate);
  testing::Faults faults;
  faults.dir = argv[2];
  faults.hang_s = 20.0;
  const std::uint64_t victim = opt::trial_seed(run_seed, candidates[victim_candidate].id, victim_trial);
  if (mode == "kill") faults.kill_seed = victim;
  if (mode == "hang" || mode == "late") faults.hang_seed = victim;
  if (mode == "late") faults.hang_s = late_hang_s;
  if (mode == "stop") faults.sleep_s = stop_trial_s;
  const opt::TrialFunction trial = testing::synthetic_trial(faults);

  const bool launched = opt::mpi_launched();
  opt::MpiSession mpi(argc, argv);
  if (mpi.rank() > 0) return opt::run_mpi_worker(trial);

  nlohmann::json summary;
  {
    opt::PoolSettings settings;
    settings.timeout_s = mode == "hang" || mode == "late" ? 1.0 : 20.0;
    opt::MpiEvaluator evaluator(trial, settings);
    if (mode == "stop") {
      std::atomic<bool> stop{false};
      std::thread stopper([&stop] {
        std::this_thread::sleep_for(std::chrono::duration<double>(stop_after_s));
        stop = true;
      });
      const auto stop_start = std::chrono::steady_clock::now();
      summary["stopped"] = !evaluator.evaluate(candidates, run_seed, &stop).has_value();
      summary["stop_seconds"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - stop_start).count();
      stopper.join();
    }
    const auto start = std::chrono::steady_clock::now();
    const auto got = evaluator.evaluate(candidates, run_seed);
    summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    opt::InlineEvaluator reference(testing::synthetic_trial());
    const auto want = reference.evaluate(candidates, run_seed);
    bool equal = got.has_value();
    nlohmann::json trials = nlohmann::json::array();
    for (std::size_t c = 0; got && c < candidates.size(); ++c)
      for (std::size_t t = 0; t < got->records[c].size(); ++t) {
        equal = equal && got->evaluations[c].outcomes[t].value == want->evaluations[c].outcomes[t].value &&
                got->evaluations[c].outcomes[t].success == want->evaluations[c].outcomes[t].success;
        trials.push_back({{"candidate", c}, {"trial", t}, {"attempts", got->records[c][t].attempts},
                          {"worker", got->records[c][t].worker}});
      }
    if (mode == "late") {
      // Batches on the one rank left until the given-up rank's late reply has come (and been dropped).
      const auto wait_start = std::chrono::steady_clock::now();
      std::set<int> later_workers;
      std::uint64_t later_seed = run_seed;
      while (evaluator.dropped_replies() == 0 &&
             std::chrono::duration<double>(std::chrono::steady_clock::now() - wait_start).count() < late_wait_s) {
        const auto later = evaluator.evaluate(candidates, ++later_seed);
        for (const auto& records : later->records)
          for (const auto& r : records) later_workers.insert(r.worker);
      }
      summary["later_workers"] = later_workers;
    }
    summary["launched"] = launched;
    summary["size"] = mpi.size();
    summary["workers"] = evaluator.workers();
    summary["equal_inline"] = equal;
    summary["trials"] = trials;
    summary["dead_ranks"] = evaluator.dead_ranks();
    summary["stuck_ranks"] = evaluator.stuck_ranks();
    summary["dropped_replies"] = evaluator.dropped_replies();
    summary["us_per_trial"] = summary["seconds"].get<double>() / static_cast<double>(got ? got->records[0].size() : 1) * 1e6;
    summary["victim"] = {{"candidate", victim_candidate}, {"trial", victim_trial}};
    summary["warning"] = opt::mpi_recovery_warning();
  }
  std::cout << "SUMMARY " << summary.dump() << std::endl;
  return 0;
}
