#include "agent/behavior/team_roles.hpp"

#include <limits>
#include <vector>

#include "agent/behavior/role_assignment.hpp"

namespace kicklab::agent {

namespace {

constexpr int kFirstFieldUnum = 2;

}  // namespace

TeamRoles decide_team_roles(const Strategy& s, const FormationField& field, const TeamView& view, int taker) {
  TeamRoles out;
  std::vector<Eigen::Vector2d> targets = role_positions(s, view.ball, field);
  const std::size_t on_ball = s.on_ball_role();
  const std::size_t n = targets.size();

  // The goalie plays the ball only in its own penalty area, and only when it is the nearest.
  double nearest_field = std::numeric_limits<double>::infinity();
  for (int u = kFirstFieldUnum; u <= kTeamSize; ++u) {
    nearest_field = std::min(nearest_field, (view.players[u - 1] - view.ball).norm());
  }
  out.goalie_on_ball =
      in_own_penalty_area(view.ball, field) && (view.players[0] - view.ball).norm() < nearest_field;
  TeamRole& goalie = out.of_unum[0];
  if (out.goalie_on_ball) {
    goalie = {static_cast<int>(on_ball), view.ball, true};
    out.on_ball_unum = 1;
  } else {
    goalie = {TeamRole::kGoalie, goalie_position(s.goalie, view.ball, field), false};
  }
  if (out.goalie_on_ball && on_ball < n) targets[on_ball] = cover_position(s.goalie, field);  // the cover role

  if (s.all_ball) {
    for (int u = kFirstFieldUnum; u <= kTeamSize; ++u) {
      out.of_unum[u - 1] = {static_cast<int>(on_ball), view.ball, true};
    }
    out.on_ball_unum = out.goalie_on_ball ? 1 : 0;
    return out;
  }

  std::vector<Eigen::Vector2d> players;
  for (int u = kFirstFieldUnum; u <= kTeamSize; ++u) players.push_back(view.players[u - 1]);
  std::vector<int> role_of_player(players.size());
  // The player nearest the ball (but a barred taker) plays it, unless the goalie does (then the onBall
  // target is the cover role's, mapped like any other).
  const bool field_on_ball = !out.goalie_on_ball && on_ball < n;
  std::size_t nearest = players.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < players.size() && field_on_ball; ++i) {
    if (static_cast<int>(i) + kFirstFieldUnum == taker) continue;
    const double d = (players[i] - view.ball).norm();
    if (d < best) best = d, nearest = i;
  }
  if (s.assignment == Strategy::Assignment::Static) {
    // Role i to field player i; the nearest player swaps roles with the one whose role is onBall.
    for (std::size_t i = 0; i < role_of_player.size(); ++i) role_of_player[i] = static_cast<int>(i);
    if (nearest < players.size()) std::swap(role_of_player[nearest], role_of_player[on_ball]);
  } else if (nearest < players.size()) {
    // f_v for the others over the other roles.
    std::vector<Eigen::Vector2d> rest_players, rest_roles;
    std::vector<std::size_t> player_index, role_index;
    for (std::size_t i = 0; i < players.size(); ++i) {
      if (i == nearest) continue;
      rest_players.push_back(players[i]);
      player_index.push_back(i);
    }
    for (std::size_t r = 0; r < n; ++r) {
      if (r == on_ball) continue;
      rest_roles.push_back(targets[r]);
      role_index.push_back(r);
    }
    const std::vector<int> rest = role_assignment(rest_players, rest_roles);
    role_of_player[nearest] = static_cast<int>(on_ball);
    for (std::size_t i = 0; i < rest.size(); ++i) {
      role_of_player[player_index[i]] = static_cast<int>(role_index[static_cast<std::size_t>(rest[i])]);
    }
  } else {
    role_of_player = role_assignment(players, targets);
  }
  for (std::size_t i = 0; i < players.size(); ++i) {
    const std::size_t r = static_cast<std::size_t>(role_of_player[i]);
    const int unum = static_cast<int>(i) + kFirstFieldUnum;
    const bool plays = r == on_ball && !out.goalie_on_ball;
    const int role = r == on_ball && out.goalie_on_ball ? TeamRole::kCover : static_cast<int>(r);
    out.of_unum[unum - 1] = {role, targets[r], plays};
    if (plays) out.on_ball_unum = unum;
  }
  return out;
}

std::optional<RoleSuggestion> suggestion_of(const Strategy& s, const TeamRoles& roles) {
  if (s.all_ball || s.roles.size() != kFieldPlayers) return std::nullopt;
  RoleSuggestion out;
  out.goalie_on_ball = roles.goalie_on_ball;
  const int on_ball = static_cast<int>(s.on_ball_role());
  for (int u = kFirstFieldUnum; u <= kTeamSize; ++u) {
    const int role = roles.of_unum[u - 1].role;
    out.slot_of_field_player[u - kFirstFieldUnum] = static_cast<std::uint8_t>(role == TeamRole::kCover ? on_ball : role);
  }
  return out;
}

TeamRoles roles_of(const Strategy& s, const FormationField& field, const TeamView& view, const RoleSuggestion& sug) {
  TeamRoles out;
  std::vector<Eigen::Vector2d> targets = role_positions(s, view.ball, field);
  const std::size_t on_ball = s.on_ball_role();
  out.goalie_on_ball = sug.goalie_on_ball;
  if (sug.goalie_on_ball) {
    out.of_unum[0] = {static_cast<int>(on_ball), view.ball, true};
    out.on_ball_unum = 1;
  } else {
    out.of_unum[0] = {TeamRole::kGoalie, goalie_position(s.goalie, view.ball, field), false};
  }
  for (int u = kFirstFieldUnum; u <= kTeamSize; ++u) {
    const std::size_t slot = sug.slot_of_field_player[u - kFirstFieldUnum];
    if (slot >= targets.size()) continue;  // a suggestion for another strategy: no role
    TeamRole& r = out.of_unum[u - 1];
    if (slot == on_ball && sug.goalie_on_ball) {
      r = {TeamRole::kCover, cover_position(s.goalie, field), false};
    } else {
      r = {static_cast<int>(slot), targets[slot], slot == on_ball};
      if (slot == on_ball) out.on_ball_unum = u;
    }
  }
  return out;
}

std::optional<RoleSuggestion> vote(const std::vector<HeardSuggestion>& suggestions) {
  std::optional<RoleSuggestion> best;
  int best_votes = 0, best_unum = kTeamSize + 1;
  for (const HeardSuggestion& a : suggestions) {
    int votes = 0, lowest = a.unum;
    for (const HeardSuggestion& b : suggestions) {
      if (b.roles == a.roles) {
        ++votes;
        lowest = std::min(lowest, b.unum);
      }
    }
    if (votes > best_votes || (votes == best_votes && lowest < best_unum)) {
      best = a.roles;
      best_votes = votes;
      best_unum = lowest;
    }
  }
  return best;
}

std::string_view team_role_name(const Strategy& s, const TeamRole& role) {
  if (role.role == TeamRole::kGoalie) return "goalie";
  if (role.role == TeamRole::kCover) return "cover";
  if (role.role >= 0 && static_cast<std::size_t>(role.role) < s.roles.size()) {
    return s.roles[static_cast<std::size_t>(role.role)].name;
  }
  return "?";
}

}  // namespace kicklab::agent
