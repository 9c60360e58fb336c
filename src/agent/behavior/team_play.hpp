#pragma once
// Team play (issue 10; paper 001 section 6): one player's part in a strategy of data/formations/. Every
// cycle the player builds its view of the team (team_view: the team ball and every teammate's position,
// heard over say or seen), decides the roles with decide_team_roles (team_roles.hpp) and plays its own:
//   onBall   dribbles toward the opponent goal (dribble.hpp), or, when the strategy kicks, kicks at the goal
//            (kick_ball.hpp) when an opponent is within kick_opponent_distance_m of the ball, the ball is
//            within shot_distance_m of the goal, or a set play of ours is to be taken (a dribble touches
//            the ball twice, which the referee punishes). In the opponents' set plays it waits
//            set_play_distance_m from the ball on the own goal's side;
//   goalie   stands at its spot on the goal -> ball line facing the ball, and dives (dive_left/right) when
//            the ball will cross its line within reach (dive_for);
//   others   walk to their role's position (goToTarget) and face the ball.
// After a set play of ours the player that took it is barred from onBall (the referee's double-touch rule)
// for taker_wait_s, or until a teammate is within taker_release_m of the ball; each player works out who
// took it (its own onBall of the cycle before PlayOn), so all agree as far as their views agree.
// Coordination: the say messages (world model: position, ball) keep the players' views, and so their
// assignments, nearly the same; each player also says its own assignment and plays the one most players
// suggest (team_roles.hpp vote, vote_max_age_s), so a player whose view differs does not take a role
// another holds. The role assignment's dynamic consistency (property 3) keeps assignments from flipping.
// A player whose world model has not been localized for lost_turn_after_s turns in place (lost_turn of the
// full turn) with its head scanning until it is again: the referee puts fallen players off the field facing
// anywhere, and one facing away from the field sees no landmark to find itself by.
// Ready when the play mode lets anyone move (not before a kick-off, after a goal or at the end) and the
// player knows its number and side.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/behavior/ball_formation.hpp"
#include "agent/behavior/behavior.hpp"
#include "agent/behavior/dribble.hpp"
#include "agent/behavior/formation.hpp"
#include "agent/behavior/go_to_target.hpp"
#include "agent/behavior/kick_ball.hpp"
#include "agent/behavior/team_roles.hpp"
#include "agent/core/parameters.hpp"

namespace kicklab::agent {

// [behavior.team] of data/agent/defaults/behavior.toml.
struct TeamPlayParams {
  double ball_memory = 0.0;
  double retarget_distance = 0.0;
  double set_play_distance = 0.0;
  double taker_wait = 0.0;
  double taker_release = 0.0;
  double vote_max_age = 0.0;
  double lost_turn_after = 0.0;
  double lost_turn = 0.0;
  double kick_opponent_distance = 0.0;
  double shot_distance = 0.0;
  double dive_min_speed = 0.0;
  double dive_horizon = 0.0;
  double dive_min_reach = 0.0;
  double dive_reach = 0.0;
  static TeamPlayParams from(const Parameters& params);
};

// The player's view of its team: the team ball (its own estimate when seen within ball_memory, else the
// freshest ball a teammate said it saw within ball_memory; nullopt when neither) and the players'
// positions (its own estimate; a teammate's last heard or seen position; its kick-off spot when never).
std::optional<TeamView> team_view(const BehaviorInput& in, const KickoffFormation& kickoff, double ball_memory);

// The goalie's dive for the ball it sees: "dive_left" / "dive_right" (its own left and right) when the
// ball rolls toward the own goal at dive_min_speed or more and will cross the goalie's line (x of the
// goalie, team frame) within dive_horizon, inside the goal (posts + 0.2 m), between dive_min_reach and
// dive_reach beside the goalie; "" otherwise.
std::string_view dive_for(const BallEstimate& ball, const SelfPose& self, const TeamPlayParams& p,
                          const FormationField& field);

// Whether the play mode is a set play of ours (may_play_ball but not PlayOn).
bool own_set_play(std::string_view play_mode, protocol::Side side);

class TeamPlay : public Behavior {
 public:
  static constexpr std::string_view kName = "TeamPlay";

  // `kicks` and `reach` as for KickBall (empty kicks: never kicks, whatever the strategy says).
  TeamPlay(Strategy strategy, FormationField field, KickoffFormation kickoff, const Parameters& params,
           std::vector<std::string> walk_sets, std::vector<IkKickDefinition> kicks, ReachTest reach);

  std::string_view name() const override { return kName; }
  bool is_ready(const BehaviorInput& in) const override;
  bool execute(const BehaviorInput& in, BehaviorOutput& out) override;  // never finishes: false

  // For reports and tests: this cycle's roles as this player sees them, its own role's name, what it does.
  const TeamRoles& roles() const { return roles_; }
  std::string_view role_name() const;
  enum class Action { None, Position, Dribble, Kick, WaitSetPlay, Dive, Search, Relocalize };
  Action action() const { return action_; }
  int taker() const { return taker_; }
  const Strategy& strategy() const { return strategy_; }
  int kicks_started() const { return kicks_started_; }
  // Cycles the vote replaced this player's own assignment by one its teammates suggested more.
  int overruled() const { return overruled_; }
  int dives() const { return dives_; }

 private:
  void play_ball(const BehaviorInput& in, BehaviorOutput& out, const TeamView& view);
  void go_to(const BehaviorInput& in, BehaviorOutput& out, const Eigen::Vector2d& target, const Eigen::Vector2d& face);
  bool should_kick(const BehaviorInput& in, const TeamView& view) const;
  void track_taker(const BehaviorInput& in, const TeamView& view);

  Strategy strategy_;
  FormationField field_;
  KickoffFormation kickoff_;
  TeamPlayParams params_;
  std::vector<std::string> sets_;
  std::vector<IkKickDefinition> kicks_;
  ReachTest reach_;
  GoToTarget go_;
  Dribble dribble_;
  KickBallParams kick_params_;
  GoToTargetParams go_params_;
  std::unique_ptr<KickBall> kick_;  // while a kick is under way
  std::optional<Eigen::Vector2d> aimed_;
  TeamRoles roles_;
  int unum_ = 0;
  Action action_ = Action::None;
  std::string last_mode_;
  int last_on_ball_ = 0;
  int taker_ = 0;
  double taker_until_ = -1.0;
  std::string diving_;
  int kicks_started_ = 0;
  int dives_ = 0;
  int overruled_ = 0;
  double lost_for_ = 0.0;  // s the world model has not been localized
};

}  // namespace kicklab::agent
