// Acceptance test of issue 2 item 1 on the exact recordings of ../shared/fixtures/rcssserver3d-physics
// (stand.txt: a type-0 Nao standing 10 s; joints.txt: an open-loop squat / arm / head program). They were
// made in sync mode with beam noise off and a fixed seed, and each line carries the agent's exact reply and
// trainer string, so the replay through kicklab's Simulation is exact in its inputs: handshake (scene ->
// init -> beam), then for every percept i the recorded trainer string (applied with the reply, in the same
// cycle: "applied to the state at T+0.02") and the 22 hinge velocities. Every column is compared: hinge
// angles, GYR, ACC, FRP centre and force per foot, game time, and on every 2nd line the monitor's torso
// position and rotation against World::torso_pose of the state the percept describes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "robot_recording.hpp"
#include "shared_dir.hpp"

using namespace kicklab;
using namespace kicklab::replay;

namespace {

struct ColumnErrors {
  std::map<std::string, MaxError> by_column;
  std::vector<long> frp_presence_differs;  // per foot and percept
  std::size_t rows = 0;
  std::size_t pose_rows = 0;

  double worst(const std::string& prefix) const {
    double w = 0.0;
    for (const auto& [n, e] : by_column) {
      if (n.rfind(prefix, 0) == 0) w = std::max(w, e.value);
    }
    return w;
  }
  double worst_of(std::initializer_list<const char*> names) const {
    double w = 0.0;
    for (const char* n : names) {
      auto it = by_column.find(n);
      if (it != by_column.end()) w = std::max(w, it->second.value);
    }
    return w;
  }
};

// Percepts 0..2 carry the init and beam ACC spikes, whose timing is a known Simulation difference
// (agent_session_test.cpp, AccelerometerSpikesOfInitAndBeamAsRecorded); ACC is compared from i = 3.
constexpr std::size_t kFirstComparedAccel = 3;

ColumnErrors replay_robot_recording(const std::filesystem::path& file) {
  const RobotRecording rec = read_robot_recording(file);
  server::SimulationOptions o;
  o.seed = 12345;
  o.noise = false;  // beam noise off, as recorded
  Replay rp(o);
  const auto id = rp.connect("127.0.0.1:40002");
  rp.sim.receive(id, "(scene rsg/agent/nao/nao_hetero.rsg 0)");
  if (rp.next(id, 5).empty()) throw std::runtime_error("no first percept");
  rp.sim.receive(id, "(init (unum 1)(teamname Ref))");
  if (rp.next(id, 1).empty()) throw std::runtime_error("no second percept");
  rp.sim.receive(id, "(beam -5 0 0)(syn)");

  ColumnErrors out;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    const std::string text = rp.next(id, 1);
    if (text.empty()) throw std::runtime_error("kicklab sent no percept " + std::to_string(i));
    const auto p = protocol::parse_perception(text);
    const auto& row = rec.rows[i];
    const bool has_pose = row.values.count("torso_x") != 0;
    const auto ours = robot_columns(p, rp.poses_before.at(id), rp.ball_before, has_pose);
    ++out.rows;
    out.pose_rows += has_pose ? 1 : 0;
    if (p.game_state->play_mode != row.play_mode) out.by_column["pm"].add(1.0, static_cast<long>(i));
    for (const auto& [name, theirs] : row.values) {
      if (name == "i" || name == "now" || name == "mon_gt" || name.rfind("ang_", 0) == 0 || name == "tilt") {
        continue;
      }
      if (name.rfind("acc_", 0) == 0 && i < kFirstComparedAccel) continue;
      auto it = ours.find(name);
      if (it == ours.end()) continue;  // FRP absent on our side: counted below
      out.by_column[name].add(it->second - theirs, static_cast<long>(i));
      if (std::getenv("KICKLAB_REPLAY_TRACE") && name == std::getenv("KICKLAB_REPLAY_TRACE")) {
        std::cout << "  " << name << " " << i << " ours " << it->second << " theirs " << theirs << "\n";
      }
    }
    for (const char* foot : {"rf", "lf"}) {
      const std::string key = std::string(foot) + "_fz";
      if ((row.values.count(key) != 0) != (ours.count(key) != 0))
        out.frp_presence_differs.push_back(static_cast<long>(i));
    }
    if (!row.trainer.empty()) rp.sim.receive_trainer(row.trainer);
    rp.sim.receive(id, hinge_reply(row.cmd));
  }
  return out;
}

// Each recording is replayed once per test binary run and shared by its tests.
const ColumnErrors& replayed(const std::filesystem::path& file) {
  static std::map<std::string, ColumnErrors> cache;
  auto it = cache.find(file.string());
  if (it == cache.end()) it = cache.emplace(file.string(), replay_robot_recording(file)).first;
  return it->second;
}

void print(const std::string& title, const ColumnErrors& e) {
  std::cout << title << ": " << e.rows << " percepts, " << e.pose_rows
            << " with a monitor pose; max |error| per column"
            << " (at percept):\n";
  int n = 0;
  for (const auto& [name, err] : e.by_column) {
    std::cout << "  " << std::setw(6) << name << " " << std::setw(10) << err.value << " (" << err.at << ")"
              << (++n % 4 == 0 ? "\n" : "");
  }
  std::cout << "\n  FRP presence differs on " << e.frp_presence_differs.size() << " foot-percepts:";
  for (std::size_t k = 0; k < std::min<std::size_t>(e.frp_presence_differs.size(), 12); ++k) {
    std::cout << " " << e.frp_presence_differs[k];
  }
  std::cout << "\n";
}

}  // namespace

TEST(PhysicsReplay, StandingNaoMatchesStandTxtInEveryColumn) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/stand.txt");
  const ColumnErrors& e = replayed(file);
  print("stand.txt", e);
  EXPECT_EQ(e.rows, 554u);
  EXPECT_EQ(e.by_column.count("pm"), 0u) << "play mode differs, first at " << e.by_column.at("pm").at;
  EXPECT_EQ(e.frp_presence_differs.size(), 0u);
  // Measured (2026-12-14): every perceptor column within one unit of the printed last digit (0.01); torso
  // position within 3.7e-6 m and rotation entries within 1.4e-7 of the monitor's 6-digit numbers.
  EXPECT_LE(e.worst_of({"gt"}), 0.005);
  EXPECT_LE(e.worst("hj"), 0.015);
  EXPECT_LE(e.worst("raj"), 0.015);
  EXPECT_LE(e.worst("laj"), 0.015);
  EXPECT_LE(e.worst("rlj"), 0.015);
  EXPECT_LE(e.worst("llj"), 0.015);
  EXPECT_LE(e.worst("gyr_"), 0.015);
  EXPECT_LE(e.worst("acc_"), 0.015);
  EXPECT_LE(e.worst_of({"rf_fx", "rf_fy", "rf_fz", "lf_fx", "lf_fy", "lf_fz"}), 0.015);
  EXPECT_LE(e.worst_of({"rf_cx", "rf_cy", "rf_cz", "lf_cx", "lf_cy", "lf_cz"}), 0.015);
  EXPECT_LE(e.worst_of({"torso_x", "torso_y", "torso_z"}), 1e-5);
  EXPECT_LE(e.worst("R"), 1e-6);
}

TEST(PhysicsReplay, JointProgramMatchesJointsTxtInEveryColumn) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/joints.txt");
  const ColumnErrors& e = replayed(file);
  print("joints.txt", e);
  EXPECT_EQ(e.rows, 453u);
  EXPECT_EQ(e.by_column.count("pm"), 0u);
  EXPECT_EQ(e.frp_presence_differs.size(), 0u);
  // Measured (2026-12-14): hinge angles within 0.01 deg all through (also hj2 bouncing in its stop), GYR
  // 0.05 deg/s, ACC 0.06 m/s^2, FRP force 0.64 N (y, at the start of the squat), centre 0.01 m; torso
  // within 4.1e-5 m, rotation entries within 2.3e-5.
  EXPECT_LE(e.worst_of({"gt"}), 0.005);
  EXPECT_LE(e.worst("hj"), 0.015);
  EXPECT_LE(e.worst("raj"), 0.015);
  EXPECT_LE(e.worst("laj"), 0.015);
  EXPECT_LE(e.worst("rlj"), 0.015);
  EXPECT_LE(e.worst("llj"), 0.015);
  EXPECT_LE(e.worst("gyr_"), 0.1);
  EXPECT_LE(e.worst("acc_"), 0.1);
  EXPECT_LE(e.worst_of({"rf_fx", "rf_fy", "rf_fz", "lf_fx", "lf_fy", "lf_fz"}), 1.0);
  EXPECT_LE(e.worst_of({"rf_cx", "rf_cy", "rf_cz", "lf_cx", "lf_cy", "lf_cz"}), 0.015);
  EXPECT_LE(e.worst_of({"torso_x", "torso_y", "torso_z"}), 1e-4);
  EXPECT_LE(e.worst("R"), 1e-4);
}

// rcssserver3d pins the ball in BeforeKickOff after the
// physics step (SoccerRuleAspect, in GameControlServer::Update), after the scene graph took the ball's pose
// from ODE; so the pinned ball shows 0.0417605 and is still pinned through the step of the cycle in which
// (playMode PlayOn) is applied (ball z 0.0415065 at the first PlayOn frame). kicklab decides the pin by the
// play mode at the end of the previous cycle, which gives the same step.
TEST(PhysicsReplay, BallIsReleasedOnTheSameStepAsRecorded) {
  for (const char* name :
       {"fixtures/rcssserver3d-physics/stand.txt", "fixtures/rcssserver3d-physics/joints.txt"}) {
    KICKLAB_SHARED_FILE_OR_SKIP(file, name);
    const ColumnErrors& e = replayed(file);
    EXPECT_LE(e.worst("ball_"), 1e-6) << name << ": ball z " << e.by_column.at("ball_z").text();
  }
}
