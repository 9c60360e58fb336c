#include "agent/behavior/formation.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

#include "agent/core/parameters.hpp"
#include "robot/toml_reader.hpp"

namespace kicklab::agent {

namespace {

constexpr int kPlayersPerTeam = 11;
// The own half in the team frame, as the beam effector clamps it (rcssserver3d.md 2.5, 5: a 30 x 20 field).
constexpr double kHalfLength = 15.0;
constexpr double kHalfWidth = 10.0;

}  // namespace

const KickoffSpot& KickoffFormation::spot(int unum) const {
  for (const auto& s : spots) {
    if (s.unum == unum) return s;
  }
  throw std::out_of_range(fmt::format("the kick-off formation has no spot for player number {}", unum));
}

KickoffFormation load_kickoff_formation(const std::filesystem::path& file) {
  KickoffFormation f;
  try {
    const toml::table root = robot::parse_toml_file(file);
    robot::TomlReader r(root, file.string());
    if (!r.has("player")) r.fail("player", "missing: 11 [[player]] tables");
    r.tables("player", [&](robot::TomlReader& p, std::size_t) {
      KickoffSpot s;
      Eigen::Vector3d beam = Eigen::Vector3d::Zero();
      p.require("unum", s.unum);
      p.require("beam", beam);
      if (s.unum < 1 || s.unum > kPlayersPerTeam) p.fail("unum", fmt::format("{} is not 1..11", s.unum));
      for (const auto& other : f.spots) {
        if (other.unum == s.unum) p.fail("unum", fmt::format("{} appears twice", s.unum));
      }
      if (!(beam.x() <= 0.0 && beam.x() >= -kHalfLength && std::abs(beam.y()) <= kHalfWidth))
        p.fail("beam",
               fmt::format("({}, {}) is not in the own half (x in [-15, 0], |y| <= 10)", beam.x(), beam.y()));
      if (!std::isfinite(beam.z())) p.fail("beam", "the rotation is not a finite number");
      s.x = beam.x();
      s.y = beam.y();
      s.rot_deg = beam.z();
      f.spots.push_back(s);
    });
    r.finish();
    if (f.spots.size() != kPlayersPerTeam)
      r.fail("player", fmt::format("{} players, a team has 11", f.spots.size()));
  } catch (const robot::TomlError& e) {
    throw std::runtime_error(e.what());
  }
  return f;
}

KickoffFormation load_default_kickoff_formation(const std::filesystem::path& data_dir) {
  return load_kickoff_formation(agent_data_dir(data_dir) / "formation.toml");
}

}  // namespace kicklab::agent
