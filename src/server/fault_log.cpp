#include "server/fault_log.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace kicklab::server {

bool FaultLog::take(Bucket& b, double burst, double rate, Clock::time_point now) {
  if (!b.started) {
    b.started = true;
    b.tokens = burst;
    b.last = now;
  }
  const double dt = std::chrono::duration<double>(now - b.last).count();
  b.tokens = std::min(burst, b.tokens + std::max(0.0, dt) * rate);
  b.last = now;
  if (b.tokens < 1.0) return false;
  b.tokens -= 1.0;
  return true;
}

bool FaultLog::emit(bool warn, const std::string& client, std::string_view what, Clock::time_point now) {
  Bucket& c = clients_[client];
  if (!take(c, limits_.client_burst, limits_.client_per_second, now) ||
      !take(total_, limits_.total_burst, limits_.total_per_second, now)) {
    ++c.held_back;
    ++suppressed_;
    return false;
  }
  ++written_;
  if (c.held_back > 0) {
    const auto held = c.held_back;
    c.held_back = 0;
    if (warn) {
      spdlog::warn("{}: {} ({} earlier lines about this client held back)", client, what, held);
    } else {
      spdlog::info("{}: {} ({} earlier lines about this client held back)", client, what, held);
    }
    return true;
  }
  if (warn) {
    spdlog::warn("{}: {}", client, what);
  } else {
    spdlog::info("{}: {}", client, what);
  }
  return true;
}

bool FaultLog::report(const std::string& client, std::string_view what, Clock::time_point now) {
  return emit(true, client, what, now);
}

bool FaultLog::info(const std::string& client, std::string_view what, Clock::time_point now) {
  return emit(false, client, what, now);
}

}  // namespace kicklab::server
