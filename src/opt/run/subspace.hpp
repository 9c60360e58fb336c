#pragma once
// A search over a subset of a task's parameters (a task file's [subsets] entry: Jouandeau & Hugel's classes
// C1-C3): the optimizer's space is the subset, every other parameter is held at its initial value, and the
// task always gets the full x in the task file's order. Initial values may come from a previous run's best
// (`kicklab optimize --from`: C2 starts from C1's result, its held angles at C1's values).
//
// search.json in a run folder records what a run searched, so that --resume rebuilds the same search and
// `kicklab plot` / the experiment can read it back:
//   {"subset": "C1" or "", "searched": [names], "fixed": {name: value}, "initial": {every name: value},
//    "trials": k, "from": "path or empty"}
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "opt/space.hpp"
#include "opt/task_file.hpp"

namespace kicklab::opt {

struct SubspaceSearch {
  SearchSpace full;                 // the task's space (initial values after --from)
  std::string subset;               // the [subsets] name searched; "" = every parameter
  SearchSpace searched;             // the optimizer's space: the subset, in the task's order
  std::vector<std::size_t> index;   // searched[i] is full[index[i]]

  bool is_full() const { return searched.size() == full.size(); }
  // The task's x: the searched values in their places, the others at their initial values.
  std::vector<double> expand(const std::vector<double>& searched_x) const;
  // The searched part of a full x.
  std::vector<double> restrict_to_searched(const std::vector<double>& full_x) const;
  // {name: value} of the held parameters, in the task's order (empty object when every one is searched).
  nlohmann::json fixed() const;
};

// The search of `subset` in `space` (the parameters of file.subsets[subset]; "" = all). `subset` nullopt
// takes the file's default (`subset = ...`, else all). An unknown name is an OptError naming the file and
// listing the known subsets.
SubspaceSearch make_subspace(const TaskFile& file, const SearchSpace& space, const std::optional<std::string>& subset);

// `space` with the initial values of the same-named parameters replaced by `values` (names not in the
// space are ignored). OptError naming `origin` for a value outside a parameter's range, or when no name
// matches at all (a run of another task).
SearchSpace with_initial(const SearchSpace& space, const std::map<std::string, double>& values,
                         const std::string& origin);

// A previous run's best parameters, all of them (searched and held): RUN/summary.json's "params", or for
// a summary without it (a run of every parameter), its "best" and "fixed". `path` is a run folder or a
// summary JSON file. OptError naming the file otherwise.
std::map<std::string, double> read_run_params(const std::filesystem::path& path);

// search.json (see above).
nlohmann::json search_record(const SubspaceSearch& s, int trials, const std::string& from);
void write_search_record(const std::filesystem::path& folder, const nlohmann::json& record);
// nullopt when the folder has no search.json (a run made before subsets).
std::optional<nlohmann::json> read_search_record(const std::filesystem::path& folder);

}  // namespace kicklab::opt
