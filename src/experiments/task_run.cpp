#include "experiments/task_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include "opt/eval/local_pool.hpp"
#include "opt/plot/history.hpp"
#include "opt/plot/plot.hpp"
#include "opt/run/factory.hpp"
#include "opt/run/run_folder.hpp"

namespace kicklab::experiments {

namespace fs = std::filesystem;

fs::path tasks_folder() { return fs::path(KICKLAB_DATA_DIR) / "opt" / "tasks"; }

std::vector<std::string> task_file_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(tasks_folder(), ec)) {
    if (entry.path().extension() != ".toml") continue;
    std::string name = entry.path().stem().string();
    std::replace(name.begin(), name.end(), '_', '-');
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path resolve_task_file(const std::string& name_or_path) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  std::string stem = name_or_path;
  std::replace(stem.begin(), stem.end(), '-', '_');
  const fs::path by_name = tasks_folder() / (stem + ".toml");
  if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(by_name)) return by_name;
  std::string known;
  for (const std::string& n : task_file_names()) known += (known.empty() ? "" : ", ") + n;
  throw opt::OptError(name_or_path + ": no such task file, nor a task name with a file in " + tasks_folder().string() +
                      " (known: " + known + ")");
}

namespace {

// `text` with the given key lines of `table` (the root for top_level) replaced or inserted.
std::string replace_keys(const std::string& text, const std::string& origin, const std::string& table,
                         const std::vector<std::pair<std::string, std::string>>& key_values) {
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw opt::OptError(origin + ": " + std::string(e.description()));
  }
  const toml::table* where = &root;
  long insert_after = 0;  // 0: before the first line
  if (!table.empty()) {
    where = root[table].as_table();
    if (where == nullptr) throw opt::OptError(origin + ": no [" + table + "] table");
    insert_after = static_cast<long>(where->source().begin.line);
  }
  std::map<long, std::string> replaced;
  std::map<long, long> span_end;  // a replaced value's first line -> its last line
  std::string inserted;
  for (const auto& [key, value] : key_values) {
    const std::string line = fmt::format("{} = {}", key, value);
    const toml::node* node = where->get(key);
    if (node == nullptr) {
      inserted += line + "\n";
    } else {
      const long first = static_cast<long>(node->source().begin.line);
      replaced[first] = line;
      span_end[first] = std::max(first, static_cast<long>(node->source().end.line));
    }
  }
  std::istringstream in(text);
  std::string out = insert_after == 0 ? inserted : "";
  long n = 0;
  long skip_to = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (n <= skip_to) continue;
    const auto it = replaced.find(n);
    if (it != replaced.end()) {
      out += it->second + "\n";
      skip_to = span_end[n];
    } else {
      out += line + "\n";
    }
    if (n == insert_after) out += inserted;
  }
  return out;
}

}  // namespace

std::string replace_top_level(const std::string& text, const std::string& origin,
                              const std::vector<std::pair<std::string, std::string>>& key_values) {
  return replace_keys(text, origin, "", key_values);
}

std::string replace_in_table(const std::string& text, const std::string& origin, const std::string& table,
                             const std::vector<std::pair<std::string, std::string>>& key_values) {
  return replace_keys(text, origin, table, key_values);
}

opt::TrialFunction PreparedRun::trial() const {
  const std::shared_ptr<tasks::OptimizationTask> t = task;
  const opt::SubspaceSearch s = search;
  return [t, s](const std::vector<double>& x, std::uint64_t seed) { return t->trial(s.expand(x), seed); };
}

opt::ParamsWriter PreparedRun::params_writer() const {
  const std::shared_ptr<tasks::OptimizationTask> t = task;
  const opt::SubspaceSearch s = search;
  return [t, s](const opt::SearchSpace&, const std::vector<double>& x) { return t->format_params(s.full, s.expand(x)); };
}

nlohmann::json PreparedRun::record() const { return opt::search_record(search, trials, from); }

PreparedRun prepare_task_run(const TaskRunRequest& request) {
  PreparedRun run;
  std::optional<std::string> subset = request.subset;
  std::map<std::string, double> initial;
  std::string initial_origin;
  run.seed = request.seed;
  if (!request.resume.empty()) {
    const fs::path folder = request.resume;
    if (!fs::is_directory(folder)) throw opt::OptError(folder.string() + ": no such run folder to resume");
    run.file = opt::load_task_file(folder / "task.toml");
    run.trials = run.file.trials;
    run.seed = opt::run_folder::read_checkpoint(folder).seed;
    if (const auto record = opt::read_search_record(folder)) {
      const std::string origin = (folder / "search.json").string();
      try {
        subset = (*record)["subset"].get<std::string>();
        run.trials = (*record)["trials"].get<int>();
        for (const auto& [name, v] : (*record)["initial"].items()) initial[name] = v.get<double>();
        if (record->contains("from")) run.from = (*record)["from"].get<std::string>();
      } catch (const nlohmann::json::exception& e) {
        throw opt::OptError(origin + ": " + e.what());
      }
      initial_origin = origin;
    }
  } else {
    run.text = request.task_text.empty() ? opt::run_folder::read_text(request.task_file) : request.task_text;
    run.file = opt::parse_task_file(run.text, request.task_file.string());
    run.trials = request.trials > 0 ? request.trials : run.file.trials;
    if (!request.from.empty()) {
      initial = opt::read_run_params(request.from);
      initial_origin = "--from " + request.from.string();
      run.from = request.from.string();
    }
  }
  if (!initial.empty()) run.file.space = opt::with_initial(run.file.space, initial, initial_origin);
  if (!request.initial.empty() && request.resume.empty()) {
    run.file.space = opt::with_initial(run.file.space, request.initial, request.initial_origin);
  }
  run.search = opt::make_subspace(run.file, run.file.space, subset);
  run.optimizer_name = request.optimizer.empty() ? run.file.optimizer : request.optimizer;
  run.task = tasks::make_optimization_task(run.file);
  const toml::node* settings = run.file.optimizer_settings.get(run.optimizer_name);
  const toml::table no_settings;
  run.optimizer = opt::make_optimizer(run.optimizer_name, run.search.searched,
                                      settings != nullptr ? *settings->as_table() : no_settings, run.trials, run.seed,
                                      run.file.path.string() + ": [optimizer_settings." + run.optimizer_name + "]");
  return run;
}

void write_run_files(const PreparedRun& run, const fs::path& folder) {
  if (fs::exists(folder / "checkpoint.json")) {
    throw opt::OptError(folder.string() + " already holds a run: resume it or choose another folder");
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw opt::OptError(folder.string() + ": cannot create the run folder (" + ec.message() + ")");
  std::vector<std::pair<std::string, std::string>> lines;
  if (run.optimizer_name != run.file.optimizer) lines.emplace_back("optimizer", fmt::format("\"{}\"", run.optimizer_name));
  if (run.trials != run.file.trials) lines.emplace_back("trials", std::to_string(run.trials));
  const std::string text = lines.empty() ? run.text : replace_top_level(run.text, run.file.path.string(), lines);
  opt::run_folder::write_atomically(folder / "task.toml", text);
  opt::write_search_record(folder, run.record());
}

bool stage_finished(const fs::path& folder, long max_evaluations) {
  if (!fs::exists(folder / "summary.json")) return false;
  const nlohmann::json s = opt::run_folder::read_json(folder / "summary.json");
  const std::string stopped = s.value("stopped", "");
  if (stopped == "interrupted") return false;
  return stopped == "done" || stopped == "budget" || (max_evaluations > 0 && s.value("evaluations", 0L) >= max_evaluations);
}

fs::path confirmed_file(const fs::path& folder) { return folder / "confirmed.json"; }

namespace {

// The seeds of a confirmation: not the run's (trial_seed of another run seed), so that the candidates meet
// courses they were not selected on.
constexpr std::uint64_t kConfirmSeedSalt = 0x636f6e6669726dULL;  // "confirm"

// The stage's evaluator: the shared one told the stage's context, else `jobs` local workers kept in `local`.
opt::Evaluator& stage_evaluator(const StageRequest& stage, const PreparedRun& run,
                                std::optional<opt::LocalPoolEvaluator>& local) {
  if (stage.evaluator == nullptr) return local.emplace(run.trial(), stage.jobs);
  if (stage.set_context) stage.set_context(stage_context(stage.folder));
  return *stage.evaluator;
}

// Re-evaluates the run's best candidates (StageRequest::confirm_*); false when stopped.
bool confirm_stage(const StageRequest& stage, const std::atomic<bool>& stop, StageOutcome& out) {
  const fs::path file = confirmed_file(stage.folder);
  if (fs::exists(file)) {
    const nlohmann::json j = opt::run_folder::read_json(file);
    // The same confirmation of the same run (a run continued since has new candidates to confirm).
    if (j.value("candidates_asked", 0) == stage.confirm_candidates && j.value("trials", 0) == stage.confirm_trials &&
        j.value("evaluations", -1L) == out.evaluations) {
      out.params = opt::read_run_params(file);
      out.confirmed = true;
      out.confirmed_id = j.at("chosen").get<std::uint64_t>();
      out.confirmed_fitness = j.at("fitness").get<double>();
      out.confirmed_successes = j.at("successes").get<int>();
      return true;
    }
  }
  TaskRunRequest request = stage.request;
  request.resume = stage.folder;
  PreparedRun run = prepare_task_run(request);
  // The run's best few, by their fitness in the run (opt::read_history names a malformed line).
  const opt::History history = opt::read_history(stage.folder / "history.jsonl");
  std::vector<const opt::HistoryRow*> lines;
  for (const opt::HistoryRow& row : history.rows) {
    if (std::isfinite(row.fitness)) lines.push_back(&row);
  }
  std::stable_sort(lines.begin(), lines.end(),
                   [](const opt::HistoryRow* a, const opt::HistoryRow* b) { return a->fitness > b->fitness; });
  lines.resize(std::min(lines.size(), static_cast<std::size_t>(stage.confirm_candidates)));
  if (lines.empty()) throw opt::OptError((stage.folder / "history.jsonl").string() + ": no candidate to confirm");
  std::vector<std::size_t> columns;  // the searched parameters' places in the history's x
  for (const std::string& n : run.search.searched.names()) columns.push_back(history.index_of(n));
  std::vector<opt::Candidate> candidates;
  for (const opt::HistoryRow* l : lines) {
    opt::Candidate c;
    c.id = l->id;
    c.trials = stage.confirm_trials;
    for (const std::size_t i : columns) c.x.push_back(l->x[i]);
    candidates.push_back(std::move(c));
  }
  if (stage.progress) {
    fmt::print(stderr, "{}: confirming the best {} candidates on {} fresh seeds each\n", stage.label,
               candidates.size(), stage.confirm_trials);
  }
  std::optional<opt::LocalPoolEvaluator> local;
  opt::Evaluator* evaluator = &stage_evaluator(stage, run, local);
  const std::optional<opt::BatchResult> batch = evaluator->evaluate(candidates, run.seed ^ kConfirmSeedSalt, &stop);
  if (!batch) return false;
  nlohmann::json rows = nlohmann::json::array();
  std::size_t chosen = 0;
  double chosen_mean = -std::numeric_limits<double>::infinity();
  int chosen_successes = 0;
  for (std::size_t i = 0; i < batch->evaluations.size(); ++i) {
    const opt::Evaluation& e = batch->evaluations[i];
    double sum = 0.0;
    int successes = 0;
    for (const opt::TrialOutcome& t : e.outcomes) {
      sum += t.value;
      successes += t.success ? 1 : 0;
    }
    const double mean = sum / static_cast<double>(e.outcomes.size());
    rows.push_back({{"id", e.candidate.id}, {"run_fitness", lines[i]->fitness}, {"mean", mean},
                    {"successes", successes}});
    if (mean > chosen_mean) {
      chosen = i;
      chosen_mean = mean;
      chosen_successes = successes;
    }
  }
  const std::vector<double> full = run.search.expand(candidates[chosen].x);
  nlohmann::json params = nlohmann::json::object();
  const std::vector<std::string> full_names = run.search.full.names();
  for (std::size_t i = 0; i < full.size(); ++i) params[full_names[i]] = full[i];
  const nlohmann::json record{{"evaluations", out.evaluations},
                              {"candidates_asked", stage.confirm_candidates},
                              {"trials", stage.confirm_trials},
                              {"seed", run.seed ^ kConfirmSeedSalt},
                              {"candidates", rows},
                              {"chosen", candidates[chosen].id},
                              {"fitness", chosen_mean},
                              {"successes", chosen_successes},
                              {"params", params}};
  opt::run_folder::write_atomically(file, record.dump(2) + "\n");
  out.params = opt::read_run_params(file);
  out.confirmed = true;
  out.confirmed_id = candidates[chosen].id;
  out.confirmed_fitness = chosen_mean;
  out.confirmed_successes = chosen_successes;
  return true;
}

}  // namespace

StageOutcome run_stage(const StageRequest& stage, const std::atomic<bool>& stop) {
  StageOutcome out;
  if (!stage_finished(stage.folder, stage.max_evaluations)) {
    TaskRunRequest request = stage.request;
    const bool resume = fs::exists(stage.folder / "checkpoint.json");
    if (resume) request.resume = stage.folder;
    PreparedRun run = prepare_task_run(request);
    if (!resume) write_run_files(run, stage.folder);
    std::optional<opt::LocalPoolEvaluator> local;
    opt::Evaluator* evaluator = &stage_evaluator(stage, run, local);
    opt::RunConfig config;
    config.folder = stage.folder;
    config.seed = run.seed;
    config.max_evaluations = stage.max_evaluations;
    config.budget_s = stage.budget_s;
    config.resume = resume;
    config.command_line = stage.command_line;
    config.progress = stage.progress;
    config.label = stage.label;
    config.subspace = &run.search;
    const opt::RunSummary summary =
        opt::run_optimization(*run.optimizer, *evaluator, run.search.searched, config, run.params_writer(), stop);
    if (summary.stopped == "interrupted") {
      out.interrupted = true;
      return out;
    }
    try {
      opt::plot_run(stage.folder, std::nullopt, false, opt::PlotOptions{});
    } catch (const opt::OptError&) {
      // a run too short for a scatter still has its numbers
    }
  }
  out.file = opt::load_task_file(stage.folder / "task.toml");
  const nlohmann::json summary = opt::run_folder::read_json(stage.folder / "summary.json");
  out.params = opt::read_run_params(stage.folder);
  out.best_fitness = summary.value("best_fitness", std::nan(""));
  out.evaluations = summary.value("evaluations", 0L);
  out.stopped = summary.value("stopped", "");
  out.trials = out.file.trials;
  if (const auto record = opt::read_search_record(stage.folder)) out.trials = record->value("trials", out.trials);
  if (stage.confirm_candidates > 0 && stage.confirm_trials > 0 && !confirm_stage(stage, stop, out)) {
    out.interrupted = true;
  }
  return out;
}

std::string stage_context(const fs::path& folder) {
  const nlohmann::json record = opt::run_folder::read_json(folder / "search.json");
  return nlohmann::json{{"task_file", (folder / "task.toml").string()},
                        {"task_text", opt::run_folder::read_text(folder / "task.toml")},
                        {"search", record}}
      .dump();
}

opt::ContextTrialFunction stage_trials() {
  struct Cache {
    std::string context;
    opt::TrialFunction trial;
  };
  auto cache = std::make_shared<Cache>();
  return [cache](const std::string& context, const std::vector<double>& x, std::uint64_t seed) {
    if (!cache->trial || cache->context != context) {
      cache->trial = nullptr;
      TaskRunRequest request;
      try {
        const nlohmann::json j = nlohmann::json::parse(context);
        request.task_file = j.at("task_file").get<std::string>();
        request.task_text = j.at("task_text").get<std::string>();
        const nlohmann::json& search = j.at("search");
        request.subset = search.at("subset").get<std::string>();
        request.trials = search.at("trials").get<int>();
        for (const auto& [name, v] : search.at("initial").items()) request.initial[name] = v.get<double>();
        request.initial_origin = request.task_file.string() + " (the stage's search.json)";
      } catch (const nlohmann::json::exception& e) {
        throw opt::OptError(std::string("stage context: ") + e.what());
      }
      cache->trial = prepare_task_run(request).trial();
      cache->context = context;
    }
    return cache->trial(x, seed);
  };
}

}  // namespace kicklab::experiments
