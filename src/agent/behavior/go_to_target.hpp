#pragma once
// goToTarget (paper 001 section 4; spec ut-austin-villa-release.md 2.3): walk straight at a team-frame
// target while turning toward it at the same time (the omnidirectional walk lets the direction of motion
// and the heading differ), turn toward the final heading (if any) when near, slow down with the distance
// so the walk's lag does not carry the robot past the target, and stand when within the tolerances.
// Parameter sets by the paper's rules (choose_walk_set), only among the sets the walk has.
//
// The geometry is in pure functions of the target in the robot's ground frame (SelfPose::to_ground:
// x right, y forward) so that it can be checked without the simulator; the behaviour adds the state that
// needs memory (holding a reached position against localization jitter).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/behavior/behavior.hpp"
#include "agent/core/parameters.hpp"

namespace kicklab::agent {

// [behavior.go_to_target] of data/agent/defaults/behavior.toml (the file says what each one does).
struct GoToTargetParams {
  double turn_gain = 0.0;                  // turn fraction per rad of heading error
  double min_turn = 0.0;                   // fraction: the smallest turn when turning in place
  double max_turn = 0.0;                   // fraction: the largest turn
  double turn_slow_down = 0.0;             // translation speed * (1 - this * |turn| / max_turn)
  double near_distance = 0.0;              // m: within, turn toward the final heading
  double far_distance = 0.0;               // m: beyond, turn toward the target (a blend between)
  double slow_down_distance = 0.0;         // m: within, the speed ramps down with the distance
  double min_speed = 0.0;                  // fraction: the slowest approach
  double position_tolerance = 0.0;         // m: arrived
  double heading_tolerance = 0.0;          // rad: arrived
  double resume_distance = 0.0;            // m: a held position is left only beyond this
  double resume_heading = 0.0;             // rad: a held final heading is corrected only beyond this
  double sprint_bearing = 0.0;             // rad: "sprint" when the target is within this of the heading
  double sprint_exit_bearing = 0.0;        // rad: a sprint goes on until the bearing is beyond this
  double positioning_ball_distance = 0.0;  // m: "positioning" within this of the ball
  double positioning_exit_distance = 0.0;  // m: positioning goes on until the ball is beyond this

  // Reads and checks them (ParameterError naming the key and its file for a missing or senseless value).
  static GoToTargetParams from(const Parameters& params);
};

// The walk's parameter set names the behaviour may ask for.
inline constexpr std::string_view kInitialSet = "initial";
inline constexpr std::string_view kSprintSet = "sprint";
inline constexpr std::string_view kPositioningSet = "positioning";

// Angle wrapped to (-pi, pi].
double wrap_angle(double a);
// Bearing of a ground-frame point: rad, counter-clockwise from the forward axis (0 for the origin).
double bearing_of(const Eigen::Vector2d& ground);
// Forward and side fractions that move the robot along `bearing` at `speed` in [0, 1]: the steps are
// fractions of different maxima, so side = tan(bearing) * forward / ratio, and the larger fraction is
// `speed` (the release's getWalk saturation). side_to_forward_ratio: the walk set's max side step / max
// forward step (MotionStatus::side_to_forward). Turn 0, set "initial".
WalkCommand direction_command(double bearing, double speed, double side_to_forward_ratio);
// Speed fraction for a target `distance` away: 1 beyond slow_down_distance, then linear in the
// distance down to min_speed; 0 within position_tolerance.
double approach_speed(double distance, const GoToTargetParams& p);
// The heading error to turn away: toward the target's bearing beyond far_distance, toward the final
// heading (relative to the current one; none: no turn) within near_distance, linearly blended between.
double heading_error_toward(double distance, double bearing, std::optional<double> final_heading_error,
                            const GoToTargetParams& p);
// Turn fraction for a heading error: turn_gain * error clipped to [-max_turn, max_turn]; at least min_turn
// (toward the error) when `in_place`, since a small turn in place would not move the feet.
double turn_command(double heading_error, bool in_place, const GoToTargetParams& p);
// One cycle of goToTarget toward `target_in_ground` with an optional final heading (as an error from the
// current heading): turn by heading_error_toward, translation along the bearing at the approach speed
// lessened by turn_slow_down while turning hard (none when `hold_position` or within position_tolerance).
// Set "initial" (choose_walk_set picks one).
WalkCommand command_toward(const Eigen::Vector2d& target_in_ground, std::optional<double> final_heading_error,
                           double side_to_forward_ratio, const GoToTargetParams& p,
                           bool hold_position = false);
// Within the position tolerance and, when there is a final heading, the heading tolerance.
bool arrived(double distance, std::optional<double> final_heading_error, const GoToTargetParams& p);
// The paper's set rules, each only when `sets` has that set: "positioning" within
// positioning_ball_distance of the ball (when known), else "sprint" when the target is not near
// (beyond near_distance) and its bearing is within sprint_bearing, else "initial". With hysteresis from
// `current` (the walk's set now): a positioning walk goes on until the ball is beyond
// positioning_exit_distance, a sprint until the bearing is beyond sprint_exit_bearing, so a bearing or a
// ball distance hovering at a threshold does not blend the sets back and forth every cycle.
std::string choose_walk_set(double bearing, double distance, std::optional<double> ball_distance,
                            std::string_view current, const std::vector<std::string>& sets,
                            const GoToTargetParams& p);

// The stop request: Stand. After walking the motion layer makes that the walk's own stop (steps slowing to
// stop_step_fraction, then its standstill, the release's STAND), from a skill the stand skill. Head scanning.
MotionRequest stop_request();

class GoToTarget : public Behavior {
 public:
  static constexpr std::string_view kName = "GoToTarget";
  // `walk_sets`: the names of the walk's parameter sets (the behaviour never names another).
  GoToTarget(const Parameters& params, std::vector<std::string> walk_sets);
  GoToTarget(GoToTargetParams params, std::vector<std::string> walk_sets);

  // A new target (team frame) and optional final heading (rad, team frame); clears "arrived".
  void set_target(const Eigen::Vector2d& position, std::optional<double> heading = std::nullopt);
  const Eigen::Vector2d& target() const { return target_; }
  std::optional<double> target_heading() const { return heading_; }

  std::string_view name() const override { return kName; }
  bool is_ready(const BehaviorInput&) const override { return true; }
  // Walks toward the target; at it, asks stop_request and returns true (and keeps doing so while there).
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override;

  const GoToTargetParams& params() const { return params_; }
  const std::vector<std::string>& walk_sets() const { return sets_; }

 private:
  GoToTargetParams params_;
  std::vector<std::string> sets_;
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();
  std::optional<double> heading_;
  bool holding_position_ = false;  // reached the position; left again only beyond resume_distance
  bool holding_heading_ = false;   // reached the final heading; corrected again only beyond resume_heading
};

// stop() from any gait: asks stop_request() and reports done once the motion layer stands (the walk's
// standstill or the stand skill ended). The walk slows its own steps before it stops (motion layer), so
// there is nothing to ramp here.
class Stop : public Behavior {
 public:
  static constexpr std::string_view kName = "Stop";
  std::string_view name() const override { return kName; }
  bool is_ready(const BehaviorInput&) const override { return true; }
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override;
};

}  // namespace kicklab::agent
