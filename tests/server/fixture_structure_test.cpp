// The perception of a beamed type-0 robot has the structure and item order of rcssserver3d's real messages
// (../shared/fixtures/rcssserver3d/agent_msgs.txt: type 0, team Test, beamed to (-3, 0), BeforeKickOff):
// the sequence of item kinds and of HJ/FRP names, with and without See.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "protocol/perception.hpp"
#include "server/simulation.hpp"
#include "shared_dir.hpp"
#include "test_agents.hpp"

using namespace kicklab;
using namespace kicklab::server;

namespace {

std::vector<std::string> structure(const protocol::Perception& p) { return protocol::perception_structure(p); }

}  // namespace

TEST(FixtureStructure, StandingBeamedRobotMatchesTheRecordedItemOrderWithAndWithoutSee) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d/agent_msgs.txt");
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> with_see;
  std::vector<std::string> without_see;
  while (std::getline(in, line)) {
    const auto p = protocol::parse_perception(line);
    if (!p.hear.empty() || p.forces.size() != 2) continue;  // standing on both feet, nothing heard
    if (p.see && with_see.empty()) with_see = structure(p);
    if (!p.see && without_see.empty()) without_see = structure(p);
  }
  ASSERT_FALSE(with_see.empty());
  ASSERT_FALSE(without_see.empty());

  // The same situation: the recorded agent's own messages (agent_msgs.txt.sent: the scene, then one reply
  // per perception: init, beam to (-3, 0), head and arm velocities, a say).
  KICKLAB_SHARED_FILE_OR_SKIP(sent_file, "fixtures/rcssserver3d/agent_msgs.txt.sent");
  std::ifstream sent_in(sent_file);
  std::vector<std::string> sent;
  while (std::getline(sent_in, line)) sent.push_back(line);
  ASSERT_GT(sent.size(), 50u);
  SimulationOptions o;
  o.seed = 4;
  Simulation sim(o);
  auto* agent =
      new test::RecordingAgent({}, [&sent](std::size_t i, std::string_view) { return sent.at(i + 1); });
  agent->set_scene(sent.at(0));
  sim.connect_inprocess(std::unique_ptr<InProcessAgent>(agent));
  for (int k = 0; k < 40; ++k) sim.cycle();  // beamed, fallen the 1.6 cm, standing on both feet
  std::vector<std::string> ours_see;
  std::vector<std::string> ours_plain;
  for (std::size_t i = 10; i < agent->perceptions.size(); ++i) {
    const auto p = protocol::parse_perception(agent->perceptions[i]);
    if (!p.hear.empty()) continue;
    ASSERT_EQ(p.forces.size(), 2u) << "perception " << i << " should have FRP on both feet";
    if (p.see && ours_see.empty()) ours_see = structure(p);
    if (!p.see && ours_plain.empty()) ours_plain = structure(p);
  }
  EXPECT_EQ(ours_see, with_see);
  EXPECT_EQ(ours_plain, without_see);
}
