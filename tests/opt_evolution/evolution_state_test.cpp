// Checkpoints: restore(save()) continues exactly (CLOP's state and nu' included), through JSON text as a
// checkpoint file holds it, also in the middle of a generator batch; foreign states are refused.
#include <gtest/gtest.h>

#include "opt/clop/clop.hpp"
#include "synthetic_kick.hpp"
#include "uniform_generator.hpp"

namespace kicklab::opt {
namespace {

using testing::LoopRecord;
using testing::SyntheticKick;
using testing::UniformGenerator;

nlohmann::json through_text(const nlohmann::json& state) { return nlohmann::json::parse(state.dump()); }

void expect_same(const LoopRecord& a, const LoopRecord& b) {
  ASSERT_EQ(a.xs.size(), b.xs.size());
  for (std::size_t i = 0; i < a.xs.size(); ++i) {
    EXPECT_EQ(a.xs[i], b.xs[i]) << "step " << i;  // bit for bit
    EXPECT_EQ(a.verdicts[i].id, b.verdicts[i].id);
    EXPECT_EQ(a.verdicts[i].info, b.verdicts[i].info) << "step " << i;
  }
}

TEST(EvolutionState, RestoreOfSaveContinuesIdenticallyWithClop) {
  const SyntheticKick kick;
  const std::uint64_t seed = 21;
  Evolution original(kick.space, {}, 4, seed);
  LoopRecord before;
  testing::run_loop(original, kick, 40, seed, before);
  const nlohmann::json saved = original.save();
  EXPECT_EQ(saved.at("best_nu").at("m"), original.best_nu()->m);

  // A fresh evolution built as the run would build it (another seed even: the state carries CLOP's RNG).
  Evolution resumed(kick.space, {}, 4, seed + 1000);
  resumed.restore(through_text(saved));
  EXPECT_EQ(resumed.best(), original.best());
  EXPECT_EQ(resumed.best_fitness(), original.best_fitness());
  EXPECT_EQ(resumed.evaluations(), 40);
  EXPECT_EQ(resumed.save().dump(), saved.dump());  // doubles survive the text exactly

  LoopRecord a, b;
  testing::run_loop(original, kick, 60, seed, a);
  testing::run_loop(resumed, kick, 60, seed, b);
  expect_same(a, b);
  EXPECT_EQ(original.save().dump(), resumed.save().dump());
  int best_after = 0;
  for (const Verdict& v : a.verdicts) best_after += v.info.at("label") == "BEST";
  std::printf("BEST steps after the checkpoint: %d of 60\n", best_after);
}

TEST(EvolutionState, RestoreInTheMiddleOfAGeneratorBatch) {
  const SyntheticKick kick;
  auto make = [&] {
    return Evolution(kick.space, {}, 3, std::make_unique<UniformGenerator>(kick.space, 3, 4, 77));
  };
  Evolution original = make();
  LoopRecord before;
  testing::run_loop(original, kick, 1 + 4 + 2, 5, before);  // two of the second batch's four served
  const nlohmann::json saved = original.save();
  EXPECT_EQ(saved.at("mid_batch"), true);
  Evolution resumed = make();
  resumed.restore(through_text(saved));
  EXPECT_EQ(resumed.save().dump(), saved.dump());
  LoopRecord a, b;
  testing::run_loop(original, kick, 10, 5, a);
  testing::run_loop(resumed, kick, 10, 5, b);
  expect_same(a, b);
  EXPECT_EQ(dynamic_cast<const UniformGenerator&>(original.generator()).trials_told(),
            dynamic_cast<const UniformGenerator&>(resumed.generator()).trials_told());
  EXPECT_EQ(dynamic_cast<const UniformGenerator&>(resumed.generator()).trials_told(), 16 * 3);
}

TEST(EvolutionState, RestoreInTheMiddleOfAClopBatch) {
  const SyntheticKick kick;
  const toml::table settings = toml::parse("[generator_settings]\nbatch = 3\n");
  auto make = [&] { return Evolution(kick.space, EvolutionSettings::from_toml(settings, "t.toml"), 4, 8); };
  Evolution original = make();
  LoopRecord before;
  testing::run_loop(original, kick, 1 + 3 * 10 + 1, 8, before);  // after the first refits, mid-batch
  const nlohmann::json saved = original.save();
  ASSERT_EQ(saved.at("mid_batch"), true);
  Evolution resumed = make();
  resumed.restore(through_text(saved));
  LoopRecord a, b;
  testing::run_loop(original, kick, 20, 8, a);
  testing::run_loop(resumed, kick, 20, 8, b);
  expect_same(a, b);
  EXPECT_EQ(original.save().dump(), resumed.save().dump());
}

TEST(EvolutionState, BeforeAnyStep) {
  const SyntheticKick kick;
  Evolution fresh(kick.space, {}, 2, 4);
  Evolution other(kick.space, {}, 2, 99);
  other.restore(through_text(fresh.save()));
  EXPECT_FALSE(other.best_nu().has_value());
  LoopRecord a, b;
  testing::run_loop(fresh, kick, 5, 4, a);
  testing::run_loop(other, kick, 5, 4, b);
  expect_same(a, b);
}

TEST(EvolutionState, ForeignStatesAreRefused) {
  const SyntheticKick kick;
  Evolution evo(kick.space, {}, 4, 1);
  const nlohmann::json good = evo.save();
  Clop clop(kick.space, {}, 4, 1);
  EXPECT_THROW(evo.restore(clop.save()), OptError);
  EXPECT_THROW(evo.restore(nlohmann::json::array()), OptError);
  Evolution other_k(kick.space, {}, 3, 1);
  EXPECT_THROW(other_k.restore(good), OptError);
  Evolution other_space(SearchSpace({{"x_toe", 0.0, 0.3, 0.1}, {"z_toe", 0.001, 0.1, 0.05}}), {}, 4, 1);
  EXPECT_THROW(other_space.restore(good), OptError);
  Evolution other_generator(kick.space, {}, 4, std::make_unique<UniformGenerator>(kick.space, 4, 1, 1));
  EXPECT_THROW(other_generator.restore(good), OptError);
  nlohmann::json broken = good;
  broken.erase("best_x");
  EXPECT_THROW(evo.restore(broken), OptError);
  broken = good;
  broken["best_x"] = {0.1};
  EXPECT_THROW(evo.restore(broken), OptError);
  EXPECT_EQ(evo.save().dump(), good.dump());  // refused states changed nothing
}

}  // namespace
}  // namespace kicklab::opt
