#include "opt/plot/history.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "opt/space.hpp"

namespace kicklab::opt {

namespace {

// Ordered: the names keep the order the run wrote them in (the task's order).
using Json = nlohmann::ordered_json;

Label label_of(const std::string& s) {
  if (s == "BEST") return Label::Best;
  if (s == "EQUAL") return Label::Equal;
  if (s == "WORST") return Label::Worst;
  return Label::Other;
}

double number_or_nan(const Json& j, const std::string& where, const char* key) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!j.is_number()) throw OptError(where + ": '" + key + "' must be a number");
  return j.get<double>();
}

}  // namespace

bool History::has_labels() const {
  for (const HistoryRow& r : rows) {
    if (r.label != Label::None) return true;
  }
  return false;
}

std::size_t History::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw OptError("no parameter '" + name + "' in the history (parameters: " + known + ")");
}

void reorder(History& h, const std::vector<std::string>& order) {
  // The names of `order` that the history has (a subset search records only its searched parameters).
  std::vector<std::string> names;
  std::vector<std::size_t> from;
  for (const std::string& name : order) {
    const auto it = std::find(h.names.begin(), h.names.end(), name);
    if (it == h.names.end()) continue;
    names.push_back(name);
    from.push_back(static_cast<std::size_t>(it - h.names.begin()));
  }
  if (from.size() != h.names.size()) return;
  for (HistoryRow& r : h.rows) {
    std::vector<double> x;
    for (std::size_t i : from) x.push_back(r.x[i]);
    r.x = std::move(x);
  }
  h.names = std::move(names);
}

History read_history(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw OptError(file.string() + ": cannot open the history");
  History h;
  double best = -std::numeric_limits<double>::infinity();
  std::string text;
  for (long line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(line);
    Json j;
    try {
      j = Json::parse(text);
    } catch (const Json::parse_error& e) {
      throw OptError(where + ": not a JSON line (" + e.what() + ")");
    }
    if (!j.is_object()) throw OptError(where + ": not a JSON object");
    HistoryRow row;
    const auto x = j.find("x");
    if (x == j.end() || !x->is_object() || x->empty()) {
      throw OptError(where + ": 'x' must be an object of parameter values");
    }
    std::vector<std::string> names;
    for (const auto& [name, value] : x->items()) {
      if (!value.is_number()) throw OptError(where + ": parameter '" + name + "' must be a number");
      names.push_back(name);
      row.x.push_back(value.get<double>());
    }
    if (h.rows.empty()) {
      h.names = names;
    } else if (names != h.names) {
      throw OptError(where + ": the parameters differ from the first line's");
    }
    const auto fitness = j.find("fitness");
    if (fitness == j.end()) throw OptError(where + ": missing 'fitness'");
    row.fitness = number_or_nan(*fitness, where, "fitness");
    if (std::isfinite(row.fitness)) best = std::max(best, row.fitness);
    const auto best_field = j.find("best_fitness");
    row.best_fitness = best_field != j.end() ? number_or_nan(*best_field, where, "best_fitness") : best;
    const auto eval = j.find("eval");
    if (eval != j.end() && !eval->is_number_integer()) throw OptError(where + ": 'eval' must be an integer");
    row.eval = eval != j.end() ? eval->get<long>() : static_cast<long>(h.rows.size());
    const auto id = j.find("id");
    if (id != j.end() && !id->is_number_unsigned()) throw OptError(where + ": 'id' must be an unsigned integer");
    row.id = id != j.end() ? id->get<std::uint64_t>() : static_cast<std::uint64_t>(row.eval);
    const auto info = j.find("info");
    if (info != j.end() && info->is_object()) {
      const auto label = info->find("label");
      if (label != info->end()) {
        if (!label->is_string()) throw OptError(where + ": 'info.label' must be a string");
        row.label = label_of(label->get<std::string>());
      }
    }
    h.rows.push_back(std::move(row));
  }
  if (h.rows.empty()) throw OptError(file.string() + ": no evaluation in the history");
  return h;
}

}  // namespace kicklab::opt
