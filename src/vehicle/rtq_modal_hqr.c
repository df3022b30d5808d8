/* rtq_modal_hqr.c — balancing and the double-shift Hessenberg QR
 * iteration, eigenvalues only (see rtq_modal_hqr.h for the sources). */
#include "rtq_modal_hqr.h"

#include <float.h>
#include <math.h>

#define AT(M, n, i, j) (M)[(size_t)(j) * (n) + (size_t)(i)]

/* A sweep's row and column updates are short element-wise loops (tens of
 * entries) that GCC vectorises at -O3 (CMakeLists.txt compiles this file
 * so): 2 wide with the x86-64 baseline's SSE2, 4 wide in a second copy for
 * CPUs with AVX2, chosen when the program loads (an ifunc). Nothing is
 * reassociated and ISO C mode contracts no multiply-add, so every copy
 * gives the same result bit for bit (measured: 200 speeds of the 5-car
 * train, -O2 63 ms, -O3 58 ms, with the AVX2 copy 55 ms). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define RTQ_HQR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RTQ_HQR_CLONES
#endif


void rtq_hqr_balance(double *A, size_t n)
{
    const double radix = 2.0, sq = radix * radix;
    for (int sweep = 0, again = 1; again && sweep < 100; sweep++) {
        again = 0;
        for (size_t i = 0; i < n; i++) {
            double c = 0, r = 0;
            for (size_t j = 0; j < n; j++)
                if (j != i) {
                    c += fabs(AT(A, n, j, i));
                    r += fabs(AT(A, n, i, j));
                }
            if (c == 0 || r == 0)
                continue;
            /* the power of 2, f, that brings c f and r / f closest */
            double f = 1, s = c + r, g = r / radix;
            while (c < g && f < 0x1p500)
                f *= radix, c *= sq;
            g = r * radix;
            while (c >= g && f > 0x1p-500)
                f /= radix, c /= sq;
            if ((c + r) / f >= 0.95 * s)
                continue;
            again = 1;
            for (size_t j = 0; j < n; j++) {
                AT(A, n, i, j) /= f;
                AT(A, n, j, i) *= f;
            }
        }
    }
}

/* The Householder vector of x = H(k+1 .. n-1, k), m = n-k-1 >= 2 entries,
 * as LAPACK's dlarfg: (I - tau u u^T) x = (beta, 0, ..., 0) with u = (1,
 * x[1..] / (x0 - beta)), beta = -sign(x0) ||x||; x[1..] becomes u[1..],
 * x0 is left alone. Returns tau (0: nothing to annihilate). The 2-norm is
 * the plain sum of squares when the largest entry is within 2^+-500, else
 * scaled by it (O(n^2) in all: not worth dnrm2's per-entry scaling). */
static double householder(double *x, size_t m, double *beta)
{
    double big = 0;
    for (size_t i = 1; i < m; i++) {
        double a = fabs(x[i]);
        big = a > big ? a : big;
    }
    if (big == 0)
        return 0;
    double a0 = fabs(x[0]);
    big = a0 > big ? a0 : big;
    double scale = 1, ss = 0;
    if (big > 0x1p-500 && big < 0x1p500) {
        for (size_t i = 0; i < m; i++)
            ss += x[i] * x[i];
    } else {
        scale = big;
        for (size_t i = 0; i < m; i++) {
            double t = x[i] / scale;
            ss += t * t;
        }
    }
    *beta = -copysign(scale * sqrt(ss), x[0]);
    double tau = (*beta - x[0]) / *beta, sc = 1.0 / (x[0] - *beta);
    for (size_t i = 1; i < m; i++)
        x[i] *= sc;
    return tau;
}

/* H(0 .. n-1, c0 .. n-1) (I - tau u u^T), u = col[0 .. m-1] (col[0] = 1),
 * m = n - c0: w = H u over the columns (axpy form: contiguous, vectorised,
 * each w_r summed in column order), then the rank-1 update; both four
 * columns per pass over the rows (w_r stays in a register; the sums are
 * still added column after column, left to right). */
RTQ_HQR_CLONES static void reflect_right(double *h, size_t n, size_t c0, const double *u,
                                         double tau, double *w)
{
    size_t m = n - c0, i = 1;
    const double *h0 = &AT(h, n, 0, c0);
    for (size_t r = 0; r < n; r++)
        w[r] = h0[r];
    for (; i + 4 <= m; i += 4) {
        const double *a = &AT(h, n, 0, c0 + i), *b = a + n, *c = b + n, *d = c + n;
        double ua = u[i], ub = u[i + 1], uc = u[i + 2], ud = u[i + 3];
        for (size_t r = 0; r < n; r++)
            w[r] = w[r] + a[r] * ua + b[r] * ub + c[r] * uc + d[r] * ud;
    }
    for (; i < m; i++) {
        const double *hc = &AT(h, n, 0, c0 + i);
        double ui = u[i];
        for (size_t r = 0; r < n; r++)
            w[r] += hc[r] * ui;
    }
    for (i = 0; i + 4 <= m; i += 4) {
        double *a = &AT(h, n, 0, c0 + i), *b = a + n, *c = b + n, *d = c + n;
        double ta = tau * u[i], tb = tau * u[i + 1], tc = tau * u[i + 2], td = tau * u[i + 3];
        for (size_t r = 0; r < n; r++) {
            double wr = w[r];
            a[r] -= wr * ta, b[r] -= wr * tb, c[r] -= wr * tc, d[r] -= wr * td;
        }
    }
    for (; i < m; i++) {
        double *hc = &AT(h, n, 0, c0 + i), tu = tau * u[i];
        for (size_t r = 0; r < n; r++)
            hc[r] -= w[r] * tu;
    }
}

/* (I - tau u u^T) H(r0 .. n-1, r0 .. n-1), u = col[0 .. m-1], m = n - r0:
 * per column the dot product u^T h, in four partial sums (i mod 4, added
 * as (s0 + s1) + (s2 + s3): a fixed order, so every clone gives the same
 * bits), then h -= (tau s) u. */
RTQ_HQR_CLONES static void reflect_left(double *h, size_t n, size_t r0, const double *u,
                                        double tau)
{
    size_t m = n - r0, m4 = m & ~(size_t)3;
    for (size_t j = r0; j < n; j++) {
        double *hc = &AT(h, n, r0, j);
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        size_t i = 0;
        for (; i < m4; i += 4) {
            s0 += u[i] * hc[i];
            s1 += u[i + 1] * hc[i + 1];
            s2 += u[i + 2] * hc[i + 2];
            s3 += u[i + 3] * hc[i + 3];
        }
        for (; i < m; i++)
            s0 += u[i] * hc[i];
        double ts = tau * ((s0 + s1) + (s2 + s3));
        for (i = 0; i < m; i++)
            hc[i] -= ts * u[i];
    }
}

void rtq_hqr_hessenberg(double *h, size_t n, double *work)
{
    for (size_t k = 0; k + 2 < n; k++) {
        double *x = &AT(h, n, k + 1, k), beta = 0;
        double tau = householder(x, n - k - 1, &beta);
        if (tau == 0)
            continue;
        /* u in place of x, with its leading 1 (as dgehd2 does), then beta */
        x[0] = 1.0;
        reflect_right(h, n, k + 1, x, tau, work);
        reflect_left(h, n, k + 1, x, tau);
        x[0] = beta;
        for (size_t r = 1; r < n - k - 1; r++)
            x[r] = 0;
    }
}

/* Eigenvalues of [a b; c d]. The discriminant p^2 + bc (p = (a - d)/2) is
 * formed scaled, as in LAPACK's dlanv2, so that it neither overflows nor
 * loses the smaller term needlessly; for real roots the larger one comes
 * from the sum without cancellation and the other from the product. */
static void eig2(double a, double b, double c, double d, double *r1, double *i1, double *r2,
                 double *i2)
{
    *i1 = *i2 = 0;
    if (c == 0 || b == 0) {
        *r1 = a, *r2 = d;
        return;
    }
    double p = 0.5 * (a - d), bcmax = fmax(fabs(b), fabs(c));
    double bcmis = fmin(fabs(b), fabs(c)) * copysign(1.0, b) * copysign(1.0, c);
    double scale = fmax(fabs(p), bcmax);
    double z = p / scale * p + bcmax / scale * bcmis;      /* (p^2 + bc) / scale */
    if (z >= 0) {
        double t = p + copysign(sqrt(scale) * sqrt(z), p);
        *r1 = d + t;
        *r2 = t != 0 ? d - bcmax / t * bcmis : d + t;
        return;
    }
    *r1 = *r2 = d + p;
    *i1 = sqrt(scale) * sqrt(-z);
    *i2 = -*i1;
}

/* The bottom-most k in (l, i] with a negligible H(k, k-1), else l: the
 * Ahues-Tisseur test (LAWN 122), which also looks at H(k-1, k). */
static size_t small_subdiagonal(const double *h, size_t n, size_t l, size_t i, double ulp,
                                double smlnum)
{
    size_t k;
    for (k = i; k > l; k--) {
        double sub = fabs(AT(h, n, k, k - 1));
        if (sub <= smlnum)
            break;
        double tst = fabs(AT(h, n, k - 1, k - 1)) + fabs(AT(h, n, k, k));
        if (tst == 0) {
            if (k >= l + 2)
                tst += fabs(AT(h, n, k - 1, k - 2));
            if (k + 1 <= i)
                tst += fabs(AT(h, n, k + 1, k));
        }
        if (sub <= ulp * tst) {
            double up = fabs(AT(h, n, k - 1, k));
            double ab = fmax(sub, up), ba = fmin(sub, up);
            double dd = fabs(AT(h, n, k - 1, k - 1) - AT(h, n, k, k));
            double aa = fmax(fabs(AT(h, n, k, k)), dd), bb = fmin(fabs(AT(h, n, k, k)), dd);
            double s = aa + ab;
            if (ba * (ab / s) <= fmax(smlnum, ulp * (bb * (aa / s))))
                break;
        }
    }
    return k;
}

typedef struct {
    double r1, i1, r2, i2;
} shifts;

/* Wilkinson's double shift from the trailing 2 x 2 of the window [l, i],
 * or an exceptional shift (every 10th iteration without deflation) to
 * break a cycle; two real shifts are replaced by the one nearer H(i, i). */
static shifts pick_shifts(const double *h, size_t n, size_t l, size_t i, int its)
{
    double h11, h12, h21, h22;
    if (its % 20 == 10) {
        double s = fabs(AT(h, n, l + 1, l)) + fabs(AT(h, n, l + 2, l + 1));
        h11 = 0.75 * s + AT(h, n, l, l), h12 = -0.4375 * s, h21 = s, h22 = h11;
    } else if (its % 20 == 0 && its > 0) {
        double s = fabs(AT(h, n, i, i - 1)) + fabs(AT(h, n, i - 1, i - 2));
        h11 = 0.75 * s + AT(h, n, i, i), h12 = -0.4375 * s, h21 = s, h22 = h11;
    } else {
        h11 = AT(h, n, i - 1, i - 1), h21 = AT(h, n, i, i - 1);
        h12 = AT(h, n, i - 1, i), h22 = AT(h, n, i, i);
    }
    shifts sh = {0, 0, 0, 0};
    double s = fabs(h11) + fabs(h12) + fabs(h21) + fabs(h22);
    if (s == 0)
        return sh;
    h11 /= s, h21 /= s, h12 /= s, h22 /= s;
    double tr = 0.5 * (h11 + h22);
    double det = (h11 - tr) * (h22 - tr) - h12 * h21, rt = sqrt(fabs(det));
    if (det >= 0) {                         /* complex conjugate shifts */
        sh.r1 = sh.r2 = tr * s;
        sh.i1 = rt * s, sh.i2 = -sh.i1;
    } else {                                /* real: the one nearer h22, twice */
        double a = tr + rt, b = tr - rt;
        sh.r1 = sh.r2 = (fabs(a - h22) <= fabs(b - h22) ? a : b) * s;
    }
    return sh;
}

/* First column of (H - s1)(H - s2) at row m, scaled: v[3]. */
static void bulge_start(const double *h, size_t n, size_t m, shifts sh, double v[3])
{
    double h21 = AT(h, n, m + 1, m);
    double s = fabs(AT(h, n, m, m) - sh.r2) + fabs(sh.i2) + fabs(h21);
    h21 /= s;
    v[0] = h21 * AT(h, n, m, m + 1) + (AT(h, n, m, m) - sh.r1) * ((AT(h, n, m, m) - sh.r2) / s) -
           sh.i1 * (sh.i2 / s);
    v[1] = h21 * (AT(h, n, m, m) + AT(h, n, m + 1, m + 1) - sh.r1 - sh.r2);
    v[2] = h21 * AT(h, n, m + 2, m + 1);
    s = fabs(v[0]) + fabs(v[1]) + fabs(v[2]);
    v[0] /= s, v[1] /= s, v[2] /= s;
}

/* Where the bulge may start: the lowest m in [l, i-2] at which the
 * bulge's entry below H(m, m-1) would be negligible (GVL §7.5.5). */
static size_t bulge_row(const double *h, size_t n, size_t l, size_t i, shifts sh, double v[3],
                        double ulp)
{
    size_t m;
    for (m = i - 2;; m--) {
        bulge_start(h, n, m, sh, v);
        if (m == l)
            break;
        double h00 = fabs(AT(h, n, m, m - 1)) * (fabs(v[1]) + fabs(v[2]));
        double h11 = fabs(v[0]) * (fabs(AT(h, n, m - 1, m - 1)) + fabs(AT(h, n, m, m)) +
                                   fabs(AT(h, n, m + 1, m + 1)));
        if (h00 <= ulp * h11)
            break;
    }
    return m;
}

/* sqrt(a^2 + b^2 + c^2) without overflow or underflow: the plain sum when
 * the largest term is within 2^+-500 (squares stay normal), else scaled
 * by it (libm's hypot is exact to an ulp but several times slower, and it
 * would be most of the sweep's time). */
static double norm3(double a, double b, double c)
{
    double m = fabs(a), t = fabs(b), u = fabs(c);   /* max without libm's fmax call */
    m = t > m ? t : m;
    m = u > m ? u : m;
    if (m > 0x1p-500 && m < 0x1p500)
        return sqrt(a * a + b * b + c * c);
    if (m == 0 || !isfinite(m))
        return m;
    a /= m, b /= m, c /= m;
    return m * sqrt(a * a + b * b + c * c);
}

/* Householder reflector I - t u u^T, u = (1, v1, v2), mapping x = (x0, x1,
 * x2) (nr = 2: x2 = 0) to (beta, 0, 0), as LAPACK's dlarfg; returns t, x0
 * becomes beta. */
static double reflector(double *x0, double *x1, double *x2, int nr)
{
    double x2v = nr == 3 ? *x2 : 0;
    if (*x1 == 0 && x2v == 0)
        return 0;
    double beta = -copysign(norm3(*x0, *x1, x2v), *x0);
    double t = (beta - *x0) / beta, sc = 1.0 / (*x0 - beta);
    *x1 *= sc;
    if (nr == 3)
        *x2 *= sc;
    *x0 = beta;
    return t;
}

/* Rows k .. k+2 of columns j0 .. j1 times the reflector (I - t1 u u^T),
 * u = (1, v2, v3), t2 = t1 v2, t3 = t1 v3, from the left. */
static inline void row_update3(double *h, size_t n, size_t k, size_t j0, size_t j1, double v2,
                               double v3, double t1, double t2, double t3)
{
    for (size_t j = j0; j <= j1; j++) {
        double *c = &AT(h, n, 0, j);
        double s = c[k] + v2 * c[k + 1] + v3 * c[k + 2];
        c[k] -= s * t1, c[k + 1] -= s * t2, c[k + 2] -= s * t3;
    }
}

/* Rows j0 .. j1 of the columns c0, c1, c2 times the reflector from the right. */
static inline void col_update3(double *c0, double *c1, double *c2, size_t j0, size_t j1,
                               double v2, double v3, double t1, double t2, double t3)
{
    for (size_t j = j0; j <= j1; j++) {
        double s = c0[j] + v2 * c1[j] + v3 * c2[j];
        c0[j] -= s * t1, c1[j] -= s * t2, c2[j] -= s * t3;
    }
}

/* Rows k .. k+2 of columns j0 .. j1 times the reflector from the left, on
 * a row-major copy of the three rows (r0, r1, r2 indexed by column):
 * contiguous, so vectorised, where the same update in H is one column at
 * a time with a stride of n. */
static inline void row_update3_copy(double *restrict r0, double *restrict r1,
                                    double *restrict r2, size_t j0, size_t j1, double v2,
                                    double v3, double t1, double t2, double t3)
{
    for (size_t j = j0; j <= j1; j++) {
        double s = r0[j] + v2 * r1[j] + v3 * r2[j];
        r0[j] -= s * t1, r1[j] -= s * t2, r2[j] -= s * t3;
    }
}

/* One Francis double-shift sweep over the window [l, i], from row m: the
 * bulge is chased down by 3 x 3 (last 2 x 2) reflectors applied to the
 * window's rows and columns only. Step k's left update of columns k+3 ..
 * i goes to a row-major copy of rows k .. k+2 (buf: 3 n doubles, rows in
 * turn): row k+2 is copied in at step k, row k copied back after it, and
 * row k+1 and k+2 of column k+3, which step k+1 updates in H. No column
 * update touches those entries in between (step k's columns are k .. k+2),
 * so every entry gets the same operations in the same order: the same
 * bits as updating H in place, with the longer half of the work
 * vectorised. */
RTQ_HQR_CLONES static void sweep(double *h, size_t n, size_t l, size_t m, size_t i, double v[3],
                                 double *buf)
{
    for (size_t k = m; k + 1 <= i; k++) {
        int nr = i - k + 1 >= 3 ? 3 : 2;
        if (k > m) {
            v[0] = AT(h, n, k, k - 1), v[1] = AT(h, n, k + 1, k - 1);
            v[2] = nr == 3 ? AT(h, n, k + 2, k - 1) : 0;
        }
        double t1 = reflector(&v[0], &v[1], &v[2], nr);
        if (k > m) {
            AT(h, n, k, k - 1) = v[0];
            AT(h, n, k + 1, k - 1) = 0;
            if (nr == 3)
                AT(h, n, k + 2, k - 1) = 0;
        } else if (m > l) {
            /* (1 - t1) H(k, k-1) rather than -H(k, k-1): stays right when v1
             * and v2 underflow (as LAPACK's dlahqr does) */
            AT(h, n, k, k - 1) *= 1.0 - t1;
        }
        double v2 = v[1], t2 = t1 * v2;
        if (nr == 3) {
            double v3 = v[2], t3 = t1 * v3;
            double *c0 = &AT(h, n, 0, k), *c1 = c0 + n, *c2 = c1 + n;
            size_t last = k + 3 < i ? k + 3 : i;
            row_update3(h, n, k, k, k + 2, v2, v3, t1, t2, t3);
            col_update3(c0, c1, c2, l, last, v2, v3, t1, t2, t3);
            if (k + 3 <= i) {
                double *r0 = buf + (k % 3) * n, *r1 = buf + ((k + 1) % 3) * n;
                double *r2 = buf + ((k + 2) % 3) * n;
                for (size_t j = k + 3; j <= i; j++) {
                    if (k == m)
                        r0[j] = AT(h, n, k, j), r1[j] = AT(h, n, k + 1, j);
                    r2[j] = AT(h, n, k + 2, j);
                }
                row_update3_copy(r0, r1, r2, k + 3, i, v2, v3, t1, t2, t3);
                for (size_t j = k + 3; j <= i; j++)
                    AT(h, n, k, j) = r0[j];
                AT(h, n, k + 1, k + 3) = r1[k + 3], AT(h, n, k + 2, k + 3) = r2[k + 3];
            }
        } else {
            for (size_t j = k; j <= i; j++) {
                double *c = &AT(h, n, 0, j);
                double s = c[k] + v2 * c[k + 1];
                c[k] -= s * t1, c[k + 1] -= s * t2;
            }
            double *c0 = &AT(h, n, 0, k), *c1 = c0 + n;
            for (size_t j = l; j <= i; j++) {
                double s = c0[j] + v2 * c1[j];
                c0[j] -= s * t1, c1[j] -= s * t2;
            }
        }
    }
}

int rtq_hqr_eigenvalues(double *h, size_t n, double *wr, double *wi, double *work)
{
    const double ulp = DBL_EPSILON, smlnum = DBL_MIN * ((double)n / ulp);
    for (size_t j = 0; j + 2 < n; j++)          /* a Hessenberg form may keep reflectors here */
        for (size_t r = j + 2; r < n; r++)
            AT(h, n, r, j) = 0;
    int itmax = 30 * (int)(n > 10 ? n : 10), since = 0;   /* iterations since a deflation */
    for (size_t top = n; top > 0;) {
        size_t i = top - 1, l = 0;
        int its, done = 0;
        for (its = 0; its <= itmax; its++) {
            l = small_subdiagonal(h, n, l, i, ulp, smlnum);
            if (l > 0)
                AT(h, n, l, l - 1) = 0;
            if (l + 1 >= i + 1 || l + 1 == i) {    /* a 1 x 1 or 2 x 2 block split off */
                done = 1;
                break;
            }
            since++;
            double v[3];
            shifts sh = pick_shifts(h, n, l, i, since);
            size_t m = bulge_row(h, n, l, i, sh, v, ulp);
            sweep(h, n, l, m, i, v, work);
        }
        if (!done)
            return -1;
        since = 0;
        if (l == i) {
            wr[i] = AT(h, n, i, i), wi[i] = 0;
            top = i;
        } else {
            double r1, i1, r2, i2;
            eig2(AT(h, n, i - 1, i - 1), AT(h, n, i - 1, i), AT(h, n, i, i - 1), AT(h, n, i, i),
                 &r1, &i1, &r2, &i2);
            if (i1 < 0) {
                i1 = -i1, i2 = -i2;
            }
            wr[i - 1] = r1, wi[i - 1] = i1, wr[i] = r2, wi[i] = i2;
            top = i - 1;
        }
    }
    return 0;
}

/* Four partial maxima (max is exact: any grouping gives the same value);
 * a NaN or an infinity shows as a non-finite sum of a_i * 0. */
RTQ_HQR_CLONES int rtq_hqr_max_abs(const double *a, size_t count, double *amax)
{
    double m[4] = {0, 0, 0, 0}, z[4] = {0, 0, 0, 0};
    size_t i = 0;
    for (; i + 4 <= count; i += 4)
        for (size_t q = 0; q < 4; q++) {
            double x = fabs(a[i + q]);
            m[q] = x > m[q] ? x : m[q];
            z[q] += a[i + q] * 0.0;
        }
    for (; i < count; i++) {
        double x = fabs(a[i]);
        m[0] = x > m[0] ? x : m[0];
        z[0] += a[i] * 0.0;
    }
    double big = m[0] > m[1] ? m[0] : m[1], b2 = m[2] > m[3] ? m[2] : m[3];
    *amax = big > b2 ? big : b2;
    return z[0] + z[1] + z[2] + z[3] == 0;
}

RTQ_HQR_CLONES int rtq_hqr_pattern(const double *a, size_t count, unsigned char *pat)
{
    unsigned char same = 1;
    for (size_t i = 0; i < count; i++) {
        unsigned char nz = a[i] != 0;
        same &= pat[i] == nz;
        pat[i] = nz;
    }
    return same;
}
