// The run loop of run.hpp. The order of the writes after a tell() is what makes resume exact: the history's
// lines are appended first, then the checkpoint is renamed into place, so a crash leaves at worst history
// lines beyond the checkpoint's count, which resume drops; the optimizer's state and the history then agree
// again, and the resumed run asks the same batch with the same generator state as the lost one.
//
// task.toml is the caller's to write (run_optimization does not know the task file; `kicklab optimize`
// copies it before it calls this).
#include "opt/run/run.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>

#include "opt/run/progress.hpp"
#include "opt/run/run_folder.hpp"

namespace kicklab::opt {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void append_line(const fs::path& file, const std::string& line) {
  std::ofstream out(file, std::ios::app);
  if (!out) throw OptError(file.string() + ": cannot append");
  out << line << '\n';
}

nlohmann::json summary_json(const SearchSpace& space, const RunSummary& s, const SubspaceSearch* subspace) {
  nlohmann::json j;
  // -inf (no tell yet) has no JSON number: null then.
  j["best_fitness"] = std::isfinite(s.best_fitness) ? nlohmann::json(s.best_fitness) : nlohmann::json();
  j["best"] = run_folder::named(space, s.best);
  j["evaluations"] = s.evaluations;
  j["seconds"] = s.seconds;
  j["stopped"] = s.stopped;
  if (subspace != nullptr && s.best.size() == subspace->searched.size()) {
    j["subset"] = subspace->subset;
    j["searched"] = subspace->searched.names();
    j["fixed"] = subspace->fixed();
    j["params"] = run_folder::named(subspace->full, subspace->expand(s.best));
  }
  return j;
}

// Sets up the folder for a new run (refusing one that already holds a run) or reads a resumed one back:
// the optimizer restored, the history cut to the checkpoint, the command line appended.
run_folder::Checkpoint open_folder(Optimizer& optimizer, const RunConfig& config) {
  const fs::path& folder = config.folder;
  const fs::path command_file = folder / "command.txt";
  if (config.resume) {
    if (!fs::is_directory(folder)) throw OptError(folder.string() + ": no such run folder to resume");
    run_folder::Checkpoint c = run_folder::read_checkpoint(folder);
    if (c.seed != config.seed) {
      throw OptError(folder.string() + "/checkpoint.json: the run's seed is " + std::to_string(c.seed) +
                     ", not " + std::to_string(config.seed));
    }
    optimizer.restore(c.optimizer);
    run_folder::truncate_history(folder / "history.jsonl", c.evaluations);
    append_line(command_file, config.command_line);
    return c;
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw OptError(folder.string() + ": cannot create the run folder (" + ec.message() + ")");
  for (const char* file : {"checkpoint.json", "history.jsonl"}) {
    if (fs::exists(folder / file)) {
      throw OptError(folder.string() + ": already holds a run (" + file + "); resume it or choose another folder");
    }
  }
  run_folder::write_atomically(command_file, config.command_line + "\n");
  run_folder::Checkpoint c;
  c.optimizer = optimizer.save();
  c.seed = config.seed;
  // A checkpoint from the start, so a run stopped in its first batch resumes like any other.
  run_folder::write_atomically(folder / "checkpoint.json", run_folder::to_json(c).dump() + "\n");
  std::ofstream(folder / "history.jsonl", std::ios::app);  // present (empty) from the start
  return c;
}

}  // namespace

RunSummary run_optimization(Optimizer& optimizer, Evaluator& evaluator, const SearchSpace& space,
                            const RunConfig& config, const ParamsWriter& write_params,
                            const std::atomic<bool>& stop) {
  const Clock::time_point session_start = Clock::now();
  run_folder::Checkpoint state = open_folder(optimizer, config);
  const double elapsed_before = state.elapsed_s;
  const auto elapsed = [&] { return elapsed_before + seconds_since(session_start); };
  const fs::path history = config.folder / "history.jsonl";
  const fs::path checkpoint = config.folder / "checkpoint.json";
  const fs::path best_params = config.folder / "best.params";

  RunSummary summary;
  summary.best = optimizer.best();
  summary.best_fitness = optimizer.best_fitness();
  summary.evaluations = state.evaluations;
  const auto write_best = [&] { run_folder::write_atomically(best_params, write_params(space, summary.best)); };
  if (!fs::exists(best_params)) write_best();

  ProgressLine progress(config.progress);
  long session_evaluations = 0;
  const auto show = [&] {
    ProgressState p;
    p.evaluations = state.evaluations;
    p.session_evaluations = session_evaluations;
    p.session_s = seconds_since(session_start);
    p.elapsed_s = elapsed();
    p.max_evaluations = config.max_evaluations;
    p.budget_s = config.budget_s;
    p.best_fitness = summary.best_fitness;
    p.has_best = std::isfinite(summary.best_fitness);
    p.label = config.label;
    progress.update(p);
  };

  const bool with_fixed = config.subspace != nullptr && !config.subspace->is_full();
  const nlohmann::json fixed = with_fixed ? config.subspace->fixed() : nlohmann::json();
  for (;;) {
    // Limits are checked between batches: a batch in flight is finished (or, on a stop, abandoned).
    if (stop.load()) {
      summary.stopped = "interrupted";
      break;
    }
    if (config.max_evaluations > 0 && state.evaluations >= config.max_evaluations) {
      summary.stopped = "max-evaluations";
      break;
    }
    if (config.budget_s > 0.0 && elapsed() >= config.budget_s) {
      summary.stopped = "budget";
      break;
    }
    if (optimizer.done()) {
      summary.stopped = "done";
      break;
    }
    const std::vector<Candidate> batch = optimizer.ask();
    if (batch.empty()) {
      summary.stopped = "done";
      break;
    }
    const std::optional<BatchResult> result = evaluator.evaluate(batch, config.seed, &stop);
    if (!result) {
      // Abandoned: the optimizer has asked but will never be told; the files stay those of the last tell.
      summary.stopped = "interrupted";
      break;
    }
    if (result->evaluations.size() != batch.size()) {
      throw OptError("the evaluator returned " + std::to_string(result->evaluations.size()) +
                     " evaluations for a batch of " + std::to_string(batch.size()));
    }
    const std::vector<Verdict> verdicts = optimizer.tell(result->evaluations);
    if (verdicts.size() != batch.size()) {
      throw OptError(std::string(optimizer.name()) + ": tell() gave " + std::to_string(verdicts.size()) +
                     " verdicts for " + std::to_string(batch.size()) + " evaluations");
    }
    const std::vector<double> best = optimizer.best();
    const double best_fitness = optimizer.best_fitness();
    const double now = elapsed();
    std::string lines;
    for (std::size_t i = 0; i < verdicts.size(); ++i) {
      const Evaluation& e = result->evaluations[i];
      const std::vector<TrialRecord> none;
      const std::vector<TrialRecord>& records = i < result->records.size() ? result->records[i] : none;
      nlohmann::json line = run_folder::history_line(state.evaluations + static_cast<long>(i), space, e, records,
                                                     config.seed, verdicts[i], best_fitness, now);
      if (with_fixed) line["fixed"] = fixed;
      lines += line.dump() + "\n";
    }
    {
      std::ofstream out(history, std::ios::app | std::ios::binary);
      out << lines;
      out.flush();
      if (!out) throw OptError(history.string() + ": cannot append");
    }
    state.evaluations += static_cast<long>(batch.size());
    session_evaluations += static_cast<long>(batch.size());
    ++state.batches;
    state.elapsed_s = now;
    state.optimizer = optimizer.save();
    run_folder::write_atomically(checkpoint, run_folder::to_json(state).dump() + "\n");

    const bool best_changed = best != summary.best || best_fitness != summary.best_fitness;
    summary.best = best;
    summary.best_fitness = best_fitness;
    summary.evaluations = state.evaluations;
    if (best_changed) write_best();
    show();
  }
  progress.finish();
  summary.evaluations = state.evaluations;
  summary.seconds = elapsed();
  write_best();
  run_folder::write_atomically(config.folder / "summary.json", summary_json(space, summary, config.subspace).dump(2) + "\n");
  return summary;
}

}  // namespace kicklab::opt
