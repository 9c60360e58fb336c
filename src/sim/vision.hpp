#pragma once
// rcssserver3d's RestrictedVisionPerceptor (naoneckhead.rsg: 120 x 120 degree cones, dynamic sense axis,
// noise on, lines on; rcssserver3d.md 2.4), as pure geometry on a camera pose and a list of world points,
// so it can be tested without a World. vision_scene() is the thin adapter from a World.
//
// What it reproduces, from rcssserver3d 0.7.3's DynamicAxisPercept / SenseLine:
// - objects: rel = p - camera (world frame); the reported distance is |rel| before the calibration offset;
//   the offset (world frame, drawn once per perceptor) is added to rel, which is then rotated into the
//   camera frame (x right, y forward, z up) for theta and phi; hidden when |rel + offset| <= min_distance,
//   |theta| > horizontal cone / 2 or |phi| > vertical cone / 2; no occlusion;
// - line end points: the offset is included in the distance too; a segment with an end point out of view
//   is cut against the image rectangle of a pin-hole camera (focal length 0.1, half angles = half cones),
//   after moving an end point behind the focal plane onto it; segments with no visible part are dropped;
// - noise on every reported value: dist += N(0, sigma_dist) * dist / 100, theta += N(0, sigma_theta),
//   phi += N(0, sigma_phi), drawn in that order, objects first (in output order), then lines (begin, end);
// - order: static objects in the order given (flags and goal posts in scene order, then the ball), then
//   players in the order given (creation order; the observer included), then lines in the order given.
//   A player whose team is still unknown (no init yet) is not reported; nor is one with no part in view.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "protocol/perception.hpp"
#include "sim/spec.hpp"

namespace kicklab::sim {

class World;

struct VisionPoint {
  std::string name;                                    // F1L, G2R, B, or a body part: head, rfoot, ...
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame
};

struct VisionPlayer {
  std::string team;  // empty before init: such a player is never reported (rcssserver3d has no name for it)
  int unum = 0;
  std::vector<VisionPoint> parts;  // the model's visible parts, in its order
};

// Everything a camera could report, in world coordinates and in rcssserver3d's order.
struct VisionScene {
  std::vector<VisionPoint> objects;   // flags and goal posts, then the ball "B"
  std::vector<VisionPlayer> players;  // every robot, including the one that looks
  std::vector<LineSegment> lines;
};

// The polar coordinates rcssserver3d reports for a camera-frame vector (distance = its length).
protocol::Polar camera_polar(const Eigen::Vector3d& camera_local);

// Whether a camera-frame point passes rcssserver3d's visibility test (distance, both cone halves).
bool in_view(const Eigen::Vector3d& camera_local, const VisionSpec& spec);

// Cuts a camera-frame segment to what the camera sees, as rcssserver3d does; nullopt when nothing of it
// is visible. The returned ends are camera-frame points (begin, end); when both ends had to be cut the
// order of the cut points follows rcssserver3d (image edges top, bottom, left, right), not the segment.
std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> clip_to_view(const Eigen::Vector3d& begin,
                                                                        const Eigen::Vector3d& end,
                                                                        const VisionSpec& spec);

// Whether the perception number `perceptor_cycle` of a robot (0 = its first perception after its body
// was built) carries a See. Measured in every fixture: the first perception has one, then every interval-th.
bool has_vision(std::int64_t perceptor_cycle, const VisionSpec& spec);

// One robot's camera. Holds the calibration offset drawn at construction; all other randomness comes
// from the generator passed to see(), one generator per robot, so the result does not depend on the
// order in which robots are processed.
class VisionPerceptor {
 public:
  // Draws the calibration offset from rng when spec.noise is on (none is drawn otherwise).
  VisionPerceptor(const VisionSpec& spec, std::mt19937_64& rng);
  // A perceptor with noise off: exact values, no offset.
  explicit VisionPerceptor(const VisionSpec& spec);

  const VisionSpec& spec() const { return spec_; }
  const Eigen::Vector3d& calibration() const { return calibration_; }

  // camera: the head body's world pose (its local frame x right, y forward, z up).
  protocol::See see(const Eigen::Isometry3d& camera, const VisionScene& scene, std::mt19937_64& rng) const;

 private:
  struct Noise {
    explicit Noise(const VisionSpec& spec);
    std::normal_distribution<double> dist, theta, phi;
  };
  void add_noise(protocol::Polar& pol, Noise& noise, std::mt19937_64& rng) const;
  VisionSpec spec_;
  Eigen::Vector3d calibration_ = Eigen::Vector3d::Zero();
};

// Identity of a robot as the referee knows it (the World does not).
struct VisionRobot {
  std::size_t id = 0;  // sim::RobotId
  std::string team;    // empty before init
  int unum = 0;
};

// The scene from a World: FieldSpec.flags, the ball, the robots' visible parts (in the given order), the
// field lines.
VisionScene vision_scene(const World& world, const std::vector<VisionRobot>& robots);
// The camera pose of a robot: the world pose of its model's camera body.
Eigen::Isometry3d camera_pose(const World& world, std::size_t robot);

}  // namespace kicklab::sim
