#pragma once
// Kicking the ball toward a target with UT Austin Villa's IK kicks (paper 001 section 5.1.1):
//   Approach - every cycle the kick of least cost (kick_choice.hpp, with hysteresis) gives the pose to walk
//              to, reached with GoToTarget (its positioning set near the ball). The pose is entered along
//              its lane, the line from the ball through the pose: first the staging point staging_distance
//              beyond the pose on that line, facing the pose's heading, then (once within lane_width of the
//              line and lane_heading of the heading) the pose itself, so the last steps walk at the ball
//              and stop short of it instead of sweeping past it sideways; that last walk holds the kick's
//              own tighter position tolerance (final_position_tolerance_m). With the ball in the path to the
//              staging point, first a waypoint beside the ball (detour_waypoint). Near the ball the walk's
//              speed is capped so the feet do not run into it.
//   Stop     - as soon as the kicking foot's IK reaches more than start_reach of the kick's trajectory
//              points with the ball where the world model sees it (IkKicks::reachable_fraction: the
//              paper's "> 90%"), the walk is stopped; once its steps have ended (MotionStatus::stepping
//              false) the reach is tested again: at least abort_reach, the kick; else back to the approach.
//   Kick     - the kick's skill is asked for, with the ball relative to the robot (the skill's curve is
//              placed on it). While it has not started, a reach fallen below abort_reach (the ball rolled or
//              the estimate jumped) goes back to the approach.
//   Done     - the skill has played (MotionStatus::busy seen true, then false): execute returns true and
//              the robot stands.
// Parameters: [behavior.kick] of data/agent/defaults/kick_behavior.toml.
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/behavior/behavior.hpp"
#include "agent/behavior/go_to_target.hpp"
#include "agent/behavior/kick_choice.hpp"
#include "agent/core/parameters.hpp"
#include "agent/motion/ik_kicks.hpp"

namespace kicklab::agent {

// [behavior.kick] (the file says what each one does).
struct KickBallParams {
  KickCostParams cost;
  double switch_margin = 0.0;       // cost: another kick replaces the chosen one only when this cheaper
  double start_reach = 0.0;         // fraction of the trajectory reachable to start the kick (paper: 0.9)
  double abort_reach = 0.0;         // fraction below which a kick asked for but not started is given up
  int reach_samples = 0;            // trajectory points the reach test samples
  double retarget_distance = 0.0;   // m: the pose moved this much before GoToTarget is re-aimed
  double retarget_heading = 0.0;    // rad: the pose turned this much before GoToTarget is re-aimed
  double detour_clearance = 0.0;    // m: the waypoint's distance from the ball when going round it
  double staging_distance = 0.0;    // m: the staging point beyond the pose on the ball -> pose line
  double lane_width = 0.0;          // m: the final walk to the pose starts within this of that line ...
  double lane_heading = 0.0;        // rad: ... facing the pose's heading within this
  double lane_exit_width = 0.0;     // m: and goes on until the robot is this far off the line ...
  double lane_exit_heading = 0.0;   // rad: ... or this far off the heading
  double final_position_tolerance = 0.0;  // m: GoToTarget's position tolerance on the final walk ...
  double final_resume_distance = 0.0;     // m: ... and its resume distance (the kick's reach is narrow)
  double near_ball_distance = 0.0;  // m: within this of the ball the walk's speed is capped ...
  double near_ball_speed = 0.0;     // ... at this fraction of the set's maximum steps
  double head_pitch = 0.0;          // rad (+ = up): look down so the ball before the feet stays in view
  static KickBallParams from(const Parameters& params);
};

// The waypoint beside the ball when it is in the path from `self` to `pose`: `clearance` from the ball on
// the side of that path the robot walks on (the side of the segment's point nearest the ball; the left of
// the walking direction when the ball is exactly on the segment).
Eigen::Vector2d detour_waypoint(const Eigen::Vector2d& self, const Eigen::Vector2d& pose,
                                const Eigen::Vector2d& ball, double clearance);

// The staging point: `distance` beyond the pose on the line from the ball through the pose (behind the
// pose when the pose is on the ball).
Eigen::Vector2d staging_point(const KickPose& pose, const Eigen::Vector2d& ball, double distance);
// Whether the robot is in the pose's lane: within `width` of the ball -> pose line, not past the ball
// along it, and facing the pose's heading within `heading`.
bool in_lane(const Eigen::Vector2d& self, double self_heading, const KickPose& pose, const Eigen::Vector2d& ball,
             double width, double heading);

// Caps a walk command's translation at `speed` (the larger of |forward| and |side| at most that, the
// direction kept); turn unchanged.
WalkCommand cap_speed(WalkCommand c, double speed);

// The reach test: the fraction of `kick`'s trajectory the foot reaches with the ball at `ball` (robot
// ground frame: x right, y forward). IkKicks::reachable_fraction in play; a stand-in in geometry tests.
using ReachTest = std::function<double(const IkKickDefinition& kick, const Eigen::Vector2d& ball)>;

// IkKicks' own test (`kicks` must outlive the returned function).
inline ReachTest reach_test_of(const IkKicks& kicks, int samples) {
  return [&kicks, samples](const IkKickDefinition& k, const Eigen::Vector2d& ball) {
    return kicks.reachable_fraction(k.name, ball, samples);
  };
}

class KickBall : public Behavior {
 public:
  static constexpr std::string_view kName = "KickBall";
  enum class Phase { Approach, Stop, Kick, Done };

  // `kicks`: the kicks to choose from (IkKicks::kicks()); `reach`: their reach test; `walk_sets`: the
  // walk's set names (GoToTarget); `target`: where the ball should go (team frame).
  KickBall(const Parameters& params, std::vector<std::string> walk_sets, std::vector<IkKickDefinition> kicks,
           ReachTest reach, const Eigen::Vector2d& target);
  KickBall(KickBallParams params, GoToTargetParams go, std::vector<std::string> walk_sets,
           std::vector<IkKickDefinition> kicks, ReachTest reach, const Eigen::Vector2d& target);

  void set_target(const Eigen::Vector2d& target) { target_ = target; }
  const Eigen::Vector2d& target() const { return target_; }

  std::string_view name() const override { return kName; }
  bool is_ready(const BehaviorInput& in) const override { return in.ball.known && !kicks_.empty(); }
  // Approach, kick; true once the kick has played (standing from then on).
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override;

  Phase phase() const { return phase_; }
  // The kick chosen (or playing, or played); nullptr before the first cycle.
  const IkKickDefinition* chosen() const { return chosen_ ? &kicks_[*chosen_] : nullptr; }
  // Server time the kick's skill was first asked for / seen playing (< 0: not yet).
  double requested_time() const { return requested_time_; }
  double started_time() const { return started_time_; }
  bool detouring() const { return detouring_; }
  bool in_lane() const { return in_lane_; }
  double last_reach() const { return last_reach_; }
  int choice_changes() const { return choice_changes_; }  // times the chosen kick changed after the first
  const KickBallParams& params() const { return params_; }

 private:
  void approach(const BehaviorInput& in, BehaviorOutput& out);
  void stop(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball_ground);
  void kick(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball_ground);

  KickBallParams params_;
  GoToTarget go_;     // to the staging point or round the ball
  GoToTarget final_;  // along the lane to the pose, with the kick's tolerances
  std::vector<IkKickDefinition> kicks_;
  ReachTest reach_;
  Eigen::Vector2d target_;
  Phase phase_ = Phase::Approach;
  std::optional<std::size_t> chosen_;
  bool aimed_ = false;
  bool detouring_ = false;
  bool in_lane_ = false;
  bool started_ = false;
  double requested_time_ = -1.0;
  double started_time_ = -1.0;
  double last_reach_ = 0.0;
  int choice_changes_ = 0;
};

}  // namespace kicklab::agent
