// `kicklab bench agent --quick --json` (issue 5, "Reported figures"): one JSON object with the figures
// scripts read, from a short localization walk and two get-ups per side on the embedded simulator.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "process_support.hpp"
#include "shared_dir.hpp"

using namespace kicklab::agent_test;

TEST(KicklabBenchAgent, QuickJsonHasTheIssuesFiguresWithinTheirRanges) {
  const auto binary = kicklab::testing::binary_dir() / "kicklab";
  if (!std::filesystem::exists(binary)) GTEST_SKIP() << binary << " not built";
  const ShellResult r = shell(quoted(binary.string()) + " bench agent --quick --json 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  for (const char* key : {"localization_median_m", "localization_p95_m", "ball_median_m", "getup_front_success",
                          "getup_back_success", "getup_median_s"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key << " in " << r.output;
  }
  // The world model's accuracy holds on the short walk too (issue 5: < 0.1 m median, < 0.3 m p95, ball
  // < 0.1 m median).
  EXPECT_GT(j["localization_samples"].get<int>(), 100);
  EXPECT_LT(j["localization_median_m"].get<double>(), 0.1);
  EXPECT_LT(j["localization_p95_m"].get<double>(), 0.3);
  EXPECT_GT(j["ball_samples"].get<int>(), 10);
  EXPECT_LT(j["ball_median_m"].get<double>(), 0.1);
  for (const char* key : {"getup_front_success", "getup_back_success"}) {
    EXPECT_GE(j[key].get<double>(), 0.0) << key;
    EXPECT_LE(j[key].get<double>(), 1.0) << key;
  }
  EXPECT_EQ(j["getup_trials"].get<int>(), 2);
  // At least one get-up succeeded, in a time a get-up takes (the trials' limit is 10 s).
  EXPECT_GT(j["getup_front_success"].get<double>() + j["getup_back_success"].get<double>(), 0.0);
  EXPECT_GT(j["getup_median_s"].get<double>(), 0.5);
  EXPECT_LT(j["getup_median_s"].get<double>(), 10.0);
}
