// Many games: the summary statistics on hand-made results, the process runner on a fake `kicklab` (a shell
// script that answers `match ... --seed S --json` with a prepared result, so spawning, parallelism, failures
// and seed order are tested on their own), and `kicklab match --games 4 --jobs 2` end to end against the
// same seeds played one by one.
#include "run_command.hpp"
#include "temp_file.hpp"
#include "match/games.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "match/match.hpp"
#include "match/replay_summary.hpp"
#include "shared_dir.hpp"

namespace {

using namespace kicklab;
namespace fs = std::filesystem;

match::MatchResult result(int left, int right, std::uint64_t seed = 0) {
  match::MatchResult r;
  r.team_left = "A";
  r.team_right = "B";
  r.score_left = left;
  r.score_right = right;
  r.seed = seed;
  r.completed = true;
  for (int i = 0; i < left; ++i) r.goals.push_back({10.0 * (i + 1), protocol::Side::Left, 0});
  for (int i = 0; i < right; ++i) r.goals.push_back({15.0 * (i + 1), protocol::Side::Right, 0});
  return r;
}

TEST(GamesSummary, MeanStandardErrorAndWinsDrawsLosses) {
  // Goal differences 2, 0, -1, 3, 1: computed here independently of summarize().
  const std::vector<std::pair<int, int>> scores{{2, 0}, {1, 1}, {0, 1}, {3, 0}, {2, 1}};
  std::vector<match::MatchResult> rs;
  std::vector<double> d;
  for (const auto& [l, r] : scores) {
    rs.push_back(result(l, r));
    d.push_back(l - r);
  }
  const double n = static_cast<double>(d.size());
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : d) ss += (x - mean) * (x - mean);
  const double se = std::sqrt(ss / (n - 1)) / std::sqrt(n);

  const auto s = match::summarize(rs);
  EXPECT_EQ(s.games, 5);
  EXPECT_DOUBLE_EQ(s.goal_diff_mean, 1.0);
  EXPECT_DOUBLE_EQ(s.goal_diff_mean, mean);
  EXPECT_NEAR(s.goal_diff_se, se, 1e-12);
  EXPECT_NEAR(s.goal_diff_se, std::sqrt(2.5 / 5.0), 1e-12);  // sample variance 2.5
  EXPECT_EQ(s.wins, 3);
  EXPECT_EQ(s.draws, 1);
  EXPECT_EQ(s.losses, 1);
  EXPECT_EQ(s.results.size(), 5u);

  const auto j = match::to_json(s);
  EXPECT_EQ(j["games"], 5);
  EXPECT_EQ(j["wins"], 3);
  EXPECT_EQ(j["draws"], 1);
  EXPECT_EQ(j["losses"], 1);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_DOUBLE_EQ(j["goal_diff_se"].get<double>(), s.goal_diff_se);
  ASSERT_EQ(j["results"].size(), 5u);
  EXPECT_EQ(j["results"][3]["score_left"], 3);
}

TEST(GamesSummary, OneGameHasNoStandardErrorAndNoGamesAreZeros) {
  const auto one = match::summarize({result(0, 2)});
  EXPECT_EQ(one.games, 1);
  EXPECT_DOUBLE_EQ(one.goal_diff_mean, -2.0);
  EXPECT_DOUBLE_EQ(one.goal_diff_se, 0.0);
  EXPECT_EQ(one.losses, 1);
  const auto none = match::summarize({});
  EXPECT_EQ(none.games, 0);
  EXPECT_DOUBLE_EQ(none.goal_diff_mean, 0.0);
  EXPECT_EQ(none.wins + none.draws + none.losses, 0);
}

// A fake kicklab: `match ... --seed S ...` records its arguments and its start/end times, sleeps (longer for
// low seeds, so games finish out of order), then prints dir/result-S.json; seed 3 crashes with a message on
// stderr, seed 4 prints something that is not JSON.
class FakeKicklab {
 public:
  FakeKicklab() : dir_(kicklab::testing::unique_temp_path("fake_kicklab")) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    script_ = dir_ / "kicklab";
    std::ofstream(script_) << "#!/bin/sh\n"
                           << "D='" << dir_.string() << "'\n"
                           << R"SH(seed=""; prev=""
for a in "$@"; do [ "$prev" = "--seed" ] && seed="$a"; prev="$a"; done
echo "$@" > "$D/args-$seed"
date +%s.%N > "$D/start-$seed"
sleep "0.$(( seed < 6 ? 6 - seed : 0 ))"
date +%s.%N > "$D/end-$seed"
if [ "$seed" = 3 ]; then echo "boom: game of seed 3 crashed" >&2; exit 3; fi
if [ "$seed" = 4 ]; then echo "this is not json"; exit 0; fi
echo "some warning on stderr" >&2
cat "$D/result-$seed.json"
)SH";
    fs::permissions(script_, fs::perms::owner_all);
  }
  ~FakeKicklab() { fs::remove_all(dir_); }
  void prepare(const match::MatchResult& r) const {
    std::ofstream(dir_ / ("result-" + std::to_string(r.seed) + ".json")) << match::to_json(r).dump() << "\n";
  }
  double time_of(const std::string& what, std::uint64_t seed) const {
    double t = NAN;
    std::ifstream(dir_ / (what + "-" + std::to_string(seed))) >> t;
    return t;
  }
  std::string args_of(std::uint64_t seed) const {
    std::string line;
    std::getline(std::ifstream(dir_ / ("args-" + std::to_string(seed))), line);
    return line;
  }
  const fs::path& script() const { return script_; }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  fs::path script_;
};

TEST(RunGames, SpawnsAtMostJobsAtATimeKeepsSeedOrderAndCountsFailures) {
  FakeKicklab fake;
  // Seeds 0..5: 3 crashes, 4 prints garbage; the others have distinct scores.
  const std::vector<std::pair<int, int>> scores{{1, 0}, {0, 0}, {2, 1}, {0, 0}, {0, 0}, {0, 3}};
  for (std::uint64_t s = 0; s < scores.size(); ++s)
    fake.prepare(result(scores[s].first, scores[s].second, s));

  std::ostringstream log_text;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("games_test", sink));

  match::GamesConfig c;
  c.games = 6;
  c.jobs = 2;
  c.first_seed = 0;
  c.executable = fake.script();
  c.match_args = {"--left", "stand", "--half-time", "5"};
  c.replay_dir = fake.dir() / "replays";
  const auto s = match::run_games(c);
  spdlog::set_default_logger(previous);

  EXPECT_EQ(s.failed, 2);
  EXPECT_EQ(s.games, 4);
  ASSERT_EQ(s.results.size(), 4u);
  const std::vector<std::uint64_t> seeds{0, 1, 2, 5};
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_EQ(s.results[i].seed, seeds[i]);
    EXPECT_EQ(s.results[i].score_left, scores[seeds[i]].first);
    EXPECT_EQ(s.results[i].score_right, scores[seeds[i]].second);
  }
  // Differences 1, 0, 1, -3.
  EXPECT_DOUBLE_EQ(s.goal_diff_mean, -0.25);
  EXPECT_EQ(s.wins, 2);
  EXPECT_EQ(s.draws, 1);
  EXPECT_EQ(s.losses, 1);

  // Every child got the caller's flags, its seed, --json and its replay path.
  EXPECT_EQ(fake.args_of(2), "match --left stand --half-time 5 --seed 2 --json --replay " +
                                 (fake.dir() / "replays" / "game-2.log.gz").string());
  EXPECT_TRUE(fs::is_directory(fake.dir() / "replays"));

  // Never more than 2 at once, and 2 at once some of the time.
  std::vector<std::pair<double, int>> events;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    events.push_back({fake.time_of("start", seed), +1});
    events.push_back({fake.time_of("end", seed), -1});
  }
  std::sort(events.begin(), events.end());
  int alive = 0, most = 0;
  for (const auto& [t, d] : events) {
    ASSERT_TRUE(std::isfinite(t));
    alive += d;
    most = std::max(most, alive);
  }
  EXPECT_EQ(most, 2);

  // The crash is logged with its exit code and the end of its stderr, the garbage with what it printed.
  const std::string logged = log_text.str();
  EXPECT_NE(logged.find("seed 3"), std::string::npos) << logged;
  EXPECT_NE(logged.find("exit code 3"), std::string::npos) << logged;
  EXPECT_NE(logged.find("boom: game of seed 3 crashed"), std::string::npos) << logged;
  EXPECT_NE(logged.find("this is not json"), std::string::npos) << logged;
  EXPECT_EQ(logged.find("some warning"), std::string::npos) << "a good game's stderr is not an error";
}

TEST(RunGames, WithoutReplayFolderEveryGameGetsNoReplayOnce) {
  FakeKicklab fake;
  fake.prepare(result(1, 0, 7));
  match::GamesConfig c;
  c.games = 1;
  c.jobs = 3;
  c.first_seed = 7;
  c.executable = fake.script();
  c.match_args = {"--no-replay"};
  const auto s = match::run_games(c);
  EXPECT_EQ(s.failed, 0);
  ASSERT_EQ(s.games, 1);
  EXPECT_EQ(s.results[0].seed, 7u);
  EXPECT_EQ(fake.args_of(7), "match --no-replay --seed 7 --json");
}

TEST(RunGames, MissingExecutableFailsEveryGameWithoutThrowing) {
  match::GamesConfig c;
  c.games = 2;
  c.jobs = 2;
  c.executable = kicklab::testing::unique_temp_path("no_such_kicklab");
  auto previous = spdlog::default_logger();
  std::ostringstream quiet;
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("quiet", std::make_shared<spdlog::sinks::ostream_sink_mt>(quiet)));
  const auto s = match::run_games(c);
  spdlog::set_default_logger(previous);
  EXPECT_EQ(s.failed, 2);
  EXPECT_EQ(s.games, 0);
}

// --- end to end ----------------------------------------------------------------------------------------

using kicklab::testing::CommandOutput;
using kicklab::testing::run_command;

bool exited_ok(const CommandOutput& r) { return r.status == 0; }

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(KicklabMatchGames, FourGamesOnTwoJobsMatchTheSameSeedsPlayedOneByOne) {
  const auto binary = kicklab::testing::binary_dir() / "kicklab";
  if (!fs::exists(binary)) GTEST_SKIP() << binary << " not built";
  const fs::path dir = kicklab::testing::unique_temp_path("games_e2e");
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Halves of 2 s keep the test short: the score rules (kick-offs, GameOver) are the same as in 300 s.
  const std::string common = binary.string() + " match --left stand --right stand --half-time 2";
  const CommandOutput many = run_command(common + " --games 4 --jobs 2 --seed 10 --json --replay " +
                                      (dir / "many").string() + " 2>&1");
  ASSERT_TRUE(exited_ok(many)) << many.out;
  const auto j = nlohmann::json::parse(many.out.substr(many.out.find('{')));
  EXPECT_EQ(j["games"], 4);
  EXPECT_EQ(j["failed"], 0);
  ASSERT_EQ(j["results"].size(), 4u);
  std::vector<match::MatchResult> singles;
  for (int i = 0; i < 4; ++i) {
    const int seed = 10 + i;
    const fs::path replay = dir / ("single-" + std::to_string(seed) + ".log.gz");
    const CommandOutput one =
        run_command(common + " --seed " + std::to_string(seed) + " --json --replay " + replay.string());
    ASSERT_TRUE(exited_ok(one)) << one.out;
    const auto r = match::match_result_from_json(nlohmann::json::parse(one.out));
    const auto& g = j["results"][i];
    EXPECT_EQ(g["seed"], seed);
    EXPECT_EQ(g["score_left"], r.score_left) << "seed " << seed;
    EXPECT_EQ(g["score_right"], r.score_right) << "seed " << seed;
    EXPECT_EQ(g["goals"].size(), r.goals.size()) << "seed " << seed;
    EXPECT_EQ(g["cycles"], r.cycles) << "seed " << seed;
    EXPECT_TRUE(g["completed"].get<bool>());
    const std::string a = read_bytes(g["replay"].get<std::string>());
    const std::string b = read_bytes(replay);
    EXPECT_FALSE(a.empty()) << g["replay"];
    EXPECT_TRUE(a == b) << "seed " << seed << ": the replays differ";
    // The replay tells the same story as the result: score, goal times, two halves, GameOver at the end.
    const auto summary = match::summarize_replay(replay);
    EXPECT_EQ(summary.score_left, r.score_left);
    EXPECT_EQ(summary.score_right, r.score_right);
    ASSERT_EQ(summary.goals.size(), r.goals.size());
    for (std::size_t k = 0; k < r.goals.size(); ++k) {
      EXPECT_EQ(summary.goals[k].team, r.goals[k].team);
      EXPECT_NEAR(summary.goals[k].time, r.goals[k].time, 0.05);
    }
    ASSERT_EQ(summary.halves.size(), 2u);
    EXPECT_EQ(summary.halves[1].half, 2);
    EXPECT_NEAR(summary.halves[1].time, 2.0, 0.05);
    ASSERT_FALSE(summary.play_modes.empty());
    EXPECT_EQ(summary.play_modes.back().mode, "GameOver");
    EXPECT_NEAR(summary.end_time, r.game_time, 0.05);
    singles.push_back(r);
  }
  const auto expected = match::summarize(singles);
  EXPECT_DOUBLE_EQ(j["goal_diff_mean"].get<double>(), expected.goal_diff_mean);
  EXPECT_DOUBLE_EQ(j["goal_diff_se"].get<double>(), expected.goal_diff_se);
  EXPECT_EQ(j["wins"], expected.wins);
  EXPECT_EQ(j["draws"], expected.draws);
  EXPECT_EQ(j["losses"], expected.losses);
  fs::remove_all(dir);
}

}  // namespace
