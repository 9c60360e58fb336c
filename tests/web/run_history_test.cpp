// `kicklab view RUN_FOLDER`'s API: /api/info in run mode, and /api/history?from=BYTES giving exactly the
// whole lines history.jsonl gained past BYTES while a run appends to it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "temp_file.hpp"
#include "web/run_source.hpp"
#include "web/viewer_server.hpp"
#include "web_client.hpp"

namespace {

using namespace kicklab;
namespace fs = std::filesystem;
using kicklab::testing::http_get;

void append(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary | std::ios::app) << text;
}

TEST(RunHistory, OffsetOfTheQuery) {
  EXPECT_EQ(web::history_offset("/api/history"), 0u);
  EXPECT_EQ(web::history_offset("/api/history?from=120"), 120u);
  EXPECT_EQ(web::history_offset("/api/history?x=1&from=7"), 7u);
  EXPECT_EQ(web::history_offset("/api/history?from=-1"), std::nullopt);
  EXPECT_EQ(web::history_offset("/api/history?from=12a"), std::nullopt);
  EXPECT_EQ(web::history_offset("/api/history?from="), std::nullopt);
}

TEST(RunHistory, ServesWhatWasAppendedSinceTheOffset) {
  const auto folder = kicklab::testing::unique_temp_path("run_folder");
  fs::create_directories(folder);
  web::ViewerOptions o;
  o.static_dir = folder / "no_page";
  o.mode = web::ViewerMode::Run;
  o.run_folder = folder;
  web::ViewerServer server(o);
  server.start();

  const auto info = nlohmann::json::parse(http_get(server.port(), "/api/info").body);
  EXPECT_EQ(info["mode"], "run");
  EXPECT_EQ(info["name"], folder.filename().string());

  // Before the first evaluation there is no file: an empty history.
  auto r = http_get(server.port(), "/api/history?from=0");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, "");

  const std::string first = R"({"evaluation":0,"fitness":1.5,"params":{"a":0.1}})"
                            "\n"
                            R"({"evaluation":1,"fitness":2.25,"params":{"a":0.2}})"
                            "\n";
  append(folder / web::kHistoryFile, first);
  r = http_get(server.port(), "/api/history");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, first);

  // The run goes on: the next poll gets exactly the new bytes, a half-written line only once it is whole.
  const std::string second = R"({"evaluation":2,"fitness":3.0,"params":{"a":0.3}})"
                             "\n";
  append(folder / web::kHistoryFile, second + R"({"evaluation":3,"fit)");
  const auto from = std::to_string(first.size());
  EXPECT_EQ(http_get(server.port(), "/api/history?from=" + from).body, second);
  append(folder / web::kHistoryFile, "ness\":4.0}\n");
  const auto from2 = std::to_string(first.size() + second.size());
  EXPECT_EQ(http_get(server.port(), "/api/history?from=" + from2).body,
            "{\"evaluation\":3,\"fitness\":4.0}\n");
  const auto end = std::to_string(fs::file_size(folder / web::kHistoryFile));
  r = http_get(server.port(), "/api/history?from=" + end);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, "");

  // Past the end (the file was replaced): 416 with the size; not a number: 400.
  r = http_get(server.port(), "/api/history?from=100000");
  EXPECT_EQ(r.status, 416);
  EXPECT_EQ(nlohmann::json::parse(r.body)["size"], fs::file_size(folder / web::kHistoryFile));
  EXPECT_EQ(http_get(server.port(), "/api/history?from=ten").status, 400);
  // Run mode has no replay and no live stream.
  EXPECT_EQ(http_get(server.port(), "/api/replay").status, 404);
  server.stop();
  fs::remove_all(folder);
}

}  // namespace
