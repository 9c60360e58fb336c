#include "server/server.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "server/listen.hpp"

namespace kicklab::server {

namespace {

std::string endpoint_text(const asio::ip::tcp::socket& s) {
  asio::error_code ec;
  const auto ep = s.remote_endpoint(ec);
  if (ec) return "unknown peer";
  return fmt::format("{}:{}", ep.address().to_string(), ep.port());
}

double seconds(std::chrono::nanoseconds d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Server::Server(ServerOptions options)
    : options_(std::move(options)), sim_(options_.simulation), work_(asio::make_work_guard(io_)) {
  if (options_.listen) {
    agent_acceptor_.emplace(make_acceptor(io_, options_.bind, options_.agent_port));
    monitor_acceptor_.emplace(make_acceptor(io_, options_.bind, options_.monitor_port));
    accept_agent();
    accept_monitor();
  }
  sim_.set_perception_sink([this](AgentId id, const std::string& message) {
    auto it = agent_sessions_.find(id);
    if (it != agent_sessions_.end()) it->second->send(message);
  });
}

Server::~Server() {
  for (auto& [id, s] : agent_sessions_) s->close();
  for (auto& [id, s] : monitors_) s->close();
}

std::uint16_t Server::agent_port() const {
  return agent_acceptor_ ? agent_acceptor_->local_endpoint().port() : 0;
}
std::uint16_t Server::monitor_port() const {
  return monitor_acceptor_ ? monitor_acceptor_->local_endpoint().port() : 0;
}

AgentId Server::add_inprocess_agent(std::unique_ptr<InProcessAgent> agent) {
  return sim_.connect_inprocess(std::move(agent));
}

void Server::stop() {
  stop_ = true;
  asio::post(io_, [] {});  // wakes a waiting loop
}

void Server::accept_agent() {
  agent_acceptor_->async_accept([this](const asio::error_code& ec, asio::ip::tcp::socket socket) {
    if (!ec) {
      const std::string peer = endpoint_text(socket);
      if (agent_sessions_.size() >= options_.max_connections) {
        sim_.fault_log().report(peer,
                                fmt::format("refused: {} agent connections already", agent_sessions_.size()));
        asio::error_code ignored;
        socket.close(ignored);
      } else {
        auto session = std::make_shared<Session>(std::move(socket), peer);
        const AgentId id = sim_.connect(peer);
        agent_sessions_[id] = session;
        session->start(Session::Handlers{
            [this, id](const std::string& payload) { sim_.receive(id, payload); },
            [this, id](CloseReason reason, const std::string& detail) {
              const std::string what = detail.empty()
                                           ? std::string(close_reason_text(reason))
                                           : fmt::format("{} ({})", close_reason_text(reason), detail);
              if (reason == CloseReason::PeerClosed) {
                sim_.fault_log().info(sim_.describe(id), what);
              } else {
                sim_.report_fault(id, what + "; dropped");
              }
              agent_sessions_.erase(id);
              sim_.disconnect(id);
            }});
      }
    }
    if (agent_acceptor_->is_open()) accept_agent();
  });
}

void Server::accept_monitor() {
  monitor_acceptor_->async_accept([this](const asio::error_code& ec, asio::ip::tcp::socket socket) {
    if (!ec) {
      const std::string peer = "monitor " + endpoint_text(socket);
      auto session = std::make_shared<Session>(std::move(socket), peer);
      const std::uint64_t id = next_monitor_++;
      monitors_[id] = session;
      if (monitors_.size() == 1 && !monitor_observer_) {
        // Monitor text is built only while someone watches.
        sim_.set_monitor_sink(
            [this](const std::string& message, bool full) { send_to_monitors(message, full); });
      }
      sim_.request_full_state();  // the next monitor frame is a full state (for everyone)
      session->start(Session::Handlers{
          [this, peer](const std::string& payload) { sim_.receive_trainer(payload, peer); },
          [this, id, peer](CloseReason reason, const std::string& detail) {
            const std::string what = detail.empty()
                                         ? std::string(close_reason_text(reason))
                                         : fmt::format("{} ({})", close_reason_text(reason), detail);
            if (reason == CloseReason::PeerClosed) {
              sim_.fault_log().info(peer, what);
            } else {
              sim_.fault_log().report(peer, what + "; dropped");
            }
            monitors_.erase(id);
            if (monitors_.empty() && !monitor_observer_) sim_.set_monitor_sink(nullptr);
          }});
    }
    if (monitor_acceptor_->is_open()) accept_monitor();
  });
}

void Server::send_to_monitors(const std::string& message, bool full_state) {
  for (auto& [mid, m] : monitors_) m->send(message);
  if (monitor_observer_) monitor_observer_(message, full_state);
}

void Server::set_monitor_observer(Simulation::MonitorSink observer) {
  monitor_observer_ = std::move(observer);
  if (monitor_observer_ || !monitors_.empty()) {
    sim_.set_monitor_sink([this](const std::string& message, bool full) { send_to_monitors(message, full); });
  } else {
    sim_.set_monitor_sink(nullptr);
  }
}

void Server::drop_agent(AgentId id, const std::string& why) {
  sim_.report_fault(id, why);
  auto it = agent_sessions_.find(id);
  if (it != agent_sessions_.end()) {
    it->second->close();
    agent_sessions_.erase(it);
  }
  sim_.disconnect(id);
}

void Server::housekeeping(Clock::time_point now) {
  if (now - last_housekeeping_ < std::chrono::milliseconds(20)) return;
  last_housekeeping_ = now;
  std::vector<std::pair<AgentId, std::string>> drops;
  for (const auto& [id, s] : agent_sessions_) {
    const auto info = sim_.agent(id);
    if (!info) continue;
    if (!info->scene_requested && now - s->connected_at() >= options_.silent_timeout) {
      drops.emplace_back(
          id, fmt::format("sent no valid scene within {:.1f} s of connecting ({} messages); dropped",
                          seconds(options_.silent_timeout), s->frames_received()));
    } else if (options_.sync && info->has_robot && !info->killed &&
               now - s->last_frame_at() >= options_.sync_drop_timeout) {
      drops.emplace_back(id, fmt::format("sent nothing for {:.1f} s in sync mode; dropped",
                                         seconds(options_.sync_drop_timeout)));
    }
  }
  for (const auto& [id, why] : drops) drop_agent(id, why);
}

void Server::serve_until(Clock::time_point t) {
  if (io_.stopped()) io_.restart();
  io_.run_until(t);
}

bool Server::wait_for_barrier(Clock::time_point give_up) {
  const auto wait_start = Clock::now();
  for (;;) {
    io_.poll();
    const auto now = Clock::now();
    housekeeping(now);
    if (stop_ || sim_.quit_requested() || now >= give_up) return false;
    if (!sim_.has_active_agents()) {
      // Nothing to simulate for: wait for a connection or a scene instead of free-running, so the cycle an
      // agent's robot appears in does not depend on wall time.
      io_.run_one_until(std::min(give_up, now + std::chrono::milliseconds(50)));
      continue;
    }
    bool ready = true;
    auto next_event = now + std::chrono::milliseconds(100);
    for (const auto& [id, state] : sim_.unsynced()) {
      const auto timeout =
          state == SyncState::Handshake ? options_.handshake_timeout : options_.sync_skip_timeout;
      if (now - wait_start >= timeout) {
        if (state == SyncState::Waiting) {
          sim_.skip(id);
          sim_.report_fault(id,
                            fmt::format("no (syn) for {:.1f} s; cycles go on without it until it sends (syn)",
                                        seconds(timeout)));
        }
        // A silent agent in its handshake: this cycle goes on without it (rcssserver3d never waits here).
        continue;
      }
      // Waived handshake waits are not re-checked within this cycle.
      ready = false;
      next_event = std::min(next_event, wait_start + timeout);
    }
    if (ready) return true;
    io_.run_one_until(std::min(next_event, give_up));
  }
}

RunStats Server::run(const RunLimits& limits) {
  RunStats stats;
  const auto start = Clock::now();
  const std::uint64_t cycles0 = sim_.cycles();
  const double ode0 = sim_.world().ode_seconds();
  const auto give_up = limits.wall_seconds ? start + std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double>(*limits.wall_seconds))
                                           : Clock::time_point::max();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sim_.spec().physics.cycle));
  next_tick_ = start;
  auto done = [&] {
    if (stop_ || sim_.quit_requested()) return true;
    if (limits.cycles && sim_.cycles() - cycles0 >= *limits.cycles) return true;
    if (Clock::now() >= give_up) return true;
    return limits.until && limits.until(sim_);
  };
  while (!done()) {
    if (options_.sync) {
      if (!wait_for_barrier(give_up)) continue;
    } else {
      // Real time: serve the sockets until the tick, then cycle with whatever has arrived.
      serve_until(std::min(next_tick_, give_up));
      if (Clock::now() >= give_up || stop_) continue;
      housekeeping(Clock::now());
    }
    sim_.cycle();
    if (!options_.sync) {
      next_tick_ += period;
      // Behind by more than a cycle: drop the missing time, as rcssserver3d does, instead of catching up.
      const auto now = Clock::now();
      if (next_tick_ + period < now) next_tick_ = now;
    }
    io_.poll();  // start the writes of this cycle's perceptions
  }
  io_.poll();
  stats.cycles = sim_.cycles() - cycles0;
  stats.wall_seconds = seconds(Clock::now() - start);
  stats.ode_seconds = sim_.world().ode_seconds() - ode0;
  stats.quit = stop_ || sim_.quit_requested();
  return stats;
}

}  // namespace kicklab::server
