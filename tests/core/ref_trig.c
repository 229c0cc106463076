/*
 * ref_trig.c — reference sine and cosine for the tests, in long double and without libm: the
 * BAM angle is reduced exactly to an eighth of a turn, then a Taylor series gives a relative
 * error near 1e-19, far below the Q15 table's error that the tests check.
 */
#include "ref_trig.h"

const long double ref_pi = 3.141592653589793238462643383279502884L;

/* sin and cos of x radians for |x| <= π/4, Taylor series to well below long double precision. */
static void taylor_sincos(long double x, long double *s, long double *c)
{
    long double term_s = x;
    long double term_c = 1.0L;
    long double sum_s = 0.0L;
    long double sum_c = 0.0L;
    for (int n = 0; n < 14; ++n) {
        sum_s += term_s;
        sum_c += term_c;
        term_s *= -x * x / (long double)((2 * n + 2) * (2 * n + 3));
        term_c *= -x * x / (long double)((2 * n + 1) * (2 * n + 2));
    }
    *s = sum_s;
    *c = sum_c;
}

/* sin and cos of the real angle t BAM (65536 = one turn). */
void ref_sincos_bam(long double t, long double *s, long double *c)
{
    long long q = (long long)(t / 16384.0L);
    if ((long double)q * 16384.0L > t) {
        --q;
    }
    long double r = t - (long double)q * 16384.0L; /* in [0, 16384), exact */
    long double s0;
    long double c0;
    if (r > 8192.0L) {
        taylor_sincos((16384.0L - r) * ref_pi / 32768.0L, &c0, &s0); /* sin(90°-x) = cos x */
    } else {
        taylor_sincos(r * ref_pi / 32768.0L, &s0, &c0);
    }
    switch ((int)(((q % 4) + 4) % 4)) {
    case 0: *s = s0; *c = c0; break;
    case 1: *s = c0; *c = -s0; break;
    case 2: *s = -s0; *c = -c0; break;
    default: *s = -c0; *c = s0; break;
    }
}
