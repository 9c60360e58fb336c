// goToTarget, stop and dribbling on the embedded simulator (issue 6), vision noise on, robot type 0 with the
// walk's sets as shipped. Ground truth (the simulator's torso and ball) measures the outcome, the agent
// sees only its noisy perception.
//
// The walk is still being tuned (about 0.1-0.3 m/s forward when these were written), so the distances are
// short and the time limits DELIBERATELY GENEROUS: a 0.1 m/s walk passes them. What can fail: a fall, not
// arriving in time, stopping away from the target (the final ground-truth distance and heading), a ball not
// pushed toward the target.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "agent/behavior/dribble.hpp"
#include "agent/behavior/go_to_target.hpp"
#include "tasks/walk_course.hpp"
#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Records when the wrapped behaviour first reported done (seconds since the task began).
struct DoneRecord {
  std::optional<double> first_done;
  double time = 0.0;
};

class Recorded : public agent::Behavior {
 public:
  Recorded(std::unique_ptr<agent::Behavior> inner, std::shared_ptr<DoneRecord> record)
      : inner_(std::move(inner)), record_(std::move(record)) {}
  std::string_view name() const override { return inner_->name(); }
  bool is_ready(const agent::BehaviorInput& in) const override { return inner_->is_ready(in); }
  bool execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) override {
    const bool done = inner_->execute(in, out);
    if (done && !record_->first_done) record_->first_done = record_->time;
    record_->time += in.game.dt;
    return done;
  }

 private:
  std::unique_ptr<agent::Behavior> inner_;
  std::shared_ptr<DoneRecord> record_;
};

struct GoResult {
  WalkRunResult run;
  DoneRecord done;
  double final_distance = 0.0;       // m, ground truth
  double final_heading_error = 0.0;  // rad, ground truth
};

GoResult go_to(const Eigen::Vector2d& target, double heading, double duration, std::uint64_t seed) {
  WalkRunConfig config;
  config.robot_type = 0;
  config.seed = seed;
  config.duration = duration;
  config.start = Eigen::Vector2d(-4.0, 0.0);
  config.start_heading_deg = 0.0;
  const agent::Parameters params = behavior_parameters(0);
  const std::vector<std::string> sets = walk_set_names(0);
  auto record = std::make_shared<DoneRecord>();
  config.task = [&]() -> std::unique_ptr<agent::Behavior> {
    auto go = std::make_unique<agent::GoToTarget>(params, sets);
    go->set_target(target, heading);
    return std::make_unique<Recorded>(std::move(go), record);
  };
  GoResult r;
  r.run = run_walk(config);
  r.done = *record;
  const WalkSample& last = r.run.track.back();
  r.final_distance = (last.position - target).norm();
  r.final_heading_error = agent::wrap_angle(heading - last.heading);
  return r;
}

// Deliberately generous (see the top): 1.5-2 m in 45 s is 0.04 m/s plus the turns.
constexpr double kGoDuration = 45.0;
// Where it stops, by ground truth: the behaviour's tolerance (0.08 m, 10 deg) plus the localization's
// error under vision noise and the settling of the last step.
constexpr double kStopDistance = 0.25;
constexpr double kStopHeading = 20.0 * kDeg;

void expect_arrives(const std::string& what, const Eigen::Vector2d& target, double heading) {
  const GoResult r = go_to(target, heading, kGoDuration, 1);
  EXPECT_FALSE(r.run.fell) << what << ": fell at " << r.run.fall_time << " s";
  EXPECT_EQ(r.run.getups_started, 0) << what;
  ASSERT_TRUE(r.done.first_done.has_value())
      << what << ": never reported arrival; final distance " << r.final_distance << " m";
  EXPECT_LT(r.final_distance, kStopDistance) << what;
  EXPECT_LT(std::abs(r.final_heading_error), kStopHeading) << what;
  std::printf("%s: arrived after %.1f s; at the end %.3f m and %.1f deg from the target\n", what.c_str(),
              *r.done.first_done, r.final_distance, r.final_heading_error / kDeg);
  ::testing::Test::RecordProperty("arrival_s", std::to_string(*r.done.first_done));
  ::testing::Test::RecordProperty("final_distance_m", std::to_string(r.final_distance));
}

TEST(GoToTargetSim, AheadStopsAtTheTarget) { expect_arrives("ahead 1.8 m", {-2.2, 0.0}, 0.0); }
TEST(GoToTargetSim, SidewaysLeftFacingAcross) { expect_arrives("left 1.5 m", {-4.0, 1.5}, 90.0 * kDeg); }
TEST(GoToTargetSim, SidewaysRightKeepingHeading) { expect_arrives("right 1.5 m", {-4.0, -1.5}, 0.0); }
TEST(GoToTargetSim, BehindTurningAround) { expect_arrives("behind 1.8 m", {-5.8, 0.3}, 180.0 * kDeg); }

// After arriving it stays: the last 3 s of the track move less than the arrival tolerance zone.
TEST(GoToTargetSim, StaysAtTheTargetOnceArrived) {
  const GoResult r = go_to({-3.0, 0.5}, 30.0 * kDeg, kGoDuration, 2);
  ASSERT_FALSE(r.run.fell);
  ASSERT_TRUE(r.done.first_done.has_value());
  ASSERT_LT(*r.done.first_done, kGoDuration - 3.0) << "arrived too late to check staying";
  const WalkRunResult& run = r.run;
  const double end = run.track.back().time;
  double drift = 0.0;
  for (const WalkSample& s : run.track) {
    if (s.time >= end - 3.0) drift = std::max(drift, (s.position - run.track.back().position).norm());
  }
  EXPECT_LT(drift, 0.1) << "moved while standing at the target";
  std::printf("stays: arrived after %.1f s, drift over the last 3 s %.3f m\n", *r.done.first_done, drift);
}

// Stop from walking: GoToTarget toward a far target, interrupted by Stop after 6 s; the robot comes to rest
// without falling and the Stop reports done (the motion layer standing).
class WalkThenStop : public agent::Behavior {
 public:
  WalkThenStop(const agent::Parameters& params, const std::vector<std::string>& sets, double walk_time,
               std::shared_ptr<DoneRecord> record)
      : go_(params, sets), walk_time_(walk_time), record_(std::move(record)) {
    go_.set_target(Eigen::Vector2d(10.0, 0.0));
  }
  std::string_view name() const override { return "WalkThenStop"; }
  bool is_ready(const agent::BehaviorInput&) const override { return true; }
  bool execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) override {
    bool done = false;
    if (record_->time < walk_time_) {
      go_.execute(in, out);
    } else {
      done = stop_.execute(in, out);
      if (done && !record_->first_done) record_->first_done = record_->time;
    }
    record_->time += in.game.dt;
    return done;
  }

 private:
  agent::GoToTarget go_;
  agent::Stop stop_;
  double walk_time_;
  std::shared_ptr<DoneRecord> record_;
};

TEST(GoToTargetSim, StopsFromWalking) {
  constexpr double kWalk = 6.0, kTotal = 10.0;
  WalkRunConfig config;
  config.duration = kTotal;
  const agent::Parameters params = behavior_parameters(0);
  const std::vector<std::string> sets = walk_set_names(0);
  auto record = std::make_shared<DoneRecord>();
  config.task = [&]() -> std::unique_ptr<agent::Behavior> {
    return std::make_unique<WalkThenStop>(params, sets, kWalk, record);
  };
  const WalkRunResult run = run_walk(config);
  EXPECT_FALSE(run.fell) << "fell at " << run.fall_time << " s";
  const double walked = forward_distance(run, 0.0, kWalk);
  EXPECT_GT(walked, 0.2) << "did not walk before the stop";  // 0.033 m/s: generous
  ASSERT_TRUE(record->first_done.has_value());
  // At rest after Stop reported done: the torso moves less than 2 cm over the last second.
  const double rest = (run.track.back().position - run.track[run.track.size() - 51].position).norm();
  EXPECT_LT(rest, 0.02);
  std::printf(
      "stop: walked %.2f m in %.0f s, stop done %.2f s after the request, last-second motion %.3f m\n",
      walked, kWalk, *record->first_done - kWalk, rest);
}

// Dribbling: the ball 0.3 m in front of the robot, the target the opponent goal; the ball must be pushed
// toward it. Generous: 0.5 m of ball progress in 40 s.
TEST(DribbleSim, PushesTheBallTowardTheGoal) {
  WalkRunConfig config;
  config.duration = 40.0;
  config.start = Eigen::Vector2d(-4.0, 0.0);
  const Eigen::Vector2d ball(-3.7, 0.0), goal(15.0, 0.0);
  const agent::Parameters params = behavior_parameters(0);
  const std::vector<std::string> sets = walk_set_names(0);
  config.task = [&]() -> std::unique_ptr<agent::Behavior> {
    return std::make_unique<agent::Dribble>(params, sets, goal);
  };
  const BallWalkResult r = run_walk_with_ball(config, ball);
  EXPECT_FALSE(r.walk.fell) << "fell at " << r.walk.fall_time << " s";
  ASSERT_FALSE(r.ball.empty());
  const Eigen::Vector2d end = r.ball.back().position;
  const double progress = (goal - ball).norm() - (goal - end).norm();
  EXPECT_GT(progress, 0.5) << "ball at " << end.transpose();
  EXPECT_LT(std::abs(end.y()), 1.0) << "ball pushed off the line";
  std::printf("dribble: ball %.2f m closer to the goal in %.0f s (now at %.2f, %.2f), robot at %.2f, %.2f\n",
              progress, config.duration, end.x(), end.y(), r.walk.track.back().position.x(),
              r.walk.track.back().position.y());
  ::testing::Test::RecordProperty("ball_progress_m", std::to_string(progress));
}

// Dribbling from the wrong side: the robot between the ball and the goal must go round the ball first;
// the ball must still end up closer to the goal, never pushed back past its start by more than 0.2 m.
TEST(DribbleSim, GoesRoundTheBallFromTheWrongSide) {
  WalkRunConfig config;
  config.duration = 60.0;
  config.start = Eigen::Vector2d(-4.0, 0.0);
  config.start_heading_deg = 180.0;
  // Time to find itself after the trainer's move (a kidnap for the localizer): with a wrong belief the
  // first steps toward the detour point go anywhere, the ball 0.5 m ahead included.
  config.settle_time = 4.0;
  const Eigen::Vector2d ball(-4.5, 0.0), goal(15.0, 0.0);
  const agent::Parameters params = behavior_parameters(0);
  const std::vector<std::string> sets = walk_set_names(0);
  config.task = [&]() -> std::unique_ptr<agent::Behavior> {
    return std::make_unique<agent::Dribble>(params, sets, goal);
  };
  const BallWalkResult r = run_walk_with_ball(config, ball);
  EXPECT_FALSE(r.walk.fell) << "fell at " << r.walk.fall_time << " s";
  double least_x = ball.x();
  for (const BallSample& s : r.ball) least_x = std::min(least_x, s.position.x());
  EXPECT_GT(least_x, ball.x() - 0.2) << "walked the ball away from the goal";
  const double progress = r.ball.back().position.x() - ball.x();
  EXPECT_GT(progress, 0.2);
  std::printf("dribble round: ball moved %.2f m toward the goal, least x %.2f\n", progress, least_x);
}

// The acceptance's random-target course for 60 s, noise on. DELIBERATELY GENEROUS for the walk of today
// (about 0.1 m/s): legs of 1-2 m and 40 s per target (CourseConfig's defaults ask 1-3 m in 30 s).
CourseConfig generous_course() {
  CourseConfig c;
  c.min_leg = 1.0;
  c.max_leg = 2.0;
  c.target_timeout = 40.0;
  return c;
}

CourseRunResult run_course(int type, std::uint64_t seed) {
  WalkRunConfig run;
  run.robot_type = type;
  run.seed = seed;
  run.duration = 60.0;
  return run_random_target_course(run, generous_course());
}

// Type 0, seed 1: no fall, no get-up, at least 2 targets reached (each with its final heading).
TEST(RandomTargetCourseSim, Type0NoFallReachesTargets) {
  const CourseRunResult r = run_course(0, 1);
  EXPECT_FALSE(r.walk.fell) << "fell at " << r.walk.fall_time << " s";
  EXPECT_EQ(r.walk.getups_started, 0);
  EXPECT_GE(r.progress.reached, 2) << r.progress.timed_out << " timed out of " << r.progress.targets;
  std::printf("course type 0 seed 1: %d targets reached, %d timed out, in 60 s\n", r.progress.reached,
              r.progress.timed_out);
  ::testing::Test::RecordProperty("reached", r.progress.reached);
}

// The acceptance itself: for each robot type, no fall (and no get-up) in 10 of 10 seeded 60 s courses (the
// seed changes the targets and the vision noise). Targets reached are printed, not asserted: type 3's walk
// (about 0.06 m/s today) reaches almost none in 40 s; Type0NoFallReachesTargets asserts reaching.
void expect_ten_of_ten(int type) {
  int falls = 0, reached = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CourseRunResult r = run_course(type, seed);
    if (r.walk.fell) ++falls;
    reached += r.progress.reached;
    EXPECT_FALSE(r.walk.fell) << "type " << type << " seed " << seed << ": fell at " << r.walk.fall_time
                              << " s";
    EXPECT_EQ(r.walk.getups_started, 0) << "type " << type << " seed " << seed;
  }
  std::printf("course type %d: %d falls in 10 runs of 60 s, %d targets reached in all\n", type, falls,
              reached);
  ::testing::Test::RecordProperty("falls", falls);
  ::testing::Test::RecordProperty("reached", reached);
}

TEST(RandomTargetCourseSim, Type0TenSeedsNoFall) { expect_ten_of_ten(0); }
TEST(RandomTargetCourseSim, Type1TenSeedsNoFall) { expect_ten_of_ten(1); }
TEST(RandomTargetCourseSim, Type2TenSeedsNoFall) { expect_ten_of_ten(2); }
TEST(RandomTargetCourseSim, Type3TenSeedsNoFall) { expect_ten_of_ten(3); }
TEST(RandomTargetCourseSim, Type4TenSeedsNoFall) { expect_ten_of_ten(4); }

// The course is seeded: the same seed hands out the same targets.
TEST(RandomTargetCourse, SameSeedSameTargets) {
  const agent::Parameters params = behavior_parameters(0);
  const std::vector<std::string> sets{"initial"};
  auto first = [&](std::uint64_t seed) {
    auto progress = std::make_shared<CourseProgress>();
    RandomTargetCourse course(params, sets, CourseConfig{}, seed, progress);
    agent::GameInfo game;
    agent::BodyState body;
    agent::SelfPose self;
    self.position = Eigen::Vector2d(-4.0, 0.0);
    agent::BallEstimate ball;
    agent::Players players;
    agent::BehaviorOutput out;
    const agent::MotionStatus motion{false, false, true, "initial", 0.34};
    course.execute(agent::BehaviorInput{game, body, self, ball, players, motion}, out);
    EXPECT_EQ(progress->targets, 1);
    const Eigen::Vector2d t = course.go_to_target().target();
    const double leg = (t - self.position).norm();
    EXPECT_GE(leg, CourseConfig{}.min_leg);
    EXPECT_LE(leg, CourseConfig{}.max_leg);
    EXPECT_LT(std::abs(t.x()), CourseConfig{}.half_length);
    EXPECT_LT(std::abs(t.y()), CourseConfig{}.half_width);
    return t;
  };
  EXPECT_EQ(first(7), first(7));
  EXPECT_NE(first(7), first(8));
}

}  // namespace
}  // namespace kicklab::tasks
