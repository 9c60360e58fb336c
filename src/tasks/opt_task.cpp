// The optimization tasks by name (opt_task.hpp). A new task adds one line to the table.
#include "tasks/opt_task.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <map>

#include "tasks/drive_ball_task.hpp"
#include "tasks/go_to_target_task.hpp"
#include "tasks/kick_approach_task.hpp"
#include "tasks/kick_distance_task.hpp"
#include "tasks/leg_swing_task.hpp"

namespace kicklab::tasks {

namespace {

using TaskMaker = std::function<std::unique_ptr<OptimizationTask>(const opt::TaskFile&)>;

const std::map<std::string, TaskMaker>& registry() {
  static const std::map<std::string, TaskMaker> tasks = {
      {"drive-ball-to-goal", [](const opt::TaskFile& f) -> std::unique_ptr<OptimizationTask> { return make_drive_ball_task(f); }},
      {"go-to-target", [](const opt::TaskFile& f) -> std::unique_ptr<OptimizationTask> { return make_go_to_target_task(f); }},
      {"kick-approach", make_kick_approach_task},
      {"kick-distance", [](const opt::TaskFile& f) -> std::unique_ptr<OptimizationTask> { return make_kick_distance_task(f); }},
      {"leg-swing", make_leg_swing_task},
  };
  return tasks;
}

}  // namespace

std::string parameter_lines(const std::vector<std::string>& names, const std::vector<double>& x) {
  std::string text;
  for (std::size_t i = 0; i < std::min(names.size(), x.size()); ++i) text += fmt::format("{} = {:.17g}\n", names[i], x[i]);
  return text;
}

std::vector<std::string> optimization_task_names() {
  std::vector<std::string> names;
  for (const auto& [name, maker] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<OptimizationTask> make_optimization_task(const opt::TaskFile& file) {
  const auto it = registry().find(file.task);
  if (it == registry().end()) {
    std::string known;
    for (const std::string& n : optimization_task_names()) known += (known.empty() ? "" : ", ") + n;
    throw opt::OptError(file.path.string() + ": unknown task '" + file.task + "' (known: " + known + ")");
  }
  return it->second(file);
}

}  // namespace kicklab::tasks
