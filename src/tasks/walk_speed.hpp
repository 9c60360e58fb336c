#pragma once
// The walk's headline figure (paper 001 section 4.2: "as timed when walking forward for ten seconds after
// starting from a stand still"): a kicklab Nao of one type stands, then walks straight forward with one
// walk set at the full forward command for window_s; speed = metres along its start heading / window_s
// (simulator ground truth). `runs` runs with seeded start variations (position +-0.5 m, heading +-30 deg,
// settle time +-0.3 s: the physics is deterministic, so seeds must change more than vision noise), each
// with its own seed; a run that fell counts its distance until the fall and is counted in `falls`.
// What `experiment walk-progression` reports per set (`bench walk` prints the same figure as fwd10).
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/walk_trials.hpp"

namespace kicklab::tasks {

struct ForwardSpeedConfig {
  int robot_type = 0;
  std::string set = "initial";
  std::map<std::string, std::string> walk_set_layers;  // set -> TOML text on that set (learned layers)
  std::vector<std::filesystem::path> walk_files;       // extra layers on every set
  double window_s = 10.0;
  int runs = 10;
  std::uint64_t seed = 1;  // run i uses seed + i
  std::filesystem::path data_dir;
};

struct ForwardSpeed {
  double mean_mps = 0.0;
  double min_mps = 0.0;
  double max_mps = 0.0;
  int runs = 0;
  int falls = 0;
  std::vector<double> speeds_mps;  // per run
};

// Throws what run_walk throws for bad walk layers (agent::walk::WalkParamsError naming the layer).
ForwardSpeed forward_from_standstill(const ForwardSpeedConfig& config);

// The other ways the agent walks with a set, beside its forward speed: backward, sideways both ways and
// turning in place both ways at the full command for window_s, and a course of seeded random commands
// (tasks/walk_trials.hpp, stops included), `runs` seeded runs of each with the same start variations;
// what tests/agent_walk_sim asks of every shipped set. A set that falls here is not fit to be the agent's
// walk, however fast it goes forward.
enum class OtherWalk { Backward, Left, Right, TurnLeft, TurnRight, RandomCommands, Forward };
inline constexpr std::array<OtherWalk, 6> kOtherWalks{OtherWalk::Backward, OtherWalk::Left,
                                                      OtherWalk::Right, OtherWalk::TurnLeft,
                                                      OtherWalk::TurnRight, OtherWalk::RandomCommands};
// What the install rule times a set on: its other walks and the forward walk (forward_from_standstill's).
inline constexpr std::array<OtherWalk, 7> kInstallWalks{OtherWalk::Forward,  OtherWalk::Backward,
                                                        OtherWalk::Left,     OtherWalk::Right,
                                                        OtherWalk::TurnLeft, OtherWalk::TurnRight,
                                                        OtherWalk::RandomCommands};
std::string_view other_walk_name(OtherWalk walk);  // "backward", "left", ..., "random commands", "forward"
// Run i of one other walk (seed + i, the start variations above): what walk_robustness runs, and what the
// go-to-target task's check walks run on its own seeds.
WalkRunResult other_walk_run(const ForwardSpeedConfig& config, OtherWalk walk, int i);

struct WalkRobustness {
  int runs = 0;
  int falls = 0;
  std::vector<std::string> fell;  // "backward seed 3", ... one per fall
  int self_collisions = 0;        // the referee's self-collision fouls over every run
};
WalkRobustness walk_robustness(const ForwardSpeedConfig& config);

}  // namespace kicklab::tasks
