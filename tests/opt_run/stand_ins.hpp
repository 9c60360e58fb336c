#pragma once
// Small stand-ins for the run loop's tests: a random-search optimizer with the whole ask/tell contract
// (batches, strict alternation, state with its generator as JSON) and an in-process evaluator with hooks,
// so the loop is tested without any real optimizer or worker.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "opt/evaluator.hpp"
#include "opt/optimizer.hpp"

namespace kicklab::opt::testing {

// Gaussian steps around the best point, `batch` candidates per ask; done after `limit` evaluations.
class RandomSearch : public Optimizer {
 public:
  RandomSearch(SearchSpace space, int batch, int trials, std::uint64_t seed, long limit = 0)
      : space_(std::move(space)), batch_(batch), trials_(trials), limit_(limit), rng_(seed) {
    best_ = space_.initial();
  }
  std::string_view name() const override { return "random-search"; }
  std::vector<Candidate> ask() override {
    if (asked_) throw OptError("ask twice");
    asked_ = true;
    std::vector<Candidate> c;
    std::normal_distribution<double> step(0.0, 0.2);
    for (int i = 0; i < batch_; ++i) {
      std::vector<double> u = space_.to_unit(best_);
      for (double& v : u) v = std::clamp(v + step(rng_), -1.0, 1.0);
      c.push_back({next_id_++, space_.from_unit(u), trials_});
    }
    return c;
  }
  std::vector<Verdict> tell(const std::vector<Evaluation>& results) override {
    if (!asked_) throw OptError("tell without ask");
    asked_ = false;
    std::vector<Verdict> v;
    for (const Evaluation& e : results) {
      const double f = mean_value(e.outcomes);
      if (f > best_f_) {
        best_f_ = f;
        best_ = e.candidate.x;
      }
      v.push_back({e.candidate.id, f, {{"told", told_}}});
      ++told_;
    }
    return v;
  }
  bool done() const override { return limit_ > 0 && told_ >= limit_; }
  std::vector<double> best() const override { return best_; }
  double best_fitness() const override { return best_f_; }
  nlohmann::json save() const override {
    std::ostringstream rng;
    rng << rng_;
    return {{"name", "random-search"}, {"rng", rng.str()}, {"best", best_}, {"best_f", best_f_},
            {"next_id", next_id_},     {"told", told_}};
  }
  void restore(const nlohmann::json& s) override {
    if (s.at("name") != "random-search") throw OptError("state of another optimizer");
    std::istringstream rng(s.at("rng").get<std::string>());
    rng >> rng_;
    best_ = s.at("best").get<std::vector<double>>();
    best_f_ = s.at("best_f").is_null() ? -std::numeric_limits<double>::infinity() : s.at("best_f").get<double>();
    next_id_ = s.at("next_id").get<std::uint64_t>();
    told_ = s.at("told").get<long>();
    asked_ = false;
  }

 private:
  SearchSpace space_;
  int batch_, trials_;
  long limit_;
  std::mt19937_64 rng_;
  std::vector<double> best_;
  double best_f_ = -std::numeric_limits<double>::infinity();
  std::uint64_t next_id_ = 0;
  long told_ = 0;
  bool asked_ = false;
};

// Runs trials in order in this process. before_batch(b) runs before batch b (0-based); after_trial(n)
// after the n-th trial of the evaluator's life (a test sets the stop flag there).
class HookedEvaluator : public Evaluator {
 public:
  explicit HookedEvaluator(TrialFunction trial) : trial_(std::move(trial)) {}
  std::function<void(int batch)> before_batch;
  std::function<void(long trial)> after_trial;

  std::optional<BatchResult> evaluate(const std::vector<Candidate>& candidates, std::uint64_t run_seed,
                                      const std::atomic<bool>* stop) override {
    if (before_batch) before_batch(batches_);
    ++batches_;
    BatchResult r;
    for (const Candidate& c : candidates) {
      Evaluation e{c, {}};
      std::vector<TrialRecord> records;
      for (int t = 0; t < c.trials; ++t) {
        if (stop != nullptr && stop->load()) return std::nullopt;
        e.outcomes.push_back(trial_(c.x, trial_seed(run_seed, c.id, t)));
        records.push_back({0, 0.001, 1});
        if (after_trial) after_trial(trials_);
        ++trials_;
      }
      r.evaluations.push_back(std::move(e));
      r.records.push_back(std::move(records));
    }
    return r;
  }
  int workers() const override { return 1; }

 private:
  TrialFunction trial_;
  int batches_ = 0;
  long trials_ = 0;
};

// A noisy sphere (maximized): -|x - 0.3|^2 plus a seed-dependent term, so seeds matter.
inline TrialOutcome noisy_sphere(const std::vector<double>& x, std::uint64_t seed) {
  double f = 0.0;
  for (double v : x) f -= (v - 0.3) * (v - 0.3);
  const double noise = static_cast<double>(seed % 1000) / 1000.0 - 0.5;
  return {f + 0.01 * noise, true};
}

}  // namespace kicklab::opt::testing
