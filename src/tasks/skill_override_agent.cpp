#include "tasks/skill_override_agent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

namespace kicklab::tasks {

namespace {

constexpr double kCycle = 0.02;  // s, one simulation cycle (rcssserver3d's step)
constexpr double kDegree = std::numbers::pi / 180.0;

}  // namespace

SkillOverrideAgent::SkillOverrideAgent(agent::AgentConfig config, const robot::RobotModel& model,
                                       const agent::Parameters& params)
    : agent_(std::move(config)), model_(model), controller_(model, params) {
  request_.resize(model.joints.size());
  angles_.assign(model.joints.size(), 0.0);
}

std::string SkillOverrideAgent::connect() { return agent_.connect(); }

std::string SkillOverrideAgent::act(std::string_view perception) {
  std::string reply = agent_.act(perception);
  if (skill_ == nullptr) return reply;
  const protocol::Perception& p = parser_.parse(perception);
  for (const auto& j : p.joints) angles_[model_.joint_by_perceptor(j.name)] = j.angle_deg * kDegree;
  if (!started_) {
    controller_.reset();
    player_.start(*skill_, angles_, request_);
    std::fill(request_.active.begin(), request_.active.end(), true);
    started_ = true;
  } else {
    player_.execute(kCycle, request_);
  }
  const std::vector<double>& v = controller_.control(request_, angles_, kCycle);
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i)
    out += fmt::format("({} {:.4f})", model_.joints[i].effector, v[i]);
  return out + "(syn)";
}

void SkillOverrideAgent::play(const agent::Skill& skill) {
  skill_ = &skill;
  started_ = false;
}

}  // namespace kicklab::tasks
