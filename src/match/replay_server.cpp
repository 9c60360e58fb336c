#include "match/replay_server.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <deque>

#include "protocol/framing.hpp"
#include "protocol/monitor_writer.hpp"
#include "protocol/parse_error.hpp"
#include "server/listen.hpp"

namespace kicklab::match {

namespace {

// A monitor that reads nothing must not make kicklab hold a whole game in memory.
constexpr std::size_t kMaxQueuedBytes = 64u << 20;

// Where the predicate list "(...)" at the front of a monitor message ends (one past its ')'), or npos.
std::size_t predicates_end(std::string_view message) {
  int depth = 0;
  for (std::size_t i = 0; i < message.size(); ++i) {
    if (message[i] == '(') {
      ++depth;
    } else if (message[i] == ')') {
      if (--depth == 0) return i + 1;
    }
  }
  return std::string_view::npos;
}

}  // namespace

struct ReplayServer::Monitor {
  explicit Monitor(asio::ip::tcp::socket s) : socket(std::move(s)) {}
  std::uint64_t id = 0;
  asio::ip::tcp::socket socket;
  std::string peer;
  std::deque<std::string> queue;  // framed, the front one being written when `writing`
  std::size_t queued_bytes = 0;
  bool writing = false;
  bool open = true;
  std::array<char, 4096> input{};  // trainer commands are read and ignored: a replay cannot be changed
};

ReplayServer::ReplayServer(const std::filesystem::path& file, ReplayServeOptions options)
    : file_(file),
      options_(std::move(options)),
      reader_(file),
      acceptor_(server::make_acceptor(io_, options_.bind, options_.port)),
      timer_(io_) {
  if (!(options_.speed > 0.0)) throw std::invalid_argument("replay speed must be > 0");
}

ReplayServer::~ReplayServer() = default;

std::uint16_t ReplayServer::port() const { return acceptor_.local_endpoint().port(); }

void ReplayServer::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

ReplayServeStats ReplayServer::run() {
  accept();
  if (!options_.wait_for_monitor) start_playing();
  io_.run();
  if (error_) throw *error_;
  return stats_;
}

void ReplayServer::stop() {
  stop_ = true;
  asio::post(io_, [this] { io_.stop(); });
}

void ReplayServer::accept() {
  acceptor_.async_accept([this](const asio::error_code& ec, asio::ip::tcp::socket socket) {
    if (ec) return;  // the acceptor was closed: the replay is over
    auto m = std::make_shared<Monitor>(std::move(socket));
    m->id = next_monitor_++;
    asio::error_code ignored;
    const auto ep = m->socket.remote_endpoint(ignored);
    m->peer = fmt::format("monitor {}:{}", ep.address().to_string(), ep.port());
    m->socket.set_option(asio::ip::tcp::no_delay(true), ignored);
    monitors_[m->id] = m;
    ++stats_.monitors;
    log(fmt::format("{} connected", m->peer));
    if (playing_ && !last_full_state_.empty()) send(m, late_start_frame());
    read(m);
    if (!playing_) start_playing();
    accept();
  });
}

void ReplayServer::read(const std::shared_ptr<Monitor>& m) {
  m->socket.async_read_some(asio::buffer(m->input), [this, m](const asio::error_code& ec, std::size_t) {
    if (!m->open) return;
    if (ec) {
      drop(m, ec == asio::error::eof ? "went away" : "went away (read error: " + ec.message() + ")");
      return;
    }
    read(m);
  });
}

void ReplayServer::send(const std::shared_ptr<Monitor>& m, std::string_view message) {
  if (!m->open) return;
  std::string framed;
  protocol::append_frame(framed, message);
  m->queued_bytes += framed.size();
  m->queue.push_back(std::move(framed));
  ++stats_.sent;
  if (m->queued_bytes > kMaxQueuedBytes) {
    drop(m, fmt::format("reads too slowly ({} MiB queued)", m->queued_bytes >> 20));
    return;
  }
  if (!m->writing) write(m);
}

void ReplayServer::write(const std::shared_ptr<Monitor>& m) {
  m->writing = true;
  asio::async_write(m->socket, asio::buffer(m->queue.front()),
                    [this, m](const asio::error_code& ec, std::size_t) {
                      m->writing = false;
                      if (!m->open) return;
                      if (ec) {
                        drop(m, "went away (write error: " + ec.message() + ")");
                        return;
                      }
                      m->queued_bytes -= m->queue.front().size();
                      m->queue.pop_front();
                      if (!m->queue.empty()) {
                        write(m);
                      } else {
                        finish_if_flushed();
                      }
                    });
}

void ReplayServer::drop(const std::shared_ptr<Monitor>& m, const std::string& why) {
  if (!m->open) return;
  m->open = false;
  asio::error_code ignored;
  m->socket.close(ignored);
  monitors_.erase(m->id);
  log(fmt::format("{} {}; still serving {} monitor(s)", m->peer, why, monitors_.size()));
  finish_if_flushed();
}

void ReplayServer::start_playing() {
  playing_ = true;
  next_due_ = std::chrono::steady_clock::now();
  asio::post(io_, [this] { play_next(); });
}

void ReplayServer::play_next() {
  if (stop_) return;
  try {
    if (!next_message_) next_message_ = reader_.next();
    if (!next_message_) {
      done_ = true;
      finish_if_flushed();
      return;
    }
    const std::string message = std::move(*next_message_);
    next_message_.reset();
    protocol::MonitorDecoder::Kind kind{};
    try {
      kind = decoder_.apply(message);
    } catch (const protocol::ParseError& e) {
      throw ReplayError(file_, reader_.line(), std::string("not a monitor message: ") + e.what());
    }
    if (kind == protocol::MonitorDecoder::Kind::FullState) {
      last_full_state_ = message.substr(predicates_end(message));
    }
    for (auto it = monitors_.begin(); it != monitors_.end();) {
      auto m = (it++)->second;  // send() may drop (and erase) it
      send(m, message);
    }
    ++stats_.frames;
    last_time_ = decoder_.predicates().time;
    // The wall time until the next frame: its game-time step, or the idle step while the clock stands.
    next_message_ = reader_.next();
    if (!next_message_) {
      done_ = true;
      finish_if_flushed();
      return;
    }
    double step = options_.idle_step;
    const auto end = predicates_end(*next_message_);
    if (end != std::string::npos) {
      const auto time_at = next_message_->find("(time ");  // only the time: no full decode to peek
      if (time_at != std::string::npos && time_at < end) {
        const double t = std::strtod(next_message_->c_str() + time_at + 6, nullptr);
        const double dt = t - *last_time_;
        if (dt > 1e-9 && dt <= options_.max_step) step = dt;
      }
    }
    next_due_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(step / options_.speed));
    // After a pause (a slow machine), do not race to catch up by more than one frame.
    const auto now = std::chrono::steady_clock::now();
    if (next_due_ < now) next_due_ = now;
    timer_.expires_at(next_due_);
    timer_.async_wait([this](const asio::error_code& ec) {
      if (!ec) play_next();
    });
  } catch (const ReplayError& e) {
    error_ = e;
    done_ = true;
    finish_if_flushed();
  }
}

std::string ReplayServer::late_start_frame() const {
  // The last full state's scene with the predicates of now: a viewer joining at 3-1 shows 3-1.
  const auto& p = decoder_.predicates();
  std::string out = "(";
  for (const auto& [name, value] : p.parameters)
    out += fmt::format("({} {})", name, protocol::monitor_number(value));
  if (!p.play_modes.empty()) {
    out += "(play_modes";
    for (const auto& m : p.play_modes) out += " " + m;
    out += ")";
  }
  out += fmt::format("(time {})", protocol::monitor_number(p.time));
  if (!p.team_left.empty()) out += fmt::format("(team_left {})", p.team_left);
  if (!p.team_right.empty()) out += fmt::format("(team_right {})", p.team_right);
  out += fmt::format("(half {})(score_left {})(score_right {})(play_mode {}))", p.half, p.score_left,
                     p.score_right, p.play_mode);
  return out + last_full_state_;
}

void ReplayServer::finish_if_flushed() {
  if (!done_) return;
  for (const auto& [id, m] : monitors_) {
    if (!m->queue.empty()) return;
  }
  asio::error_code ignored;
  acceptor_.close(ignored);
  for (const auto& [id, m] : monitors_) {
    m->open = false;
    m->socket.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
    m->socket.close(ignored);
  }
  monitors_.clear();
  timer_.cancel();
  io_.stop();
}

}  // namespace kicklab::match
