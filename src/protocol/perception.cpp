#include "protocol/perception.hpp"

#include <charconv>

#include "sexp/number.hpp"
#include "sexp/reader.hpp"

namespace kicklab::protocol {

// --- parsing -----------------------------------------------------------------------------------------

namespace {

using sexp::Value;

[[noreturn]] void fail(const Value& at, const std::string& what) { throw ParseError(at.offset(), what); }

std::string_view atom_or_fail(const Value& v, std::string_view what) {
  if (!v.is_atom()) fail(v.valid() ? v : Value(), std::string(what) + ": expected an atom");
  return v.atom();
}

double number(const Value& v, std::string_view what) {
  if (!v.is_atom()) throw ParseError(v.offset(), std::string(what) + ": expected a number");
  const auto d = sexp::to_double(v.atom());
  if (!d) throw ParseError(v.offset(), std::string(what) + ": not a number '" + std::string(v.atom()) + "'");
  return *d;
}

int integer(const Value& v, std::string_view what) {
  if (!v.is_atom()) throw ParseError(v.offset(), std::string(what) + ": expected an integer");
  const auto i = sexp::to_int(v.atom());
  if (!i)
    throw ParseError(v.offset(), std::string(what) + ": not an integer '" + std::string(v.atom()) + "'");
  return *i;
}

// (name a b c) with three numbers.
Eigen::Vector3d vec3(const Value& list, std::string_view what) {
  if (!list.is_list() || list.size() != 4)
    fail(list, std::string(what) + ": expected (" + std::string(what) + " x y z)");
  return {number(list[1], what), number(list[2], what), number(list[3], what)};
}

// A named sub-list that must exist: (n name) -> the list.
Value need(const Value& parent, std::string_view name) {
  const Value v = parent.find(name);
  if (!v.valid()) fail(parent, std::string(parent.head()) + ": missing (" + std::string(name) + " ...)");
  return v;
}

// (n <name>)
std::string_view name_of(const Value& item) {
  const Value n = need(item, "n");
  if (n.size() != 2) fail(n, "(n <name>) expected");
  return atom_or_fail(n[1], "n");
}

Polar polar(const Value& pol) {
  if (!pol.is_list() || pol.head() != "pol" || pol.size() != 4) fail(pol, "expected (pol d theta phi)");
  return {number(pol[1], "pol"), number(pol[2], "pol"), number(pol[3], "pol")};
}

// An object seen: (NAME (pol d t p)).
Polar object_polar(const Value& item) {
  if (item.size() != 2) fail(item, "expected (" + std::string(item.head()) + " (pol d t p))");
  return polar(item[1]);
}

See parse_see(const Value& see) {
  See out;
  for (Value item = see.first().next(); item.valid(); item = item.next()) {
    if (!item.is_list()) fail(item, "See: expected a list");
    const std::string_view head = item.head();
    if (head.empty()) fail(item, "See: item without a name");
    if (head == "P") {
      SeenPlayer player;
      bool has_team = false, has_id = false;
      for (Value part = item.first().next(); part.valid(); part = part.next()) {
        if (!part.is_list()) fail(part, "P: expected a list");
        const std::string_view ph = part.head();
        if (ph == "team") {
          if (part.size() != 2) fail(part, "P: (team <name>) expected");
          player.team = atom_or_fail(part[1], "team");
          has_team = true;
        } else if (ph == "id") {
          if (part.size() != 2) fail(part, "P: (id <unum>) expected");
          player.id = integer(part[1], "id");
          has_id = true;
        } else {
          if (ph.empty()) fail(part, "P: body part without a name");
          player.parts.push_back(SeenPart{std::string(ph), object_polar(part)});
        }
      }
      // rcssserver3d always names the player: a P without (team T) and (id N) is malformed (and could not
      // be written back).
      if (!has_team || !has_id) fail(item, "P: expected (P (team <name>) (id <unum>) ...)");
      out.players.push_back(std::move(player));
    } else if (head == "L") {
      if (item.size() != 3) fail(item, "L: expected (L (pol ...) (pol ...))");
      out.lines.push_back(SeenLine{polar(item[1]), polar(item[2])});
    } else {
      out.objects.push_back(SeenObject{std::string(head), object_polar(item)});
    }
  }
  return out;
}

GameStatePercept parse_gs(const Value& gs) {
  GameStatePercept out;
  bool have_pm = false;
  for (Value item = gs.first().next(); item.valid(); item = item.next()) {
    if (!item.is_list() || item.size() != 2) fail(item, "GS: expected (<key> <value>)");
    const std::string_view key = item.head();
    const Value val = item[1];
    if (key == "unum") {
      out.unum = integer(val, "unum");
    } else if (key == "team") {
      const auto side = parse_side(atom_or_fail(val, "team"));
      if (!side) fail(val, "GS: team must be left or right");
      out.team = side;
    } else if (key == "sl") {
      out.score_left = integer(val, "sl");
    } else if (key == "sr") {
      out.score_right = integer(val, "sr");
    } else if (key == "t") {
      out.game_time = number(val, "t");
    } else if (key == "pm") {
      out.play_mode = atom_or_fail(val, "pm");
      have_pm = true;
    } else {
      fail(item, "GS: unknown key '" + std::string(key) + "'");
    }
  }
  if (!have_pm) fail(gs, "GS: missing (pm ...)");
  return out;
}

// (hear [team] time self|direction message): the team label is there when LabelMessages is on.
HearPercept parse_hear(const Value& hear) {
  HearPercept out;
  Value v = hear.first().next();
  if (hear.size() == 5) {
    out.team = atom_or_fail(v, "hear team");
    v = v.next();
  } else if (hear.size() != 4) {
    fail(hear, "hear: expected (hear [team] time self|direction message)");
  }
  out.time = number(v, "hear time");
  v = v.next();
  if (v.is_atom() && v.atom() == "self") {
    out.self = true;
  } else {
    out.direction_deg = number(v, "hear direction");
  }
  v = v.next();
  out.message = atom_or_fail(v, "hear message");
  return out;
}

}  // namespace

const JointPercept* Perception::joint(std::string_view name) const {
  for (const auto& j : joints)
    if (j.name == name) return &j;
  return nullptr;
}

const ForcePercept* Perception::force(std::string_view name) const {
  for (const auto& f : forces)
    if (f.name == name) return &f;
  return nullptr;
}

namespace {

void reset(Perception& p) {
  p.time.reset();
  p.game_state.reset();
  p.hear.clear();
  p.gyro.reset();
  p.accel.reset();
  p.joints.clear();
  p.forces.clear();
  p.see.reset();
  p.order.clear();
  p.unknown.clear();
}

// Fills `p` (reset first, capacity kept) from `message`, parsed with `doc`.
void parse_into(std::string_view message, sexp::Document& doc, Perception& p) {
  reset(p);
  if (const sexp::Error e = doc.parse(message))
    throw ParseError(e.offset, std::string(sexp::error_name(e.code)));
  for (const Value& item : doc.roots()) {
    if (!item.is_list()) fail(item, "expected a list at the top level");
    const std::string_view head = item.head();
    if (head.empty()) fail(item, "item without a name");
    if (head == "HJ") {
      const Value ax = need(item, "ax");
      if (ax.size() != 2) fail(ax, "HJ: (ax <deg>) expected");
      p.joints.push_back(JointPercept{std::string(name_of(item)), number(ax[1], "ax")});
      p.order.push_back(PerceptKind::Joint);
    } else if (head == "time") {
      const Value now = need(item, "now");
      if (now.size() != 2) fail(now, "time: (now <t>) expected");
      p.time = number(now[1], "now");
      p.order.push_back(PerceptKind::Time);
    } else if (head == "GS") {
      p.game_state = parse_gs(item);
      p.order.push_back(PerceptKind::GameState);
    } else if (head == "GYR") {
      p.gyro = VectorPercept{std::string(name_of(item)), vec3(need(item, "rt"), "rt")};
      p.order.push_back(PerceptKind::Gyro);
    } else if (head == "ACC") {
      p.accel = VectorPercept{std::string(name_of(item)), vec3(need(item, "a"), "a")};
      p.order.push_back(PerceptKind::Accel);
    } else if (head == "FRP") {
      p.forces.push_back(
          ForcePercept{std::string(name_of(item)), vec3(need(item, "c"), "c"), vec3(need(item, "f"), "f")});
      p.order.push_back(PerceptKind::Force);
    } else if (head == "See") {
      p.see = parse_see(item);
      p.order.push_back(PerceptKind::See);
    } else if (head == "hear") {
      p.hear.push_back(parse_hear(item));
      p.order.push_back(PerceptKind::Hear);
    } else {
      p.unknown.emplace_back(head);
      p.order.push_back(PerceptKind::Unknown);
    }
  }
}

}  // namespace

Perception parse_perception(std::string_view message) {
  sexp::Document doc;
  Perception p;
  p.joints.reserve(24);
  p.order.reserve(32);
  parse_into(message, doc, p);
  return p;
}

const Perception& PerceptionParser::parse(std::string_view message) {
  try {
    parse_into(message, doc_, perception_);
  } catch (...) {
    reset(perception_);  // never leave a half-filled result behind
    throw;
  }
  return perception_;
}

// --- writing -----------------------------------------------------------------------------------------
// rcssserver3d prints every float with std::fixed and precision 2 ("-0.00" included), i.e. printf's "%.2f";
// sexp::append_fixed2 gives the same digits without a general formatter. Everything is appended to the
// caller's string: no temporaries on the server's hot path.

namespace {

void num(std::string& out, double v) { sexp::append_fixed2(out, v); }

void integer(std::string& out, int v) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

void vec(std::string& out, const Eigen::Vector3d& v) {
  num(out, v.x());
  out += ' ';
  num(out, v.y());
  out += ' ';
  num(out, v.z());
}

void pol(std::string& out, const Polar& p) {
  out += "(pol ";
  num(out, p.distance);
  out += ' ';
  num(out, p.theta_deg);
  out += ' ';
  num(out, p.phi_deg);
  out += ')';
}

// " (NAME (pol d t p))"
void named_pol(std::string& out, std::string_view name, const Polar& p) {
  out += " (";
  out += name;
  out += ' ';
  pol(out, p);
  out += ')';
}

}  // namespace

void PerceptionWriter::time(double now) {
  out_ += "(time (now ";
  num(out_, now);
  out_ += "))";
}

void PerceptionWriter::game_state(const GameStatePercept& gs) {
  out_ += "(GS ";
  if (gs.unum) {
    out_ += "(unum ";
    integer(out_, *gs.unum);
    out_ += ") ";
  }
  if (gs.team) {
    out_ += "(team ";
    out_ += side_name_lower(*gs.team);
    out_ += ") ";
  }
  out_ += "(sl ";
  integer(out_, gs.score_left);
  out_ += ") (sr ";
  integer(out_, gs.score_right);
  out_ += ") (t ";
  num(out_, gs.game_time);
  out_ += ") (pm ";
  out_ += gs.play_mode;
  out_ += "))";
}

void PerceptionWriter::hear(const HearPercept& h) {
  out_ += "(hear ";
  if (!h.team.empty()) {
    out_ += h.team;
    out_ += ' ';
  }
  num(out_, h.time);
  if (h.self) {
    out_ += " self ";
  } else {
    out_ += ' ';
    num(out_, h.direction_deg);
    out_ += ' ';
  }
  out_ += h.message;
  out_ += ')';
}

void PerceptionWriter::gyro(std::string_view name, const Eigen::Vector3d& deg_per_s) {
  out_ += "(GYR (n ";
  out_ += name;
  out_ += ") (rt ";
  vec(out_, deg_per_s);
  out_ += "))";
}

void PerceptionWriter::accel(std::string_view name, const Eigen::Vector3d& m_per_s2) {
  out_ += "(ACC (n ";
  out_ += name;
  out_ += ") (a ";
  vec(out_, m_per_s2);
  out_ += "))";
}

void PerceptionWriter::joint(std::string_view name, double angle_deg) {
  out_ += "(HJ (n ";
  out_ += name;
  out_ += ") (ax ";
  num(out_, angle_deg);
  out_ += "))";
}

void PerceptionWriter::force(std::string_view name, const Eigen::Vector3d& center,
                             const Eigen::Vector3d& force) {
  out_ += "(FRP (n ";
  out_ += name;
  out_ += ") (c ";
  vec(out_, center);
  out_ += ") (f ";
  vec(out_, force);
  out_ += "))";
}

void PerceptionWriter::see(const See& see) {
  // rcssserver3d's order: static objects and the ball, then players, then lines.
  out_ += "(See";
  for (const SeenObject& o : see.objects) named_pol(out_, o.name, o.pol);
  for (const SeenPlayer& pl : see.players) {
    out_ += " (P (team ";
    out_ += pl.team;
    out_ += ") (id ";
    integer(out_, pl.id);
    out_ += ')';
    for (const SeenPart& part : pl.parts) named_pol(out_, part.name, part.pol);
    out_ += ')';
  }
  for (const SeenLine& l : see.lines) {
    out_ += " (L ";
    pol(out_, l.a);
    out_ += ' ';
    pol(out_, l.b);
    out_ += ')';
  }
  out_ += ')';
}

std::vector<std::string> perception_structure(const Perception& p) {
  std::vector<std::string> out;
  out.reserve(p.order.size());
  std::size_t j = 0;
  std::size_t f = 0;
  for (const auto kind : p.order) {
    switch (kind) {
      case PerceptKind::Time:
        out.emplace_back("time");
        break;
      case PerceptKind::GameState:
        out.emplace_back("GS");
        break;
      case PerceptKind::Hear:
        out.emplace_back("hear");
        break;
      case PerceptKind::Gyro:
        out.emplace_back("GYR");
        break;
      case PerceptKind::Accel:
        out.emplace_back("ACC");
        break;
      case PerceptKind::Joint:
        out.push_back("HJ:" + p.joints.at(j++).name);
        break;
      case PerceptKind::Force:
        out.push_back("FRP:" + p.forces.at(f++).name);
        break;
      case PerceptKind::See:
        out.emplace_back("See");
        break;
      case PerceptKind::Unknown:
        out.emplace_back("?");
        break;
    }
  }
  return out;
}

std::string write_perception(const Perception& p) {
  std::string out;
  out.reserve(1024 + 48 * p.joints.size());
  PerceptionWriter w(out);
  std::size_t hear = 0, joint = 0, force = 0;
  for (const PerceptKind k : p.order) {
    switch (k) {
      case PerceptKind::Time:
        if (p.time) w.time(*p.time);
        break;
      case PerceptKind::GameState:
        if (p.game_state) w.game_state(*p.game_state);
        break;
      case PerceptKind::Hear:
        if (hear < p.hear.size()) w.hear(p.hear[hear++]);
        break;
      case PerceptKind::Gyro:
        if (p.gyro) w.gyro(p.gyro->name, p.gyro->value);
        break;
      case PerceptKind::Accel:
        if (p.accel) w.accel(p.accel->name, p.accel->value);
        break;
      case PerceptKind::Joint:
        if (joint < p.joints.size()) {
          w.joint(p.joints[joint].name, p.joints[joint].angle_deg);
          ++joint;
        }
        break;
      case PerceptKind::Force:
        if (force < p.forces.size()) {
          w.force(p.forces[force].name, p.forces[force].center, p.forces[force].force);
          ++force;
        }
        break;
      case PerceptKind::See:
        if (p.see) w.see(*p.see);
        break;
      case PerceptKind::Unknown:
        break;  // only the name was kept: an unknown item cannot be written back
    }
  }
  return out;
}

}  // namespace kicklab::protocol
