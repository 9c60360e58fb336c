// The go-to-target walk optimization task (issue 9): the seeded course (its legs, targets and kinds), the
// fitness on hand-made tracks, bad settings as OptErrors naming the file, and on the embedded simulator a
// shortened course walked with the shipped walk, the candidate's layer taking effect on the learned set.
#include <gtest/gtest.h>

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "opt/task_file.hpp"
#include "tasks/go_to_target_task.hpp"
#include "tasks/opt_task.hpp"

namespace kicklab::tasks {
namespace {

std::filesystem::path task_path() { return std::filesystem::path(KICKLAB_DATA_DIR) / "opt/tasks/go_to_target.toml"; }

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

GoToTargetSettings shipped_settings() {
  const opt::TaskFile f = opt::load_task_file(task_path());
  return GoToTargetSettings::from_toml(f.settings, f.path.string());
}

TEST(GoToTargetCourse, LegsCoverTheRunWithTargetsInTheRegionAtTheirDistances) {
  const GoToTargetSettings s = shipped_settings();
  std::map<CourseLeg::Kind, int> kinds;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const std::vector<CourseLeg> legs = make_target_course(s, seed);
    ASSERT_FALSE(legs.empty());
    EXPECT_DOUBLE_EQ(legs.front().start, 0.0);
    EXPECT_DOUBLE_EQ(legs.back().end, s.duration_s);
    Eigen::Vector2d from(s.start_x, s.start_y);
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const CourseLeg& leg = legs[i];
      if (i > 0) {
        EXPECT_DOUBLE_EQ(leg.start, legs[i - 1].end);
      }
      ++kinds[leg.kind];
      const double length = leg.end - leg.start;
      if (i + 1 < legs.size()) {
        const auto& r = leg.kind == CourseLeg::Kind::Quick ? s.quick_leg_s
                        : leg.kind == CourseLeg::Kind::Long ? s.long_leg_s
                        : leg.kind == CourseLeg::Kind::Spin ? s.spin_s
                                                            : s.stop_s;
        EXPECT_GE(length, r[0] - 1e-9);
        EXPECT_LE(length, r[1] + 1e-9);
      }
      if (leg.kind == CourseLeg::Kind::Stop || leg.kind == CourseLeg::Kind::Spin) continue;
      EXPECT_LE(std::abs(leg.target.x()), s.half_length + 1e-9);
      EXPECT_LE(std::abs(leg.target.y()), s.half_width + 1e-9);
      const auto& d = leg.kind == CourseLeg::Kind::Quick ? s.quick_distance_m : s.long_distance_m;
      EXPECT_LE((leg.target - from).norm(), d[1] + 1e-9);  // clamping into the region only shortens it
      from = leg.target;
    }
  }
  // 20 courses of 30 s: every kind, in roughly the shipped proportions (0.45 / 0.35 / 0.1 / 0.1 of the legs).
  const double total = kinds[CourseLeg::Kind::Quick] + kinds[CourseLeg::Kind::Long] + kinds[CourseLeg::Kind::Stop] +
                       kinds[CourseLeg::Kind::Spin];
  EXPECT_NEAR(kinds[CourseLeg::Kind::Quick] / total, 0.45, 0.12);
  EXPECT_NEAR(kinds[CourseLeg::Kind::Long] / total, 0.35, 0.12);
  EXPECT_NEAR(kinds[CourseLeg::Kind::Stop] / total, 0.10, 0.07);
  EXPECT_NEAR(kinds[CourseLeg::Kind::Spin] / total, 0.10, 0.07);
  // Seeded: the same seed the same course, another seed another.
  const auto a = make_target_course(s, 4), b = make_target_course(s, 4), c = make_target_course(s, 5);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].target, b[i].target);
  EXPECT_TRUE(a.size() != c.size() || a[0].end != c[0].end || a[0].target != c[0].target);
}

// A straight track at 0.5 m/s: the fitness is the progress toward each target, minus the path during a
// stop after its grace time, minus the fall penalty.
TEST(GoToTargetScore, ProgressStopsAndFallsByHand) {
  GoToTargetSettings s = shipped_settings();
  s.stop_grace_s = 1.0;
  s.stop_weight = 2.0;
  s.fall_penalty_m = 5.0;
  std::vector<CourseLeg> legs(3);
  legs[0] = {CourseLeg::Kind::Long, 0.0, 4.0, Eigen::Vector2d(10.0, 0.0)};
  legs[1] = {CourseLeg::Kind::Stop, 4.0, 7.0, Eigen::Vector2d::Zero()};
  legs[2] = {CourseLeg::Kind::Quick, 7.0, 9.0, Eigen::Vector2d(-10.0, 0.0)};
  WalkRunResult walk;
  for (int k = 0; k <= 450; ++k) {
    WalkSample sample;
    sample.time = k / 50.0;  // exact at the legs' ends
    sample.position = Eigen::Vector2d(0.5 * sample.time, 0.0);  // always toward +x
    walk.track.push_back(sample);
  }
  const GoToTargetResult r = score_target_course(s, legs, walk);
  // Leg 0: 2 m toward (10, 0). The stop: 0.5 m/s for the 2 s after its grace, 1 m. Leg 2: 1 m away from (-10, 0).
  EXPECT_NEAR(r.progress_m, 2.0 - 1.0, 1e-9);
  EXPECT_NEAR(r.stop_moved_m, 1.0, 1e-9);
  EXPECT_NEAR(r.fitness, 1.0 - 2.0 * 1.0, 1e-9);
  EXPECT_FALSE(r.fell);
  // A fall at 5 s: the track ends 1 s later; the last leg gives nothing.
  walk.fell = true;
  walk.fall_time = 5.0;
  walk.track.resize(301);  // to 6 s
  const GoToTargetResult f = score_target_course(s, legs, walk);
  EXPECT_NEAR(f.progress_m, 2.0, 1e-9);
  EXPECT_NEAR(f.stop_moved_m, 0.5 * 1.0, 1e-9);  // 5 s .. 6 s
  EXPECT_NEAR(f.fitness, 2.0 - 2.0 * 0.5 - 5.0, 1e-9);
  EXPECT_TRUE(f.fell);
}

TEST(GoToTargetTask, BadSettingsNameTheFile) {
  const std::string text = read_text(task_path());
  const auto expect_error = [&](const std::string& changed, const std::string& what) {
    try {
      make_optimization_task(opt::parse_task_file(changed, "bad_walk.toml"));
      ADD_FAILURE() << "no error for " << what;
    } catch (const opt::OptError& e) {
      EXPECT_NE(std::string(e.what()).find("bad_walk.toml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(replaced(text, "robot_type = 0", "robot_type = 0\nspeed = 3"), "speed");
  expect_error(replaced(text, "learned_set = \"initial\"", "learned_set = \"sprint\""), "learned set 'sprint'");
  expect_error(replaced(text, "walk_sets = [\"initial\"]", "walk_sets = [\"initial\", \"sprnt\"]"), "sprnt");
  expect_error(replaced(text, "stop_s = [1.0, 2.0]", "stop_s = [2.0, 1.0]"), "stop_s");
  expect_error(replaced(text, "quick_probability = 0.45", "quick_probability = 0.75"), "quick_probability");
  expect_error(replaced(text, "name = \"step_height\"", "name = \"step_hieght\""), "step_hieght");
  // held_layers: only held sets of walk_sets, TOML text the walk loads.
  expect_error(replaced(text, "noise = true", "noise = true\nheld_layers = 3"), "held_layers must be a table");
  expect_error(replaced(text, "noise = true", "noise = true\nheld_layers = { initial = \"x = 1\" }"),
               "learned set 'initial'");
  const std::string sprint_text = read_text(std::filesystem::path(KICKLAB_DATA_DIR) / "opt/tasks/sprint.toml");
  expect_error(replaced(sprint_text, "noise = true", "noise = true\nheld_layers = { positioning = \"x = 1\" }"),
               "'positioning', not one of settings.walk_sets");
  expect_error(replaced(sprint_text, "noise = true", "noise = true\nheld_layers = { initial = 7 }"),
               "held_layers.initial must be a string");
  expect_error(replaced(sprint_text, "noise = true",
                        "noise = true\nheld_layers = { initial = \"max_step_size_z = 3.0\" }"),
               "max_step_size_z");
}

// The shipped walk on a 12 s course: it walks toward its targets (positive progress), does not fall, and
// the same seed gives the same fitness; the candidate's layer is walked: much shorter steps progress less.
TEST(GoToTargetTask, ShortCourseOnTheSimulator) {
  const std::string text = replaced(read_text(task_path()), "duration_s = 30.0", "duration_s = 12.0");
  const opt::TaskFile file = opt::parse_task_file(text, task_path().string());
  auto task = make_go_to_target_task(file);
  std::vector<double> x = file.space.initial();
  const GoToTargetResult r = task->run(x, 3);
  std::printf("initial: fitness %.3f progress %.3f stop moved %.3f fell %d legs %zu\n", r.fitness, r.progress_m,
              r.stop_moved_m, r.fell, r.legs.size());
  EXPECT_FALSE(r.fell);
  EXPECT_GT(r.progress_m, 1.0);
  EXPECT_EQ(task->run(x, 3).fitness, r.fitness);
  const std::vector<std::string> names = file.space.names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "max_step_size_x") x[i] = file.space[i].min;
    if (names[i] == "max_step_size_angle") x[i] = file.space[i].min;
  }
  const GoToTargetResult slow = task->run(x, 3);
  std::printf("short steps: fitness %.3f progress %.3f fell %d\n", slow.fitness, slow.progress_m, slow.fell);
  EXPECT_LT(slow.progress_m, r.progress_m - 0.3);
  // best.params is a walk layer of the searched names.
  const std::string params = task->format_params(file.space, file.space.initial());
  const toml::table layer = toml::parse(params);
  EXPECT_EQ(layer.size(), names.size()) << params;
  EXPECT_DOUBLE_EQ(layer["max_step_size_x"].value_or(0.0), 140.2) << params;
}

// sprint.toml: the same course learning the sprint set, the goToTarget set ("initial") held: its initial
// values are the sprint set's, and the layer reaches the sprint set only (GoToTarget sprints on the long
// legs, so shorter sprint steps progress less).
// Spin legs (spin_probability): the robot turns in place at the full command, one way or the other, for
// spin_s; they score nothing, so a course of spins only is worth 0 unless the robot falls.
TEST(GoToTargetCourse, SpinLegsTurnInPlaceAndScoreNothing) {
  std::string text = read_text(task_path());
  text = replaced(text, "quick_probability = 0.45", "quick_probability = 0.0");
  text = replaced(text, "long_probability = 0.35", "long_probability = 0.0");
  text = replaced(text, "spin_probability = 0.1", "spin_probability = 1.0");
  text = replaced(text, "spin_s = [1.5, 3.0]", "spin_s = [2.0, 3.0]");
  text = replaced(text, "duration_s = 30.0", "duration_s = 8.0");
  const opt::TaskFile file = opt::parse_task_file(text, task_path().string());
  auto task = make_go_to_target_task(file);
  EXPECT_DOUBLE_EQ(task->settings().spin_probability, 1.0);
  int left = 0, right = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const CourseLeg& leg : make_target_course(task->settings(), seed)) {
      ASSERT_EQ(leg.kind, CourseLeg::Kind::Spin);
      EXPECT_TRUE(leg.turn == 1.0 || leg.turn == -1.0) << leg.turn;
      (leg.turn > 0.0 ? left : right) += 1;
    }
  }
  EXPECT_GT(left, 5);
  EXPECT_GT(right, 5);
  const GoToTargetResult r = task->run(file.space.initial(), 2);
  ASSERT_FALSE(r.fell);
  EXPECT_DOUBLE_EQ(r.fitness, 0.0);
  const CourseLeg& first = r.legs.front();
  const double turned_rad = tasks::turned(r.walk, first.start, first.end - 0.5);
  std::printf("first spin (%+.0f) over %.1f s: turned %.2f rad\n", first.turn, first.end - first.start, turned_rad);
  EXPECT_GT(turned_rad * first.turn, 0.5);  // the way it was asked, by a good part of a turn
  EXPECT_LT(tasks::forward_distance(r.walk, first.start, first.end), 0.5);
  // Too much probability in all is an error naming the keys.
  try {
    make_go_to_target_task(opt::parse_task_file(replaced(text, "quick_probability = 0.0", "quick_probability = 0.6"),
                                                task_path().string()));
    ADD_FAILURE() << "no error for probabilities over 1";
  } catch (const opt::OptError& e) {
    EXPECT_NE(std::string(e.what()).find("spin_probability"), std::string::npos) << e.what();
  }
}

// Check walks (check_walks, check_s): after the course, that many of the install rule's other walks drawn
// from the trial's seed (distinct, every kind reachable), each from standstill with the learned set; a fall
// costs fall_penalty_m and fails the trial. The shipped walk falls in none, so its fitness is the course's.
TEST(GoToTargetTask, CheckWalksRunTheInstallRulesWalksAfterTheCourse) {
  std::string text = replaced(read_text(task_path()), "duration_s = 30.0", "duration_s = 4.0");
  const std::string plain = replaced(text, "check_walks = 2", "check_walks = 0");
  text = replaced(text, "check_s = 10.0", "check_s = 3.0");
  const opt::TaskFile file = opt::parse_task_file(text, task_path().string());
  auto task = make_go_to_target_task(file);
  EXPECT_EQ(task->settings().check_walks, 2);
  EXPECT_DOUBLE_EQ(task->settings().check_s, 3.0);
  std::set<OtherWalk> seen;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const std::vector<OtherWalk> w = draw_check_walks(task->settings(), seed);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NE(w[0], w[1]);
    EXPECT_EQ(draw_check_walks(task->settings(), seed), w);
    seen.insert(w.begin(), w.end());
  }
  EXPECT_EQ(seen.size(), kInstallWalks.size());
  const GoToTargetResult r = task->run(file.space.initial(), 5);
  const opt::TaskFile plain_file = opt::parse_task_file(plain, task_path().string());
  const GoToTargetResult course = make_go_to_target_task(plain_file)->run(plain_file.space.initial(), 5);
  std::printf("course %.3f, with checks %.3f (%d of %d fell)\n", course.fitness, r.fitness, r.check_falls, r.check_runs);
  EXPECT_EQ(course.check_runs, 0);
  EXPECT_EQ(r.check_runs, 2);
  EXPECT_EQ(r.check_falls, 0);
  EXPECT_TRUE(r.check_fell.empty());
  EXPECT_DOUBLE_EQ(r.fitness, course.fitness - task->settings().fall_penalty_m * r.check_falls);
  const opt::TrialOutcome trial = task->trial(file.space.initial(), 5);
  EXPECT_DOUBLE_EQ(trial.value, r.fitness);
  EXPECT_TRUE(trial.success);
  // A set learned without checks (issue 9's goToTarget run with spins: 0.58 m/s forward, but it fell in 19
  // of 20 ten-second turns in place): with all seven check walks of 10 s, its falls are charged and fail it.
  const std::map<std::string, double> learned{
      {"max_step_size_angle", 0.7949}, {"max_step_size_x", 99.40},   {"max_step_size_y", 58.83},
      {"shift_amount", 0.6582},        {"walk_height", 206.45},      {"step_height", 73.05},
      {"fraction_still", 0.3425},      {"fraction_on_ground", 0.1911}, {"phase_length", 0.11916},
      {"default_com_pos_x", -0.1433},  {"pid_step_size_x", 0.05316}, {"pid_step_size_y", 0.05324},
      {"pid_step_size_rot", 0.05907},  {"fwd_offset", 1.1864}};
  std::string all = replaced(plain, "check_walks = 0", "check_walks = 7");
  all = replaced(all, "duration_s = 4.0", "duration_s = 2.0");
  const opt::TaskFile all_file = opt::parse_task_file(all, task_path().string());
  auto all_task = make_go_to_target_task(all_file);
  std::vector<double> x;
  for (const std::string& name : all_file.space.names()) x.push_back(learned.at(name));
  const GoToTargetResult f = all_task->run(x, 1);
  std::printf("the learned set: %d of %d check walks fell:", f.check_falls, f.check_runs);
  for (const std::string& w : f.check_fell) std::printf(" [%s]", w.c_str());
  std::printf("; course %.3f fell %d; fitness %.3f\n", f.progress_m - f.stop_moved_m, f.fell, f.fitness);
  EXPECT_EQ(f.check_runs, 7);
  EXPECT_GE(f.check_falls, 1);
  EXPECT_EQ(f.check_fell.size(), static_cast<std::size_t>(f.check_falls));
  EXPECT_NEAR(f.fitness,
              f.progress_m - f.stop_moved_m - all_task->settings().fall_penalty_m * (f.check_falls + (f.fell ? 1 : 0)),
              1e-9);
  EXPECT_FALSE(all_task->trial(x, 1).success);
  // Bad values are errors naming the key.
  for (const char* bad : {"check_walks = 8", "check_walks = 1.5", "check_s = 0.1"}) {
    const bool walks = std::string(bad).starts_with("check_walks");
    try {
      make_go_to_target_task(opt::parse_task_file(replaced(plain, walks ? "check_walks = 0" : "check_s = 10.0", bad),
                                                  task_path().string()));
      ADD_FAILURE() << "no error for " << bad;
    } catch (const opt::OptError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(bad).substr(0, 7)), std::string::npos) << e.what();
    }
  }
}

TEST(GoToTargetTask, SprintFileLearnsTheSprintSetWithTheOtherHeld) {
  const std::filesystem::path path = std::filesystem::path(KICKLAB_DATA_DIR) / "opt/tasks/sprint.toml";
  const std::string text = replaced(read_text(path), "duration_s = 24.0", "duration_s = 12.0");
  const opt::TaskFile file = opt::parse_task_file(text, path.string());
  auto task = make_go_to_target_task(file);
  EXPECT_EQ(task->settings().learned_set, "sprint");
  EXPECT_EQ(task->settings().walk_sets, (std::vector<std::string>{"initial", "sprint"}));
  std::vector<double> x = file.space.initial();
  const std::vector<std::string> names = file.space.names();
  std::size_t step_x = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) step_x = names[i] == "max_step_size_x" ? i : step_x;
  ASSERT_LT(step_x, names.size());
  EXPECT_DOUBLE_EQ(x[step_x], 128.0);  // data/params/walk/sprint.toml
  const GoToTargetResult sprint = task->run(x, 3);
  x[step_x] = file.space[step_x].min;
  const GoToTargetResult short_sprint = task->run(x, 3);
  std::printf("sprint set: progress %.3f, with 60 mm sprint steps %.3f\n", sprint.progress_m, short_sprint.progress_m);
  EXPECT_FALSE(sprint.fell);
  EXPECT_GT(sprint.progress_m, 1.0);
  EXPECT_NE(short_sprint.progress_m, sprint.progress_m);

  // A held layer (an earlier stage's goToTarget set) reaches the held set: with its steps cut to 20 mm and
  // its turn to 0.02 rad the same sprint candidate hardly turns toward a new target (the sprint set takes
  // over only within 15 degrees of it), so it makes less progress.
  const std::string held = replaced(text, "noise = true",
                                    "noise = true\nheld_layers = { initial = \"max_step_size_x = 20.0\\n"
                                    "max_step_size_angle = 0.02\" }");
  const opt::TaskFile held_file = opt::parse_task_file(held, path.string());
  auto held_task = make_go_to_target_task(held_file);
  EXPECT_EQ(held_task->settings().held_layers.size(), 1u);
  x[step_x] = 128.0;
  const GoToTargetResult slow_held = held_task->run(x, 3);
  std::printf("sprint set with a 20 mm goToTarget set held: progress %.3f\n", slow_held.progress_m);
  EXPECT_LT(slow_held.progress_m, sprint.progress_m - 0.3);
}

}  // namespace
}  // namespace kicklab::tasks

#include "tasks/drive_ball_task.hpp"

namespace kicklab::tasks {
namespace {

std::filesystem::path drive_path() {
  return std::filesystem::path(KICKLAB_DATA_DIR) / "opt/tasks/drive_ball_to_goal.toml";
}

TEST(DriveBallTask, StartsAroundTheBallAtTheirDistancesAndHeadings) {
  const opt::TaskFile f = opt::load_task_file(drive_path());
  const DriveBallSettings s = DriveBallSettings::from_toml(f.settings, f.path.string());
  double min_heading = 180.0, max_heading = -180.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const DriveBallStart st = drive_ball_start(s, seed);
    const double d = (st.position - s.ball).norm();
    EXPECT_GE(d, s.start_distance_m[0] - 1e-9);
    EXPECT_LE(d, s.start_distance_m[1] + 1e-9);
    min_heading = std::min(min_heading, st.heading_deg);
    max_heading = std::max(max_heading, st.heading_deg);
    sum += (st.position - s.ball).normalized();
  }
  EXPECT_LT(sum.norm() / 200.0, 0.2);  // all round the ball, not on one side
  EXPECT_LT(min_heading, -150.0);
  EXPECT_GT(max_heading, 150.0);
  EXPECT_EQ(drive_ball_start(s, 7).position, drive_ball_start(s, 7).position);
}

TEST(DriveBallTask, BadSettingsNameTheFile) {
  const std::string text = read_text(drive_path());
  for (const auto& [from, to, what] : std::vector<std::array<std::string, 3>>{
           {"ball_x = 0.0", "ball_x = 0.0\nball_z = 1", "ball_z"},
           {"learned_set = \"positioning\"", "learned_set = \"dribble\"", "learned set 'dribble'"},
           {"start_distance_m = [0.5, 2.0]", "start_distance_m = [0.5]", "start_distance_m"},
           {"name = \"phase_length\"", "name = \"phase_len\"", "phase_len"}}) {
    try {
      make_optimization_task(opt::parse_task_file(replaced(text, from, to), "bad_drive.toml"));
      ADD_FAILURE() << "no error for " << what;
    } catch (const opt::OptError& e) {
      EXPECT_NE(std::string(e.what()).find("bad_drive.toml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

// On the simulator: from behind the ball it dribbles the ball toward the goal; the seed gives the same run.
TEST(DriveBallTask, DribblesTowardTheGoalOnTheSimulator) {
  const opt::TaskFile file = opt::load_task_file(drive_path());
  auto task = make_drive_ball_task(file);
  double sum = 0.0;
  int falls = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const DriveBallResult r = task->run(file.space.initial(), seed);
    std::printf("seed %llu: start (%.2f, %.2f) heading %.0f: progress %.3f fell %d\n",
                static_cast<unsigned long long>(seed), r.start.position.x(), r.start.position.y(), r.start.heading_deg,
                r.progress_m, r.fell);
    sum += r.progress_m;
    falls += r.fell ? 1 : 0;
  }
  EXPECT_EQ(falls, 0);
  EXPECT_GT(sum / 3.0, 0.5);
  EXPECT_EQ(task->run(file.space.initial(), 2).fitness, task->run(file.space.initial(), 2).fitness);
}

}  // namespace
}  // namespace kicklab::tasks
