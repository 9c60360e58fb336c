// The subset search (src/opt/run/subspace.hpp): which parameters a class searches, the expansion to the
// task's full x with the held values, --from's initial values, and the search record round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "opt/run/run_folder.hpp"
#include "opt/run/subspace.hpp"
#include "opt/task_file.hpp"
#include "temp_file.hpp"

namespace kicklab::opt {
namespace {

namespace fs = std::filesystem;

TaskFile four_parameters() {
  return parse_task_file(R"(task = "t"
trials = 3
optimizer = "evolution"
subset = "B"
[subsets]
A = ["z", "x"]
B = ["y"]
[[parameter]]
name = "x"
min = 0.0
max = 1.0
initial = 0.1
[[parameter]]
name = "y"
min = 0.0
max = 1.0
initial = 0.2
[[parameter]]
name = "z"
min = -1.0
max = 1.0
initial = 0.3
[[parameter]]
name = "w"
min = 0.0
max = 10.0
initial = 4.0
)",
                         "four.toml");
}

TEST(Subspace, ClassSearchesItsParametersInTheTasksOrderAndHoldsTheOthers) {
  const TaskFile file = four_parameters();
  const SubspaceSearch a = make_subspace(file, file.space, std::string("A"));
  EXPECT_EQ(a.subset, "A");
  EXPECT_EQ(a.searched.names(), (std::vector<std::string>{"x", "z"}));  // the task's order, not the list's
  EXPECT_EQ(a.index, (std::vector<std::size_t>{0, 2}));
  EXPECT_FALSE(a.is_full());
  EXPECT_EQ(a.expand({0.9, -0.5}), (std::vector<double>{0.9, 0.2, -0.5, 4.0}));
  EXPECT_EQ(a.restrict_to_searched({0.9, 0.2, -0.5, 4.0}), (std::vector<double>{0.9, -0.5}));
  EXPECT_EQ(a.fixed(), nlohmann::json({{"y", 0.2}, {"w", 4.0}}));
  EXPECT_THROW(a.expand({0.9}), OptError);
  // The ranges come with the parameters.
  EXPECT_DOUBLE_EQ(a.searched[1].min, -1.0);
  EXPECT_DOUBLE_EQ(a.searched[1].initial, 0.3);
}

TEST(Subspace, DefaultIsTheFilesSubsetElseEveryParameter) {
  TaskFile file = four_parameters();
  EXPECT_EQ(make_subspace(file, file.space, std::nullopt).searched.names(), (std::vector<std::string>{"y"}));
  file.subset.clear();
  const SubspaceSearch all = make_subspace(file, file.space, std::nullopt);
  EXPECT_TRUE(all.is_full());
  EXPECT_EQ(all.expand({1, 2, 3, 4}), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_TRUE(all.fixed().empty());
}

TEST(Subspace, UnknownClassNamesFileAndKnownOnes) {
  const TaskFile file = four_parameters();
  try {
    make_subspace(file, file.space, std::string("C7"));
    FAIL();
  } catch (const OptError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("four.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("'C7'"), std::string::npos) << m;
    EXPECT_NE(m.find("known: A, B"), std::string::npos) << m;
  }
}

TEST(Subspace, InitialValuesFromAPreviousRun) {
  const TaskFile file = four_parameters();
  const SearchSpace s = with_initial(file.space, {{"y", 0.7}, {"w", 9.0}, {"other", 5.0}}, "--from r");
  EXPECT_EQ(s.initial(), (std::vector<double>{0.1, 0.7, 0.3, 9.0}));
  // Held parameters take them too: the expansion of class A now holds y = 0.7.
  EXPECT_EQ(make_subspace(file, s, std::string("A")).expand({0.0, 0.0}), (std::vector<double>{0.0, 0.7, 0.0, 9.0}));
  EXPECT_THROW(with_initial(file.space, {{"y", 2.0}}, "--from r"), OptError);      // outside [0, 1]
  EXPECT_THROW(with_initial(file.space, {{"nothing", 2.0}}, "--from r"), OptError);  // another task's run
}

TEST(Subspace, RunParamsFromSummaryAndRecordRoundTrip) {
  const fs::path folder = kicklab::testing::unique_temp_path("subspace-run");
  fs::create_directories(folder);
  // A subset run's summary: params has every value.
  std::ofstream(folder / "summary.json")
      << R"({"best": {"x": 0.5}, "fixed": {"y": 0.2}, "params": {"x": 0.5, "y": 0.25}})";
  EXPECT_EQ(read_run_params(folder), (std::map<std::string, double>{{"x", 0.5}, {"y", 0.25}}));
  // An older summary without params: best and fixed.
  std::ofstream(folder / "summary.json") << R"({"best": {"x": 0.5}, "fixed": {"y": 0.2}})";
  EXPECT_EQ(read_run_params(folder / "summary.json"), (std::map<std::string, double>{{"x", 0.5}, {"y", 0.2}}));
  std::ofstream(folder / "summary.json") << R"({"evaluations": 3})";
  EXPECT_THROW(read_run_params(folder), OptError);
  EXPECT_THROW(read_run_params(folder / "nope"), OptError);

  const TaskFile file = four_parameters();
  const SubspaceSearch a = make_subspace(file, file.space, std::string("A"));
  EXPECT_FALSE(read_search_record(folder).has_value());
  write_search_record(folder, search_record(a, 5, "runs/c1"));
  const auto back = read_search_record(folder);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ((*back)["subset"], "A");
  EXPECT_EQ((*back)["trials"].get<int>(), 5);
  EXPECT_EQ((*back)["searched"], nlohmann::json::array({"x", "z"}));
  EXPECT_EQ((*back)["initial"]["w"].get<double>(), 4.0);
  EXPECT_EQ((*back)["from"], "runs/c1");
  fs::remove_all(folder);
}

}  // namespace
}  // namespace kicklab::opt
