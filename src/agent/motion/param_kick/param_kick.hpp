#pragma once
// Jouandeau & Hugel's parametrised three-position kick (paper 000, section II, Tables I-II) for kicklab's Nao:
// a Cartesian trajectory of the torso and both feet, solved by leg IK (robot/leg_ik.hpp) every cycle.
//
// Frames. G = the kick's ground frame: origin at the kicking foot's sole centre when the kick starts (that
// foot stays planted until the raise), axes of the robot frame (x right, y forward, z up) levelled on the
// kicking foot. S = the support foot's sole frame once it has stepped (its sole centre, same axes: the
// support foot stays flat and unturned). The sole centre of a foot = the centre of its foot box's bottom
// face; the toe tip = the middle of the box's bottom front edge (the foot body's +y face at sole level).
//
// The twelve position parameters (Table II/III names; degrees and metres as the paper writes them):
//   xToe0 zToe0 angT0 angFS0   backward position (end of "put the kicking foot backward")
//   xToe  zToe  angT1 angFS1   position at strike (end of the first sweep, 0.11 s; the middle of the sweep)
//   xToe2 zToe2 angT2 angFS2   forward position (end of the second sweep)
//   xToe*: the kicking toe tip ahead (+y of S) of the support foot's ankle (its pitch anchor), m;
//   zToe*: the kicking toe tip above the support foot's ankle (0.05 m above the ground), m. The ankle, not
//          the sole, is the reference: L3M's leg IK works on ankle positions, and only so does Table II's
//          strike (7 mm) put the toe at the ball's height (its centre is 0.042 m up) rather than dragging it
//          along the ground, and Fig. 3's optimum near (0.2, 0.01) sit on the ball;
//   angT*: the torso's pitch from vertical in the sagittal plane, degrees, negative = leaning forward (the
//          backward position's -50 "rocks the trunk forward", the forward position's +45 rocks it back); the
//          torso turns about the support hip (the hips stay where the balance put them);
//   angFS*: the kicking sole's pitch from the ground, degrees, positive = toe down (73 at the backward
//          position: the foot nearly vertical behind, heel up; -65 forward: toe up after the follow-through).
// The kicking toe's sideways place is fixed (param_kick.swing.lateral_m from the support ankle).
// Toe point and foot rotation are interpolated linearly between positions, the torso pitch too.
//
// Reach: a foot target farther than the leg's stretch (hip pitch anchor to ankle pitch anchor, less
// param_kick.swing.reach_margin_m) is first moved back, its rotation kept: the kicking foot horizontally
// (backward along G's y: the toe keeps its height and goes as far forward as the leg reaches), the support
// foot toward the hip (the hips end lower than planned); so the IK stays on its fast closed form.
// Reachability with kicklab's Nao (hip-ankle 0.22 m, ankle 0.05 m above the sole, toe 0.11 m ahead of the
// ankle): the expert strike (0.22 m ahead, 7 mm up, 40 deg toe down) and forward (0.30, 0.21, -65) positions
// lie beyond the kicking leg's reach from where the balance puts the hips, and the forward torso pitch +45
// beyond the support hip pitch's -25 deg stop; the IK then returns the nearest clamped solution (the leg
// stretched toward the target), reported by reachable()/unreachable_phases(). The sweep still passes
// through the ball's place (the kick-distance task puts the ball where the expert's toe really sweeps).
//
// Phases (Table I; param_kick.phase.*): sway hips over the kicking foot 0.22 s; lift, swing, put down the
// support foot 0.30 s (it lands step.forward_m ahead, stance.ankle_spacing_m beside the kicking foot); tilt
// sideways and transfer the load onto the support foot 0.60 s (torso bent stance.bend_deg toward it); raise
// the body (support hip to height.raised_hip_m) and the kicking foot (to lift.*) 0.40 s; kicking foot
// backward 0.30 s; sweep to strike 0.11 s; sweep forward 0.11 s = 2.04 s. At the end of each phase the hips
// are placed (horizontally) so that the planned posture's centre of mass is over the balance point of that
// phase (param_kick.balance.*); in between everything is interpolated linearly (positions) and by slerp
// (rotations), the step adding a sine lift of step.height_m.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "agent/core/parameters.hpp"
#include "robot/leg_ik.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

// One of the three leg positions, SI (m, rad).
struct KickPosition {
  double x_toe = 0.0, z_toe = 0.0;  // the kicking toe tip relative to the support foot's ankle (S axes)
  double torso_pitch = 0.0;         // rad from vertical, negative = forward
  double sole_pitch = 0.0;          // rad from the ground, positive = toe down
};

enum class KickPhase { Sway, Step, Transfer, Raise, Backward, Strike, Forward };
inline constexpr std::size_t kKickPhases = 7;

// Every number of the kick, read from agent Parameters ("param_kick.*", data/agent/defaults/param_kick.toml).
struct ParamKickParams {
  std::array<KickPosition, 3> positions;  // backward, strike, forward
  std::array<double, kKickPhases> phase_s{};
  double ankle_spacing = 0.0, bend = 0.0, stance_torso_pitch = 0.0;
  double step_forward = 0.0, step_height = 0.0;
  double sway_lateral = 0.0, sway_forward = 0.0, support_lateral = 0.0, support_forward = 0.0;
  int balance_iterations = 0;
  double hip_rise = 0.0, raised_hip = 0.0;
  double lift_x_toe = 0.0, lift_z_toe = 0.0, lift_sole_pitch = 0.0;
  double swing_lateral = 0.0, gain_scale = 1.0, feed_forward = 0.0;
  double search_step = 0.0, search_max = 0.0;  // rad, the IK fallback's scan (param_kick.ik.*)
  int search_refine = 0;                        // bisection steps after the scan
  double lead = 0.0;          // s the sampled targets run ahead of the kick's clock
  double reach_margin = 0.0;  // m short of the leg's full stretch a too-far foot target is pulled back to

  double duration() const;  // s, the sum of the phases
  // Throws ParameterError for a missing key or a non-positive time.
  static ParamKickParams from(const Parameters& params);
};

// The kicking leg a MotionRequest::kick names: "right" or "left" (nullopt for anything else).
std::optional<robot::LegSide> param_kick_leg(std::string_view name);

// The twelve position parameters' names in Table III order of positions (backward, strike, forward; each
// x z angT angFS), and the Parameters key of one ("param_kick.<name>").
const std::array<std::string, 12>& param_kick_names();
std::string param_kick_key(const std::string& name);

// The planned poses at one instant, in G.
struct KickFrame {
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d support_sole = Eigen::Isometry3d::Identity();  // sole centre, axes of the foot
  Eigen::Isometry3d kick_sole = Eigen::Isometry3d::Identity();
};

// The kick's trajectory for one kicking leg, started from the measured posture.
class ParamKick {
 public:
  ParamKick(const robot::RobotModel& model, ParamKickParams params);

  // Plans the kick from the joint angles now (model order): G from the kicking foot, the torso's pose in G,
  // the arms held where they are. Then every keyframe (with its balance).
  void start(robot::LegSide kicking, std::span<const double> angles);
  // The joint targets (model order; legs from IK, arms as at the start; the head untouched) for time t s
  // after the start, with the targets' rate (rad/s) in `rate` when given.
  void targets(double t, std::vector<double>& angles, std::vector<double>* rate = nullptr) const;
  // The targets sampled every `dt` s from 0 to the duration (the motion layer's cycles: IK once per cycle
  // and kick, not per call). sampled(k) = targets(min(k dt + lead, duration)): the joints lag their targets
  // (PID, the one-cycle effector delay), so the targets run param_kick.swing.lead_s ahead of the clock.
  void sample(double dt);
  std::size_t samples() const { return samples_.size(); }
  const std::vector<double>& sampled(std::size_t k) const { return samples_[std::min(k, samples_.size() - 1)]; }
  KickFrame frame(double t) const;
  KickPhase phase(double t) const;
  double phase_end(KickPhase p) const;  // s from the start
  double duration() const { return params_.duration(); }
  const ParamKickParams& params() const { return params_; }
  robot::LegSide kicking() const { return kicking_; }
  // Whether every keyframe's legs were within reach and limits (IK not clamped); which were not.
  bool reachable() const { return unreachable_.empty(); }
  const std::vector<std::string>& unreachable_phases() const { return unreachable_; }

  // The sole centre and toe tip of a foot body in its local frame (robot model geometry).
  Eigen::Vector3d sole_offset(robot::LegSide side) const;
  Eigen::Vector3d toe_offset(robot::LegSide side) const;
  // Where the kicking toe tip is at the strike position, in G, as planned and as the (clamped) IK puts it
  // (forward kinematics of the solution; the ball's spot follows from it).
  Eigen::Vector3d strike_toe() const;
  Eigen::Vector3d reached_toe(double t) const;
  // The kicking toe tip relative to the support ankle (S axes = G axes) by FK of the IK solution at t, and the
  // torso pitch (rad, negative = forward) the solution gives relative to the support sole.
  Eigen::Vector3d reached_toe_from_support(double t) const;
  double reached_torso_pitch(double t) const;
  // The support sole centre in G after the step.
  Eigen::Vector3d support_spot() const;

 private:
  struct Leg {
    std::array<double, 6> angles{};
    bool reachable = true;
    std::string why;  // when not reachable
  };
  // A foot body target (torso frame) pulled back until the ankle is within the leg's reach: along `back`
  // (unit, torso frame) when that can get there, else toward the hip.
  Eigen::Isometry3d within_reach(robot::LegSide side, Eigen::Isometry3d foot, const Eigen::Vector3d* back,
                                 bool& pulled) const;
  struct Solution {
    Leg support, kick;
    Eigen::Isometry3d torso;  // the frame's, or with its pitch moved to what the support leg can do
  };
  // One leg's IK for a sole pose in G seen from `torso` (G); `yaw_pitch` fixes the hip yaw-pitch joint.
  // `yaw_pitch_fallback`: when the free solution breaks a limit, try again with the yaw-pitch at its limit
  // (a Newton search: costly, so not for the probes of nearest_feasible).
  Leg solve_leg(robot::LegSide side, const Eigen::Isometry3d& torso, const Eigen::Isometry3d& sole,
                const double* yaw_pitch, bool yaw_pitch_fallback = true) const;
  // Leg angles for a frame. When a leg's joint limits cannot meet it, the nearest torso pitch (support leg)
  // and then the nearest kicking sole pitch about its toe tip (kicking leg) that they can meet are taken.
  Solution solve(const KickFrame& f) const;
  // The offset nearest 0 (steps of ik.search_step_deg up to ik.search_max_deg either way, then bisection)
  // for which `ok` holds; 0 when none.
  template <class Ok>
  double nearest_feasible(Ok ok) const;
  Eigen::Vector3d com(const KickFrame& f) const;  // centre of mass in G of the frame's posture
  void balance(KickFrame& f, const Eigen::Vector2d& target) const;
  KickFrame kicking_position(const KickPosition& p, const KickFrame& base) const;
  // The point the toe offsets are measured from: the support foot's ankle pitch anchor (in G).
  Eigen::Vector3d support_reference(const KickFrame& f) const;

  const robot::RobotModel& model_;
  ParamKickParams params_;
  robot::LegSide kicking_ = robot::LegSide::Right;
  robot::LegSide support_ = robot::LegSide::Left;
  std::vector<double> start_angles_;
  std::array<KickFrame, kKickPhases + 1> keys_;  // pose at the start and at the end of each phase
  std::array<std::size_t, 2> foot_bodies_{};     // left, right
  Eigen::Vector3d hip_anchor_[2];                // hip pitch anchor, torso frame (left, right)
  Eigen::Vector3d ankle_in_foot_[2];             // ankle pitch anchor in the foot body's frame
  double leg_reach_[2] = {0.0, 0.0};             // m, hip pitch anchor to ankle pitch anchor, stretched
  double weight_sign_ = 1.0;                     // +1: support foot on the left (x < 0 side)
  std::vector<std::string> unreachable_;
  std::vector<std::vector<double>> samples_;
};

}  // namespace kicklab::agent
