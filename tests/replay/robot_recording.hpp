#pragma once
// Reader for the "robot format" recordings of ../shared/fixtures/rcssserver3d-physics (stand.txt,
// joints.txt): one line per percept, columns named by the "# columns:" header, "-" where a value is absent;
// the last two columns are the agent's non-zero effector values ("rle3=0.5,...") and the trainer string ("_"
// = space).
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "replay_harness.hpp"

namespace kicklab::replay {

struct RobotRecording {
  std::vector<std::string> columns;  // numeric columns, in file order (without cmd and trainer)
  struct Row {
    std::map<std::string, double> values;  // absent ("-") and non-numeric (pm) columns are missing
    std::string play_mode;
    std::map<std::string, double> cmd;  // effector -> rad/s
    std::string trainer;                // "" if none
  };
  std::vector<Row> rows;

  std::optional<double> get(std::size_t i, const std::string& column) const {
    const auto& v = rows.at(i).values;
    auto it = v.find(column);
    if (it == v.end()) return std::nullopt;
    return it->second;
  }
};

inline RobotRecording read_robot_recording(const std::filesystem::path& file) {
  RobotRecording r;
  std::vector<std::string> names;
  for (const auto& line : read_lines(file)) {
    if (line.rfind("# columns:", 0) == 0) {
      std::istringstream s(line.substr(10));
      std::string n;
      while (s >> n) names.push_back(n);
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    if (names.size() < 3) throw std::runtime_error(file.string() + ": data before the '# columns:' line");
    std::istringstream s(line);
    std::vector<std::string> fields;
    std::string f;
    while (s >> f) fields.push_back(f);
    if (fields.size() != names.size()) {
      throw std::runtime_error(file.string() + ": a line has " + std::to_string(fields.size()) +
                               " fields, not " + std::to_string(names.size()));
    }
    RobotRecording::Row row;
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string& n = names[c];
      const std::string& v = fields[c];
      if (n == "pm") {
        row.play_mode = v;
      } else if (n == "cmd") {
        if (v == "-") continue;
        std::istringstream cs(v);
        std::string item;
        while (std::getline(cs, item, ',')) {
          const auto eq = item.find('=');
          row.cmd[item.substr(0, eq)] = std::stod(item.substr(eq + 1));
        }
      } else if (n == "trainer") {
        if (v == "-") continue;
        row.trainer = v;
        for (auto& ch : row.trainer) ch = ch == '_' ? ' ' : ch;
      } else if (v != "-") {
        row.values[n] = std::stod(v);
      }
    }
    r.rows.push_back(std::move(row));
  }
  for (const auto& n : names) {
    if (n != "pm" && n != "cmd" && n != "trainer") r.columns.push_back(n);
  }
  return r;
}

// The values of one kicklab perception (and the torso pose of the state it describes) under the recording's
// column names: hinge angles by perceptor name, gyr_x.., acc_x.., rf_cx.., rf_fx.., torso_x.., R11...
inline std::map<std::string, double> robot_columns(const protocol::Perception& p,
                                                   const Eigen::Isometry3d& torso,
                                                   const Eigen::Vector3d& ball, bool with_pose) {
  std::map<std::string, double> v;
  for (const auto& j : p.joints) v[j.name] = j.angle_deg;
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    v[std::string("gyr_") + axes[a]] = p.gyro->value[a];
    v[std::string("acc_") + axes[a]] = p.accel->value[a];
  }
  for (const auto& f : p.forces) {
    for (int a = 0; a < 3; ++a) {
      v[f.name + "_c" + axes[a]] = f.center[a];
      v[f.name + "_f" + axes[a]] = f.force[a];
    }
  }
  if (p.game_state) v["gt"] = p.game_state->game_time;
  if (with_pose) {
    for (int a = 0; a < 3; ++a) v[std::string("torso_") + axes[a]] = torso.translation()[a];
    for (int a = 0; a < 3; ++a) v[std::string("ball_") + axes[a]] = ball[a];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const char name[4] = {'R', static_cast<char>('1' + r), static_cast<char>('1' + c), '\0'};
        v[name] = torso.linear()(r, c);
      }
    }
  }
  return v;
}

// The reply the recording's agent sent: every effector of the 22 hinges, the listed ones non-zero.
inline std::string hinge_reply(const std::map<std::string, double>& cmd) {
  static const char* effectors[] = {"he1",  "he2",  "rae1", "rae2", "rae3", "rae4", "lae1", "lae2",
                                    "lae3", "lae4", "rle1", "rle2", "rle3", "rle4", "rle5", "rle6",
                                    "lle1", "lle2", "lle3", "lle4", "lle5", "lle6"};
  std::ostringstream s;
  for (const char* e : effectors) {
    auto it = cmd.find(e);
    s << "(" << e << " " << (it == cmd.end() ? 0.0 : it->second) << ")";
  }
  s << "(syn)";
  return s.str();
}

}  // namespace kicklab::replay
