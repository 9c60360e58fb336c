// Acceptance test of issue 2 item 1: the one-Nao session of ../shared/fixtures/rcssserver3d (agent_msgs.txt,
// 350 perceptions from the first message to t = 8 s) replayed through kicklab's Simulation. The agent's
// recorded messages (agent_msgs.txt.sent: line 0 = scene, line k+1 = the reply to perception k) and the
// trainer commands (trainer_cmds.json) are fed back at the same points, and every perception kicklab sends
// is compared with the one rcssserver3d sent: structure, time, game state, hear, joints, GYR/ACC, FRP, See.
//
// Alignment of the trainer commands. The recorder's "cycle" counts its own monitor-loop iterations, not
// server cycles. Each command's effect shows in the recording: in monitor frame c + 2 (frames every 0.04 s,
// frame f at server time 0.64 + 0.04 f; perception k at 1.12 + 0.02 k), so it was applied at the start of
// the server cycle whose step ends at the stamp of perception v = 2c - 21, i.e. together with the agent's
// reply to perception v - 2 (the 0.04 latency). Checked against the effects: PlayOn first shows at 119,
// the score at 159, KickOff_Left at 179, dropBall's PlayOn at 199, BeforeKickOff at 269, the (agent pos)
// lift of the sleeping robot (FRP gone) at 79, the ball velocity in monitor frame 122. One exception:
// (time 100), recorder cycle 80, shows at 137 (monitor frame 81), one frame early — the recorder's loop
// slipped a frame there — so it is sent with the reply to 135.
// Noise: the recording ran with rcssserver3d's default beam noise (+-0.05 m, +-10 deg) and vision noise.
// kicklab runs with both off and is sent the beam as rcssserver3d realized it, read from the monitor frame
// after it ((beam -3 0 0) became x -3.00442, y -0.02252, rot 7.988 deg), so the See differences left are
// rcssserver3d's vision noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "protocol/monitor_decoder.hpp"
#include "replay_harness.hpp"
#include "shared_dir.hpp"

using namespace kicklab;
using namespace kicklab::replay;

namespace {

// The perception whose reply goes out together with a recorded trainer command (see the header comment).
int reply_index_for(int recorder_cycle, const std::string& command) {
  if (command.rfind("(time", 0) == 0) return 2 * recorder_cycle - 25;
  return 2 * recorder_cycle - 23;
}

// Monitor frame f shows the state at server time 0.64 + 0.04 f; frame 14 (1.20 s) is the first after the beam
// (applied in the step to 1.18 s). The torso's x, y and heading give the beam rcssserver3d applied:
// heading = rot - 90 deg for the left team (rcssserver3d.md 2.5), R = world from local, local x = right.
constexpr int kFirstFrameAfterBeam = 14;

std::string recorded_beam(const std::filesystem::path& monitor_file) {
  const auto frames = read_lines(monitor_file);
  protocol::MonitorDecoder d;
  for (int f = 0; f <= kFirstFrameAfterBeam; ++f) d.apply(frames.at(static_cast<std::size_t>(f)));
  const auto agents = d.agents();
  if (agents.size() != 1) throw std::runtime_error("expected one robot in monitor frame 14");
  const Eigen::Matrix4d& t = agents[0].torso;
  const double heading_deg = std::atan2(t(1, 0), t(0, 0)) * 180.0 / M_PI;
  std::ostringstream s;
  s.precision(9);
  s << "(beam " << t(0, 3) << " " << t(1, 3) << " " << heading_deg + 90.0 << ")(syn)";
  std::cout << "recorded beam (-3 0 0) was realized as " << s.str() << "\n";
  return s.str();
}

// The largest |difference| of a per-perception quantity over [from, to) (indices into both sessions).
template <class F>
MaxError max_error(std::size_t from, std::size_t to, F&& f) {
  MaxError e;
  for (std::size_t k = from; k < to; ++k) {
    if (auto d = f(k)) e.add(*d, static_cast<long>(k));
  }
  return e;
}

struct Session {
  std::vector<protocol::Perception> ours;
  std::vector<protocol::Perception> theirs;
};

}  // namespace

class AgentSessionReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto msgs = kicklab::testing::shared_file("fixtures/rcssserver3d/agent_msgs.txt");
    const auto sent = kicklab::testing::shared_file("fixtures/rcssserver3d/agent_msgs.txt.sent");
    const auto cmds = kicklab::testing::shared_file("fixtures/rcssserver3d/trainer_cmds.json");
    const auto mon = kicklab::testing::shared_file("fixtures/rcssserver3d/monitor_msgs.txt");
    if (!msgs || !sent || !cmds || !mon) return;
    session_ = new Session;
    run(*msgs, *sent, *cmds, *mon, *session_);
  }
  static void TearDownTestSuite() {
    delete session_;
    session_ = nullptr;
  }
  void SetUp() override {
    if (!session_) GTEST_SKIP() << "shared fixtures/rcssserver3d not found (KICKLAB_SHARED_DIR); skipping";
  }
  static void run(const std::filesystem::path& msgs_file, const std::filesystem::path& sent_file,
                  const std::filesystem::path& cmds_file, const std::filesystem::path& monitor_file,
                  Session& s);
  static const std::vector<protocol::Perception>& ours() { return session_->ours; }
  static const std::vector<protocol::Perception>& theirs() { return session_->theirs; }
  static std::size_t n() { return std::min(ours().size(), theirs().size()); }
  static Session* session_;
};

Session* AgentSessionReplay::session_ = nullptr;

void AgentSessionReplay::run(const std::filesystem::path& msgs_file, const std::filesystem::path& sent_file,
                             const std::filesystem::path& cmds_file,
                             const std::filesystem::path& monitor_file, Session& s) {
  const auto recorded = read_lines(msgs_file);
  const auto sent = read_lines(sent_file);
  const auto commands = read_trainer_commands(cmds_file);
  // The beam as rcssserver3d realized it (with its beam noise), read from the monitor frame right after it.
  const std::string beam = recorded_beam(monitor_file);
  std::multimap<int, std::string> trainer_at;  // reply index -> command
  for (const auto& [c, cmd] : commands) trainer_at.emplace(reply_index_for(c, cmd), cmd);

  server::SimulationOptions o;
  o.seed = 1;
  o.noise = false;  // beam and vision noise off: kicklab's values are the noiseless ones
  Replay rp(o);
  const auto id = rp.connect("127.0.0.1:40001");
  rp.sim.receive(id, sent.at(0));  // the scene, sent before any perception

  // KICKLAB_REPLAY_DUMP=<file>: kicklab's perceptions, one a line, for looking at a failure side by side.
  std::ofstream dump;
  if (const char* d = std::getenv("KICKLAB_REPLAY_DUMP")) dump.open(d);
  std::string ours_text = rp.next(id, 5);
  for (std::size_t k = 0; k < recorded.size() && !ours_text.empty(); ++k) {
    if (dump) dump << ours_text << "\n";
    s.ours.push_back(protocol::parse_perception(ours_text));
    s.theirs.push_back(protocol::parse_perception(recorded[k]));
    if (k + 1 >= sent.size() || k + 1 >= recorded.size()) break;
    // Reply as the recorded agent did, with the trainer commands of this slot first (same cycle, step 1).
    for (auto [it, end] = trainer_at.equal_range(static_cast<int>(k)); it != end; ++it) {
      rp.sim.receive_trainer(it->second);
    }
    rp.sim.receive(id, k == 1 ? beam : sent[k + 1]);
    ours_text = rp.next(id, 1);  // exactly one perception per cycle
  }
}

// Perception indices of the recording's phases.
constexpr std::size_t kInit = 2;          // first GS with unum/team; ACC spike of the init move
constexpr std::size_t kFirstFrp = 6;      // the beamed robot lands
constexpr std::size_t kTrainerPos = 79;   // (agent ... (pos -5 1 0.4)) lifts the sleeping robot 1.6 cm
constexpr std::size_t kTrainerMove = 99;  // (agent ... (move -6 -1 0.4 90))

TEST_F(AgentSessionReplay, EveryRecordedPerceptionGetsOneFromKicklabOneCycleApart) {
  ASSERT_EQ(ours().size(), 350u);
  ASSERT_EQ(theirs().size(), 350u);
  const auto ours_step = max_error(1, n(), [](std::size_t k) {
    return std::optional<double>(*ours()[k].time - *ours()[k - 1].time - 0.02);
  });
  const auto theirs_step = max_error(1, n(), [](std::size_t k) {
    return std::optional<double>(*theirs()[k].time - *theirs()[k - 1].time - 0.02);
  });
  std::cout << "time step - 0.02: kicklab " << ours_step.text() << ", rcssserver3d " << theirs_step.text()
            << "\n";
  EXPECT_LT(ours_step.value, 1e-9);
  EXPECT_LT(theirs_step.value, 1e-9);
}

TEST_F(AgentSessionReplay, ItemKindsAndJointNamesAreTheSameInEveryPerception) {
  std::size_t bad = 0;
  for (std::size_t k = 0; k < n(); ++k) {
    const auto a = structure_without_forces(ours()[k]);
    const auto b = structure_without_forces(theirs()[k]);
    if (a != b && ++bad <= 3)
      ADD_FAILURE() << "perception " << k << "\n ours:   " << join(a) << "\n theirs: " << join(b);
  }
  EXPECT_EQ(bad, 0u);
}

TEST_F(AgentSessionReplay, SeeComesOnTheSameCycles) {
  std::size_t sees = 0;
  for (std::size_t k = 0; k < n(); ++k) {
    EXPECT_EQ(ours()[k].see.has_value(), theirs()[k].see.has_value()) << "perception " << k;
    sees += theirs()[k].see ? 1 : 0;
  }
  EXPECT_EQ(sees, 117u);
}

TEST_F(AgentSessionReplay, GameStateFollowsEveryTrainerCommand) {
  // Play modes BeforeKickOff, PlayOn, KickOff_Left, PlayOn (dropBall), BeforeKickOff; time 100; score 2:1;
  // unum and team only in the first GS after init.
  std::set<std::string> modes;
  for (std::size_t k = 0; k < n(); ++k) {
    const auto& a = *ours()[k].game_state;
    const auto& b = *theirs()[k].game_state;
    modes.insert(b.play_mode);
    EXPECT_EQ(a.play_mode, b.play_mode) << "perception " << k;
    EXPECT_NEAR(a.game_time, b.game_time, 0.005) << "perception " << k;
    EXPECT_EQ(a.score_left, b.score_left) << "perception " << k;
    EXPECT_EQ(a.score_right, b.score_right) << "perception " << k;
    EXPECT_EQ(a.unum, b.unum) << "perception " << k;
    EXPECT_EQ(a.team, b.team) << "perception " << k;
  }
  EXPECT_EQ(modes.size(), 3u);
  EXPECT_TRUE(theirs()[kInit].game_state->unum.has_value());
}

TEST_F(AgentSessionReplay, HearSelfOnTheSameCycleWithTheSameText) {
  std::size_t heard = 0;
  for (std::size_t k = 0; k < n(); ++k) {
    const auto& a = ours()[k].hear;
    const auto& b = theirs()[k].hear;
    ASSERT_EQ(a.size(), b.size()) << "perception " << k;
    for (std::size_t h = 0; h < a.size(); ++h) {
      ++heard;
      EXPECT_EQ(a[h].message, b[h].message);
      EXPECT_EQ(a[h].team, b[h].team);
      EXPECT_EQ(a[h].self, b[h].self);
      EXPECT_NEAR(a[h].time, b[h].time, 0.005);
    }
  }
  EXPECT_EQ(heard, 1u);  // (say hello123) in the reply to perception 9, heard at 11
}

TEST_F(AgentSessionReplay, JointAnglesTrackTheMotorVelocities) {
  const auto e = max_error(0, n(), [](std::size_t k) -> std::optional<double> {
    double worst = 0.0;
    for (std::size_t j = 0; j < ours()[k].joints.size() && j < theirs()[k].joints.size(); ++j) {
      worst = std::max(worst, std::abs(ours()[k].joints[j].angle_deg - theirs()[k].joints[j].angle_deg));
    }
    return worst;
  });
  std::cout << "joint angle error [deg]: " << e.text() << "\n";
  EXPECT_LE(e.value, 0.015);  // both printed with 2 decimals; kicklab measured 0.00
}

namespace {
std::optional<double> gyro_error(std::size_t k, const std::vector<protocol::Perception>& a,
                                 const std::vector<protocol::Perception>& b) {
  return (a[k].gyro->value - b[k].gyro->value).cwiseAbs().maxCoeff();
}
std::optional<double> accel_error(std::size_t k, const std::vector<protocol::Perception>& a,
                                  const std::vector<protocol::Perception>& b) {
  return (a[k].accel->value - b[k].accel->value).cwiseAbs().maxCoeff();
}
// |f| difference summed over the feet both report.
std::optional<double> force_error(std::size_t k, const std::vector<protocol::Perception>& a,
                                  const std::vector<protocol::Perception>& b) {
  std::optional<double> worst;
  for (const auto& f : b[k].forces) {
    if (const auto* g = a[k].force(f.name))
      worst = std::max(worst.value_or(0.0), std::abs(g->force.norm() - f.force.norm()));
  }
  return worst;
}
std::string feet(const protocol::Perception& p) {
  std::string s;
  for (const auto& f : p.forces) s += f.name + " ";
  return s.empty() ? "-" : s;
}
}  // namespace

TEST_F(AgentSessionReplay, GyroAccelAndFootForcesMatchWhileTheRobotIsAwake) {
  // From the landing of the beamed robot to the trainer's lift: the robot moves its head and arms, stops and
  // stands. (The ACC of the init and beam teleports is checked below.)
  const auto& a = ours();
  const auto& b = theirs();
  const auto g = max_error(kInit + 3, kTrainerPos, [&](std::size_t k) { return gyro_error(k, a, b); });
  const auto c = max_error(kInit + 3, kTrainerPos, [&](std::size_t k) { return accel_error(k, a, b); });
  const auto f = max_error(kInit + 3, kTrainerPos, [&](std::size_t k) { return force_error(k, a, b); });
  std::cout << "perceptions 5..78: GYR error [deg/s] " << g.text() << ", ACC error [m/s2] " << c.text()
            << ", FRP |f| error [N] " << f.text() << "\n";
  EXPECT_LE(g.value, 0.015);  // measured 0.01 (one unit of the last printed digit)
  EXPECT_LE(c.value, 0.03);   // measured 0.02
  EXPECT_LE(f.value, 0.05);   // measured 0.011
}

// rcssserver3d builds the robot one cycle before the first percept (so at init it has fallen two steps:
// ACC 29.42 = 3 g) and runs the beam after the accelerometer sample (ACC 0.00 then 9.81); kicklab's
// Simulation does the same (World::MoveTiming::AfterAccelSample for the beam).
TEST_F(AgentSessionReplay, AccelerometerSpikesOfInitAndBeamAsRecorded) {
  for (std::size_t k = 0; k < kFirstFrp + 2; ++k) {
    EXPECT_NEAR(ours()[k].accel->value.z(), theirs()[k].accel->value.z(), 0.015)
        << "perception " << k << " (init move shows at " << kInit << ", beam at " << kInit + 1 << ")";
  }
}

// rcssserver3d keeps sending FRP, with the last values (22.59 / 22.60 N), while the idle robot is
// auto-disabled (perceptions ~53..78: every value frozen), and drops it only when the trainer's (pos ..)
// lifts the sleeping robot off the ground (79: it then hangs, ACC 9.81, no free fall). So does kicklab.
TEST_F(AgentSessionReplay, FootForceSensorsReportOnTheSameCyclesUntilTheTrainerMove) {
  std::vector<std::size_t> differ;
  for (std::size_t k = 0; k < kTrainerMove; ++k) {
    if (feet(ours()[k]) != feet(theirs()[k])) differ.push_back(k);
  }
  std::string list;
  for (auto k : differ) list += std::to_string(k) + " ";
  EXPECT_TRUE(differ.empty()) << differ.size() << " perceptions differ in FRP presence: " << list;
  EXPECT_EQ(feet(theirs()[kFirstFrp - 1]), "-");
  EXPECT_EQ(feet(theirs()[kFirstFrp]), "rf lf ");
  EXPECT_EQ(feet(ours()[kFirstFrp]), "rf lf ");
}

// rcssserver3d's (agent .. (move x y z ang)) moves and rotates the sleeping robot without waking it, like
// (pos ..): it keeps hanging at z = 0.4 (ACC 9.81, GYR 0, no FRP to the end). World::place_robot does not
// wake a sleeping robot either.
TEST_F(AgentSessionReplay, TrainerMoveLeavesTheSleepingRobotHanging) {
  const auto& a = ours();
  const auto& b = theirs();
  const auto c = max_error(kTrainerMove, n(), [&](std::size_t k) { return accel_error(k, a, b); });
  const auto g = max_error(kTrainerMove, n(), [&](std::size_t k) { return gyro_error(k, a, b); });
  std::size_t frp = 0;
  for (std::size_t k = kTrainerMove; k < n(); ++k) frp += feet(a[k]) != feet(b[k]) ? 1 : 0;
  std::cout << "after the trainer move: ACC error " << c.text() << ", GYR error " << g.text()
            << ", FRP presence differs on " << frp << " perceptions\n";
  EXPECT_LE(c.value, 0.015);
  EXPECT_LE(g.value, 0.015);
  EXPECT_EQ(frp, 0u);
}

TEST_F(AgentSessionReplay, SeeListsTheSameObjectsAtTheSameDistances) {
  // rcssserver3d adds vision noise (sigma 0.0965 % of the distance, 0.148 deg theta, 0.1225 deg phi, plus a
  // calibration offset up to 5 mm per axis); kicklab's is off, so the differences are their noise.
  MaxError dist, rel, theta, ball;
  double sum_abs = 0.0;
  std::size_t count = 0;
  std::size_t sees = 0;
  for (std::size_t k = 0; k < n(); ++k) {
    const auto& a = ours()[k].see;
    const auto& b = theirs()[k].see;
    if (!a || !b) continue;
    ++sees;
    std::set<std::string> an, bn;
    for (const auto& x : a->objects) an.insert(x.name);
    for (const auto& x : b->objects) bn.insert(x.name);
    for (const auto& p : a->players) an.insert("P " + p.team + " " + std::to_string(p.id));
    for (const auto& p : b->players) bn.insert("P " + p.team + " " + std::to_string(p.id));
    EXPECT_EQ(an, bn) << "perception " << k;
    for (const auto& t : b->objects) {
      for (const auto& x : a->objects) {
        if (x.name != t.name) continue;
        const long ki = static_cast<long>(k);
        if (is_landmark(t.name)) {
          dist.add(x.pol.distance - t.pol.distance, ki);
          rel.add((x.pol.distance - t.pol.distance) / t.pol.distance, ki);
          theta.add(x.pol.theta_deg - t.pol.theta_deg, ki);
          sum_abs += std::abs(x.pol.distance - t.pol.distance);
          ++count;
        } else if (t.name == "B") {
          ball.add(x.pol.distance - t.pol.distance, ki);
        }
      }
    }
  }
  std::cout << sees << " See: landmark distance error [m] " << dist.text() << " (mean |e| "
            << (count ? sum_abs / static_cast<double>(count) : 0.0) << "), relative " << rel.text()
            << ", theta [deg] " << theta.text() << ", ball distance [m] " << ball.text() << "\n";
  EXPECT_EQ(sees, 117u);
  EXPECT_GT(count, 300u);
  EXPECT_LE(dist.value, 0.1);  // 4 sigma at 20 m plus the calibration offset
  EXPECT_LE(rel.value, 0.005);
  EXPECT_LE(sum_abs / static_cast<double>(count), 0.02);
  EXPECT_LE(theta.value, 0.6);  // 4 sigma
  EXPECT_LE(ball.value, 0.05);
}
