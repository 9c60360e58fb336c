#include "agent/core/module.hpp"

#include <fmt/format.h>

#include <map>

namespace kicklab::agent {

void check_module_order(std::span<const ModuleInfo> modules, std::span<const std::string_view> inputs) {
  std::map<std::string_view, std::string_view> provider;  // representation -> who provides it
  for (std::string_view in : inputs) provider.emplace(in, "the runtime (input)");
  for (const ModuleInfo& m : modules) {
    for (std::string_view r : m.requires_)
      if (!provider.contains(r))
        throw ModuleOrderError(
            fmt::format("module {} requires {}, which no earlier module provides", m.name, r));
    for (std::string_view p : m.provides) {
      auto [it, fresh] = provider.emplace(p, m.name);
      if (!fresh)
        throw ModuleOrderError(fmt::format("module {} provides {}, already provided by {}", m.name, p, it->second));
    }
  }
  for (const ModuleInfo& m : modules)
    for (std::string_view u : m.uses)
      if (!provider.contains(u))
        throw ModuleOrderError(fmt::format("module {} uses {} of the previous cycle, which no module provides",
                                           m.name, u));
}

std::string describe_modules(std::span<const ModuleInfo> modules) {
  std::string out;
  for (const ModuleInfo& m : modules) {
    const std::string used =
        m.uses.empty() ? std::string() : fmt::format(" (previous cycle: {})", fmt::join(m.uses, ", "));
    out += fmt::format("{}: {}{} -> {}\n", m.name, fmt::join(m.requires_, ", "), used, fmt::join(m.provides, ", "));
  }
  return out;
}

}  // namespace kicklab::agent
