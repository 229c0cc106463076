// test_rng.cpp — the simulator's one generator (hostsim/src/rng.cpp): pinned outputs, so that a
// run's noise is the same on every platform and standard library (docs/DESIGN.md#determinism),
// and the ranges and
// rough uniformity of unit() and symmetric().
//
// The pinned values come from an independent reference (splitmix64 seeding into xoshiro256**,
// written from the published algorithms in Python), not from this implementation.
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstdint>
// cmocka 1.1 declares its functions without extern "C" guards.
extern "C" {
#include <cmocka.h>
}

#include <cmath>
#include <cstdio>

#include "rng.hpp"

using hostsim::Rng;

namespace {

void test_pinned_seed_1(void **state) {
    (void)state;
    const uint64_t expected[] = {
        0xb3f2af6d0fc710c5ULL, 0x853b559647364ceaULL, 0x92f89756082a4514ULL,
        0x642e1c7bc266a3a7ULL, 0xb27a48e29a233673ULL, 0x24c123126ffda722ULL,
    };
    Rng r(1);
    for (uint64_t e : expected) {
        const uint64_t got = r.next_u64();
        if (got != e) {
            fail_msg("seed 1: got 0x%016llx, expected 0x%016llx", static_cast<unsigned long long>(got),
                     static_cast<unsigned long long>(e));
        }
    }
    // unit() is the top 53 bits of the same stream: 0xb3f2af6d0fc710c5 >> 11 = 0.7029218331588505.
    Rng u(1);
    const double u0 = u.unit();
    assert_true(u0 == static_cast<double>(expected[0] >> 11) * 0x1.0p-53);
    assert_true(std::fabs(u0 - 0.7029218331588505) < 1e-16);
    // symmetric(b) = b·(2u - 1).
    Rng s(1);
    const double s0 = s.symmetric(0.5);
    assert_true(s0 == 0.5 * (2.0 * u0 - 1.0));
}

void test_same_seed_same_stream(void **state) {
    (void)state;
    Rng a(12345), b(12345), c(12346);
    bool differs = false;
    for (int i = 0; i < 1000; ++i) {
        const uint64_t x = a.next_u64();
        assert_true(x == b.next_u64());
        differs = differs || x != c.next_u64();
    }
    assert_true(differs);
    // Seed 0 is a good seed too (splitmix64 never yields an all-zero state).
    Rng z(0);
    uint64_t any = 0;
    for (int i = 0; i < 4; ++i) {
        any |= z.next_u64();
    }
    assert_true(any != 0);
}

void test_unit_range_and_uniformity(void **state) {
    (void)state;
    constexpr int kN = 1000000;
    constexpr int kBins = 20;
    int bins[kBins] = {};
    Rng r(2);
    double lo = 1.0, hi = 0.0, sum = 0.0;
    for (int i = 0; i < kN; ++i) {
        const double u = r.unit();
        assert_true(u >= 0.0 && u < 1.0);
        lo = std::fmin(lo, u);
        hi = std::fmax(hi, u);
        sum += u;
        ++bins[static_cast<int>(u * kBins)];
    }
    assert_true(lo < 1e-5 && hi > 1.0 - 1e-5);
    assert_true(std::fabs(sum / kN - 0.5) < 0.002);
    // Chi-square over 20 equal bins, 19 degrees of freedom: the 99.9 % quantile is 43.8.
    const double expected = static_cast<double>(kN) / kBins;
    double chi2 = 0.0;
    for (int b : bins) {
        chi2 += (b - expected) * (b - expected) / expected;
    }
    if (chi2 > 43.8) {
        fail_msg("unit(): chi-square %.1f over %d bins", chi2, kBins);
    }
}

void test_symmetric_within_bound(void **state) {
    (void)state;
    const double bounds[] = {1e-9, 0.01, 0.25, 3.0, 1e6};
    Rng r(3);
    for (double b : bounds) {
        double lo = 0.0, hi = 0.0, sum = 0.0;
        constexpr int kN = 100000;
        for (int i = 0; i < kN; ++i) {
            const double x = r.symmetric(b);
            if (!(x >= -b && x <= b)) {
                fail_msg("symmetric(%g) = %g", b, x);
            }
            lo = std::fmin(lo, x);
            hi = std::fmax(hi, x);
            sum += x;
        }
        // Uses the whole interval, centred on zero.
        assert_true(lo < -0.999 * b && hi > 0.999 * b);
        assert_true(std::fabs(sum / kN) < 0.01 * b);
    }
    assert_true(r.symmetric(0.0) == 0.0);
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pinned_seed_1),
        cmocka_unit_test(test_same_seed_same_stream),
        cmocka_unit_test(test_unit_range_and_uniformity),
        cmocka_unit_test(test_symmetric_within_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
