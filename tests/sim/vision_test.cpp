// Vision (RestrictedVisionPerceptor) against hand-made scenes, noise statistics, determinism, and the real
// recording: a Nao beamed to (-3, 0) in agent_msgs.txt, whose head poses the monitor recording of the same
// session (monitor_msgs.txt) gives exactly.
#include "sim/vision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "robot/model.hpp"
#include "sexp/number.hpp"
#include "sexp/reader.hpp"
#include "shared_dir.hpp"
#include "sim/world.hpp"

namespace kicklab::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

VisionSpec exact_spec() {
  VisionSpec s;
  s.noise = false;
  return s;
}

// A camera at `pos` with heading yaw (rad, 0 = looking along world +y) and pitch (rad, + = up).
Eigen::Isometry3d camera_at(const Eigen::Vector3d& pos, double yaw = 0.0, double pitch = 0.0) {
  Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
  c.translate(pos);
  c.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  c.rotate(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()));
  return c;
}

protocol::See look_exact(const Eigen::Isometry3d& cam, const VisionScene& scene) {
  std::mt19937_64 rng(1);
  return VisionPerceptor(exact_spec()).see(cam, scene, rng);
}

VisionScene one_object(const Eigen::Vector3d& p) {
  VisionScene s;
  s.objects.push_back({"B", p});
  return s;
}

TEST(VisionGeometry, StraightAheadLeftAboveBehind) {
  const Eigen::Isometry3d cam = camera_at({1, 2, 0.5});
  {
    const auto see = look_exact(cam, one_object({1, 7, 0.5}));
    ASSERT_EQ(see.objects.size(), 1u);
    EXPECT_NEAR(see.objects[0].pol.distance, 5.0, 1e-12);
    EXPECT_NEAR(see.objects[0].pol.theta_deg, 0.0, 1e-12);
    EXPECT_NEAR(see.objects[0].pol.phi_deg, 0.0, 1e-12);
  }
  {  // 30 degrees to the left (x is right, so left is -x)
    const Eigen::Vector3d p(1 - 4 * std::sin(30 * kDeg), 2 + 4 * std::cos(30 * kDeg), 0.5);
    const auto see = look_exact(cam, one_object(p));
    ASSERT_EQ(see.objects.size(), 1u);
    EXPECT_NEAR(see.objects[0].pol.theta_deg, 30.0, 1e-9);
    EXPECT_NEAR(see.objects[0].pol.distance, 4.0, 1e-12);
  }
  {  // 3 m ahead, 3 m up: phi +45
    const auto see = look_exact(cam, one_object({1, 5, 3.5}));
    ASSERT_EQ(see.objects.size(), 1u);
    EXPECT_NEAR(see.objects[0].pol.phi_deg, 45.0, 1e-9);
    EXPECT_NEAR(see.objects[0].pol.theta_deg, 0.0, 1e-9);
  }
  EXPECT_TRUE(look_exact(cam, one_object({1, -3, 0.5})).objects.empty());    // behind
  EXPECT_TRUE(look_exact(cam, one_object({1, 2.05, 0.5})).objects.empty());  // closer than 0.1 m
}

TEST(VisionGeometry, RotatedCameraAndConeEdges) {
  // Camera looking along world +x (yaw -90 deg) and tilted 10 deg down.
  const Eigen::Isometry3d cam = camera_at({0, 0, 1}, -90 * kDeg, -10 * kDeg);
  const auto straight = look_exact(cam, one_object({5, 0, 1}));
  ASSERT_EQ(straight.objects.size(), 1u);
  EXPECT_NEAR(straight.objects[0].pol.theta_deg, 0.0, 1e-9);
  EXPECT_NEAR(straight.objects[0].pol.phi_deg, 10.0, 1e-9);  // level object appears above the tilted axis

  // Horizontal cone: +-60 degrees (camera level for this part).
  const Eigen::Isometry3d level = camera_at({0, 0, 0}, -90 * kDeg);
  auto at_theta = [&](double deg) {
    return one_object({10 * std::cos(deg * kDeg), 10 * std::sin(deg * kDeg), 0});  // +theta = +y = left
  };
  ASSERT_EQ(look_exact(level, at_theta(59.9)).objects.size(), 1u);
  EXPECT_NEAR(look_exact(level, at_theta(59.9)).objects[0].pol.theta_deg, 59.9, 1e-9);
  EXPECT_TRUE(look_exact(level, at_theta(60.1)).objects.empty());
  EXPECT_EQ(look_exact(level, at_theta(-59.9)).objects.size(), 1u);
  EXPECT_TRUE(look_exact(level, at_theta(-60.1)).objects.empty());
  // Vertical cone: +-60 degrees.
  auto at_phi = [&](double deg) {
    return one_object({10 * std::cos(deg * kDeg), 0, 10 * std::sin(deg * kDeg)});
  };
  EXPECT_EQ(look_exact(level, at_phi(59.9)).objects.size(), 1u);
  EXPECT_TRUE(look_exact(level, at_phi(60.1)).objects.empty());
  EXPECT_EQ(look_exact(level, at_phi(-59.9)).objects.size(), 1u);
  EXPECT_TRUE(look_exact(level, at_phi(-60.1)).objects.empty());
}

TEST(VisionGeometry, LineClippedAtBothSides) {
  const VisionSpec spec = exact_spec();
  const double t60 = std::tan(60 * kDeg);
  // A line 10 m ahead, 1 m below the camera, far beyond both sides: cut at the left then the right edge.
  const auto cut = clip_to_view({-100, 10, -1}, {100, 10, -1}, spec);
  ASSERT_TRUE(cut.has_value());
  EXPECT_NEAR(cut->first.x(), -10 * t60, 1e-9);
  EXPECT_NEAR(cut->first.y(), 10, 1e-9);
  EXPECT_NEAR(cut->first.z(), -1, 1e-9);
  EXPECT_NEAR(cut->second.x(), 10 * t60, 1e-9);
  EXPECT_NEAR(camera_polar(cut->first).theta_deg, 60.0, 1e-9);
  EXPECT_NEAR(camera_polar(cut->second).theta_deg, -60.0, 1e-9);
  // The same line reversed: the cut order follows the image edges (left first), as rcssserver3d does.
  const auto rev = clip_to_view({100, 10, -1}, {-100, 10, -1}, spec);
  ASSERT_TRUE(rev.has_value());
  EXPECT_NEAR(rev->first.x(), -10 * t60, 1e-9);
}

TEST(VisionGeometry, LineClippedAtOneEndAndBehind) {
  const VisionSpec spec = exact_spec();
  const double t60 = std::tan(60 * kDeg);
  // Begin visible, end far to the right: the end moves to the right edge, the begin stays.
  const auto one = clip_to_view({0, 10, -1}, {100, 10, -1}, spec);
  ASSERT_TRUE(one.has_value());
  EXPECT_NEAR(one->first.x(), 0, 1e-12);
  EXPECT_NEAR(one->second.x(), 10 * t60, 1e-9);
  // A floor line from behind the camera to 10 m ahead: the near end is cut at the bottom edge (phi -60).
  const auto behind = clip_to_view({0, -5, -1}, {0, 10, -1}, spec);
  ASSERT_TRUE(behind.has_value());
  EXPECT_NEAR(behind->first.y(), 1 / t60, 1e-9);
  EXPECT_NEAR(camera_polar(behind->first).phi_deg, -60.0, 1e-9);
  EXPECT_NEAR(behind->second.y(), 10, 1e-12);
  // Entirely behind, or entirely beside: nothing.
  EXPECT_FALSE(clip_to_view({-5, -1, -1}, {5, -1, -1}, spec).has_value());
  EXPECT_FALSE(clip_to_view({20, 1, -1}, {20, 10, -1}, spec).has_value());

  // Through VisionPerceptor::see, a line fully outside is omitted and a visible one reported.
  VisionScene scene;
  scene.lines.push_back({{-3, -5, 0}, {3, -5, 0}});  // behind
  scene.lines.push_back({{-1, 10, 0}, {1, 10, 0}});  // ahead
  const auto see = look_exact(camera_at({0, 0, 1}), scene);
  ASSERT_EQ(see.lines.size(), 1u);
  EXPECT_NEAR(see.lines[0].a.theta_deg, std::atan2(1.0, 10.0) / kDeg, 1e-9);
  EXPECT_NEAR(see.lines[0].a.distance, std::sqrt(1 + 100 + 1.0), 1e-9);
}

TEST(VisionGeometry, PlayersWithOwnPartsAndOmissions) {
  VisionScene scene;
  // The observer: head at (0, 0, 0.5), arms ahead and below (seen), feet straight below (not seen).
  scene.players.push_back({"Test",
                           1,
                           {{"head", {0, 0, 0.5}},
                            {"rlowerarm", {0.098, 0.14, 0.429}},
                            {"llowerarm", {-0.098, 0.14, 0.429}},
                            {"rfoot", {0.055, 0.025, 0.03}},
                            {"lfoot", {-0.055, 0.025, 0.03}}}});
  scene.players.push_back({"Opp", 3, {{"head", {0, -4, 0.5}}}});  // behind: omitted entirely
  scene.players.push_back({"", 4, {{"head", {0, 4, 0.5}}}});      // no team yet: omitted
  scene.players.push_back({"Opp", 7, {{"head", {0, 6, 0.5}}, {"lfoot", {0, 6, 0.03}}}});
  const auto see = look_exact(camera_at({0, 0, 0.5}), scene);
  ASSERT_EQ(see.players.size(), 2u);
  EXPECT_EQ(see.players[0].team, "Test");
  EXPECT_EQ(see.players[0].id, 1);
  ASSERT_EQ(see.players[0].parts.size(), 2u);  // the own head is at the camera (distance 0): not seen
  EXPECT_EQ(see.players[0].parts[0].name, "rlowerarm");
  EXPECT_EQ(see.players[0].parts[1].name, "llowerarm");
  EXPECT_LT(see.players[0].parts[0].pol.theta_deg, 0.0);  // right arm to the right
  EXPECT_GT(see.players[0].parts[1].pol.theta_deg, 0.0);
  EXPECT_NEAR(see.players[0].parts[0].pol.distance, Eigen::Vector3d(0.098, 0.14, -0.071).norm(), 1e-12);
  EXPECT_EQ(see.players[1].id, 7);
  ASSERT_EQ(see.players[1].parts.size(), 2u);
  EXPECT_EQ(see.players[1].parts[1].name, "lfoot");
}

TEST(VisionRate, FirstPerceptionThenEveryThird) {
  const VisionSpec spec;
  std::vector<int> with;
  for (int c = 0; c < 10; ++c)
    if (has_vision(c, spec)) with.push_back(c);
  EXPECT_EQ(with, (std::vector<int>{0, 3, 6, 9}));
}

// Sample mean and standard deviation.
struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return {m, std::sqrt(s / static_cast<double>(v.size() - 1))};
}

TEST(VisionNoise, SigmasMeansAndConstantCalibration) {
  const VisionSpec spec;  // noise on, rcssserver3d's sigmas
  ASSERT_TRUE(spec.noise);
  std::mt19937_64 rng(42);
  const VisionPerceptor perceptor(spec, rng);
  const Eigen::Vector3d cal = perceptor.calibration();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(cal[i]), spec.calibration_error);
  }
  EXPECT_GT(cal.norm(), 0.0);

  const Eigen::Isometry3d cam = camera_at({0, 0, 0.5});
  const Eigen::Vector3d target(2, 10, 1.5);
  const VisionScene scene = one_object(target);
  // What the angles are with this perceptor's offset and no random noise.
  const protocol::Polar biased = camera_polar(target - cam.translation() + cal);
  const double true_dist = (target - cam.translation()).norm();

  const int n = 40000;
  std::vector<double> d, t, p;
  for (int i = 0; i < n; ++i) {
    const auto see = perceptor.see(cam, scene, rng);
    ASSERT_EQ(see.objects.size(), 1u);
    d.push_back(see.objects[0].pol.distance);
    t.push_back(see.objects[0].pol.theta_deg);
    p.push_back(see.objects[0].pol.phi_deg);
  }
  EXPECT_EQ(perceptor.calibration(), cal);  // drawn once
  const Stats sd = stats(d), st = stats(t), sp = stats(p);
  const double sigma_d = spec.sigma_dist_percent * true_dist / 100.0;
  // Relative error of a sample sigma over 40000 draws is ~0.35 %; 3 % leaves no room for a wrong model.
  EXPECT_NEAR(sd.sd / sigma_d, 1.0, 0.03) << sd.sd;
  EXPECT_NEAR(st.sd / spec.sigma_theta_deg, 1.0, 0.03) << st.sd;
  EXPECT_NEAR(sp.sd / spec.sigma_phi_deg, 1.0, 0.03) << sp.sd;
  // Means: the distance is unbiased (rcssserver3d takes it before the offset); angles carry the offset.
  EXPECT_NEAR(sd.mean, true_dist, 4 * sigma_d / std::sqrt(n));
  EXPECT_NEAR(st.mean, biased.theta_deg, 4 * spec.sigma_theta_deg / std::sqrt(n));
  EXPECT_NEAR(sp.mean, biased.phi_deg, 4 * spec.sigma_phi_deg / std::sqrt(n));

  // Over many perceptors the offset is uniform in [-e, e]: mean 0, variance e^2 / 3.
  std::vector<double> xs;
  for (int i = 0; i < 20000; ++i) xs.push_back(VisionPerceptor(spec, rng).calibration().x());
  const Stats sc = stats(xs);
  EXPECT_NEAR(sc.mean, 0.0, 4 * spec.calibration_error / std::sqrt(3.0 * 20000));
  EXPECT_NEAR(sc.sd / (spec.calibration_error / std::sqrt(3.0)), 1.0, 0.03);
}

TEST(VisionNoise, SameSeedSameResultAndNoiseOffIsExact) {
  const VisionSpec spec;
  VisionScene scene = one_object({1, 8, 0});
  scene.lines.push_back({{-20, 5, 0}, {20, 5, 0}});
  const Eigen::Isometry3d cam = camera_at({0, 0, 0.5});
  auto run = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    const VisionPerceptor perc(spec, rng);
    std::vector<double> out;
    for (int i = 0; i < 5; ++i) {
      const auto see = perc.see(cam, scene, rng);
      out.push_back(see.objects.at(0).pol.distance);
      out.push_back(see.objects.at(0).pol.theta_deg);
      out.push_back(see.lines.at(0).a.phi_deg);
      out.push_back(see.lines.at(0).b.distance);
    }
    return out;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));

  VisionSpec off = spec;
  off.noise = false;
  std::mt19937_64 rng(7);
  const VisionPerceptor exact(off, rng);
  EXPECT_EQ(exact.calibration(), Eigen::Vector3d::Zero());
  const auto a = exact.see(cam, scene, rng);
  const auto b = exact.see(cam, scene, rng);
  EXPECT_EQ(a.objects.at(0).pol.distance, b.objects.at(0).pol.distance);
  EXPECT_NEAR(a.objects.at(0).pol.distance, std::sqrt(1 + 64 + 0.25), 1e-12);
}

// ---- the real recording ----------------------------------------------------------------------------

std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// A minimal monitor-stream follower (pre-order nodes, SLTs applied by index) to read body poses.
struct MiniMonitor {
  struct Node {
    int parent = -1;
    Eigen::Matrix4d slt = Eigen::Matrix4d::Identity();
    std::string load;
  };
  std::vector<Node> nodes;

  void apply(const std::string& msg) {
    sexp::Document doc;
    ASSERT_FALSE(doc.parse(msg)) << "monitor message does not parse";
    auto root = doc.first_root();
    const bool full = root.next().head() == "RSG";
    const sexp::Value tree = root.next().next();
    std::size_t index = 0;
    if (full) nodes.clear();
    for (const sexp::Value& n : tree) walk(n, -1, full, index);
  }
  void walk(const sexp::Value& nd, int parent, bool full, std::size_t& index) {
    const std::size_t me = index++;
    if (full) nodes.push_back(Node{parent, Eigen::Matrix4d::Identity(), ""});
    for (const sexp::Value& c : nd) {
      if (!c.is_list()) continue;
      if (c.head() == "SLT") {
        Eigen::Matrix4d m;
        int k = 0;
        for (const sexp::Value& a : c) {
          if (k > 0) m((k - 1) % 4, (k - 1) / 4) = *sexp::to_double(a.atom());  // column-major
          ++k;
        }
        nodes.at(me).slt = m;
      } else if (c.head() == "load" && full) {
        nodes.at(me).load = std::string(c[1].atom());
      } else if (c.head() == "nd") {
        walk(c, static_cast<int>(me), full, index);
      }
    }
  }
  Eigen::Matrix4d world(int i) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (; i >= 0; i = nodes[i].parent) m = nodes[i].slt * m;
    return m;
  }
  int mesh(const std::string& load) const {
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].load == load) return static_cast<int>(i);
    return -1;
  }
  // The body TRF of a mesh: its parent, or the grandparent for meshes under the extra rotation TRF.
  Eigen::Isometry3d body(const std::string& load, bool rotated_mesh) const {
    const int m = mesh(load);
    int trf = nodes.at(m).parent;
    if (rotated_mesh) trf = nodes.at(trf).parent;
    Eigen::Isometry3d iso;
    iso.matrix() = world(trf);
    return iso;
  }
};

// The See of one recorded perception, with the hj1 angle of the same message.
struct RecordedSee {
  double now = 0, hj1 = 0;
  std::vector<std::pair<std::string, protocol::Polar>> objects;
  std::vector<std::pair<std::string, protocol::Polar>> self_parts;
  std::vector<protocol::SeenLine> lines;
};

protocol::Polar read_pol(const sexp::Value& pol) {
  return {*sexp::to_double(pol[1].atom()), *sexp::to_double(pol[2].atom()), *sexp::to_double(pol[3].atom())};
}

RecordedSee read_see(const std::string& msg) {
  RecordedSee r;
  sexp::Document doc;
  EXPECT_FALSE(doc.parse(msg));
  for (const sexp::Value& item : doc.roots()) {
    if (item.head() == "time") r.now = *sexp::to_double(item.find("now")[1].atom());
    if (item.head() == "HJ" && item.find("n")[1].atom() == "hj1")
      r.hj1 = *sexp::to_double(item.find("ax")[1].atom());
    if (item.head() != "See") continue;
    for (const sexp::Value& o : item) {
      if (!o.is_list()) continue;
      if (o.head() == "L") {
        r.lines.push_back({read_pol(o[1]), read_pol(o[2])});
      } else if (o.head() == "P") {
        for (const sexp::Value& part : o)
          if (part.is_list() && part.head() != "team" && part.head() != "id")
            r.self_parts.emplace_back(std::string(part.head()), read_pol(part.find("pol")));
      } else {
        r.objects.emplace_back(std::string(o.head()), read_pol(o.find("pol")));
      }
    }
  }
  return r;
}

// rcssserver3d's scene order of the flags (soccer.rsg: left goal G1L G2L, right goal rotated 180 deg
// G2R G1R, then the corner flags), and of the field lines (a -> b).
std::vector<VisionPoint> rcss_flags() {
  return {{"G1L", {-15, 1.05, 0.8}}, {"G2L", {-15, -1.05, 0.8}}, {"G2R", {15, -1.05, 0.8}},
          {"G1R", {15, 1.05, 0.8}},  {"F1L", {-15, 10, 0}},      {"F2L", {-15, -10, 0}},
          {"F1R", {15, 10, 0}},      {"F2R", {15, -10, 0}}};
}
std::vector<LineSegment> rcss_lines() {
  std::vector<LineSegment> l = {
      {{0, -10, 0}, {0, 10, 0}},    {{15, -10, 0}, {15, 10, 0}},   {{-15, -10, 0}, {-15, 10, 0}},
      {{15, 10, 0}, {-15, 10, 0}},  {{15, -10, 0}, {-15, -10, 0}}, {{13.2, 3, 0}, {13.2, -3, 0}},
      {{13.2, 3, 0}, {15, 3, 0}},   {{13.2, -3, 0}, {15, -3, 0}},  {{-13.2, 3, 0}, {-13.2, -3, 0}},
      {{-13.2, 3, 0}, {-15, 3, 0}}, {{-13.2, -3, 0}, {-15, -3, 0}}};
  for (int k = 0; k < 10; ++k) {
    const double a0 = k * 36 * kDeg, a1 = (k + 1) * 36 * kDeg;
    l.push_back({{2 * std::cos(a0), 2 * std::sin(a0), 0}, {2 * std::cos(a1), 2 * std::sin(a1), 0}});
  }
  return l;
}

TEST(VisionRecording, BeamedNaoSeesWhatRcssserver3dReported) {
  KICKLAB_SHARED_FILE_OR_SKIP(agent_file, "fixtures/rcssserver3d/agent_msgs.txt");
  KICKLAB_SHARED_FILE_OR_SKIP(monitor_file, "fixtures/rcssserver3d/monitor_msgs.txt");
  const auto agent = read_lines(agent_file);
  const auto monitor = read_lines(monitor_file);
  ASSERT_GE(agent.size(), 40u);
  ASSERT_GE(monitor.size(), 40u);

  // Monitor message 14 is the full state right after init and beam (game time stays 0, so the agent time
  // is matched through the head yaw: message 15 shows the head turned by the hj1 of the t = 1.24 percept,
  // and every later message is 0.04 s on). Message 14 (t = 1.20) is the closest pose to the first See
  // after the beam (t = 1.18, head still at 0).
  MiniMonitor mon;
  struct Case {
    int monitor_msg;
    double now;
  };
  const std::vector<Case> cases = {{14, 1.18}, {15, 1.24}, {18, 1.36}, {21, 1.48}, {24, 1.60}, {30, 1.84}};
  std::size_t next_msg = 0;
  VisionSpec spec;
  spec.noise = false;  // compare the exact geometry with the noisy recording
  const VisionPerceptor perceptor(spec);
  double worst_d = 0, worst_t = 0, worst_p = 0;
  double worst_line_d = 0, worst_line_t = 0, worst_line_p = 0;
  for (const Case& c : cases) {
    while (next_msg <= static_cast<std::size_t>(c.monitor_msg)) mon.apply(monitor[next_msg++]);
    RecordedSee rec;
    for (const auto& line : agent) {
      rec = read_see(line);
      if (std::abs(rec.now - c.now) < 1e-6) break;
    }
    ASSERT_NEAR(rec.now, c.now, 1e-6);
    ASSERT_FALSE(rec.objects.empty());

    const Eigen::Isometry3d torso = mon.body("models/naobody0.obj", true);
    const Eigen::Isometry3d head = mon.body("models/naohead.obj", true);
    // The alignment claim above: the head's yaw relative to the torso is this percept's hj1.
    const Eigen::Matrix3d rel = torso.rotation().transpose() * head.rotation();
    const double head_yaw = std::atan2(rel(1, 0), rel(0, 0)) / kDeg;
    EXPECT_NEAR(head_yaw, rec.hj1, 0.05) << "t=" << c.now;

    VisionScene scene;
    scene.objects = rcss_flags();
    scene.objects.push_back(
        {"B", mon.world(mon.nodes.at(mon.mesh("models/soccerball.obj")).parent).block<3, 1>(0, 3)});
    VisionPlayer self{"Test", 1, {}};
    self.parts.push_back({"head", head.translation()});
    self.parts.push_back({"rlowerarm", mon.body("models/rlowerarm.obj", false).translation()});
    self.parts.push_back({"llowerarm", mon.body("models/llowerarm.obj", false).translation()});
    self.parts.push_back({"rfoot", mon.body("models/rfoot.obj", false).translation()});
    self.parts.push_back({"lfoot", mon.body("models/lfoot.obj", false).translation()});
    scene.players.push_back(self);
    scene.lines = rcss_lines();
    std::mt19937_64 rng(1);
    const protocol::See ours = perceptor.see(head, scene, rng);

    // Same objects in the same order (flags, goal posts, ball).
    ASSERT_EQ(ours.objects.size(), rec.objects.size()) << "t=" << c.now;
    for (std::size_t i = 0; i < ours.objects.size(); ++i) {
      const auto& o = ours.objects[i];
      const auto& [name, r] = rec.objects[i];
      EXPECT_EQ(o.name, name) << "t=" << c.now;
      const double dd = r.distance - o.pol.distance, dt = r.theta_deg - o.pol.theta_deg,
                   dp = r.phi_deg - o.pol.phi_deg;
      std::printf("t=%.2f %-3s dist %7.3f (rec %6.2f, diff %+.3f)  theta %+.3f  phi %+.3f\n", c.now,
                  name.c_str(), o.pol.distance, r.distance, dd, dt, dp);
      if (name == "B") {  // the ball is still settling on the ground: a looser bound
        EXPECT_NEAR(dd, 0.0, 0.05) << "t=" << c.now;
        EXPECT_NEAR(dt, 0.0, 1.0) << "t=" << c.now;
        EXPECT_NEAR(dp, 0.0, 1.0) << "t=" << c.now;
        continue;
      }
      // Noise: sigma 0.0965 % of ~20 m = 2 cm, 0.148 / 0.1225 deg, plus the 5 mm offset and 2-decimal
      // rounding.
      EXPECT_NEAR(dd, 0.0, 0.08) << name << " t=" << c.now;
      EXPECT_NEAR(dt, 0.0, 0.6) << name << " t=" << c.now;
      EXPECT_NEAR(dp, 0.0, 0.6) << name << " t=" << c.now;
      worst_d = std::max(worst_d, std::abs(dd));
      worst_t = std::max(worst_t, std::abs(dt));
      worst_p = std::max(worst_p, std::abs(dp));
    }
    // The robot's own parts: the same parts seen, at the same place.
    ASSERT_EQ(ours.players.size(), 1u);
    ASSERT_EQ(ours.players[0].parts.size(), rec.self_parts.size()) << "t=" << c.now;
    for (std::size_t i = 0; i < rec.self_parts.size(); ++i) {
      const auto& p = ours.players[0].parts[i];
      EXPECT_EQ(p.name, rec.self_parts[i].first);
      // 5 mm of calibration offset at 0.19 m is up to 2.6 degrees.
      EXPECT_NEAR(p.pol.distance, rec.self_parts[i].second.distance, 0.01);
      EXPECT_NEAR(p.pol.theta_deg, rec.self_parts[i].second.theta_deg, 3.0);
      EXPECT_NEAR(p.pol.phi_deg, rec.self_parts[i].second.phi_deg, 3.0);
    }
    // Lines: the same segments, in the same order, with end points where rcssserver3d cut them.
    ASSERT_EQ(ours.lines.size(), rec.lines.size()) << "t=" << c.now;
    for (std::size_t i = 0; i < ours.lines.size(); ++i) {
      for (int end = 0; end < 2; ++end) {
        const protocol::Polar& o = end ? ours.lines[i].b : ours.lines[i].a;
        const protocol::Polar& r = end ? rec.lines[i].b : rec.lines[i].a;
        // A cut end point slides along its line when the angles change by their noise: up to a few
        // percent in distance for lines seen at a grazing angle.
        EXPECT_NEAR(o.distance, r.distance, 0.05 * r.distance + 0.05) << "line " << i << " t=" << c.now;
        worst_line_t = std::max(worst_line_t, std::abs(o.theta_deg - r.theta_deg));
        worst_line_p = std::max(worst_line_p, std::abs(o.phi_deg - r.phi_deg));
        worst_line_d = std::max(worst_line_d, std::abs(o.distance - r.distance) / r.distance);
        EXPECT_NEAR(o.theta_deg, r.theta_deg, 0.8) << "line " << i << " t=" << c.now;
        EXPECT_NEAR(o.phi_deg, r.phi_deg, 0.8) << "line " << i << " t=" << c.now;
      }
    }
  }
  std::printf("worst flag/post differences: dist %.3f m, theta %.3f deg, phi %.3f deg\n", worst_d, worst_t,
              worst_p);
  std::printf("worst line end differences: dist %.2f %%, theta %.3f deg, phi %.3f deg\n", 100 * worst_line_d,
              worst_line_t, worst_line_p);
}

// The simulator's field data must list flags and lines in rcssserver3d's scene order (and line ends in its
// direction), because vision reports them in data order.
TEST(VisionData, FieldFlagsAndLinesInRcssserver3dOrder) {
  const SimSpec spec = default_sim_spec();
  const auto flags = rcss_flags();
  ASSERT_EQ(spec.field.flags.size(), flags.size());
  for (std::size_t i = 0; i < flags.size(); ++i) {
    EXPECT_EQ(spec.field.flags[i].name, flags[i].name) << "flag " << i;
    EXPECT_LT((spec.field.flags[i].position - flags[i].position).norm(), 1e-9) << flags[i].name;
  }
  const auto lines = rcss_lines();
  ASSERT_EQ(spec.field.lines.size(), lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_LT((spec.field.lines[i].a - lines[i].a).norm(), 1e-6) << "line " << i << " begin";
    EXPECT_LT((spec.field.lines[i].b - lines[i].b).norm(), 1e-6) << "line " << i << " end";
  }
}

// Through a World: the recorded beamed pose (monitor message 14), the model's visible parts and camera
// body; the result has the recording's structure (objects, own parts, lines) and values within the noise.
TEST(VisionWorld, AdapterSeesTheRecordedSceneFromAWorld) {
  KICKLAB_SHARED_FILE_OR_SKIP(agent_file, "fixtures/rcssserver3d/agent_msgs.txt");
  KICKLAB_SHARED_FILE_OR_SKIP(monitor_file, "fixtures/rcssserver3d/monitor_msgs.txt");
  const auto agent = read_lines(agent_file);
  const auto monitor = read_lines(monitor_file);
  MiniMonitor mon;
  for (int i = 0; i <= 14; ++i) mon.apply(monitor.at(static_cast<std::size_t>(i)));
  const Eigen::Isometry3d torso = mon.body("models/naobody0.obj", true);
  // The torso's forward axis (+y of the robot frame) gives the yaw of add_robot's convention.
  const Eigen::Vector3d fwd = torso.rotation().col(1);
  const double yaw = std::atan2(-fwd.x(), fwd.y());

  SimSpec spec = default_sim_spec();
  World world(spec, 1);
  const robot::RobotModel nao = robot::load_nao(0);
  const auto id = world.add_robot(nao, torso.translation(), yaw);
  world.set_ball_position({0, 0, 0.0417605});

  const VisionPerceptor perceptor(spec.vision);  // exact: compare with the noisy recording
  std::mt19937_64 rng(3);
  const protocol::See ours =
      perceptor.see(camera_pose(world, id), vision_scene(world, {{id, "Test", 1}}), rng);
  RecordedSee rec;
  for (const auto& line : agent) {
    rec = read_see(line);
    if (std::abs(rec.now - 1.18) < 1e-6) break;
  }
  ASSERT_NEAR(rec.now, 1.18, 1e-6);
  ASSERT_EQ(ours.objects.size(), rec.objects.size());
  for (std::size_t i = 0; i < ours.objects.size(); ++i) {
    EXPECT_EQ(ours.objects[i].name, rec.objects[i].first);
    EXPECT_NEAR(ours.objects[i].pol.distance, rec.objects[i].second.distance, 0.08) << rec.objects[i].first;
    EXPECT_NEAR(ours.objects[i].pol.theta_deg, rec.objects[i].second.theta_deg, 0.6) << rec.objects[i].first;
    EXPECT_NEAR(ours.objects[i].pol.phi_deg, rec.objects[i].second.phi_deg, 0.6) << rec.objects[i].first;
  }
  ASSERT_EQ(ours.players.size(), 1u);
  ASSERT_EQ(ours.players[0].parts.size(), rec.self_parts.size());
  for (std::size_t i = 0; i < rec.self_parts.size(); ++i) {
    EXPECT_EQ(ours.players[0].parts[i].name, rec.self_parts[i].first);
    EXPECT_NEAR(ours.players[0].parts[i].pol.distance, rec.self_parts[i].second.distance, 0.01);
  }
  EXPECT_EQ(ours.lines.size(), rec.lines.size());
}

}  // namespace
}  // namespace kicklab::sim
