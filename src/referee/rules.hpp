#pragma once
// The values of rcssserver3d's soccer rules (naosoccersim.rb, rcssserver3d.md 6), as data: the defaults here
// are rcssserver3d 0.7.3's; data/referee/rcssserver3d.toml writes every one out and load_referee_rules()
// reads a file that overrides any of them (an unknown key is an error naming file and key).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace kicklab::referee {

struct RefereeRules {
  // --- clock and restarts (6.2, 6.4, 6.5)
  double half_time = 300.0;          // RuleHalfTime
  bool single_half = false;          // SingleHalfTime
  double goal_pause = 3.0;           // RuleGoalPauseTime: Goal_X -> KickOff of the conceding team
  double kick_in_pause = 1.0;        // RuleKickInPauseTime: a set piece ignores the ball this long
  double touch_grace = 0.03;         // a touch must come later than mode start + pause + this to give PlayOn
  double drop_ball_time = 15.0;      // RuleDropBallTime: no touch this long in a kick-off / set piece
  double goal_kick_dist = 1.0;       // GoalKickDist: goal kick spot at |x| = length/2 - this
  double out_margin = 0.001;         // the ball is out when its centre is past line + radius + this
  double agent_radius = 0.4;         // AgentRadius: a player's bounding circle for the moves below
  double free_kick_distance = 2.0;   // FreeKickDistance: opponents cleared from this radius of the ball
  double free_kick_move_dist = 2.5;  // FreeKickMoveDist: how far they are moved towards their own side
  double kick_repel_dist = 0.5;      // players of the kicking team within this of the ball pushed out once
  double kick_off_clear_x = 2.5;     // ClearPlayersBeforeKickOff: players put at x = -+ this
  double centre_circle_radius = 2.0;
  double drop_ball_clear_radius = 2.0;  // drop ball: players within this of the ball ...
  double drop_ball_move_dist = 2.5;     // ... are moved this far back
  int max_safe_reposition_attempts = 100;  // MaxNumSafeRepositionAttempts
  bool start_any_field_position = false;   // StartAnyFieldPosition

  // --- pass mode (6.7)
  double pass_mode_duration = 4.0;         // PassModeDuration
  double pass_mode_min_opp_ball_dist = 1.0;  // PassModeMinOppBallDist
  double pass_mode_max_ball_dist = 0.5;    // PassModeMaxBallDist: the passer must be this close to the ball
  double pass_mode_max_ball_speed = 0.05;  // PassModeMaxBallSpeed: and the ball (nearly) still
  double pass_mode_score_wait = 10.0;      // PassModeScoreWaitTime
  double pass_mode_retry_wait = 3.0;       // PassModeRetryWaitTime

  // --- fouls (6.7)
  double not_standing_height = 0.25;  // torso centre z below this: not standing
  double on_ground_height = 0.15;     // torso centre z below this: on the ground
  double stand_reset_time = 0.5;      // standing this long resets the not-standing counter
  double not_standing_max_time = 30.0;        // NotStandingMaxTime
  double ground_max_time = 15.0;              // GroundMaxTime
  double goalie_not_standing_max_time = 60.0;  // GoalieNotStandingMaxTime
  double goalie_ground_max_time = 30.0;       // GoalieGroundMaxTime
  double foul_hold_time = 0.5;                // FoulHoldTime: a penalised robot is held lifted this long
  // Crowding (FT_Crowding): while an opponent is within min_opp_distance of the ball, a team's second and
  // third closest players must keep min_2pl_distance / min_3pl_distance from it. All 0 in rcssserver3d 0.7.3
  // ("Turning off crowding for 2017"), i.e. off; the 2010-2016 values were 0.8 / 0.4 / 1.0.
  double min_opp_distance = 0.0;  // MinOppDistance
  double min_2pl_distance = 0.0;  // Min2PlDistance
  double min_3pl_distance = 0.0;  // Min3PlDistance
  int max_players_inside_own_area = 3;        // MaxPlayersInsideOwnArea
  bool illegal_defence_beam_penalty = false;  // IllegalDefenseBeamPenalty
  int max_touch_group_size = 2;               // MaxTouchGroupSize
  double touch_push_dist = 0.4;               // a touching-foul player is pushed this far from the group
  bool touching_foul_beam_penalty = false;    // TouchingFoulBeamPenalty
  bool use_charging = true;                   // UseCharging
  double charging_min_speed = 0.4;            // ChargingMinSpeed, m/s
  double charging_min_collision_speed = 0.2;  // ChargingMinCollisionSpeed, m/s
  double charging_collision_min_time = 0.2;   // ChargingCollisionMinTime, s
  double charging_immunity_time = 1.0;        // ChargingImmunityTime: no charging within this of a ball touch
  double charging_max_ball_rules_dist = 1.0;  // ChargingMaxBallRulesDist
  double charging_min_ball_speed_angle_deg = 30.0;  // MinBallSpeedAngle
  double charging_min_delta_dist = 0.05;            // MinDeltaDist
  double charging_min_delta_ang_deg = 15.0;         // MinDeltaAng
  double charging_min_coll_ball_dist = 0.1;         // ChargingMinCollBallDist
  int charging_velocity_cycles = 3;                 // velocities averaged over this many cycles
  double charging_moved_exempt_time = 1.0;  // no charging within this of a referee move (hard-coded 1 s)
  double fallen_side_margin = 0.1;  // fallen counters run only while |y| < width/2 + this (hard-coded)
  // Self-collision (FT_SelfCollision; referee/self_collision.hpp): two box colliders of one robot collide
  // when they overlap by at least the tolerance along every separating axis; the joints the boxes list are
  // then held at 0 rad/s for the frozen time and cannot be frozen again for the thaw time after that.
  bool foul_on_self_collisions = true;           // FoulOnSelfCollisions
  double self_collision_tolerance = 0.04;        // SelfCollisionsTolerance, m
  double self_collision_joint_frozen_time = 1.0;  // SelfCollisionJointFrozenTime, s
  double self_collision_joint_thaw_time = 2.0;    // SelfCollisionJointThawTime, s

  // --- team composition (3.4, 2.5)
  int max_robot_type_count = 7;     // MaxRobotTypeCount
  int min_robot_types_count = 3;    // MinRobotTypesCount
  int max_sum_two_robot_types = 9;  // MaxSumTwoRobotTypes
  int players_per_team = 11;
};

class RulesError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a rules file over `base` (keys absent from the file keep base's values). Throws RulesError naming
// the file, the line and the key on an unknown key, a wrong type or a value out of its domain.
RefereeRules load_referee_rules(const std::filesystem::path& file, const RefereeRules& base = {});
// data/referee/rcssserver3d.toml in the source tree.
std::filesystem::path default_rules_file();
// Every (section, key) the loader knows, for the test that checks the data file names them all.
std::vector<std::pair<std::string, std::string>> referee_rule_keys();

}  // namespace kicklab::referee
