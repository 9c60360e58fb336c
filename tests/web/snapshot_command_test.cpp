// `kicklab snapshot` through the binary: a short replay recorded from a running Simulation rendered to a
// PNG of the asked size (skipped without Chromium, viewer/node_modules, viewer/tools/snapshot.mjs or the
// built page); a damaged replay and a missing page driver are one error naming the file, exit code 1.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <zlib.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "server/scripted_agent.hpp"
#include "server/simulation.hpp"
#include "shared_dir.hpp"
#include "temp_file.hpp"

namespace {

using namespace kicklab;
namespace fs = std::filesystem;

struct Run {
  int code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// `kicklab ARGS` with stdout and stderr kept (arguments are test-made paths without quotes).
Run kicklab(const std::string& args) {
  const auto out = kicklab::testing::unique_temp_path("snapshot.out");
  const auto err = kicklab::testing::unique_temp_path("snapshot.err");
  const std::string command = "'" + (kicklab::testing::binary_dir() / "kicklab").string() + "' " + args +
                              " > '" + out.string() + "' 2> '" + err.string() + "'";
  Run r;
  const int status = std::system(command.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// Two standing players and a rolling ball, two simulated seconds, as a gzip replay.
void record_replay(const fs::path& file) {
  server::SimulationOptions o;
  o.seed = 5;
  o.noise = false;
  server::Simulation sim(o);
  for (auto side : {protocol::Side::Left, protocol::Side::Right}) {
    server::ScriptedAgentConfig c;
    c.team = side == protocol::Side::Left ? "L" : "R";
    c.unum = 1;
    c.beam_x = -3.0;
    sim.connect_inprocess(std::make_unique<server::ScriptedAgent>(c));
  }
  gzFile gz = gzopen(file.c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  sim.set_monitor_sink([&](const std::string& message, bool) {
    gzwrite(gz, message.data(), static_cast<unsigned>(message.size()));
    gzputc(gz, '\n');
  });
  for (int i = 0; i < 10; ++i) sim.cycle();
  sim.receive_trainer("(playMode PlayOn)");
  sim.receive_trainer("(ball (pos 0 0 0.5)(vel 2 1 0))");
  for (int i = 0; i < 90; ++i) sim.cycle();
  gzclose(gz);
}

std::array<std::uint32_t, 2> png_size(const fs::path& file) {
  const auto bytes = slurp(file);
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0 || bytes.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

TEST(SnapshotCommand, WritesAPngOfTheAskedSize) {
  const auto repo = kicklab::testing::source_dir();
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "/usr/bin/chromium is not installed";
  if (!fs::exists(repo / "viewer" / "node_modules")) GTEST_SKIP() << "viewer/node_modules is missing";
  if (!fs::exists(repo / "viewer" / "tools" / "snapshot.mjs"))
    GTEST_SKIP() << "viewer/tools/snapshot.mjs is missing";
  if (!fs::exists(kicklab::testing::binary_dir() / "viewer" / "index.html"))
    GTEST_SKIP() << "the page is not built";
  const auto replay = kicklab::testing::unique_temp_path("snapshot.log.gz");
  const auto png = kicklab::testing::unique_temp_path("snapshot.png");
  record_replay(replay);
  const auto r = kicklab("snapshot '" + replay.string() + "' --at 1.5 -o '" + png.string() +
                         "' --width 320 --height 240");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(png_size(png), (std::array<std::uint32_t, 2>{320, 240})) << r.err;
  EXPECT_NE(r.out.find("320x240"), std::string::npos) << r.out;
  fs::remove(replay);
  fs::remove(png);
}

TEST(SnapshotCommand, DamagedReplayIsAnErrorNamingTheFile) {
  const auto replay = kicklab::testing::unique_temp_path("snapshot_cut.log");
  std::ofstream(replay, std::ios::binary) << "((time 0))(RSG 0 1)((nd TRF))\n((time 0.04))(RDS 0";  // no '\n'
  const auto png = kicklab::testing::unique_temp_path("snapshot_cut.png");
  const auto r = kicklab("snapshot '" + replay.string() + "' --at 0 -o '" + png.string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(replay.string() + ":2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
  fs::remove(replay);
}

TEST(SnapshotCommand, MissingPageDriverIsAnErrorNamingIt) {
  if (std::system("command -v node > /dev/null") != 0) GTEST_SKIP() << "node is not installed";
  const auto replay = kicklab::testing::unique_temp_path("snapshot_ok.log");
  std::ofstream(replay, std::ios::binary) << "((time 0))(RSG 0 1)((nd TRF))\n";
  const auto script = kicklab::testing::unique_temp_path("no_such_snapshot.mjs");
  const auto r =
      kicklab("snapshot '" + replay.string() + "' --at 0 -o x.png --script '" + script.string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(script.string()), std::string::npos) << r.err;
  fs::remove(replay);
}

}  // namespace
