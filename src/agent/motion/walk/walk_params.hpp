#pragma once
// The walk engine's parameters (UT Austin Villa's names, spec ut-austin-villa-release.md 2.2), in SI units
// (m, rad, s). Files under data/params/walk/ state them in the release's units (mm, rad, s) and are
// converted at load. Layering: load_walk_params(files) reads the files in order, a later file overriding
// only the keys it names; together they must name every key. No clamping to "sensible" ranges (optimized
// sets are far outside them); only values that leave the pendulum or the timing undefined are errors.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace kicklab::agent::walk {

struct WalkParams {
  double max_step_size_angle = 0.0;  // rad per step
  double max_step_size_x = 0.0;      // m per step, forward (UT's x)
  double max_step_size_y = 0.0;      // m per step, sideways (UT's y)
  double shift_amount = 0.0;         // m, side-to-side torso shift over the stance foot
  double walk_height = 0.0;          // m, hip to foot centre; sets the pendulum's k = sqrt(g / walk_height)
  double step_height = 0.0;          // m, swing foot's peak height
  double fraction_still = 0.0;       // of a phase: swing foot waits before moving in x-y
  double fraction_on_ground = 0.0;   // of a phase: swing foot waits before lifting
  double fraction_moving = 0.0;      // of a phase: swing foot moves in x-y
  double fraction_in_air = 0.0;      // of a phase: swing foot is in the air
  double phase_length = 0.0;         // s, one step
  double default_com_pos_x = 0.0;    // m
  double pid_step_size_x = 0.0;      // P gain per cycle of the step-size smoothing
  double pid_step_size_y = 0.0;
  double pid_step_size_rot = 0.0;
  double max_normal_com_error = 0.0;      // m
  double max_acceptable_com_error = 0.0;  // m
  double fwd_offset = 0.0;                // m, constant torso-feet forward offset
  double fwd_offset_factor = 0.0;         // fraction of the forward step applied as torso offset
  double swing_ankle_offset = 0.0;        // rad, swing foot pitch at touchdown
  double pid_tilt = 0.0;
  double pid_roll = 0.0;
  double pid_com_x = 0.0;
  double pid_com_y = 0.0;
  double pid_com_z = 0.0;
  double pid_arm_x = 0.0;
  double pid_arm_y = 0.0;
  // The release's "HTWK closed loop": leg joint offsets per rad of the torso's pitch / roll (walk_controller.hpp).
  double balance_hip_pitch = 0.0;
  double balance_knee_pitch = 0.0;
  double balance_hip_roll = 0.0;
  double balance_ankle_roll = 0.0;
  double foot_separation = 0.0;  // m, lateral distance between the feet when standing
  // kicklab's addition: multiplies the leg and arm joint PID gains while walking (1 = the joint
  // controller's own gains; the release's walk ran at its fixed P).
  double joint_scale = 0.0;
  // kicklab's addition: the fraction of the targets' own rate sent as feed-forward velocity (0 = P control
  // only, as the release; 1 = the joints follow the trajectory without the P term's lag).
  double joint_feedforward = 0.0;
  // kicklab's addition: a constant forward lean of the torso over the feet (rad, + = forward), applied
  // like the tilt feedback, as a rotation of both foot targets about the torso.
  double torso_pitch = 0.0;
  // kicklab's addition: the swing foot's path in time over its moving window, 0 = a raised cosine (starts
  // and ends at rest, the release's smooth swing; peak speed pi/2 times the mean), 1 = constant speed
  // (peak = mean), between: a blend. The hip pitch motor saturates at 6.14 rad/s: with a raised cosine a
  // step of 12 cm in 0.07 s asks for about 8.6 rad/s at mid-swing, and the joint lags its target there.
  double swing_shape = 0.0;
  // kicklab's addition: asked to stop, the walk keeps stepping until every smoothed step is within this
  // fraction of its maximum (0: until they have decayed to nothing; 1: at the next phase switch).
  double stop_step_fraction = 0.0;
};

// A parameter file is wrong or the set is incomplete or undefined: names the file (where one is to blame)
// and the key.
class WalkParamsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads `files` in order (a later one overrides only the keys it names); every key must be named by some
// file; unknown keys, non-numbers and pendulum-undefining values are WalkParamsErrors.
WalkParams load_walk_params(const std::vector<std::filesystem::path>& files);

// One more layer given as TOML text (an optimizer's candidate), named `origin` in errors.
struct WalkTextLayer {
  std::string origin;
  std::string text;
};
// The files in order, then the text layers in order.
WalkParams load_walk_params(const std::vector<std::filesystem::path>& files, const std::vector<WalkTextLayer>& texts);

// data/params/walk/<name>.toml under KICKLAB_DATA_DIR.
std::filesystem::path walk_params_file(const std::string& name);

// Throws WalkParamsError naming the key if a value leaves the trajectory undefined (walk_height <= 0,
// phase_length <= 0, fraction_moving <= 0, fraction_in_air <= 0, equal COM error limits). `origin` says
// where the values came from, for the message.
void validate_walk_params(const WalkParams& params, const std::string& origin);

// (1 - w) * a + w * b for every parameter: the smooth hand-over between two sets.
WalkParams blend_walk_params(const WalkParams& a, const WalkParams& b, double w);

}  // namespace kicklab::agent::walk
