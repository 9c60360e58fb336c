#pragma once
// Kick-off spots per uniform number (data/agent/formation.toml): where each player beams before a kick-off,
// in the team frame. Team play (role assignment over a ball-relative formation) comes with its own issue.
#include <filesystem>
#include <vector>

namespace kicklab::agent {

struct KickoffSpot {
  int unum = 0;
  double x = 0.0, y = 0.0, rot_deg = 0.0;
};

struct KickoffFormation {
  std::vector<KickoffSpot> spots;  // unum 1..11
  const KickoffSpot& spot(int unum) const;  // throws std::out_of_range naming the unum
};

// Strict loading (unknown key: error naming file and key; each unum 1..11 once; spots in the own half).
KickoffFormation load_kickoff_formation(const std::filesystem::path& file);
KickoffFormation load_default_kickoff_formation(const std::filesystem::path& data_dir = {});

}  // namespace kicklab::agent
