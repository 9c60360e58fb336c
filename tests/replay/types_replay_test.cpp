// Acceptance test of issue 2 item 1 for every robot type: ../shared/fixtures/rcssserver3d-physics/types.txt
// holds, for types 0..4 (one fresh rcssserver3d each, sync mode, beam noise off, vision noise on with a fixed
// seed), the first 50 percepts verbatim and the agent's replies. Each is replayed through kicklab's
// Simulation (scene, then every recorded reply right after the percept it answered) and compared percept by
// percept: the item structure with the HJ and FRP names (type 4: rlj7/llj7 and the toes rf1/lf1 in their
// places), FRP on the same cycles, hinge angles, GYR, ACC, FRP forces, and See (names and landmark
// distances).
//
// A fixture anomaly: the header and the S lines say (beam -5 0 0), but every recorded See after the beam
// puts the robot at (-1, -8) facing +x (G1R 18.37 m / G2R 17.43 m give y = -8.0, F2R 16.14 m at -7.17 deg
// gives x = -1.0; the ball at the centre spot is then 83 deg to the left, outside the view, and is never
// seen), which is where the ball-drop runs' pacing agent stands. The physics (flat field, no other bodies
// near) does not depend on where the robot stands, so the replay beams to (-1, -8) to compare the See too.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "replay_harness.hpp"
#include "shared_dir.hpp"

using namespace kicklab;
using namespace kicklab::replay;

namespace {

struct TypeRecording {
  std::map<int, std::string> percepts;  // n -> message
  std::map<int, std::string> replies;   // n -> reply to percept n
};

TypeRecording read_type(const std::filesystem::path& file, int type) {
  TypeRecording r;
  for (const auto& line : read_lines(file)) {
    if (line.size() < 2 || (line[0] != 'P' && line[0] != 'S')) continue;
    std::istringstream s(line);
    char kind = 0;
    int t = 0;
    int n = 0;
    s >> kind >> t >> n;
    if (t != type) continue;
    std::string rest;
    std::getline(s, rest);
    if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
    (kind == 'P' ? r.percepts : r.replies)[n] = rest;
  }
  return r;
}

// Percepts 2..4 carry the init and beam ACC spikes (known Simulation timing difference, see
// agent_session_test.cpp AccelerometerSpikesOfInitAndBeamAsRecorded); ACC is compared from 5 on.
constexpr std::size_t kFirstComparedAccel = 5;

constexpr const char* kWhereTheRecordedRobotStood = "(beam -1 -8 0)(syn)";

}  // namespace

class TypesReplay : public ::testing::TestWithParam<int> {};

TEST_P(TypesReplay, First50PerceptsMatchTheRecording) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d-physics/types.txt");
  const int type = GetParam();
  const TypeRecording rec = read_type(file, type);
  ASSERT_EQ(rec.percepts.size(), 50u);

  server::SimulationOptions o;
  o.seed = 12345;
  o.noise = false;
  Replay rp(o);
  const auto id = rp.connect("127.0.0.1:40003");
  rp.sim.receive(id, "(scene rsg/agent/nao/nao_hetero.rsg " + std::to_string(type) + ")");
  std::string text = rp.next(id, 5);

  std::size_t structure_bad = 0;
  std::vector<int> frp_differs;
  MaxError joint, gyro, accel, force, center, landmark;
  std::size_t sees = 0;
  for (int n = 0; n < 50; ++n) {
    ASSERT_FALSE(text.empty()) << "no percept " << n;
    const long ni = n;
    const auto ours = protocol::parse_perception(text);
    const auto theirs = protocol::parse_perception(rec.percepts.at(n));
    if (structure_without_forces(ours) != structure_without_forces(theirs) && ++structure_bad <= 2) {
      ADD_FAILURE() << "type " << type << " percept " << n << "\n ours:   " << join(structure(ours))
                    << "\n theirs: " << join(structure(theirs));
    }
    if (ours.forces.size() != theirs.forces.size()) {
      frp_differs.push_back(n);
    } else if (structure(ours) != structure(theirs)) {
      ADD_FAILURE() << "type " << type << " percept " << n
                    << ": FRP in other places\n ours:   " << join(structure(ours))
                    << "\n theirs: " << join(structure(theirs));
    }
    for (std::size_t j = 0; j < std::min(ours.joints.size(), theirs.joints.size()); ++j) {
      joint.add(ours.joints[j].angle_deg - theirs.joints[j].angle_deg, ni);
    }
    gyro.add((ours.gyro->value - theirs.gyro->value).cwiseAbs().maxCoeff(), ni);
    if (static_cast<std::size_t>(n) >= kFirstComparedAccel) {
      accel.add((ours.accel->value - theirs.accel->value).cwiseAbs().maxCoeff(), ni);
    }
    for (const auto& f : theirs.forces) {
      if (const auto* g = ours.force(f.name)) {
        force.add((g->force - f.force).cwiseAbs().maxCoeff(), ni);
        center.add((g->center - f.center).cwiseAbs().maxCoeff(), ni);
      }
    }
    EXPECT_EQ(ours.see.has_value(), theirs.see.has_value()) << "percept " << n;
    if (ours.see && theirs.see) {
      ++sees;
      std::set<std::string> on, tn;
      for (const auto& x : ours.see->objects) on.insert(x.name);
      for (const auto& x : theirs.see->objects) tn.insert(x.name);
      EXPECT_EQ(on, tn) << "type " << type << " percept " << n;
      for (const auto& t : theirs.see->objects) {
        for (const auto& x : ours.see->objects) {
          if (x.name == t.name && is_landmark(t.name)) landmark.add(x.pol.distance - t.pol.distance, ni);
        }
      }
    }
    const auto reply = rec.replies.find(n);
    ASSERT_NE(reply, rec.replies.end()) << "no recorded reply to percept " << n;
    rp.sim.receive(id, reply->second == "(beam -5 0 0)(syn)" ? kWhereTheRecordedRobotStood : reply->second);
    text = rp.next(id, 1);
  }
  std::cout << "type " << type << ": joint [deg] " << joint.text() << "\n  GYR [deg/s] " << gyro.text()
            << "\n  ACC [m/s2] " << accel.text() << "\n  FRP f [N] " << force.text() << ", c [m] "
            << center.text() << "\n  " << sees << " See, landmark distance [m] " << landmark.text()
            << "\n  FRP presence differs at " << frp_differs.size() << " percepts";
  for (int k : frp_differs) std::cout << " " << k;
  std::cout << "\n";

  EXPECT_EQ(structure_bad, 0u);
  EXPECT_TRUE(frp_differs.empty());
  EXPECT_GE(sees, 16u);
  // Measured (2026-12-14), every type: all perceptor values within one unit of the last printed digit
  // (0.01); landmark distances within 0.06 m (rcssserver3d's vision noise; kicklab's is off).
  EXPECT_LE(joint.value, 0.015);
  EXPECT_LE(gyro.value, 0.015);
  EXPECT_LE(accel.value, 0.015);
  EXPECT_LE(force.value, 0.015);
  EXPECT_LE(center.value, 0.015);
  EXPECT_LE(landmark.value, 0.1);
}

INSTANTIATE_TEST_SUITE_P(EveryType, TypesReplay, ::testing::Values(0, 1, 2, 3, 4));
