#include "tasks/go_to_target_task.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "agent/behavior/go_to_target.hpp"
#include "agent/motion/walk/walk_sets.hpp"
#include "tasks/task_settings.hpp"
#include "tasks/walk_course.hpp"

namespace kicklab::tasks {

namespace {

constexpr int kMaxDraws = 50;  // attempts at a target inside the field region before clamping it

// The training-only behaviour that walks the course: GoToTarget toward each leg's target, stand on a stop.
class TargetCourse : public agent::Behavior {
 public:
  TargetCourse(const agent::Parameters& params, std::vector<std::string> sets, std::vector<CourseLeg> legs)
      : base_set_(sets.front()), go_(params, std::move(sets)), legs_(std::move(legs)) {}
  std::string_view name() const override { return "TargetCourse"; }
  bool is_ready(const agent::BehaviorInput&) const override { return true; }
  bool execute(const agent::BehaviorInput& in, agent::BehaviorOutput& out) override {
    while (leg_ + 1 < legs_.size() && time_ >= legs_[leg_].end) ++leg_;
    const CourseLeg& leg = legs_[leg_];
    if (leg.kind == CourseLeg::Kind::Stop) {
      out.motion = agent::stop_request();
    } else if (leg.kind == CourseLeg::Kind::Spin) {
      out.motion.kind = agent::MotionRequest::Kind::Walk;
      out.motion.walk = agent::WalkCommand{0.0, 0.0, leg.turn, base_set_};
    } else {
      if (aimed_ != leg_) {
        go_.set_target(leg.target);  // no final heading: walk and turn toward it at once
        aimed_ = leg_;
      }
      go_.execute(in, out);
    }
    time_ += in.game.dt;
    return false;
  }

 private:
  std::string base_set_;  // what a spin turns with
  agent::GoToTarget go_;
  std::vector<CourseLeg> legs_;
  std::size_t leg_ = 0;
  std::size_t aimed_ = static_cast<std::size_t>(-1);
  double time_ = 0.0;
};

// The track's sample at time t (the last one at or before it; the first for earlier times).
std::size_t sample_at(const std::vector<WalkSample>& track, double t) {
  const auto it = std::upper_bound(track.begin(), track.end(), t,
                                   [](double v, const WalkSample& s) { return v < s.time; });
  return it == track.begin() ? 0 : static_cast<std::size_t>(it - track.begin() - 1);
}

}  // namespace

GoToTargetSettings GoToTargetSettings::from_toml(const toml::table& t, const std::string& origin) {
  using namespace settings;
  check_keys(t,
             {"robot_type", "learned_set", "walk_sets", "duration_s", "start_x", "start_y", "start_spread_m",
              "heading_spread_deg", "settle_time_s", "half_length", "half_width", "quick_probability",
              "long_probability", "quick_leg_s", "long_leg_s", "stop_s", "quick_distance_m", "long_distance_m",
              "stop_grace_s", "stop_weight", "fall_penalty_m", "noise", "held_layers", "spin_probability", "spin_s",
              "check_walks", "check_s"},
             "go-to-target", origin);
  GoToTargetSettings s;
  s.robot_type = settings::robot_type(t, origin);
  s.learned_set = text(t, "learned_set", origin);
  s.walk_sets = texts(t, "walk_sets", origin);
  if (std::find(s.walk_sets.begin(), s.walk_sets.end(), s.learned_set) == s.walk_sets.end()) {
    throw opt::OptError(origin + ": settings.walk_sets must include the learned set '" + s.learned_set +
                        "' (else the candidate is never walked)");
  }
  s.held_layers = settings::held_layers(t, s.walk_sets, s.learned_set, origin);
  s.duration_s = at_least(t, "duration_s", 1.0, origin);
  s.start_x = number(t, "start_x", origin);
  s.start_y = number(t, "start_y", origin);
  s.start_spread_m = at_least(t, "start_spread_m", 0.0, origin);
  s.heading_spread_deg = at_least(t, "heading_spread_deg", 0.0, origin);
  s.settle_time_s = at_least(t, "settle_time_s", 0.0, origin);
  s.half_length = at_least(t, "half_length", 0.5, origin);
  s.half_width = at_least(t, "half_width", 0.5, origin);
  s.quick_probability = at_least(t, "quick_probability", 0.0, origin);
  s.long_probability = at_least(t, "long_probability", 0.0, origin);
  if (t.contains("spin_probability")) s.spin_probability = at_least(t, "spin_probability", 0.0, origin);
  if (t.contains("spin_s")) s.spin_s = range(t, "spin_s", origin);
  if (s.quick_probability + s.long_probability + s.spin_probability > 1.0) {
    throw opt::OptError(origin +
                        ": settings.quick_probability + long_probability + spin_probability must be <= 1 (the rest: "
                        "stops)");
  }
  s.quick_leg_s = range(t, "quick_leg_s", origin);
  s.long_leg_s = range(t, "long_leg_s", origin);
  s.stop_s = range(t, "stop_s", origin);
  s.quick_distance_m = range(t, "quick_distance_m", origin);
  s.long_distance_m = range(t, "long_distance_m", origin);
  s.stop_grace_s = at_least(t, "stop_grace_s", 0.0, origin);
  s.stop_weight = at_least(t, "stop_weight", 0.0, origin);
  s.fall_penalty_m = at_least(t, "fall_penalty_m", 0.0, origin);
  s.noise = boolean(t, "noise", origin);
  if (t.contains("check_walks")) {
    const double n = at_least(t, "check_walks", 0.0, origin);
    if (n != std::floor(n) || n > static_cast<double>(kInstallWalks.size())) {
      throw opt::OptError(origin + ": settings.check_walks must be a whole number 0..7 (the install rule's walks)");
    }
    s.check_walks = static_cast<int>(n);
  }
  if (t.contains("check_s")) s.check_s = at_least(t, "check_s", 0.5, origin);
  return s;
}

std::vector<CourseLeg> make_target_course(const GoToTargetSettings& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](const std::array<double, 2>& r) { return r[0] + (r[1] - r[0]) * unit(rng); };
  std::vector<CourseLeg> legs;
  Eigen::Vector2d from(s.start_x, s.start_y);
  double t = 0.0;
  while (t < s.duration_s) {
    CourseLeg leg;
    const double pick = unit(rng);
    const double to_long = s.quick_probability + s.long_probability;
    leg.kind = pick < s.quick_probability             ? CourseLeg::Kind::Quick
               : pick < to_long                       ? CourseLeg::Kind::Long
               : pick < to_long + s.spin_probability  ? CourseLeg::Kind::Spin
                                                      : CourseLeg::Kind::Stop;
    leg.start = t;
    const bool quick = leg.kind == CourseLeg::Kind::Quick;
    const bool spin = leg.kind == CourseLeg::Kind::Spin;
    leg.end = t + uniform(leg.kind == CourseLeg::Kind::Stop ? s.stop_s
                          : spin                            ? s.spin_s
                          : quick                           ? s.quick_leg_s
                                                            : s.long_leg_s);
    if (spin) leg.turn = unit(rng) < 0.5 ? 1.0 : -1.0;
    if (leg.kind == CourseLeg::Kind::Quick || leg.kind == CourseLeg::Kind::Long) {
      const std::array<double, 2>& distance = quick ? s.quick_distance_m : s.long_distance_m;
      Eigen::Vector2d target = from;
      for (int i = 0; i < kMaxDraws; ++i) {
        const double bearing = 2.0 * std::numbers::pi * unit(rng);
        target = from + uniform(distance) * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
        if (std::abs(target.x()) <= s.half_length && std::abs(target.y()) <= s.half_width) break;
      }
      target.x() = std::clamp(target.x(), -s.half_length, s.half_length);
      target.y() = std::clamp(target.y(), -s.half_width, s.half_width);
      leg.target = target;
      from = target;
    }
    legs.push_back(leg);
    t = leg.end;
  }
  legs.back().end = s.duration_s;
  return legs;
}

GoToTargetResult score_target_course(const GoToTargetSettings& s, std::vector<CourseLeg> legs, WalkRunResult walk) {
  GoToTargetResult r;
  r.fell = walk.fell;
  const std::vector<WalkSample>& track = walk.track;
  if (!track.empty()) {
    const double last = track.back().time;
    for (const CourseLeg& leg : legs) {
      if (leg.start >= last) break;
      const std::size_t a = sample_at(track, leg.start);
      const std::size_t b = sample_at(track, std::min(leg.end, last));
      if (leg.kind == CourseLeg::Kind::Stop) {
        const std::size_t from = sample_at(track, std::min(leg.start + s.stop_grace_s, leg.end));
        for (std::size_t i = from + 1; i <= b; ++i) r.stop_moved_m += (track[i].position - track[i - 1].position).norm();
      } else if (leg.kind == CourseLeg::Kind::Spin) {
        // scores nothing: only its fall counts
      } else {
        r.progress_m += (track[a].position - leg.target).norm() - (track[b].position - leg.target).norm();
      }
    }
  }
  r.fitness = r.progress_m - s.stop_weight * r.stop_moved_m - (r.fell ? s.fall_penalty_m : 0.0);
  r.legs = std::move(legs);
  r.walk = std::move(walk);
  return r;
}

std::vector<OtherWalk> draw_check_walks(const GoToTargetSettings& s, std::uint64_t seed) {
  std::vector<OtherWalk> ways(kInstallWalks.begin(), kInstallWalks.end());
  std::mt19937_64 rng(seed ^ 0x636865636b57616cULL);  // "checkWal": apart from the course's draws
  std::shuffle(ways.begin(), ways.end(), rng);
  ways.resize(static_cast<std::size_t>(std::clamp(s.check_walks, 0, static_cast<int>(ways.size()))));
  return ways;
}

GoToTargetTask::GoToTargetTask(GoToTargetSettings settings, std::vector<std::string> parameters,
                               const std::vector<double>& initial, std::filesystem::path data_dir)
    : settings_(std::move(settings)), parameters_(std::move(parameters)), data_dir_(std::move(data_dir)) {
  check_walk_candidate("go-to-target", settings_.robot_type, data_dir_,
                       walk_task_layers(settings_.held_layers, settings_.learned_set, walk_layer(initial)),
                       settings_.walk_sets);
}

std::map<std::string, std::string> walk_task_layers(const std::map<std::string, std::string>& held_layers,
                                                    const std::string& learned_set, const std::string& layer) {
  std::map<std::string, std::string> layers = held_layers;
  layers[learned_set] = layer;
  return layers;
}

void check_walk_candidate(const std::string& task, int robot_type, const std::filesystem::path& data_dir,
                          const std::map<std::string, std::string>& layers,
                          const std::vector<std::string>& walk_sets) {
  try {
    const agent::walk::WalkSets sets = agent::walk::load_walk_sets(robot_type, data_dir, {}, layers);
    for (const std::string& set : walk_sets) {
      if (!sets.contains(set)) throw opt::OptError(task + ": settings.walk_sets names '" + set + "', not a walk set");
    }
  } catch (const agent::walk::WalkParamsError& e) {
    throw opt::OptError(task + ": " + e.what());
  }
}

std::string GoToTargetTask::walk_layer(const std::vector<double>& x) const {
  return walk_candidate_layer("go-to-target", parameters_, x);
}

std::string walk_candidate_layer(std::string_view task, const std::vector<std::string>& names,
                                 const std::vector<double>& x) {
  if (x.size() != names.size()) {
    throw std::invalid_argument(fmt::format("{}: {} parameters for a space of {}", task, x.size(), names.size()));
  }
  return parameter_lines(names, x);
}

std::string walk_set_params(std::string_view task, const std::string& set, int robot_type,
                            const opt::SearchSpace& space, const std::vector<double>& x) {
  // A walk parameter layer for the set: data/params/walk/type<N>/<set>.toml or `--walk-params`.
  return fmt::format("# {}: the walk set '{}' learned for robot type {} (release names and units)\n", task, set,
                     robot_type) +
         parameter_lines(space.names(), x);
}

GoToTargetResult GoToTargetTask::run(const std::vector<double>& x, std::uint64_t seed) const {
  const GoToTargetSettings& s = settings_;
  std::vector<CourseLeg> legs = make_target_course(s, seed);
  WalkRunConfig run;
  run.robot_type = s.robot_type;
  run.seed = seed;
  run.noise = s.noise;
  run.settle_time = s.settle_time_s;
  run.duration = s.duration_s;
  run.start = Eigen::Vector2d(s.start_x, s.start_y);
  run.start_spread = s.start_spread_m;
  run.heading_spread_deg = s.heading_spread_deg;
  run.stop_after_fall = true;
  run.data_dir = data_dir_;
  run.walk_set_layers = walk_task_layers(s.held_layers, s.learned_set, walk_layer(x));
  const agent::Parameters params = behavior_parameters(s.robot_type, data_dir_);
  const std::vector<std::string> sets = s.walk_sets;
  run.task = [&params, sets, legs]() -> std::unique_ptr<agent::Behavior> {
    return std::make_unique<TargetCourse>(params, sets, legs);
  };
  GoToTargetResult r = score_target_course(s, std::move(legs), run_walk(run));

  ForwardSpeedConfig check;
  check.robot_type = s.robot_type;
  check.set = s.learned_set;
  check.walk_set_layers = run.walk_set_layers;
  check.window_s = s.check_s;
  check.seed = seed;
  check.data_dir = data_dir_;
  for (const OtherWalk walk : draw_check_walks(s, seed)) {
    ++r.check_runs;
    if (!other_walk_run(check, walk, 0).fell) continue;
    ++r.check_falls;
    r.check_fell.push_back(fmt::format("{} seed {}", other_walk_name(walk), seed));
    r.fitness -= s.fall_penalty_m;
  }
  return r;
}

opt::TrialOutcome GoToTargetTask::trial(const std::vector<double>& x, std::uint64_t seed) {
  const GoToTargetResult r = run(x, seed);
  return {r.fitness, !r.fell && r.check_falls == 0};
}

std::string GoToTargetTask::format_params(const opt::SearchSpace& space, const std::vector<double>& x) const {
  return walk_set_params("go-to-target", settings_.learned_set, settings_.robot_type, space, x);
}

std::unique_ptr<GoToTargetTask> make_go_to_target_task(const opt::TaskFile& file) {
  GoToTargetSettings settings = GoToTargetSettings::from_toml(file.settings, file.path.string());
  return built_for_file(file, "go-to-target", [&] {
    return std::make_unique<GoToTargetTask>(std::move(settings), file.space.names(), file.space.initial());
  });
}

}  // namespace kicklab::tasks
