#pragma once
// Server -> agent messages (rcssserver3d.md 2.3-2.4). The writer streams one message in the order the
// caller gives (the server follows rcssserver3d's order); the parser reads any message into a Perception and
// keeps the order of its items, so structure and order can be compared with real recordings.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/parse_error.hpp"
#include "protocol/side.hpp"
#include "sexp/reader.hpp"

namespace kicklab::protocol {

struct Polar {
  double distance = 0.0;
  double theta_deg = 0.0;  // horizontal, positive to the left
  double phi_deg = 0.0;    // elevation, positive up
};

struct SeenObject {
  std::string name;  // F1L, F2R, G1L, G2R, B
  Polar pol;
};

struct SeenPart {
  std::string name;  // head, rlowerarm, llowerarm, rfoot, lfoot
  Polar pol;
};

struct SeenPlayer {
  std::string team;
  int id = 0;
  std::vector<SeenPart> parts;
};

struct SeenLine {
  Polar a;
  Polar b;
};

struct See {
  std::vector<SeenObject> objects;  // flags, goal posts, ball: in message order
  std::vector<SeenPlayer> players;
  std::vector<SeenLine> lines;
};

struct GameStatePercept {
  std::optional<int> unum;   // only in the first GS after the team is assigned
  std::optional<Side> team;  // idem
  int score_left = 0;
  int score_right = 0;
  double game_time = 0.0;
  std::string play_mode;
};

struct HearPercept {
  std::string team;   // with LabelMessages = true
  double time = 0.0;  // game time
  bool self = false;  // "self" instead of a direction
  double direction_deg = 0.0;
  std::string message;
};

struct JointPercept {
  std::string name;  // hj1, raj1, rlj6, ...
  double angle_deg = 0.0;
};

struct ForcePercept {
  std::string name;  // rf, lf, rf1, lf1
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};

struct VectorPercept {
  std::string name;  // "torso"
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

// The kinds of top-level items, for comparing message structure.
enum class PerceptKind { Time, GameState, Hear, Gyro, Accel, Joint, Force, See, Unknown };

struct Perception {
  std::optional<double> time;  // (time (now t)): server time
  std::optional<GameStatePercept> game_state;
  std::vector<HearPercept> hear;
  std::optional<VectorPercept> gyro;   // deg/s, as sent
  std::optional<VectorPercept> accel;  // m/s^2
  std::vector<JointPercept> joints;    // degrees, as sent
  std::vector<ForcePercept> forces;
  std::optional<See> see;
  std::vector<PerceptKind> order;    // every top-level item in message order
  std::vector<std::string> unknown;  // names of top-level items not understood (kept, not fatal)

  const JointPercept* joint(std::string_view name) const;
  const ForcePercept* force(std::string_view name) const;
};

// Parses one message (without its length prefix). Throws ParseError naming the offset and the fault: a
// malformed S-expression, a known item with a missing or non-numeric field ("nan"/"inf" are not numbers, see
// sexp/number.hpp), an unknown GS key. Unknown top-level items are kept by name (`unknown`), not fatal.
// hear is read with or without the team label: (hear [team] time self|direction message).
Perception parse_perception(std::string_view message);

// The same for a stream of messages (an agent's hot path): the parser keeps its node array and the
// Perception's vectors from message to message instead of allocating them anew.
class PerceptionParser {
 public:
  // Throws ParseError like parse_perception; the result is valid until the next call (empty after a throw).
  const Perception& parse(std::string_view message);

 private:
  sexp::Document doc_;
  Perception perception_;
};

// Writes a message item by item, appending to the caller's string; numbers with 2 decimals exactly as
// rcssserver3d prints them (printf "%.2f": half to even on the binary value, "-0.00" kept), integers as
// integers, and the same separators as rcssserver3d (a space between the sub-items of an item, none between
// top-level items). See writes its objects, then players, then lines, as rcssserver3d does.
class PerceptionWriter {
 public:
  explicit PerceptionWriter(std::string& out) : out_(out) {}
  void time(double now);
  void game_state(const GameStatePercept& gs);
  void hear(const HearPercept& h);
  void gyro(std::string_view name, const Eigen::Vector3d& deg_per_s);
  void accel(std::string_view name, const Eigen::Vector3d& m_per_s2);
  void joint(std::string_view name, double angle_deg);
  void force(std::string_view name, const Eigen::Vector3d& center, const Eigen::Vector3d& force);
  void see(const See& see);

 private:
  std::string& out_;
};

// The message's structure, for comparing with real recordings: one entry per top-level item in order,
// "time", "GS", "hear", "GYR", "ACC", "See", "?" (unknown), and "HJ:<name>" / "FRP:<name>".
std::vector<std::string> perception_structure(const Perception& p);

// Convenience: the whole Perception back to text, in its `order` (used by tests and tools). For every one of
// the 2,030 recorded perceptions (agent_msgs.txt, rules_agent_*.txt) write_perception(parse_perception(line))
// is the line itself, byte for byte. Unknown items are not written (only their names were kept).
std::string write_perception(const Perception& p);

}  // namespace kicklab::protocol
