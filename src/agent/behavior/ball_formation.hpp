#pragma once
// The ball-relative formation of UT Austin Villa 2011 (paper 001 section 6.1) as data: a strategy file of
// data/formations/ names the field players' roles and how each role's position follows the ball, the
// goalie's place, and how roles are handed out. Pure functions of team-frame positions (own goal at
// x = -half_length, +x toward the opponent goal, +y left), checked without a simulator.
//
// Role kinds ([[role]] in the file; positions in metres, team frame):
//   ball       the ball itself (onBall: never an offset);
//   offset     anchor + offset (the offensive group: forwardLeft/Right beside the ball, stopper and
//              wingLeft/Right behind it). The anchor is the ball, slid just enough that every offset role
//              stays field_margin inside the field (formation_anchor): near a touchline the whole group
//              moves inward together, so the roles keep their shape and never land on one another, the
//              paper's "we adjust some of the roles' offsets ... to prevent them from moving outside".
//              With the ball within about 2 m of the own goal line the roles behind it have no room: the
//              group slides in front of the ball and its deepest roles meet the backs;
//   goal_line  on the line from the own goal's centre to the ball, `distance` in front of the own goal line
//              (the defensive group: backLeft/Right), shifted `side` metres perpendicular to that line (+:
//              to the left looking at the ball); a ball nearer the goal line than `distance` brings the
//              role to half the ball's distance from it;
//   box        the point of a fixed box [x_min, x_max, y_min, y_max] nearest the ball (the paper's Boxes
//              opponent: home positions in fixed boxes).
// The goalie ([goalie]) stands on the line from its goal's centre to the ball, `distance` in front of the
// goal line, |y| at most max_y; when it plays the ball (it is the player nearest to it and the ball is in
// its penalty area) the onBall role is dropped from the field players' roles and the `cover` role (a field
// player in front of the goal's centre, paper: "the goalie role") takes its place.
//
// Then any two roles nearer than min_spacing are pushed apart along the line between them (the onBall role
// does not move; a box role may hold the ball), a few rounds, each kept in the field.
//
// Strategy keys: assignment = "dynamic" (f_v over the roles, role_assignment.hpp) | "static" (role i to the
// i-th field player by uniform number: the paper's Static); all_ball (every field player plays the ball:
// AllBall); kick (the onBall player may kick; false: nokick). `base = "final"` starts from another strategy
// of the same folder and overrides what the file gives (its [[role]] list, when given, replaces the base's).
// Unknown keys, a missing key without a base, roles not 10 (a team's field players), a bad kind: an error
// naming the file and the key.
#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "agent/world/field_model.hpp"

namespace kicklab::agent {

struct FormationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The field in the team frame as the formation needs it (FieldModel's numbers, halved where it helps;
// the defaults are rcssserver3d's, what formation_field gives for data/agent/field.toml).
struct FormationField {
  double half_length = 15.0;
  double half_width = 10.0;
  double goal_half_width = 1.05;
  double penalty_length = 1.8;
  double penalty_half_width = 3.0;
};

struct FormationRole {
  enum class Kind { Ball, Offset, GoalLine, Box };
  std::string name;
  Kind kind = Kind::Ball;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // Offset
  double distance = 0.0, side = 0.0;                 // GoalLine
  Eigen::Vector4d box = Eigen::Vector4d::Zero();     // Box: x_min, x_max, y_min, y_max
};

struct GoalieSpot {
  double distance = 0.5;        // m in front of the goal line
  double max_y = 0.9;           // m
  double cover_distance = 1.0;  // m: the cover role, in front of the goal's centre
};

struct Strategy {
  enum class Assignment { Dynamic, Static };
  std::string name;
  Assignment assignment = Assignment::Dynamic;
  bool all_ball = false;
  bool kick = true;
  double field_margin = 0.5;  // m: roles stay this far inside the touch and goal lines
  double min_spacing = 1.0;   // m: roles nearer each other are pushed apart (the onBall role stays)
  GoalieSpot goalie;
  std::vector<FormationRole> roles;  // the field players' roles; "onBall" (kind ball) among them
  // Index of the onBall role (the first role of kind ball); roles.size() when there is none.
  std::size_t on_ball_role() const;
};

inline constexpr std::size_t kFieldPlayers = 10;

// The named strategies kicklab ships (data/formations/<name>.toml).
inline constexpr std::string_view kStrategyNames[] = {"final", "allball", "static", "defense", "boxes", "nokick"};

FormationField formation_field(const FieldModel& field);

Strategy load_strategy(const std::filesystem::path& file);
// data/formations/<name>.toml of the data folder (default: KICKLAB_DATA_DIR).
Strategy load_named_strategy(std::string_view name, const std::filesystem::path& data_dir = {});
std::filesystem::path formations_dir(const std::filesystem::path& data_dir = {});

// The offensive group's anchor: the ball clamped so that anchor + offset is field_margin inside the field
// for every offset role (a group wider than the field is centred).
Eigen::Vector2d formation_anchor(const Strategy& s, const Eigen::Vector2d& ball, const FormationField& field);
// Where one role stands for the ball at `ball` (offset roles: around `anchor`).
Eigen::Vector2d role_position(const FormationRole& role, const Eigen::Vector2d& ball, const Eigen::Vector2d& anchor,
                              const FormationField& field, double margin);
// Every role's position, in the strategy's order.
std::vector<Eigen::Vector2d> role_positions(const Strategy& s, const Eigen::Vector2d& ball,
                                            const FormationField& field);
// The goalie's spot for the ball at `ball`.
Eigen::Vector2d goalie_position(const GoalieSpot& g, const Eigen::Vector2d& ball, const FormationField& field);
// The cover role's spot (a field player in front of the goal while the goalie plays the ball).
Eigen::Vector2d cover_position(const GoalieSpot& g, const FormationField& field);
// Whether the ball is in the own penalty area.
bool in_own_penalty_area(const Eigen::Vector2d& ball, const FormationField& field);

}  // namespace kicklab::agent
