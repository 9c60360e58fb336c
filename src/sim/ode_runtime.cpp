#include "sim/ode_runtime.hpp"

#include <mutex>

#include <ode/ode.h>

namespace kicklab::sim {

void ensure_ode_for_this_thread() {
  // ODE itself keeps process-wide state; these two flags only record that it was initialised.
  static std::once_flag init_once;
  thread_local bool thread_ready = false;
  if (thread_ready) return;
  std::call_once(init_once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
  thread_ready = true;
}

}  // namespace kicklab::sim
