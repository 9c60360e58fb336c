#pragma once
// Agent -> server messages (rcssserver3d.md 2.5): scene, init, beam, hinge effectors, say, pass, syn.
// The decoder is the server's first line of defence: it never throws on a client's bytes; every fault is
// reported as an ActionFault naming the byte offset and what was wrong, and every well-formed effector in
// the same message is still delivered.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::protocol {

struct SceneAction {
  std::string rsg;          // "rsg/agent/nao/nao.rsg" or "rsg/agent/nao/nao_hetero.rsg"
  std::optional<int> type;  // the extra argument of nao_hetero.rsg
};

struct InitAction {
  std::optional<int> unum;  // 0 or absent = the server picks
  std::optional<std::string> team;
};

struct BeamAction {
  double x = 0.0;
  double y = 0.0;
  double rot_deg = 0.0;
};

struct HingeAction {
  std::string effector;   // he1, rle3, ... (not checked against a model here)
  double velocity = 0.0;  // rad/s
};

struct Action {
  std::optional<SceneAction> scene;
  std::optional<InitAction> init;
  std::optional<BeamAction> beam;
  std::vector<HingeAction> hinges;  // in message order; a later value for the same effector wins
  std::optional<std::string> say;
  bool pass = false;
  bool syn = false;
};

struct ActionFault {
  std::size_t offset = 0;
  std::string what;
};

// Decodes one message. Faults (malformed S-expression, unknown effector, wrong arity or type, a say message
// with forbidden characters or over 20 characters) go to `faults`; the rest is returned.
// - Effector names: scene, init, beam, say, syn, pass, or a Nao hinge pattern he1, he2, [rl]ae1-4,
//   [rl]le1-7 (whether the robot has that joint is for the caller to check against its model).
// - After a malformed expression the decoder resumes behind its matching ')', so "(he1 1)(he2 \x01)(syn)"
//   still yields he1 and syn; an unterminated list ends the message. At most 32 faults (+1 saying so) are
//   recorded per message, so hostile input costs bounded memory. Numbers must be finite (no nan/inf).
// - scene, init and beam given twice: the last one wins; hinges are all kept in order.
Action decode_action(std::string_view message, std::vector<ActionFault>& faults);

// Writes an action as an agent sends it, e.g. "(he1 1.00)(syn)". Hinge values keep enough digits to
// round-trip through decode_action.
std::string write_action(const Action& action);

}  // namespace kicklab::protocol
