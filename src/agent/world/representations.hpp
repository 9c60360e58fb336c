#pragma once
// What the world model knows, as plain structs (representations in B-Human's sense: see core/module.hpp).
// Frames:
//   torso frame  - the robot frame of robot/kinematics.hpp (x right, y forward, z up, origin torso centre);
//   ground frame - egocentric and level: origin below the torso centre on the ground, z up (against
//                  gravity), y = the torso's forward direction projected on the ground;
//   team frame   - the field seen by the agent's team: origin at the centre spot, +x towards the opponent
//                  goal, own goal at x = -15; rotations counter-clockwise from +x. For the left team it is
//                  rcssserver3d's field frame, for the right team that frame turned by 180 degrees. Beam
//                  takes team-frame coordinates, so the agent never flips anything itself.
// Units: SI (m, s, rad); degrees only at the protocol boundary.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/side.hpp"

#include "agent/world/team_message.hpp"

namespace kicklab::agent {

// The parsed perception, as the runtime hands it to the world model (a representation name only, for the
// module order check: WorldModel::inputs()).
struct PerceptionInput {
  static constexpr std::string_view kName = "Perception";
};

// What the game state perceptor said (GS), plus the clocks.
struct GameInfo {
  static constexpr std::string_view kName = "GameInfo";
  double server_time = 0.0;  // (time (now t))
  double dt = 0.02;          // server time since the previous perception (0.02, more when cycles were lost)
  double game_time = 0.0;
  std::string play_mode;     // "BeforeKickOff", "PlayOn", ...
  protocol::Side side = protocol::Side::None;  // known after the first GS with (team ...)
  int unum = 0;                                // idem
  int score_own = 0;
  int score_opp = 0;
  std::string team_name;  // ours, from the agent's configuration (hear messages are labelled with it)
};

enum class FallState { Upright, Front, Back, Left, Right };
std::string_view to_string(FallState f);

struct FootContact {
  bool touching = false;                           // an FRP item was sent this cycle
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // foot frame, m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N
};

// The robot's own body from the joint, inertial and force perceptors.
struct BodyState {
  static constexpr std::string_view kName = "BodyState";
  std::vector<double> joint_angles;  // rad, RobotModel::joints order (0 for a joint not in the message)
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, torso frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2, torso frame (reads +9.81 z at rest)
  FootContact left_foot, right_foot, left_toe, right_toe;
  // Unit vector "up" (against gravity) in the torso frame, from the accelerometer (low-pass) and gyro.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // The torso's roll and pitch from `up` (rad): the rotation taking the torso frame to a level frame.
  Eigen::Quaterniond tilt = Eigen::Quaterniond::Identity();
  FallState fall = FallState::Upright;
  double fallen_for = 0.0;  // s lying in the current fall state (0 when upright)
};

// One landmark seen this cycle, in the ground frame.
struct SeenLandmark {
  std::string name;                                  // F1L, F2L, F1R, F2R, G1L, G2L, G1R, G2R
  Eigen::Vector3d field = Eigen::Vector3d::Zero();   // where it is, field frame (rcssserver3d)
  Eigen::Vector3d ground = Eigen::Vector3d::Zero();  // where it was seen, ground frame
};

struct SeenLine {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // end points, ground frame (the visible part of the line)
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

struct SeenPlayerPart {
  std::string name;  // head, rlowerarm, llowerarm, rfoot, lfoot
  Eigen::Vector3d ground = Eigen::Vector3d::Zero();
};

struct SeenRobot {
  bool teammate = false;
  int unum = 0;
  std::vector<SeenPlayerPart> parts;
};

// This cycle's vision turned into the ground frame with forward kinematics of the head and the torso tilt.
// `seen` is false on the two cycles out of three without a See item (everything else is then empty).
struct VisionFrame {
  static constexpr std::string_view kName = "VisionFrame";
  bool seen = false;
  double time = 0.0;  // server time of the See
  std::vector<SeenLandmark> landmarks;
  std::vector<SeenLine> lines;
  std::optional<Eigen::Vector3d> ball;  // ball centre, ground frame
  std::vector<SeenRobot> robots;        // other robots (our own parts are dropped)
};

// Where the agent is: the torso centre projected on the ground, team frame.
struct SelfPose {
  static constexpr std::string_view kName = "SelfPose";
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;  // rad, direction of the torso's forward axis
  bool localized = false;  // an estimate consistent with recent observations
  double spread = 1e9;     // m: the particle cloud's position standard deviation
  double last_update_time = -1.0;  // server time of the last vision update
  // Ground frame <-> team frame.
  Eigen::Vector2d to_team(const Eigen::Vector2d& ground) const;
  Eigen::Vector2d to_ground(const Eigen::Vector2d& team) const;
};

struct BallEstimate {
  static constexpr std::string_view kName = "BallEstimate";
  bool known = false;  // seen at least once since the last reset
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // team frame, m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // team frame, m/s
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
  double last_seen_time = -1.0;  // server time
  bool seen_now = false;         // seen in this cycle's vision
  double decay_rate = 0.0;       // 1/s: rolling friction, v(t) = v(0) exp(-decay_rate t) (BallFilter's)
  // Where the filter expects the ball after `dt` more seconds of rolling (friction included).
  Eigen::Vector2d predict(double dt) const;
};

struct PlayerEstimate {
  int unum = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // team frame
  double last_seen_time = -1.0;   // server time (vision or a heard message)
  bool heard = false;             // the last update came from a message
  bool fallen = false;            // from its message, or seen lying (head low)
  // What a teammate's last message said about the ball (team frame; none from vision or opponents).
  bool ball_known = false;
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();
  double ball_seen_time = -1.0;  // game time the speaker last saw it
  // Its last message's role assignment (team play's vote), with the server time it was said.
  std::optional<RoleSuggestion> roles;
  double roles_time = -1.0;
};

struct Players {
  static constexpr std::string_view kName = "Players";
  std::vector<PlayerEstimate> teammates;  // without ourselves; unum order
  std::vector<PlayerEstimate> opponents;
};

// How the torso moved on the ground since the previous cycle, as the motion layer commanded it (the walk
// engine's step sizes; zero while standing). Expressed in the previous cycle's ground frame.
struct Odometry {
  static constexpr std::string_view kName = "Odometry";
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  // m
  double rotation = 0.0;                                  // rad
};

}  // namespace kicklab::agent
