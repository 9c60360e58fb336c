#pragma once
// What the agent knows of the field (data/agent/field.toml): landmark positions, the field lines as
// segments, the goals, the ball's radius. Field frame = rcssserver3d's (left team's goal at x = -15).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::agent {

struct FieldLandmark {
  std::string name;  // F1L, ..., G2R (as vision names them)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct FieldLine {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
};

struct FieldModel {
  double length = 30.0;
  double width = 20.0;
  double goal_width = 2.1;
  double goal_height = 0.8;
  double penalty_length = 1.8;
  double penalty_width = 6.0;
  double center_radius = 2.0;
  double ball_radius = 0.042;
  std::vector<FieldLandmark> landmarks;  // 4 flags + 4 goal posts
  std::vector<FieldLine> lines;          // every segment vision reports, the centre circle as chords
  const FieldLandmark* landmark(std::string_view name) const;  // nullptr when unknown
};

// Loads the file strictly (unknown key: error naming file and key; robot/toml_reader.hpp). The lines are
// derived from the dimensions the way rcssserver3d builds them (rcssserver3d.md 2.4: halfway line, goal
// lines, side lines, 3 segments per penalty area, the centre circle as 10 chords).
FieldModel load_field_model(const std::filesystem::path& file);
// data/agent/field.toml (KICKLAB_DATA_DIR unless data_dir is given).
FieldModel load_default_field_model(const std::filesystem::path& data_dir = {});

}  // namespace kicklab::agent
