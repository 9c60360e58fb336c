#pragma once
// Dribbling by walking into the ball (issue 6; the paper's driveBallToGoal2 task dribbles this way): go to a
// point behind the ball on the line from the target through the ball, facing the target (goToTarget; a
// detour to the side first when the robot is on the target's side of the ball, so it does not walk the
// ball the wrong way), then walk through the ball toward the target, in the "positioning" set when the
// walk has it. The push ends when the ball is no longer in front of the feet (lost sideways, left
// behind, rolled away, or the robot turned off the line): then the approach starts again.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "agent/behavior/behavior.hpp"
#include "agent/behavior/go_to_target.hpp"
#include "agent/core/parameters.hpp"

namespace kicklab::agent {

// [behavior.dribble] of data/agent/defaults/behavior.toml.
struct DribbleParams {
  double behind_distance = 0.0;    // m: torso centre behind the ball centre at the approach point
  double detour_distance = 0.0;    // m: sideways clearance of the ball when going round it
  double behind_margin = 0.0;      // m: "behind the ball": this far behind it along the dribble line
  double start_distance = 0.0;     // m: the push starts within this of the approach point ...
  double start_heading = 0.0;      // rad: ... facing the target within this
  double keep_lateral = 0.0;       // m: the push ends when the ball is this far sideways of the torso,
  double keep_heading = 0.0;       // rad: or the heading this far off the dribble direction,
  double lose_distance = 0.0;      // m: or the ball this far away (or behind the torso)
  double push_through = 0.0;       // m: the push walks at a point this far beyond the ball
  double push_speed = 0.0;         // fraction of full speed while pushing
  double retarget_distance = 0.0;  // m: the approach point moved this much before goToTarget is re-aimed
  double done_distance = 0.0;      // m: done when the ball is this close to the target
  double head_pitch = 0.0;         // rad (+ = up): look down at the ball in front of the feet
  static DribbleParams from(const Parameters& params);
};

// Unit vector from the ball toward the target (+x when they coincide).
Eigen::Vector2d dribble_direction(const Eigen::Vector2d& ball, const Eigen::Vector2d& target);
// The approach point: `behind` behind the ball on the target -> ball line.
Eigen::Vector2d approach_point(const Eigen::Vector2d& ball, const Eigen::Vector2d& target, double behind);
// Whether `self` is behind the ball (at least `margin` behind it along the dribble direction).
bool behind_ball(const Eigen::Vector2d& self, const Eigen::Vector2d& ball, const Eigen::Vector2d& target,
                 double margin);
// The detour point beside the ball on the robot's side of the dribble line (left of it when on the line):
// level with the ball while the robot is ahead of it, then beside and behind it.
Eigen::Vector2d detour_point(const Eigen::Vector2d& self, const Eigen::Vector2d& ball,
                             const Eigen::Vector2d& target, double clearance);
// Whether a push in progress still has the ball in front: `ball_in_ground` (x right, y forward),
// `heading_error` from the dribble direction.
bool push_holds(const Eigen::Vector2d& ball_in_ground, double heading_error, const DribbleParams& p);

class Dribble : public Behavior {
 public:
  static constexpr std::string_view kName = "Dribble";
  enum class Phase { Approach, Push };

  // `target`: where the ball should go (team frame), e.g. the opponent goal (15, 0).
  Dribble(const Parameters& params, std::vector<std::string> walk_sets, const Eigen::Vector2d& target);

  void set_target(const Eigen::Vector2d& target) { target_ = target; }
  const Eigen::Vector2d& target() const { return target_; }
  Phase phase() const { return phase_; }
  int pushes() const { return pushes_; }  // times a push started

  std::string_view name() const override { return kName; }
  bool is_ready(const BehaviorInput& in) const override { return in.ball.known; }
  // Returns true (standing) once the ball is within done_distance of the target.
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override;

 private:
  void approach(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball);
  void push(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& ball);

  DribbleParams params_;
  GoToTarget go_;
  Eigen::Vector2d target_;
  Phase phase_ = Phase::Approach;
  bool aimed_ = false;  // go_ has a target
  int pushes_ = 0;
};

}  // namespace kicklab::agent
