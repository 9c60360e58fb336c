// Issue 8's acceptance: `kicklab experiment kick-table4 --quick --json` runs end to end through the binary
// (the expert kick, C1, C2 from C1's result, C3, each optimized by the evolution, then test kicks), printing
// exactly {"rows", "wall_s"} with the four classes' finite numbers and the iterations and trials asked, and
// writing the figures and the CSV; C2's held angles are C1's best. `kicklab bench kick --quick --json`
// prints its figures as positive numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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


TEST(KickTable4, QuickRunsEndToEnd) {
  const fs::path out = kicklab::testing::unique_temp_path("kick-table4");
  fs::remove_all(out);
  const auto r = kicklab::testing::run_command(kicklab_binary() + " experiment kick-table4 --quick --iterations 3 --jobs 2 "
                                               "--json --out " + quoted(out.string()));
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.size(), 2u) << "exactly rows and wall_s: " << r.out;
  ASSERT_TRUE(j["wall_s"].is_number());
  EXPECT_GT(j["wall_s"].get<double>(), 0.0);
  ASSERT_EQ(j["rows"].size(), 4u);
  const char* classes[] = {"expert", "C1", "C2", "C3"};
  for (std::size_t c = 0; c < 4; ++c) {
    const nlohmann::json& row = j["rows"][c];
    EXPECT_EQ(row["class"], classes[c]);
    for (const char* key : {"longitudinal_mean", "longitudinal_sd", "lateral_mean", "lateral_sd", "distance_mean",
                            "distance_sd", "ratio_to_expert"}) {
      ASSERT_TRUE(row[key].is_number()) << classes[c] << " " << key << ": " << row.dump();
      EXPECT_TRUE(std::isfinite(row[key].get<double>())) << classes[c] << " " << key;
    }
    EXPECT_GE(row["distance_sd"].get<double>(), 0.0);
    EXPECT_EQ(row["iterations"].get<long>(), c == 0 ? 0 : 3) << classes[c];
    EXPECT_EQ(row["trials"].get<int>(), 2) << classes[c];
    EXPECT_EQ(row["test_kicks"].get<int>(), 3) << classes[c];
  }
  EXPECT_DOUBLE_EQ(j["rows"][0]["ratio_to_expert"].get<double>(), 1.0);
  // The expert kick strikes (measured 4.5 m); a few iterations cannot make a class worse than its start by
  // much, as the evolution keeps the expert until a candidate beats it.
  EXPECT_GT(j["rows"][0]["distance_mean"].get<double>(), 3.0);
  for (std::size_t c = 1; c < 4; ++c) EXPECT_GT(j["rows"][c]["ratio_to_expert"].get<double>(), 0.8) << classes[c];

  for (const char* file : {"table4.csv", "kicks.csv", "results.json", "fig6_ball_positions.png"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  int figures = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    figures += (name.rfind("fig", 0) == 0 && e.path().extension() == ".png") ? 1 : 0;
  }
  EXPECT_EQ(figures, 4) << "Figs. 3-6";
  // Each class's run: its searched parameters only; C2 holds C1's best angles.
  const nlohmann::json c1 = read_json(out / "C1" / "summary.json");
  const nlohmann::json c2 = read_json(out / "C2" / "summary.json");
  EXPECT_EQ(c1["searched"].size(), 6u);
  EXPECT_EQ(c2["searched"], nlohmann::json::array({"xToe", "zToe"}));
  for (const auto& [name, value] : c2["fixed"].items()) {
    EXPECT_EQ(value, c1["params"][name]) << name;
  }
  EXPECT_EQ(read_json(out / "C3" / "summary.json")["searched"].size(), 8u);
  std::ifstream csv(out / "table4.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("class,longitudinal_mean", 0), 0u);
  fs::remove_all(out);
}

TEST(BenchKick, QuickJsonHasTheReportedFigures) {
  const auto r = kicklab::testing::run_command(kicklab_binary() + " bench kick --quick --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"trial_s", "iterations_per_s", "projected_1000_iterations_min", "trials", "jobs",
                          "expert_distance_mean"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key << ": " << r.out;
    EXPECT_GT(j[key].get<double>(), 0.0) << key;
  }
  EXPECT_GT(j["expert_distance_mean"].get<double>(), 3.0);
}

TEST(KickTable4, BadFlagsExitWithTwo) {
  for (const std::string& args : {std::string(" --iterations 0"), std::string(" --test-kicks 1"),
                                  std::string(" --task /no/such.toml"),
                                  " --task " + quoted((kicklab::testing::source_dir() / "data/opt/tasks/leg_swing.toml").string())}) {
    const auto r = kicklab::testing::run_command(kicklab_binary() + " experiment kick-table4" + args + " 2>&1");
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find("kicklab experiment kick-table4: "), std::string::npos) << r.out;
  }
}

}  // namespace
