// Issue 10's experiment: `kicklab experiment formations --quick --json` plays final against each variant
// through the binary (one short game each) and prints {"rows": [...]} with variant, games, goal_diff_mean,
// goal_diff_se beside the paper's Table 1; the run folder holds the teams, the CSV and the plot. Bad flags
// exit 2 naming what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "binary_command.hpp"
#include "run_command.hpp"
#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
using kicklab::testing::kicklab_binary;
using kicklab::testing::quoted;

TEST(FormationsCli, QuickRunsEveryVariantAgainstFinal) {
  const fs::path out = kicklab::testing::unique_temp_path("formations");
  fs::remove_all(out);
  const auto r = kicklab::testing::run_command(kicklab_binary() + " experiment formations --quick --jobs 2 --half-time 4 --json --out " +
                                               quoted(out.string()));
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 5u) << r.out;
  const char* variants[] = {"defense", "static", "allball", "boxes", "nokick"};
  const double paper[] = {0.29, 0.32, 0.43, 1.26, -0.15};
  for (std::size_t i = 0; i < 5; ++i) {
    const nlohmann::json& row = j["rows"][i];
    EXPECT_EQ(row["variant"], variants[i]);
    EXPECT_EQ(row["left"], "final");
    EXPECT_EQ(row["games"], 1) << row.dump();
    EXPECT_EQ(row["failed"], 0) << row.dump();
    EXPECT_TRUE(row["goal_diff_mean"].is_number()) << row.dump();
    EXPECT_DOUBLE_EQ(row["goal_diff_se"].get<double>(), 0.0);  // one game: no spread
    EXPECT_DOUBLE_EQ(row["paper_goal_diff_mean"].get<double>(), paper[i]);
    EXPECT_EQ(row["wins"].get<int>() + row["draws"].get<int>() + row["losses"].get<int>(), 1);
  }
  EXPECT_GT(j["wall_s"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(out / "formations.csv"));
  EXPECT_TRUE(fs::exists(out / "formations.png"));
  EXPECT_TRUE(fs::exists(out / "results.json"));
  for (const char* v : variants) EXPECT_TRUE(fs::exists(out / "teams" / (std::string(v) + ".toml"))) << v;
  std::ifstream team(out / "teams" / "boxes.toml");
  const std::string text((std::istreambuf_iterator<char>(team)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("play = \"boxes\""), std::string::npos) << text;
  fs::remove_all(out);
}

TEST(FormationsCli, BadFlagsNameWhatIsWrong) {
  const auto unknown = kicklab::testing::run_command(kicklab_binary() + " experiment formations --variant attack --games 1 2>&1");
  EXPECT_EQ(unknown.status, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("attack"), std::string::npos) << unknown.out;
  const auto final_ = kicklab::testing::run_command(kicklab_binary() + " experiment formations --variant final --games 1 2>&1");
  EXPECT_EQ(final_.status, 2) << final_.out;
  EXPECT_NE(final_.out.find("final"), std::string::npos) << final_.out;
  const auto games = kicklab::testing::run_command(kicklab_binary() + " experiment formations --games 0 2>&1");
  EXPECT_NE(games.status, 0) << games.out;
  EXPECT_NE(games.out.find("--games"), std::string::npos) << games.out;
}

}  // namespace
