#include "experiments/kick_task.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>

namespace kicklab::experiments {

namespace {

// One result on the wire: the same binary on both ends of the pipe, so a plain struct.
struct Record {
  std::uint64_t index = 0;
  double longitudinal = 0.0;
  double lateral = 0.0;
  double distance = 0.0;
  double kick_s = 0.0;
  double trial_s = 0.0;
  double wall_s = 0.0;
  std::uint8_t fell = 0;
  std::uint8_t fell_after = 0;
  std::uint8_t touched = 0;
  std::uint8_t failed = 0;  // the kick threw: `message` says why
  char message[200] = {};
};

constexpr int kPollMs = 50;

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void worker(const KickFunction& kick, const std::vector<KickJob>& jobs, std::size_t first,
                         std::size_t stride, int fd) {
  ::signal(SIGINT, SIG_IGN);  // Ctrl-C reaches the process group: the parent decides
  for (std::size_t i = first; i < jobs.size(); i += stride) {
    Record r;
    r.index = i;
    const auto start = std::chrono::steady_clock::now();
    try {
      const tasks::KickDistanceResult k = kick(jobs[i].x, jobs[i].seed);
      r.longitudinal = k.longitudinal;
      r.lateral = k.lateral;
      r.distance = k.distance;
      r.kick_s = k.kick_s;
      r.trial_s = k.trial_s;
      r.fell = k.fell ? 1 : 0;
      r.fell_after = k.fell_after ? 1 : 0;
      r.touched = k.touched ? 1 : 0;
    } catch (const std::exception& e) {
      r.failed = 1;
      std::strncpy(r.message, e.what(), sizeof r.message - 1);
    }
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!write_all(fd, &r, sizeof r)) ::_exit(1);
  }
  ::_exit(0);
}

}  // namespace

std::shared_ptr<tasks::KickDistanceTask> make_kick_task(const opt::TaskFile& file) {
  return tasks::make_kick_distance_task(file);
}

std::vector<MeasuredKick> run_kicks(const KickFunction& kick, const std::vector<KickJob>& jobs, int workers,
                                    const std::atomic<bool>* stop, const std::function<void(std::size_t)>& done) {
  std::vector<MeasuredKick> results(jobs.size());
  if (jobs.empty()) return results;
  const std::size_t n = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, workers)), 1, jobs.size());
  struct Child {
    pid_t pid = -1;
    int fd = -1;
    std::string inbox;
  };
  std::vector<Child> children(n);
  for (std::size_t w = 0; w < n; ++w) {
    int fds[2];
    if (::pipe(fds) != 0) throw opt::OptError(std::string("test kicks: pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw opt::OptError(std::string("test kicks: fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(fds[0]);
      for (std::size_t o = 0; o < w; ++o) ::close(children[o].fd);
      worker(kick, jobs, w, n, fds[1]);
    }
    ::close(fds[1]);
    children[w].pid = pid;
    children[w].fd = fds[0];
  }
  std::vector<bool> have(jobs.size(), false);
  std::size_t received = 0;
  std::string error;
  bool stopped = false;
  for (;;) {
    std::vector<pollfd> polls;
    std::vector<std::size_t> owner;
    for (std::size_t w = 0; w < n; ++w) {
      if (children[w].fd >= 0) {
        polls.push_back({children[w].fd, POLLIN, 0});
        owner.push_back(w);
      }
    }
    if (polls.empty()) break;
    if (stop != nullptr && stop->load()) {
      stopped = true;
      break;
    }
    const int ready = ::poll(polls.data(), polls.size(), kPollMs);
    if (ready < 0 && errno != EINTR) throw opt::OptError(std::string("test kicks: poll: ") + std::strerror(errno));
    for (std::size_t p = 0; p < polls.size(); ++p) {
      if (polls[p].revents == 0) continue;
      Child& c = children[owner[p]];
      char buffer[4096];
      const ssize_t got = ::read(c.fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        ::close(c.fd);
        c.fd = -1;
        continue;
      }
      c.inbox.append(buffer, static_cast<std::size_t>(got));
      while (c.inbox.size() >= sizeof(Record)) {
        Record r;
        std::memcpy(&r, c.inbox.data(), sizeof r);
        c.inbox.erase(0, sizeof r);
        if (r.index >= jobs.size()) continue;
        if (r.failed != 0 && error.empty()) error = "test kick " + std::to_string(r.index) + ": " + r.message;
        MeasuredKick& m = results[r.index];
        m.result.longitudinal = r.longitudinal;
        m.result.lateral = r.lateral;
        m.result.distance = r.distance;
        m.result.kick_s = r.kick_s;
        m.result.trial_s = r.trial_s;
        m.result.fell = r.fell != 0;
        m.result.fell_after = r.fell_after != 0;
        m.result.touched = r.touched != 0;
        m.wall_s = r.wall_s;
        if (!have[r.index]) {
          have[r.index] = true;
          ++received;
          if (done) done(received);
        }
      }
    }
  }
  for (Child& c : children) {
    if (stopped && c.pid > 0) ::kill(c.pid, SIGKILL);
    if (c.fd >= 0) ::close(c.fd);
    int status = 0;
    while (c.pid > 0 && ::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (stopped) return {};
  if (!error.empty()) throw opt::OptError(error);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!have[i]) throw opt::OptError("test kick " + std::to_string(i) + ": its worker process died before reporting it");
  }
  return results;
}

}  // namespace kicklab::experiments
