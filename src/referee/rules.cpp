// Loads a referee rules file (data/referee/rcssserver3d.toml) over a base RefereeRules. One table of
// (section, key, field) drives the loader, so a field cannot be forgotten by one side: the data test checks
// that the file names every entry of the table.
#include "referee/rules.hpp"

#include <fmt/format.h>

#include <array>
#include <variant>

#include "robot/toml_reader.hpp"

namespace kicklab::referee {
namespace {

using Field = std::variant<double RefereeRules::*, int RefereeRules::*, bool RefereeRules::*>;

struct Entry {
  const char* section;
  const char* key;
  Field field;
  bool positive;  // must be > 0 (numbers); durations and distances that rcssserver3d divides by or waits on
};

using R = RefereeRules;
constexpr std::array kEntries{
    Entry{"clock", "half_time", &R::half_time, true},
    Entry{"clock", "single_half", &R::single_half, false},
    Entry{"restarts", "goal_pause", &R::goal_pause, false},
    Entry{"restarts", "kick_in_pause", &R::kick_in_pause, false},
    Entry{"restarts", "touch_grace", &R::touch_grace, false},
    Entry{"restarts", "drop_ball_time", &R::drop_ball_time, true},
    Entry{"restarts", "goal_kick_dist", &R::goal_kick_dist, false},
    Entry{"restarts", "out_margin", &R::out_margin, false},
    Entry{"restarts", "agent_radius", &R::agent_radius, true},
    Entry{"restarts", "free_kick_distance", &R::free_kick_distance, false},
    Entry{"restarts", "free_kick_move_dist", &R::free_kick_move_dist, false},
    Entry{"restarts", "kick_repel_dist", &R::kick_repel_dist, false},
    Entry{"restarts", "kick_off_clear_x", &R::kick_off_clear_x, false},
    Entry{"restarts", "centre_circle_radius", &R::centre_circle_radius, true},
    Entry{"restarts", "drop_ball_clear_radius", &R::drop_ball_clear_radius, false},
    Entry{"restarts", "drop_ball_move_dist", &R::drop_ball_move_dist, false},
    Entry{"restarts", "max_safe_reposition_attempts", &R::max_safe_reposition_attempts, true},
    Entry{"restarts", "start_any_field_position", &R::start_any_field_position, false},
    Entry{"pass_mode", "duration", &R::pass_mode_duration, true},
    Entry{"pass_mode", "min_opp_ball_dist", &R::pass_mode_min_opp_ball_dist, false},
    Entry{"pass_mode", "max_ball_dist", &R::pass_mode_max_ball_dist, false},
    Entry{"pass_mode", "max_ball_speed", &R::pass_mode_max_ball_speed, false},
    Entry{"pass_mode", "score_wait", &R::pass_mode_score_wait, false},
    Entry{"pass_mode", "retry_wait", &R::pass_mode_retry_wait, false},
    Entry{"fouls", "not_standing_height", &R::not_standing_height, true},
    Entry{"fouls", "on_ground_height", &R::on_ground_height, true},
    Entry{"fouls", "stand_reset_time", &R::stand_reset_time, false},
    Entry{"fouls", "not_standing_max_time", &R::not_standing_max_time, true},
    Entry{"fouls", "ground_max_time", &R::ground_max_time, true},
    Entry{"fouls", "goalie_not_standing_max_time", &R::goalie_not_standing_max_time, true},
    Entry{"fouls", "goalie_ground_max_time", &R::goalie_ground_max_time, true},
    Entry{"fouls", "foul_hold_time", &R::foul_hold_time, false},
    Entry{"fouls", "min_opp_distance", &R::min_opp_distance, false},
    Entry{"fouls", "min_2pl_distance", &R::min_2pl_distance, false},
    Entry{"fouls", "min_3pl_distance", &R::min_3pl_distance, false},
    Entry{"fouls", "max_players_inside_own_area", &R::max_players_inside_own_area, false},
    Entry{"fouls", "illegal_defence_beam_penalty", &R::illegal_defence_beam_penalty, false},
    Entry{"fouls", "max_touch_group_size", &R::max_touch_group_size, true},
    Entry{"fouls", "touch_push_dist", &R::touch_push_dist, false},
    Entry{"fouls", "touching_foul_beam_penalty", &R::touching_foul_beam_penalty, false},
    Entry{"fouls", "use_charging", &R::use_charging, false},
    Entry{"fouls", "charging_min_speed", &R::charging_min_speed, false},
    Entry{"fouls", "charging_min_collision_speed", &R::charging_min_collision_speed, false},
    Entry{"fouls", "charging_collision_min_time", &R::charging_collision_min_time, false},
    Entry{"fouls", "charging_immunity_time", &R::charging_immunity_time, false},
    Entry{"fouls", "charging_max_ball_rules_dist", &R::charging_max_ball_rules_dist, false},
    Entry{"fouls", "charging_min_ball_speed_angle_deg", &R::charging_min_ball_speed_angle_deg, false},
    Entry{"fouls", "charging_min_delta_dist", &R::charging_min_delta_dist, false},
    Entry{"fouls", "charging_min_delta_ang_deg", &R::charging_min_delta_ang_deg, false},
    Entry{"fouls", "charging_min_coll_ball_dist", &R::charging_min_coll_ball_dist, false},
    Entry{"fouls", "charging_velocity_cycles", &R::charging_velocity_cycles, true},
    Entry{"fouls", "charging_moved_exempt_time", &R::charging_moved_exempt_time, false},
    Entry{"fouls", "fallen_side_margin", &R::fallen_side_margin, false},
    Entry{"fouls", "foul_on_self_collisions", &R::foul_on_self_collisions, false},
    Entry{"fouls", "self_collision_tolerance", &R::self_collision_tolerance, false},
    Entry{"fouls", "self_collision_joint_frozen_time", &R::self_collision_joint_frozen_time, false},
    Entry{"fouls", "self_collision_joint_thaw_time", &R::self_collision_joint_thaw_time, false},
    Entry{"teams", "max_robot_type_count", &R::max_robot_type_count, true},
    Entry{"teams", "min_robot_types_count", &R::min_robot_types_count, false},
    Entry{"teams", "max_sum_two_robot_types", &R::max_sum_two_robot_types, true},
    Entry{"teams", "players_per_team", &R::players_per_team, true},
};

constexpr std::array kSections{"clock", "restarts", "pass_mode", "fouls", "teams"};

}  // namespace

std::vector<std::pair<std::string, std::string>> referee_rule_keys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : kEntries) out.emplace_back(e.section, e.key);
  return out;
}

RefereeRules load_referee_rules(const std::filesystem::path& file, const RefereeRules& base) {
  RefereeRules rules = base;
  try {
    const toml::table root = robot::parse_toml_file(file);
    robot::TomlReader top(root, file.string());
    for (const char* section : kSections) {
      top.table(section, [&](robot::TomlReader& r) {
        for (const auto& e : kEntries) {
          if (std::string_view(e.section) != section || !r.has(e.key)) continue;
          std::visit(
              [&](auto member) {
                auto& value = rules.*member;
                r.get(e.key, value);
                if constexpr (!std::is_same_v<std::decay_t<decltype(value)>, bool>) {
                  if (value < 0) r.fail(e.key, "must not be negative");
                  if (e.positive && !(value > 0)) r.fail(e.key, "must be positive");
                }
              },
              e.field);
        }
      });
    }
    top.finish();
  } catch (const robot::TomlError& error) {
    throw RulesError(error.what());
  }
  if (rules.on_ground_height > rules.not_standing_height) {
    throw RulesError(fmt::format("{}: fouls.on_ground_height ({}) is above fouls.not_standing_height ({})",
                                 file.string(), rules.on_ground_height, rules.not_standing_height));
  }
  return rules;
}

std::filesystem::path default_rules_file() {
  return std::filesystem::path(KICKLAB_DATA_DIR) / "referee" / "rcssserver3d.toml";
}

}  // namespace kicklab::referee
