// install_stop_signals() of run.hpp: SIGINT and SIGTERM end the run cleanly at the next poll of the flag;
// a second SIGINT (an impatient user) ends the process at once, with the last checkpoint on disk.
#include <signal.h>
#include <unistd.h>

#include <atomic>

#include "opt/run/run.hpp"

namespace kicklab::opt {

namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

// The exit status of a process ended by SIGINT, as a shell reports it.
constexpr int kInterruptedStatus = 128 + SIGINT;

void on_stop_signal(int signal) {
  if (signal == SIGINT && stop_requested.load()) ::_exit(kInterruptedStatus);
  stop_requested.store(true);
}

}  // namespace

const std::atomic<bool>& install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking read or wait returns EINTR, so the evaluator sees the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return stop_requested;
}

}  // namespace kicklab::opt
