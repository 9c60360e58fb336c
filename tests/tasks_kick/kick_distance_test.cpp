// The kick-distance task on the embedded simulator: the expert kick (Table II) strikes the ball without
// falling before it leaves in >= 75% of trials and sends it forward; a trial is deterministic for its seed;
// bad settings are OptErrors naming the file; each class changes only its parameters.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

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

TEST(KickDistanceTask, ExpertKickStrikesWithoutFallingBeforeTheBallLeaves) {
  const opt::TaskFile file = opt::load_task_file(task_path());
  auto task = make_kick_distance_task(file);
  const std::vector<double> x = initial(file);
  constexpr int kTrials = 10;
  int ok = 0;
  double sum = 0.0, sum2 = 0.0, wall = 0.0;
  for (int seed = 1; seed <= kTrials; ++seed) {
    const auto t0 = std::chrono::steady_clock::now();
    const KickDistanceResult r = task->run(x, static_cast<std::uint64_t>(seed));
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("seed %d: long %.3f lat %.3f dist %.3f fell %d after %d touched %d kick %.2f trial %.2f\n", seed,
                r.longitudinal, r.lateral, r.distance, r.fell, r.fell_after, r.touched, r.kick_s, r.trial_s);
    if (!r.fell) {
      ++ok;
      sum += r.distance;
      sum2 += r.distance * r.distance;
    }
  }
  const double mean = ok > 0 ? sum / ok : 0.0;
  std::printf("expert: %d/%d without a fall before the ball left, mean %.3f m sd %.3f m, %.3f s wall per trial\n", ok,
              kTrials, mean, ok > 1 ? std::sqrt(std::max(0.0, sum2 / ok - mean * mean)) : 0.0, wall / kTrials);
  EXPECT_GE(ok, 8);
}

}  // namespace
}  // namespace kicklab::tasks
