// `kicklab match --games N --jobs J`: one child process per game, at most J alive at a time. A child's
// stdout (its one JSON object) and stderr (kept for the error message) come through pipes that a single
// poll() loop drains, so a chatty child never blocks on a full pipe while we wait for another.
#include "match/games.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "match/replay_format.hpp"

extern char** environ;

namespace kicklab::match {

namespace {

constexpr std::size_t kStderrTail = 4096;  // bytes of a failed child's stderr kept for the message

struct Child {
  std::size_t index = 0;  // game number (seed = first_seed + index)
  std::uint64_t seed = 0;
  pid_t pid = -1;
  int out = -1;  // read ends, -1 once at end of file
  int err = -1;
  std::string stdout_text;
  std::string stderr_text;  // the last kStderrTail bytes
};

std::vector<std::string> child_argv(const GamesConfig& c, std::uint64_t seed) {
  std::vector<std::string> argv{c.executable.string(), "match"};
  argv.insert(argv.end(), c.match_args.begin(), c.match_args.end());
  argv.insert(argv.end(), {"--seed", std::to_string(seed), "--json"});
  if (c.replay_dir) {
    argv.push_back("--replay");
    argv.push_back((*c.replay_dir / fmt::format("game-{}{}", seed, kReplayExtension)).string());
  } else if (std::find(argv.begin(), argv.end(), "--no-replay") == argv.end()) {
    argv.push_back("--no-replay");  // once: the caller's flags may carry it already
  }
  return argv;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Starts one game. Throws std::runtime_error when no process can be made (pipes, spawn).
Child spawn_game(const GamesConfig& c, std::size_t index) {
  Child child;
  child.index = index;
  child.seed = c.first_seed + index;
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);  // dup2 clears close-on-exec
  posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  const auto args = child_argv(c, child.seed);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int rc = ::posix_spawn(&child.pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  ::close(err[1]);
  if (rc != 0) {
    ::close(out[0]);
    ::close(err[0]);
    throw std::runtime_error(fmt::format("cannot start {}: {}", args[0], std::strerror(rc)));
  }
  child.out = out[0];
  child.err = err[0];
  return child;
}

// Reads what is there; false at end of file (or error).
bool drain(int fd, std::string& into, std::size_t keep_tail) {
  char buf[65536];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  if (n < 0 && (errno == EINTR || errno == EAGAIN)) return true;
  if (n <= 0) return false;
  into.append(buf, static_cast<std::size_t>(n));
  if (keep_tail > 0 && into.size() > keep_tail) into.erase(0, into.size() - keep_tail);
  return true;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("wait status {}", status);
}

std::string tail_text(const std::string& s) {
  std::string t = s;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  return t.empty() ? "(no stderr output)" : t;
}

std::string minutes_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto total = static_cast<long>(std::lround(s));
  return total >= 60 ? fmt::format("{}m{:02d}s", total / 60, total % 60) : fmt::format("{}s", total);
}

// Waits for a child whose pipes are closed and turns its output into a result, or nullopt (logged).
std::optional<MatchResult> finish_game(Child& c) {
  int status = 0;
  while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string what = fmt::format("game {} (seed {})", c.index + 1, c.seed);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    spdlog::error("{} failed, {}; its stderr ends with:\n{}", what, exit_text(status),
                  tail_text(c.stderr_text));
    return std::nullopt;
  }
  try {
    MatchResult r = match_result_from_json(nlohmann::json::parse(c.stdout_text));
    return r;
  } catch (const std::exception& e) {
    const std::string head = c.stdout_text.substr(0, 200);
    spdlog::error("{}: its output is not a match result ({}); stdout begins with: {}", what, e.what(), head);
    return std::nullopt;
  }
}

}  // namespace

GamesSummary summarize(std::vector<MatchResult> results) {
  GamesSummary s;
  s.games = static_cast<int>(results.size());
  double sum = 0.0;
  for (const auto& r : results) {
    const int d = r.score_left - r.score_right;
    sum += d;
    if (d > 0) ++s.wins;
    if (d == 0) ++s.draws;
    if (d < 0) ++s.losses;
  }
  const auto n = static_cast<double>(results.size());
  if (!results.empty()) s.goal_diff_mean = sum / n;
  if (results.size() > 1) {
    double ss = 0.0;
    for (const auto& r : results) {
      const double e = (r.score_left - r.score_right) - s.goal_diff_mean;
      ss += e * e;
    }
    s.goal_diff_se = std::sqrt(ss / (n - 1.0)) / std::sqrt(n);
  }
  s.results = std::move(results);
  return s;
}

GamesSummary run_games(const GamesConfig& config) {
  if (config.games < 1) throw std::invalid_argument("--games must be at least 1");
  if (config.jobs < 1) throw std::invalid_argument("--jobs must be at least 1");
  if (config.replay_dir) std::filesystem::create_directories(*config.replay_dir);
  const auto t0 = std::chrono::steady_clock::now();
  const auto total = static_cast<std::size_t>(config.games);
  const bool progress = config.progress && ::isatty(STDERR_FILENO);
  std::vector<std::optional<MatchResult>> results(total);
  std::vector<Child> running;
  std::size_t started = 0, done = 0;
  int failed = 0, goal_diff = 0;

  auto report = [&] {
    if (!progress) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double per_min = elapsed > 0 ? 60.0 * static_cast<double>(done) / elapsed : 0.0;
    const double eta =
        done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : NAN;
    std::fprintf(
        stderr, "\r%s",
        fmt::format("games {}/{}  {:.1f} games/min  ETA {}  goal difference {:+d}{}   ", done, total, per_min,
                    minutes_text(eta), goal_diff, failed > 0 ? fmt::format("  {} failed", failed) : "")
            .c_str());
    std::fflush(stderr);
  };

  while (done < total) {
    while (running.size() < static_cast<std::size_t>(config.jobs) && started < total) {
      try {
        running.push_back(spawn_game(config, started));
      } catch (const std::exception& e) {
        spdlog::error("game {} (seed {}): {}", started + 1, config.first_seed + started, e.what());
        ++failed;
        ++done;
      }
      ++started;
    }
    if (running.empty()) continue;
    std::vector<pollfd> fds;
    for (const auto& c : running) {
      if (c.out >= 0) fds.push_back({c.out, POLLIN, 0});
      if (c.err >= 0) fds.push_back({c.err, POLLIN, 0});
    }
    if (::poll(fds.data(), fds.size(), -1) < 0 && errno != EINTR) {
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (const auto& p : fds) {
      if ((p.revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      for (auto& c : running) {
        if (c.out == p.fd && !drain(c.out, c.stdout_text, 0)) close_fd(c.out);
        if (c.err == p.fd && !drain(c.err, c.stderr_text, kStderrTail)) close_fd(c.err);
      }
    }
    for (auto it = running.begin(); it != running.end();) {
      if (it->out >= 0 || it->err >= 0) {
        ++it;
        continue;
      }
      auto r = finish_game(*it);
      if (r) {
        goal_diff += r->score_left - r->score_right;
        results[it->index] = std::move(*r);
      } else {
        ++failed;
      }
      ++done;
      it = running.erase(it);
      report();
    }
  }
  if (progress) std::fprintf(stderr, "\n");

  std::vector<MatchResult> ok;
  for (auto& r : results) {
    if (r) ok.push_back(std::move(*r));
  }
  GamesSummary s = summarize(std::move(ok));
  s.failed = failed;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

nlohmann::json to_json(const GamesSummary& s) {
  nlohmann::json j;
  j["games"] = s.games;
  j["goal_diff_mean"] = s.goal_diff_mean;
  j["goal_diff_se"] = s.goal_diff_se;
  j["wins"] = s.wins;
  j["draws"] = s.draws;
  j["losses"] = s.losses;
  j["failed"] = s.failed;
  j["wall_s"] = s.wall_s;
  j["results"] = nlohmann::json::array();
  for (const auto& r : s.results) j["results"].push_back(to_json(r));
  return j;
}

}  // namespace kicklab::match
