/*
 * The scalar compiled peer of benches/peers.py: the inertial-frame closed form of
 * docs/theory.md §6.3, one sample at a time, with libm's sin and cos.
 *
 * For every time t[j] it evaluates the cycloidal law (1)-(2), then
 *
 *   Q1 = A11 phi1'' + A12 c phi2'' - A12 s (phi2' + W)^2 + K1 R (W^2 s1 + W' c1)
 *        + W'(A11 + A12 c) - K1 (-gx s1 + gy c1)
 *   Q2 = A12 c phi1'' + A22 phi2'' + A12 s (phi1' + W)^2 + K2 R (W^2 s2 + W' c2)
 *        + W'(A12 c + A22) - K2 (-gx s2 + gy c2)
 *   M1 = Q1 + Q2,  M2 = Q2
 *
 * with s = sin(phi2 - phi1), c = cos(phi2 - phi1) by angle addition (two sin/cos pairs of the
 * angles plus one of w0 t per sample, the same work as rrcore), and W = omega + omega_dot t.
 *
 * Built by peers.py with the system C compiler (`cc -O2 -shared -fPIC ... -lm`) and loaded with
 * ctypes; rr_inverse_cycloidal_timed times its own loop with clock_gettime(CLOCK_MONOTONIC), so
 * the figure excludes the ctypes call.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stddef.h>
#include <time.h>

/* Coefficients of docs/theory.md §3.1: A11, A12, A22, K1, K2. */
typedef struct {
    double a11, a12, a22, k1, k2;
} rr_coeffs;

/* The platform: rate omega + omega_dot t, hinge at radius, field (gx, gy) in its frame. */
typedef struct {
    double omega, omega_dot, radius, gx, gy;
} rr_platform;

/* The cycloidal law: amplitudes A1, A2 (rad), angular frequency w0 (rad/s). */
typedef struct {
    double a1, a2, w0;
} rr_law;

void rr_inverse_cycloidal(size_t n, const double *t, const rr_coeffs *k, const rr_platform *p,
                          const rr_law *law, double *m1, double *m2)
{
    const double two_pi = 6.283185307179586;
    const double w0 = law->w0;
    const double g1 = law->a1 * w0 / two_pi, g2 = law->a2 * w0 / two_pi;
    const double a11 = k->a11, a12 = k->a12, a22 = k->a22, k1 = k->k1, k2 = k->k2;
    const double wd = p->omega_dot, r = p->radius, gx = p->gx, gy = p->gy;
    for (size_t j = 0; j < n; ++j) {
        const double tj = t[j];
        /* The law, eqs. (1)-(2). */
        const double sw = sin(w0 * tj), cw = cos(w0 * tj);
        const double u = tj - sw / w0, v = 1.0 - cw;
        const double phi1 = g1 * u, phi2 = g2 * u;
        const double dphi1 = g1 * v, dphi2 = g2 * v;
        const double ddphi1 = g1 * w0 * sw, ddphi2 = g2 * w0 * sw;
        /* Trigonometry of the angles. */
        const double s1 = sin(phi1), c1 = cos(phi1);
        const double s2 = sin(phi2), c2 = cos(phi2);
        const double s = s2 * c1 - c2 * s1, c = c2 * c1 + s2 * s1;
        /* The inertial-frame closed form. */
        const double w = p->omega + wd * tj;
        const double a12c = a12 * c, a12s = a12 * s;
        const double th1 = dphi1 + w, th2 = dphi2 + w;
        const double w2r = w * w * r, wdr = wd * r;
        const double q1 = a11 * ddphi1 + a12c * ddphi2 - a12s * th2 * th2
                          + k1 * (w2r * s1 + wdr * c1) + wd * (a11 + a12c)
                          - k1 * (gy * c1 - gx * s1);
        const double q2 = a12c * ddphi1 + a22 * ddphi2 + a12s * th1 * th1
                          + k2 * (w2r * s2 + wdr * c2) + wd * (a12c + a22)
                          - k2 * (gy * c2 - gx * s2);
        m1[j] = q1 + q2;
        m2[j] = q2;
    }
}

/* rr_inverse_cycloidal, timed from inside: returns the elapsed wall time in seconds. */
double rr_inverse_cycloidal_timed(size_t n, const double *t, const rr_coeffs *k,
                                  const rr_platform *p, const rr_law *law, double *m1,
                                  double *m2)
{
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    rr_inverse_cycloidal(n, t, k, p, law, m1, m2);
    clock_gettime(CLOCK_MONOTONIC, &b);
    return (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
}
