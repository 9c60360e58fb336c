// Debug drawings through the live viewer server over real sockets: a RoboViz datagram sent to the relay's
// UDP port reaches a page's WebSocket as "draw {json}" frames; malformed datagrams are dropped with one
// rate-limited log line naming the sender, and the relay goes on.
#include <gtest/gtest.h>

#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "drawing_datagram.hpp"
#include "temp_file.hpp"
#include "web/viewer_server.hpp"
#include "web_client.hpp"

namespace {

using namespace kicklab;
using kicklab::testing::DrawingDatagram;
using kicklab::testing::LiveSocket;
namespace net = boost::asio;

struct Log {
  std::mutex mutex;
  std::vector<std::string> lines;
  std::function<void(std::string_view)> sink() {
    return [this](std::string_view line) {
      std::lock_guard lock(mutex);
      lines.emplace_back(line);
    };
  }
  std::vector<std::string> matching(const std::string& part) {
    std::lock_guard lock(mutex);
    std::vector<std::string> out;
    for (const auto& l : lines)
      if (l.find(part) != std::string::npos) out.push_back(l);
    return out;
  }
};

bool wait_until(const std::function<bool()>& pred) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

struct Agent {
  net::io_context io;
  net::ip::udp::socket socket{io, net::ip::udp::endpoint(net::ip::make_address("127.0.0.1"), 0)};
  void send(std::uint16_t port, const std::string& bytes) {
    socket.send_to(net::buffer(bytes), net::ip::udp::endpoint(net::ip::make_address("127.0.0.1"), port));
  }
  std::uint16_t port() const { return socket.local_endpoint().port(); }
};

web::ViewerOptions live_with_drawings(Log& log) {
  web::ViewerOptions o;
  o.static_dir = kicklab::testing::unique_temp_path("no_page");  // the API is enough here
  o.mode = web::ViewerMode::Live;
  o.draw_port = 0;
  o.log = log.sink();
  return o;
}

TEST(DrawingRelay, DatagramReachesThePageAsDrawFrames) {
  Log log;
  web::ViewerServer server(live_with_drawings(log));
  server.start();
  ASSERT_NE(server.draw_port(), 0);
  LiveSocket page(server.port());
  ASSERT_TRUE(wait_until([&] { return server.live_clients() == 1; }));

  Agent agent;
  DrawingDatagram d;
  d.command(1, 3).numbers({-3, 2, 0.3, 0.25}).color({255, 0, 0}).text("agent7.marks");
  d.command(0, 0).text("agent7.");
  agent.send(server.draw_port(), d.bytes());

  const auto sphere = page.read();
  EXPECT_TRUE(page.got_text());
  ASSERT_EQ(sphere.rfind("draw ", 0), 0u) << sphere;
  const auto j = nlohmann::json::parse(sphere.substr(5));
  EXPECT_EQ(j["op"], "sphere");
  EXPECT_EQ(j["set"], "agent7.marks");
  EXPECT_EQ(j["p"], nlohmann::json({-3.0, 2.0, 0.3}));
  EXPECT_DOUBLE_EQ(j["radius"].get<double>(), 0.25);
  EXPECT_EQ(j["color"], nlohmann::json({1.0, 0.0, 0.0, 1.0}));
  EXPECT_EQ(page.read(), R"(draw {"op":"swap","set":"agent7."})");

  // Monitor messages still come on the same socket, unprefixed.
  server.publish("((time 0))(RSG 0 1)((nd))", true);
  EXPECT_EQ(page.read(), "((time 0))(RSG 0 1)((nd))");
}

TEST(DrawingRelay, MalformedDatagramsAreLoggedOnceAndDropped) {
  Log log;
  web::ViewerServer server(live_with_drawings(log));
  server.start();
  LiveSocket page(server.port());
  ASSERT_TRUE(wait_until([&] { return server.live_clients() == 1; }));

  Agent agent;
  for (int k = 0; k < 5; ++k)
    agent.send(server.draw_port(), DrawingDatagram().command(1, 3).numbers({1}).bytes());
  // A good one after them still arrives, and is the first thing the page gets.
  agent.send(server.draw_port(), DrawingDatagram().command(0, 0).text("after").bytes());
  EXPECT_EQ(page.read(), R"(draw {"op":"swap","set":"after"})");

  const auto lines = log.matching("drawing from");
  ASSERT_EQ(lines.size(), 1u);  // five bad datagrams within the rate limit: one line
  EXPECT_NE(lines[0].find("127.0.0.1:" + std::to_string(agent.port())), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("cut short"), std::string::npos) << lines[0];
}

TEST(DrawingRelay, NoRelayWithoutADrawPort) {
  web::ViewerOptions o;
  o.static_dir = kicklab::testing::unique_temp_path("no_page");
  o.mode = web::ViewerMode::Live;
  web::ViewerServer server(o);
  server.start();
  EXPECT_EQ(server.draw_port(), 0);
}

}  // namespace
