#pragma once
// Stable storage for ODE contact-joint feedback. ODE writes each contact joint's forces into a
// dJointFeedback we own, through a pointer held until the step ends, so the storage must never move.
// Chunks are kept across steps: after warm-up a step allocates nothing.
#include <ode/ode.h>

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace kicklab::sim {

class FeedbackPool {
 public:
  dJointFeedback* acquire() {
    const std::size_t chunk = used_ / kChunk;
    if (chunk == chunks_.size()) chunks_.push_back(std::make_unique<std::array<dJointFeedback, kChunk>>());
    dJointFeedback* fb = &(*chunks_[chunk])[used_ % kChunk];
    ++used_;
    return fb;
  }
  void clear() { used_ = 0; }

 private:
  static constexpr std::size_t kChunk = 256;
  std::vector<std::unique_ptr<std::array<dJointFeedback, kChunk>>> chunks_;
  std::size_t used_ = 0;
};

}  // namespace kicklab::sim
