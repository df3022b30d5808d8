/* test_schur_clones.c — the shifted solves dispatched at load
 * (target_clones: the AVX2 copy on a CPU that has it) give the bits of
 * the baseline ISA: rtq_schur.c is compiled a second time here, without
 * clones and under other names, and both copies solve the same random
 * systems (docs/performance.md, "FRF"). On a CPU without AVX2 both are
 * the baseline copy and the test checks nothing more than that. */
#include <complex.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_schur.h"
#include "rtq_test.h"

#define rtq_schur_free base_schur_free
#define rtq_schur_alloc base_schur_alloc
#define rtq_schur_axpy base_schur_axpy
#define rtq_schur_dot base_schur_dot
#define rtq_schur_axpy_lanes base_schur_axpy_lanes
#define rtq_schur_axpy_rows_lanes base_schur_axpy_rows_lanes
#define rtq_schur_dot_lanes base_schur_dot_lanes
#define rtq_schur_shifted_solve base_schur_shifted_solve
#define rtq_schur_shifted_solve_lanes base_schur_shifted_solve_lanes
/* the copy's functions have their prototypes under the library's names
 * only (rtq_schur.h is included once) */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#define RTQ_SCHUR_CLONES
#include "rtq_schur.c"
#pragma GCC diagnostic pop
#undef rtq_schur_free
#undef rtq_schur_alloc
#undef rtq_schur_axpy
#undef rtq_schur_dot
#undef rtq_schur_axpy_lanes
#undef rtq_schur_axpy_rows_lanes
#undef rtq_schur_dot_lanes
#undef rtq_schur_shifted_solve
#undef rtq_schur_shifted_solve_lanes

static unsigned long long lcg_state = 2718281828ULL;

static double uniform(void)          /* [-1, 1), Knuth's MMIX LCG */
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(lcg_state >> 11) / 9007199254740992.0 * 2 - 1;
}

int main(void)
{
    enum { L = RTQ_SCHUR_LANES, NMAX = 64 };
    const size_t orders[] = {1, 3, 8, 33, 64};
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    printf("# dispatched copy: %s\n", __builtin_cpu_supports("avx2") ? "avx2" : "baseline");
#endif
    for (size_t t = 0; t < sizeof orders / sizeof *orders; t++) {
        size_t n = orders[t];
        static double A[NMAX * NMAX], y1[2 * L * NMAX], y2[2 * L * NMAX];
        static double complex c1[NMAX], c2[NMAX];
        double sr[L], si[L], x[2 * L + 2], d1[2 * L], d2[2 * L];
        for (size_t i = 0; i < n * n; i++)
            A[i] = uniform();
        for (size_t i = 0; i < 2 * L * n; i++)
            y1[i] = y2[i] = uniform();
        for (size_t k = 0; k < n; k++)
            c1[k] = c2[k] = uniform() + I * uniform();
        for (size_t p = 0; p < L; p++)
            sr[p] = p ? uniform() : 0, si[p] = 5 * uniform();
        for (size_t p = 0; p < 2 * L + 2; p++)
            x[p] = uniform();
        rtq_schur *f;
        rtq_test_int(rtq_schur_alloc(n, A, &f), RTQ_SUCCESS, "clones: Schur form");
        const double *rows[3] = {f->Z, f->T, f->Z + (n - 1) * n};
        const double *mult[3] = {x, x + 1, x + 2};
        rtq_schur_axpy_lanes(n, f->Z, x, y1);
        base_schur_axpy_lanes(n, f->Z, x, y2);
        rtq_schur_axpy_rows_lanes(n, 3, rows, mult, y1);
        base_schur_axpy_rows_lanes(n, 3, rows, mult, y2);
        rtq_schur_dot_lanes(n, f->Z, y1, d1);
        base_schur_dot_lanes(n, f->Z, y2, d2);
        rtq_test_int(rtq_schur_shifted_solve_lanes(f, sr, si, y1), RTQ_SUCCESS, "clones: lanes");
        rtq_test_int(base_schur_shifted_solve_lanes(f, sr, si, y2), RTQ_SUCCESS,
                     "clones: baseline lanes");
        rtq_schur_axpy(n, f->Z, x[0] + I * x[L], c1);
        base_schur_axpy(n, f->Z, x[0] + I * x[L], c2);
        double complex e1 = rtq_schur_dot(n, f->T, c1), e2 = base_schur_dot(n, f->T, c2);
        rtq_test_int(rtq_schur_shifted_solve(f, sr[1] + I * si[1], c1), RTQ_SUCCESS,
                     "clones: one vector");
        rtq_test_int(base_schur_shifted_solve(f, sr[1] + I * si[1], c2), RTQ_SUCCESS,
                     "clones: baseline one vector");
        rtq_test_true(memcmp(y1, y2, 2 * L * n * sizeof *y1) == 0 &&
                      memcmp(d1, d2, sizeof d1) == 0 && memcmp(c1, c2, n * sizeof *c1) == 0
                      && memcmp(&e1, &e2, sizeof e1) == 0,
                      "dispatched copy = baseline copy bit for bit");
        rtq_schur_free(f);
    }
    return rtq_test_summary();
}
