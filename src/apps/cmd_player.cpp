// `kicklab player`: one built-in player (match/builtin_team.hpp) over TCP, as a team binary would be started
// against rcssserver3d: it connects, sends its scene, and answers every perception (framing: 4-byte
// big-endian length). It exits 0 when the server closes the connection. `kicklab match --tcp` starts one
// per player; it also serves as an external team (`--left-cmd 'kicklab player --port {port} ...'`).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <array>
#include <asio.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "apps/commands.hpp"
#include "match/builtin_team.hpp"
#include "protocol/framing.hpp"

namespace kicklab::apps {

namespace {

struct PlayerArgs {
  std::string host = "127.0.0.1";
  int port = 3100;
  std::string team = "kicklab";
  int unum = 1;
  std::string strategy = "stand";
  std::optional<int> type;
  std::string beam;  // "x,y,rot"
  std::string data_dir;
  double connect_timeout = 10.0;
};

match::PlayerSlot parse_beam(const std::string& text, match::PlayerSlot slot) {
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  double x = 0, y = 0, rot = 0;
  if (!(in >> x >> c1 >> y >> c2 >> rot) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof())
    throw CLI::ValidationError("--beam", fmt::format("'{}' is not x,y,rot (e.g. -3,0,0)", text));
  slot.beam_x = x;
  slot.beam_y = y;
  slot.beam_rot_deg = rot;
  return slot;
}

void send_frame(asio::ip::tcp::socket& s, std::string_view payload) {
  std::string frame;
  protocol::append_frame(frame, payload);
  asio::write(s, asio::buffer(frame));
}

// The next frame, or nullopt when the server closed the connection.
std::optional<std::string> read_frame(asio::ip::tcp::socket& s) {
  std::array<unsigned char, 4> prefix{};
  asio::error_code ec;
  asio::read(s, asio::buffer(prefix), ec);
  if (ec == asio::error::eof || ec == asio::error::connection_reset) return std::nullopt;
  if (ec) throw asio::system_error(ec);
  const std::uint32_t n = protocol::read_length_prefix(prefix.data());
  if (n > protocol::kMaxFrameLength)
    throw std::runtime_error(fmt::format("frame of {} bytes from the server", n));
  std::string payload(n, '\0');
  asio::read(s, asio::buffer(payload), ec);
  if (ec == asio::error::eof || ec == asio::error::connection_reset) return std::nullopt;
  if (ec) throw asio::system_error(ec);
  return payload;
}

int run_player(const PlayerArgs& a) {
  const match::TeamFormation team = match::load_team(a.strategy, a.data_dir);
  match::BuiltinPlayerConfig config = match::player_config(team, a.unum, a.team);
  if (a.type) config.slot.robot_type = *a.type;
  if (!a.beam.empty()) config.slot = parse_beam(a.beam, config.slot);
  match::BuiltinPlayer player(config);

  asio::io_context io;
  asio::ip::tcp::socket socket(io);
  asio::ip::tcp::resolver resolver(io);
  const auto endpoints = resolver.resolve(a.host, std::to_string(a.port));
  // The server may still be starting: retry until the timeout.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.connect_timeout);
  for (;;) {
    asio::error_code ec;
    asio::connect(socket, endpoints, ec);
    if (!ec) break;
    if (std::chrono::steady_clock::now() >= give_up)
      throw std::runtime_error(fmt::format("cannot connect to {}:{}: {}", a.host, a.port, ec.message()));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  socket.set_option(asio::ip::tcp::no_delay(true));
  send_frame(socket, player.connect());
  while (const auto perception = read_frame(socket)) send_frame(socket, player.act(*perception));
  return 0;
}

}  // namespace

void register_player_command(CLI::App& app) {
  auto args = std::make_shared<PlayerArgs>();
  CLI::App* cmd = app.add_subcommand(
      "player", "one built-in player over TCP (exits when the server closes the connection)");
  cmd->add_option("--host", args->host, "server address")->capture_default_str();
  cmd->add_option("--port", args->port, "server agent port")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--team", args->team, "team name sent in init")->capture_default_str();
  cmd->add_option("--unum", args->unum, "player number; beam spot and robot type from the team file")
      ->capture_default_str()
      ->check(CLI::Range(1, 11));
  cmd->add_option("--strategy", args->strategy, "built-in team (a file data/teams/<strategy>.toml)")
      ->capture_default_str();
  cmd->add_option("--type", args->type, "robot type instead of the team file's")->check(CLI::Range(0, 4));
  cmd->add_option("--beam", args->beam, "beam spot x,y,rot (team frame) instead of the team file's");
  cmd->add_option("--data-dir", args->data_dir, "data folder (default: the source tree's data/)");
  cmd->add_option("--connect-timeout", args->connect_timeout, "seconds to keep retrying the connection")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  cmd->callback([args] {
    try {
      finish(run_player(*args));
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      spdlog::error("kicklab player {} #{}: {}", args->team, args->unum, e.what());
      finish(1);
    }
  });
}

}  // namespace kicklab::apps
