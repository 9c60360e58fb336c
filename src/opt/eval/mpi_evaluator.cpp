#include "opt/eval/mpi_evaluator.hpp"

#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <thread>
#include <utility>

#include "opt/eval/batch_book.hpp"
#include "opt/eval/inline_evaluator.hpp"
#include "opt/eval/trial_wire.hpp"
#include "opt/space.hpp"

namespace kicklab::opt {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int root = 0;
enum Tag : int { tag_job = 1, tag_reply = 2, tag_stop = 3, tag_hello = 4 };
constexpr int exit_mpi_error = 1;
constexpr int exit_bad_job = 3;

bool env_set(const char* name) { return std::getenv(name) != nullptr; }

bool env_true(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return false;
  std::string text(value);
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text == "1" || text == "true" || text == "yes" || text == "on";
}

bool killing_a_rank_is_safe() { return mpi_recovery_warning().empty(); }

std::string processor_name() {
  char name[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  MPI_Get_processor_name(name, &length);
  return std::string(name, static_cast<std::size_t>(length));
}

void nap(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

// The hello a worker rank sends first: its pid and host, so that rank 0 can watch and kill it locally.
std::string encode_hello(std::int64_t pid, const std::string& host) {
  std::string bytes(sizeof pid, '\0');
  std::memcpy(bytes.data(), &pid, sizeof pid);
  return bytes + host;
}

// A whole message of `status`'s source and tag, received.
std::string receive(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(std::max(count, 0)), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

}  // namespace

bool mpi_launched() {
  return env_set("OMPI_COMM_WORLD_SIZE") || env_set("PMIX_RANK") || env_set("PMI_RANK");
}

std::string mpi_recovery_warning() {
  if (!env_set("OMPI_COMM_WORLD_SIZE") || env_true("OMPI_MCA_orte_enable_recovery")) return {};
  return "OpenMPI without --enable-recovery: a worker rank that dies aborts the whole job "
         "(run `mpirun --enable-recovery ...` so its trials go to the other ranks)";
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw OptError("MPI_Init_thread failed");
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::abort(int exit_code) {
  MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);  // MPI_Abort does not return; this keeps [[noreturn]] true if it ever did
}

int run_mpi_worker(const TrialFunction& trial, const PoolSettings& settings) {
  return run_mpi_worker(ignoring_context(trial), settings);
}

int run_mpi_worker(const ContextTrialFunction& trial, const PoolSettings& settings) {
  const std::string hello = encode_hello(static_cast<std::int64_t>(::getpid()), processor_name());
  if (MPI_Send(hello.data(), static_cast<int>(hello.size()), MPI_BYTE, root, tag_hello, MPI_COMM_WORLD) !=
      MPI_SUCCESS)
    return exit_mpi_error;
  // Probing with naps rather than a blocking receive: OpenMPI spins a core in MPI_Recv, which on an
  // oversubscribed machine takes it from the ranks running trials.
  for (;;) {
    int flag = 0;
    MPI_Status status;
    if (MPI_Iprobe(root, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status) != MPI_SUCCESS) return exit_mpi_error;
    if (!flag) {
      nap(settings.idle_nap_s);
      continue;
    }
    const std::string message = receive(status);
    if (status.MPI_TAG == tag_stop) return 0;
    if (status.MPI_TAG != tag_job) continue;
    wire::TrialJob job;
    try {
      job = wire::decode_job(message);
    } catch (const OptError& e) {
      std::cerr << "kicklab MPI worker: " << e.what() << '\n';
      return exit_bad_job;
    }
    const std::string reply = wire::encode(wire::run_job(trial, job));
    if (MPI_Send(reply.data(), static_cast<int>(reply.size()), MPI_BYTE, root, tag_reply, MPI_COMM_WORLD) !=
        MPI_SUCCESS)
      return exit_mpi_error;
  }
}

struct MpiEvaluator::State {
  struct Rank {
    bool dead = false;
    bool busy = false;       // a job of ours is out there (its reply not yet in)
    bool abandoned = false;  // ... of a batch given up (stop, an error): its reply will be dropped
    bool killed = false;     // dead and SIGKILLed by us (it cannot hold up MPI_Finalize)
    std::size_t trial = 0;
    std::uint64_t ticket = 0;
    Clock::time_point started;
    pid_t pid = -1;
    bool same_host = false;
    std::string outbox;  // the job in flight: MPI_Isend needs its buffer until the send completes
    MPI_Request send = MPI_REQUEST_NULL;
  };

  ContextTrialFunction trial;
  std::string context;
  PoolSettings settings;
  int size = 1;
  std::string host;
  std::unique_ptr<InlineEvaluator> single;  // size 1: no worker ranks
  std::vector<Rank> ranks;                  // by rank; [0] is rank 0 itself, unused
  std::uint64_t next_ticket = 0;
  long dropped = 0;

  std::string name(int r) const {
    return "rank " + std::to_string(r) + (ranks[r].pid > 0 ? " (pid " + std::to_string(ranks[r].pid) + ")" : "");
  }
  int live() const {
    return static_cast<int>(std::count_if(ranks.begin() + 1, ranks.end(), [](const Rank& k) { return !k.dead; }));
  }

  // Marks rank r dead; its trial (if of the current batch) goes back to `book` with `why`.
  void mark_dead(int r, BatchBook* book, const std::string& why) {
    Rank& k = ranks[r];
    const bool owed = k.busy && !k.abandoned;
    const std::size_t trial_index = k.trial;
    k.dead = true;
    k.busy = false;
    kill_if_local(r);
    if (owed && book != nullptr) book->fail(trial_index, why);
  }
  void kill_if_local(int r) {
    Rank& k = ranks[r];
    if (k.dead && !k.killed && k.same_host && k.pid > 0 && killing_a_rank_is_safe()) {
      ::kill(k.pid, SIGKILL);
      k.killed = true;
    }
  }

  // Receives one waiting message, if any; false when none was waiting.
  bool receive_one(BatchBook* book) {
    int flag = 0;
    MPI_Status status;
    if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status) != MPI_SUCCESS || !flag)
      return false;
    const std::string message = receive(status);
    const int r = status.MPI_SOURCE;
    if (r <= root || r >= size) return true;
    Rank& k = ranks[r];
    if (status.MPI_TAG == tag_hello) {
      std::int64_t pid = 0;
      if (message.size() >= sizeof pid) std::memcpy(&pid, message.data(), sizeof pid);
      k.pid = static_cast<pid_t>(pid);
      k.same_host = message.substr(std::min(message.size(), sizeof pid)) == host;
      kill_if_local(r);  // declared dead before its hello came
      return true;
    }
    if (status.MPI_TAG != tag_reply) return true;
    const wire::TrialReply reply = wire::decode_reply(message);
    if (k.dead || !k.busy || reply.ticket != k.ticket) {
      ++dropped;  // late: from a rank given up for dead
      return true;
    }
    k.busy = false;
    if (k.abandoned || book == nullptr) {
      k.abandoned = false;
      ++dropped;
      return true;
    }
    if (reply.ok)
      book->succeed(k.trial, reply.outcome, reply.seconds);
    else
      book->fail(k.trial, name(r) + ": the trial threw: " + reply.error);
    return true;
  }

  // Timeouts, and ranks on this host whose process is gone.
  void check_ranks(BatchBook& book) {
    const auto now = Clock::now();
    for (int r = 1; r < size; ++r) {
      const Rank& k = ranks[r];
      if (k.dead) continue;
      if (k.same_host && k.pid > 0 && ::kill(k.pid, 0) != 0 && errno == ESRCH) {
        mark_dead(r, &book, name(r) + " is gone (its process ended)");
        continue;
      }
      if (k.busy && settings.timeout_s > 0.0 &&
          std::chrono::duration<double>(now - k.started).count() > settings.timeout_s)
        mark_dead(r, &book, name(r) + " timed out after " + std::to_string(settings.timeout_s) + " s");
    }
  }

  void dispatch(BatchBook& book) {
    for (int r = 1; r < size && book.has_waiting(); ++r) {
      Rank& k = ranks[r];
      if (k.dead || k.busy) continue;
      // Its last job was received (it replied), so the send of that job is complete.
      if (k.send != MPI_REQUEST_NULL) MPI_Wait(&k.send, MPI_STATUS_IGNORE);
      wire::TrialJob job;
      const std::size_t index = book.start_next(r, ++next_ticket, job);
      job.context = context;
      k.outbox = wire::encode(job);
      if (MPI_Isend(k.outbox.data(), static_cast<int>(k.outbox.size()), MPI_BYTE, r, tag_job, MPI_COMM_WORLD,
                    &k.send) != MPI_SUCCESS) {
        book.unstart(index);
        k.send = MPI_REQUEST_NULL;
        mark_dead(r, nullptr, "");
        continue;
      }
      k.busy = true;
      k.abandoned = false;
      k.trial = index;
      k.ticket = job.ticket;
      k.started = Clock::now();
    }
  }
};

MpiEvaluator::MpiEvaluator(TrialFunction trial, PoolSettings settings)
    : MpiEvaluator(ignoring_context(std::move(trial)), settings) {}

void MpiEvaluator::set_context(std::string context) { state_->context = std::move(context); }

MpiEvaluator::MpiEvaluator(ContextTrialFunction trial, PoolSettings settings) : state_(std::make_unique<State>()) {
  if (settings.max_attempts < 1) throw OptError("MPI evaluator: max_attempts must be >= 1");
  State& s = *state_;
  s.trial = std::move(trial);
  s.settings = settings;
  MPI_Comm_size(MPI_COMM_WORLD, &s.size);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != root) throw OptError("MPI evaluator: only rank 0 evaluates; ranks > 0 call run_mpi_worker");
  s.host = processor_name();
  s.ranks.resize(static_cast<std::size_t>(s.size));
  if (s.size == 1) {
    State* state = &s;  // owned by state_: lives as long as the inline evaluator
    s.single = std::make_unique<InlineEvaluator>(
        [state](const std::vector<double>& x, std::uint64_t seed) { return state->trial(state->context, x, seed); });
  }
}

MpiEvaluator::~MpiEvaluator() {
  State& s = *state_;
  std::vector<MPI_Request> stops;
  // Also to ranks given up for dead but not killed: one that was only slow gets it when it wakes and ends,
  // instead of keeping MPI_Finalize waiting.
  for (int r = 1; r < s.size; ++r) {
    if (s.ranks[r].killed) continue;
    MPI_Request request = MPI_REQUEST_NULL;
    if (MPI_Isend(nullptr, 0, MPI_BYTE, r, tag_stop, MPI_COMM_WORLD, &request) == MPI_SUCCESS)
      stops.push_back(request);
  }
  // Bounded: a stop to a rank that died unseen never completes, and must not hang the caller.
  const auto deadline = Clock::now() + std::chrono::duration<double>(s.settings.exit_grace_s);
  for (;;) {
    int all = 0;
    if (stops.empty() || MPI_Testall(static_cast<int>(stops.size()), stops.data(), &all, MPI_STATUSES_IGNORE) !=
                             MPI_SUCCESS || all || Clock::now() >= deadline)
      break;
    while (s.receive_one(nullptr)) {
    }
    nap(s.settings.idle_nap_s);
  }
}

int MpiEvaluator::workers() const { return state_->size == 1 ? 1 : state_->size - 1; }

int MpiEvaluator::dead_ranks() const { return state_->size - 1 - (state_->size == 1 ? 0 : state_->live()); }

int MpiEvaluator::stuck_ranks() const {
  return static_cast<int>(std::count_if(state_->ranks.begin() + 1, state_->ranks.end(),
                                        [](const State::Rank& k) { return k.dead && !k.killed; }));
}

long MpiEvaluator::dropped_replies() const { return state_->dropped; }

std::optional<BatchResult> MpiEvaluator::evaluate(const std::vector<Candidate>& candidates, std::uint64_t run_seed,
                                                  const std::atomic<bool>* stop) {
  State& s = *state_;
  if (s.single) return s.single->evaluate(candidates, run_seed, stop);

  // Whatever ends the batch early: the ranks still running one of its trials have their replies dropped.
  struct AbandonInFlight {
    State& s;
    ~AbandonInFlight() {
      for (auto& k : s.ranks)
        if (k.busy) k.abandoned = true;
    }
  } abandon{s};

  BatchBook book(candidates, run_seed, s.settings.max_attempts);
  const auto check_every = std::chrono::duration<double>(s.settings.poll_s);
  auto next_check = Clock::now();
  while (!book.complete()) {
    if (stop != nullptr && stop->load()) return std::nullopt;
    if (s.live() == 0)
      throw OptError("MPI evaluator: no worker rank left (" + std::to_string(s.size - 1) + " dead)");
    s.dispatch(book);
    bool received = false;
    while (!book.complete() && s.receive_one(&book)) received = true;
    if (Clock::now() >= next_check) {
      s.check_ranks(book);
      next_check = Clock::now() + std::chrono::duration_cast<Clock::duration>(check_every);
    }
    if (!received) nap(s.settings.idle_nap_s);
  }
  return book.result();
}

}  // namespace kicklab::opt
