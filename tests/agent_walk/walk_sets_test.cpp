// The walk's parameter sets (data/params/walk): every set layered on the type's initial set, per-type
// overlays, the files in layering order, and clear errors for an unknown set or a missing folder.
#include "agent/motion/walk/walk_sets.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "temp_file.hpp"

namespace kicklab::agent::walk {
namespace {

TEST(WalkSets, EverySetOfTheFolderIsLoadedForEveryType) {
  for (int type = 0; type < 5; ++type) {
    const WalkSets sets = load_walk_sets(type);
    EXPECT_EQ(sets.count("initial"), 1u) << type;
    EXPECT_EQ(sets.count("sprint"), 1u) << type;
    EXPECT_EQ(sets.count("positioning"), 1u) << type;
  }
}

TEST(WalkSets, FilesComeInLayeringOrder) {
  const auto files = walk_set_files("sprint", 0);
  ASSERT_GE(files.size(), 2u);
  EXPECT_EQ(files.front().filename(), "initial.toml");
  EXPECT_EQ(files.front().parent_path().filename(), "walk");
  // Whatever type overlays exist come after their base: initial's before sprint.toml, sprint's last.
  std::size_t base = files.size();
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (files[i] == walk_params_dir() / "sprint.toml") base = i;
  }
  ASSERT_LT(base, files.size());
  for (std::size_t i = 0; i < base; ++i) EXPECT_EQ(files[i].stem(), "initial") << files[i];
  for (std::size_t i = base; i < files.size(); ++i) EXPECT_EQ(files[i].stem(), "sprint") << files[i];
}

// A private data folder: initial, a layered set, and a type overlay of each.
struct DataDir {
  std::filesystem::path root = kicklab::testing::unique_temp_path("walk_sets_data");
  DataDir() {
    std::filesystem::create_directories(root / "params" / "walk" / "type2");
    std::filesystem::copy_file(walk_params_file("initial"), root / "params" / "walk" / "initial.toml");
    std::ofstream(root / "params" / "walk" / "fast.toml") << "max_step_size_x = 90.0\nstep_height = 30.0\n";
    std::ofstream(root / "params" / "walk" / "type2" / "initial.toml") << "step_height = 25.0\n";
    std::ofstream(root / "params" / "walk" / "type2" / "fast.toml") << "phase_length = 0.2\n";
  }
  ~DataDir() { std::filesystem::remove_all(root); }
};

TEST(WalkSets, ASetChangesOnlyWhatItNamesOverTheTypesInitialSet) {
  const DataDir data;
  const WalkParams base0 = load_walk_sets(0, data.root).at("initial");
  const WalkParams fast0 = load_walk_sets(0, data.root).at("fast");
  EXPECT_DOUBLE_EQ(fast0.max_step_size_x, 0.090);
  EXPECT_DOUBLE_EQ(fast0.step_height, 0.030);
  EXPECT_DOUBLE_EQ(fast0.phase_length, base0.phase_length);
  EXPECT_DOUBLE_EQ(fast0.walk_height, base0.walk_height);

  const WalkSets sets2 = load_walk_sets(2, data.root);
  EXPECT_DOUBLE_EQ(sets2.at("initial").step_height, 0.025);      // the type's overlay of the base
  EXPECT_DOUBLE_EQ(sets2.at("initial").phase_length, base0.phase_length);
  EXPECT_DOUBLE_EQ(sets2.at("fast").step_height, 0.030);         // the set beats the type's base overlay
  EXPECT_DOUBLE_EQ(sets2.at("fast").phase_length, 0.2);          // the type's overlay of the set, last
  EXPECT_DOUBLE_EQ(sets2.at("fast").max_step_size_x, 0.090);
}

TEST(WalkSets, AnExtraLayerAppliesToEverySet) {
  const DataDir data;
  const kicklab::testing::TempFile extra("walk_sets_extra.toml", "walk_height = 190.0\n");
  const WalkSets sets = load_walk_sets(2, data.root, {extra.path()});
  for (const auto& [name, p] : sets) EXPECT_DOUBLE_EQ(p.walk_height, 0.190) << name;
}

// An optimizer's candidate for one set: layered last on that set only, checked like a file.
TEST(WalkSets, ASetLayerChangesOnlyItsSet) {
  const DataDir data;
  const WalkSets plain = load_walk_sets(2, data.root);
  const WalkSets sets = load_walk_sets(2, data.root, {}, {{"fast", "phase_length = 0.31\nstep_height = 41.0\n"}});
  EXPECT_DOUBLE_EQ(sets.at("fast").phase_length, 0.31);  // beats the type's overlay of the set
  EXPECT_DOUBLE_EQ(sets.at("fast").step_height, 0.041);
  EXPECT_DOUBLE_EQ(sets.at("fast").max_step_size_x, 0.090);
  EXPECT_DOUBLE_EQ(sets.at("initial").phase_length, plain.at("initial").phase_length);
  EXPECT_DOUBLE_EQ(sets.at("initial").step_height, plain.at("initial").step_height);
  try {
    load_walk_sets(2, data.root, {}, {{"fast", "phase_lenght = 0.3\n"}});
    FAIL() << "a typo'd key in a set layer was accepted";
  } catch (const WalkParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("fast layer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("phase_lenght"), std::string::npos) << e.what();
  }
  try {
    load_walk_sets(2, data.root, {}, {{"sprnt", "phase_length = 0.3\n"}});
    FAIL() << "a layer for a set that does not exist was accepted";
  } catch (const WalkParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("sprnt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_walk_sets(2, data.root, {}, {{"fast", "phase_length = = 1\n"}}), WalkParamsError);
}

TEST(WalkSets, ErrorsNameWhatIsWrong) {
  const DataDir data;
  try {
    walk_set_files("nonesuch", 0, data.root);
    FAIL() << "an unknown set was accepted";
  } catch (const WalkParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("nonesuch"), std::string::npos) << e.what();
  }
  std::ofstream(data.root / "params" / "walk" / "typo.toml") << "step_hieght = 30.0\n";
  try {
    load_walk_sets(0, data.root);
    FAIL() << "a typo'd key was accepted";
  } catch (const WalkParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("typo.toml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step_hieght"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_walk_sets(0, data.root / "missing"), WalkParamsError);
}

TEST(WalkSets, BlendIsLinearPerParameter) {
  const WalkParams a = load_walk_sets(0).at("initial");
  WalkParams b = a;
  b.max_step_size_x = a.max_step_size_x + 0.04;
  b.phase_length = a.phase_length * 2.0;
  const WalkParams mid = blend_walk_params(a, b, 0.25);
  EXPECT_NEAR(mid.max_step_size_x, a.max_step_size_x + 0.01, 1e-12);
  EXPECT_NEAR(mid.phase_length, a.phase_length * 1.25, 1e-12);
  EXPECT_DOUBLE_EQ(blend_walk_params(a, b, 0.0).phase_length, a.phase_length);
  EXPECT_DOUBLE_EQ(blend_walk_params(a, b, 1.0).phase_length, b.phase_length);
}

}  // namespace
}  // namespace kicklab::agent::walk
