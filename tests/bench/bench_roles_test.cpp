// Smoke test of `kicklab bench roles`: it runs (the dynamic programme and the brute force agree on its
// instances, else it exits 1) and prints exactly one JSON object with the five figures as positive numbers.
// No speed is asserted beyond the order of the two algorithms (the machine is shared and noisy).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"
#include "shared_dir.hpp"

namespace kicklab::bench {
namespace {

TEST(BenchRolesJson, QuickRunPrintsThePerCallTimes) {
  const auto r = kicklab::testing::run_command((kicklab::testing::binary_dir() / "kicklab").string() +
                                               " bench roles --quick --json");
  ASSERT_EQ(r.status, 0) << r.out;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << "stdout is not exactly one JSON object:\n" << r.out;
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 5u) << r.out;
  for (const char* key : {"n11_us", "n8_us", "n8_bruteforce_us", "ratio_n8", "wall_s"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_number()) << key << ": " << r.out;
    EXPECT_GT(j[key].get<double>(), 0.0) << key;
  }
  EXPECT_NEAR(j["ratio_n8"].get<double>(), j["n8_bruteforce_us"].get<double>() / j["n8_us"].get<double>(),
              1e-9);
  // 1024 candidate mappings against 40,320 full ones: the brute force is slower by far, noise or not.
  EXPECT_GT(j["ratio_n8"].get<double>(), 5.0);
}

}  // namespace
}  // namespace kicklab::bench
