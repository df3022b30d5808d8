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

/* One Householder reflector P = I - tau v v^T (v[0] = 1 implied) that
 * takes x = A(k+1:n-1, k) to (beta, 0, ..., 0): beta = -sign(x0) |x|, as
 * in LAPACK's dlarfg (|x| by the scaled 2-norm, below); tau = 0 when x is
 * already so. v(1:) is left in x(1:). */
static double hessenberg_reflector(double *x, size_t len, double *beta)
{
    double scale = 0, ssq = 1;
    for (size_t i = 1; i < len; i++)
        if (x[i] != 0) {
            double a = fabs(x[i]);
            if (scale < a)
                ssq = 1 + ssq * (scale / a) * (scale / a), scale = a;
            else
                ssq += (a / scale) * (a / scale);
        }
    *beta = x[0];
    if (scale == 0)
        return 0;
    double xnorm = scale * sqrt(ssq), b = -copysign(hypot(x[0], xnorm), x[0]);
    double tau = (b - x[0]) / b, inv = 1 / (x[0] - b);
    for (size_t i = 1; i < len; i++)
        x[i] *= inv;
    *beta = b;
    return tau;
}

RTQ_HQR_CLONES
void rtq_hqr_hessenberg(double *A, size_t n, double *w)
{
    for (size_t k = 0; k + 2 < n; k++) {
        size_t len = n - k - 1;
        double *v = &AT(A, n, k + 1, k), beta;
        double tau = hessenberg_reflector(v, len, &beta);
        if (tau == 0)
            continue;
        v[0] = 1;
        /* from the right, A(0:n-1, k+1:n-1) (I - tau v v^T): w = A v ... */
        for (size_t r = 0; r < n; r++)
            w[r] = 0;
        for (size_t j = 0; j < len; j++) {
            const double *c = &AT(A, n, 0, k + 1 + j);
            for (size_t r = 0; r < n; r++)
                w[r] += c[r] * v[j];
        }
        for (size_t j = 0; j < len; j++) {
            double *c = &AT(A, n, 0, k + 1 + j), t = tau * v[j];
            for (size_t r = 0; r < n; r++)
                c[r] -= w[r] * t;
        }
        /* ... then from the left, (I - tau v v^T) A(k+1:n-1, k+1:n-1) */
        for (size_t j = k + 1; j < n; j++) {
            double *c = &AT(A, n, k + 1, j), d = 0;
            for (size_t r = 0; r < len; r++)
                d += v[r] * c[r];
            d *= tau;
            for (size_t r = 0; r < len; r++)
                c[r] -= d * v[r];
        }
        v[0] = beta;
        for (size_t r = 1; r < len; r++)
            v[r] = 0;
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

/* One Francis double-shift sweep over the window [l, i], from row m: the
 * bulge is chased down by 3 x 3 (last 2 x 2) reflectors applied to the
 * window's rows and columns only. */
RTQ_HQR_CLONES static void sweep(double *h, size_t n, size_t l, size_t m, size_t i, double v[3])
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
            for (size_t j = k; j <= i; j++) {
                double *c = &AT(h, n, 0, j);
                double s = c[k] + v2 * c[k + 1] + v3 * c[k + 2];
                c[k] -= s * t1, c[k + 1] -= s * t2, c[k + 2] -= s * t3;
            }
            size_t last = k + 3 < i ? k + 3 : i;
            double *c0 = &AT(h, n, 0, k), *c1 = c0 + n, *c2 = c1 + n;
            for (size_t j = l; j <= last; j++) {
                double s = c0[j] + v2 * c1[j] + v3 * c2[j];
                c0[j] -= s * t1, c1[j] -= s * t2, c2[j] -= s * t3;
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

int rtq_hqr_eigenvalues(double *h, size_t n, double *wr, double *wi)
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
            sweep(h, n, l, m, i, v);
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
