/* rtq_schur.c — real Schur form and shifted quasi-triangular solves
 * (rtq_schur.h). */
#include <complex.h>
#include "rtq_schur.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "rtq_error.h"

void rtq_schur_free(rtq_schur *s)
{
    if (!s)
        return;
    free(s->T);
    free(s->Z);
    free(s->d);
    free(s);
}

int rtq_schur_alloc(size_t n, const double *A, rtq_schur **out)
{
    *out = NULL;
    if (n == 0)
        return rtq_error(RTQ_EINVAL, "Schur form of an empty matrix");
    for (size_t i = 0; i < n * n; i++)
        if (!isfinite(A[i]))
            return rtq_error(RTQ_ENUMERIC, "state matrix is not finite (entry %zu)", i);
    rtq_schur *s = calloc(1, sizeof *s);
    if (!s || !(s->T = malloc(n * n * sizeof *s->T)) || !(s->Z = malloc(n * n * sizeof *s->Z))
        || !(s->d = malloc(n * sizeof *s->d))) {
        rtq_schur_free(s);
        return rtq_error(RTQ_ENOMEM, "out of memory");
    }
    s->n = n;
    for (size_t r = 0; r < n; r++)
        for (size_t c = 0; c < n; c++)
            s->T[c * n + r] = A[r * n + c];
    lapack_int N = (lapack_int)n, ilo, ihi, sdim;
    /* Scaling only (no permutation), so that D is diagonal and Z stays
     * orthogonal: the state matrix of a vehicle mixes displacements and
     * velocities, whose rows differ by the square of the highest natural
     * frequency; balancing lowers the norm the QR's backward error is
     * relative to (dgebal: Parlett and Reinsch's scaling). */
    lapack_int info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', N, s->T, N, &ilo, &ihi, s->d);
    double *wr = malloc(2 * n * sizeof *wr);
    if (info == 0 && !wr)
        info = -1000;
    if (info == 0)
        info = LAPACKE_dgees(LAPACK_COL_MAJOR, 'V', 'N', NULL, N, s->T, N, &sdim, wr, wr + n,
                             s->Z, N);
    free(wr);
    if (info != 0) {
        rtq_schur_free(s);
        if (info == -1000 || info == LAPACK_WORK_MEMORY_ERROR)
            return rtq_error(RTQ_ENOMEM, "out of memory");
        return rtq_error(RTQ_ENUMERIC, "Schur form did not converge (dgees info %d)",
                         (int)info);
    }
    *out = s;
    return RTQ_SUCCESS;
}

/* The kernels below are written once for L lanes (always inlined, so
 * that L is a constant in each caller: L = 1 is the interleaved complex
 * vector, L = RTQ_SCHUR_LANES the lane layout of rtq_schur.h) and compiled
 * twice, for the build's baseline and for AVX2, chosen when the program
 * loads (target_clones, as rtq_modal_hqr.c). Both copies do the same
 * element-wise multiplies and adds in the same order: no FMA target, and
 * ISO C mode (-std=c17) contracts nothing, so the bits do not depend on
 * the CPU (test_schur compares the lanes with the one-vector solve,
 * test_schur_clones the dispatched copy with a baseline-only one). */
#ifndef RTQ_SCHUR_CLONES           /* test_schur_clones.c: a baseline-only copy */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define RTQ_SCHUR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RTQ_SCHUR_CLONES
#endif
#endif
#define INLINE static inline __attribute__((always_inline))
#define L_MAX RTQ_SCHUR_LANES

/* The real or the imaginary parts of one element of a lane vector, the
 * L = 4 lanes together: GCC's vector extension, element-wise operations
 * (the same multiplies and adds as the scalar loops, lane by lane), one
 * AVX register or two SSE2 ones; may_alias and aligned(8) to load and
 * store it from double arrays. */
typedef double lanes4 __attribute__((vector_size(4 * sizeof(double)), aligned(8), may_alias));
#define PART(a, k, h) (*(lanes4 *)((a) + 2 * L_MAX * (k) + L_MAX * (h)))
#define CPART(a, k, h) (*(const lanes4 *)((a) + 2 * L_MAX * (k) + L_MAX * (h)))
_Static_assert(L_MAX == 4, "a lanes4 holds the real or imaginary parts of the lanes");

/* y[k] += t[k] x, x the 2 L parts of one element */
INLINE void axpy_l(size_t L, size_t m, const double *restrict t, const double *restrict x,
                   double *restrict y)
{
    if (L == L_MAX) {
        lanes4 xr = CPART(x, 0, 0), xi = CPART(x, 0, 1);
        for (size_t k = 0; k < m; k++) {
            PART(y, k, 0) += t[k] * xr;
            PART(y, k, 1) += t[k] * xi;
        }
        return;
    }
    for (size_t k = 0; k < m; k++)
        for (size_t p = 0; p < 2 * L; p++)
            y[2 * L * k + p] += t[k] * x[p];
}

/* y[k] += t[k] x + u[k] z: both columns of a 2 x 2 block in one pass */
INLINE void axpy2_l(size_t L, size_t m, const double *restrict t, const double *restrict x,
                    const double *restrict u, const double *restrict z, double *restrict y)
{
    if (L == L_MAX) {
        lanes4 xr = CPART(x, 0, 0), xi = CPART(x, 0, 1);
        lanes4 zr = CPART(z, 0, 0), zi = CPART(z, 0, 1);
        for (size_t k = 0; k < m; k++) {
            PART(y, k, 0) += t[k] * xr + u[k] * zr;
            PART(y, k, 1) += t[k] * xi + u[k] * zi;
        }
        return;
    }
    for (size_t k = 0; k < m; k++)
        for (size_t p = 0; p < 2 * L; p++)
            y[2 * L * k + p] += t[k] * x[p] + u[k] * z[p];
}

INLINE void dot_l(size_t L, size_t m, const double *restrict t, const double *restrict y,
                  double *restrict x)
{
    if (L == L_MAX) {
        lanes4 sr = {0}, si = {0};
        for (size_t k = 0; k < m; k++) {
            sr += t[k] * CPART(y, k, 0);
            si += t[k] * CPART(y, k, 1);
        }
        PART(x, 0, 0) = sr, PART(x, 0, 1) = si;
        return;
    }
    double s[2 * L_MAX] = {0};
    for (size_t k = 0; k < m; k++)
        for (size_t p = 0; p < 2 * L; p++)
            s[p] += t[k] * y[2 * L * k + p];
    for (size_t p = 0; p < 2 * L; p++)
        x[p] = s[p];
}

/* (zr + i zi) / (ar + i ai) by the textbook formula: the operands are
 * moderate here (|a| is at least the distance of the shift from the
 * nearest eigenvalue, and below 1e150), so C's overflow-guarded division
 * (__divdc3) is not needed. */
INLINE void divide(double zr, double zi, double ar, double ai, double *xr, double *xi)
{
    double q = 1.0 / (ar * ar + ai * ai);
    *xr = (zr * ar + zi * ai) * q;
    *xi = (zi * ar - zr * ai) * q;
}

/* The first lane (+ 1) whose pivot re + i im is exactly 0, or 0 if none. */
INLINE size_t singular_lane(size_t L, const double *re, const double *im)
{
    for (size_t p = 0; p < L; p++)
        if (re[p] == 0 && im[p] == 0)
            return p + 1;
    return 0;
}

/* A solved diagonal block of T: rows lo .. lo + size - 1 (size 1, or 2
 * for a complex pole pair), its unknowns x (and z, the second), 2 L parts
 * each. */
typedef struct {
    size_t lo, size;
    double x[2 * L_MAX], z[2 * L_MAX];
} block;

/* Row j alone (a 1 x 1 block): c_j / (shift - T_jj). Returns the first
 * singular lane + 1, or 0. The lane loops have no branch, so that they
 * vectorise. */
INLINE size_t solve_row(size_t L, const rtq_schur *s, block *bk, const double *sr,
                        const double *si, double *y)
{
    size_t n = s->n, j = bk->lo;
    const double *T = s->T;
    double *c = y + 2 * L * j, ar[L_MAX];
    for (size_t p = 0; p < L; p++) {
        ar[p] = sr[p] - T[j * n + j];
        divide(c[p], c[L + p], ar[p], si[p], &bk->x[p], &bk->x[L + p]);
    }
    for (size_t p = 0; p < 2 * L; p++)
        c[p] = bk->x[p];
    return singular_lane(L, ar, si);
}

/* Rows i and j = i + 1 (a 2 x 2 block of a complex pole pair) by Cramer's
 * rule, which is forward stable for order 2 (N. J. Higham, Accuracy and
 * Stability of Numerical Algorithms, 2nd ed., SIAM 2002, §1.10.1):
 * [a b; e d] = shift I - [T_ii T_ij; T_ji T_jj]. */
INLINE size_t solve_pair(size_t L, const rtq_schur *s, block *bk, const double *sr,
                         const double *si, double *y)
{
    size_t n = s->n, i = bk->lo, j = i + 1;
    const double *T = s->T;
    double *ci = y + 2 * L * i, *cj = y + 2 * L * j, *xi = bk->x, *xj = bk->z;
    double detr[L_MAX], deti[L_MAX];
    double b = -T[j * n + i], e = -T[i * n + j], tii = T[i * n + i], tjj = T[j * n + j];
    for (size_t p = 0; p < L; p++) {
        double ar = sr[p] - tii, ai = si[p], dr = sr[p] - tjj, di = si[p];
        detr[p] = (ar * dr - ai * di) - b * e, deti[p] = ar * di + ai * dr;
        double cir = ci[p], cii = ci[L + p], cjr = cj[p], cji = cj[L + p];
        divide((dr * cir - di * cii) - b * cjr, (dr * cii + di * cir) - b * cji, detr[p],
               deti[p], &xi[p], &xi[L + p]);
        divide((ar * cjr - ai * cji) - e * cir, (ar * cji + ai * cjr) - e * cii, detr[p],
               deti[p], &xj[p], &xj[L + p]);
    }
    for (size_t p = 0; p < 2 * L; p++)
        ci[p] = xi[p], cj[p] = xj[p];
    return singular_lane(L, detr, deti);
}

/* The solved unknowns move to the right-hand side of rows [r0, r1) with
 * +T ((shift I - T) has -T off the diagonal). */
INLINE void add_block(size_t L, const rtq_schur *s, const block *bk, size_t r0, size_t r1,
                      double *y)
{
    const double *t = s->T + bk->lo * s->n + r0;
    if (bk->size == 2)
        axpy2_l(L, r1 - r0, t, bk->x, t + s->n, bk->z, y + 2 * L * r0);
    else
        axpy_l(L, r1 - r0, t, bk->x, y + 2 * L * r0);
}

/* y[k] += (block a's terms), then y[k] += (block b's terms), for k < m,
 * in one pass over y: the additions of add_block(a) then add_block(b) in
 * their order, with half the loads and stores of y. sa, sb: the blocks'
 * sizes, constants in each call (fused_pass). */
INLINE void fused_l(size_t L, size_t m, size_t sa, size_t sb, const double *restrict ta,
                    const double *restrict ua, const double *restrict xa,
                    const double *restrict za, const double *restrict tb,
                    const double *restrict ub, const double *restrict xb,
                    const double *restrict zb, double *restrict y)
{
    if (L == L_MAX) {
        lanes4 axr = CPART(xa, 0, 0), axi = CPART(xa, 0, 1);
        lanes4 azr = CPART(za, 0, 0), azi = CPART(za, 0, 1);
        lanes4 bxr = CPART(xb, 0, 0), bxi = CPART(xb, 0, 1);
        lanes4 bzr = CPART(zb, 0, 0), bzi = CPART(zb, 0, 1);
        for (size_t k = 0; k < m; k++) {
            lanes4 r = PART(y, k, 0), i = PART(y, k, 1);
            if (sa == 2)
                r += ta[k] * axr + ua[k] * azr, i += ta[k] * axi + ua[k] * azi;
            else
                r += ta[k] * axr, i += ta[k] * axi;
            if (sb == 2)
                r += tb[k] * bxr + ub[k] * bzr, i += tb[k] * bxi + ub[k] * bzi;
            else
                r += tb[k] * bxr, i += tb[k] * bxi;
            PART(y, k, 0) = r, PART(y, k, 1) = i;
        }
        return;
    }
    for (size_t k = 0; k < m; k++)
        for (size_t p = 0; p < 2 * L; p++) {
            double v = y[2 * L * k + p];
            if (sa == 2)
                v += ta[k] * xa[p] + ua[k] * za[p];
            else
                v += ta[k] * xa[p];
            if (sb == 2)
                v += tb[k] * xb[p] + ub[k] * zb[p];
            else
                v += tb[k] * xb[p];
            y[2 * L * k + p] = v;
        }
}

/* add_block(a) then add_block(b) on rows [0, m) (fused_l) */
INLINE void fused_pass(size_t L, const rtq_schur *s, const block *a, const block *b,
                       size_t m, double *y)
{
    size_t n = s->n;
    const double *ta = s->T + a->lo * n, *tb = s->T + b->lo * n;
#define FUSED(SA, SB) fused_l(L, m, SA, SB, ta, ta + n, a->x, a->z, tb, tb + n, b->x, b->z, y)
    if (a->size == 2 && b->size == 2)
        FUSED(2, 2);
    else if (a->size == 2)
        FUSED(2, 1);
    else if (b->size == 2)
        FUSED(1, 2);
    else
        FUSED(1, 1);
#undef FUSED
}

/* Back substitution from the last row up, a diagonal block at a time;
 * the updates of two consecutive blocks on the rows above them share one
 * pass (the first block's update reaches the second block's rows first,
 * alone). *row is the first row (from the bottom) where a lane was
 * singular, *lane that lane + 1 (0: none). */
INLINE void solve_l(size_t L, const rtq_schur *s, const double *sr, const double *si,
                    double *y, size_t *row, size_t *lane)
{
    size_t n = s->n, k = n;
    block two[2], *pending = NULL;
    *lane = 0;
    while (k > 0) {
        block *bk = pending == &two[0] ? &two[1] : &two[0];
        size_t j = k - 1;
        bk->size = j > 0 && s->T[(j - 1) * n + j] != 0 ? 2 : 1;
        bk->lo = k - bk->size;
        if (pending)
            add_block(L, s, pending, bk->lo, k, y);
        size_t bad = bk->size == 2 ? solve_pair(L, s, bk, sr, si, y)
                                   : solve_row(L, s, bk, sr, si, y);
        if (bad && !*lane)
            *row = j, *lane = bad;
        if (pending)
            fused_pass(L, s, pending, bk, bk->lo, y), pending = NULL;
        else
            pending = bk;
        k = bk->lo;
    }
}

RTQ_SCHUR_CLONES
void rtq_schur_axpy(size_t m, const double *restrict t, double complex x,
                    double complex *restrict c)
{
    double p[2] = {creal(x), cimag(x)};     /* C17 6.2.5: re, im pairs */
    axpy_l(1, m, t, p, (double *)c);
}

RTQ_SCHUR_CLONES
double complex rtq_schur_dot(size_t m, const double *restrict t,
                             const double complex *restrict y)
{
    double x[2];
    dot_l(1, m, t, (const double *)y, x);
    return CMPLX(x[0], x[1]);
}

RTQ_SCHUR_CLONES
void rtq_schur_axpy_lanes(size_t m, const double *restrict t, const double *restrict x,
                          double *restrict y)
{
    axpy_l(RTQ_SCHUR_LANES, m, t, x, y);
}

RTQ_SCHUR_CLONES
void rtq_schur_axpy_rows_lanes(size_t m, size_t nr, const double *const *t,
                               const double *const *x, double *restrict y)
{
    size_t r = 0;
    for (; r + 1 < nr; r += 2)      /* two rows per pass: fused_l's sequential adds */
        fused_l(L_MAX, m, 1, 1, t[r], NULL, x[r], x[r], t[r + 1], NULL, x[r + 1], x[r + 1],
                y);
    if (r < nr)
        axpy_l(L_MAX, m, t[r], x[r], y);
}

RTQ_SCHUR_CLONES
void rtq_schur_dot_lanes(size_t m, const double *restrict t, const double *restrict y,
                         double *restrict x)
{
    dot_l(RTQ_SCHUR_LANES, m, t, y, x);
}

RTQ_SCHUR_CLONES
int rtq_schur_shifted_solve(const rtq_schur *s, double complex shift, double complex *c)
{
    double sr = creal(shift), si = cimag(shift);
    size_t row = 0, lane;
    solve_l(1, s, &sr, &si, (double *)c, &row, &lane);
    if (lane)
        return rtq_error(RTQ_ENUMERIC, "shifted Schur form is singular at %g%+gi (row %zu)",
                         sr, si, row);
    return RTQ_SUCCESS;
}

RTQ_SCHUR_CLONES
int rtq_schur_shifted_solve_lanes(const rtq_schur *s, const double *shift_re,
                                  const double *shift_im, double *y)
{
    size_t row = 0, lane;
    solve_l(RTQ_SCHUR_LANES, s, shift_re, shift_im, y, &row, &lane);
    if (lane)
        return rtq_error(RTQ_ENUMERIC, "shifted Schur form is singular at %g%+gi (row %zu)",
                         shift_re[lane - 1], shift_im[lane - 1], row);
    return RTQ_SUCCESS;
}
