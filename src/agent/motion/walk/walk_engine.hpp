#pragma once
// The walk engine's trajectory generator (paper 001 section 4.1 after Graf et al.; spec
// ut-austin-villa-release.md 2.3-2.4): desired forward/side/turn in, each cycle the poses of both feet
// relative to the torso, the hip yaw-pitch ("groin") for turning and the cycle's odometry out. No IK, no
// joint control, no balance feedback: those belong to the motion manager's integration.
//
// Frames: the robot frame of robot/kinematics.hpp (x right, y forward, z up, origin at the torso centre);
// foot poses are of the foot body's centre, what robot::solve_leg_ik takes.
//
// Gait (one phase = one step of phase_length s, normalized time tau in [0, 1); no double support):
// - Torso side shift (the double linear inverted pendulum): the torso leans toward the stance foot by
//   shift_amount * w(s), w(s) = (cosh(kT/2) - cosh(k s)) / (cosh(kT/2) - 1), s = (tau - 0.5) T in seconds,
//   k = sqrt(g / walk_height). w is 1 at mid-stance and 0 at each switch, where by symmetry the positions
//   and velocities of both pendulum solutions match. CORRECTED unit quirk: the release evaluates cosh(k t)
//   with t a phase fraction and k from mm; here s is in seconds and k in 1/s.
// - Forward / side: the stance foot moves back (right, left) by step * dt / T each cycle, so the torso
//   advances exactly one step per phase and the odometry is the step; the swing foot goes from where it
//   was to +step/2 (forward) over [fraction_still, fraction_still + fraction_moving], along a raised cosine
//   blended toward constant speed by swing_shape (a lower peak speed for the saturating hip motors).
//   Sideways only the leading leg (the left one when walking left) steps out (to +step_y from its stance
//   place), the other closes to its standing place: the feet never come closer than foot_separation.
// - Height: the swing foot lifts by step_height * 0.5 (1 - cos(2 pi (tau - f_g) / f_a)) for tau in
//   (fraction_on_ground, fraction_on_ground + fraction_in_air), 0 otherwise; only while walking.
// - Turning: only the turning-side foot yaws outward (the Nao's hip yaw-pitch turns each leg outward
//   only): it opens to step_turn while swinging, and while it stands its yaw returns to 0, turning the
//   torso by step_turn. So the torso turns one turn step per two phases. groin = minus the open yaw.
// - Swing ankle pitch: swing_ankle_offset * sin(pi * air fraction) (0 at lift-off and touchdown), about
//   the leg's own pitch axis (tilted by the leg's side angle from the hip), so that no hip yaw-pitch is
//   needed for it: a pitch about the torso's x axis on a leg stepped out would need the yaw-pitch joint
//   turned inward, beyond its 1-degree limit.
// - Step sizes: request fraction (clamped to [-1, 1]) * max_step_size, slowed by the COM error (2.3),
//   P-smoothed with pid_step_size_* each cycle, then cropped to +-|max_step_size|.
// - Standing: walking starts with a non-zero request; with a zero request the steps decay (the same
//   smoothing toward 0) and the walk stops at the first phase switch where every smoothed step is within
//   stop_step_fraction of its maximum, so a robot at full speed takes its slowing steps instead of planting
//   its feet. A standing engine keeps the feet at their standing place (x = +-foot_separation / 2, y under
//   the hip, z = hip - walk_height), no shift, no lift, and zero step sizes. Stopping snaps the feet back
//   from where the last (decayed) step left them: at most half of a step that small.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "agent/motion/walk/walk_params.hpp"
#include "robot/model.hpp"

namespace kicklab::agent::walk {

// Where the legs hang, from the robot model: the hip (pitch joint anchor) height and the foot centre's
// forward offset with every joint at 0.
struct WalkGeometry {
  double hip_x = 0.0;   // m, robot frame, |x| of each hip
  double hip_z = 0.0;   // m, robot frame
  double foot_y = 0.0;  // m, robot frame
};
WalkGeometry walk_geometry(const robot::RobotModel& model);

struct WalkRequest {
  double forward = 0.0;  // fraction of max_step_size_x, + = forward (robot +y)
  double side = 0.0;     // fraction of max_step_size_y, + = left (robot -x)
  double turn = 0.0;     // fraction of max_step_size_angle, + = counter-clockwise (left)
  double com_error = 0.0;  // m, sensed minus expected COM (spec 2.3 slow-down); 0 without feedback
};

struct WalkOutput {
  Eigen::Isometry3d left_foot = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d right_foot = Eigen::Isometry3d::Identity();
  double groin = 0.0;  // rad, hip yaw-pitch of both legs (<= 0: opens the turning-side leg)
  // This cycle's torso motion on the ground, in the torso's frame: x right, y forward (m); rotation
  // counter-clockwise (rad).
  Eigen::Vector2d odometry_translation = Eigen::Vector2d::Zero();
  double odometry_rotation = 0.0;
  bool walking = false;
  bool left_swing = false;  // which leg swings in this phase
  double phase = 0.0;       // tau in [0, 1)
  double step_forward = 0.0;  // m per phase (smoothed)
  double step_side = 0.0;     // m per phase, + = left
  double step_turn = 0.0;     // rad per two phases, + = counter-clockwise
  double shift = 0.0;         // m, the torso's side shift toward the stance foot (>= 0 when shift_amount is)
  double swing_height = 0.0;  // m, above the standing height
};

class WalkEngine {
 public:
  // Throws WalkParamsError (validate_walk_params) for undefined parameters.
  WalkEngine(const WalkParams& params, const WalkGeometry& geometry);

  // Advances by dt seconds (one simulator cycle, 0.02 s) toward `request`.
  WalkOutput step(const WalkRequest& request, double dt);

  const WalkParams& params() const { return params_; }
  // A new set takes effect from the next cycle (the state is kept: smoothed steps, phase, feet).
  void set_params(const WalkParams& params);

 private:
  // A foot's place relative to its standing place, in the torso's ground frame.
  struct Foot {
    double forward = 0.0;  // m, + = forward
    double left = 0.0;     // m, + = left
    double yaw = 0.0;      // rad, + = counter-clockwise
  };

  void smooth_steps(const WalkRequest& request);
  bool steps_small() const;  // every smoothed step within stop_step_fraction of its maximum
  void start_phase();
  Eigen::Isometry3d foot_pose(const Foot& foot, bool left, double lift, double pitch, double shift) const;

  WalkParams params_;
  WalkGeometry geometry_;
  bool walking_ = false;
  bool left_swing_ = true;
  double tau_ = 0.0;
  double step_forward_ = 0.0;
  double step_side_ = 0.0;
  double step_turn_ = 0.0;
  Foot left_;
  Foot right_;
  Foot swing_start_;   // the swing foot's place when its phase began
  Foot stance_start_;  // the stance foot's place when its phase began
};

}  // namespace kicklab::agent::walk
