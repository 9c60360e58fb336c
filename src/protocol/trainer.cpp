#include "protocol/trainer.hpp"

#include <fmt/format.h>

#include <iterator>

#include "protocol/fault_sink.hpp"
#include "sexp/number.hpp"
#include "sexp/recovering_reader.hpp"

namespace kicklab::protocol {

namespace {

using detail::FaultSink;
using sexp::Value;

// Decodes one command; returns false after recording a fault.
class Decoder {
 public:
  Decoder(FaultSink& faults, std::size_t base) : faults_(faults), base_(base) {}

  bool command(const Value& c, std::vector<TrainerCommand>& out) {
    if (!c.is_list()) return fault(c, "expected a command list, got atom '" + std::string(c.atom()) + "'");
    const std::string_view name = c.head();
    if (name.empty()) return fault(c, "command without a name");
    if (name == "agent") return agent(c, out);
    if (name == "ball") return ball(c, out);
    if (name == "playMode") {
      if (c.size() != 2 || !c[1].is_atom()) return fault(c, "playMode: expected (playMode NAME)");
      out.emplace_back(TrainerPlayMode{std::string(c[1].atom())});
      return true;
    }
    if (name == "kickOff") {
      std::optional<Side> side;
      if (c.size() == 2 && c[1].is_atom()) side = parse_side(c[1].atom());
      if (!side) return fault(c, "kickOff: expected (kickOff Left|Right|None)");
      out.emplace_back(TrainerKickOff{*side});
      return true;
    }
    if (name == "time") {
      std::optional<double> t;
      if (c.size() == 2) t = num(c[1]);
      if (!t) return fault(c, "time: expected (time <seconds>)");
      out.emplace_back(TrainerTime{*t});
      return true;
    }
    if (name == "score") {
      TrainerScore s;
      for (Value item = c.first().next(); item.valid(); item = item.next()) {
        std::optional<int> v;
        if (item.is_list() && item.size() == 2) v = integer(item[1]);
        if (!v) return fault(item, "score: expected (left N) or (right N)");
        if (item.head() == "left") {
          s.left = *v;
        } else if (item.head() == "right") {
          s.right = *v;
        } else {
          return fault(item, "score: unknown key '" + std::string(item.head()) + "'");
        }
      }
      out.emplace_back(s);
      return true;
    }
    if (name == "select" || name == "kill" || name == "repos") {
      std::optional<int> unum;
      std::optional<Side> team;
      if (!player(c, unum, team)) return false;
      if (name == "select") {
        out.emplace_back(TrainerSelect{unum, team});
      } else if (name == "kill") {
        out.emplace_back(TrainerKill{unum, team});
      } else {
        out.emplace_back(TrainerRepos{unum, team});
      }
      return true;
    }
    if (name == "dropBall") return no_args(c, out, TrainerDropBall{});
    if (name == "reqfullstate") return no_args(c, out, TrainerReqFullState{});
    if (name == "killsim") return no_args(c, out, TrainerKillSim{});
    if (name == "getAck") return no_args(c, out, TrainerGetAck{});
    return fault(c, "unknown trainer command '" + std::string(name) + "'");
  }

 private:
  bool fault(const Value& at, const std::string& what) {
    faults_.add(base_ + at.offset(), what);
    return false;
  }

  static std::optional<double> num(const Value& v) {
    return v.is_atom() ? sexp::to_double(v.atom()) : std::nullopt;
  }
  static std::optional<int> integer(const Value& v) {
    return v.is_atom() ? sexp::to_int(v.atom()) : std::nullopt;
  }

  template <class T>
  bool no_args(const Value& c, std::vector<TrainerCommand>& out, T command) {
    if (c.size() != 1) return fault(c, std::string(c.head()) + " takes no arguments");
    out.emplace_back(command);
    return true;
  }

  // (key x y z ...) with `n` numbers.
  bool numbers(const Value& item, std::size_t n, double* values) {
    if (item.size() != n + 1) return fault(item, fmt::format("{}: expected {} numbers", item.head(), n));
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = num(item[i + 1]);
      if (!v) return fault(item[i + 1], fmt::format("{}: argument is not a number", item.head()));
      values[i] = *v;
    }
    return true;
  }

  // (unum N) and (team Left|Right|None) sub-items shared by agent, select, kill and repos.
  bool player_item(const Value& item, std::optional<int>& unum, std::optional<Side>& team, bool& handled) {
    handled = true;
    if (item.head() == "unum") {
      const auto u = item.size() == 2 ? integer(item[1]) : std::nullopt;
      if (!u) return fault(item, "unum: expected (unum N)");
      unum = *u;
      return true;
    }
    if (item.head() == "team") {
      const auto s = item.size() == 2 && item[1].is_atom() ? parse_side(item[1].atom()) : std::nullopt;
      if (!s) return fault(item, "team: expected (team Left|Right|None)");
      team = *s;
      return true;
    }
    handled = false;
    return true;
  }

  bool player(const Value& c, std::optional<int>& unum, std::optional<Side>& team) {
    for (Value item = c.first().next(); item.valid(); item = item.next()) {
      if (!item.is_list()) return fault(item, std::string(c.head()) + ": expected (unum N) or (team SIDE)");
      bool handled = false;
      if (!player_item(item, unum, team, handled)) return false;
      if (!handled)
        return fault(item, std::string(c.head()) + ": unknown key '" + std::string(item.head()) + "'");
    }
    return true;
  }

  bool agent(const Value& c, std::vector<TrainerCommand>& out) {
    TrainerAgent a;
    for (Value item = c.first().next(); item.valid(); item = item.next()) {
      if (!item.is_list()) return fault(item, "agent: expected a list");
      bool handled = false;
      if (!player_item(item, a.unum, a.team, handled)) return false;
      if (handled) continue;
      const std::string_view key = item.head();
      double v[4];
      if (key == "pos") {
        if (!numbers(item, 3, v)) return false;
        a.pos = Eigen::Vector3d(v[0], v[1], v[2]);
      } else if (key == "move") {
        if (!numbers(item, 4, v)) return false;
        a.move_pos = Eigen::Vector3d(v[0], v[1], v[2]);
        a.move_rot_deg = v[3];
      } else if (key == "battery") {
        if (!numbers(item, 1, v)) return false;
        a.battery = v[0];
      } else if (key == "temperature") {
        if (!numbers(item, 1, v)) return false;
        a.temperature = v[0];
      } else {
        return fault(item, "agent: unknown key '" + std::string(key) + "'");
      }
    }
    out.emplace_back(std::move(a));
    return true;
  }

  bool ball(const Value& c, std::vector<TrainerCommand>& out) {
    TrainerBall b;
    for (Value item = c.first().next(); item.valid(); item = item.next()) {
      if (!item.is_list()) return fault(item, "ball: expected (pos x y z) or (vel x y z)");
      double v[3];
      if (item.head() == "pos") {
        if (!numbers(item, 3, v)) return false;
        b.pos = Eigen::Vector3d(v[0], v[1], v[2]);
      } else if (item.head() == "vel") {
        if (!numbers(item, 3, v)) return false;
        b.vel = Eigen::Vector3d(v[0], v[1], v[2]);
      } else {
        return fault(item, "ball: unknown key '" + std::string(item.head()) + "'");
      }
    }
    out.emplace_back(std::move(b));
    return true;
  }

  FaultSink& faults_;
  std::size_t base_;
};

// --- writing -----------------------------------------------------------------------------------------
// Numbers use the shortest text that reads back to the same double.

using Out = std::back_insert_iterator<std::string>;

// Writes "(name (a ..)(b ..))" as rcssserver3d's own examples do: one space after the name, none between
// the sub-lists, and "(name)" when there are none.
struct Writer {
  std::string& out;
  Out it;
  bool need_space = false;

  void open(std::string_view name) {
    out += '(';
    out += name;
    need_space = true;
  }
  Out sub() {
    if (need_space) out += ' ';
    need_space = false;
    return it;
  }
  void vec(std::string_view key, const Eigen::Vector3d& v) {
    fmt::format_to(sub(), "({} {} {} {})", key, v.x(), v.y(), v.z());
  }
  void player(const std::optional<int>& unum, const std::optional<Side>& team) {
    if (unum) fmt::format_to(sub(), "(unum {})", *unum);
    if (team) fmt::format_to(sub(), "(team {})", side_name(*team));
  }
  void player(std::string_view name, const std::optional<int>& unum, const std::optional<Side>& team) {
    open(name);
    player(unum, team);
    out += ')';
  }

  void operator()(const TrainerAgent& a) {
    open("agent");
    player(a.unum, a.team);
    if (a.pos) vec("pos", *a.pos);
    if (a.move_pos) {
      fmt::format_to(sub(), "(move {} {} {} {})", a.move_pos->x(), a.move_pos->y(), a.move_pos->z(),
                     a.move_rot_deg.value_or(0.0));
    }
    if (a.battery) fmt::format_to(sub(), "(battery {})", *a.battery);
    if (a.temperature) fmt::format_to(sub(), "(temperature {})", *a.temperature);
    out += ')';
  }
  void operator()(const TrainerBall& b) {
    open("ball");
    if (b.pos) vec("pos", *b.pos);
    if (b.vel) vec("vel", *b.vel);
    out += ')';
  }
  void operator()(const TrainerPlayMode& m) { fmt::format_to(it, "(playMode {})", m.name); }
  void operator()(const TrainerKickOff& k) { fmt::format_to(it, "(kickOff {})", side_name(k.side)); }
  void operator()(const TrainerDropBall&) { out += "(dropBall)"; }
  void operator()(const TrainerTime& t) { fmt::format_to(it, "(time {})", t.time); }
  void operator()(const TrainerScore& s) {
    open("score");
    if (s.left) fmt::format_to(sub(), "(left {})", *s.left);
    if (s.right) fmt::format_to(sub(), "(right {})", *s.right);
    out += ')';
  }
  void operator()(const TrainerSelect& s) { player("select", s.unum, s.team); }
  void operator()(const TrainerKill& s) { player("kill", s.unum, s.team); }
  void operator()(const TrainerRepos& s) { player("repos", s.unum, s.team); }
  void operator()(const TrainerReqFullState&) { out += "(reqfullstate)"; }
  void operator()(const TrainerKillSim&) { out += "(killsim)"; }
  void operator()(const TrainerGetAck&) { out += "(getAck)"; }
};

}  // namespace

std::vector<TrainerCommand> decode_trainer(std::string_view message, std::vector<ActionFault>& faults) {
  std::vector<TrainerCommand> out;
  FaultSink sink(faults);
  sexp::Document doc;
  sexp::for_each_expression(
      message, doc, [&](const Value& c, std::size_t base) { Decoder(sink, base).command(c, out); },
      [&](std::size_t offset, std::string_view what) { sink.add(offset, what); });
  return out;
}

std::string write_trainer(const TrainerCommand& command) {
  std::string out;
  std::visit(Writer{out, std::back_inserter(out), false}, command);
  return out;
}

}  // namespace kicklab::protocol
