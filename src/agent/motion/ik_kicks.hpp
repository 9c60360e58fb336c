#pragma once
// UT Austin Villa's IK kicks as the behaviour chooses and starts them (paper 001 section 5.1): each kick is
// a skill of the skill library whose kicking-foot trajectory is a curve of waypoints relative to the ball
// (skill.hpp: STARTCURVE ... controlpoint ... ENDCURVE, motion/ik_kick for the spline), plus where the
// ball must be relative to the robot when it starts and where it sends the ball. The list of kicks is
// data/kicks/ik_kicks.toml; their numbers (waypoints, speed, ball offsets) are agent parameters
// ("kick_ik.<name>.*", data/agent/defaults/kick_ik.toml) so that an optimizer writes a parameter layer.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "agent/core/parameters.hpp"
#include "agent/motion/skill.hpp"
#include "robot/leg_ik.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

struct IkKickDefinition {
  std::string name;   // "forward_right", "in45_left", "out90_right", "side_left", "behind_right", ...
  std::string skill;  // its skill in the skill library
  robot::LegSide leg = robot::LegSide::Right;  // the kicking leg
  double direction = 0.0;  // rad: where the ball goes relative to the robot's heading, + = to the left
  // Where the ball should be relative to the robot when the kick starts (robot ground frame: x right,
  // y forward; m): the approach walks the robot to the spot that puts the ball there.
  Eigen::Vector2d ball_offset = Eigen::Vector2d::Zero();
};

class IkKicks {
 public:
  // `model`, `skills` and `params` must outlive this. Throws SkillError / ParameterError naming the file
  // and the key for a kick whose skill is not in `skills`, a bad leg or a missing parameter.
  IkKicks(const robot::RobotModel& model, const SkillLibrary& skills, const Parameters& params,
          const std::filesystem::path& data_dir = {});

  const std::vector<IkKickDefinition>& kicks() const { return kicks_; }
  // Throws SkillError listing the known names.
  const IkKickDefinition& get(std::string_view name) const;

  // The fraction (0..1) of the kick's trajectory points, sampled at `samples` normalized times, that the
  // kicking leg's IK reaches with the ball at `ball` (robot ground frame) and the robot in its stand
  // posture: the paper's "the foot can reach more than 90% of the points" test for starting the kick.
  double reachable_fraction(std::string_view name, const Eigen::Vector2d& ball, int samples = 20) const;

 private:
  const robot::RobotModel& model_;
  const SkillLibrary& skills_;
  const Parameters& params_;
  std::vector<IkKickDefinition> kicks_;
};

}  // namespace kicklab::agent
