// SearchSpace (src/opt/space.cpp): its checks, the unit-cube mapping and the [[parameter]] tables.
#include "opt/space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace kicklab::opt {
namespace {

void expect_error(const std::vector<Parameter>& params, const std::string& needle) {
  try {
    SearchSpace space(params);
    ADD_FAILURE() << "no error, expected: " << needle;
  } catch (const OptError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SearchSpace, RefusesBadParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_error({}, "no parameter");
  expect_error({{"", 0, 1, 0.5}}, "without a name");
  expect_error({{"a", 0, 1, 0.5}, {"b", 0, 1, 0.5}, {"a", 2, 3, 2.5}}, "'a' given twice");
  expect_error({{"a", 1, 1, 1}}, "'a' needs finite min < max");
  expect_error({{"a", 2, 1, 1.5}}, "'a' needs finite min < max");
  expect_error({{"a", nan, 1, 0.5}}, "needs finite min < max");
  expect_error({{"a", 0, inf, 0.5}}, "needs finite min < max");
  expect_error({{"a", 0, 1, 1.01}}, "'a': initial value outside [min, max]");
  expect_error({{"a", 0, 1, -0.01}}, "initial value outside");
  expect_error({{"a", 0, 1, nan}}, "initial value outside");
  EXPECT_NO_THROW(SearchSpace({{"a", 0, 1, 0}, {"b", -1, 1, 1}}));  // initial on a bound is allowed
}

TEST(SearchSpace, UnitCubeMapping) {
  const SearchSpace space({{"mm", 0.0, 10.0, 2.5}, {"rad", -3.0, 1.0, 0.0}, {"deg", -120.0, 0.0, -90.0}});
  EXPECT_EQ(space.size(), 3u);
  EXPECT_EQ(space.names(), (std::vector<std::string>{"mm", "rad", "deg"}));
  EXPECT_EQ(space.initial(), (std::vector<double>{2.5, 0.0, -90.0}));
  EXPECT_EQ(space.to_unit({0.0, -3.0, -120.0}), (std::vector<double>{-1.0, -1.0, -1.0}));
  EXPECT_EQ(space.to_unit({10.0, 1.0, 0.0}), (std::vector<double>{1.0, 1.0, 1.0}));
  const std::vector<double> u = space.to_unit(space.initial());
  EXPECT_DOUBLE_EQ(u[0], -0.5);  // 2.5 of 0..10
  EXPECT_DOUBLE_EQ(u[1], 0.5);   // 0 of -3..1
  EXPECT_DOUBLE_EQ(u[2], -0.5);  // -90 of -120..0
  EXPECT_EQ(space.from_unit({0.0, 0.0, 0.0}), (std::vector<double>{5.0, -1.0, -60.0}));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> in(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const std::vector<double> v{in(rng), in(rng), in(rng)};
    const std::vector<double> x = space.from_unit(v);
    EXPECT_TRUE(space.contains(x));
    const std::vector<double> back = space.to_unit(x);
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(back[j], v[j], 1e-14);
  }
  EXPECT_THROW(space.to_unit({1.0}), OptError);
  EXPECT_THROW(space.from_unit({1.0, 2.0, 3.0, 4.0}), OptError);
}

TEST(SearchSpace, ClipAndContains) {
  const SearchSpace space({{"a", 0.0, 1.0, 0.5}, {"b", -2.0, 2.0, 0.0}});
  EXPECT_EQ(space.clip({-0.5, 3.0}), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(space.clip({0.25, -1.0}), (std::vector<double>{0.25, -1.0}));
  EXPECT_TRUE(space.contains({0.0, 2.0}));
  EXPECT_FALSE(space.contains({1.0000001, 0.0}));
  EXPECT_FALSE(space.contains({0.5}));
  EXPECT_FALSE(space.contains({std::numeric_limits<double>::quiet_NaN(), 0.0}));
  EXPECT_THROW(space.clip({0.5}), OptError);
}

toml::table parse(const std::string& text) { return toml::parse(text); }

TEST(SearchSpace, FromToml) {
  const SearchSpace space = SearchSpace::from_toml(
      parse("[[parameter]]\nname = \"a\"\nmin = -1\nmax = 1.5\ninitial = 0\n"
            "[[parameter]]\nname = \"b\"\nmin = 0.0\nmax = 3.0\ninitial = 2.0\n"),
      "k.toml");
  ASSERT_EQ(space.size(), 2u);
  EXPECT_EQ(space[0].name, "a");
  EXPECT_EQ(space[0].min, -1.0);  // an integer is a number
  EXPECT_EQ(space[0].max, 1.5);
  EXPECT_EQ(space[1].initial, 2.0);
}

void expect_toml_error(const std::string& text, const std::string& needle) {
  try {
    SearchSpace::from_toml(parse(text), "k.toml");
    ADD_FAILURE() << "no error, expected: " << needle;
  } catch (const OptError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SearchSpace, FromTomlErrorsNameTheOriginLineAndKey) {
  expect_toml_error("x = 1\n", "k.toml: no [[parameter]] entries");
  expect_toml_error("parameter = 3\n", "k.toml: 'parameter' must be [[parameter]] tables");
  expect_toml_error("[[parameter]]\nname = \"a\"\nmin = 0\nmax = 1\ninitial = 0\n"
                    "[[parameter]]\nname = \"b\"\nmin = 0\nmax = 1\ninitial = 0\nstep = 0.1\n",
                    "k.toml:6: [[parameter]] #2: unknown key 'step'");
  expect_toml_error("[[parameter]]\nname = \"a\"\nmax = 1\ninitial = 0\n", "k.toml:1: [[parameter]] #1 (a): missing key 'min'");
  expect_toml_error("[[parameter]]\nname = \"a\"\nmin = \"0\"\nmax = 1\ninitial = 0\n", "(a): key 'min' must be a number");
  expect_toml_error("[[parameter]]\nname = 3\nmin = 0\nmax = 1\ninitial = 0\n", "#1: 'name' must be a string");
  expect_toml_error("[[parameter]]\nname = \"a\"\nmin = 0\nmax = 1\ninitial = 2\n", "k.toml: search space: parameter 'a'");
}

}  // namespace
}  // namespace kicklab::opt
