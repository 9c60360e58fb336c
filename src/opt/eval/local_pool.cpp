#include "opt/eval/local_pool.hpp"

#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <set>
#include <thread>
#include <utility>

#include "opt/eval/batch_book.hpp"
#include "opt/eval/frame_io.hpp"
#include "opt/eval/trial_wire.hpp"
#include "opt/space.hpp"

namespace kicklab::opt {

namespace {

using Clock = std::chrono::steady_clock;

// Worker exit codes (only seen in messages): a malformed job, a lost parent.
constexpr int exit_bad_job = 3;
constexpr int exit_orphan = 4;
constexpr std::size_t read_chunk = 4096;

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

std::string describe_exit(int status) {
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) + ")";
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended";
}

// The evaluator's ends of every worker socket in this process, of every pool: a worker forked for one pool
// must not hold another pool's socket open, or that pool's workers would never see EOF at its shutdown.
std::mutex parent_ends_mutex;
std::set<int> parent_ends;

void register_parent_end(int fd) {
  std::lock_guard lock(parent_ends_mutex);
  parent_ends.insert(fd);
}

void close_parent_end(int fd) {
  {
    std::lock_guard lock(parent_ends_mutex);
    parent_ends.erase(fd);
  }
  ::close(fd);
}

std::vector<int> all_parent_ends() {
  std::lock_guard lock(parent_ends_mutex);
  return {parent_ends.begin(), parent_ends.end()};
}

std::string worker_name(std::size_t slot, pid_t pid) {
  return "worker " + std::to_string(slot + 1) + " (pid " + std::to_string(pid) + ")";
}

}  // namespace

LocalPoolEvaluator::LocalPoolEvaluator(TrialFunction trial, int jobs, PoolSettings settings)
    : trial_(std::move(trial)), settings_(settings) {
  if (jobs < 1) throw OptError("local pool: jobs must be >= 1, got " + std::to_string(jobs));
  if (settings.max_attempts < 1) throw OptError("local pool: max_attempts must be >= 1");
  if (!(settings.poll_s > 0.0)) throw OptError("local pool: poll_s must be > 0");
  slots_.resize(static_cast<std::size_t>(jobs));
  for (std::size_t s = 0; s < slots_.size(); ++s) spawn(s);
}

LocalPoolEvaluator::~LocalPoolEvaluator() {
  // EOF first: an idle worker exits by itself; one stuck in a trial is killed after the grace period.
  for (Slot& slot : slots_) {
    if (slot.fd >= 0) close_parent_end(slot.fd);
    slot.fd = -1;
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(settings_.exit_grace_s);
  constexpr auto nap = std::chrono::milliseconds(1);
  for (Slot& slot : slots_) {
    if (slot.pid < 0) continue;
    int status = 0;
    while (::waitpid(slot.pid, &status, WNOHANG) == 0) {
      if (Clock::now() >= deadline) {
        ::kill(slot.pid, SIGKILL);
        wait_for(slot.pid);
        break;
      }
      std::this_thread::sleep_for(nap);
    }
    slot.pid = -1;
  }
}

std::vector<pid_t> LocalPoolEvaluator::worker_pids() const {
  std::vector<pid_t> pids;
  for (const Slot& slot : slots_)
    if (slot.pid > 0) pids.push_back(slot.pid);
  return pids;
}

void LocalPoolEvaluator::spawn(std::size_t slot) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
    throw OptError(std::string("local pool: socketpair: ") + std::strerror(errno));
  const std::vector<int> others = all_parent_ends();  // copied before fork: no lock taken in the child
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw OptError(std::string("local pool: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    // The other workers' sockets must not stay open here, or their EOF would never be seen.
    for (int fd : others) ::close(fd);
    worker_main(fds[1]);
  }
  ::close(fds[1]);
  register_parent_end(fds[0]);
  Slot& s = slots_[slot];
  s = Slot{};
  s.pid = pid;
  s.fd = fds[0];
}

void LocalPoolEvaluator::worker_main(int fd) {
  const pid_t parent = ::getppid();
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a parent that dies for any reason takes its workers along
  if (::getppid() != parent) ::_exit(exit_orphan);
  std::signal(SIGINT, SIG_IGN);
  // _exit everywhere: the caller's atexit handlers, static destructors and stdio buffers are not ours.
  try {
    while (const auto message = frame::read_frame(fd)) {
      const wire::TrialJob job = wire::decode_job(*message);
      if (!frame::send_frame(fd, wire::encode(wire::run_job(trial_, job)))) ::_exit(0);
    }
  } catch (...) {
    ::_exit(exit_bad_job);
  }
  ::_exit(0);
}

void LocalPoolEvaluator::kill_worker(std::size_t slot) {
  Slot& s = slots_[slot];
  if (s.pid > 0) {
    ::kill(s.pid, SIGKILL);
    wait_for(s.pid);
  }
  if (s.fd >= 0) close_parent_end(s.fd);  // with it goes anything the dead worker had sent
  s = Slot{};
}

std::optional<BatchResult> LocalPoolEvaluator::evaluate(const std::vector<Candidate>& candidates,
                                                        std::uint64_t run_seed, const std::atomic<bool>* stop) {
  for (std::size_t s = 0; s < slots_.size(); ++s)
    if (slots_[s].pid < 0) {
      spawn(s);
      ++replacements_;
    }
  // Whatever ends the batch early (stop, an OptError) kills the workers still running one of its trials,
  // so no result of this batch can turn up in the next one.
  struct AbandonInFlight {
    LocalPoolEvaluator& pool;
    ~AbandonInFlight() {
      for (std::size_t s = 0; s < pool.slots_.size(); ++s)
        if (pool.slots_[s].busy) pool.kill_worker(s);
    }
  } abandon{*this};

  BatchBook book(candidates, run_seed, settings_.max_attempts);
  const auto poll_ms = std::max(1, static_cast<int>(settings_.poll_s * 1000.0));
  std::vector<pollfd> fds;
  std::vector<std::string> frames;

  // A worker gone (dead, killed for a timeout): its trial is failed and it is replaced at once.
  auto lose_worker = [&](std::size_t s, const std::string& why) {
    const bool busy = slots_[s].busy;
    const std::size_t trial = slots_[s].trial;
    kill_worker(s);
    spawn(s);
    ++replacements_;
    if (busy) book.fail(trial, why);
  };

  while (!book.complete()) {
    if (stop != nullptr && stop->load()) return std::nullopt;

    for (std::size_t s = 0; s < slots_.size() && book.has_waiting(); ++s) {
      Slot& slot = slots_[s];
      if (slot.busy) continue;
      wire::TrialJob job;
      const std::size_t trial = book.start_next(static_cast<int>(s + 1), ++next_ticket_, job);
      if (!frame::send_frame(slot.fd, wire::encode(job))) {
        book.unstart(trial);  // it died idle: the trial never reached it
        kill_worker(s);
        spawn(s);
        ++replacements_;
        continue;
      }
      slot.busy = true;
      slot.trial = trial;
      slot.ticket = job.ticket;
      slot.started = Clock::now();
    }

    fds.clear();
    for (const Slot& slot : slots_) fds.push_back(pollfd{slot.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), poll_ms) < 0 && errno != EINTR)
      throw OptError(std::string("local pool: poll: ") + std::strerror(errno));

    for (std::size_t s = 0; s < slots_.size(); ++s) {
      if (fds[s].revents == 0) continue;
      Slot& slot = slots_[s];
      bool gone = false;
      char buffer[read_chunk];
      for (;;) {
        const ssize_t got = ::recv(slot.fd, buffer, sizeof buffer, MSG_DONTWAIT);
        if (got > 0) {
          slot.inbox.append(buffer, static_cast<std::size_t>(got));
          continue;
        }
        if (got < 0 && errno == EINTR) continue;
        gone = got == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
        break;
      }
      frames.clear();
      frame::split_frames(slot.inbox, frames);
      for (const std::string& message : frames) {
        const wire::TrialReply reply = wire::decode_reply(message);
        if (!slot.busy || reply.ticket != slot.ticket) continue;  // cannot happen: stale workers are killed
        slot.busy = false;
        if (reply.ok)
          book.succeed(slot.trial, reply.outcome, reply.seconds);
        else
          book.fail(slot.trial, worker_name(s, slot.pid) + ": the trial threw: " + reply.error);
      }
      if (gone) {
        const pid_t pid = slot.pid;
        ::kill(pid, SIGKILL);  // in case it closed the socket but lives on
        const int status = wait_for(pid);
        slot.pid = -1;
        lose_worker(s, worker_name(s, pid) + " " + describe_exit(status));
      }
    }

    if (settings_.timeout_s > 0.0) {
      const auto now = Clock::now();
      for (std::size_t s = 0; s < slots_.size(); ++s) {
        const Slot& slot = slots_[s];
        if (slot.busy && std::chrono::duration<double>(now - slot.started).count() > settings_.timeout_s)
          lose_worker(s, worker_name(s, slot.pid) + " timed out after " + std::to_string(settings_.timeout_s) +
                             " s and was killed");
      }
    }
  }
  return book.result();
}

}  // namespace kicklab::opt
