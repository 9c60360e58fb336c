#pragma once
// Explicit data flow through the agent, after B-Human's MODULE(...) REQUIRES(...) PROVIDES(...): every
// module names the representations (plain structs) it reads and the ones it writes, and the agent's
// pipeline checks at start-up that each representation a module requires is provided by a module that
// runs before it, and that no representation has two providers. A module declares:
//
//   class BallFilter {
//    public:
//     static constexpr std::string_view kName = "BallFilter";
//     using Requires = agent::Requires<SelfPose, VisionFrame>;
//     using Provides = agent::Provides<BallEstimate>;
//     using Uses = agent::Uses<>;  // optional: representations read as of the previous cycle
//     ...
//   };
//
// and each representation names itself: `static constexpr std::string_view kName = "BallEstimate";`.
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::agent {

template <typename... R>
struct Requires {
  static std::vector<std::string_view> names() { return {R::kName...}; }
};
template <typename... R>
struct Provides {
  static std::vector<std::string_view> names() { return {R::kName...}; }
};
template <typename... R>
struct Uses {
  static std::vector<std::string_view> names() { return {R::kName...}; }
};

struct ModuleInfo {
  std::string_view name;
  std::vector<std::string_view> requires_;
  std::vector<std::string_view> provides;
  std::vector<std::string_view> uses;  // as of the previous cycle
};

template <typename M>
concept DeclaresUses = requires { typename M::Uses; };

template <typename M>
ModuleInfo module_info() {
  ModuleInfo info{M::kName, M::Requires::names(), M::Provides::names(), {}};
  if constexpr (DeclaresUses<M>) info.uses = M::Uses::names();
  return info;
}

class ModuleOrderError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Throws ModuleOrderError naming the module and the representation when a module requires something no
// earlier module provides, uses something no module provides, or two modules provide the same
// representation. `inputs` are representations
// the runtime itself fills before the first module (the parsed perception).
void check_module_order(std::span<const ModuleInfo> modules, std::span<const std::string_view> inputs);

// The pipeline as text, one module a line: "BallFilter: SelfPose, VisionFrame -> BallEstimate", with
// "(previous cycle: Odometry)" after a module's requirements when it uses something (for
// `kicklab agent --print-modules` and the docs).
std::string describe_modules(std::span<const ModuleInfo> modules);

}  // namespace kicklab::agent
