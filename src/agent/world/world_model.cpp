#include "agent/world/world_model.hpp"

#include <cmath>
#include <numbers>

#include "agent/world/ball_filter.hpp"
#include "agent/world/body_estimator.hpp"
#include "agent/world/game_state_reader.hpp"
#include "agent/world/localizer.hpp"
#include "agent/world/player_tracker.hpp"
#include "agent/world/team_message.hpp"
#include "agent/world/vision_processor.hpp"

namespace kicklab::agent {

struct WorldModel::Impl {
  Impl(const robot::RobotModel& model, const Parameters& params, const FieldModel& field_model,
       std::string team_name, std::uint64_t seed)
      : field(field_model),
        game_reader(params.get("world.cycle")),
        body_estimator(model, BodyEstimatorParams::from(params)),
        vision_processor(model, field, team_name),
        localizer(field, LocalizerParams::from(params), seed),
        ball_filter(BallFilterParams::from(params)),
        player_tracker(PlayerTrackerParams::from(params), team_name),
        say_slot_cycles(static_cast<long>(params.get("world.team_message.slot_cycles"))),
        say_slots(static_cast<long>(params.get("world.team_message.slots"))),
        cycle(params.get("world.cycle")) {
    game.team_name = std::move(team_name);
  }
  FieldModel field;  // a copy: the modules keep references to it
  GameStateReader game_reader;
  BodyEstimator body_estimator;
  VisionProcessor vision_processor;
  Localizer localizer;
  BallFilter ball_filter;
  PlayerTracker player_tracker;
  long say_slot_cycles, say_slots;
  double cycle;
  GameInfo game;
  BodyState body;
  VisionFrame vision;
  SelfPose self;
  BallEstimate ball;
  Players players;
};

WorldModel::WorldModel(const robot::RobotModel& model, const Parameters& params, const FieldModel& field,
                       std::string team_name, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(model, params, field, std::move(team_name), seed)) {}

WorldModel::~WorldModel() = default;

void WorldModel::update(const protocol::Perception& perception, const Odometry& odometry) {
  Impl& m = *impl_;
  m.game_reader.update(perception, m.game);
  m.body_estimator.update(perception, m.game, m.body);
  m.vision_processor.update(perception, m.game, m.body, m.vision);
  m.localizer.update(m.game, m.vision, odometry, m.self);
  m.ball_filter.update(m.game, m.vision, m.self, m.ball);
  m.player_tracker.update(perception, m.game, m.vision, m.self, m.players);
}

void WorldModel::on_beam(double x, double y, double rot_deg) {
  impl_->localizer.reset({x, y}, rot_deg * std::numbers::pi / 180.0, impl_->game.server_time,
                           impl_->self);
}

const GameInfo& WorldModel::game() const { return impl_->game; }
const BodyState& WorldModel::body() const { return impl_->body; }
const VisionFrame& WorldModel::vision() const { return impl_->vision; }
const SelfPose& WorldModel::self() const { return impl_->self; }
const BallEstimate& WorldModel::ball() const { return impl_->ball; }
const Players& WorldModel::players() const { return impl_->players; }
double WorldModel::torso_height() const { return impl_->vision_processor.torso_height(); }

std::vector<ModuleInfo> WorldModel::modules() {
  return {module_info<GameStateReader>(), module_info<BodyEstimator>(), module_info<VisionProcessor>(),
          module_info<Localizer>(),       module_info<BallFilter>(),    module_info<PlayerTracker>()};
}

std::vector<std::string_view> WorldModel::inputs() { return {PerceptionInput::kName}; }

std::string WorldModel::team_message(const std::optional<RoleSuggestion>& roles) const {
  const Impl& m = *impl_;
  if (m.game.unum < 1 || m.game.unum > 11 || m.say_slot_cycles < 1 || m.say_slots < 1) return {};
  const long now = std::lround(m.game.server_time / m.cycle);
  if (now % (m.say_slot_cycles * m.say_slots) != m.say_slot_cycles * ((m.game.unum - 1) % m.say_slots)) return {};
  TeamMessage t;
  t.unum = m.game.unum;
  t.game_time = m.game.game_time;
  t.position = m.self.position;
  t.fallen = m.body.fall != FallState::Upright;
  t.ball_known = m.ball.known;
  t.ball = m.ball.position;
  // The ball's last sighting as game time: server and game clocks run together while the game runs.
  t.ball_seen_time = m.game.game_time - (m.game.server_time - m.ball.last_seen_time);
  t.roles = roles;
  return encode_team_message(t);
}

}  // namespace kicklab::agent
