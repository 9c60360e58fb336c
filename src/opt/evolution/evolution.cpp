#include "opt/evolution/evolution.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "opt/clop/clop.hpp"

namespace kicklab::opt {

namespace {

using json = nlohmann::json;

double setting_number(const toml::node& node, const std::string& where) {
  if (node.is_number()) {
    const double v = *node.value<double>();
    if (std::isfinite(v)) return v;
  }
  throw OptError(where + " must be a finite number");
}

// "origin:line: optimizer_settings.evolution.key" (no line for a table built in code or copied: toml++
// copies carry no source).
std::string key_where(const std::string& origin, const toml::node& node, const std::string& key) {
  const auto line = node.source().begin.line;
  return origin + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": optimizer_settings.evolution." + key;
}

json nu_json(const Nu& nu) { return json{{"s", nu.s}, {"m", nu.m}, {"sigma", nu.sigma}}; }

Nu nu_from_json(const json& j) { return Nu{j.at("s").get<double>(), j.at("m").get<double>(), j.at("sigma").get<double>()}; }

json candidate_json(const Candidate& c) { return json{{"id", c.id}, {"x", c.x}, {"trials", c.trials}}; }

Candidate candidate_from_json(const json& j) {
  Candidate c;
  c.id = j.at("id").get<std::uint64_t>();
  c.x = j.at("x").get<std::vector<double>>();
  c.trials = j.at("trials").get<int>();
  return c;
}

json evaluation_json(const Evaluation& e) {
  json outcomes = json::array();
  for (const TrialOutcome& o : e.outcomes) outcomes.push_back(json{{"value", o.value}, {"success", o.success}});
  return json{{"candidate", candidate_json(e.candidate)}, {"outcomes", outcomes}};
}

Evaluation evaluation_from_json(const json& j) {
  Evaluation e;
  e.candidate = candidate_from_json(j.at("candidate"));
  for (const json& o : j.at("outcomes")) e.outcomes.push_back({o.at("value").get<double>(), o.at("success").get<bool>()});
  return e;
}

json space_json(const SearchSpace& space) {
  json out = json::array();
  for (const Parameter& p : space.parameters()) out.push_back(json{{"name", p.name}, {"min", p.min}, {"max", p.max}});
  return out;
}

}  // namespace

EvolutionSettings EvolutionSettings::from_toml(const toml::table& table, const std::string& origin) {
  EvolutionSettings s;
  const toml::table* generator_table = nullptr;
  for (const auto& [key_view, node] : table) {
    const std::string key(key_view.str());
    const std::string where = key_where(origin, node, key);
    if (key == "alpha" || key == "beta" || key == "gamma") {
      const double v = setting_number(node, where);
      if (v < 0) throw OptError(where + " must be >= 0");
      (key == "alpha" ? s.pick_out.alpha : key == "beta" ? s.pick_out.beta : s.pick_out.gamma) = v;
    } else if (key == "success_rate") {
      const double v = setting_number(node, where);
      // 0 would let a candidate without any successful trial (m = 0 by definition) be compared on m.
      if (!(v > 0.0 && v <= 1.0)) throw OptError(where + " must be in (0, 1]");
      s.pick_out.success_rate = v;
    } else if (key == "max_evaluations") {
      const auto v = node.value<std::int64_t>();
      if (!node.is_integer() || !v || *v < 0) throw OptError(where + " must be a whole number >= 0 (0: no limit)");
      s.max_evaluations = static_cast<long>(*v);
    } else if (key == "generator") {
      if (!node.is_string()) throw OptError(where + " must be a string");
      s.generator = *node.value<std::string>();
      if (s.generator != "clop") throw OptError(where + ": unknown generator '" + s.generator + "' (clop)");
    } else if (key == "generator_settings") {
      if (!node.is_table()) throw OptError(where + " must be a table");
      s.generator_settings = *node.as_table();
      generator_table = node.as_table();
    } else {
      throw OptError(where + ": unknown key (alpha, beta, gamma, success_rate, max_evaluations, generator, "
                             "generator_settings)");
    }
  }
  // The generator's settings are checked here, where the table still has its lines (a toml++ copy, as
  // EvolutionSettings keeps, has none).
  if (generator_table && s.generator == "clop") {
    (void)ClopSettings::from_toml(*generator_table, origin);
  }
  return s;
}

std::unique_ptr<Optimizer> make_evolution_generator(const std::string& name, const SearchSpace& space,
                                                    const toml::table& settings, int trials,
                                                    std::uint64_t seed, const std::string& origin) {
  if (name == "clop") {
    ClopSettings clop = ClopSettings::from_toml(settings, origin);
    // The paper's CLOP learns kick distances: real-valued outcomes unless the settings say otherwise.
    if (!settings.contains("outcome")) clop.outcome = ClopSettings::Outcome::Real;
    return std::make_unique<Clop>(space, clop, trials, seed);
  }
  throw OptError(origin + ": unknown evolution generator '" + name + "' (clop)");
}

Evolution::Evolution(const SearchSpace& space, const EvolutionSettings& settings, int trials, std::uint64_t seed,
                     const std::string& origin)
    : Evolution(space, settings, trials,
                make_evolution_generator(settings.generator, space, settings.generator_settings, trials, seed,
                                         origin)) {}

Evolution::Evolution(const SearchSpace& space, const EvolutionSettings& settings, int trials,
                     std::unique_ptr<Optimizer> generator)
    : space_(space), settings_(settings), trials_(trials), generator_(std::move(generator)) {
  if (trials_ < 1) throw OptError("evolution: trials (k) must be >= 1");
  if (!generator_) throw OptError("evolution: no generator");
  if (space_.size() == 0) throw OptError("evolution: an empty search space");
  best_x_ = space_.initial();
}

bool Evolution::done() const {
  if (generator_exhausted_) return true;
  return settings_.max_evaluations > 0 && evaluations_ >= settings_.max_evaluations;
}

Candidate Evolution::next_from_generator() {
  if (served_ == batch_.size()) {
    generator_before_batch_ = generator_->save();
    batch_ = generator_->ask();
    served_ = 0;
    batch_results_.clear();
    if (batch_.empty()) {
      generator_exhausted_ = true;
      return {};
    }
    for (const Candidate& c : batch_) {
      if (c.trials != trials_) {
        throw OptError("evolution: the generator '" + std::string(generator_->name()) + "' asked for " +
                       std::to_string(c.trials) + " trials, the evolution runs k = " + std::to_string(trials_));
      }
    }
  }
  Candidate c;
  c.id = next_id_++;
  c.x = batch_[served_].x;
  c.trials = trials_;
  return c;
}

std::vector<Candidate> Evolution::ask() {
  if (outstanding_) throw OptError("evolution: ask() twice without tell()");
  if (done()) return {};
  Outstanding out;
  if (!best_nu_) {
    out.expert = true;  // Alg. 1 line 1: nu' <- expertKnowledge, measured like any candidate
    out.candidate.id = next_id_++;
    out.candidate.x = space_.initial();
    out.candidate.trials = trials_;
  } else {
    out.candidate = next_from_generator();
    if (generator_exhausted_) return {};
  }
  outstanding_ = out;
  return {out.candidate};
}

std::vector<Verdict> Evolution::tell(const std::vector<Evaluation>& results) {
  if (!outstanding_) throw OptError("evolution: tell() without ask()");
  if (results.size() != 1) {
    throw OptError("evolution: tell() needs exactly the one evaluation asked, got " + std::to_string(results.size()));
  }
  const Evaluation& e = results.front();
  if (e.candidate.id != outstanding_->candidate.id) {
    throw OptError("evolution: tell() of candidate " + std::to_string(e.candidate.id) + ", asked " +
                   std::to_string(outstanding_->candidate.id));
  }
  if (e.outcomes.size() != static_cast<std::size_t>(trials_)) {
    throw OptError("evolution: candidate " + std::to_string(e.candidate.id) + " has " +
                   std::to_string(e.outcomes.size()) + " trial outcomes, k = " + std::to_string(trials_));
  }
  const Nu nu = nu_from(e.outcomes);
  const bool expert = outstanding_->expert;
  const std::vector<double> x = outstanding_->candidate.x;

  Verdict v;
  v.id = e.candidate.id;
  v.fitness = nu.m;
  v.info["nu"] = nu_json(nu);
  Label label = Label::Best;
  if (expert) {
    v.info["expert"] = true;
  } else {
    label = pick_out(nu, *best_nu_, settings_.pick_out);
    v.info["against_nu"] = nu_json(*best_nu_);
    // H: the generator learns every trial of its candidate; told once its whole ask() is evaluated.
    batch_results_.push_back(Evaluation{batch_[served_], e.outcomes});
    ++served_;
  }
  if (label == Label::Best) {
    best_nu_ = nu;
    best_x_ = x;
  }
  v.info["label"] = std::string(label_name(label));
  v.info["best_nu"] = nu_json(*best_nu_);
  outstanding_.reset();
  ++evaluations_;
  if (!expert && served_ == batch_.size()) {
    generator_->tell(batch_results_);
    batch_.clear();
    batch_results_.clear();
    served_ = 0;
  }
  return {v};
}

std::vector<double> Evolution::best() const { return best_x_; }

double Evolution::best_fitness() const {
  return best_nu_ ? best_nu_->m : -std::numeric_limits<double>::infinity();
}

nlohmann::json Evolution::save() const {
  if (outstanding_) throw OptError("evolution: save() between ask() and tell()");
  json s;
  s["optimizer"] = "evolution";
  s["space"] = space_json(space_);
  s["trials"] = trials_;
  s["settings"] = {{"alpha", settings_.pick_out.alpha},
                   {"beta", settings_.pick_out.beta},
                   {"gamma", settings_.pick_out.gamma},
                   {"success_rate", settings_.pick_out.success_rate},
                   {"max_evaluations", settings_.max_evaluations}};
  s["generator_name"] = std::string(generator_->name());
  s["next_id"] = next_id_;
  s["evaluations"] = evaluations_;
  s["best_x"] = best_x_;
  s["best_nu"] = best_nu_ ? nu_json(*best_nu_) : json(nullptr);
  s["generator_exhausted"] = generator_exhausted_;
  const bool mid_batch = served_ < batch_.size();
  s["mid_batch"] = mid_batch;
  if (mid_batch) {
    // The generator is between its ask() and tell(), where its own save() is not valid: keep its state
    // before that ask and what was evaluated of the batch since.
    s["generator"] = generator_before_batch_;
    json batch = json::array();
    for (const Candidate& c : batch_) batch.push_back(candidate_json(c));
    json done = json::array();
    for (const Evaluation& e : batch_results_) done.push_back(evaluation_json(e));
    s["batch"] = batch;
    s["batch_results"] = done;
  } else {
    s["generator"] = generator_->save();
  }
  return s;
}

void Evolution::restore(const nlohmann::json& state) {
  // Everything is read and checked before anything changes, so a refused state leaves this evolution as
  // it was (up to the generator's own restore, last).
  try {
    if (!state.is_object() || state.value("optimizer", "") != "evolution") {
      throw OptError("state: not an evolution state");
    }
    if (state.at("space") != space_json(space_)) throw OptError("state: an evolution of another search space");
    if (state.at("trials").get<int>() != trials_) throw OptError("state: an evolution with another k (trials)");
    if (state.at("generator_name").get<std::string>() != generator_->name()) {
      throw OptError("state: an evolution generating with '" + state.at("generator_name").get<std::string>() +
                     "', this one with '" + std::string(generator_->name()) + "'");
    }
    EvolutionSettings settings = settings_;
    const json& st = state.at("settings");
    settings.pick_out.alpha = st.at("alpha").get<double>();
    settings.pick_out.beta = st.at("beta").get<double>();
    settings.pick_out.gamma = st.at("gamma").get<double>();
    settings.pick_out.success_rate = st.at("success_rate").get<double>();
    settings.max_evaluations = st.at("max_evaluations").get<long>();
    const auto next_id = state.at("next_id").get<std::uint64_t>();
    const auto evaluations = state.at("evaluations").get<long>();
    std::vector<double> best_x = state.at("best_x").get<std::vector<double>>();
    if (best_x.size() != space_.size()) throw OptError("state: best_x of the wrong dimension");
    std::optional<Nu> best_nu;
    if (!state.at("best_nu").is_null()) best_nu = nu_from_json(state.at("best_nu"));
    const bool exhausted = state.at("generator_exhausted").get<bool>();
    const bool mid_batch = state.at("mid_batch").get<bool>();
    std::vector<Candidate> batch;
    std::vector<Evaluation> batch_results;
    if (mid_batch) {
      for (const json& c : state.at("batch")) batch.push_back(candidate_from_json(c));
      for (const json& e : state.at("batch_results")) batch_results.push_back(evaluation_from_json(e));
      if (batch_results.size() >= batch.size()) throw OptError("state: a finished batch marked in progress");
    }
    const json& generator_state = state.at("generator");

    generator_->restore(generator_state);
    if (mid_batch) {
      // Reasked from the same state, the generator must give the saved batch again (it is deterministic).
      const std::vector<Candidate> again = generator_->ask();
      bool same = again.size() == batch.size();
      for (std::size_t i = 0; same && i < batch.size(); ++i) {
        same = again[i].id == batch[i].id && again[i].x == batch[i].x && again[i].trials == batch[i].trials;
      }
      if (!same) throw OptError("state: the generator does not ask its saved batch again");
      generator_before_batch_ = generator_state;
    } else {
      generator_before_batch_ = json();
    }
    settings_ = std::move(settings);
    next_id_ = next_id;
    evaluations_ = evaluations;
    best_x_ = std::move(best_x);
    best_nu_ = best_nu;
    generator_exhausted_ = exhausted;
    served_ = batch_results.size();
    batch_ = std::move(batch);
    batch_results_ = std::move(batch_results);
    outstanding_.reset();
  } catch (const json::exception& e) {
    throw OptError(std::string("state: a malformed evolution state (") + e.what() + ")");
  }
}

}  // namespace kicklab::opt
