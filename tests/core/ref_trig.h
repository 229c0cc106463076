/* ref_trig.h — reference trigonometry of the tests (see ref_trig.c). */
#ifndef EXPLORE_REF_TRIG_H
#define EXPLORE_REF_TRIG_H

/// π in long double.
extern const long double ref_pi;

/// sin and cos of the real angle t BAM (65536 = one turn), to about 1e-19 relative.
void ref_sincos_bam(long double t, long double *s, long double *c);

#endif /* EXPLORE_REF_TRIG_H */
