#include "experiments/task_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "opt/run/factory.hpp"
#include "opt/run/run_folder.hpp"

namespace kicklab::experiments {

namespace fs = std::filesystem;

namespace {

fs::path tasks_folder() { return fs::path(KICKLAB_DATA_DIR) / "opt" / "tasks"; }

}  // namespace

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

std::string replace_top_level(const std::string& text, const std::string& origin,
                              const std::vector<std::pair<std::string, std::string>>& key_values) {
  const toml::table root = toml::parse(text, origin);
  std::map<long, std::string> replaced;
  std::string prepended;
  for (const auto& [key, value] : key_values) {
    const std::string line = fmt::format("{} = {}", key, value);
    const toml::node* node = root.get(key);
    if (node == nullptr) {
      prepended += line + "\n";
    } else {
      replaced[static_cast<long>(node->source().begin.line)] = line;
    }
  }
  std::istringstream in(text);
  std::string out = prepended;
  long n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    const auto it = replaced.find(n);
    out += (it == replaced.end() ? line : it->second) + "\n";
  }
  return out;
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
    run.text = opt::run_folder::read_text(request.task_file);
    run.file = opt::load_task_file(request.task_file);
    run.trials = request.trials > 0 ? request.trials : run.file.trials;
    if (!request.from.empty()) {
      initial = opt::read_run_params(request.from);
      initial_origin = "--from " + request.from.string();
      run.from = request.from.string();
    }
  }
  if (!initial.empty()) run.file.space = opt::with_initial(run.file.space, initial, initial_origin);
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

}  // namespace kicklab::experiments
