#pragma once
// The simulator's settings as data (data/sim/rcssserver3d.toml): everything rcssserver3d fixes in its Ruby
// and RSG files that kicklab's simulator must reproduce. Values are loaded, never hard-coded in the physics.
#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace kicklab::sim {

// One side of a contact pair; ODE surface parameters are mixed pairwise as rcssserver3d does (mu is
// infinite everywhere; for soft_erp, soft_cfm, bounce, slip: average if both enable, else the one that does).
struct ContactSurface {
  bool bounce_enabled = false;
  double bounce = 0.0;
  double bounce_vel = 0.0;
  bool soft_erp_enabled = false;
  double soft_erp = 0.0;
  bool soft_cfm_enabled = false;
  double soft_cfm = 0.0;
  bool slip_enabled = false;
  double slip = 0.0;  // slip1 = slip2 (force-dependent slip)
};

enum class PhysicsMode {
  Exact,  // dWorldStep, one 20 ms step per cycle, as rcssserver3d
  Fast,   // dWorldStep on a reduced robot (merged joints, lumped mass-only parts), chosen by measurement
};

struct PhysicsSpec {
  double cycle = 0.02;  // s of simulated time per cycle
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  double world_cfm = 1e-5;
  double world_erp = 0.2;
  double contact_surface_layer = 0.001;
  bool auto_disable = true;
  int max_contacts = 4;  // per geom pair
  PhysicsMode mode = PhysicsMode::Exact;
  // Unused: dWorldQuickStep was measured unable to hold a Nao (see timed_step in world.cpp); kept so that
  // existing spec files still load.
  int fast_iterations = 20;  // dWorldSetQuickStepNumIterations
  int fast_substeps = 1;     // QuickSteps per cycle
  // Fast mode: the merged joints' motor rows drop their torque bound while the last step's torque was well
  // inside it (the step is redone bounded if one overshoots). Same solution, cheaper LCP; off only to check.
  bool fast_unbounded_motors = true;
};

struct BallSpec {
  double radius = 0.042;
  double mass = 0.026;
  double linear_drag = 0.01;
  double angular_drag = 0.00005;
  ContactSurface surface;
};

struct NamedPoint {
  std::string name;  // F1L, G1R, ...
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct LineSegment {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

// An axis-aligned box (a static collider or a detector volume).
struct BoxSpec {
  std::string name;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      // full edge lengths
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre
};

// One goal in its own frame (goal.rsg): origin at the goal centre (z = goal_height / 2), local +x points
// into the field through the opening. The left goal sits at (-centre_x, 0, centre_z) as is; the right one
// at (+centre_x, 0, centre_z) rotated 180 degrees about z.
struct GoalSpec {
  double centre_x = 15.3;
  double centre_z = 0.4;
  std::vector<BoxSpec> colliders;  // posts, back wall, crossbar: obstacles surface (default handler)
  BoxSpec detector;                // goal box: a sensor volume (RecorderHandler), makes no contacts
};

struct FieldSpec {
  double length = 30.0;
  double width = 20.0;
  double height = 40.0;
  double goal_width = 2.1;
  double goal_depth = 0.6;
  double goal_height = 0.8;
  double penalty_length = 1.8;
  double penalty_width = 3.9;
  double free_kick_distance = 2.0;  // centre circle radius
  double border_size = 0.0;
  ContactSurface ground;           // the plane z = 0
  ContactSurface obstacles;        // goal posts, crossbar, back wall, outer walls (the default handler)
  std::vector<NamedPoint> flags;   // corner flags and goal-post tops, as seen in vision
  std::vector<LineSegment> lines;  // field lines seen in vision (incl. the centre-circle chords)
  GoalSpec goal;                   // geometry of each goal (goal-local frame)
  std::vector<BoxSpec> walls;      // outer walls, world frame, obstacles surface
};

struct VisionSpec {
  int interval = 3;  // a See every N-th cycle
  double horizontal_cone_deg = 120.0;
  double vertical_cone_deg = 120.0;
  bool noise = true;
  double sigma_dist_percent = 0.0965;  // dist += N(0, sigma) * dist / 100
  double sigma_theta_deg = 0.1480;
  double sigma_phi_deg = 0.1225;
  double calibration_error = 0.005;  // fixed offset per perceptor, U(-e, e) per axis, metres
  double min_distance = 0.1;
};

struct AgentRulesSpec {
  double agent_radius = 0.4;
  double beam_noise_xy = 0.05;
  double beam_noise_angle_deg = 10.0;
  int max_say_length = 20;
  double audio_cut_distance = 50.0;
};

struct SimSpec {
  PhysicsSpec physics;
  BallSpec ball;
  FieldSpec field;
  VisionSpec vision;
  ContactSurface robot_surface;  // every robot body part (feet use the same values)
  AgentRulesSpec agents;
};

class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a spec file (TOML); an unknown key or a value of the wrong type is an error naming the file and the
// key path. A key the file leaves out keeps its value in `base`, so a small file can override a full one
// (load_sim_spec(small, default_sim_spec())). The struct defaults are rcssserver3d's scalars, but the
// contact surfaces, flags, lines, goal and walls exist only in data/sim/rcssserver3d.toml: start from
// default_sim_spec(), not SimSpec{}, to get a complete world. An array
// (flags, lines, goal colliders, walls) given in the file replaces the base's array as a whole.
SimSpec load_sim_spec(const std::filesystem::path& file);
SimSpec load_sim_spec(const std::filesystem::path& file, const SimSpec& base);
// data/sim/rcssserver3d.toml
SimSpec default_sim_spec();

}  // namespace kicklab::sim
