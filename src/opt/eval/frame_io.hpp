#pragma once
// Length-prefixed frames over a stream socket (the local pool's worker sockets): a 4-byte length, then the
// message. Sending never raises SIGPIPE (MSG_NOSIGNAL): a dead peer is an error return, not a dead caller.
#include <optional>
#include <string>
#include <vector>

namespace kicklab::opt::frame {

// false when the peer is gone.
bool send_frame(int fd, const std::string& message);
// Blocking read of one frame; std::nullopt on EOF or a read error (the peer is gone).
std::optional<std::string> read_frame(int fd);
// Moves every whole frame at the front of `inbox` into `frames`.
void split_frames(std::string& inbox, std::vector<std::string>& frames);

}  // namespace kicklab::opt::frame
