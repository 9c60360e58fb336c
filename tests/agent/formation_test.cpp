// Kick-off formation (agent/behavior/formation.hpp): the shipped file is legal and equal to the built-in
// team's spots; bad files are errors naming file and key.
#include "agent/behavior/formation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "match/builtin_team.hpp"
#include "temp_file.hpp"

using namespace kicklab;

namespace {

std::string spots_file(const std::string& extra_spot) {
  std::string s;
  for (int u = 1; u <= 10; ++u) s += "[[player]]\nunum = " + std::to_string(u) + "\nbeam = [-5.0, " +
                                    std::to_string(u - 5) + ".0, 0.0]\n";
  return s + extra_spot;
}

std::string error_of(const std::string& text) {
  kicklab::testing::TempFile f("formation.toml", text);
  try {
    agent::load_kickoff_formation(f.path());
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(f.path().string()), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

}  // namespace

TEST(KickoffFormation, TheShippedFormationIsALegalKickoff) {
  const auto f = agent::load_default_kickoff_formation();
  ASSERT_EQ(f.spots.size(), 11u);
  std::set<int> unums;
  for (const auto& s : f.spots) {
    unums.insert(s.unum);
    EXPECT_LE(s.x, 0.0);
    EXPECT_LE(std::abs(s.y), 10.0);
    EXPECT_GT(std::hypot(s.x, s.y), 2.0) << s.unum;  // outside the centre circle
    for (const auto& o : f.spots) {
      if (o.unum != s.unum) {
        EXPECT_GE(std::hypot(s.x - o.x, s.y - o.y), 2.5) << s.unum << " " << o.unum;
      }
    }
  }
  EXPECT_EQ(unums, (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(f.spot(7).unum, 7);
  EXPECT_THROW(f.spot(12), std::out_of_range);
}

// The agent teams beam to the formation's spots; their team files list the same ones.
TEST(KickoffFormation, TheBuiltinAgentTeamsUseTheSameSpots) {
  const auto f = agent::load_default_kickoff_formation();
  for (const char* strategy : {"kicklab", "dribble"}) {
    const auto team = match::load_team(strategy);
    EXPECT_TRUE(team.agent) << strategy;
    ASSERT_EQ(team.players.size(), 11u) << strategy;
    for (const auto& p : team.players) {
      const auto& s = f.spot(p.unum);
      EXPECT_DOUBLE_EQ(p.beam_x, s.x) << strategy << " " << p.unum;
      EXPECT_DOUBLE_EQ(p.beam_y, s.y) << strategy << " " << p.unum;
      EXPECT_DOUBLE_EQ(p.beam_rot_deg, s.rot_deg) << strategy << " " << p.unum;
    }
  }
}

TEST(KickoffFormation, BadFilesAreErrorsNamingFileAndKey) {
  EXPECT_NE(error_of(spots_file("[[player]]\nunum = 11\nbeam = [-5.0, 7.0, 0.0]\nspeed = 1\n")).find("speed"),
            std::string::npos);
  EXPECT_NE(error_of(spots_file("[[player]]\nunum = 3\nbeam = [-5.0, 7.0, 0.0]\n")).find("twice"),
            std::string::npos);
  EXPECT_NE(error_of(spots_file("[[player]]\nunum = 11\nbeam = [1.0, 7.0, 0.0]\n")).find("own half"),
            std::string::npos);
  EXPECT_NE(error_of(spots_file("[[player]]\nunum = 12\nbeam = [-1.0, 7.0, 0.0]\n")).find("unum"),
            std::string::npos);
  EXPECT_NE(error_of(spots_file("")).find("10 players"), std::string::npos);
  EXPECT_NE(error_of(spots_file("[[player]]\nunum = 11\n")).find("beam"), std::string::npos);
}
