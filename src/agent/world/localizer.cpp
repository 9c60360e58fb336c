#include "agent/world/localizer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace kicklab::agent {

namespace {

constexpr double kPi = std::numbers::pi;
// Two landmarks closer together than this (m, as seen) give no usable heading.
constexpr double kMinTriangulationBase = 0.5;

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// Ground point -> team point for a pose (see SelfPose::to_team), and its derivative by the heading.
// The _cs form takes cos and sin of the heading, computed once for the many points seen from one pose.
Eigen::Vector2d to_team_cs(const Eigen::Vector2d& p, double c, double s, const Eigen::Vector2d& g) {
  return p + Eigen::Vector2d(s * g.x() + c * g.y(), -c * g.x() + s * g.y());
}
Eigen::Vector2d to_team(const Eigen::Vector2d& p, double h, const Eigen::Vector2d& g) {
  return to_team_cs(p, std::cos(h), std::sin(h), g);
}
Eigen::Vector2d to_team_dh_cs(double c, double s, const Eigen::Vector2d& g) {
  return {c * g.x() - s * g.y(), s * g.x() + c * g.y()};
}

Eigen::Vector2d nearest_on_segment(const Eigen::Vector2d& p, const FieldLine& l) {
  const Eigen::Vector2d d = l.b - l.a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - l.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return l.a + t * d;
}

// Squared distance from p to a segment's axis-aligned bounding box: never more than to the segment, so a
// line whose box is no nearer than the best distance so far cannot be the nearest (most of the field's 21
// lines are skipped at the price of a few comparisons).
double box_distance2(const Eigen::Vector2d& p, const FieldLine& l) {
  const double dx = std::max({std::min(l.a.x(), l.b.x()) - p.x(), p.x() - std::max(l.a.x(), l.b.x()), 0.0});
  const double dy = std::max({std::min(l.a.y(), l.b.y()) - p.y(), p.y() - std::max(l.a.y(), l.b.y()), 0.0});
  return dx * dx + dy * dy;
}

// The smallest squared distance from p to a line when it is below `bound` (and the nearest point in
// `nearest`), else `bound` (and `nearest` untouched).
double nearest_line_distance2(const Eigen::Vector2d& p, const std::vector<FieldLine>& lines, double bound,
                              Eigen::Vector2d& nearest) {
  double best = bound;
  for (const FieldLine& l : lines) {
    if (box_distance2(p, l) >= best) continue;
    const Eigen::Vector2d q = nearest_on_segment(p, l);
    const double d2 = (p - q).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = q;
    }
  }
  return best;
}

// A bound a little above the robust cap's distance: a line point no line comes nearer to than this costs the
// cap whatever its exact distance, so no line beyond it needs to be looked at.
constexpr double kCapBoundMargin = 1e-6;

// The field lines that can come within sqrt(reach2) of a point, by the point's cell of a grid over the lines'
// extent: built once per vision frame, it leaves two or three of the 21 lines to measure per line point and
// particle. A line left out of a cell is farther than sqrt(reach2) from all of it, so the nearest distance
// below sqrt(reach2) is the same as over all lines (outside the grid all lines are looked at).
class LineGrid {
 public:
  LineGrid(const std::vector<FieldLine>& lines, double reach2) : lines_(lines), reach2_(reach2) {
    const double reach = std::sqrt(reach2);
    lo_ = hi_ = lines.empty() ? Eigen::Vector2d::Zero() : lines.front().a;
    for (const FieldLine& l : lines) {
      lo_ = lo_.cwiseMin(l.a).cwiseMin(l.b);
      hi_ = hi_.cwiseMax(l.a).cwiseMax(l.b);
    }
    lo_ -= Eigen::Vector2d::Constant(reach);
    hi_ += Eigen::Vector2d::Constant(reach);
    nx_ = static_cast<int>(std::ceil((hi_.x() - lo_.x()) / kCell)) + 1;
    ny_ = static_cast<int>(std::ceil((hi_.y() - lo_.y()) / kCell)) + 1;
    start_.reserve(static_cast<std::size_t>(nx_ * ny_) + 1);
    for (int ix = 0; ix < nx_; ++ix) {
      for (int iy = 0; iy < ny_; ++iy) {
        start_.push_back(static_cast<int>(index_.size()));
        const Eigen::Vector2d c0 =
            lo_ + kCell * Eigen::Vector2d(ix, iy) - Eigen::Vector2d::Constant(kCellMargin);
        const Eigen::Vector2d c1 = c0 + Eigen::Vector2d::Constant(kCell + 2.0 * kCellMargin);
        for (std::size_t i = 0; i < lines.size(); ++i) {
          const FieldLine& l = lines[i];
          const double dx =
              std::max({std::min(l.a.x(), l.b.x()) - c1.x(), c0.x() - std::max(l.a.x(), l.b.x()), 0.0});
          const double dy =
              std::max({std::min(l.a.y(), l.b.y()) - c1.y(), c0.y() - std::max(l.a.y(), l.b.y()), 0.0});
          if (dx * dx + dy * dy < reach2_) index_.push_back(static_cast<int>(i));
        }
      }
    }
    start_.push_back(static_cast<int>(index_.size()));
  }

  // As nearest_line_distance2 (for a bound above reach2 or a point off the grid it is that).
  double nearest_distance2(const Eigen::Vector2d& p, double bound) const {
    Eigen::Vector2d unused;
    const double fx = (p.x() - lo_.x()) / kCell, fy = (p.y() - lo_.y()) / kCell;
    if (bound > reach2_ || !(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) {
      return nearest_line_distance2(p, lines_, bound, unused);
    }
    const int cell = static_cast<int>(fx) * ny_ + static_cast<int>(fy);
    double best = bound;
    const auto first = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell)]);
    const auto last = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell) + 1]);
    for (std::size_t k = first; k < last; ++k) {
      const FieldLine& l = lines_[static_cast<std::size_t>(index_[k])];
      if (box_distance2(p, l) >= best) continue;
      const Eigen::Vector2d q = nearest_on_segment(p, l);
      best = std::min(best, (p - q).squaredNorm());
    }
    return best;
  }

 private:
  static constexpr double kCell = 1.0;         // m: a few lines per cell at line points' cap distances
  static constexpr double kCellMargin = 1e-3;  // m: cells overlap a little against rounding at their edges
  const std::vector<FieldLine>& lines_;
  double reach2_;
  Eigen::Vector2d lo_, hi_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_;  // per cell (x-major): its first entry in index_; one more at the end
  std::vector<int> index_;  // line numbers
};

// The robust bound of a line point's squared distance (see Localizer::cost).
double line_bound(const LocalizerObservation& o, double cap) {
  return cap * o.sigma * o.sigma * (1.0 + kCapBoundMargin);
}

// Localizer::cost, with the lines looked up in `grid` when there is one.
double pose_cost(const Eigen::Vector2d& position, double heading, std::span<const LocalizerObservation> obs,
                 const std::vector<FieldLine>& lines, double cap, const LineGrid* grid) {
  const double c = std::cos(heading), s = std::sin(heading);
  double sum = 0.0;
  for (const LocalizerObservation& o : obs) {
    const Eigen::Vector2d t = to_team_cs(position, c, s, o.ground);
    double r = 0.0;
    if (o.landmark) {
      r = (t - *o.landmark).norm();
    } else {
      const double bound = line_bound(o, cap);
      Eigen::Vector2d unused;
      const double d2 = grid != nullptr ? grid->nearest_distance2(t, bound)
                                        : nearest_line_distance2(t, lines, bound, unused);
      if (d2 >= bound) {  // beyond the cap from every line
        sum += cap;
        continue;
      }
      r = std::sqrt(d2);
    }
    sum += std::min(r * r / (o.sigma * o.sigma), cap);
  }
  return sum;
}

}  // namespace

LocalizerParams LocalizerParams::from(const Parameters& p) {
  LocalizerParams l;
  l.particles = static_cast<int>(p.get("world.localizer.particles"));
  l.beam_std_xy = p.get("world.localizer.beam_std_xy");
  l.beam_std_heading = p.get("world.localizer.beam_std_heading");
  l.odom_std_xy = p.get("world.localizer.odom_std_xy");
  l.odom_std_xy_rel = p.get("world.localizer.odom_std_xy_rel");
  l.odom_std_heading = p.get("world.localizer.odom_std_heading");
  l.odom_std_heading_rel = p.get("world.localizer.odom_std_heading_rel");
  l.landmark_sigma = p.get("world.localizer.landmark_sigma");
  l.landmark_sigma_rel = p.get("world.localizer.landmark_sigma_rel");
  l.line_sigma = p.get("world.localizer.line_sigma");
  l.line_sigma_rel = p.get("world.localizer.line_sigma_rel");
  l.line_max_ground_z = p.get("world.localizer.line_max_ground_z");
  l.line_max_points = static_cast<int>(p.get("world.localizer.line_max_points"));
  l.outlier_sigmas = p.get("world.localizer.outlier_sigmas");
  l.jitter_xy = p.get("world.localizer.jitter_xy");
  l.jitter_heading = p.get("world.localizer.jitter_heading");
  l.poor_fit = p.get("world.localizer.poor_fit");
  l.reseed_fraction = p.get("world.localizer.reseed_fraction");
  l.refine_iterations = static_cast<int>(p.get("world.localizer.refine_iterations"));
  l.refine_prior_xy = p.get("world.localizer.refine_prior_xy");
  l.refine_prior_heading = p.get("world.localizer.refine_prior_heading");
  l.feedback_fraction = p.get("world.localizer.feedback_fraction");
  l.localized_spread = p.get("world.localizer.localized_spread");
  l.localized_timeout = p.get("world.localizer.localized_timeout");
  l.beam_settle = p.get("world.localizer.beam_settle");
  if (l.particles < 1) throw ParameterError("world.localizer.particles must be at least 1");
  return l;
}

Localizer::Localizer(const FieldModel& field, LocalizerParams params, std::uint64_t seed)
    : field_(field), params_(params), rng_(seed) {
  spread_uniformly();
}

void Localizer::spread_uniformly() {
  std::uniform_real_distribution<double> x(-field_.length / 2.0, field_.length / 2.0);
  std::uniform_real_distribution<double> y(-field_.width / 2.0, field_.width / 2.0);
  std::uniform_real_distribution<double> h(-kPi, kPi);
  particles_.resize(static_cast<std::size_t>(params_.particles));
  for (Particle& p : particles_) {
    p.position = {x(rng_), y(rng_)};
    p.heading = h(rng_);
  }
  weights_.assign(particles_.size(), 1.0 / static_cast<double>(particles_.size()));
  estimate_.reset();
}

void Localizer::reset(const Eigen::Vector2d& position, double heading, double now, SelfPose& self) {
  ignore_vision_until_ = now + params_.beam_settle;
  last_good_time_ = now;
  std::normal_distribution<double> dxy(0.0, params_.beam_std_xy), dh(0.0, params_.beam_std_heading);
  particles_.resize(static_cast<std::size_t>(params_.particles));
  for (Particle& p : particles_) {
    p.position = position + Eigen::Vector2d(dxy(rng_), dxy(rng_));
    p.heading = wrap(heading + dh(rng_));
  }
  weights_.assign(particles_.size(), 1.0 / static_cast<double>(particles_.size()));
  estimate_ = Particle{position, wrap(heading)};
  self.position = position;
  self.heading = wrap(heading);
  self.spread = params_.beam_std_xy;
}

std::optional<Localizer::Particle> Localizer::triangulate(const Eigen::Vector2d& g1, const Eigen::Vector2d& f1,
                                                          const Eigen::Vector2d& g2, const Eigen::Vector2d& f2) {
  const Eigen::Vector2d dg = g2 - g1, df = f2 - f1;
  if (dg.norm() < kMinTriangulationBase || df.norm() < kMinTriangulationBase) return std::nullopt;
  // team = p + R(heading - 90 deg) ground
  const double phi = std::atan2(df.y(), df.x()) - std::atan2(dg.y(), dg.x());
  const double heading = wrap(phi + kPi / 2.0);
  const Eigen::Vector2d rotated = to_team(Eigen::Vector2d::Zero(), heading, g1);
  return Particle{f1 - rotated, heading};
}

std::vector<LocalizerObservation> Localizer::observations(const GameInfo& game, const VisionFrame& vision) const {
  std::vector<LocalizerObservation> obs;
  const double flip = game.side == protocol::Side::Right ? -1.0 : 1.0;
  for (const SeenLandmark& l : vision.landmarks) {
    LocalizerObservation o;
    o.ground = l.ground.head<2>();
    o.landmark = Eigen::Vector2d(flip * l.field.x(), flip * l.field.y());
    o.sigma = params_.landmark_sigma + params_.landmark_sigma_rel * o.ground.norm();
    obs.push_back(o);
  }
  std::vector<Eigen::Vector2d> points;
  for (const SeenLine& l : vision.lines) {
    for (const Eigen::Vector3d* e : {&l.a, &l.b}) {
      if (std::abs(e->z()) <= params_.line_max_ground_z) points.push_back(e->head<2>());
    }
  }
  // An even subset when there are more end points than the budget.
  const std::size_t budget = static_cast<std::size_t>(std::max(params_.line_max_points, 0));
  const std::size_t n = std::min(points.size(), budget);
  for (std::size_t i = 0; i < n; ++i) {
    LocalizerObservation o;
    o.ground = points[i * points.size() / n];
    o.sigma = params_.line_sigma + params_.line_sigma_rel * o.ground.norm();
    obs.push_back(o);
  }
  return obs;
}

double Localizer::nearest_line_residual(const Eigen::Vector2d& team, Eigen::Vector2d* normal) const {
  Eigen::Vector2d best_q = team;
  const double d = std::sqrt(nearest_line_distance2(team, field_.lines, 1e18, best_q));
  if (normal != nullptr) *normal = d > 1e-12 ? Eigen::Vector2d((team - best_q) / d) : Eigen::Vector2d::Zero();
  return d;
}

double Localizer::cost(const Eigen::Vector2d& position, double heading,
                       std::span<const LocalizerObservation> obs) const {
  const double cap = params_.outlier_sigmas * params_.outlier_sigmas;
  return pose_cost(position, heading, obs, field_.lines, cap, nullptr);
}

void Localizer::predict(const Odometry& odometry) {
  const double moved = odometry.translation.norm();
  std::normal_distribution<double> dxy(0.0, params_.odom_std_xy + params_.odom_std_xy_rel * moved);
  std::normal_distribution<double> dh(
      0.0, params_.odom_std_heading + params_.odom_std_heading_rel * std::abs(odometry.rotation));
  for (Particle& p : particles_) {
    const Eigen::Vector2d step = odometry.translation + Eigen::Vector2d(dxy(rng_), dxy(rng_));
    p.position = to_team(p.position, p.heading, step);
    p.heading = wrap(p.heading + odometry.rotation + dh(rng_));
  }
  if (estimate_) {
    estimate_->position = to_team(estimate_->position, estimate_->heading, odometry.translation);
    estimate_->heading = wrap(estimate_->heading + odometry.rotation);
  }
}

void Localizer::weigh_and_resample(std::span<const LocalizerObservation> obs) {
  const std::size_t n = particles_.size();
  const double cap = params_.outlier_sigmas * params_.outlier_sigmas;
  double reach2 = 0.0;
  for (const LocalizerObservation& o : obs) {
    if (!o.landmark) reach2 = std::max(reach2, line_bound(o, cap));
  }
  const LineGrid grid(field_.lines, reach2);
  std::vector<double> log_w(n);
  for (std::size_t i = 0; i < n; ++i) {
    log_w[i] = -0.5 * pose_cost(particles_[i].position, particles_[i].heading, obs, field_.lines, cap, &grid);
  }
  const double top = *std::max_element(log_w.begin(), log_w.end());
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += weights_[i] = std::exp(log_w[i] - top);
  for (double& w : weights_) w /= total;

  // Low-variance (systematic) resampling: one random offset, n equally spaced pointers.
  std::vector<Particle> next;
  next.reserve(n);
  std::uniform_real_distribution<double> u(0.0, 1.0 / static_cast<double>(n));
  const double r = u(rng_);
  double c = weights_[0];
  std::size_t i = 0;
  std::normal_distribution<double> jxy(0.0, params_.jitter_xy), jh(0.0, params_.jitter_heading);
  for (std::size_t m = 0; m < n; ++m) {
    const double target = r + static_cast<double>(m) / static_cast<double>(n);
    while (target > c && i + 1 < n) c += weights_[++i];
    Particle p = particles_[i];
    p.position += Eigen::Vector2d(jxy(rng_), jxy(rng_));
    p.heading = wrap(p.heading + jh(rng_));
    next.push_back(p);
  }
  particles_ = std::move(next);
  weights_.assign(n, 1.0 / static_cast<double>(n));
}

void Localizer::reseed(std::span<const LocalizerObservation> obs, int count) {
  std::vector<const LocalizerObservation*> marks;
  for (const LocalizerObservation& o : obs) {
    if (o.landmark) marks.push_back(&o);
  }
  std::uniform_int_distribution<std::size_t> pick(0, particles_.size() - 1);
  std::uniform_real_distribution<double> x(-field_.length / 2.0, field_.length / 2.0);
  std::uniform_real_distribution<double> y(-field_.width / 2.0, field_.width / 2.0);
  std::uniform_real_distribution<double> h(-kPi, kPi);
  std::normal_distribution<double> jxy(0.0, params_.beam_std_xy), jh(0.0, params_.beam_std_heading);
  for (int k = 0; k < count; ++k) {
    Particle& p = particles_[pick(rng_)];
    std::optional<Particle> t;
    if (marks.size() >= 2) {
      std::uniform_int_distribution<std::size_t> m(0, marks.size() - 1);
      const std::size_t a = m(rng_);
      std::size_t b = m(rng_);
      if (b == a) b = (a + 1) % marks.size();
      t = triangulate(marks[a]->ground, *marks[a]->landmark, marks[b]->ground, *marks[b]->landmark);
    }
    if (t) {
      p.position = t->position + Eigen::Vector2d(jxy(rng_), jxy(rng_));
      p.heading = wrap(t->heading + jh(rng_));
    } else {
      p.position = {x(rng_), y(rng_)};
      p.heading = h(rng_);
    }
  }
}

Localizer::Particle Localizer::mean() const {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    p += weights_[i] * particles_[i].position;
    s += weights_[i] * std::sin(particles_[i].heading);
    c += weights_[i] * std::cos(particles_[i].heading);
  }
  return {p, std::atan2(s, c)};
}

Localizer::Particle Localizer::refine(Particle start, std::span<const LocalizerObservation> obs) const {
  Particle x = start;
  for (int it = 0; it < params_.refine_iterations; ++it) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    auto add = [&](const Eigen::RowVector3d& j, double r, double w) {
      h += w * j.transpose() * j;
      g += w * j.transpose() * r;
    };
    const double c = std::cos(x.heading), s = std::sin(x.heading);
    for (const LocalizerObservation& o : obs) {
      const Eigen::Vector2d t = to_team_cs(x.position, c, s, o.ground);
      const Eigen::Vector2d dh = to_team_dh_cs(c, s, o.ground);
      if (o.landmark) {
        const Eigen::Vector2d r = (t - *o.landmark) / o.sigma;
        const double w = std::min(1.0, params_.outlier_sigmas / std::max(r.norm(), 1e-12));  // Huber
        add(Eigen::RowVector3d(1.0, 0.0, dh.x()) / o.sigma, r.x(), w);
        add(Eigen::RowVector3d(0.0, 1.0, dh.y()) / o.sigma, r.y(), w);
      } else {
        Eigen::Vector2d n;
        const double r = nearest_line_residual(t, &n) / o.sigma;
        const double w = std::min(1.0, params_.outlier_sigmas / std::max(r, 1e-12));
        add(Eigen::RowVector3d(n.x(), n.y(), n.dot(dh)) / o.sigma, r, w);
      }
    }
    const double pxy = 1.0 / params_.refine_prior_xy, ph = 1.0 / params_.refine_prior_heading;
    add(Eigen::RowVector3d(pxy, 0.0, 0.0), pxy * (x.position.x() - start.position.x()), 1.0);
    add(Eigen::RowVector3d(0.0, pxy, 0.0), pxy * (x.position.y() - start.position.y()), 1.0);
    add(Eigen::RowVector3d(0.0, 0.0, ph), ph * wrap(x.heading - start.heading), 1.0);
    const Eigen::Vector3d step = h.ldlt().solve(-g);
    if (!step.allFinite()) break;
    x.position += step.head<2>();
    x.heading = wrap(x.heading + step.z());
    if (step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-6) break;
  }
  return x;
}

void Localizer::update(const GameInfo& game, const VisionFrame& vision, const Odometry& odometry,
                       SelfPose& self) {
  // The team frame turns by 180 degrees when the side becomes Right (the field frame was assumed until then).
  const protocol::Side side = game.side == protocol::Side::Right ? protocol::Side::Right : protocol::Side::Left;
  if (side != side_ && side_ != protocol::Side::None) {
    for (Particle& p : particles_) {
      p.position = -p.position;
      p.heading = wrap(p.heading + kPi);
    }
    if (estimate_) *estimate_ = Particle{-estimate_->position, wrap(estimate_->heading + kPi)};
  }
  side_ = side;

  predict(odometry);
  const bool use_vision = vision.seen && game.server_time > ignore_vision_until_;
  const std::vector<LocalizerObservation> obs = use_vision ? observations(game, vision)
                                                            : std::vector<LocalizerObservation>{};
  if (!obs.empty()) {
    weigh_and_resample(obs);
    Particle best = refine(mean(), obs);
    double best_cost = cost(best.position, best.heading, obs);
    if (estimate_) {
      const Particle other = refine(*estimate_, obs);
      const double other_cost = cost(other.position, other.heading, obs);
      if (other_cost < best_cost) {
        best = other;
        best_cost = other_cost;
      }
    }
    // Landmarks and line points are judged apart: twenty line points that fit a wrong, symmetric pose
    // would otherwise hide the few landmarks that do not.
    std::vector<LocalizerObservation> marks, points;
    for (const LocalizerObservation& o : obs) (o.landmark ? marks : points).push_back(o);
    auto rms = [&](const std::vector<LocalizerObservation>& part) {
      if (part.empty()) return 0.0;
      return std::sqrt(cost(best.position, best.heading, part) / static_cast<double>(part.size()));
    };
    const bool poor = rms(marks) > params_.poor_fit || rms(points) > params_.poor_fit;
    const int n = static_cast<int>(particles_.size());
    if (poor) {
      reseed(obs, static_cast<int>(std::ceil(params_.reseed_fraction * n)));
    } else {
      // A good fit goes back into the cloud, so the filter follows the refined estimate.
      std::uniform_int_distribution<std::size_t> pick(0, particles_.size() - 1);
      for (int k = 0; k < static_cast<int>(std::ceil(params_.feedback_fraction * n)); ++k) {
        particles_[pick(rng_)] = best;
      }
      last_good_time_ = game.server_time;
    }
    estimate_ = best;
    self.last_update_time = game.server_time;
  } else if (!estimate_) {
    estimate_ = mean();
  }

  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const Particle& p : particles_) m += p.position;
  m /= static_cast<double>(particles_.size());
  double var = 0.0;
  for (const Particle& p : particles_) var += (p.position - m).squaredNorm();
  self.spread = std::sqrt(var / static_cast<double>(particles_.size()));
  self.position = estimate_->position;
  self.heading = estimate_->heading;
  self.localized = self.spread < params_.localized_spread &&
                   game.server_time - last_good_time_ < params_.localized_timeout;
}

}  // namespace kicklab::agent
