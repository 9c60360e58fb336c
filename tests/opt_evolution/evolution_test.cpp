// The evolution's ask/tell contract, its verdicts, budget and settings, with a stand-in generator so that
// each behaviour is checked apart from CLOP.
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic_kick.hpp"
#include "uniform_generator.hpp"

namespace kicklab::opt {
namespace {

using testing::UniformGenerator;

SearchSpace space() { return testing::kick_space(); }

EvolutionSettings budget(long n) {
  EvolutionSettings s;
  s.max_evaluations = n;
  return s;
}

Evolution uniform_evolution(int trials, int batch, long max_evaluations = 1000, std::uint64_t seed = 3) {
  return Evolution(space(), budget(max_evaluations), trials,
                   std::make_unique<UniformGenerator>(space(), trials, batch, seed));
}

Evaluation evaluated(const Candidate& c, std::vector<TrialOutcome> outcomes) { return Evaluation{c, std::move(outcomes)}; }

TEST(Evolution, FirstStepIsTheExpertsPointAndSetsNuPrime) {
  Evolution evo = uniform_evolution(4, 1);
  EXPECT_EQ(evo.best(), space().initial());
  EXPECT_EQ(evo.best_fitness(), -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(evo.best_nu().has_value());
  const std::vector<Candidate> asked = evo.ask();
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].x, space().initial());
  EXPECT_EQ(asked[0].trials, 4);
  // Even a poor expert (half its trials fall) becomes nu': Alg. 1 line 1 is unconditional.
  const std::vector<Verdict> v = evo.tell({evaluated(asked[0], {{6.0, true}, {0.0, false}, {8.0, true}, {0.0, false}})});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].id, asked[0].id);
  EXPECT_EQ(v[0].fitness, 7.0);
  EXPECT_EQ(v[0].info.at("label"), "BEST");
  EXPECT_EQ(v[0].info.at("expert"), true);
  EXPECT_EQ(v[0].info.at("nu").at("s"), 0.5);
  EXPECT_EQ(v[0].info.at("nu").at("m"), 7.0);
  EXPECT_DOUBLE_EQ(v[0].info.at("nu").at("sigma").get<double>(), std::sqrt(2.0));
  EXPECT_EQ(v[0].info.at("best_nu"), v[0].info.at("nu"));
  ASSERT_TRUE(evo.best_nu().has_value());
  EXPECT_EQ(evo.best_nu()->m, 7.0);
  EXPECT_EQ(evo.best_fitness(), 7.0);
  EXPECT_EQ(evo.best(), space().initial());
  // H starts empty: the generator was not told the expert's trials.
  EXPECT_EQ(dynamic_cast<const UniformGenerator&>(evo.generator()).trials_told(), 0);
}

TEST(Evolution, LabelsFollowPickOutAndOnlyBestMovesTheBest) {
  Evolution evo = uniform_evolution(2, 1);
  Candidate c = evo.ask()[0];
  evo.tell({evaluated(c, {{7.0, true}, {9.0, true}})});  // nu' = (1, 8, sqrt 2)
  const double sigma_best = std::sqrt(2.0);

  c = evo.ask()[0];
  EXPECT_NE(c.x, space().initial());
  Verdict v = evo.tell({evaluated(c, {{100.0, true}, {0.0, false}})})[0];  // s = 0.5 < 0.75
  EXPECT_EQ(v.info.at("label"), "WORST");
  EXPECT_EQ(v.fitness, 100.0);
  EXPECT_EQ(evo.best_nu()->m, 8.0);
  EXPECT_EQ(evo.best(), space().initial());

  c = evo.ask()[0];
  v = evo.tell({evaluated(c, {{7.0, true}, {7.5, true}})})[0];  // 7.25 - 8 + 1.41 > 0, sigma 0.35 < 0.99
  EXPECT_EQ(v.info.at("label"), "BEST");
  EXPECT_EQ(evo.best(), c.x);
  EXPECT_EQ(evo.best_nu()->m, 7.25);
  EXPECT_EQ(v.info.at("against_nu").at("sigma"), sigma_best);

  c = evo.ask()[0];
  v = evo.tell({evaluated(c, {{6.5, true}, {7.0, true}})})[0];  // 6.75 - 7.25 + 0.35 < 0 -> EQUAL (3)
  EXPECT_EQ(v.info.at("label"), "EQUAL");
  EXPECT_EQ(evo.best_nu()->m, 7.25);
  EXPECT_NE(evo.best(), c.x);
  EXPECT_EQ(dynamic_cast<const UniformGenerator&>(evo.generator()).trials_told(), 6);  // 3 steps x k = 2
}

TEST(Evolution, ServesAGeneratorBatchOneStepAtATime) {
  Evolution evo = uniform_evolution(3, 4);
  const testing::SyntheticKick kick;
  testing::LoopRecord record;
  testing::run_loop(evo, kick, 1 + 4 * 2 + 1, 9, record);  // expert, two batches of 4, one of the third
  ASSERT_EQ(record.xs.size(), 10u);
  for (std::size_t i = 0; i < record.xs.size(); ++i) EXPECT_EQ(record.verdicts[i].id, i);
  const auto& gen = dynamic_cast<const UniformGenerator&>(evo.generator());
  EXPECT_EQ(gen.trials_told(), 8 * 3);  // two whole batches told, the third not yet
}

TEST(Evolution, AnytimeBudgetIsMaxEvaluations) {
  Evolution evo = uniform_evolution(2, 1, 5);
  const testing::SyntheticKick kick;
  testing::LoopRecord record;
  testing::run_loop(evo, kick, 100, 1, record);
  EXPECT_EQ(record.xs.size(), 5u);
  EXPECT_TRUE(evo.done());
  EXPECT_TRUE(evo.ask().empty());
  Evolution unlimited = uniform_evolution(2, 1, 0);
  testing::LoopRecord more;
  testing::run_loop(unlimited, kick, 50, 1, more);
  EXPECT_EQ(more.xs.size(), 50u);
  EXPECT_FALSE(unlimited.done());
}

TEST(Evolution, AskTellContractErrors) {
  Evolution evo = uniform_evolution(2, 1);
  EXPECT_THROW(evo.tell({}), OptError);  // tell before ask
  Candidate c = evo.ask()[0];
  EXPECT_THROW(evo.ask(), OptError);                                // ask twice
  EXPECT_THROW(evo.save(), OptError);                               // state between ask and tell
  EXPECT_THROW(evo.tell({}), OptError);                             // no evaluation
  Candidate other = c;
  other.id += 1;
  EXPECT_THROW(evo.tell({evaluated(other, {{1, true}, {1, true}})}), OptError);  // not the one asked
  EXPECT_THROW(evo.tell({evaluated(c, {{1, true}})}), OptError);                // k = 2 outcomes needed
  EXPECT_NO_THROW(evo.tell({evaluated(c, {{1, true}, {1, true}})}));
  // A generator that asks for another k than the evolution's is refused.
  Evolution mismatched(space(), {}, 2, std::make_unique<UniformGenerator>(space(), 3, 1, 1));
  Candidate e = mismatched.ask()[0];
  mismatched.tell({evaluated(e, {{1, true}, {1, true}})});
  EXPECT_THROW(mismatched.ask(), OptError);
  EXPECT_THROW(Evolution(space(), {}, 0, std::make_unique<UniformGenerator>(space(), 0, 1, 1)), OptError);
}

toml::table parse(const std::string& text) { return toml::parse(text); }

TEST(EvolutionSettings, DefaultsAreThePapersAndEveryKeyIsRead) {
  const EvolutionSettings d = EvolutionSettings::from_toml({}, "t.toml");
  EXPECT_EQ(d.pick_out.alpha, 3.0);
  EXPECT_EQ(d.pick_out.beta, 1.0);
  EXPECT_EQ(d.pick_out.gamma, 0.7);
  EXPECT_EQ(d.pick_out.success_rate, 0.75);
  EXPECT_EQ(d.max_evaluations, 1000);
  EXPECT_EQ(d.generator, "clop");
  const EvolutionSettings s = EvolutionSettings::from_toml(
      parse("alpha = 2\nbeta = 0.5\ngamma = 0.9\nsuccess_rate = 1.0\nmax_evaluations = 20\ngenerator = \"clop\"\n"
            "[generator_settings]\nH = 2.0\n"),
      "t.toml");
  EXPECT_EQ(s.pick_out.alpha, 2.0);
  EXPECT_EQ(s.pick_out.beta, 0.5);
  EXPECT_EQ(s.pick_out.gamma, 0.9);
  EXPECT_EQ(s.pick_out.success_rate, 1.0);
  EXPECT_EQ(s.max_evaluations, 20);
  EXPECT_EQ(s.generator_settings["H"].value<double>(), 2.0);
}

void expect_error(const std::string& text, const std::string& needle) {
  try {
    EvolutionSettings::from_toml(parse(text), "tasks/kick.toml");
    ADD_FAILURE() << "no error for " << text;
  } catch (const OptError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tasks/kick.toml:"), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(EvolutionSettings, BadKeysAndValuesNameTheOriginLineAndKey) {
  expect_error("alpha = 3\nsucess_rate = 0.5\n", "tasks/kick.toml:2: optimizer_settings.evolution.sucess_rate");
  expect_error("alpha = \"three\"\n", "evolution.alpha must be a finite number");
  expect_error("gamma = -0.1\n", "evolution.gamma must be >= 0");
  expect_error("success_rate = 0.0\n", "success_rate must be in (0, 1]");
  expect_error("success_rate = 1.5\n", "success_rate must be in (0, 1]");
  expect_error("max_evaluations = 2.5\n", "max_evaluations must be a whole number");
  expect_error("max_evaluations = -1\n", "max_evaluations must be a whole number");
  expect_error("generator = \"cmaes\"\n", "unknown generator 'cmaes'");
  expect_error("generator_settings = 3\n", "generator_settings must be a table");
  // The generator's (CLOP's) own keys are checked with the settings, naming their line.
  expect_error("alpha = 3\n[generator_settings]\nH = -1.0\n", "clop");
  expect_error("alpha = 3\n[generator_settings]\noutcome = \"wins\"\n", "tasks/kick.toml:3: clop setting 'outcome'");
}

TEST(EvolutionSettings, TheDefaultGeneratorIsClopWithRealOutcomesAndItsSettingsAreChecked) {
  const Evolution evo(space(), EvolutionSettings::from_toml(parse("[generator_settings]\nH = 2.0\n"), "t.toml"), 3, 1);
  EXPECT_EQ(evo.generator().name(), "clop");
  EXPECT_THROW(Evolution(space(), EvolutionSettings::from_toml(parse("[generator_settings]\nHH = 2.0\n"), "t.toml"),
                         3, 1),
               OptError);
}

}  // namespace
}  // namespace kicklab::opt
