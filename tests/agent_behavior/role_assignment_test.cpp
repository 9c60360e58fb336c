// Dynamic role assignment (paper 001, section 6.2): the dynamic programme against the brute force over all
// n! mappings (same mapping, same cost, ties included), the documented tie rule against an independent
// enumeration, the paper's Figure 6, and the paper's three properties on seeded random instances:
//   1. f_v's longest distance is the smallest longest distance of any mapping;
//   2. players walking to their roles at one speed never meet (are never at one point at one time). Their
//      straight paths MAY cross: f_v often crosses (about 9% of random 2-player instances, half of the
//      7-player ones), as the paper's own argument allows (a crossing is a collision only when both reach
//      the crossing point at the same time). PathsMayCrossWithoutMeeting shows one such case;
//   3. dynamic consistency: moving the players toward their roles (every one the same fraction of its way,
//      or every one the same distance as the paper assumes) leaves the assignment unchanged.
#include "agent/behavior/role_assignment.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace kicklab::agent {
namespace {

using Points = std::vector<Eigen::Vector2d>;

struct Instance {
  Points players, roles;
};

// Uniform on a 30 x 20 m field: general position with probability 1.
Points uniform_points(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> x(-15.0, 15.0), y(-10.0, 10.0);
  Points p(n);
  for (auto& q : p) q = {x(rng), y(rng)};
  return p;
}

// On a 4 x 3 grid of 1 m, drawn with replacement: coincident points and many equal distances (ties).
Points grid_points(std::mt19937_64& rng, int n) {
  std::uniform_int_distribution<int> x(0, 3), y(0, 2);
  Points p(n);
  for (auto& q : p) q = {x(rng), y(rng)};
  return p;
}

Instance uniform_instance(std::mt19937_64& rng, int n) {
  return {uniform_points(rng, n), uniform_points(rng, n)};
}
Instance grid_instance(std::mt19937_64& rng, int n) { return {grid_points(rng, n), grid_points(rng, n)}; }

// Uniform, then some players on other players, roles on other roles, and players on roles (distance 0).
Instance coincident_instance(std::mt19937_64& rng, int n) {
  Instance s = uniform_instance(rng, n);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::bernoulli_distribution often(0.3), sometimes(0.2);
  for (int i = 0; i < n; ++i) {
    if (often(rng)) s.players[i] = s.players[pick(rng)];
    if (often(rng)) s.roles[i] = s.roles[pick(rng)];
    if (sometimes(rng)) s.players[i] = s.roles[pick(rng)];
  }
  return s;
}

bool is_permutation_of_n(const std::vector<int>& m, int n) {
  std::vector<int> sorted = m;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  return sorted == identity;
}

// The test's own cost: distances of the mapping, sorted decreasing (std::vector's operator< is then the
// paper's lexicographic order, independent of the library's comparison).
std::vector<double> own_cost(const Instance& s, const std::vector<int>& role_of_player) {
  std::vector<double> c;
  for (std::size_t i = 0; i < role_of_player.size(); ++i)
    c.push_back((s.players[i] - s.roles[role_of_player[i]]).norm());
  std::sort(c.begin(), c.end(), std::greater<>());
  return c;
}

struct Enumeration {
  std::vector<int> first_best;  // the lexicographically smallest role_of_player among the best costs
  std::vector<double> best_cost;
  int best_count = 0;    // mappings sharing the best cost (> 1: a tie the rule decides)
  double min_max = 0.0;  // the smallest longest distance of any mapping
};

// Every mapping in increasing lexicographic order of role_of_player, kept only when strictly better: the
// documented tie rule, implemented independently of the library.
Enumeration enumerate(const Instance& s) {
  const int n = static_cast<int>(s.players.size());
  std::vector<int> m(n);
  std::iota(m.begin(), m.end(), 0);
  Enumeration e;
  e.min_max = std::numeric_limits<double>::infinity();
  do {
    const std::vector<double> c = own_cost(s, m);
    e.min_max = std::min(e.min_max, c.front());
    if (e.best_count == 0 || c < e.best_cost) {
      e.best_cost = c;
      e.first_best = m;
      e.best_count = 1;
    } else if (c == e.best_cost) {
      ++e.best_count;
    }
  } while (std::next_permutation(m.begin(), m.end()));
  return e;
}

// Checks the dynamic programme against the brute force on `count` instances of each size 1..max_n.
template <class Make>
void expect_dp_equals_brute_force(Make make, int max_n, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int n = 1; n <= max_n; ++n) {
    const int instances = n == 8 ? count / 2 : count;
    for (int k = 0; k < instances; ++k) {
      const Instance s = make(rng, n);
      const std::vector<int> dp = role_assignment(s.players, s.roles);
      const std::vector<int> bf = brute_force_role_assignment(s.players, s.roles);
      ASSERT_TRUE(is_permutation_of_n(dp, n)) << "n " << n << " instance " << k;
      ASSERT_EQ(dp, bf) << "n " << n << " instance " << k;
      const std::vector<double> cost = role_assignment_cost(s.players, s.roles, dp);
      ASSERT_EQ(cost, role_assignment_cost(s.players, s.roles, bf));
      ASSERT_EQ(cost, own_cost(s, dp)) << "n " << n << " instance " << k;
    }
  }
}

TEST(RoleAssignment, DynamicProgrammeEqualsBruteForceUniform) {
  expect_dp_equals_brute_force(uniform_instance, 8, 2000, 11);
}

TEST(RoleAssignment, DynamicProgrammeEqualsBruteForceOnAGrid) {
  expect_dp_equals_brute_force(grid_instance, 8, 1000, 12);
}

TEST(RoleAssignment, DynamicProgrammeEqualsBruteForceWithCoincidentPoints) {
  expect_dp_equals_brute_force(coincident_instance, 8, 1000, 13);
}

// Ties (equal costs) are decided by the documented rule: the lexicographically smallest role_of_player.
TEST(RoleAssignment, TiesGoToTheLexicographicallySmallestRoleOfPlayer) {
  std::mt19937_64 rng(21);
  int ties = 0, instances = 0;
  for (int n = 2; n <= 6; ++n) {
    for (int k = 0; k < 400; ++k) {
      const Instance s = k % 2 == 0 ? grid_instance(rng, n) : coincident_instance(rng, n);
      const Enumeration e = enumerate(s);
      ++instances;
      if (e.best_count > 1) ++ties;
      ASSERT_EQ(role_assignment(s.players, s.roles), e.first_best) << "n " << n << " instance " << k;
      ASSERT_EQ(role_assignment_cost(s.players, s.roles, e.first_best), e.best_cost);
    }
  }
  // The rule was exercised: a good share of these instances have several best mappings.
  EXPECT_GT(ties, instances / 4) << ties << " of " << instances;
}

// Two coincident players and two coincident roles: both mappings cost the same; player 0 takes role 0.
TEST(RoleAssignment, CoincidentPlayersTakeRolesInIndexOrder) {
  const Points players = {{1.0, 2.0}, {1.0, 2.0}, {-4.0, 0.0}};
  const Points roles = {{5.0, 5.0}, {-4.0, 1.0}, {5.0, 5.0}};
  EXPECT_EQ(role_assignment(players, roles), (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(brute_force_role_assignment(players, roles), (std::vector<int>{0, 2, 1}));
}

// The library's comparison is the lexicographic order of the decreasing tuples.
TEST(RoleAssignment, CostComparisonIsLexicographicOnDecreasingTuples) {
  EXPECT_LT(compare_role_costs(std::vector<double>{3.0, 1.0, 1.0}, std::vector<double>{3.0, 2.0, 0.0}), 0);
  EXPECT_GT(compare_role_costs(std::vector<double>{3.0, 2.0, 0.0}, std::vector<double>{3.0, 1.0, 1.0}), 0);
  EXPECT_GT(compare_role_costs(std::vector<double>{3.5, 0.0}, std::vector<double>{3.0, 2.9}), 0);
  EXPECT_EQ(compare_role_costs(std::vector<double>{2.0, 1.0}, std::vector<double>{2.0, 1.0}), 0);
  EXPECT_EQ(compare_role_costs(std::vector<double>{}, std::vector<double>{}), 0);
  EXPECT_THROW(compare_role_costs(std::vector<double>{1.0}, std::vector<double>{1.0, 0.0}),
               std::invalid_argument);
}

// Figure 6 of the paper: agents A1 (-1, 0), A2 (0, 1), A3 (1, 1) and positions P1 (0, 0), P2 (1, 0),
// P3 (2, 0) give the figure's distances; its six rows are the mappings in increasing cost, and f_v is row 1.
TEST(RoleAssignment, PaperFigure6) {
  const Points players = {{-1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}};
  const Points roles = {{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}};
  const std::vector<std::vector<int>> rows = {{0, 1, 2}, {1, 0, 2}, {0, 2, 1},
                                              {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const double r2 = std::sqrt(2.0), r5 = std::sqrt(5.0);
  const std::vector<std::vector<double>> costs = {{r2, r2, 1.0}, {2.0, r2, 1.0},  {r5, 1.0, 1.0},
                                                  {r5, 2.0, r2}, {3.0, 1.0, 1.0}, {3.0, r2, r2}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<double> c = role_assignment_cost(players, roles, rows[i]);
    ASSERT_EQ(c.size(), 3u);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(c[j], costs[i][j], 1e-12) << "row " << i + 1;
    if (i + 1 < rows.size()) {
      EXPECT_LT(compare_role_costs(c, role_assignment_cost(players, roles, rows[i + 1])), 0)
          << "row " << i + 1;
    }
  }
  EXPECT_EQ(role_assignment(players, roles), rows[0]);
  EXPECT_EQ(brute_force_role_assignment(players, roles), rows[0]);
}

// Property 1: f_v's longest distance is the minimum over all n! mappings of the longest distance.
TEST(RoleAssignmentProperties, MinimisesTheLongestDistance) {
  std::mt19937_64 rng(31);
  for (int n = 1; n <= 7; ++n) {
    for (int k = 0; k < 300; ++k) {
      const Instance s = k % 3 == 2 ? grid_instance(rng, n) : uniform_instance(rng, n);
      const Enumeration e = enumerate(s);
      const std::vector<double> cost =
          role_assignment_cost(s.players, s.roles, role_assignment(s.players, s.roles));
      ASSERT_EQ(cost.front(), e.min_max) << "n " << n << " instance " << k;
    }
  }
}

// Theorem 2: f_v restricted to any subset of its players (with their roles, both in index order) is f_v of
// that smaller problem; ties included, since the tie rule is preserved by restriction.
TEST(RoleAssignmentProperties, RestrictionToASubsetIsTheSubsetsAssignment) {
  std::mt19937_64 rng(32);
  for (int k = 0; k < 400; ++k) {
    const int n = 8;
    const Instance s = k % 2 == 0 ? uniform_instance(rng, n) : grid_instance(rng, n);
    const std::vector<int> m = role_assignment(s.players, s.roles);
    const auto mask = std::uniform_int_distribution<int>(1, (1 << n) - 2)(rng);
    std::vector<int> members, member_roles;
    for (int i = 0; i < n; ++i) {
      if ((mask >> i) & 1) {
        members.push_back(i);
        member_roles.push_back(m[i]);
      }
    }
    std::vector<int> sorted_roles = member_roles;
    std::sort(sorted_roles.begin(), sorted_roles.end());
    Instance sub;
    for (int i : members) sub.players.push_back(s.players[i]);
    for (int r : sorted_roles) sub.roles.push_back(s.roles[r]);
    std::vector<int> expected;  // each member's role, as an index into sub.roles
    for (int r : member_roles) {
      expected.push_back(static_cast<int>(std::lower_bound(sorted_roles.begin(), sorted_roles.end(), r) -
                                          sorted_roles.begin()));
    }
    ASSERT_EQ(brute_force_role_assignment(sub.players, sub.roles), expected) << "instance " << k;
    ASSERT_EQ(role_assignment(sub.players, sub.roles), expected) << "instance " << k;
  }
}

// ---- Property 2: players moving at one speed never meet ----

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Whether segments ab and cd cross at one point inside both (touching ends and collinear overlaps are not
// proper crossings).
bool cross_properly(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Where a player that starts at a and walks at 1 m/s straight to p (then stays) is at time t.
Eigen::Vector2d position_at(const Eigen::Vector2d& a, const Eigen::Vector2d& p, double t) {
  const double d = (p - a).norm();
  return t >= d ? p : Eigen::Vector2d(a + (t / d) * (p - a));
}

// The smallest distance between two such players over all times: their difference is linear between the
// times at which either arrives, so it is the distance of the origin to a segment on each piece.
double min_separation(const Eigen::Vector2d& a1, const Eigen::Vector2d& p1, const Eigen::Vector2d& a2,
                      const Eigen::Vector2d& p2) {
  const double t1 = std::min((p1 - a1).norm(), (p2 - a2).norm());
  const double t2 = std::max((p1 - a1).norm(), (p2 - a2).norm());
  double best = std::numeric_limits<double>::infinity();
  const double times[] = {0.0, t1, t2};
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d r0 = position_at(a1, p1, times[i]) - position_at(a2, p2, times[i]);
    const Eigen::Vector2d r1 = position_at(a1, p1, times[i + 1]) - position_at(a2, p2, times[i + 1]);
    best = std::min(best, distance_to_segment(Eigen::Vector2d::Zero(), r0, r1));
  }
  return best;
}

// The smallest separation of any two players of the mapping on their way.
double min_separation(const Instance& s, const std::vector<int>& m) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.size(); ++i) {
    for (std::size_t j = i + 1; j < m.size(); ++j) {
      best = std::min(best, min_separation(s.players[i], s.roles[m[i]], s.players[j], s.roles[m[j]]));
    }
  }
  return best;
}

// Instances with a planted collision: players 0 and 1 on roles 0 and 1 would reach a point X at the same
// time (both start tau from X, the roles lie beyond X on their lines); the other players are random.
// f_v must not pick a mapping in which any two players meet.
TEST(RoleAssignmentProperties, PlayersMovingAtOneSpeedNeverMeet) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> x(-12.0, 12.0), y(-8.0, 8.0), angle(0.0, 2.0 * std::numbers::pi),
      len(0.5, 8.0);
  int planted_avoided = 0;
  for (int n = 2; n <= 11; ++n) {
    for (int k = 0; k < 300; ++k) {
      Instance s = uniform_instance(rng, n);
      const Eigen::Vector2d meet(x(rng), y(rng));
      const double tau = len(rng);
      const double a0 = angle(rng),
                   a1 = a0 + 0.3 +
                        (2.0 * std::numbers::pi - 0.6) * std::uniform_real_distribution<>(0, 1)(rng);
      const Eigen::Vector2d u0(std::cos(a0), std::sin(a0)), u1(std::cos(a1), std::sin(a1));
      s.players[0] = meet - tau * u0;
      s.players[1] = meet - tau * u1;
      s.roles[0] = meet + len(rng) * u0;
      s.roles[1] = meet + len(rng) * u1;
      // The construction: on roles 0 and 1, players 0 and 1 meet at X.
      ASSERT_LT(min_separation(s.players[0], s.roles[0], s.players[1], s.roles[1]), 1e-9);

      const std::vector<int> m = role_assignment(s.players, s.roles);
      ASSERT_GT(min_separation(s, m), 1e-6) << "n " << n << " instance " << k;
      if (m[0] != 0 || m[1] != 1) ++planted_avoided;
    }
  }
  EXPECT_EQ(planted_avoided, 10 * 300);
}

// The paper's property 2 is about meeting, not about crossing paths: player 0 walks 10.1 m along the x
// axis through the origin, player 1 0.1 m up the y axis to the origin and then 10 m further; their paths
// cross at the origin, which player 1 passes at t = 0.1 s and player 0 at t = 10 s. Swapping their roles
// would make player 0 walk 14.1 m, so f_v keeps the crossing paths.
TEST(RoleAssignmentProperties, PathsMayCrossWithoutMeeting) {
  const Points players = {{-10.0, 0.0}, {0.0, -0.1}};
  const Points roles = {{0.1, 0.0}, {0.0, 10.0}};
  const std::vector<int> m = role_assignment(players, roles);
  ASSERT_EQ(m, (std::vector<int>{0, 1}));
  EXPECT_TRUE(cross_properly(players[0], roles[0], players[1], roles[1]));
  EXPECT_NEAR(role_assignment_cost(players, roles, m).front(), 10.1, 1e-12);
  EXPECT_NEAR(role_assignment_cost(players, roles, std::vector<int>{1, 0}).front(), std::hypot(10.0, 10.0),
              1e-12);
  // Closest at t = 5.05 s: player 0 at (-4.95, 0), player 1 at (0, 4.95).
  EXPECT_NEAR(min_separation({players, roles}, m), 4.95 * std::numbers::sqrt2, 1e-9);
}

// On random instances in general position f_v's paths do cross (so "no crossing" is not a property of
// f_v), but wherever two of them cross properly, the two players pass the crossing at different times.
TEST(RoleAssignmentProperties, CrossingPathsArePassedAtDifferentTimes) {
  std::mt19937_64 rng(42);
  int crossings = 0;
  for (int n = 2; n <= 8; ++n) {
    for (int k = 0; k < 500; ++k) {
      const Instance s = uniform_instance(rng, n);
      const std::vector<int> m = role_assignment(s.players, s.roles);
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          const Eigen::Vector2d a = s.players[i], b = s.roles[m[i]], c = s.players[j], d = s.roles[m[j]];
          if (!cross_properly(a, b, c, d)) continue;
          ++crossings;
          // The crossing point X = a + t (b - a); each player reaches it after walking |X - start|.
          const double t = cross(c - a, d - c) / cross(b - a, d - c);
          const Eigen::Vector2d meet = a + t * (b - a);
          EXPECT_GT(std::abs((meet - a).norm() - (meet - c).norm()), 1e-9) << "n " << n << " instance " << k;
        }
      }
      ASSERT_GT(min_separation(s, m), 1e-9) << "n " << n << " instance " << k;
    }
  }
  EXPECT_GT(crossings, 100);
}

// ---- Property 3: dynamic consistency ----

// Every player moved the fraction t of its way (the form) or the same distance t * the longest
// (the paper's assumption: one constant speed; a player that has arrived stays): the assignment stays.
TEST(RoleAssignmentProperties, DynamicallyConsistentWhileWalking) {
  std::mt19937_64 rng(51);
  for (int n = 1; n <= 11; ++n) {
    for (int k = 0; k < 200; ++k) {
      const Instance s = uniform_instance(rng, n);
      const std::vector<int> m = role_assignment(s.players, s.roles);
      const double longest = role_assignment_cost(s.players, s.roles, m).front();
      for (const double t : {0.25, 0.5, 0.9}) {
        Instance fraction = s, same_distance = s;
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector2d target = s.roles[m[i]];
          fraction.players[i] = s.players[i] + t * (target - s.players[i]);
          same_distance.players[i] = position_at(s.players[i], target, t * longest);
        }
        ASSERT_EQ(role_assignment(fraction.players, fraction.roles), m) << "n " << n << " t " << t;
        ASSERT_EQ(role_assignment(same_distance.players, same_distance.roles), m) << "n " << n << " t " << t;
        // The moves did happen: the longest remaining distance shrank as it should.
        EXPECT_NEAR(role_assignment_cost(fraction.players, fraction.roles, m).front(), (1.0 - t) * longest,
                    1e-9);
        EXPECT_NEAR(role_assignment_cost(same_distance.players, same_distance.roles, m).front(),
                    (1.0 - t) * longest, 1e-9);
      }
    }
  }
}

// ---- Input checks ----

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

TEST(RoleAssignmentInput, MismatchedSizesNameBoth) {
  std::mt19937_64 rng(61);
  const Points players = uniform_points(rng, 3), roles = uniform_points(rng, 4);
  for (const auto& f : {role_assignment, brute_force_role_assignment}) {
    const std::string what = message_of([&] { f(players, roles); });
    EXPECT_NE(what.find("3 players"), std::string::npos) << what;
    EXPECT_NE(what.find("4 roles"), std::string::npos) << what;
  }
}

TEST(RoleAssignmentInput, TwelvePlayersAreTooMany) {
  std::mt19937_64 rng(62);
  const Points players = uniform_points(rng, 12), roles = uniform_points(rng, 12);
  for (const auto& f : {role_assignment, brute_force_role_assignment}) {
    const std::string what = message_of([&] { f(players, roles); });
    EXPECT_NE(what.find("12 players and 12 roles"), std::string::npos) << what;
    EXPECT_NE(what.find("at most 11"), std::string::npos) << what;
  }
  // 11 is accepted (and fast enough for the dynamic programme).
  EXPECT_TRUE(is_permutation_of_n(
      role_assignment(Points(players.begin(), players.end() - 1), Points(roles.begin(), roles.end() - 1)),
      11));
}

TEST(RoleAssignmentInput, NonFiniteCoordinatesAreRejected) {
  const Points players = {{0.0, 0.0}, {std::nan(""), 1.0}};
  const Points roles = {{1.0, 0.0}, {2.0, 0.0}};
  const std::string what = message_of([&] { role_assignment(players, roles); });
  EXPECT_NE(what.find("player 1"), std::string::npos) << what;
  EXPECT_THROW(brute_force_role_assignment(roles, players), std::invalid_argument);
}

TEST(RoleAssignmentInput, EmptyAndSingle) {
  EXPECT_TRUE(role_assignment(Points{}, Points{}).empty());
  EXPECT_TRUE(brute_force_role_assignment(Points{}, Points{}).empty());
  EXPECT_EQ(role_assignment(Points{{3.0, 4.0}}, Points{{0.0, 0.0}}), std::vector<int>{0});
  EXPECT_EQ(role_assignment_cost(Points{{3.0, 4.0}}, Points{{0.0, 0.0}}, std::vector<int>{0}),
            std::vector<double>{5.0});
  EXPECT_THROW(role_assignment_cost(Points{{3.0, 4.0}, {0.0, 1.0}}, Points{{0.0, 0.0}, {1.0, 1.0}},
                                    std::vector<int>{1, 1}),
               std::invalid_argument);
}

}  // namespace
}  // namespace kicklab::agent
