#include "agent/motion/walk/walk_sets.hpp"

#include <algorithm>

namespace kicklab::agent::walk {

namespace {
constexpr const char* kBaseSet = "initial";
}

std::filesystem::path walk_params_dir(const std::filesystem::path& data_dir) {
  const std::filesystem::path root = data_dir.empty() ? std::filesystem::path(KICKLAB_DATA_DIR) : data_dir;
  return root / "params" / "walk";
}

std::vector<std::filesystem::path> walk_set_files(const std::string& set, int robot_type,
                                                  const std::filesystem::path& data_dir) {
  const std::filesystem::path dir = walk_params_dir(data_dir);
  const std::filesystem::path type_dir = dir / ("type" + std::to_string(robot_type));
  std::vector<std::filesystem::path> files{dir / (std::string(kBaseSet) + ".toml")};
  const auto add_if_present = [&](const std::filesystem::path& file) {
    if (std::filesystem::exists(file)) files.push_back(file);
  };
  add_if_present(type_dir / (std::string(kBaseSet) + ".toml"));
  if (set != kBaseSet) {
    const std::filesystem::path own = dir / (set + ".toml");
    const std::filesystem::path type_own = type_dir / (set + ".toml");
    if (!std::filesystem::exists(own) && !std::filesystem::exists(type_own)) {
      throw WalkParamsError("walk set '" + set + "': neither " + own.string() + " nor " + type_own.string() +
                            " exists");
    }
    add_if_present(own);
    add_if_present(type_own);
  }
  return files;
}

WalkSets load_walk_sets(int robot_type, const std::filesystem::path& data_dir,
                        const std::vector<std::filesystem::path>& extra,
                        const std::map<std::string, std::string>& set_layers) {
  const std::filesystem::path dir = walk_params_dir(data_dir);
  if (!std::filesystem::is_directory(dir)) throw WalkParamsError(dir.string() + ": no walk parameter folder");
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") names.push_back(entry.path().stem());
  }
  if (std::find(names.begin(), names.end(), kBaseSet) == names.end()) {
    throw WalkParamsError(dir.string() + ": no " + kBaseSet + ".toml (the base every set is layered on)");
  }
  for (const auto& [set, text] : set_layers) {
    if (std::find(names.begin(), names.end(), set) == names.end()) {
      throw WalkParamsError("a layer for walk set '" + set + "', which " + dir.string() + " does not have");
    }
  }
  WalkSets sets;
  for (const std::string& name : names) {
    std::vector<std::filesystem::path> files = walk_set_files(name, robot_type, data_dir);
    files.insert(files.end(), extra.begin(), extra.end());
    std::vector<WalkTextLayer> texts;
    if (const auto it = set_layers.find(name); it != set_layers.end()) texts.push_back({name + " layer", it->second});
    sets.emplace(name, load_walk_params(files, texts));
  }
  return sets;
}

}  // namespace kicklab::agent::walk
