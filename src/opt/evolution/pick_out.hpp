#pragma once
// Jouandeau & Hugel's acceptance test (Alg. 2, "pickOut"): compares the summary nu = (s, m, sigma) of a
// candidate's k trials with the best known nu' and says whether the candidate is BEST (it replaces nu'),
// EQUAL or WORST. The branches and their strict "< 0" tests are the paper's, line by line.
#include <string_view>
#include <vector>

#include "opt/optimizer.hpp"

namespace kicklab::opt {

// The summary of one candidate's trials (the paper's nu).
//   s:     success rate, successes / trials, in [0, 1]: the paper compares s with SUCCESS_RATE = 0.75 and
//          says kicks with a 0.25 fall rate can still be picked, so s is a rate, not a count;
//   m:     mean value over the SUCCESSFUL trials only (the paper: "average and standard deviations are
//          computed between successful trials");
//   sigma: the sample standard deviation (Bessel's n - 1) over the successful trials. Two nus compared
//          often have different numbers of successes (3 of 4 against 4 of 4); the population deviation is
//          biased low by sqrt((n-1)/n), a different factor for each, which would favour the nu with fewer
//          successes in the stability test sigma < gamma sigma'. The unbiased variance keeps them comparable.
// With no successful trial m = 0 (the paper: the success rate "prevents m from taking the value of 0")
// and sigma = 0; with one, sigma = 0 (no spread seen). Such a nu has s = 0 < success_rate, so it is WORST.
struct Nu {
  double s = 0.0;
  double m = 0.0;
  double sigma = 0.0;
};

// nu of a candidate's trial outcomes; throws OptError for an empty list.
Nu nu_from(const std::vector<TrialOutcome>& outcomes);

enum class Label { Best, Equal, Worst };

// "BEST", "EQUAL", "WORST" (the names in the history and the plots).
std::string_view label_name(Label label);
// The inverse of label_name; throws OptError for another string.
Label label_from_name(std::string_view name);

// The paper's constants (Section III): alpha the nearness factor, beta the similarity factor, gamma the
// stability factor, success_rate the minimum rate of successful trials.
struct PickOutSettings {
  double alpha = 3.0;
  double beta = 1.0;
  double gamma = 0.7;
  double success_rate = 0.75;
};

// Alg. 2: nu against the best known nu_best (the paper's nu').
Label pick_out(const Nu& nu, const Nu& nu_best, const PickOutSettings& settings = {});

}  // namespace kicklab::opt
