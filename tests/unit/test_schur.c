/* test_schur.c — real Schur form and shifted solves (rtq_schur.h) against
 * a dense complex LU (zgesv) on random systems, on a vehicle-like state
 * matrix, at an exact eigenvalue and next to a lightly damped resonance. */
#include <complex.h>
#include <lapacke.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_schur.h"
#include "rtq_test.h"

static unsigned long long lcg_state = 12345;

static double uniform(void)          /* [-1, 1), Knuth's MMIX LCG */
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(lcg_state >> 11) / 9007199254740992.0 * 2 - 1;
}

/* x = (s I - A)^-1 b through the Schur form: x = D Z y,
 * (s I - T) y = Z^T D^-1 b. */
static int schur_solve(const rtq_schur *f, double complex s, const double complex *b,
                       double complex *x)
{
    size_t n = f->n;
    double complex y[64];
    for (size_t k = 0; k < n; k++) {
        y[k] = 0;
        for (size_t r = 0; r < n; r++)
            y[k] += f->Z[k * n + r] * b[r] / f->d[r];
    }
    int st = rtq_schur_shifted_solve(f, s, y);
    for (size_t r = 0; r < n; r++) {
        x[r] = 0;
        for (size_t k = 0; k < n; k++)
            x[r] += f->d[r] * f->Z[k * n + r] * y[k];
    }
    return st;
}

/* The same by zgesv on s I - A (A row-major). */
static int dense_solve(size_t n, const double *A, double complex s, const double complex *b,
                       double complex *x)
{
    double complex D[64 * 64];
    lapack_int ipiv[64];
    for (size_t r = 0; r < n; r++) {
        x[r] = b[r];
        for (size_t c = 0; c < n; c++)
            D[c * n + r] = (r == c ? s : 0) - A[r * n + c];
    }
    return (int)LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, D, (lapack_int)n, ipiv, x,
                              (lapack_int)n);
}

static double max_abs(size_t n, const double complex *x)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, cabs(x[i]));
    return m;
}

/* max |x - ref| / max |ref| */
static double rel_diff(size_t n, const double complex *x, const double complex *ref)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, cabs(x[i] - ref[i]));
    return m / max_abs(n, ref);
}

/* T quasi-upper-triangular (nothing below the subdiagonal, no two
 * adjacent subdiagonal entries) and D Z T Z^T D^-1 = A. */
static void check_form(const rtq_schur *f, const double *A, const char *what)
{
    size_t n = f->n;
    int shape = 1;
    double err = 0, norm = 0;
    for (size_t c = 0; c < n; c++)
        for (size_t r = c + 2; r < n; r++)
            shape &= f->T[c * n + r] == 0;
    for (size_t r = 1; r + 1 < n; r++)
        shape &= f->T[(r - 1) * n + r] == 0 || f->T[r * n + r + 1] == 0;
    for (size_t r = 0; r < n; r++)
        for (size_t c = 0; c < n; c++) {
            double s = 0;
            for (size_t i = 0; i < n; i++)
                for (size_t j = 0; j < n; j++)
                    s += f->Z[i * n + r] * f->T[j * n + i] * f->Z[j * n + c];
            err = fmax(err, fabs(f->d[r] * s / f->d[c] - A[r * n + c]));
            norm = fmax(norm, fabs(A[r * n + c]));
        }
    rtq_test_true(shape, what);
    rtq_test_abs(err / norm, 0, 1e-13, what);
}

static void test_random(void)
{
    const size_t orders[] = {1, 2, 3, 7, 20, 40};
    for (size_t t = 0; t < sizeof orders / sizeof *orders; t++) {
        size_t n = orders[t];
        double A[40 * 40];
        double complex b[40], x[40], ref[40];
        for (size_t i = 0; i < n * n; i++)
            A[i] = uniform();
        for (size_t i = 0; i < n; i++)
            b[i] = uniform() + I * uniform();
        rtq_schur *f;
        rtq_test_int(rtq_schur_alloc(n, A, &f), RTQ_SUCCESS, "random: Schur form");
        check_form(f, A, "random: A = D Z T Z^T D^-1, T quasi-triangular");
        const double complex shifts[] = {0.7 * I, 3.0 * I, 0.3 - 1.1 * I, 20.0 * I};
        for (size_t k = 0; k < 4; k++) {
            rtq_test_int(schur_solve(f, shifts[k], b, x), RTQ_SUCCESS, "random: solve");
            rtq_test_int(dense_solve(n, A, shifts[k], b, ref), 0, "random: zgesv");
            rtq_test_abs(rel_diff(n, x, ref), 0, 1e-11, "random: Schur solve = zgesv");
        }
        rtq_schur_free(f);
    }
}

/* A = [0 I; -K -C] with stiffnesses of 1e2..1e6 and light damping: rows
 * that differ by 1e6 (what the balancing is for), complex pairs over a
 * wide band, and shifts i w from below the lowest to above the highest
 * natural frequency. */
static void test_vehicle_like(void)
{
    enum { m = 12, n = 2 * m };
    double A[n * n] = {0}, K[m * m] = {0};
    double complex b[n], x[n], ref[n];
    for (size_t i = 0; i < m; i++) {
        double k = pow(10.0, 2.0 + 4.0 * (double)i / (m - 1));
        K[i * m + i] += k;
        if (i + 1 < m) {
            K[i * m + i] += 0.3 * k, K[(i + 1) * m + i + 1] += 0.3 * k;
            K[i * m + i + 1] -= 0.3 * k, K[(i + 1) * m + i] -= 0.3 * k;
        }
    }
    for (size_t r = 0; r < m; r++) {
        A[r * n + m + r] = 1;
        for (size_t c = 0; c < m; c++) {
            A[(m + r) * n + c] = -K[r * m + c];
            A[(m + r) * n + m + c] = -0.01 * sqrt(K[r * m + r]) * (r == c) - 0.001 * uniform();
        }
    }
    for (size_t i = 0; i < n; i++)
        b[i] = i < m ? 0 : uniform();
    rtq_schur *f;
    rtq_test_int(rtq_schur_alloc(n, A, &f), RTQ_SUCCESS, "vehicle-like: Schur form");
    check_form(f, A, "vehicle-like: A = D Z T Z^T D^-1, T quasi-triangular");
    for (double w = 0.1; w < 3000; w *= 1.7) {
        rtq_test_int(schur_solve(f, I * w, b, x), RTQ_SUCCESS, "vehicle-like: solve");
        rtq_test_int(dense_solve(n, A, I * w, b, ref), 0, "vehicle-like: zgesv");
        rtq_test_abs(rel_diff(n, x, ref), 0, 1e-10, "vehicle-like: Schur solve = zgesv");
    }
    rtq_schur_free(f);
}

/* The shift at an eigenvalue: a real one in a triangular matrix, and a
 * complex pair 1 +- 2i (b c = -4 is kept exactly by the scaling, so the
 * determinant of the shifted block is 0 in floating point). */
static void test_singular(void)
{
    const double tri[9] = {1, 5, -3, 0, 2, 4, 0, 0, 3};
    double complex c[3] = {1, 1, 1};
    rtq_schur *f;
    rtq_test_int(rtq_schur_alloc(3, tri, &f), RTQ_SUCCESS, "triangular: Schur form");
    rtq_test_int(rtq_schur_shifted_solve(f, 2.0, c), RTQ_ENUMERIC,
                 "shift at a real eigenvalue: singular");
    rtq_test_contains(rtq_error_message(), "singular", "singular: message");
    c[0] = c[1] = c[2] = 1;
    rtq_test_int(rtq_schur_shifted_solve(f, 2.0 + 1e-9 * I, c), RTQ_SUCCESS,
                 "shift beside a real eigenvalue: solved");
    rtq_test_rel(cabs(c[1]), 1e9 * fabs(1 + 4.0 / (2.0 - 3.0)), 1e-6,
                 "beside a real eigenvalue: x2 = (1 + 4 x3) / (s - 2), x3 = 1/(s - 3)");
    rtq_schur_free(f);

    const double pair[4] = {1, -4, 1, 1};
    double complex d[2] = {1, 0};
    rtq_test_int(rtq_schur_alloc(2, pair, &f), RTQ_SUCCESS, "pair: Schur form");
    rtq_test_int(rtq_schur_shifted_solve(f, 1.0 + 2.0 * I, d), RTQ_ENUMERIC,
                 "shift at a complex eigenvalue: singular");
    rtq_schur_free(f);
    rtq_test_int(rtq_schur_alloc(0, pair, &f), RTQ_EINVAL, "empty matrix");
    const double bad[1] = {NAN};
    rtq_test_int(rtq_schur_alloc(1, bad, &f), RTQ_ENUMERIC, "non-finite matrix");
    rtq_test_true(f == NULL, "no form on error");
}

/* Oscillator x'' + 2 z w0 x' + w0^2 x = u with z = 1e-6, at s = i w0 (1 +
 * 1e-9): x = 1/(s^2 + 2 z w0 s + w0^2), with s^2 + w0^2 = (s - i w0)(s +
 * i w0) formed without cancellation. */
static void test_near_resonance(void)
{
    double w0 = 37.0, z = 1e-6;
    const double A[4] = {0, 1, -w0 * w0, -2 * z * w0};
    double complex s = I * w0 * (1 + 1e-9), b[2] = {0, 1}, x[2], ref[2];
    double complex exact = 1.0 / ((I * w0 * 1e-9) * (I * w0 * (2 + 1e-9)) + 2 * z * w0 * s);
    rtq_schur *f;
    rtq_test_int(rtq_schur_alloc(2, A, &f), RTQ_SUCCESS, "oscillator: Schur form");
    rtq_test_int(schur_solve(f, s, b, x), RTQ_SUCCESS, "oscillator: solve");
    rtq_test_int(dense_solve(2, A, s, b, ref), 0, "oscillator: zgesv");
    rtq_test_abs(cabs(x[0] - exact) / cabs(exact), 0, 1e-9,
                 "near resonance: Schur solve = closed form (|x| 1e6 / w0^2)");
    rtq_test_abs(rel_diff(2, x, ref), 0, 1e-9, "near resonance: Schur solve = zgesv");
    rtq_schur_free(f);
}

/* The lanes (rtq_schur_shifted_solve_lanes, _axpy_lanes, _dot_lanes)
 * give each lane the one-vector functions' result bit for bit, with
 * complex and imaginary shifts, on orders with real and complex
 * eigenvalues; a singular lane is reported and the others still solved. */
static void test_lanes(void)
{
    enum { L = RTQ_SCHUR_LANES };
    const size_t orders[] = {1, 2, 5, 20, 40};
    for (size_t t = 0; t < sizeof orders / sizeof *orders; t++) {
        size_t n = orders[t];
        double A[40 * 40], sr[L], si[L], y[2 * L * 40], ax[2 * L], dx[2 * L];
        double complex c[L][40];
        for (size_t i = 0; i < n * n; i++)
            A[i] = uniform();
        rtq_schur *f;
        rtq_test_int(rtq_schur_alloc(n, A, &f), RTQ_SUCCESS, "lanes: Schur form");
        for (size_t p = 0; p < L; p++) {
            sr[p] = p % 2 ? 0 : uniform(), si[p] = 3 * uniform();
            ax[p] = uniform(), ax[L + p] = uniform();
            for (size_t k = 0; k < n; k++) {
                c[p][k] = uniform() + I * uniform();
                y[2 * L * k + p] = creal(c[p][k]), y[2 * L * k + L + p] = cimag(c[p][k]);
            }
        }
        double y2[2 * L * 40], y3[2 * L * 40];
        const double *rows[3] = {f->Z, f->T, f->Z}, *mult[3] = {ax, dx, ax};
        int same = 1;
        double complex d = 0;
        rtq_schur_dot_lanes(n, f->T, y, dx);
        memcpy(y2, y, 2 * L * n * sizeof *y);
        memcpy(y3, y, 2 * L * n * sizeof *y);
        rtq_schur_axpy_rows_lanes(n, 3, rows, mult, y2);
        for (size_t r = 0; r < 3; r++)
            rtq_schur_axpy_lanes(n, rows[r], mult[r], y3);
        same &= memcmp(y2, y3, 2 * L * n * sizeof *y) == 0;
        rtq_schur_axpy_lanes(n, f->Z, ax, y);
        for (size_t p = 0; p < L; p++) {
            d = rtq_schur_dot(n, f->T, c[p]);
            same &= creal(d) == dx[p] && cimag(d) == dx[L + p];
            rtq_schur_axpy(n, f->Z, ax[p] + I * ax[L + p], c[p]);
        }
        rtq_test_int(rtq_schur_shifted_solve_lanes(f, sr, si, y), RTQ_SUCCESS, "lanes: solve");
        for (size_t p = 0; p < L; p++) {
            rtq_test_int(rtq_schur_shifted_solve(f, sr[p] + I * si[p], c[p]), RTQ_SUCCESS,
                         "lanes: one-vector solve");
            for (size_t k = 0; k < n; k++)
                same &= y[2 * L * k + p] == creal(c[p][k]) &&
                        y[2 * L * k + L + p] == cimag(c[p][k]);
        }
        rtq_test_true(same, "lanes = one-vector functions bit for bit");
        rtq_schur_free(f);
    }
    const double tri[9] = {1, 5, 6, 0, 2, 7, 0, 0, 3};
    double sr[L] = {0, 2, 0, 0}, si[L] = {1, 0, 2, 3}, y[2 * L * 3];
    for (size_t i = 0; i < 2 * L * 3; i++)
        y[i] = 1;
    rtq_schur *f;
    rtq_test_int(rtq_schur_alloc(3, tri, &f), RTQ_SUCCESS, "lanes: triangular form");
    rtq_test_int(rtq_schur_shifted_solve_lanes(f, sr, si, y), RTQ_ENUMERIC,
                 "lanes: a shift at an eigenvalue is singular");
    rtq_test_true(isfinite(y[0]) && isfinite(y[2 * L * 2 + 3]),
                  "lanes: the other lanes are solved");
    rtq_schur_free(f);
}

int main(void)
{
    test_random();
    test_vehicle_like();
    test_singular();
    test_near_resonance();
    test_lanes();
    return rtq_test_summary();
}
