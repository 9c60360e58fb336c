#pragma once
// Who takes which role (issue 10; paper 001 section 6): the pure part of team play, computed by every
// player from its own view of the team, so that it can be checked without a simulator.
//
//   1. The roles' positions for the ball (ball_formation.hpp).
//   2. The goalie (uniform number 1) plays the ball when the ball is in the own penalty area and the goalie
//      is nearer to it than every field player; then the onBall role is replaced by the cover role (a field
//      player in front of the goal's centre: the paper's "goalie" role). Otherwise it keeps its own spot.
//   3. The field player nearest the ball takes onBall (the paper: "assigned to the player closest to the
//      ball"), except a set play's taker while it must not touch the ball again (`taker`: the referee's
//      double-touch rule), and the other field players are mapped to the other roles: f_v
//      (role_assignment.hpp) for a dynamic strategy; for a static one role i goes to field player i
//      (uniform number i + 2), the nearest player swapping roles with the one whose role is onBall. With
//      the goalie on the ball, f_v maps all ten field players to the ten roles (cover included).
//   4. all_ball: every field player plays the ball.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>
#include <string_view>

#include "agent/behavior/ball_formation.hpp"
#include "agent/world/team_message.hpp"

namespace kicklab::agent {

inline constexpr int kTeamSize = 11;

// What a player knows of its team this cycle: the ball and every player's position (index unum - 1), team
// frame (its own estimate for itself, the last heard or seen for the others, their kick-off spot before).
struct TeamView {
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, kTeamSize> players{};
};

// A player's part: a role of the strategy (index into Strategy::roles) or the goalie's own spot or cover.
struct TeamRole {
  static constexpr int kGoalie = -1;  // the goalie at its spot (goalie_position)
  static constexpr int kCover = -2;   // the field player covering the goal while the goalie plays the ball
  int role = kGoalie;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  bool on_ball = false;  // plays the ball (onBall, the goalie clearing it, or every field player in all_ball)
};

struct TeamRoles {
  std::array<TeamRole, kTeamSize> of_unum{};  // index unum - 1
  bool goalie_on_ball = false;
  // The unum playing onBall (the goalie or a field player; 0 for all_ball).
  int on_ball_unum = 0;
};

// `taker`: the unum (2..11) that must leave the ball to another for now, 0 for none.
TeamRoles decide_team_roles(const Strategy& strategy, const FormationField& field, const TeamView& view, int taker = 0);

// The vote (paper 001 section 6: players "choose among the suggestions"): each player says its assignment
// (RoleSuggestion, over say); the assignment the most players suggest now (their last suggestion within
// max_age s, our own included) is the one played, a tie going to the lowest uniform number's, so players that
// heard the same messages play one assignment even where their views of the team differ a little.
struct HeardSuggestion {
  int unum = 0;
  RoleSuggestion roles;
};
// The roles as a suggestion (nullopt for all_ball: there is nothing to agree on).
std::optional<RoleSuggestion> suggestion_of(const Strategy& strategy, const TeamRoles& roles);
// The roles a suggestion gives, with the targets of this player's view.
TeamRoles roles_of(const Strategy& strategy, const FormationField& field, const TeamView& view,
                   const RoleSuggestion& suggestion);
// The winning suggestion among `suggestions` (our own among them); nullopt when empty.
std::optional<RoleSuggestion> vote(const std::vector<HeardSuggestion>& suggestions);

// The role's name for reports: the strategy's name for it, "goalie" or "cover".
std::string_view team_role_name(const Strategy& strategy, const TeamRole& role);

}  // namespace kicklab::agent
