#pragma once
// Internal to the decoders of client input (action.cpp, trainer.cpp).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/action.hpp"
#include "sexp/recovering_reader.hpp"

namespace kicklab::protocol::detail {

// Collects a message's faults, at most kMaxFaults of them: a hostile 1 MiB of "(x)" must not turn into a
// quarter of a million fault strings.
class FaultSink {
 public:
  static constexpr std::size_t kMaxFaults = 2 * sexp::kMaxFaultsPerMessage;
  explicit FaultSink(std::vector<ActionFault>& faults) : faults_(faults), first_(faults.size()) {}
  void add(std::size_t offset, std::string_view what) {
    const std::size_t n = faults_.size() - first_;
    if (n < kMaxFaults) {
      faults_.push_back(ActionFault{offset, std::string(what)});
    } else if (n == kMaxFaults) {
      faults_.push_back(ActionFault{offset, "too many faults: further faults not reported"});
    }
  }

 private:
  std::vector<ActionFault>& faults_;
  std::size_t first_;
};

}  // namespace kicklab::protocol::detail
