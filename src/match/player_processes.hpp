#pragma once
// The player processes of a match that is played over TCP: each player is one `/bin/sh -c COMMAND` in its
// own process group (so a start script and everything it starts can be stopped together), with its stdout
// sent to our stderr (the match's own stdout stays clean for --json). Processes are stopped by the pids
// recorded here, never by name: first a grace period for them to exit on their own (players exit when the
// server closes their socket), then SIGTERM to the group, then SIGKILL.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::match {

// {host}, {port}, {unum} and {team} of a team's command line replaced (every occurrence).
std::string substitute_player_command(std::string_view command, std::string_view host, int port, int unum,
                                      std::string_view team);
// A word quoted for /bin/sh ('...' with embedded quotes escaped).
std::string shell_quote(std::string_view word);

class PlayerProcesses {
 public:
  PlayerProcesses() = default;
  ~PlayerProcesses();  // stop_all() with a short grace
  PlayerProcesses(const PlayerProcesses&) = delete;
  PlayerProcesses& operator=(const PlayerProcesses&) = delete;

  struct Exit {
    std::string label;
    int status = 0;  // as waitpid reports it
  };

  // Starts `/bin/sh -c command`; label names it in messages ("left #3"). Throws std::runtime_error when
  // fork fails.
  pid_t start(const std::string& command, std::string label);
  // Reaps the processes that have exited since the last call and returns them.
  std::vector<Exit> reap();
  std::size_t running() const { return running_.size(); }
  // Waits up to `grace` for every process to exit, then SIGTERMs the remaining groups, waits up to
  // `grace` again and SIGKILLs what is left. Groups whose shell already exited but that still hold
  // processes (a start script that put its agent in the background) get SIGTERM too.
  void stop_all(std::chrono::milliseconds grace = std::chrono::milliseconds(1000));

  static std::string describe(const Exit& e);  // "left #3 exited with status 1" / "... killed by signal 9"

 private:
  bool wait_all(std::chrono::milliseconds grace);
  std::map<pid_t, std::string> running_;  // pid (= process group id) -> label
  std::vector<pid_t> groups_;             // every group started
};

}  // namespace kicklab::match
