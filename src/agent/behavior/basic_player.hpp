#pragma once
// The basic player: what every kicklab player does before there is team play.
//   - beams to its kick-off spot (formation.hpp) once each time the play mode becomes one where beaming is
//     allowed (BeforeKickOff, Goal_Left, Goal_Right), as soon as the server has confirmed its number;
//   - stands (the crouched posture of the "stand" skill) and scans with its head for localization;
//   - gets up when it has been lying for behavior.getup_delay_s: "getup_front" / "getup_back", and from
//     the side "getup_side" when the skill library has it, else "getup_back" (the back get-up starts with
//     rolling onto the back). A get-up is played to its end before anything else is asked, then the robot
//     stands for behavior.getup_settle_s before its task walks again;
//   - otherwise runs its task, a behaviour given by the runtime (a walk course, goToTarget, team play
//     later), when there is one and it is ready; else it stands.
#include <memory>
#include <string>
#include <string_view>

#include "agent/behavior/behavior.hpp"
#include "agent/behavior/formation.hpp"
#include "agent/core/module.hpp"
#include "agent/core/parameters.hpp"

namespace kicklab::agent {

class SkillLibrary;

// The get-up skill for a fall state ("" when upright), given whether the library has a side get-up.
std::string_view getup_skill_for(FallState fall, bool has_side_getup);

// Whether the server honours a beam in this play mode (rcssserver3d.md 2.5: before a kick-off, after a goal).
bool beam_allowed(std::string_view play_mode);

class BasicPlayer : public Behavior {
 public:
  static constexpr std::string_view kName = "BasicPlayer";
  using Requires = agent::Requires<GameInfo, BodyState, SelfPose>;
  using Provides = agent::Provides<MotionRequest>;

  // `configured_unum`: the number asked for in init (0: the server picks; the GS then tells it).
  BasicPlayer(KickoffFormation formation, const Parameters& params, const SkillLibrary& skills,
              int configured_unum);

  std::string_view name() const override { return kName; }
  bool is_ready(const BehaviorInput&) const override { return true; }
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override;  // never finishes: false

  // The get-up being played ("" when none): for reports and tests.
  std::string_view getting_up() const { return getting_up_; }
  int beams() const { return beams_; }
  // The behaviour run while upright (nullptr: stand and scan).
  void set_task(std::unique_ptr<Behavior> task) { task_ = std::move(task); }
  Behavior* task() const { return task_.get(); }

 private:
  KickoffFormation formation_;
  bool has_side_getup_ = false;
  int configured_unum_ = 0;
  double getup_delay_ = 0.0;
  double getup_settle_ = 0.0;
  double settle_until_ = -1.0;  // server time: standing after a get-up until then
  std::string last_mode_;
  bool beamed_in_mode_ = false;
  std::string getting_up_;
  int beams_ = 0;
  std::unique_ptr<Behavior> task_;
};

}  // namespace kicklab::agent
