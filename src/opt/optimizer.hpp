#pragma once
// One ask/tell interface for every optimizer (CMA-ES, CLOP, the pickOut evolution): the optimizer proposes
// candidates, something else evaluates them (local worker processes, MPI ranks, a test's function) and
// tells the results back. Optimizers never run a trial themselves, so the same optimizer runs on one
// core, two workers or a cluster, and its whole state is data that a checkpoint can save and restore.
//
// Conventions (every optimizer):
//   - fitness is MAXIMIZED (kick distance, walk speed, win rate); minimize f by telling -f;
//   - ask() and tell() alternate strictly: tell() gets one Evaluation for every candidate of the last
//     ask() (in any order) and throws OptError otherwise; ask() twice without a tell() is an error;
//   - candidates are in the search space's units and inside its bounds;
//   - every random choice comes from the optimizer's own generator, seeded at construction and part of
//     save(): restore(save()) then the same tells gives the same asks, bit for bit.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "opt/space.hpp"

namespace kicklab::opt {

// What one trial of a candidate gave.
//   value: the task's measure (m of kick distance, m/s, ...), or for win/loss/draw tasks 1 (win),
//          0 (loss) or 0.5 (draw);
//   success: false when the trial failed by the task's definition (the robot fell, ...). Optimizers that
//          know about failure (pickOut's success rate) use it; the others take `value` as given, so a
//          task gives a failed trial the value it should count with.
struct TrialOutcome {
  double value = 0.0;
  bool success = true;
};

struct Candidate {
  std::uint64_t id = 0;   // unique within the run, increasing with ask()
  std::vector<double> x;  // search-space units
  int trials = 1;         // how many trials to run (Jouandeau & Hugel's k; 1 for a deterministic task)
};

struct Evaluation {
  Candidate candidate;
  std::vector<TrialOutcome> outcomes;  // candidate.trials of them, in trial order
};

// What the optimizer made of one evaluation, for the history: its fitness and optimizer-specific facts
// ({"nu": {"s":.., "m":.., "sigma":..}, "label": "BEST"} for the evolution, {"generation": g} for CMA-ES).
struct Verdict {
  std::uint64_t id = 0;
  double fitness = 0.0;
  nlohmann::json info = nlohmann::json::object();
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string_view name() const = 0;

  // The next batch (evaluated in parallel by the caller); empty once done().
  virtual std::vector<Candidate> ask() = 0;
  // The results of the last ask(); one Verdict per evaluation, in the order given.
  virtual std::vector<Verdict> tell(const std::vector<Evaluation>& results) = 0;
  // Converged or out of its own budget (the caller may stop earlier: the evolution is anytime).
  virtual bool done() const = 0;

  // The best parameters so far and their fitness estimate (before any tell: the initial point and -inf).
  virtual std::vector<double> best() const = 0;
  virtual double best_fitness() const = 0;

  // The whole state (settings, distribution, history, generator) as JSON, valid between a tell() and the
  // next ask(); restore() of it gives an optimizer that continues exactly. restore() throws OptError for a
  // state of another optimizer or a different search space.
  virtual nlohmann::json save() const = 0;
  virtual void restore(const nlohmann::json& state) = 0;
};

// Mean of the outcomes' values (CMA-ES's fitness of a candidate with several trials).
double mean_value(const std::vector<TrialOutcome>& outcomes);

}  // namespace kicklab::opt
