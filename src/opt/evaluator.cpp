#include "opt/evaluator.hpp"

namespace kicklab::opt {

namespace {

// splitmix64 (Steele, Lea & Flood 2014): a full-avalanche mix, so nearby ids give unrelated seeds.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t trial_seed(std::uint64_t run_seed, std::uint64_t candidate_id, int trial) {
  return mix(mix(mix(run_seed) ^ candidate_id) ^ static_cast<std::uint64_t>(trial));
}

}  // namespace kicklab::opt
