// The kick experiment's logic without the simulator: Table IV's statistics (mean, sample sd, falls, the
// ratio to the expert), its text beside the paper's numbers, the CSV and the --json rows; the parallel
// test-kick map (every job once, in order, a throwing kick reported).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/kick_table4.hpp"
#include "experiments/kick_task.hpp"

namespace kicklab::experiments {
namespace {

tasks::KickDistanceResult kick(double lon, double lat, bool fell = false) {
  tasks::KickDistanceResult k;
  k.longitudinal = lon;
  k.lateral = lat;
  k.distance = std::hypot(lon, lat);
  k.fell = fell;
  return k;
}

TEST(Table4, MeanAndSampleSd) {
  const Stats s = mean_sd({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(5.0 / 3.0));  // n - 1
  EXPECT_DOUBLE_EQ(mean_sd({7.0}).sd, 0.0);
  EXPECT_TRUE(std::isnan(mean_sd({}).mean));
}

TEST(Table4, RowsRatiosAndFalls) {
  std::vector<Table4Row> rows;
  rows.push_back(table4_row("expert", {kick(3, -4), kick(6, -8)}, 0, 3));  // distances 5, 10
  rows.push_back(table4_row("C1", {kick(9, 12, true), kick(12, 16)}, 10, 3));  // 15, 20
  set_ratios(rows);
  EXPECT_DOUBLE_EQ(rows[0].distance.mean, 7.5);
  EXPECT_DOUBLE_EQ(rows[0].lateral.mean, -6.0);
  EXPECT_DOUBLE_EQ(rows[0].ratio_to_expert, 1.0);
  EXPECT_DOUBLE_EQ(rows[1].ratio_to_expert, 17.5 / 7.5);
  EXPECT_EQ(rows[1].falls, 1);
  EXPECT_EQ(rows[1].test_kicks, 2);
  EXPECT_EQ(rows[1].iterations, 10);

  // The paper's own ratio of C1 is its 1.34.
  const auto& paper = paper_table4();
  ASSERT_EQ(paper.size(), 4u);
  EXPECT_NEAR(paper[1].ratio_to_expert, 1.34, 0.005);
  EXPECT_DOUBLE_EQ(paper[2].lateral.sd, 0.070);

  const std::string text = format_table4(rows);
  // Ours and the paper's on each row: the expert's 7.500 +- 3.536 beside 7.076 +- 0.432.
  std::istringstream in(text);
  std::string line, expert_line;
  while (std::getline(in, line)) {
    if (line.rfind("expert", 0) == 0) expert_line = line;
  }
  ASSERT_FALSE(expert_line.empty()) << text;
  EXPECT_NE(expert_line.find("7.500"), std::string::npos) << expert_line;
  EXPECT_NE(expert_line.find("3.536"), std::string::npos) << expert_line;
  EXPECT_NE(expert_line.find("7.076"), std::string::npos) << expert_line;
  EXPECT_NE(expert_line.find("0.432"), std::string::npos) << expert_line;
  EXPECT_NE(text.find("2.33"), std::string::npos) << text;  // C1's ratio
  EXPECT_NE(text.find("1.34"), std::string::npos) << text;  // the paper's

  const std::string csv = table4_csv(rows);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_EQ(csv.rfind("class,longitudinal_mean,", 0), 0u);
  EXPECT_NE(csv.find("\nC1,10.5,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",9.389,0.127,"), std::string::npos) << csv;  // the paper's C1 beside ours

  const nlohmann::json j = table4_json(rows, 12.5);
  EXPECT_EQ(j.size(), 2u);  // exactly rows and wall_s
  EXPECT_DOUBLE_EQ(j["wall_s"].get<double>(), 12.5);
  ASSERT_EQ(j["rows"].size(), 2u);
  for (const char* key : {"longitudinal_mean", "longitudinal_sd", "lateral_mean", "lateral_sd", "distance_mean",
                          "distance_sd", "ratio_to_expert", "iterations", "trials"}) {
    EXPECT_TRUE(j["rows"][1][key].is_number()) << key;
  }
  EXPECT_EQ(j["rows"][1]["class"], "C1");
  EXPECT_DOUBLE_EQ(j["rows"][1]["distance_mean"].get<double>(), 17.5);
}

TEST(TestKicks, EveryJobOnceInOrderOnForkedWorkers) {
  std::vector<KickJob> jobs;
  for (int i = 0; i < 9; ++i) jobs.push_back({{static_cast<double>(i), 0.5}, static_cast<std::uint64_t>(100 + i)});
  const KickFunction f = [](const std::vector<double>& x, std::uint64_t seed) {
    return kick(x[0] + x[1], static_cast<double>(seed), seed % 2 == 0);
  };
  std::size_t last = 0;
  const auto results = run_kicks(f, jobs, 3, nullptr, [&](std::size_t n) { last = n; });
  ASSERT_EQ(results.size(), 9u);
  EXPECT_EQ(last, 9u);
  for (int i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(results[i].result.longitudinal, i + 0.5);
    EXPECT_DOUBLE_EQ(results[i].result.lateral, 100.0 + i);
    EXPECT_EQ(results[i].result.fell, i % 2 == 0);
    EXPECT_GE(results[i].wall_s, 0.0);
  }
  const KickFunction throws = [](const std::vector<double>& x, std::uint64_t) -> tasks::KickDistanceResult {
    if (x[0] == 4.0) throw std::runtime_error("the ball is gone");
    return {};
  };
  try {
    run_kicks(throws, jobs, 2);
    FAIL();
  } catch (const opt::OptError& e) {
    EXPECT_NE(std::string(e.what()).find("test kick 4: the ball is gone"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kicklab::experiments
