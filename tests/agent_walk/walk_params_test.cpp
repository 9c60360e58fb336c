// The walk parameter loader: the initial set in SI units, layering, and errors that name file and key.
#include "agent/motion/walk/walk_params.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "temp_file.hpp"

namespace kicklab::agent::walk {
namespace {

using kicklab::testing::TempFile;

std::string load_error(const std::vector<std::filesystem::path>& files) {
  try {
    load_walk_params(files);
  } catch (const WalkParamsError& error) {
    return error.what();
  }
  return "no error";
}

// The release's defaults (ut_default.toml over initial.toml names every release key), read in SI units.
TEST(WalkParams, ReleaseDefaultsLoadInSiUnits) {
  const WalkParams p = load_walk_params({walk_params_file("initial"), walk_params_file("ut_default")});
  EXPECT_DOUBLE_EQ(p.walk_height, 0.175);
  EXPECT_DOUBLE_EQ(p.max_step_size_x, 0.050);
  EXPECT_DOUBLE_EQ(p.max_step_size_y, 0.040);
  EXPECT_DOUBLE_EQ(p.max_step_size_angle, 1.22);
  EXPECT_DOUBLE_EQ(p.shift_amount, 0.020);
  EXPECT_DOUBLE_EQ(p.step_height, 0.020);
  EXPECT_DOUBLE_EQ(p.phase_length, 0.38);
  EXPECT_DOUBLE_EQ(p.max_normal_com_error, 0.0075);
  EXPECT_DOUBLE_EQ(p.max_acceptable_com_error, 0.0125);
  EXPECT_DOUBLE_EQ(p.fwd_offset, 0.0025);
  EXPECT_DOUBLE_EQ(p.swing_ankle_offset, -0.087266463);
  EXPECT_DOUBLE_EQ(p.pid_step_size_x, 0.03);
  EXPECT_DOUBLE_EQ(p.pid_roll, 0.2);
  EXPECT_DOUBLE_EQ(p.foot_separation, 0.100);
  EXPECT_DOUBLE_EQ(p.joint_scale, 1.0);
  EXPECT_DOUBLE_EQ(p.joint_feedforward, 0.0);
  EXPECT_DOUBLE_EQ(p.torso_pitch, 0.0);
}

TEST(WalkParams, LayerOverridesOnlyTheKeysItNames) {
  const WalkParams base = load_walk_params({walk_params_file("initial")});
  const TempFile first("walk_layer1.toml", "step_height = 50.0\nphase_length = 0.2\n");
  const TempFile second("walk_layer2.toml", "phase_length = 0.1\n");
  const WalkParams p = load_walk_params({walk_params_file("initial"), first.path(), second.path()});
  EXPECT_DOUBLE_EQ(p.step_height, 0.050);
  EXPECT_DOUBLE_EQ(p.phase_length, 0.1);  // the last layer wins
  // Everything else is the base's.
  WalkParams expected = base;
  expected.step_height = p.step_height;
  expected.phase_length = p.phase_length;
  EXPECT_DOUBLE_EQ(p.walk_height, expected.walk_height);
  EXPECT_DOUBLE_EQ(p.max_step_size_x, expected.max_step_size_x);
  EXPECT_DOUBLE_EQ(p.max_step_size_angle, expected.max_step_size_angle);
  EXPECT_DOUBLE_EQ(p.fraction_in_air, expected.fraction_in_air);
  EXPECT_DOUBLE_EQ(p.fwd_offset_factor, expected.fwd_offset_factor);
  EXPECT_DOUBLE_EQ(p.pid_tilt, expected.pid_tilt);
  EXPECT_DOUBLE_EQ(p.foot_separation, expected.foot_separation);
  EXPECT_EQ(0, std::memcmp(&p, &expected, sizeof(WalkParams)));
}

TEST(WalkParams, UnknownKeyNamesFileAndKey) {
  const TempFile layer("walk_typo.toml", "walk_hieght = 160.0\n");
  const std::string error = load_error({walk_params_file("initial"), layer.path()});
  EXPECT_NE(error.find(layer.path().string()), std::string::npos) << error;
  EXPECT_NE(error.find("walk_hieght"), std::string::npos) << error;
  EXPECT_NE(error.find("unknown"), std::string::npos) << error;
}

TEST(WalkParams, MissingKeyIsNamed) {
  const TempFile only("walk_partial.toml", "walk_height = 175.0\nphase_length = 0.38\n");
  const std::string error = load_error({only.path()});
  EXPECT_NE(error.find("max_step_size_angle"), std::string::npos) << error;
  EXPECT_NE(error.find("missing"), std::string::npos) << error;
}

TEST(WalkParams, NonNumberIsNamed) {
  const TempFile layer("walk_string.toml", "step_height = \"high\"\n");
  const std::string error = load_error({walk_params_file("initial"), layer.path()});
  EXPECT_NE(error.find("step_height"), std::string::npos) << error;
  EXPECT_NE(error.find(layer.path().string()), std::string::npos) << error;
}

TEST(WalkParams, PendulumUndefiningValuesAreNamed) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"walk_height = 0.0\n", "walk_height"},
      {"walk_height = -10.0\n", "walk_height"},
      {"phase_length = 0.0\n", "phase_length"},
      {"fraction_moving = 0.0\n", "fraction_moving"},
      {"fraction_in_air = -0.5\n", "fraction_in_air"},
      {"max_acceptable_com_error = 7.5\n", "max_acceptable_com_error"},
  };
  for (const auto& [text, key] : cases) {
    const TempFile layer("walk_bad.toml", text);
    const std::string error = load_error({walk_params_file("initial"), layer.path()});
    EXPECT_NE(error.find(key), std::string::npos) << text << " -> " << error;
    EXPECT_NE(error.find(layer.path().string()), std::string::npos) << error;
  }
}

TEST(WalkParams, UnusualButDefinedValuesAreKept) {
  // An optimized set far outside the "physical" meaning (spec 2.2, type 0): no clamping.
  const TempFile layer("walk_odd.toml",
                       "phase_length = 0.0625\nfraction_in_air = 1.12\nfraction_on_ground = -0.022\n"
                       "shift_amount = -6.28\nmax_normal_com_error = -35.3\n");
  const WalkParams p = load_walk_params({walk_params_file("initial"), layer.path()});
  EXPECT_DOUBLE_EQ(p.phase_length, 0.0625);
  EXPECT_DOUBLE_EQ(p.fraction_in_air, 1.12);
  EXPECT_DOUBLE_EQ(p.fraction_on_ground, -0.022);
  EXPECT_DOUBLE_EQ(p.shift_amount, -0.00628);
  EXPECT_DOUBLE_EQ(p.max_normal_com_error, -0.0353);
}

}  // namespace
}  // namespace kicklab::agent::walk
