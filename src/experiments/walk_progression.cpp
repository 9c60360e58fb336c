#include "experiments/walk_progression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "agent/motion/walk/walk_sets.hpp"
#include "experiments/task_run.hpp"
#include "opt/run/run_folder.hpp"
#include "tasks/opt_task.hpp"
#include "tasks/walk_speed.hpp"

namespace kicklab::experiments {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The paper's figures (section 4.2): goToTarget 0.64 m/s, sprint 0.71 m/s over ten seconds from standstill.
constexpr double kPaperGoToTarget = 0.64;
constexpr double kPaperSprint = 0.71;
// Issue 9's targets for the sprint set.
constexpr double kSprintTargetType0 = 1.0;
constexpr double kSprintTargetOthers = 0.8;
// Timing seeds: apart from the optimizations' trial seeds, the same for every set.
constexpr std::uint64_t kTimingSeedSalt = 0x7717'5eed'0000ULL;

const double kNaN = std::nan("");

fs::path stage_task_file(const WalkStage& s) { return tasks_folder() / s.task_file; }

std::string type_dir(int type) { return "type" + std::to_string(type); }

// The type's values of `set` (release names and units, as its data/params/walk files layer them) for the
// space's parameters, clamped into the task's ranges: the first stage's initial values.
std::map<std::string, double> type_set_values(int type, const std::string& set, const opt::SearchSpace& space) {
  std::map<std::string, double> all;
  try {
    for (const fs::path& file : agent::walk::walk_set_files(set, type)) {
      const toml::table t = toml::parse_file(file.string());
      for (const auto& [key, node] : t) {
        if (const auto v = node.value<double>()) all[std::string(key.str())] = *v;
      }
    }
  } catch (const agent::walk::WalkParamsError& e) {
    throw opt::OptError(std::string("walk-progression: ") + e.what());
  } catch (const toml::parse_error& e) {
    throw opt::OptError("walk-progression: " + std::string(e.source().path ? *e.source().path : "") + ": " +
                        std::string(e.description()));
  }
  std::map<std::string, double> values;
  for (const opt::Parameter& p : space.parameters()) {
    const auto it = all.find(p.name);
    if (it != all.end()) values[p.name] = std::clamp(it->second, p.min, p.max);
  }
  return values;
}

// {set = "layer text", ...} as a TOML inline table.
std::string inline_layers(const std::map<std::string, std::string>& layers) {
  std::string out = "{ ";
  bool first = true;
  for (const auto& [set, text] : layers) {
    out += (first ? "" : ", ") + set + " = " + toml_string(text);
    first = false;
  }
  return out + " }";
}

std::string number(double v, const char* format = "{:.3f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : "-";
}

nlohmann::json maybe(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

struct LearnedSet {
  const WalkStage* stage = nullptr;
  std::string layer;  // "name = value" lines
  StageOutcome outcome;
  fs::path folder;    // the stage's run folder
};

// The command that ran a stage: the first line of its command.txt (a continued experiment's own command
// line is not what made a stage it read back), else this run's.
std::string stage_command(const WalkProgressionOptions& o, const LearnedSet& l) {
  std::ifstream in(l.folder / "command.txt");
  std::string line;
  if (std::getline(in, line) && !line.empty()) return line;
  return o.command_line;
}

std::string learned_header(const WalkProgressionOptions& o, int type, const LearnedSet& l, const WalkSetRow* row) {
  std::string h = fmt::format(
      "# The '{}' walk set of robot type {}, learned by the {} stage of `kicklab experiment walk-progression`\n"
      "# (paper 001 section 4.2; src/experiments/walk_progression.hpp) on {}:\n#   {}\n"
      "# best fitness {} after {} candidates of {} trials ({}).\n",
      l.stage->set, type, l.stage->name, opt::run_folder::timestamp(), stage_command(o, l), number(l.outcome.best_fitness),
      l.outcome.evaluations, l.outcome.trials, l.outcome.stopped);
  if (l.outcome.confirmed) {
    h += fmt::format("# This is candidate {}: the best mean, {} ({} of {} trials without a fall), of the run's best {}\n"
                     "# evaluated again on fresh seeds (confirmed.json).\n",
                     l.outcome.confirmed_id, number(l.outcome.confirmed_fitness), l.outcome.confirmed_successes,
                     o.confirm_trials, o.confirm_candidates);
  }
  if (row != nullptr) {
    h += fmt::format("# Forward over {:g} s from standstill: {} m/s (min {}, max {}), {} falls in {} runs.\n",
                     o.speed_window_s, number(row->forward_10s_mps), number(row->min_mps), number(row->max_mps),
                     row->falls, row->runs);
    h += fmt::format("# Backward, sideways, turning and random commands: {} falls in {} runs.\n", row->other_falls,
                     row->other_runs);
  }
  return h;
}

WalkSetRow timed_row(const WalkProgressionOptions& o, int type, const std::string& name, const std::string& walk_set,
                     const std::map<std::string, std::string>& layers) {
  tasks::ForwardSpeedConfig c;
  c.robot_type = type;
  c.set = walk_set;
  c.walk_set_layers = layers;
  c.window_s = o.speed_window_s;
  c.runs = o.speed_runs;
  c.seed = o.seed ^ kTimingSeedSalt;
  tasks::ForwardSpeed f;
  tasks::WalkRobustness w;
  try {
    f = tasks::forward_from_standstill(c);
    w = tasks::walk_robustness(c);
  } catch (const std::exception& e) {
    throw opt::OptError(fmt::format("walk-progression: timing type {} set {}: {}", type, name, e.what()));
  }
  WalkSetRow r;
  r.set = name;
  r.type = type;
  r.forward_10s_mps = f.mean_mps;
  r.min_mps = f.min_mps;
  r.max_mps = f.max_mps;
  r.falls = f.falls;
  r.runs = f.runs;
  r.other_falls = w.falls;
  r.other_runs = w.runs;
  r.other_fell = w.fell;
  r.paper_mps = name == "goToTarget" ? kPaperGoToTarget : name == "sprint" ? kPaperSprint : kNaN;
  r.target_mps = name == "sprint" ? (type == 0 ? kSprintTargetType0 : kSprintTargetOthers) : kNaN;
  r.best_fitness = kNaN;
  return r;
}

// The paper's games (section 4.2, 100 games each): GoToTarget beat Initial by 8.82 goals (standard error
// 0.11), Final beat GoToTarget by 0.24 (0.08).
struct PaperGames {
  const char* left;
  const char* right;
  double mean, se;
};
constexpr PaperGames kPaperGames[] = {{"goToTarget", "initial", 8.82, 0.11}, {"final", "goToTarget", 0.24, 0.08}};

// The three agents' walk layers and team files, from the progression's stages.
void write_agents(const fs::path& folder, const std::vector<int>& types,
                  const std::map<int, std::vector<LearnedSet>>& learned) {
  const std::string dribble = opt::run_folder::read_text(fs::path(KICKLAB_DATA_DIR) / "teams" / "dribble.toml");
  struct Agent {
    const char* name;
    std::vector<std::string> sets;
  };
  const Agent agents[] = {{"initial", {"initial"}}, {"goToTarget", {"initial"}},
                          {"final", {"initial", "sprint", "positioning"}}};
  for (const Agent& a : agents) {
    for (const int type : types) {
      const fs::path dir = folder / "agents" / a.name / type_dir(type);
      fs::create_directories(dir);
      for (const LearnedSet& l : learned.at(type)) {
        std::string layer;
        if (std::string(a.name) == "initial") {
          // The walk before the progression: goToTarget's starting values of the base set.
          if (std::string(l.stage->set) != "initial") continue;
          const nlohmann::json search = opt::run_folder::read_json(l.folder / "search.json");
          std::vector<std::string> names;
          std::vector<double> values;
          for (const auto& [name, v] : search.at("initial").items()) {
            names.push_back(name);
            values.push_back(v.get<double>());
          }
          layer = "# The base set before the walk progression (its goToTarget stage's initial values)\n" +
                  tasks::parameter_lines(names, values);
        } else if (std::string(a.name) == "goToTarget") {
          if (std::string(l.stage->set) != "initial") continue;
          layer = "# The goToTarget stage's best\n" + l.layer;
        } else {
          layer = fmt::format("# The {} stage's best\n", l.stage->name) + l.layer;
        }
        opt::run_folder::write_atomically(dir / (std::string(l.stage->set) + ".toml"), layer);
      }
    }
    std::string sets;
    for (const std::string& set : a.sets) sets += (sets.empty() ? "" : ", ") + toml_string(set);
    const std::string team =
        fmt::format("# The {} agent of `kicklab experiment walk-progression`'s games: data/teams/dribble.toml with\n"
                    "# the walk of ../agents/{}\n",
                    a.name, a.name) +
        replace_top_level(dribble, "data/teams/dribble.toml",
                          {{"walk_sets", "[" + sets + "]"}, {"walk_layers", toml_string("../agents/" + std::string(a.name))}});
    fs::create_directories(folder / "teams");
    opt::run_folder::write_atomically(folder / "teams" / (std::string(a.name) + ".toml"), team);
  }
}

GameComparison play_games(const WalkProgressionOptions& o, const fs::path& folder, const PaperGames& p) {
  ComparisonRequest q;
  q.left = p.left;
  q.right = p.right;
  q.left_team = folder / "teams" / (std::string(p.left) + ".toml");
  q.right_team = folder / "teams" / (std::string(p.right) + ".toml");
  q.paper_mean = p.mean;
  q.paper_se = p.se;
  q.games = o.games;
  q.jobs = o.game_jobs;
  q.first_seed = o.seed;
  q.half_time_s = o.half_time_s;
  q.executable = o.executable;
  q.progress = o.progress;
  return play_comparison(q);
}

}  // namespace

const std::vector<WalkStage>& walk_stages() {
  static const std::vector<WalkStage> stages{{"goToTarget", "go_to_target.toml", "initial", nullptr},
                                             {"sprint", "sprint.toml", "sprint", "goToTarget"},
                                             {"positioning", "drive_ball_to_goal.toml", "positioning", "goToTarget"}};
  return stages;
}

std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += fmt::format("\\u{:04X}", c);
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string learned_set_file(const std::string& header, const std::string& layer, const std::string& previous,
                             const std::string& origin) {
  std::string out = header + layer;
  if (previous.empty()) return out;
  toml::table old;
  try {
    old = toml::parse(previous, origin);
  } catch (const toml::parse_error& e) {
    throw opt::OptError(origin + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  const toml::table learned = toml::parse(layer, std::string("learned layer"));
  std::string kept;
  for (const auto& [key, node] : old) {
    if (learned.contains(key.str())) continue;
    std::ostringstream value;
    node.visit([&value](const auto& v) { value << v; });
    kept += fmt::format("{} = {}\n", key.str(), value.str());
  }
  if (!kept.empty()) out += "# Not searched, kept from the file this replaced:\n" + kept;
  return out;
}

void check_walk_progression_tasks(const WalkProgressionOptions& o) {
  static const std::map<std::string, std::string> expected_task{{"goToTarget", "go-to-target"},
                                                                {"sprint", "go-to-target"},
                                                                {"positioning", "drive-ball-to-goal"}};
  for (const WalkStage& s : walk_stages()) {
    const fs::path file = stage_task_file(s);
    if (!fs::is_regular_file(file)) throw opt::OptError(file.string() + ": no such task file (stage " + s.name + ")");
    const opt::TaskFile t = opt::load_task_file(file);
    if (t.task != expected_task.at(s.name)) {
      throw opt::OptError(file.string() + ": task '" + t.task + "', not " + expected_task.at(s.name) + " (stage " +
                          s.name + ")");
    }
    const toml::node* learned = t.settings.get("learned_set");
    if (learned == nullptr || learned->value<std::string>() != std::string(s.set)) {
      throw opt::OptError(file.string() + ": settings.learned_set must be '" + s.set + "' for the " + s.name +
                          " stage");
    }
  }
  for (const int type : o.types) {
    if (type < 0 || type > 4) throw opt::OptError(fmt::format("walk-progression: robot type {} is not 0..4", type));
  }
  if (o.types.empty()) throw opt::OptError("walk-progression: no robot type");
  if (o.speed_runs < 1) throw opt::OptError("walk-progression: at least one timing run per set");
}

WalkProgressionResult run_walk_progression(const WalkProgressionOptions& o, const std::atomic<bool>& stop) {
  const Clock::time_point start = Clock::now();
  const auto elapsed = [&start] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  check_walk_progression_tasks(o);
  WalkProgressionResult result;
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  result.folder = o.out.empty() ? fs::path("runs") / fmt::format("walk-progression-{}-s{}",
                                                                 opt::run_folder::timestamp(), o.seed)
                                : o.out;
  std::error_code ec;
  fs::create_directories(result.folder, ec);
  if (ec) throw opt::OptError(result.folder.string() + ": cannot create (" + ec.message() + ")");
  std::ofstream(result.folder / "command.txt", std::ios::app) << o.command_line << "\n";

  const std::vector<WalkStage>& stages = walk_stages();
  const std::size_t total_stages = stages.size() * o.types.size();
  std::size_t done_stages = 0;
  nlohmann::json stage_records = nlohmann::json::array();
  std::map<int, std::vector<LearnedSet>> learned_by_type;
  for (const int type : o.types) {
    std::vector<LearnedSet>& learned = learned_by_type[type];
    std::map<std::string, std::string> layers;  // set -> the best layer of the stage that learned it
    for (const WalkStage& s : stages) {
      const fs::path task_file = stage_task_file(s);
      std::vector<std::pair<std::string, std::string>> settings{{"robot_type", std::to_string(type)}};
      if (!layers.empty()) settings.emplace_back("held_layers", inline_layers(layers));
      StageRequest stage;
      stage.folder = result.folder / type_dir(type) / s.name;
      stage.request.task_file = task_file;
      stage.request.task_text =
          replace_in_table(opt::run_folder::read_text(task_file), task_file.string(), "settings", settings);
      stage.request.seed = o.seed;
      stage.request.trials = o.trials;
      if (s.from != nullptr) {
        const fs::path from = result.folder / type_dir(type) / s.from;
        stage.request.from = o.confirm_candidates > 0 ? confirmed_file(from) : from;
      } else {
        stage.request.initial = type_set_values(type, s.set, opt::load_task_file(task_file).space);
        stage.request.initial_origin = fmt::format("robot type {}'s '{}' walk set", type, s.set);
      }
      stage.max_evaluations = o.iterations;
      if (o.budget_s > 0.0) {
        // What is left of the budget, shared by the stages still to run (a stage that ends early leaves its
        // time to the next ones).
        const double left = o.budget_s - elapsed();
        stage.budget_s = std::max(1.0, left / static_cast<double>(total_stages - done_stages));
      }
      stage.jobs = jobs;
      stage.label = fmt::format("type {} {}", type, s.name);
      stage.command_line = o.command_line + fmt::format("  # type {} stage {}", type, s.name);
      stage.progress = o.progress;
      stage.evaluator = o.evaluator;
      stage.set_context = o.set_context;
      stage.confirm_candidates = o.confirm_candidates;
      stage.confirm_trials = o.confirm_trials;
      LearnedSet l;
      l.stage = &s;
      l.folder = stage.folder;
      l.outcome = run_stage(stage, stop);
      if (l.outcome.interrupted) {
        result.interrupted = true;
        result.wall_s = elapsed();
        return result;
      }
      std::vector<std::string> names = l.outcome.file.space.names();
      std::vector<double> values;
      for (const std::string& n : names) values.push_back(l.outcome.params.at(n));
      l.layer = tasks::parameter_lines(names, values);
      layers[s.set] = l.layer;
      stage_records.push_back({{"type", type},
                               {"stage", s.name},
                               {"set", s.set},
                               {"folder", stage.folder.string()},
                               {"best_fitness", maybe(l.outcome.best_fitness)},
                               {"evaluations", l.outcome.evaluations},
                               {"trials", l.outcome.trials},
                               {"stopped", l.outcome.stopped},
                               {"confirmed_fitness", l.outcome.confirmed ? maybe(l.outcome.confirmed_fitness) : nlohmann::json()},
                               {"confirmed_successes", l.outcome.confirmed_successes},
                               {"confirm_trials", o.confirm_trials}});
      learned.push_back(std::move(l));
      ++done_stages;
    }
  }

  // Timing: the base set as the data has it, then each learned set with the layers of its stage and those
  // before it (the agent that stage made).
  std::map<std::pair<int, std::string>, std::size_t> row_of;
  for (const int type : o.types) {
    result.rows.push_back(timed_row(o, type, "initial", "initial", {}));
    std::map<std::string, std::string> layers;
    for (const LearnedSet& l : learned_by_type[type]) {
      layers[l.stage->set] = l.layer;
      WalkSetRow row = timed_row(o, type, l.stage->name, l.stage->set, layers);
      row.stage = l.stage->name;
      row.best_fitness = l.outcome.best_fitness;
      row.evaluations = l.outcome.evaluations;
      row_of[{type, l.stage->name}] = result.rows.size();
      result.rows.push_back(row);
    }
  }

  // The learned sets: in the experiment folder, and with `install` in the data.
  const fs::path install_dir = o.install_dir.empty() ? agent::walk::walk_params_dir() : o.install_dir;
  for (const int type : o.types) {
    for (const LearnedSet& l : learned_by_type[type]) {
      WalkSetRow& row = result.rows[row_of.at({type, l.stage->name})];
      const std::string header = learned_header(o, type, l, &row);
      const fs::path own = result.folder / "walk" / type_dir(type) / (std::string(l.stage->set) + ".toml");
      fs::create_directories(own.parent_path(), ec);
      opt::run_folder::write_atomically(own, learned_set_file(header, l.layer, "", own.string()));
      if (o.install && !o.force_install && row.falls + row.other_falls > 0) {
        // The agent walks every way with its sets: a fast set that falls would cost more than it gains.
        std::map<std::string, int> by_kind;  // "turn left" -> falls ("turn left seed N" in other_fell)
        for (const std::string& f : row.other_fell) ++by_kind[f.substr(0, f.find(" seed "))];
        std::string where;
        for (const auto& [kind, n] : by_kind) where += fmt::format("{}{} {}", where.empty() ? "" : ", ", kind, n);
        fmt::print(stderr,
                   "walk-progression: not installing type {} set '{}': it fell in {} of {} timing runs and {} of "
                   "{} other walks{}{} (--force-install installs it anyway; it is in {})\n",
                   type, l.stage->set, row.falls, row.runs, row.other_falls, row.other_runs, where.empty() ? "" : ": ",
                   where, own.string());
      } else if (o.install) {
        row.installed = true;
        const fs::path target = install_dir / type_dir(type) / (std::string(l.stage->set) + ".toml");
        fs::create_directories(target.parent_path(), ec);
        if (ec) throw opt::OptError(target.parent_path().string() + ": cannot create (" + ec.message() + ")");
        const std::string previous = fs::exists(target) ? opt::run_folder::read_text(target) : "";
        opt::run_folder::write_atomically(target, learned_set_file(header, l.layer, previous, target.string()));
        result.installed.push_back(target);
      }
    }
  }
  if (o.games > 0) {
    write_agents(result.folder, o.types, learned_by_type);
    for (const PaperGames& p : kPaperGames) {
      if (stop.load()) break;
      result.games.push_back(play_games(o, result.folder, p));
    }
    opt::run_folder::write_atomically(result.folder / "games.csv", game_comparisons_csv(result.games));
  }
  result.wall_s = elapsed();
  opt::run_folder::write_atomically(result.folder / "sets.csv", walk_sets_csv(result.rows));
  nlohmann::json j = walk_sets_json(result.rows, result.wall_s);
  if (o.games > 0) j["games"] = game_comparisons_json(result.games);
  j["stages"] = stage_records;
  j["seed"] = o.seed;
  j["jobs"] = o.evaluator != nullptr ? o.evaluator->workers() : jobs;
  j["iterations"] = o.iterations;
  j["confirm_candidates"] = o.confirm_candidates;
  j["confirm_trials"] = o.confirm_trials;
  j["budget_s"] = o.budget_s;
  j["speed_runs"] = o.speed_runs;
  j["speed_window_s"] = o.speed_window_s;
  j["command"] = o.command_line;
  nlohmann::json installed = nlohmann::json::array();
  for (const fs::path& f : result.installed) installed.push_back(f.string());
  j["installed"] = installed;
  opt::run_folder::write_atomically(result.folder / "results.json", j.dump(2) + "\n");
  return result;
}

std::string format_walk_sets(const std::vector<WalkSetRow>& rows) {
  std::string out =
      "walk progression: forward speed over 10 s from standstill [m/s] (kicklab | UT Austin Villa 2011)\n";
  out += fmt::format("{:>4} {:<12} {:>7} {:>6} {:>6} {:>6} {:>7} {:>7} {:>9} {:>6} | {:>6}\n", "type", "set", "fwd10",
                     "min", "max", "falls", "other", "target", "fitness", "evals", "paper");
  for (const WalkSetRow& r : rows) {
    out += fmt::format("{:>4} {:<12} {:>7} {:>6} {:>6} {:>3}/{:<2} {:>3}/{:<3} {:>7} {:>9} {:>6} | {:>6}\n", r.type,
                       r.set, number(r.forward_10s_mps), number(r.min_mps), number(r.max_mps), r.falls, r.runs,
                       r.other_falls, r.other_runs, number(r.target_mps, "{:.2f}"), number(r.best_fitness, "{:.2f}"),
                       r.evaluations, number(r.paper_mps, "{:.2f}"));
  }
  return out;
}

std::string walk_sets_csv(const std::vector<WalkSetRow>& rows) {
  std::string csv = "type,set,forward_10s_mps,min_mps,max_mps,falls,runs,other_falls,other_runs,target_mps,stage,"
                    "best_fitness,evaluations,paper_mps\n";
  const auto cell = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); };
  for (const WalkSetRow& r : rows) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.type, r.set, cell(r.forward_10s_mps),
                       cell(r.min_mps), cell(r.max_mps), r.falls, r.runs, r.other_falls, r.other_runs,
                       cell(r.target_mps), r.stage, cell(r.best_fitness), r.evaluations, cell(r.paper_mps));
  }
  return csv;
}

nlohmann::json walk_sets_json(const std::vector<WalkSetRow>& rows, double wall_s) {
  nlohmann::json sets = nlohmann::json::array();
  for (const WalkSetRow& r : rows) {
    sets.push_back({{"set", r.set},
                    {"type", r.type},
                    {"forward_10s_mps", maybe(r.forward_10s_mps)},
                    {"min_mps", maybe(r.min_mps)},
                    {"max_mps", maybe(r.max_mps)},
                    {"falls", r.falls},
                    {"runs", r.runs},
                    {"other_falls", r.other_falls},
                    {"other_runs", r.other_runs},
                    {"other_fell", r.other_fell},
                    {"installed", r.installed},
                    {"target_mps", maybe(r.target_mps)},
                    {"paper_mps", maybe(r.paper_mps)},
                    {"stage", r.stage},
                    {"best_fitness", maybe(r.best_fitness)},
                    {"evaluations", r.evaluations}});
  }
  return {{"sets", sets}, {"wall_s", wall_s}};
}

}  // namespace kicklab::experiments
