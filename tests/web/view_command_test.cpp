// The binary: `kicklab view FILE --http 0` prints the URL on the first line of stdout and serves the API
// behind it, exits cleanly on SIGTERM; a damaged replay is named on stderr, given to the page as 422, and
// the exit code is 1; a run folder is served as its history. `kicklab server --http 0` streams the running
// game to pages beside a TCP monitor, and relays RoboViz drawings from its --draw-port to them.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/ip/udp.hpp>
#include <boost/asio/read.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "drawing_datagram.hpp"
#include "gzip_lines.hpp"
#include "shared_dir.hpp"
#include "temp_file.hpp"
#include "web_client.hpp"

namespace {

namespace fs = std::filesystem;
using kicklab::testing::http_get;

// A running `kicklab` subcommand, its stdout and stderr as pipes.
class KicklabProcess {
 public:
  explicit KicklabProcess(const std::vector<std::string>& args) {
    int out[2];
    int err[2];
    EXPECT_EQ(::pipe(out), 0);
    EXPECT_EQ(::pipe(err), 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      ::dup2(err[1], 2);
      ::close(out[0]);
      ::close(err[0]);
      std::vector<char*> argv;
      const std::string binary = (kicklab::testing::binary_dir() / "kicklab").string();
      argv.push_back(const_cast<char*>(binary.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    ::close(err[1]);
    out_ = ::fdopen(out[0], "r");
    err_fd_ = err[0];
  }
  ~KicklabProcess() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_) std::fclose(out_);
    ::close(err_fd_);
  }
  // The next line the command prints itself, skipping log lines ("[2026-...] [info] ..."): a build without
  // the viewer page logs one about it between the port lines.
  std::string next_line() {
    char line[512] = {};
    std::string s;
    do {
      if (!std::fgets(line, sizeof line, out_)) return "";
      s = line;
    } while (s.starts_with("[20"));
    if (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  }
  // Exit code after SIGTERM (-1 when it did not exit normally).
  int terminate() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string stderr_text() {  // after terminate()
    std::string text;
    char buf[4096];
    ssize_t n = 0;
    while ((n = ::read(err_fd_, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
    return text;
  }

 private:
  pid_t pid_ = -1;
  bool waited_ = false;
  FILE* out_ = nullptr;
  int err_fd_ = -1;
};

std::uint16_t port_of(const std::string& url, const std::string& prefix = "") {
  std::smatch m;
  const std::regex re("^" + prefix + R"(http://127\.0\.0\.1:(\d+)/$)");
  if (!std::regex_match(url, m, re)) return 0;
  return static_cast<std::uint16_t>(std::stoi(m[1].str()));
}

TEST(ViewCommand, PrintsTheUrlFirstAndServesTheReplay) {
  const auto file = kicklab::testing::unique_temp_path("view_command.log.gz");
  const std::vector<std::string> lines = {"((time 0)(half 1))(RSG 0 1)((nd TRF))",
                                          "((time 0.04))(RDS 0 1)((nd))", "((time 0.08))(RDS 0 1)((nd))"};
  kicklab::testing::write_gzip_lines(file, lines);
  const auto empty_dir = kicklab::testing::unique_temp_path("view_command_page");
  fs::create_directories(empty_dir);
  std::ofstream(empty_dir / "index.html") << "<title>page</title>";

  KicklabProcess view({"view", file.string(), "--http", "0", "--viewer-dir", empty_dir.string()});
  const auto url = view.next_line();
  const auto port = port_of(url);
  ASSERT_NE(port, 0) << "first line: '" << url << "'";

  const auto info = http_get(port, "/api/info");
  EXPECT_EQ(info.status, 200);
  const auto j = nlohmann::json::parse(info.body);
  EXPECT_EQ(j["mode"], "replay");
  EXPECT_EQ(j["name"], file.filename().string());
  EXPECT_EQ(http_get(port, "/api/replay").body, lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n");
  EXPECT_EQ(http_get(port, "/").body, "<title>page</title>");
  EXPECT_EQ(view.terminate(), 0);
  fs::remove(file);
  fs::remove_all(empty_dir);
}

TEST(ViewCommand, DamagedReplayIsReportedOnStderrAndThePage) {
  const auto file = kicklab::testing::unique_temp_path("view_command_cut.log");
  std::ofstream(file, std::ios::binary) << "((time 0))(RSG 0 1)((nd TRF))\n((time 0.04))(RDS 0";  // no '\n'
  KicklabProcess view({"view", file.string(), "--http", "0"});
  const auto port = port_of(view.next_line());
  ASSERT_NE(port, 0);
  const auto r = http_get(port, "/api/replay");
  EXPECT_EQ(r.status, 422);
  const auto error = nlohmann::json::parse(r.body)["error"].get<std::string>();
  EXPECT_NE(error.find(file.string() + ":2"), std::string::npos) << error;  // file and line of the fault
  EXPECT_EQ(view.terminate(), 1);
  EXPECT_NE(view.stderr_text().find(error), std::string::npos);
  fs::remove(file);
}

TEST(ViewCommand, ServesARunFolderAsItsHistory) {
  const auto folder = kicklab::testing::unique_temp_path("view_run");
  fs::create_directories(folder);
  const std::string line = "{\"evaluation\":0,\"fitness\":0.5}\n";
  std::ofstream(folder / "history.jsonl", std::ios::binary) << line;
  KicklabProcess view({"view", folder.string(), "--http", "0"});
  const auto port = port_of(view.next_line());
  ASSERT_NE(port, 0);
  EXPECT_EQ(nlohmann::json::parse(http_get(port, "/api/info").body)["mode"], "run");
  EXPECT_EQ(http_get(port, "/api/history?from=0").body, line);
  std::ofstream(folder / "history.jsonl", std::ios::binary | std::ios::app) << line;
  EXPECT_EQ(http_get(port, "/api/history?from=" + std::to_string(line.size())).body, line);
  EXPECT_EQ(view.terminate(), 0);
  fs::remove_all(folder);
}

// Port of "<what> on 127.0.0.1:PORT" in the server's first line.
std::uint16_t port_after(const std::string& line, const std::string& what) {
  std::smatch m;
  if (!std::regex_search(line, m, std::regex(what + R"( on 127\.0\.0\.1:(\d+))"))) return 0;
  return static_cast<std::uint16_t>(std::stoi(m[1].str()));
}

TEST(ServerCommand, StreamsTheGameToPagesBesideATcpMonitor) {
  KicklabProcess server({"server", "--port", "0", "--monitor-port", "0", "--http", "0", "--draw-port", "0",
                         "--inprocess", "stand:2"});
  const auto ports = server.next_line();
  const auto monitor_port = port_after(ports, "monitors");
  ASSERT_NE(monitor_port, 0) << ports;
  const auto url = server.next_line();
  const auto http_port = port_of(url, "kicklab server: viewer at ");
  ASSERT_NE(http_port, 0) << url;
  const auto drawings = server.next_line();
  const auto draw_port = port_after(drawings, "drawings");
  ASSERT_NE(draw_port, 0) << drawings;
  EXPECT_EQ(nlohmann::json::parse(http_get(http_port, "/api/info").body)["mode"], "live");

  namespace net = boost::asio;
  net::io_context io;
  {
    // A TCP monitor (RoboViz) gets the stream too while the page is connected.
    kicklab::testing::LiveSocket page(http_port);
    net::ip::tcp::socket monitor(io);
    monitor.connect({net::ip::make_address("127.0.0.1"), monitor_port});
    kicklab::testing::set_receive_timeout(monitor, 10);
    std::uint8_t length[4];
    net::read(monitor, net::buffer(length));
    std::string frame((std::size_t{length[0]} << 24) | (length[1] << 16) | (length[2] << 8) | length[3],
                      '\0');
    net::read(monitor, net::buffer(frame));
    EXPECT_NE(frame.find("(RSG 0 1)"), std::string::npos) << frame.substr(0, 200);

    const auto first = page.read();
    EXPECT_NE(first.find("(RSG 0 1)"), std::string::npos) << first.substr(0, 200);
    monitor.close();
    // Updates go on after the TCP monitor left (0.04 s a frame: 25 frames is a second).
    int updates = 0;
    for (int k = 0; k < 25; ++k) updates += page.read().find("(RDS 0 1)") != std::string::npos;
    EXPECT_GT(updates, 10);
  }
  // A page that comes later starts with a full state.
  kicklab::testing::LiveSocket late(http_port);
  EXPECT_NE(late.read().find("(RSG 0 1)"), std::string::npos);
  // An agent's drawing reaches it among the monitor messages.
  net::ip::udp::socket agent(io, net::ip::udp::endpoint(net::ip::udp::v4(), 0));
  kicklab::testing::DrawingDatagram circle;
  circle.command(1, 0).numbers({1, 2, 0.5, 3}).color({0, 255, 0}).text("me.circle");
  agent.send_to(net::buffer(circle.bytes()), {net::ip::make_address("127.0.0.1"), draw_port});
  std::string frame;
  for (int k = 0; k < 100 && frame.rfind("draw ", 0) != 0; ++k) frame = late.read();
  ASSERT_EQ(frame.rfind("draw ", 0), 0u) << "no drawing among 100 frames";
  const auto j = nlohmann::json::parse(frame.substr(5));
  EXPECT_EQ(j["op"], "circle");
  EXPECT_EQ(j["set"], "me.circle");
  EXPECT_DOUBLE_EQ(j["x"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["radius"].get<double>(), 0.5);
  EXPECT_EQ(server.terminate(), 0);
}

}  // namespace
