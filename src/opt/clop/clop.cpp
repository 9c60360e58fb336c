#include "opt/clop/clop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace kicklab::opt {

namespace {

constexpr int kStateVersion = 1;
// A regression maximum counts as "weight 1" (CMERegressionMAPMax) when its log weight is 0 up to rounding.
constexpr double kFullLogWeight = -1e-12;

clop::Regression make_regression(const ClopSettings& s, std::size_t dimensions) {
  clop::RegressionSettings r;
  r.outcome = s.outcome == ClopSettings::Outcome::Real ? clop::OutcomeKind::Real : clop::OutcomeKind::WinLoss;
  r.height = s.height;
  r.draw_rating = s.draw_elo * std::log(10.0) / 400.0;
  r.prior_strength = s.prior_strength;
  r.max_iterations = s.max_weight_iterations;
  return clop::Regression(clop::QuadraticBasis(dimensions, s.correlations), r);
}

bool inside_cube(const std::vector<double>& u) {
  return std::all_of(u.begin(), u.end(), [](double v) { return v >= -1.0 && v <= 1.0; });
}

}  // namespace

Clop::Clop(const SearchSpace& space, ClopSettings settings, int trials, std::uint64_t seed)
    : space_(space),
      settings_(settings),
      trials_(trials),
      rng_(seed),
      regression_(make_regression(settings, space.size())) {
  settings_.validate("clop");
  if (space_.size() == 0) throw OptError("clop: empty search space");
  if (trials_ < 1) throw OptError("clop: trials per candidate must be >= 1");
}

double Clop::uniform01() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

std::vector<double> Clop::draw_sample() {
  const std::size_t d = space_.size();
  const std::vector<clop::WeightTerm>& terms = regression_.terms();
  if (terms.empty() || chain_.size() != d) {
    // w = 1 everywhere: the chain's stationary law is uniform, so draw it directly.
    std::vector<double> u(d);
    for (double& v : u) v = 2.0 * uniform01() - 1.0;
    chain_ = u;
    if (terms.empty()) return u;
  }
  const std::vector<clop::QuadraticForm>& forms = regression_.forms();
  std::vector<double> x = chain_;
  std::vector<double> q(terms.size()), proposed(terms.size());
  for (std::size_t j = 0; j < terms.size(); ++j) q[j] = forms[j].value(x);
  double lw = clop::log_weight(terms, q);
  const long steps = static_cast<long>(settings_.gibbs_steps_per_dim) * static_cast<long>(d);
  for (long s = 0; s < steps; ++s) {
    const std::size_t i = std::min(d - 1, static_cast<std::size_t>(uniform01() * static_cast<double>(d)));
    const double v = 2.0 * uniform01() - 1.0;
    for (std::size_t j = 0; j < terms.size(); ++j) proposed[j] = q[j] + forms[j].change(x, i, v);
    const double lw_new = clop::log_weight(terms, proposed);
    if (lw_new >= lw || uniform01() < std::exp(lw_new - lw)) {
      x[i] = v;
      q.swap(proposed);
      lw = lw_new;
    }
  }
  chain_ = x;
  return x;
}

std::vector<Candidate> Clop::ask() {
  if (awaiting_tell_) throw OptError("clop: ask() called twice without tell()");
  if (done()) return {};
  std::int64_t count = settings_.batch;
  if (settings_.max_evaluations > 0) count = std::min(count, settings_.max_evaluations - evaluations_);
  std::vector<Candidate> out;
  for (std::int64_t c = 0; c < count; ++c) {
    Candidate cand;
    cand.id = next_id_++;
    cand.trials = trials_;
    std::vector<double> u;
    if (!initial_asked_) {
      initial_asked_ = true;
      cand.x = space_.initial();
      u = space_.to_unit(cand.x);
      chain_ = u;
    } else {
      u = draw_sample();
      cand.x = space_.clip(space_.from_unit(u));
    }
    pending_.push_back({cand.id, std::move(u)});
    out.push_back(std::move(cand));
  }
  awaiting_tell_ = true;
  return out;
}

std::vector<Verdict> Clop::tell(const std::vector<Evaluation>& results) {
  if (!awaiting_tell_) throw OptError("clop: tell() without a pending ask()");
  if (results.size() != pending_.size()) {
    throw OptError("clop: tell() got " + std::to_string(results.size()) + " evaluations for " +
                   std::to_string(pending_.size()) + " candidates");
  }
  // Check everything before changing any state, and take the results in the order they were asked, so
  // that the state does not depend on which worker finished first.
  std::vector<const Evaluation*> ordered(pending_.size(), nullptr);
  const bool win_loss = settings_.outcome == ClopSettings::Outcome::WinLoss;
  for (const Evaluation& e : results) {
    const auto it = std::find_if(pending_.begin(), pending_.end(),
                                 [&](const Pending& p) { return p.id == e.candidate.id; });
    if (it == pending_.end()) throw OptError("clop: tell() of unknown candidate " + std::to_string(e.candidate.id));
    const auto index = static_cast<std::size_t>(it - pending_.begin());
    if (ordered[index]) throw OptError("clop: candidate " + std::to_string(e.candidate.id) + " told twice");
    if (static_cast<int>(e.outcomes.size()) != trials_) {
      throw OptError("clop: candidate " + std::to_string(e.candidate.id) + " has " +
                     std::to_string(e.outcomes.size()) + " outcomes, expected " + std::to_string(trials_));
    }
    for (const TrialOutcome& o : e.outcomes) {
      if (win_loss && o.value != 0.0 && o.value != 0.5 && o.value != 1.0) {
        throw OptError("clop: win_loss outcome " + std::to_string(o.value) +
                       " (candidate " + std::to_string(e.candidate.id) + ") is not 1 (win), 0 (loss) or 0.5 (draw)");
      }
      if (!std::isfinite(o.value)) {
        throw OptError("clop: outcome of candidate " + std::to_string(e.candidate.id) + " is not finite");
      }
    }
    ordered[index] = &e;
  }

  bool refresh = false;
  for (std::size_t k = 0; k < pending_.size(); ++k) {
    clop::SamplePoint point;
    point.u = pending_[k].u;
    for (const TrialOutcome& o : ordered[k]->outcomes) {
      ++point.n;
      if (win_loss) {
        if (o.value == 1.0) ++point.wins;
        if (o.value == 0.0) ++point.losses;
        if (o.value == 0.5) ++point.draws;
      } else {  // Welford's running mean and squared deviations
        const double delta = o.value - point.mean;
        point.mean += delta / point.n;
        point.m2 += delta * (o.value - point.mean);
      }
      if (refresh_counter_ == next_refresh_) {
        refresh = true;
        next_refresh_ += 1 + static_cast<std::int64_t>(std::floor(settings_.refresh_rate * static_cast<double>(next_refresh_)));
      }
      ++refresh_counter_;
    }
    regression_.add(std::move(point));
  }
  evaluations_ += static_cast<std::int64_t>(pending_.size());
  if (refresh) regression_.localize();

  std::vector<Verdict> verdicts;
  nlohmann::json mean = nullptr;
  if (!regression_.terms().empty()) mean = regression_.terms().back().mean;
  for (const Evaluation& e : results) {
    const auto it = std::find_if(pending_.begin(), pending_.end(),
                                 [&](const Pending& p) { return p.id == e.candidate.id; });
    Verdict v;
    v.id = e.candidate.id;
    v.fitness = mean_value(e.outcomes);
    v.info = {{"weight", regression_.weight_at(it->u)},
              {"mean", mean},
              {"samples", regression_.trials()}};
    verdicts.push_back(std::move(v));
  }
  pending_.clear();
  awaiting_tell_ = false;
  return verdicts;
}

bool Clop::done() const { return settings_.max_evaluations > 0 && evaluations_ >= settings_.max_evaluations; }

std::vector<double> Clop::sample_mean_unit() const {
  if (auto mean = regression_.weighted_mean()) return *mean;
  return space_.to_unit(space_.initial());
}

std::optional<std::vector<double>> Clop::regression_max_unit() const {
  if (regression_.forms().empty()) return std::nullopt;
  auto top = regression_.forms().back().argmax();
  if (!top || !inside_cube(*top) || regression_.log_weight_at(*top) < kFullLogWeight) return std::nullopt;
  return top;
}

std::vector<double> Clop::best_unit() const {
  if (settings_.estimator == ClopSettings::Estimator::RegressionMax) {
    if (auto top = regression_max_unit()) return *top;
  }
  return sample_mean_unit();
}

std::vector<double> Clop::best() const {
  if (regression_.points().empty()) return space_.initial();
  return space_.clip(space_.from_unit(best_unit()));
}

double Clop::best_fitness() const {
  if (regression_.trials() == 0) return -std::numeric_limits<double>::infinity();
  return regression_.predicted_outcome(best_unit());
}

nlohmann::json Clop::save() const {
  if (awaiting_tell_) throw OptError("clop: save() between ask() and tell() (the state is valid after a tell)");
  nlohmann::json j;
  j["optimizer"] = "clop";
  j["version"] = kStateVersion;
  nlohmann::json space = nlohmann::json::array();
  for (const Parameter& p : space_.parameters()) {
    space.push_back({{"name", p.name}, {"min", p.min}, {"max", p.max}, {"initial", p.initial}});
  }
  j["space"] = space;
  j["settings"] = settings_.to_json();
  j["trials"] = trials_;
  std::ostringstream rng;
  rng << rng_;
  j["rng"] = rng.str();
  j["chain"] = chain_;
  j["initial_asked"] = initial_asked_;
  j["next_id"] = next_id_;
  j["evaluations"] = evaluations_;
  j["refresh_counter"] = refresh_counter_;
  j["next_refresh"] = next_refresh_;
  nlohmann::json points = nlohmann::json::array();
  for (const clop::SamplePoint& p : regression_.points()) {
    points.push_back({{"u", p.u},
                      {"n", p.n},
                      {"wins", p.wins},
                      {"losses", p.losses},
                      {"draws", p.draws},
                      {"mean", p.mean},
                      {"m2", p.m2},
                      {"weight", p.weight}});
  }
  j["points"] = points;
  nlohmann::json terms = nlohmann::json::array();
  for (const clop::WeightTerm& t : regression_.terms()) {
    terms.push_back({{"theta", std::vector<double>(t.theta.data(), t.theta.data() + t.theta.size())},
                     {"mean", t.mean},
                     {"radius", t.radius}});
  }
  j["terms"] = terms;
  return j;
}

void Clop::restore(const nlohmann::json& state) {
  try {
    if (state.at("optimizer").get<std::string>() != "clop") {
      throw OptError("state: optimizer '" + state.at("optimizer").get<std::string>() + "' is not clop");
    }
    if (state.at("version").get<int>() != kStateVersion) throw OptError("state: unknown clop state version");
    const nlohmann::json& space = state.at("space");
    if (space.size() != space_.size()) throw OptError("state: clop state of a different search space");
    for (std::size_t i = 0; i < space_.size(); ++i) {
      const Parameter& p = space_[i];
      if (space[i].at("name").get<std::string>() != p.name || space[i].at("min").get<double>() != p.min ||
          space[i].at("max").get<double>() != p.max || space[i].at("initial").get<double>() != p.initial) {
        throw OptError("state: clop state of a different search space (parameter '" + p.name + "')");
      }
    }
    const ClopSettings settings = ClopSettings::from_json(state.at("settings"), "state");
    const int trials = state.at("trials").get<int>();
    if (trials < 1) throw OptError("state: clop trials must be >= 1");
    std::mt19937_64 rng;
    std::istringstream rng_text(state.at("rng").get<std::string>());
    rng_text >> rng;
    if (rng_text.fail()) throw OptError("state: bad clop generator state");

    const std::size_t d = space_.size();
    clop::Regression regression = make_regression(settings, d);
    std::vector<clop::SamplePoint> points;
    for (const nlohmann::json& p : state.at("points")) {
      clop::SamplePoint s;
      s.u = p.at("u").get<std::vector<double>>();
      s.n = p.at("n").get<int>();
      s.wins = p.at("wins").get<int>();
      s.losses = p.at("losses").get<int>();
      s.draws = p.at("draws").get<int>();
      s.mean = p.at("mean").get<double>();
      s.m2 = p.at("m2").get<double>();
      s.weight = p.at("weight").get<double>();
      if (s.u.size() != d || s.n < 1) throw OptError("state: bad clop sample point");
      points.push_back(std::move(s));
    }
    std::vector<clop::WeightTerm> terms;
    for (const nlohmann::json& t : state.at("terms")) {
      const std::vector<double> theta = t.at("theta").get<std::vector<double>>();
      if (theta.size() != regression.basis().size()) throw OptError("state: bad clop weighting term");
      clop::WeightTerm term;
      term.theta = Eigen::Map<const Eigen::VectorXd>(theta.data(), static_cast<Eigen::Index>(theta.size()));
      term.mean = t.at("mean").get<double>();
      term.radius = t.at("radius").get<double>();
      terms.push_back(std::move(term));
    }
    std::vector<double> chain = state.at("chain").get<std::vector<double>>();
    if (!chain.empty() && chain.size() != d) throw OptError("state: bad clop sampler state");
    regression.restore(std::move(points), std::move(terms));

    settings_ = settings;
    trials_ = trials;
    rng_ = rng;
    regression_ = std::move(regression);
    chain_ = std::move(chain);
    initial_asked_ = state.at("initial_asked").get<bool>();
    next_id_ = state.at("next_id").get<std::uint64_t>();
    evaluations_ = state.at("evaluations").get<std::int64_t>();
    refresh_counter_ = state.at("refresh_counter").get<std::int64_t>();
    next_refresh_ = state.at("next_refresh").get<std::int64_t>();
    pending_.clear();
    awaiting_tell_ = false;
  } catch (const nlohmann::json::exception& e) {
    throw OptError(std::string("state: bad clop state: ") + e.what());
  }
}

}  // namespace kicklab::opt
