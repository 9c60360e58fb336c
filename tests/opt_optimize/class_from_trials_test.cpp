// `kicklab optimize` with issue 8's flags, on the leg-swing example task given [subsets] (a copy of its task
// file): --class searches only its parameters (the history's x, the held ones in "fixed"), --from carries a
// previous run's best into the initial values, --trials changes the trials per evaluation, --iterations and
// --method are the aliases, a task by name resolves to its file, and --resume keeps the class and trials.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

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


std::string leg_swing_text() {
  std::ifstream in(kicklab::testing::source_dir() / "data/opt/tasks/leg_swing.toml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The leg-swing task file with two one-parameter classes (tables go after the top-level keys: appended
// [subsets] is a table of its own, `subset` must be top-level and is left out).
std::string task_with_subsets() {
  return leg_swing_text() + "\n[subsets]\nswing = [\"swing_scale\"]\nforward = [\"forward_deg\"]\n";
}

std::vector<nlohmann::json> history(const fs::path& run) {
  std::ifstream in(run / "history.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

struct RunFolder {
  fs::path path;
  explicit RunFolder(const std::string& name) : path(kicklab::testing::unique_temp_path(name)) { fs::remove_all(path); }
  ~RunFolder() { fs::remove_all(path); }
};

nlohmann::json optimize(const std::string& args, const fs::path& run) {
  const auto r = kicklab::testing::run_command(kicklab_binary() + " optimize " + args + " --jobs 2 --json --out " +
                                               quoted(run.string()) + " 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "not JSON: " << r.out;
    return {};
  }
}

TEST(OptimizeClass, SearchesOnlyItsParametersWithTheGivenTrials) {
  const kicklab::testing::TempFile task("subsets-task.toml", task_with_subsets());
  RunFolder run("class-forward");
  // CMA-ES in 1-D asks 4 candidates a generation.
  const nlohmann::json j = optimize(quoted(task.path().string()) + " --class forward --method cmaes --iterations 4 "
                                    "--trials 2",
                                    run.path);
  EXPECT_EQ(j["evaluations"].get<long>(), 4);
  EXPECT_EQ(j["class"], "forward");
  EXPECT_EQ(j["trials"].get<int>(), 2);
  const auto lines = history(run.path);
  ASSERT_EQ(lines.size(), 4u);
  std::set<double> forward;
  for (const auto& l : lines) {
    ASSERT_EQ(l["x"].size(), 1u) << l.dump();
    ASSERT_TRUE(l["x"].contains("forward_deg")) << l.dump();
    forward.insert(l["x"]["forward_deg"].get<double>());
    EXPECT_EQ(l["fixed"], nlohmann::json({{"swing_scale", 1.0}})) << l.dump();
    EXPECT_EQ(l["trials"].size(), 2u) << "--trials 2: " << l.dump();
  }
  EXPECT_GE(forward.size(), 3u) << "the searched parameter varies";
  const nlohmann::json summary = read_json(run.path / "summary.json");
  EXPECT_EQ(summary["searched"], nlohmann::json::array({"forward_deg"}));
  EXPECT_EQ(summary["params"]["swing_scale"].get<double>(), 1.0);
  EXPECT_EQ(summary["params"]["forward_deg"], summary["best"]["forward_deg"]);
  // The run's task.toml says the trials it used (so the folder is a task file of its own), search.json the class.
  const nlohmann::json search = read_json(run.path / "search.json");
  EXPECT_EQ(search["subset"], "forward");
  EXPECT_EQ(search["trials"].get<int>(), 2);
  std::ifstream copy(run.path / "task.toml");
  std::string text((std::istreambuf_iterator<char>(copy)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("trials = 2\n"), std::string::npos) << text;

  // --resume keeps the class and the trials, and --iterations goes on to 8.
  const auto r = kicklab::testing::run_command(kicklab_binary() + " optimize --resume " + quoted(run.path.string()) +
                                               " --jobs 2 --iterations 8 --json 2>&1");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto resumed = history(run.path);
  ASSERT_EQ(resumed.size(), 8u);
  for (const auto& l : resumed) {
    EXPECT_EQ(l["x"].size(), 1u);
    EXPECT_EQ(l["trials"].size(), 2u);
  }
  // kicklab plot reads a class's run (one searched parameter: the fitness plot only).
  const auto plot = kicklab::testing::run_command(kicklab_binary() + " plot " + quoted(run.path.string()) + " 2>&1");
  EXPECT_EQ(plot.status, 0) << plot.out;
  EXPECT_TRUE(fs::exists(run.path / "plots" / "fitness.png"));
}

TEST(OptimizeClass, FromCarriesAPreviousRunsBest) {
  const kicklab::testing::TempFile task("from-task.toml", task_with_subsets());
  RunFolder first("from-first"), second("from-second");
  const nlohmann::json a =
      optimize(quoted(task.path().string()) + " --class forward --method cmaes --iterations 4 --trials 1", first.path);
  const double forward = a["best"]["forward_deg"].get<double>();
  // The second class starts where the first ended: forward_deg held at the first run's best, swing_scale
  // searched from its initial value (held at it in the first run, so still the file's).
  const nlohmann::json b = optimize(quoted(task.path().string()) + " --class swing --method cmaes --iterations 4 "
                                    "--trials 1 --from " + quoted(first.path.string()),
                                    second.path);
  for (const auto& l : history(second.path)) {
    ASSERT_EQ(l["x"].size(), 1u);
    EXPECT_TRUE(l["x"].contains("swing_scale"));
    EXPECT_EQ(l["fixed"]["forward_deg"].get<double>(), forward) << l.dump();
  }
  EXPECT_EQ(b["params"]["forward_deg"].get<double>(), forward);
  const nlohmann::json search = read_json(second.path / "search.json");
  EXPECT_EQ(search["initial"]["forward_deg"].get<double>(), forward);
  EXPECT_EQ(search["initial"]["swing_scale"].get<double>(), 1.0);
  // --from a summary.json file works the same.
  RunFolder third("from-summary");
  const nlohmann::json c = optimize(quoted(task.path().string()) + " --class swing --method cmaes --iterations 4 "
                                    "--trials 1 --from " + quoted((first.path / "summary.json").string()),
                                    third.path);
  EXPECT_EQ(c["params"]["forward_deg"].get<double>(), forward);
}

TEST(OptimizeClass, TaskByNameAndErrorsNameWhatAndWhere) {
  RunFolder run("by-name");
  const nlohmann::json j = optimize("leg-swing --method cmaes --iterations 2 --trials 1", run.path);
  // Stopped at the end of the batch that reaches 2: one CMA-ES generation of the 2-D task (6 candidates).
  EXPECT_EQ(j["evaluations"].get<long>(), 6);
  EXPECT_EQ(j["best"].size(), 2u);
  const kicklab::testing::TempFile task("bad-class-task.toml", task_with_subsets());
  struct Case {
    std::string args;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases = {
      {quoted(task.path().string()) + " --class C9", {"C9", task.path().string(), "forward", "swing"}},
      {"no-such-task", {"no-such-task", "leg-swing"}},
      {quoted(task.path().string()) + " --from /no/such/run", {"/no/such/run"}},
      {quoted(task.path().string()) + " --trials 0", {"--trials"}},
      {"leg-swing --class forward", {"forward", "leg_swing.toml"}},
  };
  for (const Case& c : cases) {
    const auto r = kicklab::testing::run_command(kicklab_binary() + " optimize " + c.args + " --out " +
                                                 quoted(run.path.string() + "-bad") + " 2>&1");
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
    for (const std::string& s : c.says) EXPECT_NE(r.out.find(s), std::string::npos) << c.args << ": " << r.out;
  }
  fs::remove_all(run.path.string() + "-bad");
}

}  // namespace
