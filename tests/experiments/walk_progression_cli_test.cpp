// Issue 9's acceptance: `kicklab experiment walk-progression --quick --json` runs end to end through the
// binary (goToTarget, sprint with goToTarget's best held, positioning with both held, each a CMA-ES run,
// then every set timed from standstill, then a short game of each comparison), printing {"sets", "wall_s",
// "games"} with the four sets of type 0 and the two comparisons; each later
// stage starts from goToTarget's best and holds the earlier bests in its own task.toml; the learned sets are
// written as walk layers, and --install-dir writes them over a type's files keeping the keys not searched.
// Bad flags exit 2 with a message naming the flag.
#include <gtest/gtest.h>

#include <algorithm>

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <nlohmann/json.hpp>
#include <string>

#include "binary_command.hpp"
#include "run_command.hpp"
#include "shared_dir.hpp"
#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
using kicklab::testing::kicklab_binary;
using kicklab::testing::mpiexec;
using kicklab::testing::quoted;
using kicklab::testing::read_json;


TEST(WalkProgressionCli, QuickRunsEndToEnd) {
  const fs::path out = kicklab::testing::unique_temp_path("walk-progression");
  const fs::path install = kicklab::testing::unique_temp_path("walk-install");
  fs::remove_all(out);
  fs::remove_all(install);
  fs::create_directories(install / "type0");
  std::ofstream(install / "type0" / "initial.toml") << "max_step_size_x = 50.0\nfoot_separation = 101.5\n";
  const auto r = kicklab::testing::run_command(kicklab_binary() + " experiment walk-progression --quick --jobs 2 --json --out " +
                                               quoted(out.string()) + " --install-dir " + quoted(install.string()) +
                                               " --force-install --games 1 --half-time 2 --game-jobs 2");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.size(), 3u) << "exactly sets, wall_s and games: " << r.out;
  // The games: GoToTarget vs Initial, Final vs GoToTarget, one short game each, played.
  ASSERT_EQ(j["games"].size(), 2u) << r.out;
  EXPECT_EQ(j["games"][0]["left"], "goToTarget");
  EXPECT_EQ(j["games"][0]["right"], "initial");
  EXPECT_EQ(j["games"][1]["left"], "final");
  EXPECT_DOUBLE_EQ(j["games"][0]["paper_goal_diff_mean"].get<double>(), 8.82);
  for (const nlohmann::json& g : j["games"]) {
    EXPECT_EQ(g["games"], 1) << g.dump();
    EXPECT_EQ(g["failed"], 0) << g.dump();
  }
  // The agents differ only in their walk: Initial has the values before the progression, GoToTarget its set
  // (the stage's confirmed result).
  const toml::table before = toml::parse_file((out / "agents" / "initial" / "type0" / "initial.toml").string());
  const toml::table go = toml::parse_file((out / "agents" / "goToTarget" / "type0" / "initial.toml").string());
  const nlohmann::json go_search = read_json(out / "type0" / "goToTarget" / "search.json");
  EXPECT_DOUBLE_EQ(before["max_step_size_x"].value_or(0.0), go_search["initial"]["max_step_size_x"].get<double>());
  EXPECT_DOUBLE_EQ(go["max_step_size_x"].value_or(0.0),
                   read_json(out / "type0" / "goToTarget" / "confirmed.json")["params"]["max_step_size_x"].get<double>());
  EXPECT_TRUE(fs::exists(out / "agents" / "final" / "type0" / "positioning.toml"));
  EXPECT_FALSE(fs::exists(out / "agents" / "goToTarget" / "type0" / "sprint.toml"));
  const toml::table final_team = toml::parse_file((out / "teams" / "final.toml").string());
  EXPECT_EQ(final_team["walk_sets"].as_array()->size(), 3u);
  EXPECT_EQ(final_team["play"].value_or(std::string()), "dribble");
  EXPECT_TRUE(fs::exists(out / "games.csv"));
  ASSERT_EQ(j["sets"].size(), 4u) << r.out;
  const char* sets[] = {"initial", "goToTarget", "sprint", "positioning"};
  for (std::size_t i = 0; i < 4; ++i) {
    const nlohmann::json& s = j["sets"][i];
    EXPECT_EQ(s["set"], sets[i]);
    EXPECT_EQ(s["type"], 0);
    EXPECT_EQ(s["runs"], 2);
    ASSERT_TRUE(s["forward_10s_mps"].is_number()) << s.dump();
    EXPECT_GE(s["falls"].get<int>(), 0);
    EXPECT_LE(s["falls"].get<int>(), 2);
    if (i > 0) {
      EXPECT_EQ(s["stage"], sets[i]);
      EXPECT_GE(s["evaluations"].get<long>(), 4);  // one CMA-ES batch (its population) at least
    }
  }
  // The shipped base set walks forward from standstill (0.46 m/s over 10 s; 3 s include the start).
  EXPECT_GT(j["sets"][0]["forward_10s_mps"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["sets"][1]["paper_mps"].get<double>(), 0.64);
  EXPECT_DOUBLE_EQ(j["sets"][2]["paper_mps"].get<double>(), 0.71);
  EXPECT_DOUBLE_EQ(j["sets"][2]["target_mps"].get<double>(), 1.0);

  // Each stage's result is confirmed (--quick: its 2 best candidates on 1 fresh seed): the run's best is
  // among them, and the chosen one has the best mean.
  for (const char* stage : {"goToTarget", "sprint", "positioning"}) {
    const nlohmann::json summary = read_json(out / "type0" / stage / "summary.json");
    const nlohmann::json confirmed = read_json(out / "type0" / stage / "confirmed.json");
    ASSERT_EQ(confirmed["candidates"].size(), 2u) << stage;
    EXPECT_EQ(confirmed["trials"], 1) << stage;
    EXPECT_DOUBLE_EQ(confirmed["candidates"][0]["run_fitness"].get<double>(), summary["best_fitness"].get<double>())
        << stage;
    EXPECT_GE(confirmed["candidates"][0]["run_fitness"].get<double>(),
              confirmed["candidates"][1]["run_fitness"].get<double>()) << stage;
    double best_mean = -1e9;
    for (const nlohmann::json& c : confirmed["candidates"]) best_mean = std::max(best_mean, c["mean"].get<double>());
    EXPECT_DOUBLE_EQ(confirmed["fitness"].get<double>(), best_mean) << stage;
    EXPECT_EQ(confirmed["params"].size(), summary["params"].size()) << stage;
  }
  // The stages: sprint and positioning start from goToTarget's confirmed result and hold the earlier ones.
  const nlohmann::json t = read_json(out / "type0" / "goToTarget" / "confirmed.json");
  const nlohmann::json s = read_json(out / "type0" / "sprint" / "confirmed.json");
  const nlohmann::json sprint_search = read_json(out / "type0" / "sprint" / "search.json");
  // (sprint searches more than goToTarget learned: those start from the task file's values.)
  for (const auto& [name, value] : t["params"].items()) {
    ASSERT_TRUE(sprint_search["initial"].contains(name)) << name;
    EXPECT_DOUBLE_EQ(sprint_search["initial"][name].get<double>(), value.get<double>()) << name;
  }
  const toml::table sprint_task = toml::parse_file((out / "type0" / "sprint" / "task.toml").string());
  const toml::table held = toml::parse(sprint_task["settings"]["held_layers"]["initial"].value_or(std::string()));
  EXPECT_EQ(held.size(), t["params"].size());
  for (const auto& [name, value] : t["params"].items()) {
    EXPECT_DOUBLE_EQ(held[name].value_or(-1e9), value.get<double>()) << name;
  }
  const toml::table positioning_task = toml::parse_file((out / "type0" / "positioning" / "task.toml").string());
  const toml::table held_sprint =
      toml::parse(positioning_task["settings"]["held_layers"]["sprint"].value_or(std::string()));
  for (const auto& [name, value] : s["params"].items()) {
    EXPECT_DOUBLE_EQ(held_sprint[name].value_or(-1e9), value.get<double>()) << name;
  }
  EXPECT_EQ(positioning_task["settings"]["robot_type"].value_or(-1), 0);

  // The learned sets as layers, and installed over the type's files (the key not searched kept).
  for (const char* set : {"initial", "sprint", "positioning"}) {
    const fs::path layer = out / "walk" / "type0" / (std::string(set) + ".toml");
    ASSERT_TRUE(fs::exists(layer)) << layer;
    const toml::table l = toml::parse_file(layer.string());
    // Every parameter its stage searched.
    const char* stage = set == std::string("initial") ? "goToTarget" : set;
    EXPECT_EQ(l.size(), read_json(out / "type0" / stage / "confirmed.json")["params"].size()) << set;
    std::ifstream text_in(layer);
    const std::string text((std::istreambuf_iterator<char>(text_in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("walk-progression --quick"), std::string::npos) << text;  // the command that made it
    EXPECT_NE(text.find("stage " + std::string(set == std::string("initial") ? "goToTarget" : set)), std::string::npos)
        << text;
    EXPECT_TRUE(fs::exists(install / "type0" / (std::string(set) + ".toml"))) << set;
  }
  const toml::table installed = toml::parse_file((install / "type0" / "initial.toml").string());
  EXPECT_DOUBLE_EQ(installed["foot_separation"].value_or(0.0), 101.5);
  EXPECT_DOUBLE_EQ(installed["max_step_size_x"].value_or(0.0), t["params"]["max_step_size_x"].get<double>());
  std::ifstream csv(out / "sets.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("type,set,forward_10s_mps", 0), 0u) << header;
  const nlohmann::json results = read_json(out / "results.json");
  EXPECT_EQ(results["stages"].size(), 3u);
  // Every set's other walks were run (backward, left, right, two turns, random commands: 6 kinds x 2 runs).
  for (const nlohmann::json& set : j["sets"]) {
    EXPECT_EQ(set["other_runs"], 12) << set.dump();
    EXPECT_EQ(set["other_fell"].size(), set["other_falls"].get<std::size_t>()) << set.dump();
    if (set["set"] != "initial") {
      EXPECT_TRUE(set["installed"].get<bool>()) << "--force-install: " << set.dump();
    }
  }

  // Without --force-install a set is installed only when it fell nowhere (the folder is read back, timed
  // again with the same seeds).
  const fs::path strict = kicklab::testing::unique_temp_path("walk-install-strict");
  fs::remove_all(strict);
  const auto again = kicklab::testing::run_command(kicklab_binary() + " experiment walk-progression --quick --jobs 2 --json --out " +
                                                   quoted(out.string()) + " --install-dir " + quoted(strict.string()));
  ASSERT_EQ(again.status, 0) << again.out;
  const nlohmann::json k = nlohmann::json::parse(again.out);
  ASSERT_EQ(k["sets"].size(), 4u) << again.out;
  for (const nlohmann::json& set : k["sets"]) {
    if (set["set"] == "initial") continue;
    const bool clean = set["falls"].get<int>() + set["other_falls"].get<int>() == 0;
    const std::string file = set["set"] == "goToTarget" ? "initial" : set["set"].get<std::string>();
    EXPECT_EQ(set["installed"].get<bool>(), clean) << set.dump();
    EXPECT_EQ(fs::exists(strict / "type0" / (file + ".toml")), clean) << set.dump();
  }
  fs::remove_all(strict);

  // A damaged history is named, with the line, when a new confirmation reads it.
  const fs::path history = out / "type0" / "goToTarget" / "history.jsonl";
  std::string text;
  {
    std::ifstream in(history);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::ofstream(history) << "{\"id\": 0, \"fitness\": \n" << text.substr(text.find('\n') + 1);
  const auto damaged = kicklab::testing::run_command(kicklab_binary() + " experiment walk-progression --quick --confirm 3 --out " +
                                                     quoted(out.string()) + " 2>&1");
  EXPECT_NE(damaged.status, 0) << damaged.out;
  EXPECT_NE(damaged.out.find("history.jsonl"), std::string::npos) << damaged.out;
  fs::remove_all(out);
  fs::remove_all(install);
}

// Under mpirun rank 0 runs the experiment and ranks 1 and 2 every stage's trials: each job carries its
// stage's task (the context), so the same workers serve goToTarget, sprint and positioning in turn.
TEST(WalkProgressionCli, QuickRunsUnderMpi) {
  if (mpiexec().empty() || !fs::exists(mpiexec())) GTEST_SKIP() << "no mpiexec";
  const fs::path out = kicklab::testing::unique_temp_path("walk-progression-mpi");
  fs::remove_all(out);
  const auto r = kicklab::testing::run_command(
      "timeout 300 " + quoted(mpiexec()) + " --allow-run-as-root --oversubscribe --enable-recovery -np 3 " + kicklab_binary() +
      " experiment walk-progression --quick --json --out " + quoted(out.string()));
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["sets"].size(), 4u) << r.out;
  for (const nlohmann::json& s : j["sets"]) EXPECT_TRUE(s["forward_10s_mps"].is_number()) << s.dump();
  EXPECT_EQ(read_json(out / "results.json")["jobs"], 2);
  for (const char* stage : {"goToTarget", "sprint", "positioning"}) {
    std::ifstream history(out / "type0" / stage / "history.jsonl");
    std::set<int> workers;
    long lines = 0;
    for (std::string line; std::getline(history, line); ++lines) {
      const nlohmann::json evaluation = nlohmann::json::parse(line);
      for (const nlohmann::json& t : evaluation["trials"]) workers.insert(t["worker"].get<int>());
    }
    EXPECT_GE(lines, 4) << stage;
    EXPECT_TRUE(workers.count(1) == 1 || workers.count(2) == 1) << stage << ": trials on the worker ranks";
    EXPECT_EQ(workers.count(0), 0u) << stage;
  }
  fs::remove_all(out);
}

TEST(WalkProgressionCli, BadFlagsExitTwoNamingThem) {
  const auto budget = kicklab::testing::run_command(kicklab_binary() + " experiment walk-progression --budget 3x 2>&1");
  EXPECT_EQ(budget.status, 2) << budget.out;
  EXPECT_NE(budget.out.find("--budget 3x"), std::string::npos) << budget.out;
  const auto zero = kicklab::testing::run_command(kicklab_binary() + " experiment walk-progression --iterations 0 2>&1");
  EXPECT_EQ(zero.status, 2) << zero.out;
  EXPECT_NE(zero.out.find("--iterations 0 needs a --budget"), std::string::npos) << zero.out;
  const auto type = kicklab::testing::run_command(kicklab_binary() + " experiment walk-progression --type 7 2>&1");
  EXPECT_NE(type.status, 0) << type.out;
  EXPECT_NE(type.out.find("--type"), std::string::npos) << type.out;
  const auto confirm =
      kicklab::testing::run_command(kicklab_binary() + " experiment walk-progression --confirm-trials 0 2>&1");
  EXPECT_NE(confirm.status, 0) << confirm.out;
  EXPECT_NE(confirm.out.find("--confirm-trials"), std::string::npos) << confirm.out;
}

}  // namespace
