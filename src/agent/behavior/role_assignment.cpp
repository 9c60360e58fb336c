// f_v of paper 001, section 6.2: the dynamic programme (Algorithm 1) and the brute force it is checked
// against, sharing one order of mappings (precedes) so that they agree bit for bit, ties included.
#include "agent/behavior/role_assignment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace kicklab::agent {

namespace {

constexpr int kMax = kMaxRoleAssignmentSize;

// A mapping of k players onto roles 0..k-1 (k == n for a complete one).
struct Mapping {
  std::array<double, kMax> cost;                 // cost[0..k-1]: the k distances, decreasing
  std::array<std::int8_t, kMax> role_of_player;  // -1: the player is not in this mapping
};

using DistanceTable = std::array<std::array<double, kMax>, kMax>;  // [player][role], metres

// Lexicographic order of two decreasing k-tuples: the first (largest) distances decide, then the next.
// Exact double comparisons: a strict weak order, which the dynamic programme's correctness needs.
int compare_costs(const double* a, const double* b, int k) {
  for (int i = 0; i < k; ++i) {
    if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
  }
  return 0;
}

// THE order of mappings of the same players onto the same roles, used by both algorithms: the smaller cost
// first (f_v), equal costs by the tie rule (lexicographically smaller role_of_player; the players not in
// the mapping are -1 in both, so comparing all n entries compares the mapped ones).
//
// Why the dynamic programme finds the brute force's mapping even with ties: appending the same player-role
// pair to two mappings keeps their order. For costs: a < b means that at the largest distance whose
// multiplicity differs, a has fewer; adding one distance to both changes no multiplicity difference. For
// the tie rule: the new entry is the same in both vectors. So the best complete mapping, restricted to the
// players of the first k roles, is the best mapping of those players onto those roles (Theorem 2 of the
// paper, extended to the tie rule), and extending every subset's best gives the best of the whole.
bool precedes(const Mapping& a, const Mapping& b, int k, int n) {
  if (const int c = compare_costs(a.cost.data(), b.cost.data(), k); c != 0) return c < 0;
  for (int i = 0; i < n; ++i) {
    if (a.role_of_player[i] != b.role_of_player[i]) return a.role_of_player[i] < b.role_of_player[i];
  }
  return false;
}

// The contract of both algorithms: equal sizes, at most 11, finite coordinates. Returns n.
int checked_size(std::span<const Eigen::Vector2d> players, std::span<const Eigen::Vector2d> roles) {
  if (players.size() != roles.size()) {
    throw std::invalid_argument(fmt::format(
        "role assignment: {} players but {} roles (the counts must be equal)", players.size(), roles.size()));
  }
  if (players.size() > static_cast<std::size_t>(kMax)) {
    throw std::invalid_argument(fmt::format("role assignment: {} players and {} roles, at most {} of each",
                                            players.size(), roles.size(), kMax));
  }
  for (std::size_t i = 0; i < players.size(); ++i) {
    if (!players[i].allFinite())
      throw std::invalid_argument(fmt::format("role assignment: player {} is not finite", i));
    if (!roles[i].allFinite())
      throw std::invalid_argument(fmt::format("role assignment: role {} is not finite", i));
  }
  return static_cast<int>(players.size());
}

// Every distance computed once, the same way for both algorithms (bit-identical costs).
DistanceTable distance_table(std::span<const Eigen::Vector2d> players, std::span<const Eigen::Vector2d> roles,
                             int n) {
  DistanceTable d{};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) d[i][j] = (players[i] - roles[j]).norm();
  }
  return d;
}

std::vector<int> to_vector(const Mapping& m, int n) {
  return {m.role_of_player.begin(), m.role_of_player.begin() + n};
}

// `base` (k players on roles 0..k-1) plus `player` on role k: the distance merged into the decreasing tuple,
// branch-free (entry i is the larger of base[i] and the smaller of base[i-1] and the new distance).
void extend(const Mapping& base, int k, double distance, int player, Mapping& out) {
  const double* b = base.cost.data();
  if (k == 0) {
    out.cost[0] = distance;
  } else {
    out.cost[0] = std::max(b[0], distance);
    for (int i = 1; i < k; ++i) out.cost[i] = std::max(b[i], std::min(b[i - 1], distance));
    out.cost[k] = std::min(b[k - 1], distance);
  }
  out.role_of_player = base.role_of_player;
  out.role_of_player[player] = static_cast<std::int8_t>(k);
}

}  // namespace

std::vector<int> role_assignment(std::span<const Eigen::Vector2d> players,
                                 std::span<const Eigen::Vector2d> roles) {
  const int n = checked_size(players, roles);
  if (n == 0) return {};
  const DistanceTable d = distance_table(players, roles, n);

  // best[S] (S a bitmask of players): the best mapping of the players in S onto roles 0..|S|-1. Roles are
  // taken in order, so S's best is one of its players a on role |S|-1 plus the best of S \ {a}: Algorithm
  // 1's lines 8-10, over every set in increasing mask order (a subset's mask is smaller than its set's).
  // Every set of k players is evaluated k times: n * 2^(n-1) candidates in all. The table is written
  // before it is read (one allocation per call, nothing in the loops).
  const std::uint32_t all = (1u << n) - 1;
  const auto best = std::make_unique_for_overwrite<Mapping[]>(all + 1);
  best[0].role_of_player.fill(-1);
  // A set's k candidates are built first, then the best is chosen by index and copied once.
  std::array<Mapping, kMax> candidates{};
  for (std::uint32_t set = 1; set <= all; ++set) {
    const int k = std::popcount(set);
    int count = 0, chosen = 0;
    for (std::uint32_t left = set; left != 0; left &= left - 1, ++count) {
      const int a = std::countr_zero(left);
      extend(best[set & ~(1u << a)], k - 1, d[a][k - 1], a, candidates[count]);
      chosen = precedes(candidates[count], candidates[chosen], k, n) ? count : chosen;
    }
    best[set] = candidates[chosen];
  }
  return to_vector(best[all], n);
}

std::vector<int> brute_force_role_assignment(std::span<const Eigen::Vector2d> players,
                                             std::span<const Eigen::Vector2d> roles) {
  const int n = checked_size(players, roles);
  if (n == 0) return {};
  const DistanceTable d = distance_table(players, roles, n);
  Mapping candidate{};
  std::iota(candidate.role_of_player.begin(), candidate.role_of_player.begin() + n, std::int8_t{0});
  Mapping best = candidate;
  bool first = true;
  do {
    for (int i = 0; i < n; ++i) candidate.cost[i] = d[i][candidate.role_of_player[i]];
    std::sort(candidate.cost.begin(), candidate.cost.begin() + n, std::greater<>());
    if (first || precedes(candidate, best, n, n)) {
      best = candidate;
      first = false;
    }
  } while (std::next_permutation(candidate.role_of_player.begin(), candidate.role_of_player.begin() + n));
  return to_vector(best, n);
}

std::vector<double> role_assignment_cost(std::span<const Eigen::Vector2d> players,
                                         std::span<const Eigen::Vector2d> roles,
                                         std::span<const int> role_of_player) {
  const int n = checked_size(players, roles);
  std::array<bool, kMax> taken{};
  if (role_of_player.size() != players.size()) {
    throw std::invalid_argument(fmt::format("role assignment cost: {} roles in the mapping for {} players",
                                            role_of_player.size(), players.size()));
  }
  for (const int r : role_of_player) {
    if (r < 0 || r >= n || taken[r]) {
      throw std::invalid_argument(
          fmt::format("role assignment cost: the mapping is not a permutation of 0..{}", n - 1));
    }
    taken[r] = true;
  }
  const DistanceTable d = distance_table(players, roles, n);
  std::vector<double> cost(n);
  for (int i = 0; i < n; ++i) cost[i] = d[i][role_of_player[i]];
  std::sort(cost.begin(), cost.end(), std::greater<>());
  return cost;
}

int compare_role_costs(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument(
        fmt::format("role assignment costs of {} and {} distances", a.size(), b.size()));
  }
  return compare_costs(a.data(), b.data(), static_cast<int>(a.size()));
}

}  // namespace kicklab::agent
