#include "opt/run/factory.hpp"

#include <functional>
#include <map>

#include "opt/clop/clop.hpp"
#include "opt/cmaes/cmaes.hpp"
#include "opt/evolution/evolution.hpp"

namespace kicklab::opt {

namespace {

using Maker = std::function<std::unique_ptr<Optimizer>(const SearchSpace&, const toml::table&, int,
                                                       std::uint64_t, const std::string&)>;

const std::map<std::string, Maker>& makers() {
  static const std::map<std::string, Maker> m = {
      {"cmaes",
       [](const SearchSpace& space, const toml::table& settings, int trials, std::uint64_t seed,
          const std::string& origin) {
         return std::make_unique<CmaEs>(space, CmaEsSettings::from_toml(settings, origin), trials, seed);
       }},
      {"clop",
       [](const SearchSpace& space, const toml::table& settings, int trials, std::uint64_t seed,
          const std::string& origin) {
         return std::make_unique<Clop>(space, ClopSettings::from_toml(settings, origin), trials, seed);
       }},
      {"evolution",
       [](const SearchSpace& space, const toml::table& settings, int trials, std::uint64_t seed,
          const std::string& origin) {
         return std::make_unique<Evolution>(space, EvolutionSettings::from_toml(settings, origin), trials, seed,
                                            origin);
       }},
  };
  return m;
}

}  // namespace

std::vector<std::string> optimizer_names() {
  std::vector<std::string> names;
  for (const auto& [name, maker] : makers()) names.push_back(name);
  return names;
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const SearchSpace& space,
                                          const toml::table& settings, int trials, std::uint64_t seed,
                                          const std::string& origin) {
  const auto it = makers().find(name);
  if (it == makers().end()) {
    std::string known;
    for (const std::string& n : optimizer_names()) known += (known.empty() ? "" : ", ") + n;
    throw OptError(origin + ": unknown optimizer '" + name + "' (known: " + known + ")");
  }
  if (trials < 1) throw OptError(origin + ": trials must be >= 1");
  return it->second(space, settings, trials, seed, origin);
}

}  // namespace kicklab::opt
