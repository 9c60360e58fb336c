#include "agent/core/module.hpp"

#include <gtest/gtest.h>

namespace ka = kicklab::agent;

namespace {

struct Percept {
  static constexpr std::string_view kName = "Percept";
};
struct Pose {
  static constexpr std::string_view kName = "Pose";
};
struct Ball {
  static constexpr std::string_view kName = "Ball";
};

struct Localizer {
  static constexpr std::string_view kName = "Localizer";
  using Requires = ka::Requires<Percept>;
  using Provides = ka::Provides<Pose>;
};
struct BallFilter {
  static constexpr std::string_view kName = "BallFilter";
  using Requires = ka::Requires<Percept, Pose>;
  using Provides = ka::Provides<Ball>;
};
struct Odom {
  static constexpr std::string_view kName = "Odom";
};
struct OdomLocalizer {
  static constexpr std::string_view kName = "OdomLocalizer";
  using Requires = ka::Requires<Percept>;
  using Provides = ka::Provides<Pose>;
  using Uses = ka::Uses<Odom>;
};
struct Motion {
  static constexpr std::string_view kName = "Motion";
  using Requires = ka::Requires<Pose>;
  using Provides = ka::Provides<Odom>;
};
struct OtherLocalizer {
  static constexpr std::string_view kName = "OtherLocalizer";
  using Requires = ka::Requires<>;
  using Provides = ka::Provides<Pose>;
};

std::string error_of(std::vector<ka::ModuleInfo> modules) {
  const std::vector<std::string_view> inputs{"Percept"};
  try {
    ka::check_module_order(modules, inputs);
  } catch (const ka::ModuleOrderError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ModuleOrder, AcceptsAPipelineWhoseRequirementsComeFirst) {
  EXPECT_EQ(error_of({ka::module_info<Localizer>(), ka::module_info<BallFilter>()}), "");
  const std::vector<ka::ModuleInfo> m{ka::module_info<Localizer>(), ka::module_info<BallFilter>()};
  EXPECT_EQ(ka::describe_modules(m), "Localizer: Percept -> Pose\nBallFilter: Percept, Pose -> Ball\n");
}

TEST(ModuleOrder, NamesTheModuleAndTheMissingRepresentation) {
  EXPECT_EQ(error_of({ka::module_info<BallFilter>(), ka::module_info<Localizer>()}),
            "module BallFilter requires Pose, which no earlier module provides");
}

TEST(ModuleOrder, RejectsTwoProvidersOfOneRepresentation) {
  EXPECT_EQ(error_of({ka::module_info<Localizer>(), ka::module_info<OtherLocalizer>()}),
            "module OtherLocalizer provides Pose, already provided by Localizer");
}

TEST(ModuleOrder, APreviousCycleValueMayComeFromALaterModuleButNeedsAProvider) {
  EXPECT_EQ(error_of({ka::module_info<OdomLocalizer>(), ka::module_info<Motion>()}), "");
  EXPECT_EQ(error_of({ka::module_info<OdomLocalizer>()}),
            "module OdomLocalizer uses Odom of the previous cycle, which no module provides");
  const std::vector<ka::ModuleInfo> m{ka::module_info<OdomLocalizer>(), ka::module_info<Motion>()};
  EXPECT_EQ(ka::describe_modules(m), "OdomLocalizer: Percept (previous cycle: Odom) -> Pose\nMotion: Pose -> Odom\n");
}
