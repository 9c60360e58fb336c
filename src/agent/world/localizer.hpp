#pragma once
// Localizer: a particle filter over the torso's pose on the field (team frame: x, y, heading).
//   predict  - each particle moves by the commanded odometry plus noise growing with the motion;
//   weight   - likelihood of this frame's landmarks (flags, goal-post tops: seen ground position against the
//              expected one, a Gaussian whose sigma grows with distance) and field lines (each seen end point's
//              distance to the nearest field line, robust: capped);
//   resample - low-variance resampling with a small jitter, and when the estimate explains the observations
//              poorly (kidnapped robot, bad beam) a few particles replaced by poses triangulated from pairs of
//              seen landmarks (or random ones on the field when fewer than two landmarks are in view);
//   estimate - the particles' weighted mean, then a Gauss-Newton refinement of the same likelihood from
//              it (and from the odometry-propagated previous estimate, keeping the better), since the
//              particle cloud alone is coarser than rcssserver3d's small vision noise allows.
// Between vision frames the estimate follows odometry.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "agent/core/module.hpp"
#include "agent/core/parameters.hpp"
#include "agent/world/field_model.hpp"
#include "agent/world/representations.hpp"

namespace kicklab::agent {

struct LocalizerParams {
  int particles = 300;
  double beam_std_xy = 0.05;         // m: spread around a beam (rcssserver3d adds U(-0.05, 0.05))
  double beam_std_heading = 0.1;     // rad (the beam adds up to 10 degrees)
  double odom_std_xy = 0.002;        // m per cycle, always (keeps the cloud alive while standing)
  double odom_std_xy_rel = 0.1;      // fraction of the commanded translation
  double odom_std_heading = 0.002;   // rad per cycle
  double odom_std_heading_rel = 0.1; // fraction of the commanded rotation
  double landmark_sigma = 0.05;      // m at zero distance
  double landmark_sigma_rel = 0.02;  // per metre of distance
  double line_sigma = 0.05;          // m
  double line_sigma_rel = 0.02;      // per metre
  double line_max_ground_z = 0.2;    // m: end points further from the ground are not lines on it
  int line_max_points = 24;          // end points used per frame
  double outlier_sigmas = 4.0;       // residuals beyond this many sigmas count as this many (robust)
  double jitter_xy = 0.01;           // m after resampling
  double jitter_heading = 0.005;     // rad
  double poor_fit = 2.5;             // RMS normalized residual above which particles are reseeded
  double reseed_fraction = 0.1;      // of the particles, when the fit is poor
  int refine_iterations = 6;
  double refine_prior_xy = 1.0;      // m: weak prior towards the start pose (for too few observations)
  double refine_prior_heading = 0.5; // rad
  double feedback_fraction = 0.05;   // of the particles put at a well-fitting refined estimate
  double localized_spread = 0.5;     // m: cloud spread below which the estimate counts as localized
  double localized_timeout = 3.0;    // s without a good vision update before `localized` drops
  double beam_settle = 0.1;          // s after a beam without vision updates
  static LocalizerParams from(const Parameters& p);
};

// One observation in the ground frame (2D), against a known team-frame point (landmarks) or any field line.
struct LocalizerObservation {
  Eigen::Vector2d ground = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> landmark;  // team frame; none = a point on some field line
  double sigma = 0.1;
};

class Localizer {
 public:
  static constexpr std::string_view kName = "Localizer";
  using Requires = agent::Requires<GameInfo, VisionFrame, BodyState>;
  using Uses = agent::Uses<Odometry>;  // the motion layer's, computed after the world model last cycle
  using Provides = agent::Provides<SelfPose>;

  // `field` must outlive the localizer.
  Localizer(const FieldModel& field, LocalizerParams params, std::uint64_t seed);
  void update(const GameInfo& game, const VisionFrame& vision, const Odometry& odometry, SelfPose& self);
  // Restart around a known pose (team frame) at server time `now`; vision is ignored for beam_settle s, as
  // the perceptions of the next cycles still show the robot where it was before the beam.
  void reset(const Eigen::Vector2d& position, double heading, double now, SelfPose& self);

  // For tests and tools.
  struct Particle {
    Eigen::Vector2d position;
    double heading;
  };
  const std::vector<Particle>& particles() const { return particles_; }
  // Sum of squared normalized (robust) residuals of the observations for a pose, and their count.
  double cost(const Eigen::Vector2d& position, double heading, std::span<const LocalizerObservation> obs) const;
  std::vector<LocalizerObservation> observations(const GameInfo& game, const VisionFrame& vision) const;
  // The exact pose from two landmarks seen at ground points g1, g2 that are at team points f1, f2.
  static std::optional<Particle> triangulate(const Eigen::Vector2d& g1, const Eigen::Vector2d& f1,
                                             const Eigen::Vector2d& g2, const Eigen::Vector2d& f2);

 private:
  void spread_uniformly();
  void predict(const Odometry& odometry);
  void weigh_and_resample(std::span<const LocalizerObservation> obs);
  void reseed(std::span<const LocalizerObservation> obs, int count);
  Particle mean() const;
  Particle refine(Particle start, std::span<const LocalizerObservation> obs) const;
  double nearest_line_residual(const Eigen::Vector2d& team, Eigen::Vector2d* normal) const;

  const FieldModel& field_;
  LocalizerParams params_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  std::vector<double> weights_;
  std::optional<Particle> estimate_;  // refined, odometry-propagated between frames
  double last_good_time_ = -1e9;
  double ignore_vision_until_ = -1e9;
  protocol::Side side_ = protocol::Side::None;
};

}  // namespace kicklab::agent
