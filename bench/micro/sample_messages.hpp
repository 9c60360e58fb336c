#pragma once
// Realistic inputs for the micro-benchmarks, made by the simulator itself rather than copied from
// recordings (so the benchmarks need no ../shared): the perception kicklab sends a standing Nao on a vision
// cycle, and the reply a scripted agent sends with all 22 hinge effectors.
#include <memory>
#include <stdexcept>
#include <string>

#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"

namespace kicklab::bench {

// A full perception (time, GS, GYR, ACC, 22 HJ, FRP of both feet, See with flags, goal posts, ball and field
// lines) of a Nao beamed at (-3, 0) facing the far goal.
inline std::string standing_nao_vision_perception() {
  server::Simulation sim;
  server::ScriptedAgentConfig c;
  c.team = "bench";
  c.unum = 1;
  const auto id = sim.connect_inprocess(std::make_unique<server::ScriptedAgent>(c));
  std::string best;
  for (int k = 0; k < 60; ++k) {  // past the landing, so the feet touch (FRP) and vision has had its turns
    sim.cycle();
    const std::string& p = sim.next_perception(id);
    if (k > 30 && p.find("(See") != std::string::npos && p.find("(FRP") != std::string::npos &&
        p.size() > best.size())
      best = p;
  }
  if (best.empty()) throw std::runtime_error("bench: no perception with See and FRP in 60 cycles");
  return best;
}

// What a "moves all joints" agent sends every cycle: 22 hinge velocities and (syn).
inline std::string all_hinges_reply() {
  server::ScriptedAgentConfig c;
  c.behaviour = server::ScriptedAgentConfig::Behaviour::Wiggle;
  server::ScriptedAgent agent(c);  // fills in the Nao's effectors
  agent.connect();
  std::string reply;
  for (int k = 0; k < 11; ++k) reply = agent.act("");
  return reply;
}

}  // namespace kicklab::bench
