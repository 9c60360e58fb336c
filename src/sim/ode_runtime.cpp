#include "sim/ode_runtime.hpp"

#include <ode/ode.h>

#include <mutex>

namespace kicklab::sim {
namespace {

// Owns this thread's ODE data: allocated on first use, released when the thread ends.
struct ThreadOdeData {
  ThreadOdeData() { dAllocateODEDataForThread(dAllocateMaskAll); }
  ~ThreadOdeData() { dCleanupODEAllDataForThread(); }
};

}  // namespace

void ensure_ode_for_this_thread() {
  // ODE itself keeps process-wide state; the once_flag only records that it was initialised.
  static std::once_flag init_once;
  std::call_once(init_once, [] { dInitODE2(0); });
  thread_local ThreadOdeData data;
  (void)data;
}

}  // namespace kicklab::sim
