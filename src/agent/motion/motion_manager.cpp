#include "agent/motion/motion_manager.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace kicklab::agent {

namespace {

constexpr std::string_view kStandSkill = "stand";
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

bool sets_joints(const Skill& skill, std::size_t a, std::size_t b) {
  for (const auto& k : skill.keyframes) {
    for (const auto& op : k.ops) {
      if (op.joint == a || op.joint == b) return true;
    }
  }
  return false;
}

}  // namespace

MotionManager::MotionManager(const robot::RobotModel& model, const Parameters& params,
                             const SkillLibrary& skills, walk::WalkSets walk_sets)
    : model_(model),
      skills_(skills),
      controller_(model, params),
      walker_(model, params, std::move(walk_sets)),
      head_yaw_(model.joint_by_effector("he1")),
      head_pitch_(model.joint_by_effector("he2")) {
  kick_params_ = ParamKickParams::from(params);
  request_.resize(model.joints.size());
  velocities_.assign(model.joints.size(), 0.0);
  scan_amplitude_ = params.get("motion.head_scan.amplitude_deg") * kRadPerDeg;
  scan_period_ = params.get_positive("motion.head_scan.period_s");
  walk_cooldown_ = params.get("motion.walk_cooldown_s");
  skills_.get(kStandSkill);  // fails now, naming the known skills, rather than at the first Stand request
}

std::string_view MotionManager::playing() const {
  return player_.current() == nullptr ? std::string_view() : std::string_view(player_.current()->name);
}

void MotionManager::start(std::string_view name, const std::vector<double>& angles) {
  const Skill& skill = skills_.get(name);
  controller_.reset();
  std::fill(request_.velocity.begin(), request_.velocity.end(), 0.0);  // skills send no feed-forward
  player_.start(skill, angles, request_);
  playing_ = skill.name;
  standing_ = name == kStandSkill;
  skill_sets_head_ = sets_joints(skill, head_yaw_, head_pitch_);
}

void MotionManager::update(const MotionRequest& request, const BodyState& body, const GameInfo& game) {
  // Before the first joint perceptors (or with a message missing joints) the angles read 0.
  angles_.assign(model_.joints.size(), 0.0);
  std::copy_n(body.joint_angles.begin(), std::min(body.joint_angles.size(), angles_.size()), angles_.begin());
  const double dt = game.dt;
  player_.set_ball(request.ball);
  odometry_ = Odometry{};  // standing and skills move the torso on the spot
  if (kicking_) {
    play_kick(dt);
    head(request, dt);
    velocities_ = controller_.control(request_, angles_, dt);
    return;
  }
  if (update_walk(request, body, dt)) {
    if (!skill_sets_head_) head(request, dt);
    velocities_ = controller_.control(request_, angles_, dt);
    return;
  }

  // The stand (playing or held) gives way to any skill at once; other skills play to their end.
  const bool interruptible = standing_ || player_.current() == nullptr || player_.is_ready();
  const bool wants_stand = request.kind == MotionRequest::Kind::Stand || request.skill == kStandSkill;
  bool started = false;
  if (interruptible && request.kind == MotionRequest::Kind::Kick) {
    start_kick(request, dt);
    play_kick(dt);
    head(request, dt);
    velocities_ = controller_.control(request_, angles_, dt);
    return;
  }
  if (interruptible) {
    if (!wants_stand) {
      started = true;
      start(request.skill, angles_);
    } else if (!standing_) {
      started = true;
      start(kStandSkill, angles_);
    }
  }
  // A skill's first keyframe started with this cycle; its wait counts from the next one.
  if (!started) player_.execute(dt, request_);

  if (!skill_sets_head_) head(request, dt);

  velocities_ = controller_.control(request_, angles_, dt);
}

bool MotionManager::update_walk(const MotionRequest& request, const BodyState& body, double dt) {
  const bool wants_walk = request.kind == MotionRequest::Kind::Walk;
  if (!walking_) {
    // A walk starts from the stand (playing or held) or when no skill runs; other skills finish first.
    const bool interruptible = standing_ || player_.current() == nullptr || player_.is_ready();
    if (!wants_walk || !interruptible) return false;
    walking_ = true;
    standing_ = false;
    skill_sets_head_ = false;
    player_.stop();
    playing_.clear();
    walker_.reset();
    controller_.reset();
    standstill_time_ = 0.0;
  }
  const bool urgent_skill = request.kind == MotionRequest::Kind::Skill && request.urgent && request.skill != kStandSkill;
  if (!wants_walk && (body.fall != FallState::Upright || urgent_skill)) {
    walking_ = false;  // fallen or an urgent skill: the get-up (or whatever is asked) takes over at once
    walker_.reset();
    return false;
  }
  // Anything but a walk stops the walk first: the step ends, then the cool-down at the standstill. A
  // stand asked for after walking is the walk's own standstill (the release's STAND is the walk engine's
  // posture): switching to the crouched stand skill would be a posture change of its own. Only a skill
  // ends the walk.
  const bool wants_skill = (request.kind == MotionRequest::Kind::Skill && request.skill != kStandSkill) ||
                           request.kind == MotionRequest::Kind::Kick;
  const WalkCommand command =
      wants_walk ? request.walk : WalkCommand{0.0, 0.0, 0.0, std::string(walker_.set())};
  walker_.update(command, body, dt, request_);
  odometry_ = walker_.odometry();
  if (wants_walk || walker_.walking()) {
    standstill_time_ = 0.0;
    return true;
  }
  standstill_time_ += dt;
  if (!wants_skill || standstill_time_ < walk_cooldown_) return true;
  walking_ = false;
  walker_.reset();
  return false;
}

void MotionManager::start_kick(const MotionRequest& request, double dt) {
  const std::optional<robot::LegSide> leg = param_kick_leg(request.kick);
  if (!leg) throw std::invalid_argument("motion: unknown kick '" + request.kick + "' (known: right, left)");
  if (!kick_) kick_.emplace(model_, kick_params_);
  kick_->start(*leg, angles_);
  kick_->sample(dt);
  player_.stop();
  playing_.clear();
  standing_ = false;
  skill_sets_head_ = false;
  controller_.reset();
  kicking_ = true;
  kick_time_ = 0.0;
  kick_cycle_ = 0;
}

void MotionManager::play_kick(double dt) {
  // This cycle's targets are the trajectory's at the end of the cycle: 2.04 s of kick = 102 cycles.
  kick_time_ += dt;
  ++kick_cycle_;
  const double t = std::min(kick_time_, kick_->duration());
  const std::vector<double>& target = kick_->sampled(kick_cycle_);
  const std::vector<double>& before = kick_->sampled(kick_cycle_ - 1);
  const KickPhase phase = kick_->phase(t - 0.5 * dt);  // the phase this cycle moves through
  const bool swinging = phase == KickPhase::Backward || phase == KickPhase::Strike || phase == KickPhase::Forward;
  const double scale = swinging ? kick_params_.gain_scale : 1.0;
  const double feed = swinging ? kick_params_.feed_forward : 0.0;
  for (std::size_t j = 0; j < model_.joints.size(); ++j) {
    if (j == head_yaw_ || j == head_pitch_) continue;
    request_.target[j] = target[j];
    request_.scale[j] = scale;
    // The trajectory's mean rate over this cycle (the samples are the cycles' targets).
    request_.velocity[j] = feed * (target[j] - before[j]) / dt;
    request_.active[j] = true;
  }
  if (kick_cycle_ + 1 >= kick_->samples()) {
    kicking_ = false;  // the last targets are held until the next request takes over
    std::fill(request_.velocity.begin(), request_.velocity.end(), 0.0);
  }
}

MotionStatus MotionManager::status() const {
  MotionStatus s;
  s.busy = busy();
  s.stepping = walking_ && walker_.walking();
  s.standing = (walking_ && !walker_.walking()) || (standing_ && player_.is_ready());
  s.walk_set = std::string(walker_.set());
  const walk::WalkParams& p = walker_.params();
  s.side_to_forward = p.max_step_size_y / p.max_step_size_x;
  return s;
}

void MotionManager::head(const MotionRequest& request, double dt) {
  head_time_ = std::fmod(head_time_ + dt, scan_period_);
  const double yaw = request.head_scan
                         ? scan_amplitude_ * std::sin(2.0 * std::numbers::pi * head_time_ / scan_period_)
                         : request.head_yaw;
  for (const auto& [joint, target] :
       {std::pair{head_yaw_, yaw}, std::pair{head_pitch_, request.head_pitch}}) {
    if (joint == robot::RobotModel::npos) continue;
    request_.target[joint] = target;
    request_.scale[joint] = 1.0;
    request_.active[joint] = true;
  }
}

}  // namespace kicklab::agent
