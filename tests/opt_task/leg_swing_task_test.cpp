// The leg-swing example task on the embedded simulator: the expert's swing kicks the ball without falling,
// a slow swing falls (a failed trial worth 0), a trial is a pure function of (x, seed), the seed moves the
// ball, and bad settings are errors naming the file.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "opt/task_file.hpp"
#include "shared_dir.hpp"
#include "tasks/leg_swing_task.hpp"
#include "tasks/opt_task.hpp"

namespace {

using kicklab::opt::load_task_file;
using kicklab::opt::OptError;
using kicklab::opt::TaskFile;

TaskFile leg_swing_file() { return load_task_file(kicklab::testing::source_dir() / "data/opt/tasks/leg_swing.toml"); }

kicklab::tasks::LegSwingTask make_task(const TaskFile& f) {
  return kicklab::tasks::LegSwingTask(kicklab::tasks::LegSwingSettings::from_toml(f.settings, f.path.string()),
                                      f.space.names());
}

TEST(LegSwingTask, TheExpertsSwingKicksWithoutFalling) {
  const TaskFile f = leg_swing_file();
  auto task = make_task(f);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = task.run(f.space.initial(), 7);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.fell);
  EXPECT_GT(r.distance, 0.2);
  EXPECT_LT(r.distance, 5.0);
  EXPECT_GT(r.swing_s, 1.0);  // the skill ran to its end
  // A trial well under a second of wall time (issue 7's example task); generous for a busy machine.
  EXPECT_LT(wall, 3.0);
  const auto o = task.trial(f.space.initial(), 7);
  EXPECT_TRUE(o.success);
  EXPECT_EQ(o.value, r.distance);
}

TEST(LegSwingTask, ASlowSwingFallsAndCountsZero) {
  const TaskFile f = leg_swing_file();
  auto task = make_task(f);
  const auto r = task.run({0.3, 20.0}, 7);
  EXPECT_TRUE(r.fell);
  const auto o = task.trial({0.3, 20.0}, 7);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.value, 0.0);
}

TEST(LegSwingTask, ATrialIsAFunctionOfParametersAndSeed) {
  const TaskFile f = leg_swing_file();
  auto task = make_task(f);
  auto other = make_task(f);  // another process's task object
  const std::vector<double> x{1.0, 50.0};
  const double first = task.trial(x, 3).value;
  EXPECT_EQ(task.trial(x, 3).value, first);
  EXPECT_EQ(other.trial(x, 3).value, first);
  // The seed's ball offset changes the contact.
  std::set<double> values;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) values.insert(task.trial(x, seed).value);
  EXPECT_GE(values.size(), 3u);
}

TEST(LegSwingTask, RegisteredAndCheckedSettings) {
  EXPECT_EQ(kicklab::tasks::optimization_task_names(),
            (std::vector<std::string>{"drive-ball-to-goal", "go-to-target", "kick-approach", "kick-distance", "leg-swing"}));
  TaskFile f = leg_swing_file();
  EXPECT_EQ(kicklab::tasks::make_optimization_task(f)->name(), "leg-swing");
  const std::string params = kicklab::tasks::make_optimization_task(f)->format_params(f.space, {1.5, 40.0});
  EXPECT_EQ(params, "# leg-swing: the best swing found (degrees)\n[leg_swing]\nswing_scale = 1.5\nforward_deg = 40\n");

  TaskFile unknown = f;
  unknown.task = "arm-wave";
  EXPECT_THROW(kicklab::tasks::make_optimization_task(unknown), OptError);
  TaskFile extra = f;
  extra.settings.insert("colour", 3);
  try {
    kicklab::tasks::make_optimization_task(extra);
    FAIL() << "no error";
  } catch (const OptError& e) {
    EXPECT_NE(std::string(e.what()).find("colour"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("leg_swing.toml"), std::string::npos) << e.what();
  }
  TaskFile missing = f;
  missing.settings.erase("roll_time_s");
  EXPECT_THROW(kicklab::tasks::make_optimization_task(missing), OptError);
  // A searched parameter the skill does not know of is fine, one it reads but the space lacks is not.
  TaskFile renamed = load_task_file(f.path);
  kicklab::opt::SearchSpace space({{"swing_speed", 0.2, 3.0, 1.0}, {"forward_deg", 0.0, 80.0, 45.0}});
  renamed.space = space;
  EXPECT_THROW(kicklab::tasks::make_optimization_task(renamed), OptError);
}

}  // namespace
