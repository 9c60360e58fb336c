#pragma once
// The motion layer: turns a MotionRequest into this cycle's hinge velocities and reports the odometry.
//   Stand: the "stand" skill once, then its targets held (the crouched posture walks start from);
//   Skill: the named skill played to its end (a skill is not cut short by a new request, except that a
//          fall detected while standing always wins: the behaviour asks for a get-up). So the stand,
//          playing or held, gives way to any Skill request at once; any other skill finishes first, and
//          a skill still asked for when it ends starts again (a get-up retried). Asking for the skill
//          "stand" is asking for Stand. A skill starts from the measured angles with the PID state
//          cleared; its first keyframe's wait counts from the next cycle.
//   Walk: the walk engine (walk_controller.hpp) toward the command, from the stand or the walk's own
//         standstill at once. A Stand while walking stops the walk (the slowing steps, then the walk's
//         standstill, which is the stand from then on: the release's STAND is the walk's posture); a
//         Skill while walking stops it too and starts after motion.walk_cooldown_s at the standstill (the
//         release's 0.5 s); a fall always wins at once (the get-up), and so does a Skill marked urgent
//         (a goalie's dive).
//   Kick: Jouandeau & Hugel's parametrised kick (param_kick/param_kick.hpp) with the leg `request.kick`
//         names ("right" or "left"), its numbers the agent Parameters' "param_kick.*" (so a candidate's
//         param_overlay reaches it). It starts when a Skill would (at once from the stand; a walk stops
//         first, as for a skill) and plays to its end (2.04 s) whatever is asked and even when the robot
//         falls (the paper does not care about a fall after the strike); busy meanwhile; no odometry. The
//         backward swing and the sweeps run the joint controller at param_kick.swing.gain_scale with the
//         trajectory's rate fed forward (param_kick.swing.feed_forward). An unknown kick name is an
//         std::invalid_argument naming the known ones.
//   head: scanning (amplitude and period from "motion.head_scan.*" parameters) or held angles, unless
//         the playing skill sets head targets itself.
// Joint targets then go through the JointController (PID, joint_control.hpp).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/core/module.hpp"
#include "agent/core/parameters.hpp"
#include "agent/motion/joint_control.hpp"
#include "agent/motion/joint_request.hpp"
#include "agent/motion/motion_request.hpp"
#include "agent/motion/param_kick/param_kick.hpp"
#include "agent/motion/skill.hpp"
#include "agent/motion/skill_player.hpp"
#include "agent/motion/walk_controller.hpp"
#include "agent/world/representations.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

class MotionManager {
 public:
  static constexpr std::string_view kName = "MotionManager";
  using Requires = agent::Requires<MotionRequest, BodyState, GameInfo>;
  using Provides = agent::Provides<JointRequest, Odometry>;

  // `model` and `skills` must outlive the manager. Throws SkillError when `skills` has no "stand" and
  // ParameterError for a missing or non-positive motion.head_scan parameter.
  MotionManager(const robot::RobotModel& model, const Parameters& params, const SkillLibrary& skills,
                walk::WalkSets walk_sets);
  void update(const MotionRequest& request, const BodyState& body, const GameInfo& game);

  const JointRequest& joints() const { return request_; }
  const std::vector<double>& velocities() const { return velocities_; }  // rad/s, model order
  const Odometry& odometry() const { return odometry_; }
  // The skill being played ("" when none), and whether it is still running.
  std::string_view playing() const;
  bool busy() const { return !player_.is_ready() || kicking_; }
  // The parametrised kick: playing now, and its plan (the last one started; nullptr before any).
  bool kicking() const { return kicking_; }
  const ParamKick* kick() const { return kick_ ? &*kick_ : nullptr; }
  double kick_time() const { return kick_time_; }  // s since the kick started
  // This cycle's state for the behaviour's next decision.
  MotionStatus status() const;
  // Walking: stepping or in the walk's standstill before the stand takes over.
  bool walking() const { return walking_; }
  const WalkController& walk() const { return walker_; }

 private:
  void start(std::string_view name, const std::vector<double>& angles);
  void head(const MotionRequest& request, double dt);
  void start_kick(const MotionRequest& request, double dt);
  void play_kick(double dt);
  // The walk's turn: true when it produced this cycle's targets (walking, or stopping before the stand).
  bool update_walk(const MotionRequest& request, const BodyState& body, double dt);

  const robot::RobotModel& model_;
  const SkillLibrary& skills_;
  JointController controller_;
  SkillPlayer player_;
  WalkController walker_;
  bool walking_ = false;
  double standstill_time_ = 0.0;  // s the stopping walk has stood still
  double walk_cooldown_ = 0.0;    // s
  JointRequest request_;
  std::vector<double> angles_;  // this cycle's joint angles, model order
  std::vector<double> velocities_;
  Odometry odometry_;
  std::string playing_;
  ParamKickParams kick_params_;
  std::optional<ParamKick> kick_;
  bool kicking_ = false;
  double kick_time_ = 0.0;  // s
  std::size_t kick_cycle_ = 0;
  bool standing_ = false;              // playing or holding the stand skill
  bool skill_sets_head_ = false;       // the current skill has head targets of its own
  std::size_t head_yaw_, head_pitch_;  // he1, he2 (npos when the model has none)
  double scan_amplitude_ = 0.0, scan_period_ = 1.0, head_time_ = 0.0;  // rad, s, s
};

}  // namespace kicklab::agent
