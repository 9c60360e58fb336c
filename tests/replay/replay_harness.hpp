#pragma once
// Replaying recorded rcssserver3d sessions through kicklab's Simulation: the agents are plain "TCP" agents
// (connect() + receive(), perceptions collected from the sink), so the replay goes through the same path
// as a real network agent. The caller sends each recorded reply right after the perception it answered,
// before the next cycle(), which is what a sync-mode agent does; rcssserver3d's latency (a reply to the
// percept stamped t first shows in the one stamped t + 0.04) then falls out of the cycle pipeline.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "protocol/perception.hpp"
#include "server/simulation.hpp"

namespace kicklab::replay {

inline std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  while (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

// trainer_cmds.json / rules_cmds.json: [[cycle, "command"], ...]
inline std::vector<std::pair<int, std::string>> read_trainer_commands(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  const auto j = nlohmann::json::parse(in);
  std::vector<std::pair<int, std::string>> out;
  for (const auto& e : j) out.emplace_back(e.at(0).get<int>(), e.at(1).get<std::string>());
  return out;
}

// Item kinds with the names of joints and force sensors: "time GS GYR ACC HJ:hj1 ... FRP:rf ...".
inline std::vector<std::string> structure(const protocol::Perception& p) { return protocol::perception_structure(p); }

// The structure without the FRP items (whose presence is compared separately, cycle by cycle).
inline std::vector<std::string> structure_without_forces(const protocol::Perception& p) {
  auto s = structure(p);
  s.erase(std::remove_if(s.begin(), s.end(), [](const std::string& x) { return x.rfind("FRP:", 0) == 0; }),
          s.end());
  return s;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

// The largest absolute error seen and where (a perception index), for the report.
struct MaxError {
  double value = 0.0;
  long at = -1;
  std::size_t samples = 0;
  void add(double error, long index) {
    ++samples;
    if (std::abs(error) > value) {
      value = std::abs(error);
      at = index;
    }
  }
  std::string text() const {
    std::ostringstream s;
    s << value << " (at " << at << ", " << samples << " samples)";
    return s.str();
  }
};

// A Simulation with TCP-style agents whose perceptions are collected per agent.
class Replay {
 public:
  explicit Replay(server::SimulationOptions options) : sim(std::move(options)) {
    sim.set_perception_sink([this](server::AgentId id, const std::string& m) { inbox[id].push_back(m); });
  }
  server::AgentId connect(const std::string& label) { return sim.connect(label); }
  // The next perception of `id`, running cycles until one comes (at most max_cycles); empty if none came.
  std::string next(server::AgentId id, int max_cycles = 10) {
    auto& q = inbox[id];
    for (int c = 0; q.empty() && c < max_cycles; ++c) cycle();
    if (q.empty()) return {};
    std::string m = std::move(q.front());
    q.pop_front();
    return m;
  }
  // One cycle; the torso poses of every robot just before it (= the state the perceptions delivered in
  // this cycle describe) are kept in `poses_before`.
  void cycle() {
    poses_before.clear();
    for (const auto& a : sim.agents()) {
      if (a.robot) poses_before[a.id] = sim.world().torso_pose(*a.robot);
    }
    ball_before = sim.ball_position_shown();  // as rcssserver3d's monitor shows it (before the pin)
    sim.cycle();
  }
  server::Simulation sim;
  std::map<server::AgentId, std::deque<std::string>> inbox;
  std::map<server::AgentId, Eigen::Isometry3d> poses_before;
  Eigen::Vector3d ball_before = Eigen::Vector3d::Zero();
};

inline bool is_landmark(const std::string& name) {
  return name.size() == 3 && (name[0] == 'F' || name[0] == 'G');
}

}  // namespace kicklab::replay
