#include "agent/behavior/ball_formation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "robot/toml_reader.hpp"

namespace kicklab::agent {

namespace {

// An array of `n` finite numbers at `key`.
std::vector<double> numbers(robot::TomlReader& r, std::string_view key, std::size_t n) {
  const toml::node* node = r.node(key);
  const toml::array* a = node != nullptr ? node->as_array() : nullptr;
  if (a == nullptr || a->size() != n) r.fail(key, fmt::format("must be an array of {} numbers", n));
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = (*a)[i].value<double>();
    if (!x || !std::isfinite(*x)) r.fail(key, i, "must be a finite number");
    v.push_back(*x);
  }
  return v;
}

FormationRole read_role(robot::TomlReader& r) {
  FormationRole role;
  std::string kind;
  r.require("name", role.name);
  r.require("kind", kind);
  if (kind == "ball") {
    role.kind = FormationRole::Kind::Ball;
  } else if (kind == "offset") {
    role.kind = FormationRole::Kind::Offset;
    const auto v = numbers(r, "offset", 2);
    role.offset = {v[0], v[1]};
  } else if (kind == "goal_line") {
    role.kind = FormationRole::Kind::GoalLine;
    r.require("distance", role.distance);
    r.get("side", role.side);
    if (!(role.distance > 0.0)) r.fail("distance", "must be > 0 (metres in front of the own goal line)");
  } else if (kind == "box") {
    role.kind = FormationRole::Kind::Box;
    const auto v = numbers(r, "box", 4);
    role.box = {v[0], v[1], v[2], v[3]};
    if (!(v[0] <= v[1] && v[2] <= v[3])) r.fail("box", "must be [x_min, x_max, y_min, y_max] with min <= max");
  } else {
    r.fail("kind", fmt::format("'{}' is not ball, offset, goal_line or box", kind));
  }
  return role;
}

void read_strategy(const std::filesystem::path& file, Strategy& s, int depth) {
  const toml::table root = robot::parse_toml_file(file);
  robot::TomlReader r(root, file.string());
  const bool has_base = r.has("base");
  if (has_base) {
    std::string base;
    r.get("base", base);
    if (depth > 4) r.fail("base", "bases nest too deep (a cycle?)");
    const std::filesystem::path base_file = file.parent_path() / (base + ".toml");
    if (!std::filesystem::exists(base_file)) r.fail("base", fmt::format("no strategy '{}' beside this file", base));
    read_strategy(base_file, s, depth + 1);
  }
  const auto want = [&](std::string_view key) {
    if (!has_base && !r.has(key)) r.fail(key, "missing required key (or a base strategy that has it)");
  };
  std::string assignment = s.assignment == Strategy::Assignment::Static ? "static" : "dynamic";
  want("assignment");
  r.get("assignment", assignment);
  if (assignment == "dynamic") {
    s.assignment = Strategy::Assignment::Dynamic;
  } else if (assignment == "static") {
    s.assignment = Strategy::Assignment::Static;
  } else {
    r.fail("assignment", fmt::format("'{}' is not dynamic or static", assignment));
  }
  want("all_ball");
  r.get("all_ball", s.all_ball);
  want("kick");
  r.get("kick", s.kick);
  want("field_margin");
  r.get("field_margin", s.field_margin);
  if (!(s.field_margin >= 0.0 && s.field_margin < 5.0)) r.fail("field_margin", "must be in [0, 5) m");
  want("min_spacing");
  r.get("min_spacing", s.min_spacing);
  if (!(s.min_spacing >= 0.0 && s.min_spacing < 5.0)) r.fail("min_spacing", "must be in [0, 5) m");
  want("goalie");
  r.table("goalie", [&](robot::TomlReader& g) {
    if (!has_base) {
      g.require("distance", s.goalie.distance);
      g.require("max_y", s.goalie.max_y);
      g.require("cover_distance", s.goalie.cover_distance);
    } else {
      g.get("distance", s.goalie.distance);
      g.get("max_y", s.goalie.max_y);
      g.get("cover_distance", s.goalie.cover_distance);
    }
    if (!(s.goalie.distance >= 0.0 && s.goalie.distance < 5.0)) g.fail("distance", "must be in [0, 5) m");
    if (!(s.goalie.max_y >= 0.0 && s.goalie.max_y < 5.0)) g.fail("max_y", "must be in [0, 5) m");
    if (!(s.goalie.cover_distance > 0.0 && s.goalie.cover_distance < 5.0))
      g.fail("cover_distance", "must be in (0, 5) m");
  });
  want("role");
  if (r.has("role")) {
    std::vector<FormationRole> roles;
    r.tables("role", [&](robot::TomlReader& t, std::size_t) { roles.push_back(read_role(t)); });
    std::set<std::string> names;
    for (const FormationRole& role : roles) {
      if (!names.insert(role.name).second) r.fail("role", fmt::format("the role name '{}' appears twice", role.name));
    }
    if (roles.size() != kFieldPlayers)
      r.fail("role", fmt::format("{} roles: a team has {} field players", roles.size(), kFieldPlayers));
    s.roles = std::move(roles);
  }
  r.finish();
}

Eigen::Vector2d clamp_to_field(Eigen::Vector2d p, const FormationField& f, double margin) {
  p.x() = std::clamp(p.x(), -f.half_length + margin, f.half_length - margin);
  p.y() = std::clamp(p.y(), -f.half_width + margin, f.half_width - margin);
  return p;
}

// Roles nearer each other than min_spacing are pushed apart along the line between them (both halfway; a
// ball role does not move, and a box role may hold the ball), then kept in the field: a few rounds settle
// the crowding near the own goal line, where the group behind the ball meets the backs.
void separate_roles(const Strategy& s, std::vector<Eigen::Vector2d>& p, const FormationField& f) {
  constexpr int kRounds = 40;
  const auto fixed = [&](std::size_t i) { return s.roles[i].kind == FormationRole::Kind::Ball; };
  for (int round = 0; round < kRounds; ++round) {
    bool moved = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        if (fixed(i) && fixed(j)) continue;
        const bool box_on_ball = (fixed(i) && s.roles[j].kind == FormationRole::Kind::Box) ||
                                 (fixed(j) && s.roles[i].kind == FormationRole::Kind::Box);
        if (box_on_ball) continue;
        Eigen::Vector2d d = p[j] - p[i];
        const double gap = d.norm();
        if (gap >= s.min_spacing) continue;
        // Coincident roles part across the field's length (the one listed later toward the opponent goal).
        d = gap > 1e-9 ? Eigen::Vector2d(d / gap) : Eigen::Vector2d(1.0, 0.0);
        const double push = s.min_spacing - gap;
        const double share_i = fixed(i) ? 0.0 : fixed(j) ? 1.0 : 0.5;
        // Away from the other, or along the touch or goal line when the field's edge is in the way.
        const auto step = [&](const Eigen::Vector2d& from, const Eigen::Vector2d& other, const Eigen::Vector2d& away,
                              double length) {
          const Eigen::Vector2d side(-away.y(), away.x());
          Eigen::Vector2d best = from;
          for (const Eigen::Vector2d& dir : {away, side, Eigen::Vector2d(-side)}) {
            const Eigen::Vector2d to = clamp_to_field(from + length * dir, f, s.field_margin);
            if ((to - other).norm() > (best - other).norm() + 1e-9) best = to;
          }
          return best;
        };
        const Eigen::Vector2d pi = p[i], pj = p[j];
        if (share_i > 0.0) p[i] = step(pi, pj, -d, share_i * push);
        if (share_i < 1.0) p[j] = step(pj, pi, d, (1.0 - share_i) * push);
        moved = true;
      }
    }
    if (!moved) return;
  }
}

}  // namespace

FormationField formation_field(const FieldModel& f) {
  return {0.5 * f.length, 0.5 * f.width, 0.5 * f.goal_width, f.penalty_length, 0.5 * f.penalty_width};
}

std::size_t Strategy::on_ball_role() const {
  for (std::size_t i = 0; i < roles.size(); ++i) {
    if (roles[i].kind == FormationRole::Kind::Ball) return i;
  }
  return roles.size();
}

Strategy load_strategy(const std::filesystem::path& file) {
  Strategy s;
  s.name = file.stem().string();
  try {
    read_strategy(file, s, 0);
  } catch (const robot::TomlError& e) {
    throw FormationError(e.what());
  }
  return s;
}

std::filesystem::path formations_dir(const std::filesystem::path& data_dir) {
  return (data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir) / "formations";
}

Strategy load_named_strategy(std::string_view name, const std::filesystem::path& data_dir) {
  const std::filesystem::path file = formations_dir(data_dir) / (std::string(name) + ".toml");
  if (!std::filesystem::exists(file)) {
    throw FormationError(fmt::format("no strategy '{}' ({} does not exist; kicklab ships final, allball, static, "
                                     "defense, boxes and nokick)",
                                     name, file.string()));
  }
  return load_strategy(file);
}

Eigen::Vector2d formation_anchor(const Strategy& s, const Eigen::Vector2d& ball, const FormationField& f) {
  double lo_x = 0.0, hi_x = 0.0, lo_y = 0.0, hi_y = 0.0;  // the offsets' extent
  for (const FormationRole& role : s.roles) {
    if (role.kind != FormationRole::Kind::Offset) continue;
    lo_x = std::min(lo_x, role.offset.x());
    hi_x = std::max(hi_x, role.offset.x());
    lo_y = std::min(lo_y, role.offset.y());
    hi_y = std::max(hi_y, role.offset.y());
  }
  const auto slide = [](double v, double lo, double hi) { return lo <= hi ? std::clamp(v, lo, hi) : 0.5 * (lo + hi); };
  const double lx = f.half_length - s.field_margin, ly = f.half_width - s.field_margin;
  return {slide(ball.x(), -lx - lo_x, lx - hi_x), slide(ball.y(), -ly - lo_y, ly - hi_y)};
}

Eigen::Vector2d role_position(const FormationRole& role, const Eigen::Vector2d& ball, const Eigen::Vector2d& anchor,
                              const FormationField& f, double margin) {
  const Eigen::Vector2d own_goal(-f.half_length, 0.0);
  switch (role.kind) {
    case FormationRole::Kind::Ball:
      return ball;
    case FormationRole::Kind::Offset:
      return clamp_to_field(anchor + role.offset, f, margin);
    case FormationRole::Kind::GoalLine: {
      // A ball on or behind the goal line counts as 1 m in front of it, so the line keeps a direction.
      const Eigen::Vector2d to_ball(std::max(ball.x() + f.half_length, 1.0), ball.y());
      const double d = std::min(role.distance, 0.5 * to_ball.x());
      const Eigen::Vector2d dir = to_ball.normalized();
      // On the goal-centre -> ball line where it is d in front of the goal line (x = -L + d).
      const Eigen::Vector2d on_line = own_goal + dir * (d / dir.x());
      const Eigen::Vector2d left(-dir.y(), dir.x());
      return clamp_to_field(on_line + role.side * left, f, margin);
    }
    case FormationRole::Kind::Box:
      return {std::clamp(ball.x(), role.box[0], role.box[1]), std::clamp(ball.y(), role.box[2], role.box[3])};
  }
  return ball;
}

std::vector<Eigen::Vector2d> role_positions(const Strategy& s, const Eigen::Vector2d& ball,
                                            const FormationField& field) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(s.roles.size());
  const Eigen::Vector2d anchor = formation_anchor(s, ball, field);
  for (const FormationRole& role : s.roles) out.push_back(role_position(role, ball, anchor, field, s.field_margin));
  separate_roles(s, out, field);
  return out;
}

Eigen::Vector2d goalie_position(const GoalieSpot& g, const Eigen::Vector2d& ball, const FormationField& f) {
  const Eigen::Vector2d own_goal(-f.half_length, 0.0);
  const Eigen::Vector2d to_ball = ball - own_goal;
  const double x = -f.half_length + g.distance;
  // The goal-centre -> ball line at x (a ball level with the goal line or behind it: the nearest post side).
  double y = to_ball.x() > 1e-6 ? to_ball.y() * g.distance / to_ball.x() : (ball.y() >= 0.0 ? g.max_y : -g.max_y);
  y = std::clamp(y, -g.max_y, g.max_y);
  return {x, y};
}

Eigen::Vector2d cover_position(const GoalieSpot& g, const FormationField& f) {
  return {-f.half_length + g.cover_distance, 0.0};
}

bool in_own_penalty_area(const Eigen::Vector2d& ball, const FormationField& f) {
  return ball.x() <= -f.half_length + f.penalty_length && ball.x() >= -f.half_length - 0.5 &&
         std::abs(ball.y()) <= f.penalty_half_width;
}

}  // namespace kicklab::agent
