// The viewer server over real sockets: the page's files, /api/info, a replay recorded from a running
// Simulation served back line for line, a damaged replay as HTTP 422, and the live WebSocket (full state
// first, late pages, pages that vanish or cannot keep up).
#include "web/viewer_server.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"
#include "temp_file.hpp"
#include "web_client.hpp"

namespace {

using namespace kicklab;
namespace fs = std::filesystem;
using kicklab::testing::http_get;
using kicklab::testing::LiveSocket;

// A stand-in for the built page.
struct StaticFolder {
  fs::path root = kicklab::testing::unique_temp_path("viewer_static");
  StaticFolder() {
    fs::create_directories(root / "assets");
    std::ofstream(root / "index.html") << "<!doctype html><title>kicklab viewer</title>";
    std::ofstream(root / "assets" / "app.js") << "console.log('kicklab');";
    std::ofstream(root / "assets" / "app.css") << "body { margin: 0 }";
  }
  ~StaticFolder() { fs::remove_all(root); }
};

// Every log line of a server, for the tests that expect one.
struct LogLines {
  std::mutex mutex;
  std::vector<std::string> lines;
  std::function<void(std::string_view)> sink() {
    return [this](std::string_view line) {
      std::lock_guard lock(mutex);
      lines.emplace_back(line);
    };
  }
  std::size_t count(const std::string& part) {
    std::lock_guard lock(mutex);
    std::size_t n = 0;
    for (const auto& l : lines) n += l.find(part) != std::string::npos;
    return n;
  }
};

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds limit = std::chrono::milliseconds(5000)) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Two standing players and the ball played in by the trainer, every monitor message into a gzip replay.
std::vector<std::string> record_replay(const fs::path& file) {
  server::SimulationOptions o;
  o.seed = 3;
  o.noise = false;
  server::Simulation sim(o);
  for (auto side : {protocol::Side::Left, protocol::Side::Right}) {
    server::ScriptedAgentConfig c;
    c.team = side == protocol::Side::Left ? "L" : "R";
    c.unum = 1;
    c.beam_x = -3.0;
    sim.connect_inprocess(std::make_unique<server::ScriptedAgent>(c));
  }
  std::vector<std::string> messages;
  gzFile gz = gzopen(file.c_str(), "wb");
  EXPECT_NE(gz, nullptr);
  sim.set_monitor_sink([&](const std::string& message, bool) {
    gzwrite(gz, message.data(), static_cast<unsigned>(message.size()));
    gzputc(gz, '\n');
    messages.push_back(message);
  });
  for (int i = 0; i < 10; ++i) sim.cycle();
  sim.receive_trainer("(playMode PlayOn)");
  sim.receive_trainer("(ball (pos 0 0 0.5)(vel 2 1 0))");
  for (int i = 0; i < 90; ++i) sim.cycle();
  gzclose(gz);
  return messages;
}

web::ViewerOptions live_options(const StaticFolder& folder) {
  web::ViewerOptions o;
  o.static_dir = folder.root;
  o.mode = web::ViewerMode::Live;
  o.name = "test server";
  return o;
}

TEST(ViewerServer, ServesThePageItsAssetsAndNothingOutside) {
  StaticFolder folder;
  web::ViewerServer server(live_options(folder));
  server.start();
  ASSERT_NE(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");

  const auto index = http_get(server.port(), "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(index.body, read_file(folder.root / "index.html"));
  const auto js = http_get(server.port(), "/assets/app.js?v=1");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(js.body, read_file(folder.root / "assets" / "app.js"));
  EXPECT_EQ(http_get(server.port(), "/assets/app.css").content_type, "text/css; charset=utf-8");

  EXPECT_EQ(http_get(server.port(), "/assets/missing.js").status, 404);
  for (const char* escape : {"/../etc/passwd", "/assets/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd"}) {
    const auto r = http_get(server.port(), escape);
    EXPECT_EQ(r.status, 404) << escape;
    EXPECT_EQ(r.body.find("root:"), std::string::npos) << escape;
  }
  // Live mode has no replay to give.
  EXPECT_EQ(http_get(server.port(), "/api/replay").status, 404);
}

TEST(ViewerServer, InfoSaysLiveAndTheServerLabel) {
  StaticFolder folder;
  web::ViewerServer server(live_options(folder));
  server.start();
  const auto r = http_get(server.port(), "/api/info");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "application/json");
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["mode"], "live");
  EXPECT_EQ(j["name"], "test server");
}

TEST(ViewerServer, ReplayComesBackLineForLine) {
  StaticFolder folder;
  const auto file = kicklab::testing::unique_temp_path("viewer_replay.log.gz");
  const auto messages = record_replay(file);
  ASSERT_GT(messages.size(), 40u);
  std::string expected;
  for (const auto& m : messages) expected += m + '\n';

  web::ViewerOptions o;
  o.static_dir = folder.root;
  o.mode = web::ViewerMode::Replay;
  o.replay = file;
  o.replay_piece_bytes = 4096;  // many pieces: the stream's piece boundaries must not show
  web::ViewerServer server(o);
  server.start();
  EXPECT_FALSE(server.replay_error());

  const auto info = nlohmann::json::parse(http_get(server.port(), "/api/info").body);
  EXPECT_EQ(info["mode"], "replay");
  EXPECT_EQ(info["name"], file.filename().string());
  for (int k = 0; k < 2; ++k) {  // and again: every request reads the file anew
    const auto r = http_get(server.port(), "/api/replay");
    EXPECT_EQ(r.status, 200);
    EXPECT_EQ(r.content_type, "text/plain; charset=utf-8");
    EXPECT_EQ(r.body.size(), expected.size());
    EXPECT_TRUE(r.body == expected);
  }
  EXPECT_EQ(expected.substr(0, expected.find('\n')).find("(RSG"), messages.front().find("(RSG"));
  EXPECT_NE(messages.front().find("(RSG"), std::string::npos);
  fs::remove(file);
}

TEST(ViewerServer, TruncatedReplayIs422NamingTheFile) {
  StaticFolder folder;
  const auto whole = kicklab::testing::unique_temp_path("viewer_whole.log.gz");
  record_replay(whole);
  const auto bytes = read_file(whole);
  const auto cut = kicklab::testing::unique_temp_path("viewer_cut.log.gz");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);

  LogLines log;
  web::ViewerOptions o;
  o.static_dir = folder.root;
  o.mode = web::ViewerMode::Replay;
  o.replay = cut;
  o.log = log.sink();
  web::ViewerServer server(o);
  server.start();
  ASSERT_TRUE(server.replay_error());
  EXPECT_NE(server.replay_error()->find(cut.string()), std::string::npos) << *server.replay_error();

  const auto r = http_get(server.port(), "/api/replay");
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(r.content_type, "application/json");
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["error"], *server.replay_error());
  // The page itself is still served, so that it can show the error.
  EXPECT_EQ(http_get(server.port(), "/").status, 200);
  fs::remove(whole);
  fs::remove(cut);
}

TEST(ViewerServer, LivePagesGetAFullStateFirstThenTheUpdates) {
  StaticFolder folder;
  web::ViewerServer server(live_options(folder));
  server.start();

  LiveSocket early(server.port());
  ASSERT_TRUE(wait_for([&] { return server.live_clients() == 1; }));
  EXPECT_TRUE(server.take_full_state_request());  // the simulation is asked for a fresh full state
  EXPECT_FALSE(server.take_full_state_request());
  server.publish("(time 0.02)(RDS 0 1)(nd)", false);  // before any full state: not for this page
  server.publish("(time 0.04)(RSG 0 1)(full A)", true);
  server.publish("(time 0.06)(RDS 0 1)(update 1)", false);
  EXPECT_EQ(early.read(), "(time 0.04)(RSG 0 1)(full A)");
  EXPECT_TRUE(early.got_text());
  EXPECT_EQ(early.read(), "(time 0.06)(RDS 0 1)(update 1)");

  // A page that comes later starts from the last full state, then gets what follows.
  LiveSocket late(server.port());
  ASSERT_TRUE(wait_for([&] { return server.live_clients() == 2; }));
  EXPECT_TRUE(server.take_full_state_request());
  server.publish("(time 0.08)(RDS 0 1)(update 2)", false);
  EXPECT_EQ(late.read(), "(time 0.04)(RSG 0 1)(full A)");
  EXPECT_EQ(late.read(), "(time 0.08)(RDS 0 1)(update 2)");
  EXPECT_EQ(early.read(), "(time 0.08)(RDS 0 1)(update 2)");
  server.publish("(time 0.10)(RSG 0 1)(full B)", true);
  EXPECT_EQ(late.read(), "(time 0.10)(RSG 0 1)(full B)");
  EXPECT_EQ(early.read(), "(time 0.10)(RSG 0 1)(full B)");
}

TEST(ViewerServer, VanishedAndSlowPagesAreDroppedWithoutHoldingUpPublish) {
  StaticFolder folder;
  LogLines log;
  auto o = live_options(folder);
  o.max_queued_bytes = 2u << 20;
  o.log = log.sink();
  web::ViewerServer server(o);
  server.start();

  LiveSocket healthy(server.port());
  LiveSocket vanishing(server.port());
  LiveSocket stalled(server.port());
  stalled.shrink_receive_buffer();
  ASSERT_TRUE(wait_for([&] { return server.live_clients() == 3; }));
  vanishing.vanish();

  // The healthy page reads every frame, in order, while the frames come.
  std::vector<std::string> heads;
  std::thread reader([&] {
    for (int k = 0; k < 200; ++k) {
      const auto m = healthy.read();
      heads.push_back(m.substr(0, m.find(')') + 1));
    }
  });
  // 200 frames of 64 KiB (13 MB), one a millisecond: far more than the stalled page's socket buffers and
  // queue limit take.
  const std::string body(64 * 1024, 'x');
  double slowest = 0.0;
  for (int k = 0; k < 200; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    if (k == 0) {
      server.publish("(RSG 0 1)" + body, true);
    } else {
      server.publish("(RDS " + std::to_string(k) + ")" + body, false);
    }
    slowest = std::max(slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  reader.join();
  // publish() only hands the message over: blocking on the stalled page (which never reads) would hold it
  // for good. The bound is loose on purpose: a loaded 2-core CI machine once took 0.65 s over one publish.
  EXPECT_LT(slowest, 5.0);
  ASSERT_EQ(heads.size(), 200u);
  EXPECT_EQ(heads[0], "(RSG 0 1)");
  for (int k = 1; k < 200; ++k) ASSERT_EQ(heads[k], "(RDS " + std::to_string(k) + ")");
  ASSERT_TRUE(wait_for([&] { return server.live_clients() == 1; }));
  EXPECT_EQ(log.count("too slow"), 1u);
  EXPECT_EQ(log.count("dropped"), 2u);  // one line each for the vanished and the stalled page
}

}  // namespace
