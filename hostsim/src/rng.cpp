// rng.cpp — the simulator's one seeded generator (all noise comes from it: the same world and
// seed give the same run, bit for bit; docs/DESIGN.md#determinism). xoshiro256** (Blackman & Vigna, 2018) seeded by splitmix64, as its
// authors recommend: splitmix64 turns any 64-bit seed, 0 included, into a well-mixed state that
// is never all zero. Doubles come from the top 53 bits only, so unit() and symmetric() depend on
// nothing but IEEE-754 double arithmetic: no std:: distribution (their algorithms differ between
// standard libraries), no long double, no platform-dependent rounding.
#include "rng.hpp"

namespace hostsim {

namespace {

/// One splitmix64 step: advances `x` and returns the next output.
uint64_t splitmix64_next(uint64_t &x) {
    x += 0x9e3779b97f4a7c15ULL;
    uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

constexpr uint64_t rotl(uint64_t x, int k) {
    return (x << k) | (x >> (64 - k));
}

}  // namespace

Rng::Rng(uint64_t seed) {
    uint64_t x = seed;
    for (uint64_t &word : s_) {
        word = splitmix64_next(x);
    }
}

uint64_t Rng::next_u64() {
    const uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
}

double Rng::unit() {
    // k · 2^-53 with k < 2^53: exact in a double, in [0, 1).
    return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

double Rng::symmetric(double bound) {
    // 2u - 1 is exact (u is a multiple of 2^-53 below 1), so the only rounding is the product:
    // the result lies in [-bound, +bound) for every finite bound >= 0.
    return bound * (2.0 * unit() - 1.0);
}

}  // namespace hostsim
