#include "agent/motion/skill_parser.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "agent/motion/skill.hpp"
#include "agent/motion/skill_lexer.hpp"

namespace kicklab::agent::skill_detail {

namespace {

// UT Austin Villa's joint groups (EFF_LL3) -> kicklab's effector prefixes (lle3).
struct UtGroup {
  std::string_view ut, kicklab;
};
constexpr UtGroup kUtGroups[] = {{"H", "he"}, {"LA", "lae"}, {"RA", "rae"}, {"LL", "lle"}, {"RL", "rle"}};

// A name of the Nao joint pattern (he1-2, [lr]ae1-4, [lr]le1-7): a real joint some robot type may lack.
bool nao_joint_pattern(std::string_view name) {
  if (name.size() < 3) return false;
  const char last = name.back();
  const std::string_view prefix = name.substr(0, name.size() - 1);
  if (prefix == "he") return last == '1' || last == '2';
  if (prefix == "lae" || prefix == "rae") return last >= '1' && last <= '4';
  if (prefix == "lle" || prefix == "rle") return last >= '1' && last <= '7';
  return false;
}

std::string kicklab_name(std::string_view name) {
  constexpr std::string_view ut_prefix = "EFF_";
  if (name.substr(0, ut_prefix.size()) != ut_prefix) return std::string(name);
  const std::string_view rest = name.substr(ut_prefix.size());
  for (const auto& g : kUtGroups) {
    if (rest.size() == g.ut.size() + 1 && rest.substr(0, g.ut.size()) == g.ut) {
      return fmt::format("{}{}", g.kicklab, rest.back());
    }
  }
  return std::string(name);
}

std::optional<Limb> limb_by_name(std::string_view name) {
  if (name == "HEAD") return Limb::Head;
  if (name == "ARM_LEFT") return Limb::ArmLeft;
  if (name == "ARM_RIGHT") return Limb::ArmRight;
  if (name == "LEG_LEFT") return Limb::LegLeft;
  if (name == "LEG_RIGHT") return Limb::LegRight;
  return std::nullopt;
}

std::string_view limb_prefix(Limb limb) {
  switch (limb) {
    case Limb::Head:
      return "he";
    case Limb::ArmLeft:
      return "lae";
    case Limb::ArmRight:
      return "rae";
    case Limb::LegLeft:
      return "lle";
    case Limb::LegRight:
      return "rle";
  }
  return "";
}

std::string describe(const Token& t) {
  if (t.kind == Token::Kind::End) return "the end of the file";
  return fmt::format("'{}'", t.text);
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string_view origin, const robot::RobotModel* model,
         const Parameters& params)
      : tokens_(std::move(tokens)), origin_(origin), model_(model), params_(params) {}

  std::vector<Item> file() {
    std::vector<Item> items;
    while (peek().kind != Token::Kind::End) {
      const Token t = next();
      if (is_word(t, "STARTSKILL")) {
        items.emplace_back(skill(t));
      } else if (is_word(t, "REFLECTSKILL")) {
        Reflection r;
        r.where = line_of(t);
        const Token source = name("a skill name after REFLECTSKILL");
        r.source = source.text;
        r.source_where = at(source);
        r.target = name("the mirrored skill's name after REFLECTSKILL").text;
        items.emplace_back(std::move(r));
      } else {
        fail(t, fmt::format("expected STARTSKILL or REFLECTSKILL but found {}", describe(t)));
      }
    }
    return items;
  }

  double whole_expression() {
    const double v = expression();
    if (peek().kind != Token::Kind::End) fail(peek(), fmt::format("unexpected {}", describe(peek())));
    return v;
  }

 private:
  const Token& peek() const { return tokens_[pos_]; }
  Token next() {
    const Token& t = tokens_[pos_];
    if (t.kind != Token::Kind::End) ++pos_;
    return t;
  }
  static bool is_word(const Token& t, std::string_view w) {
    return t.kind == Token::Kind::Word && t.text == w;
  }
  static bool is_symbol(const Token& t, std::string_view s) {
    return t.kind == Token::Kind::Symbol && t.text == s;
  }
  std::string at(const Token& t) const { return where(origin_, t); }
  std::string line_of(const Token& t) const { return fmt::format("{}:{}", origin_, t.line); }
  [[noreturn]] void fail(const Token& t, const std::string& what) const {
    throw SkillError(fmt::format("{}: {}", at(t), what));
  }
  Token name(std::string_view what) {
    const Token t = next();
    if (t.kind != Token::Kind::Word) fail(t, fmt::format("expected {} but found {}", what, describe(t)));
    return t;
  }
  void expect_end(std::string_view after) {
    const Token t = next();
    if (!is_word(t, "end")) fail(t, fmt::format("expected 'end' after {} but found {}", after, describe(t)));
  }

  SkillSource skill(const Token& start) {
    SkillSource s;
    s.where = line_of(start);
    s.name = name("a skill name after STARTSKILL").text;
    for (;;) {
      const Token t = next();
      if (is_word(t, "ENDSKILL")) return s;
      if (is_word(t, "STARTSTATE")) {
        s.keyframes.push_back(keyframe(t));
        continue;
      }
      fail(t, fmt::format("expected STARTSTATE or ENDSKILL in skill '{}' but found {}", s.name, describe(t)));
    }
  }

  SourceKeyframe keyframe(const Token& start) {
    SourceKeyframe k;
    k.where = line_of(start);
    bool has_wait = false;
    for (;;) {
      const Token t = next();
      if (is_word(t, "ENDSTATE")) {
        for (const auto& m : k.macros) {
          if (m.kind == Macro::Kind::Curve && !(k.wait > 0.0)) {
            throw SkillError(fmt::format("{}: a keyframe with a curve needs a wait > 0 (the curve's duration)",
                                         m.where));
          }
        }
        return k;
      }
      if (is_word(t, "settar") || is_word(t, "inctar") || is_word(t, "setscale")) {
        Macro m;
        m.kind = t.text == "settar"   ? Macro::Kind::SetTarget
                 : t.text == "inctar" ? Macro::Kind::IncTarget
                                      : Macro::Kind::SetScale;
        m.where = at(t);
        joint_values(t.text, m);
        k.macros.push_back(std::move(m));
      } else if (is_word(t, "reset")) {
        Macro m;
        m.kind = Macro::Kind::Reset;
        m.where = at(t);
        for (;;) {
          const Token l = next();
          if (is_word(l, "end")) break;
          const auto limb = l.kind == Token::Kind::Word ? limb_by_name(l.text) : std::nullopt;
          if (!limb) {
            fail(l, fmt::format("expected a limb (HEAD, ARM_LEFT, ARM_RIGHT, LEG_LEFT, LEG_RIGHT) or 'end' "
                                "but found {}",
                                describe(l)));
          }
          m.limbs.push_back(*limb);
        }
        if (m.limbs.empty()) fail(t, "reset without a limb");
        k.macros.push_back(std::move(m));
      } else if (is_word(t, "setfoot")) {
        Macro m;
        m.kind = Macro::Kind::SetFoot;
        m.where = at(t);
        const Token l = next();
        const auto limb = l.kind == Token::Kind::Word ? limb_by_name(l.text) : std::nullopt;
        if (limb != Limb::LegLeft && limb != Limb::LegRight) {
          fail(l, fmt::format("expected LEG_LEFT or LEG_RIGHT after setfoot but found {}", describe(l)));
        }
        m.limbs.push_back(*limb);
        for (double& v : m.pose) v = value();
        expect_end("setfoot's six values (x y z roll pitch yaw)");
        k.macros.push_back(std::move(m));
      } else if (is_word(t, "wait")) {
        if (has_wait) fail(t, "a second wait in one keyframe");
        has_wait = true;
        const Token wait_token = peek();
        k.wait = value();
        if (!(k.wait >= 0.0)) fail(wait_token, fmt::format("wait {} s: a wait must not be negative", k.wait));
        expect_end("wait's value");
      } else if (is_word(t, "STARTCURVE")) {
        for (const auto& m : k.macros) {
          if (m.kind == Macro::Kind::Curve) fail(t, fmt::format("a second curve in one keyframe (first at {})", m.where));
        }
        k.macros.push_back(curve(t));
      } else if (t.kind == Token::Kind::Word && (t.text == "stabilize" || t.text == "curve")) {
        fail(t, fmt::format("unsupported macro '{}' (settar, inctar, setscale, reset, setfoot, STARTCURVE, wait)",
                            t.text));
      } else {
        fail(t,
             fmt::format("expected a macro (settar, inctar, setscale, reset, setfoot, STARTCURVE, wait) or "
                         "ENDSTATE but found {}",
                         describe(t)));
      }
    }
  }

  // STARTCURVE leg { controlpoint x y z roll pitch yaw end } ENDCURVE, 3 to 5 points (the paper's "three to
  // five" waypoints per kick).
  Macro curve(const Token& start) {
    constexpr std::size_t kMinPoints = 3, kMaxPoints = 5;
    Macro m;
    m.kind = Macro::Kind::Curve;
    m.where = at(start);
    const Token l = next();
    const auto limb = l.kind == Token::Kind::Word ? limb_by_name(l.text) : std::nullopt;
    if (limb != Limb::LegLeft && limb != Limb::LegRight) {
      fail(l, fmt::format("expected LEG_LEFT or LEG_RIGHT after STARTCURVE but found {}", describe(l)));
    }
    m.limbs.push_back(*limb);
    for (;;) {
      const Token t = next();
      if (is_word(t, "ENDCURVE")) {
        if (m.points.size() < kMinPoints) {
          fail(t, fmt::format("a curve needs at least {} control points, this one has {}", kMinPoints,
                              m.points.size()));
        }
        return m;
      }
      if (!is_word(t, "controlpoint")) {
        fail(t, fmt::format("expected 'controlpoint' or ENDCURVE in the curve started at {} but found {}",
                            m.where, describe(t)));
      }
      if (m.points.size() == kMaxPoints) {
        fail(t, fmt::format("a curve has at most {} control points", kMaxPoints));
      }
      std::array<double, 6> p{};
      for (double& v : p) v = value();
      expect_end("controlpoint's six values (x y z roll pitch yaw)");
      m.points.push_back(p);
    }
  }

  void joint_values(std::string_view macro, Macro& m) {
    for (;;) {
      const Token j = next();
      if (is_word(j, "end")) break;
      if (j.kind != Token::Kind::Word) {
        fail(j, fmt::format("expected a joint or 'end' in {} but found {}", macro, describe(j)));
      }
      JointValue jv;
      jv.joint = resolve_joint(*model_, j.text, at(j));
      jv.value = value();
      m.joints.push_back(jv);
    }
    if (m.joints.empty()) throw SkillError(fmt::format("{}: {} without a joint", m.where, macro));
  }

  // A value as a macro argument: a signed number or parameter, or a parenthesized expression. Binary
  // operators only inside parentheses, so "setfoot LEG_LEFT 0 -1 0 ..." is three values, as in UT's files.
  double value() { return unary(); }

  double expression() {
    double v = term();
    while (is_symbol(peek(), "+") || is_symbol(peek(), "-")) {
      const bool plus = next().text == "+";
      const double r = term();
      v = plus ? v + r : v - r;
    }
    return v;
  }
  double term() {
    double v = unary();
    while (is_symbol(peek(), "*") || is_symbol(peek(), "/")) {
      const Token op = next();
      const double r = unary();
      if (op.text == "*") {
        v *= r;
      } else {
        if (r == 0.0) fail(op, "division by zero");
        v /= r;
      }
    }
    return v;
  }
  double unary() {
    if (is_symbol(peek(), "-")) {
      next();
      return -unary();
    }
    if (is_symbol(peek(), "+")) {
      next();
      return unary();
    }
    return primary();
  }
  double primary() {
    const Token t = next();
    if (t.kind == Token::Kind::Number) return t.number;
    if (t.kind == Token::Kind::Param) {
      const std::string_view key = std::string_view(t.text).substr(1);
      if (!params_.has(key)) fail(t, fmt::format("unknown parameter '{}'", t.text));
      return params_.get(key);
    }
    if (is_symbol(t, "(")) {
      const double v = expression();
      const Token close = next();
      if (!is_symbol(close, ")")) fail(close, fmt::format("expected ')' but found {}", describe(close)));
      return v;
    }
    fail(t, fmt::format("expected a number, a $parameter or '(' but found {}", describe(t)));
  }

  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::string_view origin_;
  const robot::RobotModel* model_;
  const Parameters& params_;
};

}  // namespace

std::size_t resolve_joint(const robot::RobotModel& model, std::string_view name, std::string_view where) {
  const std::string k = kicklab_name(name);
  const std::size_t j = model.joint_by_effector(k);
  if (j != robot::RobotModel::npos) return j;
  if (nao_joint_pattern(k)) {
    throw SkillError(
        fmt::format("{}: joint '{}' is not on robot type {} ({})", where, name, model.type, model.name));
  }
  throw SkillError(fmt::format("{}: unknown joint '{}'", where, name));
}

std::vector<std::size_t> limb_joints(const robot::RobotModel& model, Limb limb) {
  const std::string_view prefix = limb_prefix(limb);
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const std::string_view e = model.joints[j].effector;
    if (e.size() == prefix.size() + 1 && e.substr(0, prefix.size()) == prefix) out.push_back(j);
  }
  return out;
}

std::vector<Item> parse_skill_text(std::string_view text, std::string_view origin,
                                   const robot::RobotModel& model, const Parameters& params) {
  Parser p(tokenize(text, origin), origin, &model, params);
  return p.file();
}

double evaluate_expression(std::string_view text, const Parameters& params) {
  Parser p(tokenize(text, "<expression>"), "<expression>", nullptr, params);
  return p.whole_expression();
}

}  // namespace kicklab::agent::skill_detail
