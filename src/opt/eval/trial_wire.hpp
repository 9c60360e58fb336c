#pragma once
// The messages between an evaluator and its workers (local processes over a socket, MPI ranks): a job is
// one trial (x, seed) with a ticket, a reply carries the ticket back with the outcome or the error the
// trial threw. Compact binary: doubles are copied byte for byte, so a value crosses exactly (all workers
// run the same binary on machines of the same byte order, as an MPI job of one executable does).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "opt/evaluator.hpp"

namespace kicklab::opt::wire {

struct TrialJob {
  std::uint64_t ticket = 0;  // unique per dispatch: a reply whose ticket is not the one expected is stale
  std::uint64_t seed = 0;
  std::vector<double> x;
  std::string context;       // the evaluator's context ("" none): which task a multi-task worker runs
};

struct TrialReply {
  std::uint64_t ticket = 0;
  bool ok = true;            // false: the trial threw, `error` says what
  TrialOutcome outcome;
  double seconds = 0.0;      // wall time of the trial in the worker
  std::string error;
};

std::string encode(const TrialJob& job);
std::string encode(const TrialReply& reply);
// Throw OptError for a truncated or malformed message.
TrialJob decode_job(std::string_view bytes);
TrialReply decode_reply(std::string_view bytes);

// Runs the trial of `job` with `trial`, timing it; an exception becomes a reply with ok = false.
TrialReply run_job(const TrialFunction& trial, const TrialJob& job);
TrialReply run_job(const ContextTrialFunction& trial, const TrialJob& job);

}  // namespace kicklab::opt::wire
