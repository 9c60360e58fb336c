#pragma once
// Usage (`mpirun --enable-recovery -np N kicklab optimize ...`; rank 0 optimizes, ranks > 0 run trials):
//   if (mpi_launched()) {
//     MpiSession mpi(argc, argv);
//     if (mpi.rank() > 0) return run_mpi_worker(trial, settings);  // until rank 0's stop message
//     MpiEvaluator eval(trial, settings);                      // with size 1: trials run inline
//     ... run_optimization(..., eval, ...);
//   }                                                           // ~MpiEvaluator stops the workers
// The plain `kicklab` (no mpirun) never calls MPI_Init: mpi_launched() is false there.
//
// Rank 0 hands one trial at a time to each idle rank (dynamic load balance) and probes without blocking;
// a rank whose trial runs past timeout_s is marked dead for the rest of the run (SIGKILLed when it runs on
// rank 0's host, so it cannot keep MPI_Finalize waiting) and its trial goes to another rank. A rank on
// rank 0's host whose process is gone (kill(pid, 0) fails) is found dead at once. Replies carry the ticket
// of their dispatch, so a late reply (a dead rank, a batch abandoned by `stop`) is received and dropped,
// never counted. Throwing trials are retried as in the local pool (max_attempts, then OptError).
// The communicator is MPI_COMM_WORLD with MPI_ERRORS_RETURN: a failed send marks that rank dead.
//
// OpenMPI 4.1 and a rank that dies (SIGKILL, crash): by default mpirun aborts the WHOLE job (rank 0
// included, exit 137). `mpirun --enable-recovery` (or OMPI_MCA_orte_enable_recovery=1) keeps the other
// ranks running and mpirun exits 0 once they finalize; `--mca orte_abort_on_non_zero_status 0` also keeps
// them running but mpirun then never exits. mpi_recovery_warning() says so at start when it is missing.
// Ctrl-C (SIGINT or SIGTERM to mpirun) reaches every rank as SIGTERM, then SIGKILL 1 s later
// (--mca odls_base_sigkill_timeout N for more): rank 0's stop handler has that second; the checkpoint of
// the last tell() is already on disk, so --resume goes on from it.
// Under Slurm: `srun --kill-on-bad-exit=0 -n N kicklab optimize ...` keeps the step going when a task dies.
// A rank that hangs forever on another host keeps MPI_Finalize waiting: call MpiSession::abort() then
// (stuck_ranks() > 0), after the run folder is written.
#include <memory>
#include <string>
#include <vector>

#include "opt/eval/pool_settings.hpp"
#include "opt/evaluator.hpp"

namespace kicklab::opt {

// Started by mpirun / srun with PMIx (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK in the environment).
bool mpi_launched();
// Empty, or a warning that a dying rank will abort the whole job (OpenMPI without --enable-recovery).
std::string mpi_recovery_warning();

// MPI_Init_thread (funneled: only the calling thread uses MPI) ... MPI_Finalize, MPI_ERRORS_RETURN on
// MPI_COMM_WORLD.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Ends every rank now (MPI_Abort); for ranks stuck beyond reach.
  [[noreturn]] void abort(int exit_code);

 private:
  int rank_ = 0;
  int size_ = 1;
};

// Ranks > 0: runs the trials rank 0 sends until its stop message; returns the process exit code.
int run_mpi_worker(const TrialFunction& trial, const PoolSettings& settings = {});
// The same for trials of the evaluator's context (each job carries it: MpiEvaluator::set_context).
int run_mpi_worker(const ContextTrialFunction& trial, const PoolSettings& settings = {});

class MpiEvaluator : public Evaluator {
 public:
  explicit MpiEvaluator(TrialFunction trial, PoolSettings settings = {});
  // Workers that run trials of a context (run_mpi_worker with a ContextTrialFunction); with a single rank the
  // trials run inline with the current context.
  explicit MpiEvaluator(ContextTrialFunction trial, PoolSettings settings = {});
  ~MpiEvaluator() override;  // sends the stop message to every rank we did not kill
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  std::optional<BatchResult> evaluate(const std::vector<Candidate>& candidates, std::uint64_t run_seed,
                                      const std::atomic<bool>* stop = nullptr) override;
  // Worker ranks (size - 1), or 1 with a single rank (trials inline).
  int workers() const override;
  // Sent with every job from now on: the task the trials are of (an experiment's stage). Workers build a
  // task once per context; the batches already evaluated are unaffected.
  void set_context(std::string context);

  int dead_ranks() const;
  // Ranks marked dead that may still be running (not on this host, so not killed).
  int stuck_ranks() const;
  // Replies received from dead ranks or for abandoned batches, dropped.
  long dropped_replies() const;

  struct State;  // the ranks' bookkeeping (mpi_evaluator.cpp)

 private:
  std::unique_ptr<State> state_;
};

}  // namespace kicklab::opt
