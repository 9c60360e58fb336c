#pragma once
// Usage (build the task first, so every worker inherits it with its own in-process simulator):
//   PoolSettings settings;  // (fields assigned one by one: a partial designated initializer warns)
//   settings.timeout_s = 120;
//   LocalPoolEvaluator eval(trial, jobs, settings);
//   auto batch = eval.evaluate(candidates, run_seed, &stop);  // std::nullopt when stopped
//
// J worker PROCESSES forked from the caller in the constructor (and again to replace one). Each trial is
// one job (a candidate's k trials spread over the workers), sent over a socketpair in the compact binary
// of trial_wire.hpp. A worker that dies (EOF on its socket; a crash or an ODE abort in a trial) or runs one
// trial longer than timeout_s is SIGKILLed, reaped and replaced by a fresh fork, and its trial goes back to
// the front of the queue; since the old process is dead and its socket closed before the trial is given
// out again, no late result can arrive, and a result is recorded once per (candidate, trial). A trial that
// throws comes back as the worker's error message and is retried; after max_attempts failed attempts of
// one trial (of any kind) evaluate() throws OptError naming the candidate, trial and last error.
// `stop`: the workers running a trial are killed (replaced at the next evaluate()) and std::nullopt
// returned within poll_s. The destructor closes the sockets (idle workers exit), SIGKILLs any worker still
// running after the grace period and reaps them all (no zombies). No SIGCHLD handler is installed (the
// caller's own children are left alone) and SIGPIPE never fires (send with MSG_NOSIGNAL).
// Workers ignore SIGINT (Ctrl-C reaches the whole process group; the caller decides and stops them).
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "opt/eval/pool_settings.hpp"
#include "opt/evaluator.hpp"

namespace kicklab::opt {

class LocalPoolEvaluator : public Evaluator {
 public:
  LocalPoolEvaluator(TrialFunction trial, int jobs, PoolSettings settings = {});
  ~LocalPoolEvaluator() override;
  LocalPoolEvaluator(const LocalPoolEvaluator&) = delete;
  LocalPoolEvaluator& operator=(const LocalPoolEvaluator&) = delete;

  std::optional<BatchResult> evaluate(const std::vector<Candidate>& candidates, std::uint64_t run_seed,
                                      const std::atomic<bool>* stop = nullptr) override;
  int workers() const override { return static_cast<int>(slots_.size()); }

  // The live workers' process ids (tests check that they are gone after destruction).
  std::vector<pid_t> worker_pids() const;
  // Workers forked to replace one that died, timed out or was stopped (for the run's log).
  int replacements() const { return replacements_; }

 private:
  struct Slot {
    pid_t pid = -1;
    int fd = -1;
    std::string inbox;        // bytes received, not yet a whole frame
    bool busy = false;
    std::size_t trial = 0;    // the batch's trial index while busy
    std::uint64_t ticket = 0;
    std::chrono::steady_clock::time_point started;
  };
  void spawn(std::size_t slot);
  void kill_worker(std::size_t slot);
  [[noreturn]] void worker_main(int fd);

  TrialFunction trial_;
  PoolSettings settings_;
  std::vector<Slot> slots_;
  std::uint64_t next_ticket_ = 0;
  int replacements_ = 0;
};

}  // namespace kicklab::opt
