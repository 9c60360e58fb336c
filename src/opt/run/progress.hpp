#pragma once
// The run's progress line on a terminal: evaluations, evaluations/s, ETA, best so far, rewritten in place
// (carriage return) after every batch. Quiet when stderr is not a terminal (CI, tests, pipes).
#include <string>

namespace kicklab::opt {

struct ProgressState {
  long evaluations = 0;        // done in the whole run (resumed runs included)
  long session_evaluations = 0;  // done since this process started (the rate's numerator)
  double session_s = 0.0;      // wall seconds since this process started
  double elapsed_s = 0.0;      // the run's wall seconds (resumed runs included)
  long max_evaluations = 0;    // 0: none
  double budget_s = 0.0;       // 0: none
  double best_fitness = 0.0;
  bool has_best = false;
  std::string label;           // prefix ("C1"), "" none
};

// "eval 120/400  3.2/s  ETA 1m27s  best 2.3415" (no newline); "C1  eval ..." with a label.
std::string progress_line(const ProgressState& s);

class ProgressLine {
 public:
  explicit ProgressLine(bool wanted);  // shown only when wanted and stderr is a terminal
  void update(const ProgressState& s);
  void finish();  // ends the line (newline) when one was shown
 private:
  bool shown_ = false;
  bool active_ = false;
};

}  // namespace kicklab::opt
