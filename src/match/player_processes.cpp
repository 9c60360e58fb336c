#include "match/player_processes.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace kicklab::match {

namespace {

void replace_all(std::string& s, std::string_view key, std::string_view value) {
  for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size())) {
    s.replace(at, key.size(), value);
  }
}

}  // namespace

std::string substitute_player_command(std::string_view command, std::string_view host, int port, int unum,
                                      std::string_view team) {
  std::string out(command);
  replace_all(out, "{host}", host);
  replace_all(out, "{port}", std::to_string(port));
  replace_all(out, "{unum}", std::to_string(unum));
  replace_all(out, "{team}", team);
  return out;
}

std::string shell_quote(std::string_view word) {
  std::string out = "'";
  for (char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

PlayerProcesses::~PlayerProcesses() { stop_all(std::chrono::milliseconds(500)); }

pid_t PlayerProcesses::start(const std::string& command, std::string label) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(fmt::format("{}: cannot fork: {}", label, std::strerror(errno)));
  if (pid == 0) {
    // Child: its own process group (a terminal's Ctrl-C reaches only the match), SIGTERM when the match
    // dies without stopping it (Ctrl-C, a crash), stdout onto stderr, then the shell. Only
    // async-signal-safe calls here.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so the group exists before we might signal it
  running_[pid] = std::move(label);
  groups_.push_back(pid);
  return pid;
}

std::vector<PlayerProcesses::Exit> PlayerProcesses::reap() {
  std::vector<Exit> out;
  for (auto it = running_.begin(); it != running_.end();) {
    int status = 0;
    const pid_t r = ::waitpid(it->first, &status, WNOHANG);
    if (r == it->first || (r < 0 && errno == ECHILD)) {
      out.push_back(Exit{it->second, status});
      it = running_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

bool PlayerProcesses::wait_all(std::chrono::milliseconds grace) {
  const auto until = std::chrono::steady_clock::now() + grace;
  for (;;) {
    reap();
    if (running_.empty()) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void PlayerProcesses::stop_all(std::chrono::milliseconds grace) {
  const bool all_exited = running_.empty() || wait_all(grace);
  // Leftovers in groups whose shell has gone (not our children, so not waited for).
  for (const pid_t g : groups_) {
    if (running_.count(g) == 0 && ::kill(-g, 0) == 0) ::kill(-g, SIGTERM);
  }
  groups_.clear();
  for (const auto& [pid, label] : running_) groups_.push_back(pid);
  if (all_exited) return;
  for (const auto& [pid, label] : running_) ::kill(-pid, SIGTERM);
  if (wait_all(grace)) return;
  for (const auto& [pid, label] : running_) ::kill(-pid, SIGKILL);
  for (const auto& [pid, label] : running_) {
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
  running_.clear();
}

std::string PlayerProcesses::describe(const Exit& e) {
  if (WIFEXITED(e.status)) return fmt::format("{} exited with status {}", e.label, WEXITSTATUS(e.status));
  if (WIFSIGNALED(e.status)) return fmt::format("{} was killed by signal {}", e.label, WTERMSIG(e.status));
  return fmt::format("{} ended (status {})", e.label, e.status);
}

}  // namespace kicklab::match
