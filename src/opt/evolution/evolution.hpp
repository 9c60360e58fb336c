#pragma once
// Jouandeau & Hugel's anytime evolution (Alg. 1) as an ask/tell optimizer:
//
//   nu' <- expertKnowledge; H <- {}
//   while not interrupted: p <- Generate(H, L); nu <- multipleTrials(p, k); (nu', H) <- Test(nu, nu', p, H)
//   return paramsFrom(nu')
//
// - expertKnowledge: the first candidate is the search space's initial point (the task file's `initial`
//   values), run with k trials like every other; its nu sets nu' unconditionally (label BEST, "expert": true
//   in the verdict). Alg. 1 starts H empty, so the generator is not told the expert's trials.
// - Generate: a generator Optimizer owned by the evolution, by default CLOP (outcome = "real" unless
//   generator_settings set it) as in the paper. Its asks are served one per step; when every candidate of
//   one of its asks has been evaluated it is told them all (that is H). CLOP's own first candidate is the
//   initial point too, so the second step measures the expert again, this time into H (one step of the
//   ~1000; its label shows how the k-trial noise moves nu).
// - multipleTrials: every ask() returns ONE candidate with trials = k; the evaluator runs the k trials (in
//   parallel) and tell() gets their outcomes.
// - What the generator is told: each trial outcome as one real-valued sample at p, with its value as the
//   task gives it (a failed trial counts with the value the task gives failures, e.g. 0 for a fall). The
//   paper generates "with a black box optimizer that takes into account results history (thus trying to
//   maximize future Test results)", CLOP, whose samples "are iteratively selected according to their
//   average win rate": CLOP learns from trial outcomes (k samples per step), and its regression needs
//   the per-trial noise, which nu's summary would hide. pickOut's label is not fed back: it compares with
//   a moving nu', so it is not a stationary function of p for a model to fit.
// - Test: label = pickOut(nu, nu') (pick_out.hpp); BEST makes nu' <- nu and best <- p.
// - Verdict: fitness = nu.m (mean over successful trials, 0 with none); info = {"nu": {s, m, sigma},
//   "best_nu": nu' after this step, "against_nu": the nu' pickOut compared with, "label": "BEST"|"EQUAL"|
//   "WORST", "expert": true on the first step}.
// - Anytime: done() once max_evaluations candidates (the expert's included) are evaluated, or if the
//   generator has nothing more to propose; the caller may stop at any step and best() is nu''s parameters.
//
// Settings ([optimizer_settings.evolution] of a task file; every key optional, unknown key = OptError):
//   alpha = 3.0, beta = 1.0, gamma = 0.7, success_rate = 0.75   (the paper's; success_rate in (0, 1])
//   max_evaluations = 1000     (the paper's ~1000 iterations in 48 h; 0: no limit, until interrupted)
//   generator = "clop"         (the only generator by name; the constructor takes any Optimizer)
//   [optimizer_settings.evolution.generator_settings]   the generator's own settings table (CLOP's keys,
//                              checked with these; CLOP's batch > 1 is served one candidate per step)
//
// save() (between tell() and ask()) holds nu', the best point, the counters and the generator's state; in
// the middle of a generator batch, the generator's state from before that ask plus what the batch gave so
// far, and restore() asks the generator again (deterministic by the Optimizer contract, checked).
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "opt/evolution/pick_out.hpp"
#include "opt/optimizer.hpp"
#include "opt/space.hpp"

namespace kicklab::opt {

struct EvolutionSettings {
  PickOutSettings pick_out;
  long max_evaluations = 1000;
  std::string generator = "clop";
  toml::table generator_settings;

  // Throws OptError naming `origin` and the key for an unknown key, a wrong type or a value out of range.
  static EvolutionSettings from_toml(const toml::table& settings, const std::string& origin);
};

// The generator by name ("clop"), built with k trials per candidate and the run's seed.
std::unique_ptr<Optimizer> make_evolution_generator(const std::string& name, const SearchSpace& space,
                                                    const toml::table& settings, int trials,
                                                    std::uint64_t seed, const std::string& origin);

class Evolution : public Optimizer {
 public:
  // The paper's loop, generating with settings.generator (CLOP) seeded `seed`.
  Evolution(const SearchSpace& space, const EvolutionSettings& settings, int trials, std::uint64_t seed,
            const std::string& origin = "evolution");
  // The same loop with any generator (it must ask for `trials` trials per candidate).
  Evolution(const SearchSpace& space, const EvolutionSettings& settings, int trials,
            std::unique_ptr<Optimizer> generator);

  std::string_view name() const override { return "evolution"; }
  std::vector<Candidate> ask() override;
  std::vector<Verdict> tell(const std::vector<Evaluation>& results) override;
  bool done() const override;
  std::vector<double> best() const override;
  double best_fitness() const override;
  nlohmann::json save() const override;
  void restore(const nlohmann::json& state) override;

  // nu' (the best known nu; the expert's after the first step), empty before the first tell().
  const std::optional<Nu>& best_nu() const { return best_nu_; }
  long evaluations() const { return evaluations_; }
  const EvolutionSettings& settings() const { return settings_; }
  const Optimizer& generator() const { return *generator_; }

 private:
  // The candidate of the last ask() awaiting its tell().
  struct Outstanding {
    Candidate candidate;
    bool expert = false;
  };

  Candidate next_from_generator();

  SearchSpace space_;
  EvolutionSettings settings_;
  int trials_ = 1;
  std::unique_ptr<Optimizer> generator_;

  std::uint64_t next_id_ = 0;
  long evaluations_ = 0;
  std::optional<Nu> best_nu_;
  std::vector<double> best_x_;
  bool generator_exhausted_ = false;
  std::optional<Outstanding> outstanding_;

  // The generator's current ask(): its candidates, how many were served, the evaluations told back so far,
  // and the generator's state just before that ask (a checkpoint mid-batch restores it and asks again,
  // which gives the same batch by the Optimizer contract).
  std::vector<Candidate> batch_;
  std::size_t served_ = 0;
  std::vector<Evaluation> batch_results_;
  nlohmann::json generator_before_batch_;
};

}  // namespace kicklab::opt
