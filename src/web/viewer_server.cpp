// The Beast side of the viewer: one io_context on one thread; an HttpSession per TCP connection (files,
// /api/*, the replay stream), upgraded to a LiveClient on /ws/live. Everything below runs on that thread;
// publish() only posts to it.
#include "web/viewer_server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "match/replay_reader.hpp"
#include "web/drawing_relay.hpp"
#include "web/replay_source.hpp"
#include "web/run_source.hpp"
#include "web/static_files.hpp"

namespace kicklab::web {

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Message = std::shared_ptr<const std::string>;

constexpr auto kHttpTimeout = std::chrono::seconds(30);

std::string peer_text(const tcp::socket& socket) {
  beast::error_code ec;
  const auto ep = socket.remote_endpoint(ec);
  if (ec) return "page (unknown address)";
  return "page " + ep.address().to_string() + ":" + std::to_string(ep.port());
}

class LiveClient;

// What the sessions share: options, the replay check, the live clients and the last full state.
class Hub {
 public:
  Hub(const ViewerOptions& options, const std::optional<std::string>& replay_error,
      std::optional<ReplayCheck> replay_check, std::atomic<bool>& full_state_request,
      std::atomic<std::size_t>& live_count)
      : options_(options),
        replay_error_(replay_error),
        replay_check_(std::move(replay_check)),
        full_state_request_(full_state_request),
        live_count_(live_count) {}

  const ViewerOptions& options() const { return options_; }
  const std::optional<std::string>& replay_error() const { return replay_error_; }
  const std::optional<ReplayCheck>& replay_check() const { return replay_check_; }
  void log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }

  void listen(net::io_context& io);
  std::uint16_t port() const { return port_; }
  void shutdown();

  void join(const std::shared_ptr<LiveClient>& client);
  void leave(std::uint64_t id, const std::string& why);
  void broadcast(const Message& message, bool full_state);
  void broadcast_drawing(const Message& frame);
  void start_drawings(net::io_context& io);
  std::uint16_t draw_port() const { return drawings_ ? drawings_->port() : 0; }
  std::uint64_t next_client_id() { return next_id_++; }

 private:
  void accept();

  const ViewerOptions& options_;
  const std::optional<std::string>& replay_error_;
  std::optional<ReplayCheck> replay_check_;
  std::atomic<bool>& full_state_request_;
  std::atomic<std::size_t>& live_count_;
  std::optional<tcp::acceptor> acceptor_;
  std::uint16_t port_ = 0;
  std::map<std::uint64_t, std::shared_ptr<LiveClient>> live_;
  std::uint64_t next_id_ = 1;
  Message last_full_;
  std::optional<DrawingRelay> drawings_;
};

// A page on /ws/live: the messages queued for it, written one at a time; its reads only notice the close.
class LiveClient : public std::enable_shared_from_this<LiveClient> {
 public:
  LiveClient(tcp::socket socket, Hub& hub)
      : peer_(peer_text(socket)), ws_(std::move(socket)), hub_(hub), id_(hub.next_client_id()) {}

  std::uint64_t id() const { return id_; }
  const std::string& peer() const { return peer_; }
  bool waiting_for_full_state = true;

  void accept(http::request<http::string_body> request) {
    // Pings after 20 s of silence; a peer that vanished without closing is noticed by the timeout.
    websocket::stream_base::timeout timeout{};
    timeout.handshake_timeout = std::chrono::seconds(30);
    timeout.idle_timeout = std::chrono::seconds(20);
    timeout.keep_alive_pings = true;
    ws_.set_option(timeout);
    ws_.text(true);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec) {
        self->hub_.log(self->peer_ + ": WebSocket handshake failed (" + ec.message() + ")");
        return;
      }
      self->hub_.join(self);
      self->read();
    });
  }

  void send(const Message& message) {
    if (closed_) return;
    queued_bytes_ += message->size();
    queue_.push_back(message);
    if (queued_bytes_ > hub_.options().max_queued_bytes) {
      drop("too slow: " + std::to_string(queued_bytes_ >> 10) + " KiB of monitor messages queued");
      return;
    }
    if (queue_.size() == 1) write();
  }

  void drop(const std::string& why) {
    if (closed_) return;
    closed_ = true;
    hub_.leave(id_, why);
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  void close_now() {
    closed_ = true;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  void write() {
    ws_.async_write(net::buffer(*queue_.front()),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      if (ec) {
                        self->drop("write failed (" + ec.message() + ")");
                        return;
                      }
                      self->queued_bytes_ -= self->queue_.front()->size();
                      self->queue_.pop_front();
                      if (!self->queue_.empty() && !self->closed_) self->write();
                    });
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (ec) {
        self->drop(ec == websocket::error::closed ? "closed" : "gone (" + ec.message() + ")");
        return;
      }
      self->in_.consume(n);  // the page sends nothing the server needs
      self->read();
    });
  }

  std::string peer_;
  websocket::stream<beast::tcp_stream> ws_;
  Hub& hub_;
  std::uint64_t id_;
  beast::flat_buffer in_;
  std::deque<Message> queue_;
  std::size_t queued_bytes_ = 0;
  bool closed_ = false;
};

// One HTTP connection: requests one after the other (keep-alive), until the peer closes or upgrades.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, Hub& hub) : stream_(std::move(socket)), hub_(hub) {}

  void read() {
    request_ = {};
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) {
                         self->close();  // end of stream, timeout or a broken request: nothing to answer
                         return;
                       }
                       self->handle();
                     });
  }

 private:
  std::string_view target() const { return {request_.target().data(), request_.target().size()}; }

  void handle() {
    const auto path = decode_target_path(target());
    if (websocket::is_upgrade(request_)) {
      if (path && *path == "/ws/live" && hub_.options().mode == ViewerMode::Live) {
        stream_.expires_never();
        std::make_shared<LiveClient>(stream_.release_socket(), hub_)->accept(std::move(request_));
        return;
      }
      respond(http::status::not_found, "text/plain; charset=utf-8", "no WebSocket here\n");
      return;
    }
    if (request_.method() != http::verb::get) {
      respond(http::status::method_not_allowed, "text/plain; charset=utf-8", "only GET\n");
      return;
    }
    if (path && *path == "/api/info") {
      const auto& o = hub_.options();
      nlohmann::json info = {{"mode", "live"}, {"name", o.name}};
      if (o.mode == ViewerMode::Replay) info = {{"mode", "replay"}, {"name", o.replay.filename().string()}};
      if (o.mode == ViewerMode::Run) info = {{"mode", "run"}, {"name", run_name(o.run_folder)}};
      respond(http::status::ok, "application/json", info.dump());
      return;
    }
    if (path && *path == "/api/history" && hub_.options().mode == ViewerMode::Run) {
      serve_history();
      return;
    }
    if (path && *path == "/api/replay" && hub_.options().mode == ViewerMode::Replay) {
      if (hub_.replay_error()) {
        respond(http::status::unprocessable_entity, "application/json",
                nlohmann::json{{"error", *hub_.replay_error()}}.dump());
      } else {
        stream_replay();
      }
      return;
    }
    serve_file();
  }

  static std::string run_name(const std::filesystem::path& folder) {
    const auto name = folder.lexically_normal().filename().string();
    return name.empty() ? folder.lexically_normal().parent_path().filename().string() : name;
  }

  void serve_history() {
    const auto from = history_offset(target());
    if (!from) {
      respond(http::status::bad_request, "application/json",
              nlohmann::json{{"error", "from must be a byte offset (a non-negative integer)"}}.dump());
      return;
    }
    HistorySlice slice;
    try {
      slice = read_history(hub_.options().run_folder, *from);
    } catch (const std::exception& e) {
      respond(http::status::internal_server_error, "application/json",
              nlohmann::json{{"error", e.what()}}.dump());
      return;
    }
    if (slice.past_end) {
      const std::string why = "from is past the end of history.jsonl (" + std::to_string(slice.size) +
                              " bytes): it was replaced; read again from 0";
      respond(http::status::range_not_satisfiable, "application/json",
              nlohmann::json{{"error", why}, {"size", slice.size}}.dump());
      return;
    }
    respond(http::status::ok, "application/x-ndjson; charset=utf-8", std::move(slice.text));
  }

  void serve_file() {
    const auto& root = hub_.options().static_dir;
    const auto file = resolve_static_path(root, target());
    if (!file) {
      respond(http::status::not_found, "text/plain; charset=utf-8", "not found\n");
      return;
    }
    std::ifstream in(*file, std::ios::binary);
    if (!in) {
      std::string text = "not found\n";
      if (file->filename() == "index.html") {
        text = "the viewer page is not built in " + root.string() +
               ": run scripts/install-deps.sh, then build the 'viewer' target\n";
      }
      respond(http::status::not_found, "text/plain; charset=utf-8", text);
      return;
    }
    std::string body{std::istreambuf_iterator<char>(in), {}};
    respond(http::status::ok, content_type_for(*file), std::move(body));
  }

  void respond(http::status status, const std::string& type, std::string body) {
    response_ = http::response<http::string_body>(status, request_.version());
    response_.set(http::field::server, "kicklab");
    response_.set(http::field::content_type, type);
    response_.set(http::field::cache_control, "no-store");
    response_.keep_alive(request_.keep_alive());
    response_.body() = std::move(body);
    response_.prepare_payload();
    stream_.expires_after(kHttpTimeout);
    http::async_write(stream_, response_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->after_response(ec, self->response_.keep_alive());
    });
  }

  void after_response(beast::error_code ec, bool keep_alive) {
    if (ec || !keep_alive) {
      close();
      return;
    }
    read();
  }

  // /api/replay: the messages read again from the file in pieces, with the length known from the check.
  void stream_replay() {
    try {
      pieces_.emplace(hub_.options().replay, hub_.options().replay_piece_bytes);
    } catch (const match::ReplayError& e) {
      respond(http::status::internal_server_error, "application/json",
              nlohmann::json{{"error", e.what()}}.dump());
      return;
    }
    replay_response_.emplace(http::status::ok, request_.version());
    replay_response_->set(http::field::server, "kicklab");
    replay_response_->set(http::field::content_type, "text/plain; charset=utf-8");
    replay_response_->set(http::field::cache_control, "no-store");
    replay_response_->content_length(hub_.replay_check()->bytes);
    replay_response_->keep_alive(request_.keep_alive());
    replay_response_->body().data = nullptr;
    replay_response_->body().more = true;
    replay_serializer_.emplace(*replay_response_);
    stream_.expires_after(kHttpTimeout);
    http::async_write_header(
        stream_, *replay_serializer_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->write_replay_piece(ec); });
  }

  void write_replay_piece(beast::error_code ec) {
    if (ec == http::error::need_buffer) ec = {};
    if (ec) {
      close();
      return;
    }
    if (replay_serializer_->is_done()) {
      const bool keep_alive = replay_response_->keep_alive();
      replay_serializer_.reset();
      replay_response_.reset();
      pieces_.reset();
      after_response({}, keep_alive);
      return;
    }
    std::optional<std::string> piece;
    try {
      piece = pieces_->next();
    } catch (const match::ReplayError& e) {
      hub_.log(std::string("replay changed while served: ") + e.what());
      close();
      return;
    }
    piece_ = piece ? std::move(*piece) : std::string();
    replay_response_->body().data = piece_.empty() ? nullptr : piece_.data();
    replay_response_->body().size = piece_.size();
    replay_response_->body().more = piece.has_value();
    stream_.expires_after(kHttpTimeout);
    http::async_write(
        stream_, *replay_serializer_,
        [self = shared_from_this()](beast::error_code e, std::size_t) { self->write_replay_piece(e); });
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  Hub& hub_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  http::response<http::string_body> response_;
  std::optional<ReplayPieces> pieces_;
  std::optional<http::response<http::buffer_body>> replay_response_;
  std::optional<http::response_serializer<http::buffer_body>> replay_serializer_;
  std::string piece_;
};

void Hub::listen(net::io_context& io) {
  beast::error_code ec;
  const auto address = net::ip::make_address(options_.bind, ec);
  if (ec) {
    throw std::system_error(std::error_code(ec.value(), std::system_category()),
                            "viewer: '" + options_.bind + "' is not an IP address");
  }
  const tcp::endpoint endpoint(address, options_.port);
  acceptor_.emplace(io);
  const auto fail = [&](const char* step) {
    throw std::system_error(
        std::error_code(ec.value(), std::system_category()),
        std::string("viewer: cannot ") + step + " " + options_.bind + ":" + std::to_string(options_.port));
  };
  acceptor_->open(endpoint.protocol(), ec);
  if (ec) fail("open");
  acceptor_->set_option(net::socket_base::reuse_address(true), ec);
  acceptor_->bind(endpoint, ec);
  if (ec) fail("bind");
  acceptor_->listen(net::socket_base::max_listen_connections, ec);
  if (ec) fail("listen on");
  port_ = acceptor_->local_endpoint().port();
  accept();
}

void Hub::accept() {
  acceptor_->async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<HttpSession>(std::move(socket), *this)->read();
    if (acceptor_->is_open()) accept();
  });
}

void Hub::start_drawings(net::io_context& io) {
  if (!options_.draw_port || options_.mode != ViewerMode::Live) return;
  try {
    drawings_.emplace(
        io, options_.bind, *options_.draw_port,
        [this](std::string frame) {
          broadcast_drawing(std::make_shared<const std::string>(std::move(frame)));
        },
        [this](const std::string& line) { log(line); });
  } catch (const std::system_error& e) {
    // Another viewer (or RoboViz itself) may hold the port: the game and the page go on without drawings.
    log(std::string(e.what()) + " (" + e.code().message() + "); no debug drawings");
  }
}

// Drawings go to every page on /ws/live, also one still waiting for its first full state: the page keeps
// them apart from monitor messages by their "draw " prefix.
void Hub::broadcast_drawing(const Message& frame) {
  std::vector<std::shared_ptr<LiveClient>> clients;
  clients.reserve(live_.size());
  for (const auto& [id, client] : live_) clients.push_back(client);
  for (const auto& client : clients) client->send(frame);
}

void Hub::shutdown() {
  beast::error_code ec;
  if (drawings_) drawings_->close();
  if (acceptor_) acceptor_->close(ec);
  for (auto& [id, client] : live_) client->close_now();
  live_.clear();
  live_count_ = 0;
}

void Hub::join(const std::shared_ptr<LiveClient>& client) {
  live_[client->id()] = client;
  live_count_ = live_.size();
  full_state_request_ = true;
  if (last_full_) {
    client->waiting_for_full_state = false;
    client->send(last_full_);
  }
}

void Hub::leave(std::uint64_t id, const std::string& why) {
  const auto it = live_.find(id);
  if (it == live_.end()) return;
  log(it->second->peer() + " " + why + "; dropped");
  live_.erase(it);
  live_count_ = live_.size();
}

void Hub::broadcast(const Message& message, bool full_state) {
  if (full_state) last_full_ = message;
  std::vector<std::shared_ptr<LiveClient>> clients;  // send() may drop a client, which changes live_
  clients.reserve(live_.size());
  for (const auto& [id, client] : live_) clients.push_back(client);
  for (const auto& client : clients) {
    if (client->waiting_for_full_state && !full_state) continue;
    client->waiting_for_full_state = false;
    client->send(message);
  }
}

}  // namespace

struct ViewerServer::Impl {
  Impl(const ViewerOptions& options, const std::optional<std::string>& replay_error,
       std::optional<ReplayCheck> check, std::atomic<bool>& full_state_request,
       std::atomic<std::size_t>& live)
      : hub(options, replay_error, std::move(check), full_state_request, live) {}
  net::io_context io{1};  // declared first: destroyed last, after everything that uses it
  Hub hub;
  std::thread thread;
  std::atomic<bool> stopped{false};  // publish() may come from another thread than stop()
};

ViewerServer::ViewerServer(ViewerOptions options) : options_(std::move(options)) {}

ViewerServer::~ViewerServer() { stop(); }

void ViewerServer::start() {
  if (impl_) return;
  std::optional<ReplayCheck> check;
  if (options_.mode == ViewerMode::Replay) {
    try {
      check = check_replay(options_.replay);
    } catch (const match::ReplayError& e) {
      replay_error_ = e.what();
    }
  }
  std::error_code ec;
  if (!std::filesystem::exists(options_.static_dir / "index.html", ec) && options_.log) {
    options_.log("no viewer page in " + options_.static_dir.string() +
                 " (run scripts/install-deps.sh, then build the 'viewer' target); serving the API only");
  }
  auto impl =
      std::make_unique<Impl>(options_, replay_error_, std::move(check), full_state_request_, live_clients_);
  impl->hub.listen(impl->io);
  impl->hub.start_drawings(impl->io);
  impl_ = std::move(impl);
  impl_->thread = std::thread([io = &impl_->io] { io->run(); });
}

std::uint16_t ViewerServer::port() const { return impl_ ? impl_->hub.port() : 0; }

std::uint16_t ViewerServer::draw_port() const { return impl_ ? impl_->hub.draw_port() : 0; }

std::string ViewerServer::url() const {
  std::string host = options_.bind;
  if (host == "0.0.0.0") host = "127.0.0.1";
  if (host == "::") host = "::1";
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  return "http://" + host + ":" + std::to_string(port()) + "/";
}

void ViewerServer::publish(const std::string& monitor_message, bool full_state) {
  if (!impl_ || impl_->stopped) return;
  auto message = std::make_shared<const std::string>(monitor_message);
  net::post(impl_->io, [hub = &impl_->hub, message = std::move(message), full_state] {
    hub->broadcast(message, full_state);
  });
}

void ViewerServer::stop() {
  if (!impl_ || impl_->stopped) return;
  impl_->stopped = true;
  net::post(impl_->io, [impl = impl_.get()] {
    impl->hub.shutdown();
    impl->io.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
}

}  // namespace kicklab::web
