// Enforces the layering of DESIGN.md: a folder under src/ may include headers only from the folders it is
// allowed to depend on. The agent in particular never sees the simulator (it talks only through the
// protocol), which is what makes a skill tuned in-process behave the same on a real rcssserver3d.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "shared_dir.hpp"

namespace {

const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> table = {
      {"sexp", {}},
      {"protocol", {"sexp"}},
      {"robot", {"sexp", "protocol"}},
      {"sim", {"sexp", "protocol", "robot"}},
      {"referee", {"sexp", "protocol", "robot", "sim"}},
      {"server", {"sexp", "protocol", "robot", "sim", "referee"}},
      {"match", {"sexp", "protocol", "robot", "sim", "referee", "server", "agent"}},
      {"web", {"sexp", "protocol", "robot", "sim", "referee", "server", "match"}},
      {"agent", {"sexp", "protocol", "robot"}},
      {"opt", {}},
      {"tasks", {"sexp", "protocol", "robot", "sim", "referee", "server", "match", "agent", "opt"}},
      {"experiments", {"sexp", "protocol", "robot", "sim", "referee", "server", "match", "agent", "opt", "tasks"}},
      {"apps",
       {"sexp", "protocol", "robot", "sim", "referee", "server", "match", "web", "agent", "opt", "tasks",
        "experiments"}},
  };
  return table;
}

}  // namespace

TEST(Layering, EverySrcFolderIsKnown) {
  const auto src = kicklab::testing::source_dir() / "src";
  int folders = 0;
  for (const auto& entry : std::filesystem::directory_iterator(src)) {
    if (!entry.is_directory()) continue;
    ++folders;
    EXPECT_TRUE(allowed().contains(entry.path().filename().string()))
        << "src/" << entry.path().filename().string() << " is not in the layering table of this test";
  }
  EXPECT_GE(folders, 5);
}

TEST(Layering, IncludesRespectTheLayers) {
  const auto src = kicklab::testing::source_dir() / "src";
  const std::regex include_re(R"re(^\s*#\s*include\s*"([a-z_]+)/[^"]+")re");
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(src)) {
    if (!entry.is_regular_file()) continue;
    const auto ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    const auto rel = std::filesystem::relative(entry.path(), src);
    const std::string folder = rel.begin()->string();
    const auto layer = allowed().find(folder);
    if (layer == allowed().end()) continue;  // reported by the test above
    std::ifstream in(entry.path());
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string target = m[1].str();
      if (target == folder || !allowed().contains(target)) continue;
      ++checked;
      EXPECT_TRUE(layer->second.contains(target))
          << "src/" << rel.string() << ":" << lineno << " includes " << target << "/, which layer '" << folder
          << "' may not depend on";
    }
  }
  EXPECT_GT(checked, 0) << "no cross-folder include found: is the regex still right?";
}
