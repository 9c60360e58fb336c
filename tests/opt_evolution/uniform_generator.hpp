#pragma once
// A stand-in generator for the evolution's generic tests: uniform samples in the box, `batch` per ask, with
// its own seeded generator saved in its state. It shows that the evolution works with any Optimizer as
// Generate (and how it serves a generator batch of several candidates one step at a time).
#include <random>
#include <sstream>
#include <string>

#include "opt/optimizer.hpp"

namespace kicklab::opt::testing {

class UniformGenerator : public Optimizer {
 public:
  UniformGenerator(const SearchSpace& space, int trials, int batch, std::uint64_t seed)
      : space_(space), trials_(trials), batch_(batch), rng_(seed) {}

  std::string_view name() const override { return "uniform"; }
  std::vector<Candidate> ask() override {
    if (asked_) throw OptError("uniform: ask twice");
    asked_ = true;
    std::vector<Candidate> out;
    for (int i = 0; i < batch_; ++i) {
      Candidate c{next_id_++, {}, trials_};
      for (const Parameter& p : space_.parameters()) c.x.push_back(std::uniform_real_distribution<double>(p.min, p.max)(rng_));
      out.push_back(c);
    }
    last_ = out;
    return out;
  }
  std::vector<Verdict> tell(const std::vector<Evaluation>& results) override {
    if (!asked_) throw OptError("uniform: tell without ask");
    if (results.size() != last_.size()) throw OptError("uniform: tell of another batch size");
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (results[i].candidate.id != last_[i].id || results[i].candidate.x != last_[i].x) {
        throw OptError("uniform: tell of another candidate");
      }
      if (results[i].outcomes.size() != static_cast<std::size_t>(trials_)) throw OptError("uniform: trials");
    }
    asked_ = false;
    trials_told_ += static_cast<long>(results.size()) * trials_;
    std::vector<Verdict> out;
    for (const Evaluation& e : results) out.push_back({e.candidate.id, mean_value(e.outcomes), {}});
    return out;
  }
  bool done() const override { return false; }
  std::vector<double> best() const override { return space_.initial(); }
  double best_fitness() const override { return 0.0; }
  nlohmann::json save() const override {
    std::ostringstream rng;
    rng << rng_;
    return {{"rng", rng.str()}, {"next_id", next_id_}, {"trials_told", trials_told_}};
  }
  void restore(const nlohmann::json& state) override {
    std::istringstream rng(state.at("rng").get<std::string>());
    rng >> rng_;
    next_id_ = state.at("next_id").get<std::uint64_t>();
    trials_told_ = state.at("trials_told").get<long>();
    asked_ = false;
  }
  long trials_told() const { return trials_told_; }

 private:
  SearchSpace space_;
  int trials_;
  int batch_;
  std::mt19937_64 rng_;
  std::uint64_t next_id_ = 0;
  bool asked_ = false;
  long trials_told_ = 0;
  std::vector<Candidate> last_;
};

}  // namespace kicklab::opt::testing
