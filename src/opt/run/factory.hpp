#pragma once
// Optimizers by name: "cmaes", "clop", "evolution" (Jouandeau & Hugel's loop with pickOut, generating with
// CLOP). `settings` is the optimizer's [optimizer_settings.<name>] table (may be empty: the defaults);
// an unknown name or key is an OptError that names `origin`.
#include <cstdint>
#include <memory>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "opt/optimizer.hpp"
#include "opt/space.hpp"

namespace kicklab::opt {

std::vector<std::string> optimizer_names();
std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const SearchSpace& space,
                                          const toml::table& settings, int trials, std::uint64_t seed,
                                          const std::string& origin);

}  // namespace kicklab::opt
