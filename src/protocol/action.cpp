#include "protocol/action.hpp"

#include <fmt/format.h>

#include <iterator>

#include "protocol/fault_sink.hpp"
#include "sexp/number.hpp"
#include "sexp/recovering_reader.hpp"

namespace kicklab::protocol {

namespace {

using sexp::Value;

constexpr std::size_t kMaxSayLength = 20;

// Nao effector names (rcssserver3d.md 3.2): he1, he2, [rl]ae1..4, [rl]le1..7. Which ones a robot really has
// (le7 only on type 4) is checked later against its model.
bool is_hinge_name(std::string_view n) {
  if (n.size() == 3 && n[0] == 'h' && n[1] == 'e') return n[2] == '1' || n[2] == '2';
  if (n.size() != 4 || (n[0] != 'r' && n[0] != 'l') || n[2] != 'e') return false;
  if (n[1] == 'a') return n[3] >= '1' && n[3] <= '4';
  if (n[1] == 'l') return n[3] >= '1' && n[3] <= '7';
  return false;
}

// Printable ASCII except space and parentheses (the reader never yields those inside an atom, but the
// check states the rule rcssserver3d applies to say messages).
bool say_allowed(std::string_view msg) {
  for (const char ch : msg) {
    const auto c = static_cast<unsigned char>(ch);
    if (c <= 0x20 || c > 0x7E || c == '(' || c == ')') return false;
  }
  return true;
}

using detail::FaultSink;

class Decoder {
 public:
  Decoder(FaultSink& faults, std::size_t base) : faults_(faults), base_(base) {}

  void effector(const Value& e, Action& out) {
    if (!e.is_list()) return fault(e, "expected an effector list, got atom '" + std::string(e.atom()) + "'");
    const std::string_view name = e.head();
    if (name.empty()) return fault(e, "effector without a name");
    if (name == "syn") {
      if (e.size() != 1) return fault(e, "syn takes no arguments");
      out.syn = true;
    } else if (is_hinge_name(name)) {
      if (e.size() != 2) return fault(e, std::string(name) + ": expected one velocity");
      const auto v = e[1].is_atom() ? sexp::to_double(e[1].atom()) : std::nullopt;
      if (!v) return fault(e[1], std::string(name) + ": velocity is not a number");
      out.hinges.push_back(HingeAction{std::string(name), *v});
    } else if (name == "beam") {
      if (e.size() != 4) return fault(e, "beam: expected (beam x y rot)");
      double vals[3];
      for (int i = 0; i < 3; ++i) {
        const Value a = e[static_cast<std::size_t>(i) + 1];
        const auto v = a.is_atom() ? sexp::to_double(a.atom()) : std::nullopt;
        if (!v) return fault(a, "beam: argument is not a number");
        vals[i] = *v;
      }
      out.beam = BeamAction{vals[0], vals[1], vals[2]};
    } else if (name == "say") {
      if (e.size() != 2 || !e[1].is_atom())
        return fault(e, "say: expected one word (no spaces or parentheses)");
      const std::string_view msg = e[1].atom();
      if (msg.size() > kMaxSayLength) return fault(e[1], "say: message longer than 20 characters");
      if (!say_allowed(msg)) return fault(e[1], "say: forbidden character");
      out.say = std::string(msg);
    } else if (name == "pass") {
      if (e.size() != 1) return fault(e, "pass takes no arguments");
      out.pass = true;
    } else if (name == "scene") {
      if (e.size() < 2 || e.size() > 3 || !e[1].is_atom())
        return fault(e, "scene: expected (scene <rsg> [type])");
      SceneAction s{std::string(e[1].atom()), std::nullopt};
      if (e.size() == 3) {
        const auto t = e[2].is_atom() ? sexp::to_int(e[2].atom()) : std::nullopt;
        if (!t) return fault(e[2], "scene: robot type is not an integer");
        s.type = *t;
      }
      out.scene = std::move(s);
    } else if (name == "init") {
      InitAction init;
      for (Value item = e.first().next(); item.valid(); item = item.next()) {
        if (!item.is_list() || item.size() != 2 || !item[1].is_atom())
          return fault(item, "init: expected (unum N) or (teamname NAME)");
        if (item.head() == "unum") {
          const auto u = sexp::to_int(item[1].atom());
          if (!u) return fault(item[1], "init: unum is not an integer");
          init.unum = *u;
        } else if (item.head() == "teamname") {
          init.team = std::string(item[1].atom());
        } else {
          return fault(item, "init: unknown parameter '" + std::string(item.head()) + "'");
        }
      }
      out.init = std::move(init);
    } else {
      fault(e, "unknown effector '" + std::string(name) + "'");
    }
  }

 private:
  void fault(const Value& at, const std::string& what) { faults_.add(base_ + at.offset(), what); }

  FaultSink& faults_;
  std::size_t base_;
};

}  // namespace

Action decode_action(std::string_view message, std::vector<ActionFault>& faults) {
  Action out;
  FaultSink sink(faults);
  sexp::Document doc;
  sexp::for_each_expression(
      message, doc, [&](const Value& e, std::size_t base) { Decoder(sink, base).effector(e, out); },
      [&](std::size_t offset, std::string_view what) { sink.add(offset, what); });
  return out;
}

std::string write_action(const Action& a) {
  // Numbers use the shortest text that reads back to the same double ("{}"), so a decoded action written
  // again is exactly the same action.
  std::string out;
  auto it = std::back_inserter(out);
  if (a.scene) {
    fmt::format_to(it, "(scene {}", a.scene->rsg);
    if (a.scene->type) fmt::format_to(it, " {}", *a.scene->type);
    out += ')';
  }
  if (a.init) {
    out += "(init";
    if (a.init->unum) fmt::format_to(it, " (unum {})", *a.init->unum);
    if (a.init->team) fmt::format_to(it, " (teamname {})", *a.init->team);
    out += ')';
  }
  if (a.beam) fmt::format_to(it, "(beam {} {} {})", a.beam->x, a.beam->y, a.beam->rot_deg);
  for (const HingeAction& h : a.hinges) fmt::format_to(it, "({} {})", h.effector, h.velocity);
  if (a.say) fmt::format_to(it, "(say {})", *a.say);
  if (a.pass) out += "(pass)";
  if (a.syn) out += "(syn)";
  return out;
}

}  // namespace kicklab::protocol
