#pragma once
// Tokens of the skill language (skill.hpp), each with its line and column, so every error can name
// "file:line:col" and the token it is about.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::agent::skill_detail {

struct Token {
  enum class Kind { Word, Number, Param, Symbol, End } kind = Kind::End;
  std::string text;        // as written ("settar", "19.5", "$kick_p1", "(", ""); Param keeps its '$'
  double number = 0.0;     // Kind::Number
  std::size_t line = 0;    // 1-based
  std::size_t column = 0;  // 1-based, in bytes
};

// Splits `text` into tokens: words (letters, digits, '_', '.'), numbers (digits with an optional fraction
// and exponent), $parameters, and the symbols ( ) + - * /. '#' starts a comment to the end of the line.
// The last token is End. Throws SkillError "origin:line:col: unexpected character 'x'".
std::vector<Token> tokenize(std::string_view text, std::string_view origin);

// "origin:line:col"
std::string where(std::string_view origin, const Token& token);

}  // namespace kicklab::agent::skill_detail
