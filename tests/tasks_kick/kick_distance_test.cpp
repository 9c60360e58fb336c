// The kick-distance task on the embedded simulator: each class of the task file changes only its
// parameters; the three data files of Table II agree; bad settings are OptErrors naming the file; a trial is
// deterministic for its seed; the expert kick strikes without falling; the ball lies in the expert's sweep.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "agent/core/parameters.hpp"
#include "agent/motion/param_kick/param_kick.hpp"
#include "opt/task_file.hpp"
#include "tasks/kick_distance_task.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::tasks {
namespace {

std::filesystem::path task_path() { return std::filesystem::path(KICKLAB_DATA_DIR) / "opt/tasks/kick_distance.toml"; }

std::vector<double> initial(const opt::TaskFile& f) {
  std::vector<double> x;
  for (std::size_t i = 0; i < f.space.size(); ++i) x.push_back(f.space[i].initial);
  return x;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(KickDistanceTask, ClassesAreThePapersAndChangeOnlyTheirParameters) {
  const opt::TaskFile file = opt::load_task_file(task_path());
  const std::map<std::string, std::set<std::string>> paper = {
      {"C1", {"angT0", "angFS0", "angT1", "angFS1", "angT2", "angFS2"}},
      {"C2", {"xToe", "zToe"}},
      {"C3", {"angT0", "angFS0", "angT1", "angFS1", "xToe", "zToe", "angT2", "angFS2"}}};
  ASSERT_EQ(file.subsets.size(), paper.size());
  auto task = make_kick_distance_task(file);
  const std::vector<std::string> names = file.space.names();
  for (const auto& [cls, members] : paper) {
    const std::vector<std::string>& listed = file.subsets.at(cls);
    EXPECT_EQ(std::set<std::string>(listed.begin(), listed.end()), members) << cls;
    // Every member moved to its range's minimum: the agent's parameters differ from the expert's there only.
    std::vector<double> x = initial(file);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (members.contains(names[i])) x[i] = file.space[i].min;
    }
    const agent::Parameters expert = agent::load_agent_parameters(0);
    agent::Parameters candidate = expert;
    candidate.overlay_text(task->parameter_layer(x), "candidate");
    for (const std::string& n : agent::param_kick_names()) {
      const std::string key = agent::param_kick_key(n);
      EXPECT_EQ(candidate.get(key) != expert.get(key), members.contains(n)) << cls << " " << n;
    }
    EXPECT_EQ(task->format_params(file.space, x).find("[param_kick]") != std::string::npos, true);
  }
}

// data/kicks/expert.toml, the agent's defaults and the task file's initial values are Table II.
TEST(KickDistanceTask, TableTwoFilesAgree) {
  const opt::TaskFile file = opt::load_task_file(task_path());
  const agent::Parameters defaults = agent::load_agent_parameters(0);
  agent::Parameters expert = defaults;
  expert.overlay_file(std::filesystem::path(KICKLAB_DATA_DIR) / "kicks/expert.toml");
  const std::map<std::string, std::array<double, 3>> table_two = {
      {"xToe0", {-0.140, -0.240, -0.040}}, {"zToe0", {0.025, 0.001, 0.300}},  {"angT0", {-50.0, -80.0, 0.0}},
      {"angFS0", {73.0, 0.0, 110.0}},      {"xToe", {0.220, 0.010, 0.300}},   {"zToe", {0.007, 0.001, 0.100}},
      {"angT1", {-15.0, -45.0, 45.0}},     {"angFS1", {40.0, 0.0, 110.0}},    {"xToe2", {0.300, 0.100, 0.400}},
      {"zToe2", {0.210, 0.050, 0.300}},    {"angT2", {45.0, 0.0, 80.0}},      {"angFS2", {-65.0, -110.0, 110.0}}};
  ASSERT_EQ(file.space.size(), table_two.size());
  for (std::size_t i = 0; i < file.space.size(); ++i) {
    const auto& [value, min, max] = table_two.at(file.space[i].name);
    EXPECT_DOUBLE_EQ(file.space[i].initial, value) << file.space[i].name;
    EXPECT_DOUBLE_EQ(file.space[i].min, min) << file.space[i].name;
    EXPECT_DOUBLE_EQ(file.space[i].max, max) << file.space[i].name;
    EXPECT_DOUBLE_EQ(defaults.get(agent::param_kick_key(file.space[i].name)), value);
    EXPECT_DOUBLE_EQ(expert.get(agent::param_kick_key(file.space[i].name)), value);
  }
}

TEST(KickDistanceTask, BadSettingsNameTheFile) {
  const std::string text = read_text(task_path());
  const auto expect_error = [&](const std::string& changed, const std::string& what) {
    const opt::TaskFile f = opt::parse_task_file(changed, "bad_kick.toml");
    try {
      make_optimization_task(f);
      ADD_FAILURE() << "no error for " << what;
    } catch (const opt::OptError& e) {
      EXPECT_NE(std::string(e.what()).find("bad_kick.toml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string unknown = text;
  unknown.replace(unknown.find("robot_type = 0"), 14, "robot_type = 0\nkick_speed = 3");
  expect_error(unknown, "kick_speed");
  std::string leg = text;
  leg.replace(leg.find("kick_leg = \"right\""), 18, "kick_leg = \"centre\"");
  expect_error(leg, "kick_leg");
  std::string missing = text;
  missing.erase(missing.find("stop_speed_mps"), missing.find('\n', missing.find("stop_speed_mps")) - missing.find("stop_speed_mps"));
  expect_error(missing, "stop_speed_mps");
  std::string param = text;
  param.replace(param.find("name = \"zToe2\""), 14, "name = \"yToe2\"");
  expect_error(param, "yToe2");
}

TEST(KickDistanceTask, TrialIsDeterministicForItsSeed) {
  const opt::TaskFile file = opt::load_task_file(task_path());
  auto task = make_kick_distance_task(file);
  const std::vector<double> x = initial(file);
  const KickDistanceResult a = task->run(x, 7), b = task->run(x, 7), c = task->run(x, 8);
  EXPECT_EQ(a.longitudinal, b.longitudinal);
  EXPECT_EQ(a.lateral, b.lateral);
  EXPECT_EQ(a.fell, b.fell);
  EXPECT_EQ(a.trial_s, b.trial_s);
  EXPECT_NE(a.lateral, c.lateral);  // the seeded ball offset
  EXPECT_NEAR(a.kick_s, 2.04, 0.02 + 1e-9);
}

// The expert's kicks: printed (fall rate, distance, wall time per trial) for the report.
TEST(KickDistanceTask, ExpertKickTrials) {
  const opt::TaskFile file = opt::load_task_file(task_path());
  auto task = make_kick_distance_task(file);
  const std::vector<double> x = initial(file);
  constexpr int kTrials = 6;
  int ok = 0, touched = 0;
  double sum = 0.0, wall = 0.0;
  for (int seed = 1; seed <= kTrials; ++seed) {
    const auto t0 = std::chrono::steady_clock::now();
    const KickDistanceResult r = task->run(x, static_cast<std::uint64_t>(seed));
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("seed %d: long %.3f lat %.3f dist %.3f fell %d after %d touched %d kick %.2f trial %.2f s\n", seed,
                r.longitudinal, r.lateral, r.distance, r.fell, r.fell_after, r.touched, r.kick_s, r.trial_s);
    EXPECT_NEAR(r.kick_s, 2.04, 0.02 + 1e-9);
    EXPECT_LT(r.trial_s, 20.0);
    ok += r.fell ? 0 : 1;
    touched += r.touched ? 1 : 0;
    sum += r.fell ? 0.0 : r.distance;
  }
  std::printf("expert: %d/%d without a fall before the ball left, %d touched it, mean value %.3f m, %.3f s wall/trial\n",
              ok, kTrials, touched, sum / kTrials, wall / kTrials);
}

// Issue 8's acceptance: the expert kick (Table II) runs without a fall before the ball leaves in at least
// 75% of trials and sends the ball forward (measured: 10/10, about 4.3 m along, 4.5 m away).
TEST(KickDistanceTask, ExpertKickStrikesWithoutFallingBeforeTheBallLeaves) {
  const opt::TaskFile file = opt::load_task_file(task_path());
  auto task = make_kick_distance_task(file);
  const std::vector<double> x = initial(file);
  constexpr int kTrials = 10;
  int ok = 0;
  double sum = 0.0;
  for (int seed = 1; seed <= kTrials; ++seed) {
    const KickDistanceResult r = task->run(x, static_cast<std::uint64_t>(seed));
    if (!r.fell && r.touched) {
      ++ok;
      sum += r.longitudinal;
    }
  }
  EXPECT_GE(ok, 8);
  EXPECT_GT(ok > 0 ? sum / ok : 0.0, 3.0);
}

// The ball lies where the expert's toe sweeps forward fastest at the ball's height: ahead of the kicking
// foot, and in a traced kick the toe reaches it moving fast and leaves it rolling fast.
TEST(KickDistanceTask, BallLiesWhereTheExpertToeSweeps) {
  const opt::TaskFile file = opt::load_task_file(task_path());
  auto task = make_kick_distance_task(file);
  const Eigen::Vector3d spot = task->ball_spot();
  EXPECT_GT(spot.y(), 0.12);  // beyond the kicking foot's toe at the start (0.08) by more than the radius
  EXPECT_LT(spot.y(), 0.45);
  EXPECT_LT(std::abs(spot.x()), 0.2);
  EXPECT_EQ(task->ball_spot(), spot);  // simulated once, then kept

  std::vector<KickTraceSample> trace;
  task->set_trace(&trace);
  const KickDistanceResult r = task->run(initial(file), 3);
  ASSERT_GT(trace.size(), 10u);
  const Eigen::Vector3d ball0 = trace.front().ball;
  EXPECT_LT((ball0 - spot).head<2>().norm(), 0.01);  // the seeded offset is <= 5 mm each way
  // The first cycle the ball has moved: the toe is at it, both moving forward fast.
  std::size_t hit = 0;
  for (std::size_t i = 1; i < trace.size() && hit == 0; ++i) {
    if ((trace[i].ball - ball0).head<2>().norm() > 0.01) hit = i;
  }
  ASSERT_GT(hit, 1u);
  const double toe_speed = (trace[hit].toe - trace[hit - 1].toe).head<2>().norm() / 0.02;
  EXPECT_LT((trace[hit - 1].toe - ball0).head<2>().norm(), 0.1);
  EXPECT_GT(toe_speed, 1.5);
  EXPECT_GT(trace[hit].t, 1.8);  // in the sweep (the backward position ends at 1.82 s)
  EXPECT_FALSE(r.fell);
  EXPECT_GT(r.distance, 3.0);
}

}  // namespace
}  // namespace kicklab::tasks
