#pragma once
// An agent hosted inside the server's process. It sees exactly what a TCP agent sees: the perception string
// of each cycle, and it answers with an action string, which the server applies at the start of the next
// cycle, as it would a TCP agent's reply. No socket, no shared memory: the same agent code can run on a real
// rcssserver3d.
#include <string>
#include <string_view>

namespace kicklab::server {

class InProcessAgent {
 public:
  virtual ~InProcessAgent() = default;
  // The message sent right after connecting (normally the scene).
  virtual std::string connect() = 0;
  // The reply to one perception (effectors, and (syn) in sync mode).
  virtual std::string act(std::string_view perception) = 0;
};

}  // namespace kicklab::server
