// MonitorScene against rcssserver3d's recordings: the empty field and a one-Nao session (monitor_msgs.txt),
// and a three-robot game with a type-4 Nao, a goal, a kill and a repos (rules_monitor_msgs.txt). The scene
// is driven with what the recording shows (robots, team assignments, predicates, poses read back with
// protocol::MonitorDecoder), and every message it writes is compared with the recorded one, byte for byte.
#include "sim/monitor_scene.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "protocol/monitor_decoder.hpp"
#include "shared_dir.hpp"
#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

using protocol::MonitorDecoder;

std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

Eigen::Isometry3d iso(const Eigen::Matrix4d& m) {
  Eigen::Isometry3d i;
  i.matrix() = m;
  return i;
}

// World pose of the recorded ball TRF (rotation included).
Eigen::Isometry3d recorded_ball(const MonitorDecoder& d) {
  for (const auto& n : d.nodes())
    if (!n.load.empty() && n.load[0] == "models/soccerball.obj") return iso(d.world(n.parent));
  ADD_FAILURE() << "no ball in the recording";
  return Eigen::Isometry3d::Identity();
}

// Drives a MonitorScene from a recording and counts the messages it reproduces exactly.
class Replay {
 public:
  Replay() : data_(default_monitor_scene_data()), scene_(data_) {}

  struct Result {
    std::size_t messages = 0, identical = 0;
    std::vector<std::size_t> different;
  };

  Result run(const std::vector<std::string>& recording) {
    Result res;
    for (std::size_t i = 0; i < recording.size(); ++i) {
      const auto kind = ref_.apply(recording[i]);
      if (kind == MonitorDecoder::Kind::FullState) sync_robots();
      copy_predicates();
      const std::string ours = scene_.next_message(
          recorded_ball(ref_), [&](std::size_t id, std::size_t body) { return poses_.at(id).at(body); });
      ++res.messages;
      if (ours == recording[i]) {
        ++res.identical;
      } else {
        res.different.push_back(i);
        if (res.different.size() <= 3) {
          std::size_t at = 0;
          while (at < ours.size() && at < recording[i].size() && ours[at] == recording[i][at]) ++at;
          const std::size_t from = at > 60 ? at - 60 : 0;
          std::printf("message %zu differs at byte %zu (sizes %zu / %zu):\n  ours: ...%s\n  rec:  ...%s\n", i,
                      at, ours.size(), recording[i].size(), ours.substr(from, 140).c_str(),
                      recording[i].substr(from, 140).c_str());
        }
      }
    }
    return res;
  }

  MonitorScene& scene() { return scene_; }

 private:
  // The recorded agents: the top-level TRFs after the ball's, each a robot (with a naobody mesh) or an
  // agent still without body (no children).
  struct RecordedAgent {
    int top = -1;
    int type = -1;  // -1: no body yet
    protocol::Side side = protocol::Side::None;
    int unum = 0;
  };
  std::vector<RecordedAgent> recorded_agents() const {
    const auto& nodes = ref_.nodes();
    int ball_top = -1;
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      if (!nodes[n].load.empty() && nodes[n].load[0] == "models/soccerball.obj") {
        ball_top = nodes[n].parent;
        while (nodes[static_cast<std::size_t>(ball_top)].parent >= 0)
          ball_top = nodes[static_cast<std::size_t>(ball_top)].parent;
      }
    }
    std::vector<RecordedAgent> out;
    for (std::size_t n = static_cast<std::size_t>(ball_top) + 1; n < nodes.size(); ++n)
      if (nodes[n].parent < 0) out.push_back({static_cast<int>(n)});
    for (const auto& a : ref_.agents()) {
      const int top = nodes.at(static_cast<std::size_t>(a.node)).parent;
      for (auto& r : out) {
        if (r.top != top) continue;
        r.type = a.robot_type;
        r.side = a.side;
        r.unum = a.unum.value_or(0);
      }
    }
    return out;
  }

  // Robots as the recorded full state lists them: add the new ones (by type), drop the gone ones, assign
  // teams.
  void sync_robots() {
    const auto agents = recorded_agents();
    std::vector<std::size_t> ids;
    std::vector<std::pair<std::size_t, int>> ranks;
    std::size_t j = 0;  // walks the previous ranks: robots keep their order, removed ones drop out
    for (const auto& a : agents) {
      while (j < ranks_.size() && !(ranks_[j].second == a.type || (ranks_[j].second == -1 && a.type >= 0))) {
        scene_.remove_robot(ranks_[j].first);
        models_.erase(ranks_[j].first);
        ++j;
      }
      std::size_t id = 0;
      if (j < ranks_.size()) {
        id = ranks_[j++].first;
      } else {
        id = next_id_++;
        scene_.add_agent(id);
      }
      if (a.type >= 0 && !models_.count(id)) {
        models_.emplace(id, robot::load_nao(a.type));
        scene_.add_robot(id, models_.at(id));
      }
      if (a.side != protocol::Side::None || a.unum) scene_.set_robot_team(id, a.side, a.unum);
      ids.push_back(id);
      ranks.emplace_back(id, a.type);
    }
    for (; j < ranks_.size(); ++j) {
      scene_.remove_robot(ranks_[j].first);
      models_.erase(ranks_[j].first);
    }
    ranks_ = ranks;
    scene_.request_full_state();
  }

  void copy_predicates() {
    const auto& p = ref_.predicates();
    auto& g = scene_.game();
    g.time = p.time;
    g.half = p.half;
    g.score_left = p.score_left;
    g.score_right = p.score_right;
    g.play_mode = p.play_mode;
    g.team_left = p.team_left;
    g.team_right = p.team_right;
    g.pass_mode_score_wait_left = p.pass_mode_score_wait_left;
    g.pass_mode_score_wait_right = p.pass_mode_score_wait_right;
    g.new_fouls = p.fouls;
    // Poses: the children of each robot's top-level TRF are its bodies, in the data's order for its type.
    const auto agents = recorded_agents();
    poses_.clear();
    std::optional<std::size_t> selected;
    for (std::size_t k = 0; k < agents.size() && k < ranks_.size(); ++k) {
      const std::size_t id = ranks_[k].first;
      if (!models_.count(id)) continue;
      const robot::RobotModel& model = models_.at(id);
      std::vector<int> trfs;
      for (std::size_t n = 0; n < ref_.nodes().size(); ++n) {
        const auto& node = ref_.nodes()[n];
        if (node.parent == agents[k].top) trfs.push_back(static_cast<int>(n));
        if (node.visible && node.materials.size() == 1 && node.materials[0] == "matSelect") {
          int top = node.parent;
          while (ref_.nodes()[static_cast<std::size_t>(top)].parent >= 0)
            top = ref_.nodes()[static_cast<std::size_t>(top)].parent;
          if (top == agents[k].top) selected = id;
        }
      }
      std::vector<std::size_t> bodies;
      for (const auto& entry : data_.robot)
        if (entry.types.empty() ||
            std::find(entry.types.begin(), entry.types.end(), model.type) != entry.types.end())
          bodies.push_back(model.body_by_name(entry.body));
      ASSERT_EQ(trfs.size(), bodies.size()) << "robot " << k;
      auto& p_of = poses_[id];
      p_of.assign(model.bodies.size(), Eigen::Isometry3d::Identity());
      for (std::size_t b = 0; b < bodies.size(); ++b) p_of[bodies[b]] = iso(ref_.world(trfs[b]));
    }
    scene_.select_robot(selected);
  }

  MonitorSceneData data_;
  MonitorScene scene_;
  MonitorDecoder ref_;
  std::map<std::size_t, robot::RobotModel> models_;
  std::map<std::size_t, std::vector<Eigen::Isometry3d>> poses_;
  std::vector<std::pair<std::size_t, int>> ranks_;  // (id, type or -1 without body) by rank in the scene
  std::size_t next_id_ = 100;
};

TEST(MonitorScene, EmptyFieldIsTheRecordedFullStateAndUpdates) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d/monitor_msgs.txt");
  const auto rec = read_lines(file);
  ASSERT_GE(rec.size(), 3u);
  MonitorScene scene(default_monitor_scene_data());
  const auto no_robot = [](std::size_t, std::size_t) -> Eigen::Isometry3d {
    ADD_FAILURE() << "no robot expected";
    return Eigen::Isometry3d::Identity();
  };
  const Eigen::Isometry3d ball(Eigen::Translation3d(0, 0, 0.0402764));
  const std::string full = scene.next_message(ball, no_robot);
  EXPECT_EQ(full, rec[0]);  // every byte: predicates, 61 static nodes and the ball
  MonitorDecoder ours, theirs;
  ours.apply(full);
  theirs.apply(rec[0]);
  EXPECT_EQ(ours.nodes().size(), theirs.nodes().size());
  // The first update announces every mesh's visibility, the next ones do not.
  EXPECT_EQ(scene.next_message(ball, no_robot), rec[1]);
  EXPECT_EQ(scene.next_message(ball, no_robot), rec[2]);

  // A moved ball: its SLT and nothing else.
  scene.game().time = 0.04;
  Eigen::Isometry3d moved = ball;
  moved.translate(Eigen::Vector3d(1.5, -0.25, 0));
  const std::string upd = scene.next_message(moved, no_robot);
  std::size_t slts = 0;
  for (std::size_t at = upd.find("(SLT"); at != std::string::npos; at = upd.find("(SLT", at + 1)) ++slts;
  EXPECT_EQ(slts, 1u);
  EXPECT_EQ(upd.substr(0, upd.find("(RDS")), "((time 0.04))");
  ours.apply(upd);
  ASSERT_TRUE(ours.ball_position());
  EXPECT_NEAR(ours.ball_position()->x(), 1.5, 1e-6);
  EXPECT_NEAR(ours.ball_position()->y(), -0.25, 1e-6);
  EXPECT_EQ(upd.size(), rec[2].size() +
                            std::string(" (SLT 1 0 0 0 0 1 0 0 0 0 1 0 1.5 -0.25 0.0402764 1)").size() +
                            std::string("0.04").size() - 1);
}

TEST(MonitorScene, OneNaoFullStateHasTheRecordedStructureAndPoses) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d/monitor_msgs.txt");
  const auto rec = read_lines(file);
  ASSERT_GE(rec.size(), 15u);
  MonitorDecoder theirs;
  for (int i = 0; i <= 14; ++i)
    theirs.apply(rec[static_cast<std::size_t>(i)]);  // 14: the Nao after init and beam
  ASSERT_EQ(theirs.agents().size(), 1u);

  const robot::RobotModel nao = robot::load_nao(0);
  MonitorScene scene(default_monitor_scene_data());
  scene.add_robot(7, nao);
  scene.set_robot_team(7, protocol::Side::Left, 1);
  scene.game().team_left = "Test";
  // Body poses: a standing Nao's zero posture moved to the recorded torso pose.
  const Eigen::Isometry3d torso = iso(theirs.agents()[0].torso);
  const auto pose = [&](std::size_t, std::size_t body) {
    return torso * Eigen::Isometry3d(Eigen::Translation3d(nao.bodies.at(body).position));
  };
  const Eigen::Isometry3d ball(Eigen::Translation3d(0, 0, 0.0417605));
  const std::string full = scene.next_message(ball, pose);
  MonitorDecoder ours;
  ASSERT_EQ(ours.apply(full), MonitorDecoder::Kind::FullState);
  ASSERT_EQ(ours.nodes().size(), theirs.nodes().size());
  for (std::size_t i = 0; i < ours.nodes().size(); ++i) {
    const auto& a = ours.nodes()[i];
    const auto& b = theirs.nodes()[i];
    EXPECT_EQ(a.type, b.type) << "node " << i;
    EXPECT_EQ(a.parent, b.parent) << "node " << i;
    EXPECT_EQ(a.load, b.load) << "node " << i;
    EXPECT_EQ(a.materials, b.materials) << "node " << i;
    EXPECT_EQ(a.visible, b.visible) << "node " << i;
    EXPECT_EQ(a.transparent, b.transparent) << "node " << i;
    EXPECT_EQ(a.scale.has_value(), b.scale.has_value()) << "node " << i;
    if (a.scale && b.scale) {
      EXPECT_LT((*a.scale - *b.scale).norm(), 1e-9) << "node " << i;
    }
  }
  const auto agents = ours.agents();
  ASSERT_EQ(agents.size(), 1u);
  EXPECT_EQ(agents[0].robot_type, 0);
  EXPECT_EQ(agents[0].side, protocol::Side::Left);
  EXPECT_EQ(agents[0].unum, 1);
  EXPECT_LT((agents[0].position() - theirs.agents()[0].position()).norm(), 1e-5);
  EXPECT_NEAR(ours.ball_position()->z(), 0.0417605, 1e-7);
  // The head body is where the model puts it: 0.155 above the torso centre, as in the recording.
  int head = -1;
  for (std::size_t i = 0; i < ours.nodes().size(); ++i)
    if (!ours.nodes()[i].load.empty() && ours.nodes()[i].load[0] == "models/naohead.obj")
      head = static_cast<int>(i);
  ASSERT_GE(head, 0);
  const int head_body =
      ours.nodes()[static_cast<std::size_t>(ours.nodes()[static_cast<std::size_t>(head)].parent)].parent;
  EXPECT_LT((ours.world(head_body).block<3, 1>(0, 3) - theirs.world(head_body).block<3, 1>(0, 3)).norm(),
            2e-3);
  EXPECT_EQ(full.substr(0, full.find("(RSG")), rec[14].substr(0, rec[14].find("(RSG")));  // predicates, exact
}

TEST(MonitorScene, OneNaoSessionReproducedByteForByte) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d/monitor_msgs.txt");
  const auto rec = read_lines(file);
  Replay replay;
  const auto res = replay.run(rec);
  std::printf("monitor_msgs.txt: %zu of %zu messages identical\n", res.identical, res.messages);
  EXPECT_TRUE(res.different.empty());
}

TEST(MonitorScene, ThreeRobotGameWithType4ReproducedByteForByte) {
  KICKLAB_SHARED_FILE_OR_SKIP(file, "fixtures/rcssserver3d/rules_monitor_msgs.txt");
  const auto rec = read_lines(file);
  Replay replay;
  const auto res = replay.run(rec);
  std::printf("rules_monitor_msgs.txt: %zu of %zu messages identical\n", res.identical, res.messages);
  for (std::size_t i : res.different) std::printf("  differs: message %zu\n", i);
  EXPECT_TRUE(res.different.empty());
}

TEST(MonitorScene, RobotChangesForceFullStates) {
  MonitorScene scene(default_monitor_scene_data());
  const robot::RobotModel nao = robot::load_nao(4);
  const auto pose = [](std::size_t, std::size_t) { return Eigen::Isometry3d::Identity(); };
  const Eigen::Isometry3d ball = Eigen::Isometry3d::Identity();
  EXPECT_NE(scene.next_message(ball, pose).find("(RSG 0 1)"), std::string::npos);
  EXPECT_NE(scene.next_message(ball, pose).find("(RDS 0 1)"), std::string::npos);
  scene.add_robot(1, nao);
  const std::string with = scene.next_message(ball, pose);
  EXPECT_NE(with.find("(RSG 0 1)"), std::string::npos);
  EXPECT_NE(with.find("models/naobody4.obj"), std::string::npos);
  EXPECT_NE(with.find("(sSc 0.08 0.0228259 0.04)"), std::string::npos);  // the toe
  const std::string upd = scene.next_message(ball, pose);
  EXPECT_NE(upd.find("(RDS 0 1)"), std::string::npos);
  EXPECT_NE(upd.find("(setVisible 1)"), std::string::npos);  // the new robot's meshes, once
  EXPECT_EQ(scene.next_message(ball, pose).find("setVisible"), std::string::npos);
  scene.set_robot_team(1, protocol::Side::Right, 5);
  const std::string team = scene.next_message(ball, pose);
  EXPECT_NE(team.find("(RSG 0 1)"), std::string::npos);
  EXPECT_NE(team.find("(resetMaterials matNum5 matRight naowhite)"), std::string::npos);
  scene.remove_robot(1);
  const std::string gone = scene.next_message(ball, pose);
  EXPECT_NE(gone.find("(RSG 0 1)"), std::string::npos);
  EXPECT_EQ(gone.find("naobody"), std::string::npos);
  scene.request_full_state();
  EXPECT_NE(scene.next_message(ball, pose).find("(RSG 0 1)"), std::string::npos);
  EXPECT_THROW(scene.set_robot_team(9, protocol::Side::Left, 1), std::invalid_argument);
}

// Every robot type gets its meshes: types 0-3 the 23 bodies with their own naobody/upperarm/shank meshes,
// type 4 also the two toes (25 bodies), as rcssserver3d's RSG files name them.
TEST(MonitorScene, EveryRobotTypeHasItsMeshes) {
  for (int type = 0; type <= 4; ++type) {
    MonitorScene scene(default_monitor_scene_data());
    const robot::RobotModel nao = robot::load_nao(type);
    scene.add_robot(1, nao);
    const auto pose = [](std::size_t, std::size_t) { return Eigen::Isometry3d::Identity(); };
    const std::string full = scene.next_message(Eigen::Isometry3d::Identity(), pose);
    const std::string t = std::to_string(type);
    EXPECT_NE(full.find("models/naobody" + t + ".obj"), std::string::npos) << type;
    EXPECT_NE(full.find("models/rupperarm" + t + ".obj"), std::string::npos) << type;
    EXPECT_NE(full.find("models/lshank" + t + ".obj"), std::string::npos) << type;
    // 36 top-level static nodes (2 lights, field, sky, 2 goals, 4 walls, 4 flags, 21 lines, the ball), then
    // the robot
    ASSERT_EQ(scene.scene().size(), 37u) << type;
    EXPECT_EQ(scene.scene().back().children.size(), type == 4 ? 25u : 23u) << type;
  }
}

// Through a World: the torso and ball the monitor shows are the World's.
TEST(MonitorScene, WorldAdapterShowsWorldPoses) {
  World world(default_sim_spec(), 5);
  const robot::RobotModel nao = robot::load_nao(0);
  const auto a = world.add_robot(nao, {-3, 1, 0.4}, -1.2);
  const auto b = world.add_robot(nao, {4, -2, 0.4}, 0.3);
  world.set_ball_position({1, 2, 0.042});
  MonitorScene scene(default_monitor_scene_data());
  scene.add_robot(a, nao);
  scene.add_robot(b, nao);
  MonitorDecoder d;
  ASSERT_EQ(d.apply(scene.next_message(world)), MonitorDecoder::Kind::FullState);
  auto agents = d.agents();
  ASSERT_EQ(agents.size(), 2u);
  EXPECT_LT((agents[0].position() - world.torso_pose(a).translation()).norm(), 1e-5);
  EXPECT_LT((agents[1].position() - world.torso_pose(b).translation()).norm(), 1e-5);
  EXPECT_LT((agents[1].torso.block<3, 3>(0, 0) - world.torso_pose(b).rotation()).norm(), 1e-5);
  EXPECT_LT((*d.ball_position() - Eigen::Vector3d(1, 2, 0.042)).norm(), 1e-6);
  world.place_robot(b, {5, -2, 0.4}, 0.3);
  ASSERT_EQ(d.apply(scene.next_message(world)), MonitorDecoder::Kind::Update);
  agents = d.agents();
  EXPECT_LT((agents[1].position() - Eigen::Vector3d(5, -2, 0.4)).norm(), 1e-5);
  EXPECT_LT((agents[0].position() - world.torso_pose(a).translation()).norm(), 1e-5);
}

TEST(MonitorSceneData, UnknownKeyIsAnErrorNamingFileAndKey) {
  const auto dir = std::filesystem::temp_directory_path() / "kicklab_h3_monitor_data";
  std::filesystem::create_directories(dir);
  const auto field = dir / "field.toml";
  const auto nao = dir / "nao.toml";
  {
    std::ofstream f(field);
    f << "play_modes = [\"BeforeKickOff\"]\n[[node]]\ndepth = 0\nkind = \"TRF\"\nrole = \"ball\"\n"
         "matrix = [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\ncolour = 3\n";
    std::ofstream n(nao);
    n << "[[body]]\nname = \"torso\"\n";
  }
  try {
    load_monitor_scene_data(field, nao);
    ADD_FAILURE() << "no error";
  } catch (const MonitorDataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("field.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("colour"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kicklab::sim
