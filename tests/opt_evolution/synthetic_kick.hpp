#pragma once
// A synthetic noisy "kick" for the evolution's loop tests (no simulator): two parameters shaped like the
// paper's C2 (x and z toe offsets at strike, Table II's ranges), a ball distance that is a smooth bowl with
// Gaussian noise, and a fall probability that grows away from a stable region. A fallen trial is a
// failure whose ball went nowhere (value 0). The farthest kick lies where the robot falls about one trial
// in four, so the loop must trade distance against stability as pickOut does.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "opt/evaluator.hpp"
#include "opt/evolution/evolution.hpp"
#include "opt/space.hpp"

namespace kicklab::opt::testing {

inline SearchSpace kick_space() {
  return SearchSpace({{"x_toe", 0.010, 0.300, 0.120}, {"z_toe", 0.001, 0.100, 0.050}});
}

struct SyntheticKick {
  SearchSpace space = kick_space();
  std::vector<double> far_unit{0.45, -0.55};  // the bowl's top in unit coordinates
  double top_distance = 10.0;                 // m at the top
  double curvature = 4.0;                     // m lost per unit^2 away from the top
  double noise = 0.4;                         // m, per trial
  double stable_radius = 0.8;                 // unit radius (around the cube's centre) of the stable region
  double fall_width = 0.08;                   // how sharply the fall probability rises at that radius

  double distance(const std::vector<double>& x) const {
    const std::vector<double> u = space.to_unit(x);
    double r2 = 0.0;
    for (std::size_t i = 0; i < u.size(); ++i) r2 += (u[i] - far_unit[i]) * (u[i] - far_unit[i]);
    return top_distance - curvature * r2;
  }
  double fall_probability(const std::vector<double>& x) const {
    const std::vector<double> u = space.to_unit(x);
    double r2 = 0.0;
    for (double c : u) r2 += c * c;
    return 1.0 / (1.0 + std::exp(-(std::sqrt(r2) - stable_radius) / fall_width));
  }
  TrialOutcome trial(const std::vector<double>& x, std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, noise);
    if (unit(rng) < fall_probability(x)) return {0.0, false};
    return {distance(x) + gauss(rng), true};
  }
};

// What one run of the loop did, step by step.
struct LoopRecord {
  std::vector<std::vector<double>> xs;
  std::vector<Verdict> verdicts;
  int count(const char* label) const {
    int n = 0;
    for (const Verdict& v : verdicts) n += v.info.at("label") == label;
    return n;
  }
};

// `steps` ask/evaluate/tell rounds, trial seeds from trial_seed(run_seed, id, t) as the evaluators use.
inline void run_loop(Optimizer& opt, const SyntheticKick& kick, int steps, std::uint64_t run_seed,
                     LoopRecord& record) {
  for (int step = 0; step < steps; ++step) {
    const std::vector<Candidate> asked = opt.ask();
    if (asked.empty()) return;
    std::vector<Evaluation> results;
    for (const Candidate& c : asked) {
      Evaluation e{c, {}};
      for (int t = 0; t < c.trials; ++t) e.outcomes.push_back(kick.trial(c.x, trial_seed(run_seed, c.id, t)));
      results.push_back(e);
      record.xs.push_back(c.x);
    }
    for (const Verdict& v : opt.tell(results)) record.verdicts.push_back(v);
  }
}

}  // namespace kicklab::opt::testing
