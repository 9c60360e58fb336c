// The basic player's decisions (agent/behavior/basic_player.hpp) from given world-model states: when it
// beams, which get-up it asks for, that a get-up is played to its end. Its effect on a simulated robot is
// tested in agent_field_test.cpp (beam, stand) and by the get-up trials (src/tasks/getup_trials.hpp).
#include "agent/behavior/basic_player.hpp"

#include <gtest/gtest.h>

#include "agent/motion/skill.hpp"
#include "robot/model.hpp"

using namespace kicklab;
using namespace kicklab::agent;

namespace {

constexpr const char* kSideGetup = R"(
STARTSKILL getup_side
STARTSTATE
  settar lae1 -90 end
  wait 0.5 end
ENDSTATE
ENDSKILL
)";

struct Fixture {
  explicit Fixture(bool side_getup, int unum = 4)
      : model(robot::load_nao(0)), params(load_agent_parameters(0)), skills(model, params) {
    if (side_getup) skills.load_text(kSideGetup, "side.skl");
    player = std::make_unique<BasicPlayer>(load_default_kickoff_formation(), params, skills, unum);
    game.play_mode = "BeforeKickOff";
    game.side = protocol::Side::Left;
    game.unum = unum;
  }
  BehaviorOutput step(bool busy = false) {
    BehaviorOutput out;
    const MotionStatus motion{busy, false, !busy, "initial", 0.34};
    player->execute(BehaviorInput{game, body, self, ball, players, motion}, out);
    return out;
  }
  robot::RobotModel model;
  Parameters params;
  SkillLibrary skills;
  std::unique_ptr<BasicPlayer> player;
  GameInfo game;
  BodyState body;
  SelfPose self;
  BallEstimate ball;
  Players players;
};

}  // namespace

TEST(BasicPlayer, GetupSkillForEveryFallState) {
  EXPECT_EQ(getup_skill_for(FallState::Upright, true), "");
  EXPECT_EQ(getup_skill_for(FallState::Front, false), "getup_front");
  EXPECT_EQ(getup_skill_for(FallState::Back, false), "getup_back");
  EXPECT_EQ(getup_skill_for(FallState::Left, false), "getup_back");
  EXPECT_EQ(getup_skill_for(FallState::Right, false), "getup_back");
  EXPECT_EQ(getup_skill_for(FallState::Left, true), "getup_side");
  EXPECT_EQ(getup_skill_for(FallState::Right, true), "getup_side");
}

TEST(BasicPlayer, BeamsOncePerBeamableStretchOnceTheServerConfirmedItsSide) {
  EXPECT_TRUE(beam_allowed("BeforeKickOff"));
  EXPECT_TRUE(beam_allowed("Goal_Left"));
  EXPECT_TRUE(beam_allowed("Goal_Right"));
  EXPECT_FALSE(beam_allowed("PlayOn"));
  EXPECT_FALSE(beam_allowed("KickOff_Left"));

  Fixture f(false, 4);
  f.game.side = protocol::Side::None;  // init not confirmed yet
  EXPECT_FALSE(f.step().beam);
  f.game.side = protocol::Side::Left;
  const auto first = f.step();
  ASSERT_TRUE(first.beam);
  const auto spot = load_default_kickoff_formation().spot(4);
  EXPECT_DOUBLE_EQ(first.beam->x, spot.x);
  EXPECT_DOUBLE_EQ(first.beam->y, spot.y);
  EXPECT_DOUBLE_EQ(first.beam->rot_deg, spot.rot_deg);
  EXPECT_FALSE(f.step().beam);  // once per stretch
  f.game.play_mode = "KickOff_Left";
  EXPECT_FALSE(f.step().beam);
  f.game.play_mode = "PlayOn";
  EXPECT_FALSE(f.step().beam);
  f.game.play_mode = "Goal_Right";
  EXPECT_TRUE(f.step().beam);
  EXPECT_FALSE(f.step().beam);
  f.game.play_mode = "BeforeKickOff";  // the second half
  EXPECT_TRUE(f.step().beam);
  EXPECT_EQ(f.player->beams(), 3);
}

TEST(BasicPlayer, TheServersNumberWinsOverTheConfiguredOne) {
  Fixture f(false, 0);  // init asked the server to pick
  f.game.unum = 0;
  EXPECT_FALSE(f.step().beam);  // no number yet: nowhere to beam
  f.game.unum = 9;
  const auto out = f.step();
  ASSERT_TRUE(out.beam);
  EXPECT_DOUBLE_EQ(out.beam->y, load_default_kickoff_formation().spot(9).y);
}

TEST(BasicPlayer, StandsAndScansWhenUpright) {
  Fixture f(false);
  const auto out = f.step();
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Stand);
  EXPECT_TRUE(out.motion.head_scan);
  EXPECT_FALSE(out.say);
}

TEST(BasicPlayer, GetsUpOnceTheFallHasSettledAndPlaysTheGetupToItsEnd) {
  Fixture f(false);
  const double delay = f.params.get("behavior.getup_delay_s");
  f.body.fall = FallState::Front;
  f.body.fallen_for = 0.5 * delay;
  EXPECT_EQ(f.step().motion.kind, MotionRequest::Kind::Stand);  // still falling
  f.body.fallen_for = delay;
  auto out = f.step();
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Skill);
  EXPECT_EQ(out.motion.skill, "getup_front");
  EXPECT_EQ(f.player->getting_up(), "getup_front");
  // Mid get-up the robot rolls over and looks upright or on its back: the get-up goes on while it plays.
  f.body.fall = FallState::Back;
  out = f.step(true);
  EXPECT_EQ(out.motion.skill, "getup_front");
  f.body.fall = FallState::Upright;
  f.body.fallen_for = 0.0;
  out = f.step(true);
  EXPECT_EQ(out.motion.skill, "getup_front");
  // Done and upright: stand.
  out = f.step(false);
  EXPECT_EQ(out.motion.kind, MotionRequest::Kind::Stand);
  EXPECT_EQ(f.player->getting_up(), "");
  // Done but still lying: again.
  f.body.fall = FallState::Back;
  f.body.fallen_for = 2.0;
  EXPECT_EQ(f.step(false).motion.skill, "getup_back");
}

TEST(BasicPlayer, FromTheSideItUsesTheSideGetupWhenTheLibraryHasOne) {
  Fixture without(false);
  without.body.fall = FallState::Left;
  without.body.fallen_for = 1.0;
  EXPECT_EQ(without.step().motion.skill, "getup_back");
  Fixture with(true);
  with.body.fall = FallState::Right;
  with.body.fallen_for = 1.0;
  EXPECT_EQ(with.step().motion.skill, "getup_side");
}
