#include "server/scripted_agent.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "robot/model.hpp"

namespace kicklab::server {

namespace {

std::vector<std::string> nao_effectors(int type) {
  std::vector<std::string> out;
  for (const auto& j : robot::load_nao(type).joints) out.push_back(j.effector);
  return out;
}

}  // namespace

ScriptedAgentConfig with_effectors(ScriptedAgentConfig c) {
  if (c.effectors.empty()) c.effectors = nao_effectors(c.robot_type);
  return c;
}

ScriptedAgent::ScriptedAgent(ScriptedAgentConfig config) : config_(with_effectors(std::move(config))) {}

std::string ScriptedAgent::connect() { return scripted_scene(config_); }

std::string ScriptedAgent::act(std::string_view) { return scripted_reply(config_, perceptions_++); }

std::string scripted_scene(const ScriptedAgentConfig& c) {
  if (c.robot_type == 0) return "(scene rsg/agent/nao/nao.rsg)";
  return fmt::format("(scene rsg/agent/nao/nao_hetero.rsg {})", c.robot_type);
}

std::string scripted_reply(const ScriptedAgentConfig& c, std::size_t i) {
  if (i == 0) return fmt::format("(init (unum {})(teamname {}))(syn)", c.unum, c.team);
  if (i == 1) return fmt::format("(beam {:.2f} {:.2f} {:.2f})(syn)", c.beam_x, c.beam_y, c.beam_rot_deg);
  std::string out;
  out.reserve(c.effectors.size() * 12 + 8);
  for (std::size_t k = 0; k < c.effectors.size(); ++k) {
    double v = 0.0;
    if (c.behaviour == ScriptedAgentConfig::Behaviour::Wiggle) {
      v = 1.5 * std::sin(0.1 * static_cast<double>(i) + 0.7 * static_cast<double>(k));
    }
    out += fmt::format("({} {:.3f})", c.effectors[k], v);
  }
  out += "(syn)";
  return out;
}

std::vector<ScriptedAgentConfig> parse_inprocess_list(std::string_view list) {
  std::vector<ScriptedAgentConfig> out;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    const std::string_view item = list.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) throw std::invalid_argument(fmt::format("--inprocess: empty item in '{}'", list));
    const std::size_t colon = item.find(':');
    const std::string_view kind = item.substr(0, colon);
    int count = 1;
    if (colon != std::string_view::npos) {
      const std::string_view n = item.substr(colon + 1);
      auto [p, ec] = std::from_chars(n.data(), n.data() + n.size(), count);
      if (ec != std::errc() || p != n.data() + n.size() || count < 1) {
        throw std::invalid_argument(fmt::format("--inprocess: bad count in '{}'", item));
      }
    }
    ScriptedAgentConfig::Behaviour b;
    if (kind == "stand") {
      b = ScriptedAgentConfig::Behaviour::Stand;
    } else if (kind == "wiggle") {
      b = ScriptedAgentConfig::Behaviour::Wiggle;
    } else {
      throw std::invalid_argument(fmt::format("--inprocess: unknown agent '{}' (stand, wiggle)", kind));
    }
    for (int k = 0; k < count; ++k) {
      ScriptedAgentConfig c;
      c.behaviour = b;
      out.push_back(c);
    }
    if (comma == list.size()) break;
  }
  if (out.size() > 22)
    throw std::invalid_argument(fmt::format("--inprocess: {} agents, at most 22", out.size()));
  // Teams and distinct beam spots in the own half (a 3 x 4 grid), so robots do not start in contact.
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t in_team = k % 11;
    out[k].team = k < 11 ? "kicklab" : "kicklab2";
    out[k].unum = static_cast<int>(in_team) + 1;
    out[k].robot_type = kLegalTeamTypes[in_team];
    out[k].beam_x = -2.0 - 3.0 * static_cast<double>(in_team / 4);
    out[k].beam_y = -6.0 + 4.0 * static_cast<double>(in_team % 4);
  }
  if (out.size() == 1) {
    out[0].beam_x = -3.0;
    out[0].beam_y = 0.0;
  }
  return out;
}

}  // namespace kicklab::server
