#pragma once
// A task file (data/opt/tasks/<name>.toml) says what is optimized and how:
//
//   task = "arm-swing"        # the scenario, by its name in the tasks registry (src/tasks/opt_tasks.hpp)
//   trials = 3                # trials per candidate (Jouandeau & Hugel's k)
//   optimizer = "cmaes"       # the default optimizer; `kicklab optimize --optimizer` overrides it
//   [settings]                # the task's own keys (robot type, durations...), checked by the task
//   robot_type = 0
//   [optimizer_settings.cmaes]   # per optimizer, checked by it (unknown key = error)
//   sigma0 = 0.3
//   [optimizer_settings.clop]
//   [optimizer_settings.evolution]
//   [subsets]                 # optional: named subsets of the parameters that one run searches (Jouandeau
//   C1 = ["angT0", "angT1"]   # & Hugel's classes, UT's 14 of about 40), the others held at `initial`;
//   subset = "C1"             # optional: the subset searched by default (none: every parameter)
//   [[parameter]]             # the search space, in order
//   name = "shoulder_pitch_deg"
//   min = -120.0
//   max = 0.0
//   initial = -90.0
//
// Every key is checked: an unknown or missing one is an OptError naming the file and the key.
#include <filesystem>
#include <map>
#include <string>
#include <vector>
#include <toml++/toml.h>

#include "opt/space.hpp"

namespace kicklab::opt {

struct TaskFile {
  std::filesystem::path path;
  std::string task;
  int trials = 1;
  std::string optimizer;
  SearchSpace space;
  toml::table settings;            // [settings]
  toml::table optimizer_settings;  // [optimizer_settings]: one sub-table per optimizer name
  // [subsets]: name -> parameter names (each in `space`, none twice; checked); `subset` the default ("").
  std::map<std::string, std::vector<std::string>> subsets;
  std::string subset;
};

// Throws OptError naming the file (and line when the TOML does not parse) and the bad key.
TaskFile load_task_file(const std::filesystem::path& path);
// The same from text (tests); `origin` names it in messages.
TaskFile parse_task_file(const std::string& text, const std::string& origin);

}  // namespace kicklab::opt
