// CmaEs::save/restore: the whole state as JSON. Doubles are written with 17 significant digits
// (nlohmann), which round-trips them exactly; non-finite values (the best fitness before any tell) are
// written as the strings "inf", "-inf", "nan" because JSON has no such numbers.
#include <cmath>
#include <limits>
#include <sstream>

#include "opt/cmaes/cmaes.hpp"

namespace kicklab::opt {

namespace {

constexpr int kStateVersion = 1;

nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double number_from(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw OptError("state: cmaes: '" + s + "' is not a number");
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  return out;
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(vector_json(m.row(r).transpose()));
  return out;
}

Eigen::VectorXd vector_from(const nlohmann::json& j, int n, const char* what) {
  if (!j.is_array() || static_cast<int>(j.size()) != n) {
    throw OptError(std::string("state: cmaes: '") + what + "' must hold " + std::to_string(n) + " numbers");
  }
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = number_from(j[i]);
  return v;
}

Eigen::MatrixXd matrix_from(const nlohmann::json& j, int n, const char* what) {
  if (!j.is_array() || static_cast<int>(j.size()) != n) {
    throw OptError(std::string("state: cmaes: '") + what + "' must be " + std::to_string(n) + " rows");
  }
  Eigen::MatrixXd m(n, n);
  for (int r = 0; r < n; ++r) m.row(r) = vector_from(j[r], n, what).transpose();
  return m;
}

std::vector<double> std_vector_from(const nlohmann::json& j, int n, const char* what) {
  const Eigen::VectorXd v = vector_from(j, n, what);
  return {v.data(), v.data() + n};
}

}  // namespace

nlohmann::json CmaEs::save() const {
  std::ostringstream rng;
  rng << rng_;
  nlohmann::json pending = nlohmann::json::array();
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    pending.push_back({{"id", pending_[i].id},
                       {"x", vector_json(Eigen::Map<const Eigen::VectorXd>(pending_[i].x.data(), n_))},
                       {"unit", vector_json(pending_unit_[i])}});
  }
  nlohmann::json history = nlohmann::json::array();
  for (double f : best_history_) history.push_back(number(f));
  return {{"optimizer", "cmaes"},
          {"version", kStateVersion},
          {"dimension", n_},
          {"names", space_.names()},
          {"settings", settings_.to_json()},
          {"trials", trials_},
          {"mean", vector_json(mean_)},
          {"sigma", number(sigma_)},
          {"C", matrix_json(C_)},
          {"B", matrix_json(B_)},
          {"D", vector_json(D_)},
          {"p_c", vector_json(p_c_)},
          {"p_sigma", vector_json(p_sigma_)},
          {"generation", generation_},
          {"eigen_generation", eigen_generation_},
          {"best_history", history},
          {"restart", restart_},
          {"evaluations", evaluations_},
          {"next_id", next_id_},
          {"best_x", vector_json(Eigen::Map<const Eigen::VectorXd>(best_x_.data(), n_))},
          {"best_fitness", number(best_f_)},
          {"finished", finished_},
          {"stop_reason", stop_reason_},
          {"rng", rng.str()},
          {"pending", pending}};
}

void CmaEs::restore(const nlohmann::json& state) {
  try {
    if (!state.is_object() || state.value("optimizer", std::string()) != "cmaes") {
      throw OptError("state: not a cmaes state (optimizer '" +
                     (state.is_object() ? state.value("optimizer", std::string("?")) : std::string("?")) + "')");
    }
    if (state.at("version").get<int>() != kStateVersion) throw OptError("state: cmaes: unknown state version");
    if (state.at("dimension").get<int>() != n_) {
      throw OptError("state: cmaes: dimension " + std::to_string(state.at("dimension").get<int>()) +
                     " but the search space has " + std::to_string(n_) + " parameters");
    }
    if (state.at("names").get<std::vector<std::string>>() != space_.names()) {
      throw OptError("state: cmaes: the parameter names differ from the search space's");
    }
    // Build the whole new state aside, so a bad state leaves this optimizer as it was.
    CmaEs r(*this);
    r.settings_ = CmaEsSettings::from_json(state.at("settings"));
    r.trials_ = state.at("trials").get<int>();
    r.restart_ = state.at("restart").get<int>();
    if (r.restart_ < 0 || r.restart_ > r.settings_.restarts) throw OptError("state: cmaes: bad restart count");
    r.params_ = hansen_parameters(n_, r.lambda_of_restart(r.restart_));
    r.mean_ = vector_from(state.at("mean"), n_, "mean");
    r.sigma_ = number_from(state.at("sigma"));
    r.C_ = matrix_from(state.at("C"), n_, "C");
    r.B_ = matrix_from(state.at("B"), n_, "B");
    r.D_ = vector_from(state.at("D"), n_, "D");
    r.p_c_ = vector_from(state.at("p_c"), n_, "p_c");
    r.p_sigma_ = vector_from(state.at("p_sigma"), n_, "p_sigma");
    r.generation_ = state.at("generation").get<long>();
    r.eigen_generation_ = state.at("eigen_generation").get<long>();
    r.best_history_.clear();
    for (const nlohmann::json& f : state.at("best_history")) r.best_history_.push_back(number_from(f));
    r.evaluations_ = state.at("evaluations").get<long>();
    r.next_id_ = state.at("next_id").get<std::uint64_t>();
    r.best_x_ = std_vector_from(state.at("best_x"), n_, "best_x");
    r.best_f_ = number_from(state.at("best_fitness"));
    r.finished_ = state.at("finished").get<bool>();
    r.stop_reason_ = state.at("stop_reason").get<std::string>();
    std::istringstream rng(state.at("rng").get<std::string>());
    rng >> r.rng_;
    if (rng.fail()) throw OptError("state: cmaes: unreadable generator state");
    r.pending_.clear();
    r.pending_unit_.clear();
    for (const nlohmann::json& p : state.at("pending")) {
      Candidate c;
      c.id = p.at("id").get<std::uint64_t>();
      c.x = std_vector_from(p.at("x"), n_, "pending x");
      c.trials = r.trials_;
      r.pending_.push_back(std::move(c));
      r.pending_unit_.push_back(vector_from(p.at("unit"), n_, "pending unit"));
    }
    *this = std::move(r);
  } catch (const nlohmann::json::exception& e) {
    throw OptError(std::string("state: cmaes: ") + e.what());
  }
}

}  // namespace kicklab::opt
