// rng.hpp — the simulator's one seeded generator. Bit-identical on every platform and standard
// library: splitmix64 seeding into xoshiro256**, and uniform doubles from the top 53 bits
// (std:: distributions are implementation-defined, so they are not used).
#pragma once

#include <cstdint>

namespace hostsim {

class Rng {
public:
    explicit Rng(uint64_t seed);
    uint64_t next_u64();
    /// Uniform in [0, 1).
    double unit();
    /// Uniform in [-bound, +bound] (bound >= 0).
    double symmetric(double bound);

private:
    uint64_t s_[4] = {0, 0, 0, 0};
};

}  // namespace hostsim
