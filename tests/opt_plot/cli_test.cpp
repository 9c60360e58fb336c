// `kicklab plot RUN` on the command line: it prints the PNG paths it wrote; a malformed history or a bad
// option is one message on stderr naming the file and line (or the option) and exit code 1.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_command.hpp"
#include "shared_dir.hpp"
#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;

const char* const kHistory =
    "{\"eval\":0,\"id\":0,\"x\":{\"swing\":0.1,\"lift\":0.02},\"fitness\":1.5,\"info\":{\"label\":\"BEST\"},"
    "\"best_fitness\":1.5}\n"
    "{\"eval\":1,\"id\":1,\"x\":{\"swing\":0.3,\"lift\":0.05},\"fitness\":0.5,\"info\":{\"label\":\"WORST\"},"
    "\"best_fitness\":1.5}\n";

fs::path make_run(const std::string& name, const std::string& history) {
  const fs::path run = kicklab::testing::unique_temp_path(name);
  fs::remove_all(run);
  fs::create_directories(run);
  std::ofstream(run / "history.jsonl") << history;
  return run;
}

std::string kicklab() { return (kicklab::testing::binary_dir() / "kicklab").string(); }

TEST(OptPlotCli, PrintsThePngPaths) {
  const fs::path run = make_run("cli-plot", kHistory);
  const auto r = kicklab::testing::run_command(kicklab() + " plot " + run.string() + " --x lift --y swing 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, (run / "plots" / "fitness.png").string() + "\n" + (run / "plots" / "lift__swing.png").string() + "\n");
  EXPECT_TRUE(fs::exists(run / "plots" / "lift__swing.png"));
  fs::remove_all(run);
}

TEST(OptPlotCli, MalformedHistoryIsOneErrorNamingTheLine) {
  const fs::path run = make_run("cli-bad", std::string(kHistory) + "{\"x\": {\"swing\": 0.2, \"lift\": 0.0}, \"fitness\": \"high\"}\n");
  const auto r = kicklab::testing::run_command(kicklab() + " plot " + run.string() + " 2>&1");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("kicklab plot: " + (run / "history.jsonl").string() + ":3: 'fitness' must be a number"),
            std::string::npos)
      << r.out;
  const auto half = kicklab::testing::run_command(kicklab() + " plot " + run.string() + " --x swing 2>&1");
  EXPECT_EQ(half.status, 1);
  EXPECT_NE(half.out.find("--x and --y go together"), std::string::npos) << half.out;
  fs::remove_all(run);
}

}  // namespace
