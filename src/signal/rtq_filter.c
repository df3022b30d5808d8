/* rtq_filter.c — Butterworth design as second-order sections, causal and
 * zero-phase application, FFT brick-wall band-pass, uniform-grid check.
 *
 * Design references (derivation in docs/filters.md):
 *  [OS] A. V. Oppenheim, R. W. Schafer, Discrete-Time Signal Processing,
 *       3rd ed., Pearson 2010: §7.2.1 bilinear transformation with frequency
 *       pre-warping; §7.2 (Butterworth) |H(jW)|^2 = 1/(1 + (W/Wc)^(2N)),
 *       poles on the circle |s| = Wc in the left half-plane.
 *  [PB] T. W. Parks, C. S. Burrus, Digital Filter Design, Wiley 1987, §7.3:
 *       the frequency transformations low-pass -> high-pass (s -> Wc/s) and
 *       low-pass -> band-pass (s -> (s^2 + W0^2) / (B s)).
 */
#include "rtq_filter.h"

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_error.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ------------------------------------------------------------ workspace */

int rtq_filter_alloc(size_t nsec, rtq_filter **out)
{
    *out = NULL;
    rtq_filter *f = malloc(sizeof *f);
    if (!f)
        return rtq_error(RTQ_ENOMEM, "out of memory (filter of %zu sections)", nsec);
    f->nsec = nsec;
    f->sec = calloc(nsec ? nsec : 1, sizeof *f->sec);
    if (!f->sec) {
        free(f);
        return rtq_error(RTQ_ENOMEM, "out of memory (filter of %zu sections)", nsec);
    }
    *out = f;
    return RTQ_SUCCESS;
}

void rtq_filter_free(rtq_filter *f)
{
    if (!f)
        return;
    free(f->sec);
    free(f);
}

/* ------------------------------------------------------------ design */

/* Bilinear transform with the sampling constant absorbed (T = 2):
 * z = (1 + s) / (1 - s), the inverse of s = (z - 1)/(z + 1) [OS §7.2.1].
 * Analogue frequencies are then pre-warped as W = tan(pi f), f = ω/(2 pi). */
static double complex bilinear(double complex s)
{
    return (1.0 + s) / (1.0 - s);
}

/* Butterworth prototype pole k = 1..N on the unit circle:
 * p_k = exp(i pi (2k + N - 1) / (2N)) [OS §7.2]; k <= N/2 lie in the
 * upper half-plane, k = (N+1)/2 (odd N) is the real pole -1. */
static double complex prototype_pole(int k, int order)
{
    return cexp(I * M_PI * (2.0 * k + order - 1) / (2.0 * order));
}

/* Denominator of a section with digital poles za, zb (a conjugate pair or
 * two real poles): (1 - za z^-1)(1 - zb z^-1). */
static void set_poles(rtq_sos *s, double complex za, double complex zb)
{
    s->a1 = -creal(za + zb);
    s->a2 = creal(za * zb);
}

/* Section response at z^-1 = e^{-iω}. */
static double complex section_response(const rtq_sos *s, double complex zi)
{
    double complex num = s->b0 + zi * (s->b1 + zi * s->b2);
    double complex den = 1.0 + zi * (s->a1 + zi * s->a2);
    return num / den;
}

/* Scale the numerator so that |H| = 1 at normalised frequency fn. */
static void normalise(rtq_sos *s, double fn)
{
    double g = 1.0 / cabs(section_response(s, cexp(-2.0 * I * M_PI * fn)));
    s->b0 *= g;
    s->b1 *= g;
    s->b2 *= g;
}

/* Low-pass (zeros at z = -1) or high-pass (zeros at z = +1) sections:
 * analogue poles W p_k (low-pass) or W / p_k (high-pass) [PB §7.3]. */
static void design_lowhigh(rtq_filter *f, int high, int order, double fc)
{
    double w = tan(M_PI * fc);              /* pre-warped cut-off [OS §7.2.1] */
    double sign = high ? -1.0 : 1.0, ref = high ? 0.5 : 0.0;
    size_t n = 0;
    for (int k = 1; k <= order / 2; k++, n++) {
        double complex p = prototype_pole(k, order);
        double complex z = bilinear(high ? w / p : w * p);
        rtq_sos *s = &f->sec[n];
        s->b0 = 1.0, s->b1 = 2.0 * sign, s->b2 = 1.0;
        set_poles(s, z, conj(z));
        normalise(s, ref);
    }
    if (order % 2) {
        double complex z = bilinear(-w);   /* p = -1: W/p = W p = -W */
        rtq_sos *s = &f->sec[n];
        s->b0 = 1.0, s->b1 = sign, s->b2 = 0.0;
        s->a1 = -creal(z), s->a2 = 0.0;
        normalise(s, ref);
    }
}

/* Band-pass: each prototype pole p gives the two analogue poles solving
 * s^2 - p B s + W0^2 = 0 (s -> (s^2 + W0^2)/(B s), [PB §7.3]), B = W2 - W1,
 * W0^2 = W1 W2. Every section has one zero at z = 1 and one at z = -1 and is
 * normalised to |H| = 1 at the digital centre 2 atan(W0), where the analogue
 * band-pass has |H| = 1 exactly. */
static void design_band(rtq_filter *f, int order, double f1, double f2)
{
    double w1 = tan(M_PI * f1), w2 = tan(M_PI * f2);
    double bw = w2 - w1, w0sq = w1 * w2;
    double fc = atan(sqrt(w0sq)) / M_PI;
    size_t n = 0;
    for (int k = 1; k <= (order + 1) / 2; k++) {
        double complex p = prototype_pole(k, order);
        double complex h = p * bw / 2.0, d = csqrt(h * h - w0sq);
        double complex za = bilinear(h + d), zb = bilinear(h - d);
        int real_pole = 2 * k == order + 1;
        if (real_pole) {            /* za, zb are a conjugate or a real pair */
            set_poles(&f->sec[n++], za, zb);
        } else {
            set_poles(&f->sec[n++], za, conj(za));
            set_poles(&f->sec[n++], zb, conj(zb));
        }
    }
    for (size_t i = 0; i < n; i++) {
        f->sec[i].b0 = 1.0, f->sec[i].b1 = 0.0, f->sec[i].b2 = -1.0;
        normalise(&f->sec[i], fc);
    }
}

int rtq_filter_butter(enum rtq_filter_type type, int order, double f1, double f2,
                      rtq_filter **out)
{
    *out = NULL;
    if (order < 1 || order > 64)
        return rtq_error(RTQ_EINVAL, "Butterworth order %d out of range 1..64", order);
    if (!(f1 > 0.0 && f1 < 0.5))
        return rtq_error(RTQ_EINVAL, "cut-off %g is not between 0 and Nyquist (0.5)", f1);
    if (type == RTQ_FILTER_BANDPASS && !(f2 > f1 && f2 < 0.5))
        return rtq_error(RTQ_EINVAL, "band edges %g:%g: need 0 < f1 < f2 < 0.5", f1, f2);
    size_t nsec = type == RTQ_FILTER_BANDPASS ? (size_t)order
                                              : (size_t)(order + 1) / 2;
    rtq_filter *f;
    int status = rtq_filter_alloc(nsec, &f);
    if (status != RTQ_SUCCESS)
        return status;
    if (type == RTQ_FILTER_BANDPASS)
        design_band(f, order, f1, f2);
    else
        design_lowhigh(f, type == RTQ_FILTER_HIGHPASS, order, f1);
    *out = f;
    return RTQ_SUCCESS;
}

void rtq_filter_response(const rtq_filter *f, double fn, double *re, double *im)
{
    double complex zi = cexp(-2.0 * I * M_PI * fn), h = 1.0;
    for (size_t i = 0; i < f->nsec; i++)
        h *= section_response(&f->sec[i], zi);
    *re = creal(h);
    *im = cimag(h);
}

/* ------------------------------------------------------------ causal */

int rtq_filter_state_alloc(const rtq_filter *f, rtq_filter_state **out)
{
    *out = NULL;
    rtq_filter_state *s = malloc(sizeof *s);
    if (!s)
        return rtq_error(RTQ_ENOMEM, "out of memory (filter state)");
    s->nsec = f->nsec;
    s->z = calloc(2 * f->nsec + 1, sizeof *s->z);
    if (!s->z) {
        free(s);
        return rtq_error(RTQ_ENOMEM, "out of memory (filter state)");
    }
    *out = s;
    return RTQ_SUCCESS;
}

void rtq_filter_state_free(rtq_filter_state *s)
{
    if (!s)
        return;
    free(s->z);
    free(s);
}

/* Steady state of transposed direct form II under constant input u: with
 * DC gain G = (b0+b1+b2)/(1+a1+a2) the output is G u, so z1 = (G - b0) u and
 * z2 = (b2 - a2 G) u [standard relation: set x, y, z constant in the update
 * below]. The next section sees the constant G u. */
void rtq_filter_state_steady(const rtq_filter *f, rtq_filter_state *s, double x0)
{
    double u = x0;
    for (size_t i = 0; i < f->nsec; i++) {
        const rtq_sos *c = &f->sec[i];
        double g = (c->b0 + c->b1 + c->b2) / (1.0 + c->a1 + c->a2);
        s->z[2 * i] = (g - c->b0) * u;
        s->z[2 * i + 1] = (c->b2 - c->a2 * g) * u;
        u *= g;
    }
}

/* Transposed direct form II (y = b0 x + z1; z1 = b1 x - a1 y + z2;
 * z2 = b2 x - a2 y), sample after sample through a group of up to GROUP = 4
 * sections, with coefficients and states in locals (x may alias the filter,
 * so through pointers they would be stored and reloaded every sample).
 * A section's output sequence does not depend on the order in which sections
 * and samples are visited, so any grouping or pipelining gives the same
 * numbers bit for bit (the operations of each section and sample, and their
 * order, are those of sos_step).
 * Why groups: one section's recursion is a chain of four dependent
 * operations per sample (a1 y, -, + z2, then + into the next y: about 12
 * cycles), while a section costs 9 operations; the sections of one sample are
 * independent recursions that the processor overlaps, so a group costs little
 * more than one section's latency, and the record is read and written once
 * per group instead of once per section. docs/performance.md, "Filters and
 * comfort", has the measurements. */
#define GROUP 4

static inline double sos_step(const rtq_sos *c, double *z1, double *z2, double v)
{
    double y = c->b0 * v + *z1;
    *z1 = c->b1 * v - c->a1 * y + *z2;
    *z2 = c->b2 * v - c->a2 * y;
    return y;
}

static void run_four(const rtq_sos *c, double *z, double *x, size_t n, ptrdiff_t stride)
{
    const rtq_sos c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3];
    double p0 = z[0], p1 = z[1], q0 = z[2], q1 = z[3];
    double r0 = z[4], r1 = z[5], s0 = z[6], s1 = z[7];
    for (size_t k = 0; k < n; k++, x += stride) {
        double v = sos_step(&c0, &p0, &p1, *x);
        v = sos_step(&c1, &q0, &q1, v);
        v = sos_step(&c2, &r0, &r1, v);
        *x = sos_step(&c3, &s0, &s1, v);
    }
    z[0] = p0, z[1] = p1, z[2] = q0, z[3] = q1;
    z[4] = r0, z[5] = r1, z[6] = s0, z[7] = s1;
}

static void run_three(const rtq_sos *c, double *z, double *x, size_t n, ptrdiff_t stride)
{
    const rtq_sos c0 = c[0], c1 = c[1], c2 = c[2];
    double p0 = z[0], p1 = z[1], q0 = z[2], q1 = z[3], r0 = z[4], r1 = z[5];
    for (size_t k = 0; k < n; k++, x += stride) {
        double v = sos_step(&c0, &p0, &p1, *x);
        v = sos_step(&c1, &q0, &q1, v);
        *x = sos_step(&c2, &r0, &r1, v);
    }
    z[0] = p0, z[1] = p1, z[2] = q0, z[3] = q1, z[4] = r0, z[5] = r1;
}

static void run_two(const rtq_sos *c, double *z, double *x, size_t n, ptrdiff_t stride)
{
    const rtq_sos c0 = c[0], c1 = c[1];
    double p0 = z[0], p1 = z[1], q0 = z[2], q1 = z[3];
    for (size_t k = 0; k < n; k++, x += stride)
        *x = sos_step(&c1, &q0, &q1, sos_step(&c0, &p0, &p1, *x));
    z[0] = p0, z[1] = p1, z[2] = q0, z[3] = q1;
}

static void run_one(const rtq_sos *c, double *z, double *x, size_t n, ptrdiff_t stride)
{
    const rtq_sos c0 = c[0];
    double p0 = z[0], p1 = z[1];
    for (size_t k = 0; k < n; k++, x += stride)
        *x = sos_step(&c0, &p0, &p1, *x);
    z[0] = p0, z[1] = p1;
}

#if defined(__SSE2__)
#include <emmintrin.h>
/* Four sections as a software pipeline in two 2-wide vectors, A = sections
 * (0, 1), B = (2, 3): at step k section s takes sample k - s, the output
 * section s - 1 made at step k - 1, so the four sections of a step do not
 * wait on each other and one step costs about one recursion's latency
 * (run_four: the four of a sample overlap only partly). Filling and
 * draining (three steps at each end, some sections idle) are scalar. */
typedef struct {
    double b0[4], b1[4], b2[4], a1[4], a2[4], s1[4], s2[4], t[4];  /* t: outputs */
} pipeline;

/* Step k with sections idle (filling: k < 3, draining: k >= n), sections
 * from the last so that each reads its predecessor's previous output. */
static void pipe_edge_step(pipeline *p, double *x, size_t n, ptrdiff_t stride, size_t k)
{
    size_t lo = k >= n ? k - n + 1 : 0, hi = k < 3 ? k : 3;
    for (size_t s = hi + 1; s-- > lo;) {
        rtq_sos c = {p->b0[s], p->b1[s], p->b2[s], p->a1[s], p->a2[s]};
        double y = sos_step(&c, &p->s1[s], &p->s2[s],
                            s ? p->t[s - 1] : x[(ptrdiff_t)k * stride]);
        p->t[s] = y;
        if (s == 3)
            x[(ptrdiff_t)(k - 3) * stride] = y;
    }
}

/* Steps 3 <= k < n, every section busy; each lane does sos_step's operations
 * in its order (no fused multiply-add). */
static void pipe_steady(pipeline *p, double *x, size_t n, ptrdiff_t stride)
{
    __m128d b0a = _mm_loadu_pd(p->b0), b0b = _mm_loadu_pd(p->b0 + 2);
    __m128d b1a = _mm_loadu_pd(p->b1), b1b = _mm_loadu_pd(p->b1 + 2);
    __m128d b2a = _mm_loadu_pd(p->b2), b2b = _mm_loadu_pd(p->b2 + 2);
    __m128d a1a = _mm_loadu_pd(p->a1), a1b = _mm_loadu_pd(p->a1 + 2);
    __m128d a2a = _mm_loadu_pd(p->a2), a2b = _mm_loadu_pd(p->a2 + 2);
    __m128d s1a = _mm_loadu_pd(p->s1), s1b = _mm_loadu_pd(p->s1 + 2);
    __m128d s2a = _mm_loadu_pd(p->s2), s2b = _mm_loadu_pd(p->s2 + 2);
    __m128d ya = _mm_loadu_pd(p->t), yb = _mm_loadu_pd(p->t + 2);
    double *in = x + 3 * stride, *out = x;
    for (size_t k = 3; k < n; k++, in += stride, out += stride) {
        __m128d va = _mm_unpacklo_pd(_mm_load_sd(in), ya);   /* x_k, y0 */
        __m128d vb = _mm_shuffle_pd(ya, yb, 1);                /* y1, y2 */
        ya = _mm_add_pd(_mm_mul_pd(b0a, va), s1a);
        yb = _mm_add_pd(_mm_mul_pd(b0b, vb), s1b);
        s1a = _mm_add_pd(_mm_sub_pd(_mm_mul_pd(b1a, va), _mm_mul_pd(a1a, ya)), s2a);
        s1b = _mm_add_pd(_mm_sub_pd(_mm_mul_pd(b1b, vb), _mm_mul_pd(a1b, yb)), s2b);
        s2a = _mm_sub_pd(_mm_mul_pd(b2a, va), _mm_mul_pd(a2a, ya));
        s2b = _mm_sub_pd(_mm_mul_pd(b2b, vb), _mm_mul_pd(a2b, yb));
        _mm_storeh_pd(out, yb);                                /* y3 of sample k - 3 */
    }
    _mm_storeu_pd(p->s1, s1a), _mm_storeu_pd(p->s1 + 2, s1b);
    _mm_storeu_pd(p->s2, s2a), _mm_storeu_pd(p->s2 + 2, s2b);
    _mm_storeu_pd(p->t, ya), _mm_storeu_pd(p->t + 2, yb);
}

static void run_four_pipelined(const rtq_sos *c, double *z, double *x, size_t n,
                               ptrdiff_t stride)
{
    pipeline p;
    for (size_t s = 0; s < 4; s++) {
        p.b0[s] = c[s].b0, p.b1[s] = c[s].b1, p.b2[s] = c[s].b2;
        p.a1[s] = c[s].a1, p.a2[s] = c[s].a2;
        p.s1[s] = z[2 * s], p.s2[s] = z[2 * s + 1], p.t[s] = 0.0;
    }
    for (size_t k = 0; k < 3; k++)
        pipe_edge_step(&p, x, n, stride, k);
    pipe_steady(&p, x, n, stride);
    for (size_t k = n; k < n + 3; k++)
        pipe_edge_step(&p, x, n, stride, k);
    for (size_t s = 0; s < 4; s++)
        z[2 * s] = p.s1[s], z[2 * s + 1] = p.s2[s];
}
#endif

static void run_group(const rtq_sos *c, double *z, double *x, size_t n,
                      ptrdiff_t stride, size_t ns)
{
    switch (ns) {
    case 1: run_one(c, z, x, n, stride); break;
    case 2: run_two(c, z, x, n, stride); break;
    case 3: run_three(c, z, x, n, stride); break;
    default:
#if defined(__SSE2__)
        if (n >= 4) {
            run_four_pipelined(c, z, x, n, stride);
            break;
        }
#endif
        run_four(c, z, x, n, stride);
        break;
    }
}

/* Sections in groups of GROUP, the last group holding the remainder. */
static void run(const rtq_filter *f, double *z, double *x, size_t n, ptrdiff_t stride)
{
    for (size_t i = 0; i < f->nsec; i += GROUP) {
        size_t ns = f->nsec - i < GROUP ? f->nsec - i : GROUP;
        run_group(&f->sec[i], z + 2 * i, x, n, stride, ns);
    }
}

/* Two signals at once, one in each lane of a 2-wide vector: the same
 * operations on each lane, so each signal gets exactly run's numbers, and a
 * group of four sections of two signals (36 vector operations) still costs
 * about one recursion's latency per sample. */
#if defined(__GNUC__)
typedef double v2 __attribute__((vector_size(2 * sizeof(double))));
#if defined(__clang__)
#define RTQ_UNROLL _Pragma("unroll")
#else
#define RTQ_UNROLL _Pragma("GCC unroll 4")
#endif

static inline void run_sections2(const rtq_sos *c, double *za, double *zb, double *xa,
                                 double *xb, size_t n, ptrdiff_t stride, size_t ns)
{
    v2 b0[GROUP], b1[GROUP], b2[GROUP], a1[GROUP], a2[GROUP], s1[GROUP], s2[GROUP];
    for (size_t s = 0; s < ns; s++) {
        b0[s] = (v2){c[s].b0, c[s].b0}, b1[s] = (v2){c[s].b1, c[s].b1};
        b2[s] = (v2){c[s].b2, c[s].b2};
        a1[s] = (v2){c[s].a1, c[s].a1}, a2[s] = (v2){c[s].a2, c[s].a2};
        s1[s] = (v2){za[2 * s], zb[2 * s]}, s2[s] = (v2){za[2 * s + 1], zb[2 * s + 1]};
    }
    for (size_t k = 0; k < n; k++, xa += stride, xb += stride) {
        v2 v = {*xa, *xb};
        RTQ_UNROLL
        for (size_t s = 0; s < ns; s++) {
            v2 y = b0[s] * v + s1[s];
            s1[s] = b1[s] * v - a1[s] * y + s2[s];
            s2[s] = b2[s] * v - a2[s] * y;
            v = y;
        }
        *xa = v[0];
        *xb = v[1];
    }
    for (size_t s = 0; s < ns; s++) {
        za[2 * s] = s1[s][0], za[2 * s + 1] = s2[s][0];
        zb[2 * s] = s1[s][1], zb[2 * s + 1] = s2[s][1];
    }
}

static void run_group2(const rtq_sos *c, double *za, double *zb, double *xa, double *xb,
                       size_t n, ptrdiff_t stride, size_t ns)
{
    switch (ns) {                       /* constant ns: unrolled */
    case 1: run_sections2(c, za, zb, xa, xb, n, stride, 1); break;
    case 2: run_sections2(c, za, zb, xa, xb, n, stride, 2); break;
    case 3: run_sections2(c, za, zb, xa, xb, n, stride, 3); break;
    default: run_sections2(c, za, zb, xa, xb, n, stride, GROUP); break;
    }
}

static void run2(const rtq_filter *f, double *za, double *zb, double *xa, double *xb,
                 size_t n, ptrdiff_t stride)
{
    for (size_t i = 0; i < f->nsec; i += GROUP) {
        size_t ns = f->nsec - i < GROUP ? f->nsec - i : GROUP;
        run_group2(&f->sec[i], za + 2 * i, zb + 2 * i, xa, xb, n, stride, ns);
    }
}
#else
static void run2(const rtq_filter *f, double *za, double *zb, double *xa, double *xb,
                 size_t n, ptrdiff_t stride)
{
    run(f, za, xa, n, stride);
    run(f, zb, xb, n, stride);
}
#endif

void rtq_filter_apply(const rtq_filter *f, rtq_filter_state *s,
                      double *x, size_t n, size_t stride)
{
    run(f, s->z, x, n, (ptrdiff_t)stride);
}

/* ------------------------------------------------------------ zero phase */

size_t rtq_filter_padlen(const rtq_filter *f)
{
    size_t first_order_b = 0, first_order_a = 0;
    for (size_t i = 0; i < f->nsec; i++) {
        first_order_b += f->sec[i].b2 == 0.0;
        first_order_a += f->sec[i].a2 == 0.0;
    }
    size_t m = first_order_b < first_order_a ? first_order_b : first_order_a;
    return 3 * (2 * f->nsec + 1 - m);
}

/* Odd extension about each end point (scipy.signal's odd_ext):
 * left[pad - k] = 2 x[0] - x[k], right[k - 1] = 2 x[n-1] - x[n-1-k], k = 1..pad. */
static void odd_extend(const double *x, size_t n, size_t stride, size_t pad,
                       double *left, double *right)
{
    double first = x[0], last = x[(n - 1) * stride];
    for (size_t k = 1; k <= pad; k++) {
        left[pad - k] = 2.0 * first - x[k * stride];
        right[k - 1] = 2.0 * last - x[(n - 1 - k) * stride];
    }
}

/* Forward then backward over the extended sequence left | x | right, without
 * copying x: the state carries over from one piece to the next. */
int rtq_filter_zero_phase(const rtq_filter *f, double *x, size_t n,
                          size_t stride, size_t padlen)
{
    if (n <= padlen || n < 2)
        return rtq_error(RTQ_EDATA, "signal of %zu samples is too short for zero-phase "
                         "filtering (needs more than %zu)", n, padlen);
    double *left = malloc((2 * padlen + 1) * sizeof *left), *right = left + padlen;
    rtq_filter_state *s = NULL;
    if (!left || rtq_filter_state_alloc(f, &s) != RTQ_SUCCESS) {
        free(left);
        rtq_filter_state_free(s);
        return rtq_error(RTQ_ENOMEM, "out of memory (zero-phase filter)");
    }
    ptrdiff_t st = (ptrdiff_t)stride;
    double *xlast = x + (n - 1) * stride;
    odd_extend(x, n, stride, padlen, left, right);
    /* forward, from the steady state of the first extended sample */
    rtq_filter_state_steady(f, s, padlen ? left[0] : x[0]);
    run(f, s->z, left, padlen, 1);
    run(f, s->z, x, n, st);
    run(f, s->z, right, padlen, 1);
    /* backward, from the steady state of the last forward output */
    rtq_filter_state_steady(f, s, padlen ? right[padlen - 1] : *xlast);
    if (padlen)
        run(f, s->z, right + padlen - 1, padlen, -1);
    run(f, s->z, xlast, n, -st);
    free(left);
    rtq_filter_state_free(s);
    return RTQ_SUCCESS;
}

/* rtq_filter_zero_phase of two contiguous signals, the pieces of each in
 * the same order, the record-long runs of both in one loop (run2). */
int rtq_filter_zero_phase2(const rtq_filter *f, double *x, double *y, size_t n,
                           size_t padlen)
{
    if (n <= padlen || n < 2)
        return rtq_error(RTQ_EDATA, "signal of %zu samples is too short for zero-phase "
                         "filtering (needs more than %zu)", n, padlen);
    double *pad = malloc(2 * (2 * padlen + 1) * sizeof *pad);
    double *lx = pad, *rx = pad + padlen, *ly = pad + 2 * padlen + 1, *ry = ly + padlen;
    rtq_filter_state *sx = NULL, *sy = NULL;
    if (!pad || rtq_filter_state_alloc(f, &sx) != RTQ_SUCCESS
        || rtq_filter_state_alloc(f, &sy) != RTQ_SUCCESS) {
        free(pad);
        rtq_filter_state_free(sx);
        rtq_filter_state_free(sy);
        return rtq_error(RTQ_ENOMEM, "out of memory (zero-phase filter)");
    }
    odd_extend(x, n, 1, padlen, lx, rx);
    odd_extend(y, n, 1, padlen, ly, ry);
    rtq_filter_state_steady(f, sx, padlen ? lx[0] : x[0]);
    rtq_filter_state_steady(f, sy, padlen ? ly[0] : y[0]);
    run(f, sx->z, lx, padlen, 1);
    run(f, sy->z, ly, padlen, 1);
    run2(f, sx->z, sy->z, x, y, n, 1);
    run(f, sx->z, rx, padlen, 1);
    run(f, sy->z, ry, padlen, 1);
    rtq_filter_state_steady(f, sx, padlen ? rx[padlen - 1] : x[n - 1]);
    rtq_filter_state_steady(f, sy, padlen ? ry[padlen - 1] : y[n - 1]);
    if (padlen) {
        run(f, sx->z, rx + padlen - 1, padlen, -1);
        run(f, sy->z, ry + padlen - 1, padlen, -1);
    }
    run2(f, sx->z, sy->z, x + n - 1, y + n - 1, n, -1);
    free(pad);
    rtq_filter_state_free(sx);
    rtq_filter_state_free(sy);
    return RTQ_SUCCESS;
}

/* ------------------------------------------------------------ brick wall */

int rtq_filter_brickwall(double *x, size_t n, size_t stride, double f1, double f2)
{
    if (n < 2)
        return rtq_error(RTQ_EDATA, "brick-wall filter needs at least 2 samples");
    if (!(f1 >= 0.0 && f2 > f1))
        return rtq_error(RTQ_EINVAL, "brick-wall band %g:%g: need 0 <= f1 < f2", f1, f2);
    size_t nc = n / 2 + 1;
    double *buf = fftw_malloc(n * sizeof *buf);
    fftw_complex *spec = fftw_malloc(nc * sizeof *spec);
    fftw_plan fwd = NULL, inv = NULL;
    if (buf && spec) {
        fwd = fftw_plan_dft_r2c_1d((int)n, buf, spec, FFTW_ESTIMATE);
        inv = fftw_plan_dft_c2r_1d((int)n, spec, buf, FFTW_ESTIMATE);
    }
    if (!fwd || !inv) {
        if (fwd) fftw_destroy_plan(fwd);
        if (inv) fftw_destroy_plan(inv);
        fftw_free(buf);
        fftw_free(spec);
        return rtq_error(RTQ_ENOMEM, "out of memory (brick-wall filter, %zu samples)", n);
    }
    for (size_t i = 0; i < n; i++)
        buf[i] = x[i * stride];
    fftw_execute(fwd);
    /* bin k holds normalised frequency k/n; edges within 1e-12 are kept */
    double tol = 1e-12;
    for (size_t k = 0; k < nc; k++) {
        double fk = (double)k / (double)n;
        if (fk < f1 - tol || fk > f2 + tol)
            spec[k] = 0.0;   /* fftw_complex is double complex: complex.h first */
    }
    fftw_execute(inv);                 /* unnormalised: divide by n */
    for (size_t i = 0; i < n; i++)
        x[i * stride] = buf[i] / (double)n;
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(inv);
    fftw_free(buf);
    fftw_free(spec);
    return RTQ_SUCCESS;
}

/* ------------------------------------------------------------ grid check */

void rtq_filter_grid_init(rtq_filter_grid *g, double dx, const char *name)
{
    g->x0 = 0.0;
    g->dx = dx > 0.0 ? dx : 0.0;
    g->n = 0;
    g->exact = 1;
    g->name = name ? name : "stdin";
}

typedef double grid_v2d __attribute__((vector_size(16)));
typedef long long grid_v2m __attribute__((vector_size(16)));

/* The row numbers are far below 2^63: converted as signed, one instruction
 * on x86-64 (an unsigned 64-bit conversion is a branchy sequence there), the
 * same double. */
static double grid_expect(const rtq_filter_grid *g, size_t i)
{
    return g->x0 + (double)(int64_t)i * g->dx;
}

double rtq_filter_grid_x(const rtq_filter_grid *g, size_t i)
{
    return i == 0 ? g->x0 : grid_expect(g, i);
}

void rtq_filter_grid_fill(const rtq_filter_grid *g, size_t first, size_t n, double *x,
                          size_t stride)
{
    size_t i = 0;
    if (first == 0 && n > 0)
        x[i++ * stride] = g->x0;
    /* grid_expect's values; the row numbers count in doubles, exactly
     * (< 2^53), two a step so that no sum waits on the previous one */
    double k = (double)(int64_t)(first + i);
    const grid_v2d x0 = {g->x0, g->x0}, dx = {g->dx, g->dx}, two = {2.0, 2.0};
    grid_v2d kv = {k, k + 1.0};
    for (; i + 2 <= n; i += 2, kv += two) {
        grid_v2d e = x0 + kv * dx;
        x[i * stride] = e[0];
        x[(i + 1) * stride] = e[1];
    }
    if (i < n)
        x[i * stride] = grid_expect(g, first + i);
}

/* x is the expected value bit for bit. */
static int same_bits(double x, double expect)
{
    uint64_t a, b;
    memcpy(&a, &x, sizeof a);
    memcpy(&b, &expect, sizeof b);
    return a == b;
}

/* The tests of rtq_filter_grid_check on rows whose x0 and dx are known,
 * two rows a step (GCC vector extensions: SSE2 on x86-64), no branch per
 * row: *ok when every row is within the tolerance, *exact when every x is
 * the expected value bit for bit. The row numbers count in a vector of
 * doubles (integers far below 2^53: exact), so expect is grid_expect's. */
static void grid_scan(const rtq_filter_grid *g, const double *rows, size_t nrows,
                      size_t ncols, int *ok, int *exact)
{
    const grid_v2d x0 = {g->x0, g->x0}, dx = {g->dx, g->dx}, two = {2.0, 2.0};
    const grid_v2d tol = {1e-6 * g->dx, 1e-6 * g->dx};
    const grid_v2m abs_mask = {INT64_MAX, INT64_MAX}, sign_mask = ~abs_mask;
    double k = (double)(int64_t)g->n;
    grid_v2d kv = {k, k + 1.0};
    grid_v2m in = {-1, -1}, equal = {-1, -1}, signs = {0, 0};
    size_t r = 0;
    for (; r + 2 <= nrows; r += 2) {
        grid_v2d x = {rows[r * ncols], rows[(r + 1) * ncols]};
        grid_v2d e = x0 + kv * dx;
        grid_v2d d = (grid_v2d)((grid_v2m)(x - e) & abs_mask);
        in &= d <= tol;                            /* false for NaN */
        /* the same bits: equal as numbers (not NaN) with the same sign
         * (+0 == -0); no 64-bit integer compare, which SSE2 lacks */
        equal &= x == e;
        signs |= ((grid_v2m)x ^ (grid_v2m)e) & sign_mask;
        kv += two;
    }
    int all_in = (in[0] & in[1]) != 0;
    int all_same = (equal[0] & equal[1]) != 0 && (signs[0] | signs[1]) == 0;
    for (; r < nrows; r++) {
        double x = rows[r * ncols], e = grid_expect(g, g->n + r);
        all_in &= fabs(x - e) <= 1e-6 * g->dx;
        all_same &= same_bits(x, e);
    }
    *ok = all_in;
    *exact = all_same;
}

int rtq_filter_grid_check(rtq_filter_grid *g, const double *rows, size_t nrows,
                          size_t ncols)
{
    if (g->n >= 2 || (g->n == 1 && g->dx != 0.0)) {
        /* dx known: the same tests without a branch per row; the loop
         * below runs only to name a bad row */
        int ok, exact;
        grid_scan(g, rows, nrows, ncols, &ok, &exact);
        if (ok) {
            g->n += nrows;
            g->exact &= exact;
            return RTQ_SUCCESS;
        }
    }
    for (size_t r = 0; r < nrows; r++, g->n++) {
        double x = rows[r * ncols];
        if (g->n == 0) {
            g->x0 = x;
            continue;
        }
        if (g->n == 1 && g->dx == 0.0)
            g->dx = x - g->x0;
        double expect = grid_expect(g, g->n);
        if (!(fabs(x - expect) <= 1e-6 * g->dx))
            return rtq_error(RTQ_EDATA, "x not uniform: %.17g where %.17g was expected "
                             "for dx %.17g (%s, row %zu)", x, expect, g->dx, g->name,
                             g->n + 1);
        g->exact &= same_bits(x, expect);
    }
    return RTQ_SUCCESS;
}
