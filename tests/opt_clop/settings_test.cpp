// ClopSettings from a task file's table: defaults, every key, and the errors.
#include <gtest/gtest.h>

#include <string>

#include "opt/clop/settings.hpp"
#include "opt/space.hpp"

using kicklab::opt::ClopSettings;
using kicklab::opt::OptError;

namespace {

ClopSettings parse(const std::string& text) { return ClopSettings::from_toml(toml::parse(text), "task.toml"); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const OptError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ClopSettings, DefaultsAreClop009s) {
  const ClopSettings s = parse("");
  EXPECT_EQ(s.outcome, ClopSettings::Outcome::WinLoss);
  EXPECT_EQ(s.height, 3.0);
  EXPECT_EQ(s.draw_elo, 0.0);
  EXPECT_EQ(s.prior_strength, 1e-2);
  EXPECT_EQ(s.max_weight_iterations, 7);
  EXPECT_EQ(s.refresh_rate, 0.1);
  EXPECT_EQ(s.gibbs_steps_per_dim, 1000);
  EXPECT_EQ(s.batch, 1);
  EXPECT_TRUE(s.correlations);
  EXPECT_EQ(s.estimator, ClopSettings::Estimator::SampleMean);
  EXPECT_EQ(s.max_evaluations, 0);
}

TEST(ClopSettings, EveryKeyIsRead) {
  const ClopSettings s = parse(
      "outcome = \"real\"\nH = 2\ndraw_elo = 100.0\nprior_strength = 0.5\nmax_weight_iterations = 0\n"
      "refresh_rate = 0.2\ngibbs_steps_per_dim = 50\nbatch = 4\ncorrelations = \"none\"\n"
      "estimator = \"regression_max\"\nmax_evaluations = 300\n");
  EXPECT_EQ(s.outcome, ClopSettings::Outcome::Real);
  EXPECT_EQ(s.height, 2.0);
  EXPECT_EQ(s.draw_elo, 100.0);
  EXPECT_EQ(s.prior_strength, 0.5);
  EXPECT_EQ(s.max_weight_iterations, 0);
  EXPECT_EQ(s.refresh_rate, 0.2);
  EXPECT_EQ(s.gibbs_steps_per_dim, 50);
  EXPECT_EQ(s.batch, 4);
  EXPECT_FALSE(s.correlations);
  EXPECT_EQ(s.estimator, ClopSettings::Estimator::RegressionMax);
  EXPECT_EQ(s.max_evaluations, 300);
  // and survives the state's JSON
  const ClopSettings back = ClopSettings::from_json(s.to_json(), "state");
  EXPECT_EQ(back.to_json(), s.to_json());
}

TEST(ClopSettings, ErrorsNameTheOriginAndTheKey) {
  EXPECT_NE(error_of("Height = 3").find("task.toml"), std::string::npos);
  EXPECT_NE(error_of("Height = 3").find("'Height'"), std::string::npos);
  EXPECT_NE(error_of("outcome = \"elo\"").find("'outcome'"), std::string::npos);
  EXPECT_NE(error_of("outcome = 1").find("must be a string"), std::string::npos);
  EXPECT_NE(error_of("H = 0").find("'H'"), std::string::npos);
  EXPECT_NE(error_of("H = \"3\"").find("must be a number"), std::string::npos);
  EXPECT_NE(error_of("batch = 0").find("'batch'"), std::string::npos);
  EXPECT_NE(error_of("batch = 1.5").find("must be an integer"), std::string::npos);
  EXPECT_NE(error_of("correlations = \"some\"").find("'correlations'"), std::string::npos);
  EXPECT_NE(error_of("estimator = \"max\"").find("'estimator'"), std::string::npos);
  EXPECT_NE(error_of("prior_strength = 0").find("'prior_strength'"), std::string::npos);
  EXPECT_NE(error_of("gibbs_steps_per_dim = 0").find("'gibbs_steps_per_dim'"), std::string::npos);
  EXPECT_NE(error_of("max_evaluations = -1").find("'max_evaluations'"), std::string::npos);
  EXPECT_NE(error_of("refresh_rate = -0.1").find("'refresh_rate'"), std::string::npos);
  EXPECT_NE(error_of("draw_elo = -5").find("'draw_elo'"), std::string::npos);
  EXPECT_NE(error_of("max_weight_iterations = -1").find("'max_weight_iterations'"), std::string::npos);
}
