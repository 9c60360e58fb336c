// Hansen's defaults for n = 10 (the spec's worked values) and the settings table.
#include <gtest/gtest.h>

#include <string>

#include "opt/cmaes/cmaes.hpp"
#include "opt/cmaes/settings.hpp"
#include "opt/cmaes/strategy_parameters.hpp"

namespace kicklab::opt {
namespace {

TEST(CmaEsParameters, HansenDefaultsForTenDimensions) {
  EXPECT_EQ(default_population(10), 10);
  const StrategyParameters p = hansen_parameters(10, default_population(10));
  EXPECT_EQ(p.lambda, 10);
  EXPECT_EQ(p.mu, 5);
  const double weights[] = {0.4563, 0.2708, 0.1622, 0.0852, 0.0255};
  ASSERT_EQ(p.weights.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(p.weights[i], weights[i], 5e-5) << i;
  EXPECT_NEAR(p.mueff, 3.167, 5e-4);
  EXPECT_NEAR(p.c_sigma, 0.2844, 5e-5);
  EXPECT_NEAR(p.d_sigma, 1.2844, 5e-5);
  EXPECT_NEAR(p.c_c, 0.2950, 5e-5);
  EXPECT_NEAR(p.c_1, 0.01528, 5e-6);
  EXPECT_NEAR(p.c_mu, 0.02355, 5e-6);  // the 2016 form (pagmo's older form: 0.02015)
  EXPECT_NEAR(p.chi_n, 3.0847, 5e-5);
}

TEST(CmaEsParameters, PopulationGrowsWithLogDimension) {
  EXPECT_EQ(default_population(1), 4);
  EXPECT_EQ(default_population(2), 6);
  EXPECT_EQ(default_population(5), 8);
  EXPECT_EQ(default_population(14), 11);  // UT's 14 walk parameters
  EXPECT_EQ(default_population(100), 17);
  EXPECT_THROW(hansen_parameters(10, 1), OptError);
}

TEST(CmaEsSettings, EmptyTableGivesDefaults) {
  const CmaEsSettings s = CmaEsSettings::from_toml(toml::table{}, "task.toml");
  EXPECT_DOUBLE_EQ(s.sigma0, 0.3);
  EXPECT_EQ(s.population, 0);
  EXPECT_EQ(s.max_evaluations, 0);
  EXPECT_EQ(s.restarts, 0);
  EXPECT_EQ(s.bounds, BoundsHandling::Resample);
  EXPECT_EQ(s.restart_mean, RestartMean::Random);
}

TEST(CmaEsSettings, EveryKeyIsRead) {
  const toml::table t = toml::parse(R"(
    sigma0 = 0.2
    population = 12
    max_evaluations = 500
    ftol = 1e-9
    xtol = 1e-8
    max_condition = 1e12
    restarts = 3
    restart_mean = "initial"
    bounds = "clip"
    resample_limit = 7
  )");
  const CmaEsSettings s = CmaEsSettings::from_toml(t, "task.toml");
  EXPECT_DOUBLE_EQ(s.sigma0, 0.2);
  EXPECT_EQ(s.population, 12);
  EXPECT_EQ(s.max_evaluations, 500);
  EXPECT_DOUBLE_EQ(s.ftol, 1e-9);
  EXPECT_DOUBLE_EQ(s.xtol, 1e-8);
  EXPECT_DOUBLE_EQ(s.max_condition, 1e12);
  EXPECT_EQ(s.restarts, 3);
  EXPECT_EQ(s.restart_mean, RestartMean::Initial);
  EXPECT_EQ(s.bounds, BoundsHandling::Clip);
  EXPECT_EQ(s.resample_limit, 7);
  // And back through the state's JSON.
  const CmaEsSettings j = CmaEsSettings::from_json(s.to_json());
  EXPECT_EQ(j.to_json(), s.to_json());
}

std::string error_of(const std::string& text) {
  try {
    CmaEsSettings::from_toml(toml::parse(text), "kick.toml [optimizer_settings.cmaes]");
  } catch (const OptError& e) {
    return e.what();
  }
  return "";
}

TEST(CmaEsSettings, BadKeysNameOriginAndKey) {
  const std::string unknown = error_of("sigma = 0.3");
  EXPECT_NE(unknown.find("kick.toml [optimizer_settings.cmaes]"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("'sigma'"), std::string::npos) << unknown;
  EXPECT_NE(error_of("population = 1.5").find("'population' must be an integer"), std::string::npos);
  EXPECT_NE(error_of("population = 1").find("'population'"), std::string::npos);
  EXPECT_NE(error_of("sigma0 = -1.0").find("'sigma0' must be > 0"), std::string::npos);
  EXPECT_NE(error_of("bounds = \"wrap\"").find("'bounds'"), std::string::npos);
  EXPECT_NE(error_of("restarts = -1").find("'restarts'"), std::string::npos);
  EXPECT_EQ(error_of("sigma0 = 1"), "");  // an integer is a number
}

}  // namespace
}  // namespace kicklab::opt
