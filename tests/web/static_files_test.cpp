// Which file a request names: the folder's own files, never one outside it.
#include "web/static_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "temp_file.hpp"

namespace {

namespace fs = std::filesystem;
using kicklab::web::content_type_for;
using kicklab::web::decode_target_path;
using kicklab::web::resolve_static_path;

class StaticFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = kicklab::testing::unique_temp_path("static_files_root");
    fs::create_directories(root_ / "assets");
    std::ofstream(root_ / "index.html") << "<html></html>";
    std::ofstream(root_ / "assets" / "app.js") << "1";
    outside_ = kicklab::testing::unique_temp_path("static_files_outside");
    fs::create_directories(outside_);
    std::ofstream(outside_ / "secret.txt") << "x";
    fs::create_directory_symlink(outside_, root_ / "link");
  }
  void TearDown() override {
    fs::remove_all(root_);
    fs::remove_all(outside_);
  }
  fs::path root_;
  fs::path outside_;
};

TEST_F(StaticFiles, RootAndFoldersMeanTheirIndex) {
  EXPECT_EQ(resolve_static_path(root_, "/"), root_ / "index.html");
  EXPECT_EQ(resolve_static_path(root_, "/?x=1"), root_ / "index.html");
  EXPECT_EQ(resolve_static_path(root_, "/assets/app.js?v=3#top"), root_ / "assets" / "app.js");
  EXPECT_EQ(resolve_static_path(root_, "//assets/./app.js"), root_ / "assets" / "app.js");
  EXPECT_EQ(resolve_static_path(root_, "/assets/"), root_ / "assets" / "index.html");
  EXPECT_EQ(resolve_static_path(root_, "/a%20b.js"), root_ / "a b.js");  // need not exist
}

TEST_F(StaticFiles, NothingOutsideTheFolder) {
  for (const char* target :
       {"/../etc/passwd", "/assets/../../etc/passwd", "/%2e%2e/etc/passwd", "/%2E%2E%2fx", "/..",
        "assets/app.js", "", "/a\\..\\b", "/a%00b", "/%zz", "/%4", "/link/secret.txt"}) {
    EXPECT_EQ(resolve_static_path(root_, target), std::nullopt) << target;
  }
}

TEST(StaticFileTypes, ContentTypeFollowsTheExtension) {
  EXPECT_EQ(content_type_for("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type_for("assets/index-4f2a.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_for("a.CSS"), "text/css; charset=utf-8");
  EXPECT_EQ(content_type_for("logo.svg"), "image/svg+xml");
  EXPECT_EQ(content_type_for("frame.png"), "image/png");
  EXPECT_EQ(content_type_for("data.json"), "application/json");
  EXPECT_EQ(content_type_for("blob.bin"), "application/octet-stream");
  EXPECT_EQ(decode_target_path("/a%2Fb?c"), "/a/b");
}

}  // namespace
