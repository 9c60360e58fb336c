#pragma once
// Dynamic role assignment of UT Austin Villa 2011 (paper 001, section 6.2): which player takes which role
// position of the formation. The cost of a mapping of n players to n roles is the n-tuple of the players'
// distances to their roles sorted in DECREASING order; f_v is the mapping with the lexicographically
// smallest cost. Comparing these tuples first minimises the longest walk (property 1), then the second
// longest, and so on; that order is what makes f_v avoid collisions (property 2: two players moving at the
// same speed are never at the same point at the same time) and stay unchanged while the players walk to
// their roles (property 3, dynamic consistency).
//
// role_assignment() computes f_v with the paper's dynamic programme (Algorithm 1) in n * 2^(n-1) candidate
// evaluations (1024 for n = 8); brute_force_role_assignment() tries all n! mappings and is the reference of
// the tests and of `kicklab bench roles`. Both return the same mapping for every input, ties included.
//
// Tie rule: among mappings with equal costs (equal multisets of distances, e.g. coincident players or
// symmetric positions), the one whose role_of_player vector is lexicographically smallest: player 0 takes
// the lowest-numbered role it can, then player 1, and so on. The result is a pure function of the input.
//
// Distances are compared with exact double ordering (no tolerance): a tolerance would make "equal" not
// transitive, and the dynamic programme's correctness rests on a strict weak order of costs.
#include <Eigen/Core>
#include <span>
#include <vector>

namespace kicklab::agent {

// The largest team both functions accept: 11 players (2^11 = 2048 subsets for the dynamic programme).
inline constexpr int kMaxRoleAssignmentSize = 11;

// f_v by dynamic programming. Returns role_of_player: role_of_player[i] is the index in `roles` of the role
// player i takes (a permutation of 0..n-1). Positions in metres; n == 0 gives an empty mapping. Throws
// std::invalid_argument, naming the sizes, when players.size() != roles.size() or n > 11, and when a
// coordinate is not finite.
std::vector<int> role_assignment(std::span<const Eigen::Vector2d> players,
                                 std::span<const Eigen::Vector2d> roles);

// The same mapping by trying all n! permutations (n = 8: 40,320; n = 11 takes seconds). Same contract.
std::vector<int> brute_force_role_assignment(std::span<const Eigen::Vector2d> players,
                                             std::span<const Eigen::Vector2d> roles);

// The cost of a mapping: the distances |players[i] - roles[role_of_player[i]]|, sorted in decreasing order
// (computed as both functions above compute them, so equal mappings give bit-identical costs).
std::vector<double> role_assignment_cost(std::span<const Eigen::Vector2d> players,
                                         std::span<const Eigen::Vector2d> roles,
                                         std::span<const int> role_of_player);

// The lexicographic comparison of two costs of equal length (decreasing tuples) that both functions use:
// negative when a is the better (smaller) cost, 0 when equal, positive when b is better.
int compare_role_costs(std::span<const double> a, std::span<const double> b);

}  // namespace kicklab::agent
