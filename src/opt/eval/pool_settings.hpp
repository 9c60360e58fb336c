#pragma once
// The fault handling of the parallel evaluators (local pool and MPI): how long a trial may run, how often
// a failing trial is tried again, and how often the waiting loop looks at `stop` and the clocks.
namespace kicklab::opt {

struct PoolSettings {
  double timeout_s = 600.0;  // longest wall time of one trial before its worker is killed; <= 0: none
  int max_attempts = 3;      // attempts of one trial (throws, deaths, timeouts) before the batch fails
  double poll_s = 0.02;      // how often `stop` and the timeouts are checked while waiting for results
  double exit_grace_s = 1.0; // how long the destructor lets workers exit on EOF before SIGKILL
  double idle_nap_s = 2e-4;  // MPI only: sleep between probes when no message came (no core spun idle)
};

}  // namespace kicklab::opt
