#pragma once
// The search space of an optimization: named, bounded parameters with the expert's starting values, read
// from a task file (data/opt/tasks/*.toml). Optimizers see the parameters in the task's units; those that
// work in a normalized cube (CLOP: [-1, 1]^d, CMA-ES: steps relative to the box width) map with
// to_unit/from_unit so that a parameter in mm and one in rad are searched alike.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <toml++/toml.h>
#include <vector>


namespace kicklab::opt {

// A bad task file, setting or optimizer state: the message names the file (or "state") and the key.
class OptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Parameter {
  std::string name;
  double min = 0.0;
  double max = 1.0;
  double initial = 0.5;  // the expert's value (Jouandeau & Hugel: expertKnowledge; CMA-ES: the first mean)
};

class SearchSpace {
 public:
  SearchSpace() = default;
  // Throws OptError for an empty list, a repeated name, min >= max or an initial value outside [min, max].
  explicit SearchSpace(std::vector<Parameter> parameters);

  // The [[parameter]] array of tables of a task file: name, min, max, initial (all required; an unknown
  // key is an error). `origin` names the file in messages.
  static SearchSpace from_toml(const toml::table& task, const std::string& origin);

  std::size_t size() const { return parameters_.size(); }
  const std::vector<Parameter>& parameters() const { return parameters_; }
  const Parameter& operator[](std::size_t i) const { return parameters_[i]; }
  std::vector<std::string> names() const;
  std::vector<double> initial() const;
  // Parameter units <-> the cube [-1, 1]^d (min -> -1, max -> +1), coordinate by coordinate.
  std::vector<double> to_unit(const std::vector<double>& x) const;
  std::vector<double> from_unit(const std::vector<double>& u) const;
  // Each coordinate clipped into [min, max].
  std::vector<double> clip(const std::vector<double>& x) const;
  bool contains(const std::vector<double>& x) const;

 private:
  std::vector<Parameter> parameters_;
};

}  // namespace kicklab::opt
