#pragma once
// ODE's process-wide and per-thread set-up. dInitODE2 must run once per process before anything else, and
// every thread that steps a world or collides geoms needs its own ODE data (collision caches); several
// Worlds may run in parallel threads, so each World calls this on construction and before each step.

namespace kicklab::sim {

// Idempotent and cheap after the first call in a thread (one thread_local test).
void ensure_ode_for_this_thread();

}  // namespace kicklab::sim
