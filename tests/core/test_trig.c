/*
 * test_trig.c — the Q15 sine table: its error bound, checked exhaustively, and its symmetries.
 *
 * The reference is computed here in long double without libm (exact reduction of the BAM angle
 * to an eighth of a turn, then Taylor series; relative error near 1e-19), so the error bound of
 * trig.h is checked against the mathematical value with a margin of 1e-9 LSB that only covers
 * the reference's own rounding — it never loosens the bound under test.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#include "trig.h"
#include "ref_trig.h"

#define REF_EPS_LSB 1e-9L /* the reference's own error is below 1e-14 LSB */


static long double absl_(long double v)
{
    return v < 0 ? -v : v;
}

static void test_error_bound_exhaustive(void **state)
{
    (void)state;
    long double max_err_sin = 0;
    long double max_err_cos = 0;
    int32_t worst = 0;
    int violations = 0;
    for (int32_t a = -32768; a < 32768; ++a) {
        long double s;
        long double c;
        ref_sincos_bam((long double)a, &s, &c);
        long double es = absl_((long double)trig_sin(a) - 32768.0L * s);
        long double ec = absl_((long double)trig_cos(a) - 32768.0L * c);
        if (es > max_err_sin) {
            max_err_sin = es;
            worst = a;
        }
        if (ec > max_err_cos) {
            max_err_cos = ec;
        }
        if (es > TRIG_MAX_ERR_LSB + REF_EPS_LSB || ec > TRIG_MAX_ERR_LSB + REF_EPS_LSB) {
            if (violations++ < 5) {
                printf("angle %d: sin %d (err %.6Lf), cos %d (err %.6Lf)\n", a, trig_sin(a), es,
                       trig_cos(a), ec);
            }
        }
    }
    printf("trig: 65536 angles, %d violations of %d LSB; max error sin %.4Lf LSB (at %d BAM), "
           "cos %.4Lf LSB\n", violations, TRIG_MAX_ERR_LSB, max_err_sin, worst, max_err_cos);
    assert_int_equal(violations, 0);
}

static void test_axes_are_exact(void **state)
{
    (void)state;
    assert_int_equal(trig_sin(0), 0);
    assert_int_equal(trig_sin(16384), TRIG_ONE);
    assert_int_equal(trig_sin(32768), 0);
    assert_int_equal(trig_sin(-32768), 0);
    assert_int_equal(trig_sin(-16384), -TRIG_ONE);
    assert_int_equal(trig_sin(49152), -TRIG_ONE);
    assert_int_equal(trig_cos(0), TRIG_ONE);
    assert_int_equal(trig_cos(16384), 0);
    assert_int_equal(trig_cos(32768), -TRIG_ONE);
    assert_int_equal(trig_cos(-16384), 0);
    /* hand values: 5461 BAM (29.998°) gives 16383.09, 45° gives 32768/√2 = 23170.475 */
    assert_int_equal(trig_sin(65536 / 12), 16383);
    assert_int_equal(trig_sin(8192), 23170);
    assert_int_equal(trig_cos(8192), 23170);
}

static void test_symmetries(void **state)
{
    (void)state;
    for (int32_t a = -32768; a < 32768; ++a) {
        int32_t s = trig_sin(a);
        assert_true(s >= -TRIG_ONE && s <= TRIG_ONE);
        assert_int_equal(trig_sin(-a), -s);                 /* odd */
        assert_int_equal(trig_cos(-a), trig_cos(a));        /* even */
        assert_int_equal(trig_sin(32768 - a), s);           /* sin(180° - a) = sin a */
        assert_int_equal(trig_cos(a), trig_sin(a + 16384)); /* phase */
    }
    /* sin is non-decreasing over [-90°, 90°], also after table rounding */
    for (int32_t a = -16384; a < 16384; ++a) {
        assert_true(trig_sin(a) <= trig_sin(a + 1));
    }
}

static void test_any_int32_is_taken_modulo_a_turn(void **state)
{
    (void)state;
    const int32_t k[] = {INT32_MIN, INT32_MIN + 1, -65537, -65536, -1, 0, 1, 65535, 65536,
                         1234567, INT32_MAX - 1, INT32_MAX};
    for (size_t i = 0; i < sizeof k / sizeof k[0]; ++i) {
        int32_t w = trig_wrap_bam(k[i]);
        assert_true(w >= -32768 && w < 32768);
        assert_int_equal(((int64_t)k[i] - w) % 65536, 0);
        assert_int_equal(trig_sin(k[i]), trig_sin(w));
        assert_int_equal(trig_cos(k[i]), trig_cos(w));
    }
    assert_int_equal(trig_wrap_bam(32768), -32768);
    assert_int_equal(trig_wrap_bam(32767), 32767);
    assert_int_equal(trig_wrap_bam(-32769), 32767);
    assert_int_equal(trig_sin(INT32_MIN), 0);             /* INT32_MIN is a whole number of turns */
    assert_int_equal(trig_sin(INT32_MAX), trig_sin(-1));  /* 2^31 - 1 = -1 mod 65536 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_bound_exhaustive),
        cmocka_unit_test(test_axes_are_exact),
        cmocka_unit_test(test_symmetries),
        cmocka_unit_test(test_any_int32_is_taken_modulo_a_turn),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
