// `kicklab view FILE --http 0` through the binary: the URL on the first line of stdout, the API behind it,
// a clean exit on SIGTERM; a damaged replay named on stderr, given to the page as 422, and exit code 1.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "shared_dir.hpp"
#include "temp_file.hpp"
#include "web_client.hpp"

namespace {

namespace fs = std::filesystem;
using kicklab::testing::http_get;

// A running `kicklab view`, its stdout and stderr as pipes.
class ViewProcess {
 public:
  explicit ViewProcess(const std::vector<std::string>& args) {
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
  ~ViewProcess() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_) std::fclose(out_);
    ::close(err_fd_);
  }
  std::string first_line() {
    char line[512] = {};
    if (!std::fgets(line, sizeof line, out_)) return "";
    std::string s(line);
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

std::uint16_t port_of(const std::string& url) {
  std::smatch m;
  const std::regex re(R"(^http://127\.0\.0\.1:(\d+)/$)");
  if (!std::regex_match(url, m, re)) return 0;
  return static_cast<std::uint16_t>(std::stoi(m[1].str()));
}

// A short replay: three monitor messages, gzip-compressed.
void write_replay(const fs::path& file, const std::vector<std::string>& lines) {
  gzFile gz = gzopen(file.c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  for (const auto& l : lines) {
    gzwrite(gz, l.data(), static_cast<unsigned>(l.size()));
    gzputc(gz, '\n');
  }
  gzclose(gz);
}

TEST(ViewCommand, PrintsTheUrlFirstAndServesTheReplay) {
  const auto file = kicklab::testing::unique_temp_path("view_command.log.gz");
  const std::vector<std::string> lines = {"((time 0)(half 1))(RSG 0 1)((nd TRF))",
                                          "((time 0.04))(RDS 0 1)((nd))", "((time 0.08))(RDS 0 1)((nd))"};
  write_replay(file, lines);
  const auto empty_dir = kicklab::testing::unique_temp_path("view_command_page");
  fs::create_directories(empty_dir);
  std::ofstream(empty_dir / "index.html") << "<title>page</title>";

  ViewProcess view({"view", file.string(), "--http", "0", "--viewer-dir", empty_dir.string()});
  const auto url = view.first_line();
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
  ViewProcess view({"view", file.string(), "--http", "0"});
  const auto port = port_of(view.first_line());
  ASSERT_NE(port, 0);
  const auto r = http_get(port, "/api/replay");
  EXPECT_EQ(r.status, 422);
  const auto error = nlohmann::json::parse(r.body)["error"].get<std::string>();
  EXPECT_NE(error.find(file.string() + ":2"), std::string::npos) << error;  // file and line of the fault
  EXPECT_EQ(view.terminate(), 1);
  EXPECT_NE(view.stderr_text().find(error), std::string::npos);
  fs::remove(file);
}

}  // namespace
