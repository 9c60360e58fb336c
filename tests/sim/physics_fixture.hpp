#pragma once
// Readers for the rcssserver3d physics recordings (../shared/fixtures/rcssserver3d-physics, format in its
// README.md): ball files (one line per monitor frame) and robot files (one line per percept).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace kicklab::sim::testing {

struct BallFrame {
  double t_rel = 0.0;  // s since the ball command was applied
  double x = 0.0, y = 0.0, z = 0.0;
};

inline std::vector<BallFrame> read_ball_recording(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  std::vector<BallFrame> frames;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double now = 0, gt = 0;
    std::string pm;
    BallFrame f;
    ss >> now >> f.t_rel >> gt >> pm >> f.x >> f.y >> f.z;
    if (!ss) throw std::runtime_error("bad ball line in " + file.string() + ": " + line);
    frames.push_back(f);
  }
  return frames;
}

// One percept line of a robot recording: named numeric columns ("-" becomes NaN), plus cmd.
struct RobotLine {
  std::map<std::string, double> v;
  std::string pm;
  std::string cmd;
  double at(const std::string& k) const {
    auto it = v.find(k);
    if (it == v.end()) throw std::runtime_error("no column " + k);
    return it->second;
  }
  bool has(const std::string& k) const { return v.count(k) != 0 && !std::isnan(v.at(k)); }
};

inline std::vector<RobotLine> read_robot_recording(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  std::vector<std::string> columns;
  std::vector<RobotLine> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# columns:", 0) == 0) {
      std::istringstream ss(line.substr(10));
      std::string c;
      while (ss >> c) columns.push_back(c);
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<std::string> tok;
    std::string t;
    while (ss >> t) tok.push_back(t);
    if (tok.size() != columns.size()) throw std::runtime_error("column count mismatch in " + file.string());
    RobotLine r;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == "pm") {
        r.pm = tok[i];
      } else if (columns[i] == "cmd") {
        r.cmd = tok[i];
      } else if (columns[i] == "trainer") {
      } else {
        r.v[columns[i]] = tok[i] == "-" ? std::nan("") : std::stod(tok[i]);
      }
    }
    lines.push_back(std::move(r));
  }
  return lines;
}

// Parses a cmd column ("rle3=0.5,rle4=-1" or "-") into effector -> rad/s.
inline std::map<std::string, double> parse_cmd(const std::string& cmd) {
  std::map<std::string, double> out;
  if (cmd == "-") return out;
  std::string item;
  std::istringstream ss(cmd);
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw std::runtime_error("bad cmd item " + item);
    out[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
  }
  return out;
}

}  // namespace kicklab::sim::testing
