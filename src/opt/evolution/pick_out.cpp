#include "opt/evolution/pick_out.hpp"

#include <cmath>
#include <string>

namespace kicklab::opt {

Nu nu_from(const std::vector<TrialOutcome>& outcomes) {
  if (outcomes.empty()) throw OptError("pickOut: an evaluation without trial outcomes");
  double sum = 0.0;
  int successes = 0;
  for (const TrialOutcome& o : outcomes) {
    if (!o.success) continue;
    sum += o.value;
    ++successes;
  }
  Nu nu;
  nu.s = static_cast<double>(successes) / static_cast<double>(outcomes.size());
  if (successes == 0) return nu;
  nu.m = sum / successes;
  if (successes == 1) return nu;
  double squares = 0.0;  // two passes: the deviations from the mean, not sum(x^2) - n m^2, which cancels
  for (const TrialOutcome& o : outcomes) {
    if (o.success) squares += (o.value - nu.m) * (o.value - nu.m);
  }
  nu.sigma = std::sqrt(squares / (successes - 1));
  return nu;
}

std::string_view label_name(Label label) {
  switch (label) {
    case Label::Best:
      return "BEST";
    case Label::Equal:
      return "EQUAL";
    case Label::Worst:
      return "WORST";
  }
  return "WORST";
}

Label label_from_name(std::string_view name) {
  if (name == "BEST") return Label::Best;
  if (name == "EQUAL") return Label::Equal;
  if (name == "WORST") return Label::Worst;
  throw OptError("pickOut: unknown label '" + std::string(name) + "' (BEST, EQUAL, WORST)");
}

Label pick_out(const Nu& nu, const Nu& nu_best, const PickOutSettings& settings) {
  const double s = nu.s, m = nu.m, sigma = nu.sigma;
  const double m_best = nu_best.m, sigma_best = nu_best.sigma;
  if (s < settings.success_rate) return Label::Worst;                   // 1: too many failed trials
  if (m - m_best + settings.alpha * sigma_best < 0) return Label::Worst;  // 2: far below the best
  if (m - m_best + settings.beta * sigma_best < 0) return Label::Equal;   // 3: below, within the noise
  if (sigma - settings.gamma * sigma_best < 0) return Label::Best;        // 4: near the best and steadier
  if (m - m_best < 0) return Label::Equal;                                // 5: slightly below, as spread
  return Label::Best;                                                     // 6: at least as far
}

}  // namespace kicklab::opt
