#include "agent/world/team_message.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace kicklab::agent {

namespace {

constexpr std::string_view kAlphabet = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789*#";
constexpr int kPayloadChars = 13;
constexpr int kPayloadCharsWithRoles = 17;
constexpr int kRankBits = 22;
constexpr std::size_t kFieldPlayers = 10;

// The rank of a permutation of 0..9 among all 10! (Lehmer code), and back; nullopt for a rank >= 10!.
std::uint32_t permutation_rank(const RoleSuggestion& r) {
  std::array<bool, kFieldPlayers> used{};
  std::uint32_t rank = 0;
  for (std::size_t i = 0; i < kFieldPlayers; ++i) {
    const std::uint8_t v = r.slot_of_field_player[i];
    std::uint32_t smaller = 0;
    for (std::uint8_t k = 0; k < v; ++k) smaller += used[k] ? 0u : 1u;
    used[v] = true;
    rank = rank * static_cast<std::uint32_t>(kFieldPlayers - i) + smaller;
  }
  return rank;
}
std::optional<RoleSuggestion> permutation_of_rank(std::uint32_t rank) {
  std::array<std::uint32_t, kFieldPlayers> digits{};
  for (std::size_t i = kFieldPlayers; i-- > 0;) {
    const auto base = static_cast<std::uint32_t>(kFieldPlayers - i);
    digits[i] = rank % base;
    rank /= base;
  }
  if (rank != 0) return std::nullopt;  // beyond 10! - 1
  RoleSuggestion r;
  std::array<bool, kFieldPlayers> used{};
  for (std::size_t i = 0; i < kFieldPlayers; ++i) {
    std::uint32_t left = digits[i];
    for (std::uint8_t v = 0; v < kFieldPlayers; ++v) {
      if (used[v]) continue;
      if (left-- == 0) {
        r.slot_of_field_player[i] = v;
        used[v] = true;
        break;
      }
    }
  }
  return r;
}
constexpr int kBitsPerChar = 6;
constexpr std::uint32_t kTimeModulus = 1u << 16;
constexpr int kMaxUnum = 11;
constexpr double kBallX = 17.0, kBallY = 12.0, kSelfX = 20.0, kSelfY = 15.0;
constexpr int kLevels = 1023;

std::uint32_t quantize(double v, double half_range) {
  const double t = (std::clamp(v, -half_range, half_range) + half_range) / (2.0 * half_range);
  return static_cast<std::uint32_t>(std::lround(t * kLevels));
}
double dequantize(std::uint32_t q, double half_range) {
  return static_cast<double>(q) / kLevels * 2.0 * half_range - half_range;
}
std::uint32_t cycles_mod(double t) {
  const long c = std::lround(std::max(t, 0.0) / kCycle);
  return static_cast<std::uint32_t>(c % kTimeModulus);
}
// The latest game time <= now (in cycles) whose value mod 2^16 is `c`.
double unwrap(std::uint32_t c, double now) {
  const long now_c = std::lround(std::max(now, 0.0) / kCycle);
  const long back = (now_c - static_cast<long>(c)) % static_cast<long>(kTimeModulus);
  const long wrapped = back < 0 ? back + static_cast<long>(kTimeModulus) : back;
  return static_cast<double>(now_c - wrapped) * kCycle;
}

}  // namespace

std::string encode_team_message(const TeamMessage& m) {
  if (m.unum < 1 || m.unum > kMaxUnum) throw std::invalid_argument("team message: unum must be 1..11");
  // 78 bits as a sequence of fields, written 6 bits per character from the most significant end.
  struct Field {
    std::uint32_t value;
    int bits;
  };
  if (m.roles) {
    std::array<bool, kFieldPlayers> seen{};
    for (const std::uint8_t v : m.roles->slot_of_field_player) {
      if (v >= kFieldPlayers || seen[v]) throw std::invalid_argument("team message: roles must be a permutation of 0..9");
      seen[v] = true;
    }
  }
  const Field fields[] = {{cycles_mod(m.game_time), 16},
                          {cycles_mod(m.ball_seen_time), 16},
                          {quantize(m.ball.x(), kBallX), 10},
                          {quantize(m.ball.y(), kBallY), 10},
                          {quantize(m.position.x(), kSelfX), 10},
                          {quantize(m.position.y(), kSelfY), 10},
                          {m.fallen ? 1u : 0u, 1},
                          {static_cast<std::uint32_t>(m.unum), 4},
                          {m.ball_known ? 1u : 0u, 1}};
  std::string bits;
  const auto put = [&bits](std::uint32_t value, int n) {
    for (int i = n - 1; i >= 0; --i) bits.push_back(((value >> i) & 1u) ? '1' : '0');
  };
  for (const Field& f : fields) put(f.value, f.bits);
  const int chars = m.roles ? kPayloadCharsWithRoles : kPayloadChars;
  if (m.roles) {
    put(m.roles->goalie_on_ball ? 1u : 0u, 1);
    put(permutation_rank(*m.roles), kRankBits);
  }
  bits.resize(static_cast<std::size_t>(chars * kBitsPerChar), '0');  // padding
  std::string out;
  int check = 0;
  for (int c = 0; c < chars; ++c) {
    int symbol = 0;
    for (int b = 0; b < kBitsPerChar; ++b) symbol = (symbol << 1) | (bits[c * kBitsPerChar + b] == '1');
    out.push_back(kAlphabet[symbol]);
    check = (check * 7 + symbol + 1) % 64;  // position-dependent, so swapped characters are caught
  }
  out.push_back(kAlphabet[check]);
  return out;
}

std::optional<TeamMessage> decode_team_message(std::string_view text, double now, double max_age) {
  if (text.size() != kTeamMessageLength && text.size() != kTeamMessageWithRolesLength) return std::nullopt;
  const bool with_roles = text.size() == kTeamMessageWithRolesLength;
  const int chars = with_roles ? kPayloadCharsWithRoles : kPayloadChars;
  std::string bits;
  int check = 0;
  for (int c = 0; c < chars; ++c) {
    const std::size_t symbol = kAlphabet.find(text[c]);
    if (symbol == std::string_view::npos) return std::nullopt;
    for (int b = kBitsPerChar - 1; b >= 0; --b) bits.push_back(((symbol >> b) & 1u) ? '1' : '0');
    check = (check * 7 + static_cast<int>(symbol) + 1) % 64;
  }
  if (kAlphabet.find(text.back()) != static_cast<std::size_t>(check)) return std::nullopt;
  std::size_t at = 0;
  auto take = [&](int n) {
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 1) | (bits[at++] == '1');
    return v;
  };
  TeamMessage m;
  const std::uint32_t time = take(16), ball_time = take(16);
  const std::uint32_t bx = take(10), by = take(10), sx = take(10), sy = take(10);
  m.fallen = take(1) != 0;
  m.unum = static_cast<int>(take(4));
  m.ball_known = take(1) != 0;
  if (m.unum < 1 || m.unum > kMaxUnum) return std::nullopt;
  if (with_roles) {
    const bool goalie_on_ball = take(1) != 0;
    m.roles = permutation_of_rank(take(kRankBits));
    if (!m.roles) return std::nullopt;
    m.roles->goalie_on_ball = goalie_on_ball;
  }
  while (at < bits.size()) {
    if (bits[at++] != '0') return std::nullopt;  // padding must be zero
  }
  m.game_time = unwrap(time, now);
  if (now - m.game_time > max_age) return std::nullopt;
  m.ball_seen_time = unwrap(ball_time, m.game_time);
  m.ball = {dequantize(bx, kBallX), dequantize(by, kBallY)};
  m.position = {dequantize(sx, kSelfX), dequantize(sy, kSelfY)};
  return m;
}

}  // namespace kicklab::agent
