#include "agent/world/ball_filter.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace kicklab::agent {

BallFilterParams BallFilterParams::from(const Parameters& p) {
  BallFilterParams b;
  b.decay_rate = p.get("world.ball.decay_rate");
  b.sigma = p.get("world.ball.sigma");
  b.sigma_rel = p.get("world.ball.sigma_rel");
  b.process_position = p.get("world.ball.process_position");
  b.process_velocity = p.get("world.ball.process_velocity");
  b.initial_velocity_std = p.get("world.ball.initial_velocity_std");
  b.gate_sigmas = p.get("world.ball.gate_sigmas");
  return b;
}

void BallFilter::predict(double dt, BallEstimate& ball) const {
  ball.decay_rate = params_.decay_rate;
  if (!ball.known || dt <= 0.0) return;
  const double k = params_.decay_rate;
  const double e = std::exp(-k * dt);
  const double a = k > 0.0 ? (1.0 - e) / k : dt;
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = a;
  f(2, 2) = f(3, 3) = e;
  Eigen::Vector4d x;
  x << ball.position, ball.velocity;
  x = f * x;
  ball.position = x.head<2>();
  ball.velocity = x.tail<2>();
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  q(0, 0) = q(1, 1) = params_.process_position * dt;
  q(2, 2) = q(3, 3) = params_.process_velocity * dt;
  ball.covariance = f * ball.covariance * f.transpose() + q;
}

void BallFilter::measure(const Eigen::Vector2d& z, double sigma, double time, BallEstimate& ball) const {
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * sigma * sigma;
  auto restart = [&] {
    ball.position = z;
    ball.velocity.setZero();
    ball.covariance.setZero();
    ball.covariance.topLeftCorner<2, 2>() = r;
    ball.covariance(2, 2) = ball.covariance(3, 3) = params_.initial_velocity_std * params_.initial_velocity_std;
    ball.known = true;
  };
  if (!ball.known) {
    restart();
  } else {
    const Eigen::Vector2d innovation = z - ball.position;
    const Eigen::Matrix2d s = ball.covariance.topLeftCorner<2, 2>() + r;
    const double mahalanobis = std::sqrt(innovation.dot(s.ldlt().solve(innovation)));
    if (mahalanobis > params_.gate_sigmas) {
      restart();
    } else {
      // H = [I 0]: the gain is the covariance's first two columns times S^-1.
      const Eigen::Matrix<double, 4, 2> k = ball.covariance.leftCols<2>() * s.inverse();
      Eigen::Vector4d x;
      x << ball.position, ball.velocity;
      x += k * innovation;
      ball.position = x.head<2>();
      ball.velocity = x.tail<2>();
      Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
      h(0, 0) = h(1, 1) = 1.0;
      ball.covariance = (Eigen::Matrix4d::Identity() - k * h) * ball.covariance;
    }
  }
  ball.last_seen_time = time;
  ball.seen_now = true;
}

void BallFilter::update(const GameInfo& game, const VisionFrame& vision, const SelfPose& self, BallEstimate& ball) {
  ball.seen_now = false;
  predict(game.dt, ball);
  if (!vision.seen || !vision.ball) return;
  const Eigen::Vector2d ground = vision.ball->head<2>();
  const double sigma = params_.sigma + params_.sigma_rel * ground.norm();
  measure(self.to_team(ground), sigma, game.server_time, ball);
}

}  // namespace kicklab::agent
