#include "opt/optimizer.hpp"

namespace kicklab::opt {

double mean_value(const std::vector<TrialOutcome>& outcomes) {
  if (outcomes.empty()) throw OptError("an evaluation without trial outcomes");
  double sum = 0.0;
  for (const TrialOutcome& o : outcomes) sum += o.value;
  return sum / static_cast<double>(outcomes.size());
}

}  // namespace kicklab::opt
