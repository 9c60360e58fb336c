#include "opt/run/subspace.hpp"

#include <algorithm>

#include "opt/run/run_folder.hpp"

namespace kicklab::opt {

namespace fs = std::filesystem;

std::vector<double> SubspaceSearch::expand(const std::vector<double>& searched_x) const {
  if (searched_x.size() != index.size()) {
    throw OptError("subspace: " + std::to_string(searched_x.size()) + " values for " + std::to_string(index.size()) +
                   " searched parameters");
  }
  std::vector<double> x = full.initial();
  for (std::size_t i = 0; i < index.size(); ++i) x[index[i]] = searched_x[i];
  return x;
}

std::vector<double> SubspaceSearch::restrict_to_searched(const std::vector<double>& full_x) const {
  if (full_x.size() != full.size()) {
    throw OptError("subspace: " + std::to_string(full_x.size()) + " values for " + std::to_string(full.size()) +
                   " parameters");
  }
  std::vector<double> x;
  x.reserve(index.size());
  for (std::size_t i : index) x.push_back(full_x[i]);
  return x;
}

nlohmann::json SubspaceSearch::fixed() const {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < full.size(); ++i) {
    if (std::find(index.begin(), index.end(), i) == index.end()) j[full[i].name] = full[i].initial;
  }
  return j;
}

SubspaceSearch make_subspace(const TaskFile& file, const SearchSpace& space, const std::optional<std::string>& subset) {
  SubspaceSearch s;
  s.full = space;
  s.subset = subset ? *subset : file.subset;
  if (s.subset.empty()) {
    s.searched = space;
    for (std::size_t i = 0; i < space.size(); ++i) s.index.push_back(i);
    return s;
  }
  const auto it = file.subsets.find(s.subset);
  if (it == file.subsets.end()) {
    std::string known;
    for (const auto& [name, names] : file.subsets) known += (known.empty() ? "" : ", ") + name;
    throw OptError(file.path.string() + ": no subset (class) '" + s.subset + "' in [subsets] (" +
                   (known.empty() ? std::string("the file has none") : "known: " + known) + ")");
  }
  std::vector<Parameter> searched;
  const std::vector<std::string> names = space.names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(it->second.begin(), it->second.end(), names[i]) == it->second.end()) continue;
    s.index.push_back(i);
    searched.push_back(space[i]);
  }
  s.searched = SearchSpace(std::move(searched));
  return s;
}

SearchSpace with_initial(const SearchSpace& space, const std::map<std::string, double>& values,
                         const std::string& origin) {
  std::vector<Parameter> parameters = space.parameters();
  int matched = 0;
  for (Parameter& p : parameters) {
    const auto it = values.find(p.name);
    if (it == values.end()) continue;
    if (!(it->second >= p.min && it->second <= p.max)) {
      throw OptError(origin + ": " + p.name + " = " + std::to_string(it->second) + " is outside the task's range [" +
                     std::to_string(p.min) + ", " + std::to_string(p.max) + "]");
    }
    p.initial = it->second;
    ++matched;
  }
  if (matched == 0) throw OptError(origin + ": none of its parameters is one of this task's");
  return SearchSpace(std::move(parameters));
}

std::map<std::string, double> read_run_params(const fs::path& path) {
  const fs::path file = fs::is_directory(path) ? path / "summary.json" : path;
  if (!fs::exists(file)) throw OptError(file.string() + ": no such run summary (is the run finished or stopped?)");
  const nlohmann::json j = run_folder::read_json(file);
  std::map<std::string, double> values;
  const auto take = [&](const char* key) {
    if (!j.contains(key)) return false;
    const nlohmann::json& o = j.at(key);
    if (!o.is_object()) throw OptError(file.string() + ": '" + key + "' must be an object of numbers");
    for (const auto& [name, v] : o.items()) {
      if (!v.is_number()) throw OptError(file.string() + ": " + key + "." + name + " must be a number");
      values.emplace(name, v.get<double>());
    }
    return true;
  };
  if (!j.is_object()) throw OptError(file.string() + ": not a run summary (an object)");
  if (!take("params")) {
    if (!take("best")) throw OptError(file.string() + ": no 'params' or 'best' (not a run summary)");
    take("fixed");
  }
  if (values.empty()) throw OptError(file.string() + ": no parameter values");
  return values;
}

nlohmann::json search_record(const SubspaceSearch& s, int trials, const std::string& from) {
  nlohmann::json initial = nlohmann::json::object();
  for (const Parameter& p : s.full.parameters()) initial[p.name] = p.initial;
  return {{"subset", s.subset},       {"searched", s.searched.names()}, {"fixed", s.fixed()},
          {"initial", initial},       {"trials", trials},               {"from", from}};
}

void write_search_record(const fs::path& folder, const nlohmann::json& record) {
  run_folder::write_atomically(folder / "search.json", record.dump(2) + "\n");
}

std::optional<nlohmann::json> read_search_record(const fs::path& folder) {
  const fs::path file = folder / "search.json";
  if (!fs::exists(file)) return std::nullopt;
  nlohmann::json j = run_folder::read_json(file);
  for (const char* key : {"subset", "initial", "trials"}) {
    if (!j.is_object() || !j.contains(key)) throw OptError(file.string() + ": missing key '" + key + "'");
  }
  return j;
}

}  // namespace kicklab::opt
