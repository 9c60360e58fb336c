#pragma once
// One log line per client fault, rate-limited: a client that floods the server with garbage cannot fill the
// disk. Each client has a small burst budget that refills slowly; the whole log has a larger one. Lines that
// are held back are counted, and the count is reported with the next line that gets through.
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

namespace kicklab::server {

struct FaultLogLimits {
  double client_burst = 5.0;       // lines a client may cause at once
  double client_per_second = 0.5;  // refill rate per client
  double total_burst = 50.0;
  double total_per_second = 10.0;
};

class FaultLog {
 public:
  using Clock = std::chrono::steady_clock;
  explicit FaultLog(FaultLogLimits limits = {}) : limits_(limits) {}

  // Logs "<client>: <what>" as a warning unless the client's or the total budget is spent. Returns true when
  // the line was written.
  bool report(const std::string& client, std::string_view what, Clock::time_point now = Clock::now());
  // Informational lines (connect, disconnect): same budget, info level.
  bool info(const std::string& client, std::string_view what, Clock::time_point now = Clock::now());
  void forget(const std::string& client) { clients_.erase(client); }

  std::uint64_t written() const { return written_; }
  std::uint64_t suppressed() const { return suppressed_; }

 private:
  struct Bucket {
    double tokens = 0.0;
    Clock::time_point last{};
    std::uint64_t held_back = 0;
    bool started = false;
  };
  bool take(Bucket& b, double burst, double rate, Clock::time_point now);
  bool emit(bool warn, const std::string& client, std::string_view what, Clock::time_point now);

  FaultLogLimits limits_;
  Bucket total_;
  std::unordered_map<std::string, Bucket> clients_;
  std::uint64_t written_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace kicklab::server
