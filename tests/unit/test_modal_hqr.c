/* test_modal_hqr.c — the eigenvalue kernel of the root locus
 * (rtq_modal_hqr.h): balancing is exact, the Hessenberg reduction is
 * LAPACK's dgehrd's to rounding, and the double-shift QR gives the
 * eigenvalues LAPACK's dgeev gives, on random, graded, defective and
 * cycling matrices (the cyclic shift needs the exceptional shifts). */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_modal_hqr.h"
#include "rtq_test.h"

#define NMAX 80

static unsigned long long rng_state = 88172645463325252ULL;

static double uniform(void)           /* xorshift64, in (-1, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return 2.0 * ((double)(rng_state >> 11) / 9007199254740992.0) - 1.0;
}

/* Sort eigenvalues by real part, then imaginary part. */
static void sort_eigs(double complex *z, size_t n)
{
    for (size_t i = 1; i < n; i++) {
        double complex t = z[i];
        size_t j = i;
        for (; j > 0 && (creal(z[j - 1]) > creal(t) ||
                         (creal(z[j - 1]) == creal(t) && cimag(z[j - 1]) > cimag(t)));
             j--)
            z[j] = z[j - 1];
        z[j] = t;
    }
}

/* Largest distance between the eigenvalues of A (n x n, column-major) by
 * balance + rtq_hqr_hessenberg + rtq_hqr_eigenvalues and by dgeev, over max |lambda|;
 * -1 if the QR iteration failed. Pairs are matched greedily (the nearest
 * unused one), which is exact for distinct eigenvalues. */
static double compare(const double *A, size_t n)
{
    static double H[NMAX * NMAX], L[NMAX * NMAX], work[3 * NMAX], wr[NMAX], wi[NMAX], lr[NMAX],
        li[NMAX];
    static double complex mine[NMAX], ref[NMAX];
    static int used[NMAX];
    lapack_int m = (lapack_int)n;
    memcpy(H, A, n * n * sizeof *A);
    memcpy(L, A, n * n * sizeof *A);
    rtq_hqr_balance(H, n);
    rtq_hqr_hessenberg(H, n, work);
    if (rtq_hqr_eigenvalues(H, n, wr, wi, work) != 0)
        return -1;
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', m, L, m, lr, li, NULL, 1, NULL, 1) != 0)
        return -1;
    double big = 0, worst = 0;
    for (size_t i = 0; i < n; i++) {
        mine[i] = wr[i] + I * wi[i];
        ref[i] = lr[i] + I * li[i];
        big = fmax(big, cabs(ref[i]));
        used[i] = 0;
    }
    for (size_t i = 0; i < n; i++) {          /* conjugate pairs adjacent, + first */
        if (wi[i] > 0 && !(i + 1 < n && wi[i + 1] == -wi[i] && wr[i + 1] == wr[i]))
            return -1;
        if (wi[i] < 0 && !(i > 0 && wi[i - 1] == -wi[i]))
            return -1;
    }
    sort_eigs(mine, n);
    sort_eigs(ref, n);
    for (size_t i = 0; i < n; i++) {
        size_t best = 0;
        double d = INFINITY;
        for (size_t j = 0; j < n; j++)
            if (!used[j] && cabs(mine[i] - ref[j]) < d)
                d = cabs(mine[i] - ref[j]), best = j;
        used[best] = 1;
        worst = fmax(worst, d);
    }
    return big > 0 ? worst / big : worst;
}

static void test_random(void)
{
    static double A[NMAX * NMAX];
    const size_t sizes[] = {1, 2, 3, 4, 5, 7, 12, 30, 60, 80};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++) {
        size_t n = sizes[s];
        double worst = 0;
        for (int rep = 0; rep < 5; rep++) {
            for (size_t i = 0; i < n * n; i++)
                A[i] = uniform();
            double d = compare(A, n);
            worst = d < 0 ? INFINITY : fmax(worst, d);
        }
        char what[80];
        snprintf(what, sizeof what, "random %zu x %zu: eigenvalues = dgeev's", n, n);
        rtq_test_abs(worst, 0, 1e-12, what);
    }
}

/* A state matrix with the vehicle's spread of scales: q' = v,
 * v' = -K q - C v with stiffnesses 1e2 .. 1e8 (what balancing is for). */
static void test_graded(void)
{
    static double A[NMAX * NMAX];
    size_t m = 20, n = 2 * m;
    memset(A, 0, sizeof A);
    for (size_t r = 0; r < m; r++) {
        A[(m + r) * n + r] = 1.0;                                  /* A(r, m + r) */
        double scale = pow(10.0, 2.0 + 6.0 * (double)r / (double)(m - 1));
        for (size_t c = 0; c < m; c++) {
            double k = (r == c ? 3.0 : uniform()) * scale;
            A[c * n + m + r] = -k;                                 /* A(m + r, c) */
            A[(m + c) * n + m + r] = -1e-2 * fabs(uniform()) * sqrt(scale);
        }
    }
    rtq_test_abs(compare(A, n), 0, 1e-11, "graded state matrix: eigenvalues = dgeev's");
}

static void test_special(void)
{
    double A[NMAX * NMAX];
    /* cyclic shift: eigenvalues the cube roots of 1; Wilkinson shifts stall
     * on it, the exceptional shifts break the cycle */
    size_t n = 5;
    memset(A, 0, sizeof A);
    for (size_t i = 0; i < n; i++)
        A[i * n + (i + 1) % n] = 1.0;
    rtq_test_abs(compare(A, n), 0, 1e-12, "cyclic shift 5 x 5: fifth roots of 1");
    /* zero matrix and a Jordan block (defective: eigenvalue 2, 4 times;
     * perturbation theory allows eps^(1/4) ~ 1e-4) */
    memset(A, 0, sizeof A);
    rtq_test_abs(compare(A, 6), 0, 0, "zero matrix: all eigenvalues 0");
    n = 4;
    memset(A, 0, sizeof A);
    for (size_t i = 0; i < n; i++) {
        A[i * n + i] = 2.0;
        if (i + 1 < n)
            A[(i + 1) * n + i] = 1.0;
    }
    rtq_test_abs(compare(A, n), 0, 1e-3, "Jordan block: eigenvalue 2 (defective)");
    /* 2 x 2 closed forms: complex pair and real roots */
    double R[4] = {1, -5, 2, 1}, H[4], wr[2], wi[2], W[6];         /* [1 2; -5 1] */
    memcpy(H, R, sizeof R);
    rtq_test_int(rtq_hqr_eigenvalues(H, 2, wr, wi, W), 0, "2 x 2 converges");
    rtq_test_rel(wr[0], 1.0, 1e-15, "2 x 2 complex: Re = 1");
    rtq_test_rel(wi[0], sqrt(10.0), 1e-15, "2 x 2 complex: Im = +sqrt(10) first");
    rtq_test_rel(wi[1], -sqrt(10.0), 1e-15, "2 x 2 complex: then -sqrt(10)");
    double S[4] = {4, 1, 2, 3};                               /* [4 2; 1 3]: 5 and 2 */
    memcpy(H, S, sizeof S);
    rtq_hqr_eigenvalues(H, 2, wr, wi, W);
    rtq_test_rel(fmax(wr[0], wr[1]), 5.0, 1e-15, "2 x 2 real: 5");
    rtq_test_rel(fmin(wr[0], wr[1]), 2.0, 1e-15, "2 x 2 real: 2");
    rtq_test_true(wi[0] == 0 && wi[1] == 0, "2 x 2 real: no imaginary parts");
}

/* rtq_hqr_hessenberg against LAPACK's dgehrd: the same reflectors (dlarfg's
 * sign convention), so the same Hessenberg matrix to rounding, relative to
 * max |A|; the entries below the subdiagonal are not part of the result. */
static void test_hessenberg(void)
{
    static double A[NMAX * NMAX], H[NMAX * NMAX], L[NMAX * NMAX], work[NMAX], tau[NMAX];
    const size_t sizes[] = {1, 2, 3, 4, 5, 9, 31, 60, 80};
    double worst = 0;
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++) {
        size_t n = sizes[s];
        lapack_int m = (lapack_int)n;
        double big = 0;
        for (size_t i = 0; i < n * n; i++)
            A[i] = uniform() * pow(10.0, 3.0 * uniform()), big = fmax(big, fabs(A[i]));
        memcpy(H, A, n * n * sizeof *A);
        memcpy(L, A, n * n * sizeof *A);
        rtq_hqr_hessenberg(H, n, work);
        if (n > 0 && LAPACKE_dgehrd(LAPACK_COL_MAJOR, m, 1, m, L, m, tau) != 0)
            worst = INFINITY;
        for (size_t c = 0; c < n; c++)
            for (size_t r = 0; r <= c + 1 && r < n; r++)
                worst = fmax(worst, fabs(H[c * n + r] - L[c * n + r]) / big);
    }
    rtq_test_abs(worst, 0, 1e-13, "Hessenberg form = dgehrd's, 1 .. 80 states");
    /* a column already reduced (zero below the subdiagonal) is skipped:
     * an upper triangular matrix comes back unchanged, bit for bit */
    size_t n = 6;
    for (size_t c = 0; c < n; c++)
        for (size_t r = 0; r < n; r++)
            A[c * n + r] = r <= c ? uniform() : 0;
    memcpy(H, A, n * n * sizeof *A);
    rtq_hqr_hessenberg(H, n, work);
    rtq_test_true(memcmp(H, A, n * n * sizeof *A) == 0, "Hessenberg of a triangular matrix: "
                  "unchanged");
    /* entries near the limits of the range: scaled 2-norm, finite result */
    for (size_t i = 0; i < n * n; i++)
        A[i] = uniform() * 0x1p600;
    rtq_hqr_hessenberg(A, n, work);
    int finite = 1;
    for (size_t c = 0; c < n; c++)
        for (size_t r = 0; r <= c + 1 && r < n; r++)
            finite &= isfinite(A[c * n + r]);
    rtq_test_true(finite, "Hessenberg of entries ~2^600: finite (scaled norms)");
}

/* Balancing scales by powers of 2: the diagonal stays bit for bit, and
 * each off-diagonal entry changes by a power of 2 only. */
static void test_balance(void)
{
    /* A = D^-1 P D, P = [1 2 3; 4 5 6; 7 8 10], D = diag(1, 1e4, 1e-4):
     * well scaled but for D, which balancing should undo (nearly) */
    const double P[9] = {1, 4, 7, 2, 5, 8, 3, 6, 10}, d[3] = {1, 1e4, 1e-4};
    double A[9], B[9];
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < 3; r++)
            A[c * 3 + r] = P[c * 3 + r] * d[c] / d[r];
    memcpy(B, A, sizeof A);
    rtq_hqr_balance(B, 3);
    int exact = 1;
    for (int i = 0; i < 9; i++) {
        int e;
        double m = frexp(B[i] / A[i], &e);
        exact &= m == 0.5;
    }
    rtq_test_true(exact, "balance: every entry scaled by a power of 2");
    rtq_test_true(B[0] == A[0] && B[4] == A[4] && B[8] == A[8], "balance: diagonal unchanged");
    /* the sum of off-diagonal row and column 1-norms, what the iteration
     * decreases [Parlett & Reinsch 1969] */
    double before = 0, after = 0;
    for (int i = 0; i < 9; i++)
        if (i % 4)
            before += 2 * fabs(A[i]), after += 2 * fabs(B[i]);
    rtq_test_true(after < 0.01 * before, "balance: off-diagonal norms reduced 100-fold");
}

/* The scans: max |a| at every position mod 4 and past the last group of
 * four, NaN and infinities refused; the pattern kept and compared. */
static void test_scans(void)
{
    double a[11], amax = -1;
    unsigned char pat[11] = {0};
    int ok = 1;
    for (size_t at = 0; at < 11; at++) {
        for (size_t i = 0; i < 11; i++)
            a[i] = (double)i * 0.25 - 1.0;             /* |a| <= 1.5 */
        a[at] = -7;
        ok &= rtq_hqr_max_abs(a, 11, &amax) == 1 && amax == 7;
    }
    rtq_test_true(ok, "max |a|: found at every position");
    a[10] = INFINITY;
    rtq_test_int(rtq_hqr_max_abs(a, 11, &amax), 0, "max |a|: infinity refused");
    a[10] = 0, a[5] = NAN;
    rtq_test_int(rtq_hqr_max_abs(a, 11, &amax), 0, "max |a|: NaN refused");
    a[5] = 0;
    rtq_test_int(rtq_hqr_pattern(a, 11, pat), 0, "pattern: new");
    rtq_test_int(rtq_hqr_pattern(a, 11, pat), 1, "pattern: the same again");
    rtq_test_true(pat[5] == 0 && pat[10] == 0 && pat[0] == 1, "pattern: a_i != 0");
    a[5] = 1e-300;
    rtq_test_int(rtq_hqr_pattern(a, 11, pat), 0, "pattern: one entry no longer 0");
}

/* The reduction is dgehrd's (the same reflectors, dlarfg's sign choice):
 * the Hessenberg matrices agree to rounding, entries below the subdiagonal
 * are 0, and a matrix already Hessenberg (or of order <= 2) is unchanged. */
static void test_hessenberg_form(void)
{
    static double A[NMAX * NMAX], H[NMAX * NMAX], R[NMAX * NMAX], tau[NMAX], work[NMAX];
    const size_t sizes[] = {1, 2, 3, 5, 17, 60, 80};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++) {
        size_t n = sizes[s];
        lapack_int m = (lapack_int)n;
        double big = 0, worst = 0, below = 0;
        for (size_t i = 0; i < n * n; i++)
            A[i] = uniform(), big = fmax(big, fabs(A[i]));
        memcpy(H, A, n * n * sizeof *A);
        memcpy(R, A, n * n * sizeof *A);
        rtq_hqr_hessenberg(H, n, work);
        rtq_test_true(LAPACKE_dgehrd(LAPACK_COL_MAJOR, m, 1, m, R, m, tau) == 0, "dgehrd");
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                if (i > j + 1)
                    below = fmax(below, fabs(H[j * n + i]));
                else
                    worst = fmax(worst, fabs(H[j * n + i] - R[j * n + i]));
            }
        rtq_test_true(below == 0, "hessenberg: zeros below the subdiagonal");
        if (worst > 1e-13 * big * (double)n)
            fprintf(stderr, "  n = %zu: |H - dgehrd's H| = %.3g of max |A|\n", n, worst / big);
        rtq_test_true(worst <= 1e-13 * big * (double)n, "hessenberg: dgehrd's H to rounding");
        memcpy(A, H, n * n * sizeof *A);
        rtq_hqr_hessenberg(H, n, work);
        rtq_test_true(memcmp(A, H, n * n * sizeof *A) == 0, "hessenberg: a Hessenberg A is kept");
    }
}

int main(void)
{
    test_random();
    test_graded();
    test_special();
    test_hessenberg();
    test_hessenberg_form();
    test_balance();
    test_scans();
    return rtq_test_summary();
}
