// MonitorWriter: rcssserver3d's number text, node layout, SLT threshold, predicates of full states and
// updates, read back with protocol::MonitorDecoder.
#include "protocol/monitor_writer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "protocol/monitor_decoder.hpp"

namespace kicklab::protocol {
namespace {

TEST(MonitorNumber, DefaultStreamFormatOfFloats) {
  EXPECT_EQ(monitor_number(30), "30");
  EXPECT_EQ(monitor_number(0.042), "0.042");
  EXPECT_EQ(monitor_number(-15.3), "-15.3");
  EXPECT_EQ(monitor_number(6.35999), "6.35999");
  EXPECT_EQ(monitor_number(-8.74228e-08), "-8.74228e-08");
  EXPECT_EQ(monitor_number(-0.0), "-0");
  EXPECT_EQ(monitor_number(0.0402764), "0.0402764");
  EXPECT_EQ(monitor_number(1e-5), "1e-05");
  EXPECT_EQ(monitor_number(101.68), "101.68");
  EXPECT_EQ(monitor_number(1234567.0), "1.23457e+06");
}

MonitorSceneNode trf(const MonitorMatrix& m, std::vector<MonitorSceneNode> children = {}) {
  MonitorSceneNode n;
  n.kind = MonitorSceneNode::Kind::Transform;
  n.matrix = m;
  n.children = std::move(children);
  return n;
}

MonitorMatrix at(double x, double y, double z) {
  MonitorMatrix m = kMonitorIdentity;
  m[12] = x;
  m[13] = y;
  m[14] = z;
  return m;
}

MonitorSceneNode ball_mesh() {
  MonitorSceneNode n;
  n.kind = MonitorSceneNode::Kind::Mesh;
  n.mesh.load = {"models/soccerball.obj"};
  n.mesh.scale = Eigen::Vector3d::Constant(0.042);
  n.mesh.materials = {"soccerball_rcs-soccerball.png"};
  return n;
}

MonitorSceneNode light() {
  MonitorSceneNode n;
  n.kind = MonitorSceneNode::Kind::Light;
  n.light.diffuse = {1, 1, 1, 1};
  n.light.ambient = {0.8, 0.8, 0.8, 1};
  n.light.specular = {0.1, 0.1, 0.1, 1};
  return n;
}

MonitorSceneNode box() {
  MonitorSceneNode n;
  n.kind = MonitorSceneNode::Kind::Mesh;
  n.mesh.single_material = true;
  n.mesh.load = {"StdUnitBox"};
  n.mesh.scale = {1, 51, 1};
  n.mesh.materials = {"matGrey"};
  return n;
}

MonitorGameState game() {
  MonitorGameState g;
  g.parameters = {{"FieldLength", 30}, {"BallRadius", 0.042}};
  g.play_modes = {"BeforeKickOff", "KickOff_Left", "PlayOn"};
  return g;
}

TEST(MonitorWriter, FullStateTextAsRcssserver3d) {
  MonitorWriter w;
  const std::vector<MonitorSceneNode> scene = {trf(at(-10, 10, 10), {light()}),
                                               trf(at(-24.99, 0, 0), {box()}),
                                               trf(at(0, 0, 0.0402764), {ball_mesh()})};
  MonitorGameState g = game();
  g.team_left = "Test";
  const std::string s = w.full_state(g, scene);
  EXPECT_EQ(
      s,
      "((FieldLength 30)(BallRadius 0.042)(play_modes BeforeKickOff KickOff_Left PlayOn)(time 0)"
      "(team_left Test)(half 1)(score_left 0)(score_right 0)(play_mode 0))(RSG 0 1)("
      "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -10 10 10 1)(nd Light (setDiffuse 1 1 1 1) (setAmbient 0.8 0.8 "
      "0.8 1) (setSpecular 0.1 0.1 0.1 1)))"
      "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -24.99 0 0 1)(nd SMN (setVisible 1) (load StdUnitBox) (sSc 1 51 "
      "1) (sMat matGrey)))"
      "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0.0402764 1)(nd StaticMesh (setVisible 1) (load "
      "models/soccerball.obj) (sSc 0.042 0.042 0.042)(resetMaterials soccerball_rcs-soccerball.png))))");
  EXPECT_EQ(w.node_count(), 6u);

  MonitorDecoder d;
  EXPECT_EQ(d.apply(s), MonitorDecoder::Kind::FullState);
  EXPECT_EQ(d.nodes().size(), 6u);
  ASSERT_TRUE(d.ball_position());
  EXPECT_NEAR(d.ball_position()->z(), 0.0402764, 1e-9);
  EXPECT_EQ(d.predicates().team_left, "Test");
  ASSERT_NE(d.predicates().parameter("BallRadius"), nullptr);
  EXPECT_EQ(*d.predicates().parameter("BallRadius"), 0.042);
}

TEST(MonitorWriter, UpdateCarriesOnlyWhatChanged) {
  MonitorWriter w;
  std::vector<MonitorSceneNode> scene = {trf(at(-10, 10, 10), {light()}), trf(at(0, 0, 0.04), {ball_mesh()})};
  MonitorGameState g = game();
  MonitorDecoder d;
  d.apply(w.full_state(g, scene));

  g.time = 0.04;
  EXPECT_EQ(w.update(g, scene), "((time 0.04))(RDS 0 1)((nd(nd))(nd(nd StaticMesh)))");

  // Below the 0.005 threshold: nothing; above: the SLT, measured from the value last sent.
  scene[1].matrix[12] = 0.004;
  EXPECT_EQ(w.update(g, scene), "((time 0.04))(RDS 0 1)((nd(nd))(nd(nd StaticMesh)))");
  scene[1].matrix[12] = 0.008;  // 0.008 from the sent 0, though only 0.004 from the previous call
  const std::string moved = w.update(g, scene);
  EXPECT_EQ(
      moved,
      "((time 0.04))(RDS 0 1)((nd(nd))(nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0.008 0 0.04 1)(nd StaticMesh)))");
  d.apply(moved);
  EXPECT_NEAR(d.ball_position()->x(), 0.008, 1e-12);
  scene[1].matrix[12] = 0.012;  // 0.004 from the last sent 0.008
  EXPECT_EQ(w.update(g, scene).find("SLT"), std::string::npos);

  // Predicates: time always, the others once when they change.
  g.time = 1.5;
  g.play_mode = 2;
  g.score_left = 1;
  g.team_right = "Opp";
  const std::string p = w.update(g, scene);
  EXPECT_EQ(p.substr(0, p.find("(RDS")), "((time 1.5)(team_right Opp)(score_left 1)(play_mode 2))");
  d.apply(p);
  EXPECT_EQ(d.predicates().play_mode, 2);
  EXPECT_EQ(d.predicates().team_right, "Opp");
  const std::string again = w.update(g, scene);
  EXPECT_EQ(again.substr(0, again.find("(RDS")), "((time 1.5))");

  // Fouls and pass-mode waits while given.
  g.new_fouls.push_back(MonitorFoul{1, 6, 2, 7});
  g.pass_mode_score_wait_left = 9.5;
  const std::string f = w.update(g, scene);
  EXPECT_EQ(f.substr(0, f.find("(RDS")), "((time 1.5)(pass_mode_score_wait_left 9.5)(foul 1 6 2 7))");

  // Visibility: written only when flagged.
  scene[1].children[0].mesh.visible = false;
  scene[1].children[0].mesh.visibility_changed = true;
  EXPECT_NE(w.update(g, scene).find("(nd StaticMesh (setVisible 0))"), std::string::npos);
}

TEST(MonitorWriter, UpdateRefusesAnotherShape) {
  MonitorWriter w;
  std::vector<MonitorSceneNode> scene = {trf(at(0, 0, 0.04), {ball_mesh()})};
  const MonitorGameState g = game();
  EXPECT_THROW(w.update(g, scene), std::logic_error);  // no full state yet
  w.full_state(g, scene);
  std::vector<MonitorSceneNode> bigger = scene;
  bigger.push_back(trf(at(1, 0, 0)));
  EXPECT_THROW(w.update(g, bigger), std::logic_error);
  std::vector<MonitorSceneNode> other = {trf(at(0, 0, 0.04), {light()})};
  EXPECT_THROW(w.update(g, other), std::logic_error);
  // The failed calls changed nothing: a move is still measured from the full state.
  scene[0].matrix[13] = 0.01;
  EXPECT_NE(w.update(g, scene).find("(SLT"), std::string::npos);
}

}  // namespace
}  // namespace kicklab::protocol
