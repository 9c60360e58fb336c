#pragma once
// The skill language: keyframe skills in text files under data/skills/ (UT Austin Villa's format, so their
// skill files read with only the joint names checked). A file holds any number of skills:
//
//   # a comment, to the end of the line
//   STARTSKILL getup_back
//   STARTSTATE                                 # one keyframe
//     reset ARM_LEFT ARM_RIGHT LEG_LEFT LEG_RIGHT end    # targets of these limbs -> 0, scales -> 1
//     settar lle3 ( 50 + $kick_p1 ) lle4 -95 end         # set targets, degrees
//     inctar EFF_LL3 19 EFF_LL4 -40 end                  # add to the current targets, degrees
//     setscale lle3 3 lle4 ( 3 + $s ) end                # scale the joint controller's gains
//     setfoot LEG_LEFT 0.055 0.01 -0.30 0 -5 0 end       # foot body pose in the torso frame (m, m, m,
//                                                        #   roll, pitch, yaw in deg) through leg IK;
//                                                        #   roll about y (forward), pitch about x (right),
//                                                        #   yaw about z: R = Rz(yaw) Ry(roll) Rx(pitch)
//     wait 0.3 end                                       # the keyframe lasts 0.3 s
//   ENDSTATE
//   STARTSTATE                                 # an IK kick's swing (UT's kick_ik_0.skl)
//     STARTCURVE LEG_LEFT                      # the kicking foot follows a curve relative to the ball
//       controlpoint -0.06 -0.15 0.03 0 0 0 end          # x y z (m) roll pitch yaw (deg): 3 to 5 points
//       controlpoint 0 0.1 0.03 0 ( -10 + $p ) 0 end     #   (values are expressions like any other)
//       controlpoint 0 0.25 0.01 0 0 0 end
//     ENDCURVE
//     wait 0.25 end                                      # the curve takes the keyframe's wait (> 0)
//   ENDSTATE
//   ...
//   ENDSKILL
//   REFLECTSKILL getup_back getup_back_mirrored          # left <-> right mirror of a whole skill
//
// Joints: kicklab's effector names (he1, he2, lae1..4, rae1..4, lle1..7, rle1..7) or UT's (EFF_H1, EFF_H2,
// EFF_LA1..4, EFF_RA1..4, EFF_LL1..7, EFF_RL1..7). Limbs: HEAD, ARM_LEFT, ARM_RIGHT, LEG_LEFT, LEG_RIGHT.
// Values: arithmetic over numbers and named parameters ($name, letters, digits, '_' and '.'), with + - * /,
// unary minus and parentheses. As in UT's files, a binary operator must be inside parentheses ("( 50 +
// $kick_p1 )"; "-40", "$s" and "-$s" need none), so "setfoot LEG_LEFT 0 -1 0 ..." reads as three values.
// Parameters come from Parameters (layered files), evaluated when the skill library is loaded, so an
// optimizer leaves a number open by writing a parameter file.
//
// Semantics (SkillPlayer): when a skill starts, every target is the joint's current angle and every scale
// 1. A keyframe's macros run once, in order, when it starts; the keyframe then lasts its wait (0 when it has
// none) and the next one starts. The skill is done after its last keyframe's wait. Mirroring swaps left
// and right joints and flips the sign of a joint whose mirrored axis is opposite (computed from the model's
// joint axes, not from a table); a mirrored setfoot negates x, roll and yaw, and so does a mirrored curve's
// every control point.
//
// Curves (UT Austin Villa's IK kick, paper 001 section 5.1; frames in motion/ik_kick/kick_curve.hpp): during
// a keyframe with a STARTCURVE, every cycle the leg's foot is placed at the curve's pose for t = (time in
// the keyframe) / wait, relative to the ball (SkillPlayer::set_ball: MotionRequest::ball, the ball centre's
// ground point in the levelled robot frame), and the leg's 6 joint targets are its IK solution (the nearest
// clamped one when a pose is out of reach). Control point 0 is relative to the ball, points 1.. relative to
// point 0 (the release's convention); the positions follow a Hermite spline through all points (tangents
// 0.8 (P_{i+1} - P_{i-1}), zero at the ends), the angles are linear. The curve is placed where the ball is
// when the keyframe starts (after the weight shift of the keyframes before it) and re-anchored to the ball
// every cycle while t < 0.8, as the release does (so a ball estimate that settles while the foot winds up
// is followed, and the end of the swing is not dragged by the struck ball). A keyframe has at most one
// curve; with no ball known when it starts, its curve is skipped (the leg holds its targets).
//
// Errors (SkillError): "data/skills/getup.skl:12:9: unknown joint 'EFF_LL9'", "...: unknown parameter
// '$kick_p9'", "...: expected 'end'", "...: setfoot target unreachable: <why>", a skill defined twice, a
// REFLECTSKILL of an unknown skill, a joint the robot type does not have.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "agent/core/parameters.hpp"
#include "agent/motion/ik_kick/kick_curve.hpp"
#include "agent/motion/skill_source.hpp"
#include "robot/model.hpp"

namespace kicklab::agent {

class SkillError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One macro of a keyframe, resolved against the robot model: angles in rad, joints as model indices.
struct SkillOp {
  enum class Kind { SetTarget, IncTarget, SetScale, Reset } kind = Kind::SetTarget;
  std::size_t joint = 0;  // RobotModel::joints index
  double value = 0.0;     // rad for targets, factor for scales (unused for Reset)
};

// A keyframe's STARTCURVE, in SI units (rad).
struct KeyframeCurve {
  robot::LegSide leg = robot::LegSide::Right;  // the leg that follows it (the other one supports)
  ik_kick::KickCurve curve;
  std::string where;  // "file:line:col" of STARTCURVE
};

struct Keyframe {
  std::vector<SkillOp> ops;  // in file order; setfoot and reset are expanded into per-joint ops
  double wait = 0.0;         // s
  std::string where;         // "data/skills/getup.skl:12" (of STARTSTATE), for messages
  std::optional<KeyframeCurve> curve;  // followed every cycle of the keyframe (after its ops ran)
};

struct Skill {
  std::string name;
  std::string where;  // file:line of STARTSKILL (or of REFLECTSKILL)
  std::vector<Keyframe> keyframes;
  const robot::RobotModel* model = nullptr;  // the model it was expanded for (curves solve its leg IK)
  double duration() const;  // sum of waits
};

// The skills of one robot type with one parameter set.
class SkillLibrary {
 public:
  SkillLibrary(const robot::RobotModel& model, const Parameters& params);
  void load_file(const std::filesystem::path& file);
  void load_text(std::string_view text, std::string_view origin);
  // Every *.skl in `dir`, in name order.
  void load_dir(const std::filesystem::path& dir);

  bool has(std::string_view name) const;
  // Throws SkillError listing the known skills when absent.
  const Skill& get(std::string_view name) const;
  std::vector<std::string> names() const;

 private:
  void add(skill_detail::SkillSource source);  // expands it; a name defined twice is an error
  const robot::RobotModel& model_;
  const Parameters& params_;
  std::vector<Skill> skills_;
  std::vector<skill_detail::SkillSource> sources_;  // as written, for REFLECTSKILL (same order as skills_)
};

// data_dir/skills (KICKLAB_DATA_DIR/skills when empty).
std::filesystem::path skills_dir(const std::filesystem::path& data_dir = {});

// The joint a joint mirrors to and the sign its angle takes (from the model's axes): lle2 -> (rle2, -1).
struct MirroredJoint {
  std::size_t joint = 0;
  double sign = 1.0;
};
MirroredJoint mirror_joint(const robot::RobotModel& model, std::size_t joint);

}  // namespace kicklab::agent
