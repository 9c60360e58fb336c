#include "agent/motion/skill_lexer.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>

#include "agent/motion/skill.hpp"

namespace kicklab::agent::skill_detail {

namespace {

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.'; }
bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

}  // namespace

std::string where(std::string_view origin, const Token& token) {
  return fmt::format("{}:{}:{}", origin, token.line, token.column);
}

std::vector<Token> tokenize(std::string_view text, std::string_view origin) {
  std::vector<Token> out;
  std::size_t line = 1, line_start = 0, i = 0;
  auto make = [&](Token::Kind kind, std::size_t begin, std::size_t end) {
    Token t;
    t.kind = kind;
    t.text = std::string(text.substr(begin, end - begin));
    t.line = line;
    t.column = begin - line_start + 1;
    return t;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++i;
      ++line;
      line_start = i;
    } else if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '(' || c == ')' || c == '+' || c == '-' || c == '*' || c == '/') {
      out.push_back(make(Token::Kind::Symbol, i, i + 1));
      ++i;
    } else if (c == '$') {
      std::size_t j = i + 1;
      while (j < text.size() && word_char(text[j])) ++j;
      Token t = make(Token::Kind::Param, i, j);
      if (j == i + 1) {
        throw SkillError(fmt::format("{}: '$' without a parameter name", where(origin, t)));
      }
      out.push_back(std::move(t));
      i = j;
    } else if (digit(c) || (c == '.' && i + 1 < text.size() && digit(text[i + 1]))) {
      std::size_t j = i;
      while (j < text.size() && (digit(text[j]) || text[j] == '.')) ++j;
      if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
        std::size_t k = j + 1;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
        if (k < text.size() && digit(text[k])) {
          j = k;
          while (j < text.size() && digit(text[j])) ++j;
        }
      }
      // A number glued to letters ("12abc") is a malformed token, not two tokens.
      while (j < text.size() && word_char(text[j])) ++j;
      Token t = make(Token::Kind::Number, i, j);
      const char* first = text.data() + i;
      const char* last = text.data() + j;
      auto [p, ec] = std::from_chars(first, last, t.number);
      if (ec != std::errc() || p != last) {
        throw SkillError(fmt::format("{}: malformed number '{}'", where(origin, t), t.text));
      }
      out.push_back(std::move(t));
      i = j;
    } else if (word_char(c)) {
      std::size_t j = i;
      while (j < text.size() && word_char(text[j])) ++j;
      out.push_back(make(Token::Kind::Word, i, j));
      i = j;
    } else {
      Token t = make(Token::Kind::Symbol, i, i + 1);
      throw SkillError(fmt::format("{}: unexpected character '{}'", where(origin, t), t.text));
    }
  }
  Token end = make(Token::Kind::End, text.size(), text.size());
  end.text.clear();
  out.push_back(std::move(end));
  return out;
}

}  // namespace kicklab::agent::skill_detail
