/* test_filter.c — Butterworth design and application, brick-wall filter,
 * uniform-grid check (rtq_filter), sliding mean/RMS and resampling
 * (rtq_sliding). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_filter.h"
#include "rtq_sliding.h"
#include "rtq_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double mag2(const rtq_filter *f, double fn)
{
    double re, im;
    rtq_filter_response(f, fn, &re, &im);
    return re * re + im * im;
}

static double db(double m2) { return 10.0 * log10(m2); }

/* Butterworth magnitude after the pre-warped bilinear transform [OS §7.2]:
 * |H|^2 = 1 / (1 + r^(2N)), r = W/Wc (low), Wc/W (high),
 * (W^2 - W1 W2) / ((W2 - W1) W) (band), W = tan(pi f). */
static double butter_mag2(enum rtq_filter_type t, int n, double f, double f1, double f2)
{
    double w = tan(M_PI * f), w1 = tan(M_PI * f1), w2 = tan(M_PI * f2), r;
    if (t == RTQ_FILTER_LOWPASS)
        r = w / w1;
    else if (t == RTQ_FILTER_HIGHPASS)
        r = w1 / w;
    else
        r = (w * w - w1 * w2) / ((w2 - w1) * w);
    return 1.0 / (1.0 + pow(fabs(r), 2.0 * n));
}

static void test_design(void)
{
    static const struct { enum rtq_filter_type t; double f1, f2; } cases[] = {
        {RTQ_FILTER_LOWPASS, 0.05, 0}, {RTQ_FILTER_LOWPASS, 0.3, 0},
        {RTQ_FILTER_HIGHPASS, 0.02, 0}, {RTQ_FILTER_HIGHPASS, 0.4, 0},
        {RTQ_FILTER_BANDPASS, 0.01, 0.0833}, {RTQ_FILTER_BANDPASS, 0.2, 0.45},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int n = 1; n <= 8; n++) {
            rtq_filter *f;
            int st = rtq_filter_butter(cases[c].t, n, cases[c].f1, cases[c].f2, &f);
            rtq_test_int(st, RTQ_SUCCESS, "design succeeds");
            if (st)
                continue;
            double worst = 0;
            for (int k = 1; k < 200; k++) {
                double fn = 0.5 * k / 200.0;
                double want = butter_mag2(cases[c].t, n, fn, cases[c].f1, cases[c].f2);
                double got = mag2(f, fn);
                double err = fabs(got - want);
                if (err > worst)
                    worst = err;
            }
            rtq_test_abs(worst, 0, 1e-12, "designed |H|^2 = Butterworth formula");
            rtq_test_abs(db(mag2(f, cases[c].f1)), -3.0102999566398, 1e-9,
                         "designed response -3.0103 dB at the (lower) cut-off");
            if (cases[c].t == RTQ_FILTER_BANDPASS)
                rtq_test_abs(db(mag2(f, cases[c].f2)), -3.0102999566398, 1e-9,
                             "band-pass -3.0103 dB at the upper edge");
            rtq_test_int(f->nsec, cases[c].t == RTQ_FILTER_BANDPASS ? (size_t)n
                                                                    : (size_t)(n + 1) / 2,
                         "number of sections");
            rtq_filter_free(f);
        }
}

static void test_errors(void)
{
    rtq_filter *f = (rtq_filter *)1;
    rtq_test_int(rtq_filter_butter(RTQ_FILTER_LOWPASS, 0, 0.1, 0, &f), RTQ_EINVAL, "order 0");
    rtq_test_true(f == NULL, "no filter on error");
    rtq_test_int(rtq_filter_butter(RTQ_FILTER_LOWPASS, 4, 0.5, 0, &f), RTQ_EINVAL,
                 "cut-off at Nyquist");
    rtq_test_int(rtq_filter_butter(RTQ_FILTER_HIGHPASS, 4, 0, 0, &f), RTQ_EINVAL, "cut-off 0");
    rtq_test_int(rtq_filter_butter(RTQ_FILTER_BANDPASS, 4, 0.2, 0.1, &f), RTQ_EINVAL,
                 "band edges reversed");
    rtq_test_int(rtq_filter_butter(RTQ_FILTER_BANDPASS, 4, 0.2, 0.6, &f), RTQ_EINVAL,
                 "band edge beyond Nyquist");
    rtq_test_contains(rtq_error_message(), "0 < f1 < f2 < 0.5", "band error message");
    rtq_filter_butter(RTQ_FILTER_LOWPASS, 4, 0.1, 0, &f);
    double x[15] = {0};
    rtq_test_int(rtq_filter_zero_phase(f, x, 15, 1, rtq_filter_padlen(f)), RTQ_EDATA,
                 "zero phase needs n > padlen");
    rtq_filter_free(f);
    rtq_filter_free(NULL);
    rtq_filter_state_free(NULL);
}

static void test_padlen(void)
{
    /* scipy.signal.sosfiltfilt: 3 * (2 nsec + 1 - first-order sections) */
    static const struct { enum rtq_filter_type t; int n; size_t pad; } c[] = {
        {RTQ_FILTER_LOWPASS, 4, 15}, {RTQ_FILTER_LOWPASS, 5, 18},
        {RTQ_FILTER_HIGHPASS, 1, 6}, {RTQ_FILTER_BANDPASS, 4, 27},
        {RTQ_FILTER_BANDPASS, 3, 21},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        rtq_filter *f;
        rtq_filter_butter(c[i].t, c[i].n, 0.05, 0.2, &f);
        rtq_test_int(rtq_filter_padlen(f), c[i].pad, "sosfiltfilt padlen");
        rtq_filter_free(f);
    }
}

/* Amplitude and phase (rad, relative to sin) of y over whole periods
 * [i0, i0 + len): least-squares projection on sin and cos. */
static void sine_fit(const double *y, size_t i0, size_t len, double fn,
                     double *amp, double *phase)
{
    double s = 0, c = 0;
    for (size_t i = i0; i < i0 + len; i++) {
        s += y[i] * sin(2 * M_PI * fn * (double)i);
        c += y[i] * cos(2 * M_PI * fn * (double)i);
    }
    s *= 2.0 / (double)len;
    c *= 2.0 / (double)len;
    *amp = hypot(s, c);
    *phase = atan2(c, s);
}

static void test_measured_cutoff(void)
{
    const size_t n = 200000;
    const double fc = 0.02;                 /* 50 samples per period */
    double *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z);
    for (size_t i = 0; i < n; i++)
        y[i] = sin(2 * M_PI * fc * (double)i);
    memcpy(z, y, n * sizeof *y);

    rtq_filter *f;
    rtq_filter_butter(RTQ_FILTER_LOWPASS, 4, fc, 0, &f);
    rtq_filter_state *s;
    rtq_filter_state_alloc(f, &s);
    rtq_filter_apply(f, s, y, n, 1);
    double amp, ph;
    sine_fit(y, n / 2, 50000, fc, &amp, &ph);     /* steady state, 1000 periods */
    printf("measured causal 4th-order low-pass at cut-off: %.6f dB\n", 20 * log10(amp));
    rtq_test_abs(20 * log10(amp), -3.0103, 1e-4, "causal: measured -3.01 dB at cut-off");
    /* causal phase of a 4th-order Butterworth at cut-off: -N pi/4 (analogue
     * prototype; the bilinear map keeps the phase at the mapped frequency) */
    rtq_test_abs(ph, -M_PI, 1e-6, "causal: phase -pi at cut-off for N = 4");

    rtq_test_int(rtq_filter_zero_phase(f, z, n, 1, rtq_filter_padlen(f)), RTQ_SUCCESS,
                 "zero phase runs");
    sine_fit(z, n / 2, 50000, fc, &amp, &ph);
    printf("measured zero-phase 4th-order low-pass at cut-off: %.6f dB, phase %.2e rad\n",
           20 * log10(amp), ph);
    rtq_test_abs(20 * log10(amp), -6.0206, 1e-4, "zero-phase: measured -6.02 dB at cut-off");
    rtq_test_abs(ph, 0, 1e-9, "zero-phase: zero phase at cut-off");
    rtq_filter_state_free(s);
    rtq_filter_free(f);
    free(y);
    free(z);
}

static void test_zero_phase_symmetric(void)
{
    const size_t n = 4001, c = 2000;
    double *x = calloc(n, sizeof *x);
    x[c] = 1.0;
    rtq_filter *f;
    rtq_filter_butter(RTQ_FILTER_BANDPASS, 4, 0.01, 0.0833, &f);
    rtq_filter_zero_phase(f, x, n, 1, rtq_filter_padlen(f));
    double worst = 0, peak = fabs(x[c]);
    for (size_t k = 1; k < c; k++) {
        double d = fabs(x[c + k] - x[c - k]);
        if (d > worst)
            worst = d;
    }
    rtq_test_abs(worst / peak, 0, 1e-10, "zero-phase impulse response is symmetric");
    /* cross-correlation of output with input peaks at lag 0: the maximum of a
     * symmetric response is at its centre */
    size_t imax = 0;
    for (size_t i = 0; i < n; i++)
        if (x[i] > x[imax])
            imax = i;
    rtq_test_int(imax, c, "zero-phase response peaks at lag 0");
    rtq_filter_free(f);
    free(x);
}

static void test_band_sines(void)
{
    /* dx = 0.25 m, band 3..25 m: 10 m passes, 1 m and 100 m are stopped */
    const size_t n = 40000;
    const double dx = 0.25;
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++) {
        double s = (double)i * dx;
        x[i] = sin(2 * M_PI * s / 10) + sin(2 * M_PI * s / 1) + sin(2 * M_PI * s / 100);
    }
    rtq_filter *f;
    rtq_filter_butter(RTQ_FILTER_BANDPASS, 4, dx / 25, dx / 3, &f);
    rtq_filter_zero_phase(f, x, n, 1, rtq_filter_padlen(f));
    double amp, ph, want = mag2(f, dx / 10);
    sine_fit(x, 10000, 20000, dx / 10, &amp, &ph);
    rtq_test_rel(amp, want, 1e-4, "band-pass: 10 m sine passes with |H|^2");
    rtq_test_abs(ph, 0, 1e-4, "band-pass: 10 m sine keeps its phase");
    sine_fit(x, 10000, 20000, dx / 1, &amp, &ph);
    rtq_test_true(amp < 1e-4, "band-pass: 1 m sine stopped");
    sine_fit(x, 10000, 20000, dx / 100, &amp, &ph);
    rtq_test_true(amp < 1e-3, "band-pass: 100 m sine stopped");
    rtq_filter_free(f);
    free(x);
}

static void test_streaming_and_steady(void)
{
    const size_t n = 1000;
    double *a = malloc(n * 2 * sizeof *a), *b = malloc(n * sizeof *b);
    for (size_t i = 0; i < n; i++)
        a[2 * i] = b[i] = cos(0.01 * (double)(i * i % 997));
    rtq_filter *f;
    rtq_filter_butter(RTQ_FILTER_HIGHPASS, 5, 0.1, 0, &f);
    rtq_filter_state *s1, *s2;
    rtq_filter_state_alloc(f, &s1);
    rtq_filter_state_alloc(f, &s2);
    rtq_filter_apply(f, s1, a, 333, 2);                 /* blocks, strided */
    rtq_filter_apply(f, s1, a + 666, n - 333, 2);
    rtq_filter_apply(f, s2, b, n, 1);                   /* one call */
    int same = 1;
    for (size_t i = 0; i < n; i++)
        same &= a[2 * i] == b[i];
    rtq_test_true(same, "block-wise causal filtering equals one call");

    rtq_filter_free(f);
    rtq_filter_butter(RTQ_FILTER_LOWPASS, 3, 0.05, 0, &f);
    rtq_filter_state_free(s1);
    rtq_filter_state_alloc(f, &s1);
    rtq_filter_state_steady(f, s1, 2.5);
    for (size_t i = 0; i < n; i++)
        b[i] = 2.5;
    rtq_filter_apply(f, s1, b, n, 1);
    double worst = 0;
    for (size_t i = 0; i < n; i++)
        worst = fmax(worst, fabs(b[i] - 2.5));
    rtq_test_abs(worst, 0, 1e-13, "steady state: constant in, constant out");
    rtq_filter_state_free(s1);
    rtq_filter_state_free(s2);
    rtq_filter_free(f);
    free(a);
    free(b);
}

static void test_brickwall(void)
{
    const size_t n = 1000;
    double *x = malloc(n * sizeof *x), *want = malloc(n * sizeof *want);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / (double)n;
        want[i] = sin(2 * M_PI * 40 * t) + 0.5 * cos(2 * M_PI * 100 * t);  /* in band */
        x[i] = want[i] + 3 + sin(2 * M_PI * 5 * t) + sin(2 * M_PI * 300 * t);
    }
    rtq_test_int(rtq_filter_brickwall(x, n, 1, 0.04, 0.1), RTQ_SUCCESS, "brickwall runs");
    double worst = 0;
    for (size_t i = 0; i < n; i++)
        worst = fmax(worst, fabs(x[i] - want[i]));
    rtq_test_abs(worst, 0, 1e-12, "brickwall keeps bins 40..100, removes 0, 5, 300");
    rtq_test_int(rtq_filter_brickwall(x, n, 1, 0.2, 0.1), RTQ_EINVAL, "brickwall f1 > f2");
    free(x);
    free(want);
}

static void test_grid(void)
{
    double rows[] = {10, 0, 10.25, 0, 10.5, 0, 10.8, 0};
    rtq_filter_grid g;
    rtq_filter_grid_init(&g, 0, "t.rtq");
    rtq_test_int(rtq_filter_grid_check(&g, rows, 3, 2), RTQ_SUCCESS, "uniform rows pass");
    rtq_test_rel(g.dx, 0.25, 0, "dx from the first two rows");
    rtq_test_int(rtq_filter_grid_check(&g, rows + 6, 1, 2), RTQ_EDATA, "non-uniform row");
    rtq_test_contains(rtq_error_message(), "row 4", "message names the row");
    rtq_filter_grid_init(&g, 0.5, "t.rtq");
    rtq_test_int(rtq_filter_grid_check(&g, rows, 2, 2), RTQ_EDATA, "header dx disagrees");
}

/* g.exact and rtq_filter_grid_fill: the x of every row again, bit for bit,
 * from blocks of odd and even lengths (the vector loops' tails), and exact
 * turning off for a value within the tolerance but off the grid, or -0
 * where the grid gives +0. */
static void test_grid_exact(void)
{
    enum { N = 1001 };
    static double rows[2 * N], x[N];
    for (size_t i = 0; i < N; i++) {
        rows[2 * i] = -12.5 + (double)i * 0.1;
        rows[2 * i + 1] = 1;
    }
    rtq_filter_grid g;
    rtq_filter_grid_init(&g, 0.1, "t.rtq");      /* dx of the rows' formula */
    int ok = 1;
    for (size_t i = 0, m = 1; i < N; i += m, m = m % 7 + 2)
        ok &= rtq_filter_grid_check(&g, rows + 2 * i, i + m > N ? N - i : m, 2) == RTQ_SUCCESS;
    rtq_test_true(ok && g.exact, "x0 + i dx rows are exact");
    rtq_filter_grid_fill(&g, 0, 500, x, 1);
    rtq_filter_grid_fill(&g, 500, N - 500, x + 500, 1);
    rtq_test_true(memcmp(x, rows, sizeof(double)) == 0, "fill: row 0");
    int same = 1;
    for (size_t i = 0; i < N; i++)
        same &= memcmp(&x[i], &rows[2 * i], sizeof x[i]) == 0 &&
                memcmp(&x[i], &(double){rtq_filter_grid_x(&g, i)}, sizeof x[i]) == 0;
    rtq_test_true(same, "fill and grid_x give every x bit for bit");

    rtq_filter_grid_init(&g, 0, "t.rtq");      /* dx = x1 - x0 is not 0.1 */
    rtq_filter_grid_check(&g, rows, N, 2);
    rtq_test_true(!g.exact, "dx from two rows that is not the formula's: not exact");
    rows[2 * 600] = nextafter(rows[2 * 600], 1e9);     /* within the tolerance */
    rtq_filter_grid_init(&g, 0.1, "t.rtq");
    rtq_test_int(rtq_filter_grid_check(&g, rows, N, 2), RTQ_SUCCESS, "one ulp off passes");
    rtq_test_true(!g.exact, "one ulp off is not exact");

    double z[] = {-0.5, 0, -0.25, 0, -0.0, 0, 0.25, 0, 0.5, 0};
    rtq_filter_grid_init(&g, 0.25, "t.rtq");
    rtq_test_int(rtq_filter_grid_check(&g, z, 5, 2), RTQ_SUCCESS, "-0 on the grid passes");
    rtq_test_true(!g.exact, "-0 where the grid gives +0 is not exact");
    z[4] = 0.0;
    rtq_filter_grid_init(&g, 0.25, "t.rtq");
    rtq_filter_grid_check(&g, z, 5, 2);
    rtq_test_true(g.exact, "+0 is exact");
}

/* ------------------------------------------------------------ sliding */

/* Push n rows of ncols in blocks of `block` rows; collect outputs. */
static size_t push_all(rtq_sliding *s, const double *rows, size_t n, size_t ncols,
                       size_t block, double *out)
{
    size_t total = 0;
    for (size_t i = 0; i < n; i += block) {
        const double *o;
        size_t m;
        rtq_sliding_push(s, rows + i * ncols, n - i < block ? n - i : block, &o, &m);
        if (m > 0)             /* no rows yet: o may be NULL */
            memcpy(out + total * ncols, o, m * ncols * sizeof *o);
        total += m;
    }
    return total;
}

static void test_sliding_mean_sine(void)
{
    static const double dxs[] = {0.25, 0.1, 0.05};
    for (size_t d = 0; d < 3; d++) {
        double dx = dxs[d];
        size_t n = (size_t)(100 / dx) + 1;
        double *rows = malloc(n * 2 * sizeof *rows), *out = malloc(n * 2 * sizeof *out);
        for (size_t i = 0; i < n; i++) {
            rows[2 * i] = (double)i * dx;
            rows[2 * i + 1] = sin(2 * M_PI * rows[2 * i] / 2.0) + 0.0;
        }
        rtq_sliding *s;
        rtq_sliding_alloc(RTQ_SLIDING_MEAN, 2, 2.0, 0.5, dx, &s);
        size_t m = push_all(s, rows, n, 2, 777, out);
        double worst = 0;
        for (size_t i = 0; i < m; i++)
            worst = fmax(worst, fabs(out[2 * i + 1]));
        rtq_test_abs(worst, 0, 1e-12, "2 m sliding mean of a 2 m sine is zero");
        rtq_test_int(m, 197, "windows of 2 m every 0.5 m in 0..100 m");
        rtq_test_rel(out[0], 1.0, 1e-15, "first centre at x0 + L/2");
        rtq_test_rel(out[2 * (m - 1)], 99.0, 1e-15, "last full window");
        rtq_sliding_free(s);

        rtq_sliding_alloc(RTQ_SLIDING_RMS, 2, 2.0, 1.0, dx, &s);
        m = push_all(s, rows, n, 2, n, out);
        worst = 0;
        for (size_t i = 0; i < m; i++)
            worst = fmax(worst, fabs(out[2 * i + 1] - sqrt(0.5)));
        rtq_test_abs(worst, 0, 1e-12, "2 m sliding rms of a unit 2 m sine is 1/sqrt 2");
        rtq_sliding_free(s);
        free(rows);
        free(out);
    }
}

static void test_sliding_linear(void)
{
    /* window 1.3 m on dx = 0.25: partial segments at both ends; the mean of a
     * linear signal over a centred window is its centre value */
    const size_t n = 401;
    double *rows = malloc(n * 2 * sizeof *rows), *out = malloc(n * 2 * sizeof *out);
    for (size_t i = 0; i < n; i++) {
        rows[2 * i] = 5.0 + (double)i * 0.25;
        rows[2 * i + 1] = 3.0 - 0.7 * rows[2 * i];
    }
    rtq_sliding *s;
    rtq_sliding_alloc(RTQ_SLIDING_MEAN, 2, 1.3, 0.3, 0.25, &s);
    size_t m = push_all(s, rows, n, 2, 10, out);
    double worst = 0;
    for (size_t i = 0; i < m; i++)
        worst = fmax(worst, fabs(out[2 * i + 1] - (3.0 - 0.7 * out[2 * i])));
    rtq_test_abs(worst, 0, 1e-12, "sliding mean of a linear signal = centre value");
    rtq_test_rel(out[0], 5.65, 1e-15, "first centre 5 + 1.3/2");
    rtq_test_int(m, (size_t)floor((100 - 1.3) / 0.3) + 1, "number of full windows");
    rtq_sliding_free(s);

    rows[2 * 100 + 1] = NAN;                 /* x = 30 */
    rtq_sliding_alloc(RTQ_SLIDING_MEAN, 2, 1.0, 0.25, 0.25, &s);
    m = push_all(s, rows, n, 2, 64, out);
    int nan_ok = 1;
    for (size_t i = 0; i < m; i++) {
        double c = out[2 * i];
        int covers = c - 0.5 <= 30.0 + 1e-9 && c + 0.5 >= 30.0 - 1e-9;
        nan_ok &= covers == (isnan(out[2 * i + 1]) != 0);
    }
    rtq_test_true(nan_ok, "NaN exactly in the windows that hold the gap");
    rtq_sliding_free(s);

    rtq_test_int(rtq_sliding_alloc(RTQ_SLIDING_MEAN, 2, 0.1, 0.25, 0.25, &s), RTQ_EINVAL,
                 "window shorter than dx");
    rtq_sliding_free(NULL);
    free(rows);
    free(out);
}

/* Issue 16 defects 5 and 6: a step longer than 1e9 gave k / 0 (1/step
 * snapped to 0) and x = NaN; a step far below dx looped without end. */
static void test_sliding_bounds(void)
{
    const size_t n = 1201;
    double *rows = malloc(n * 2 * sizeof *rows), out[4];
    for (size_t i = 0; i < n; i++) {
        rows[2 * i] = (double)i * 0.25;
        rows[2 * i + 1] = 1.0;
    }
    rtq_sliding *s;
    rtq_test_int(rtq_sliding_alloc(RTQ_SLIDING_MEAN, 2, 2.0, 2e9, 0.25, &s), RTQ_SUCCESS,
                 "a step of 2e9");
    size_t m = push_all(s, rows, n, 2, 2, out);
    rtq_test_int(m, 1, "one window in 300 m");
    rtq_test_rel(out[0], 1.0, 1e-15, "its centre is x0 + L/2, not NaN");
    rtq_test_rel(out[1], 1.0, 1e-15, "its mean");
    rtq_sliding_free(s);
    rtq_test_int(rtq_sliding_alloc(RTQ_SLIDING_MEAN, 2, 2.0, 1e-320, 0.25, &s), RTQ_EINVAL,
                 "a step of 1e-320 is refused");
    rtq_test_contains(rtq_error_message(), "dx/1000", "saying the bound");
    rtq_test_int(rtq_sliding_alloc(RTQ_SLIDING_MEAN, 2, 2.0, 0.25 / 1000, 0.25, &s),
                 RTQ_SUCCESS, "dx/1000 is allowed");
    rtq_sliding_free(s);
    rtq_resample *r;
    const double *o;
    rtq_resample_alloc(2, 1e-9, &r);
    rtq_test_int(rtq_resample_push(r, rows, 2, &o, &m), RTQ_EINVAL,
                 "resampling 0.25 m steps at 1e-9 m is refused");
    rtq_resample_free(r);
    free(rows);
}

static void test_resample(void)
{
    /* non-uniform input x_i = 0.05 + 0.3 i + 0.1 sin(i), linear values */
    const size_t n = 300;
    double *rows = malloc(n * 2 * sizeof *rows);
    for (size_t i = 0; i < n; i++) {
        rows[2 * i] = 0.05 + 0.3 * (double)i + 0.1 * sin((double)i);
        rows[2 * i + 1] = -1.5 + 2.25 * rows[2 * i];
    }
    rtq_resample *r;
    rtq_resample_alloc(2, 0.1, &r);
    double worst = 0, first = NAN, last = NAN, prev = -1;
    size_t total = 0;
    int grid = 1;
    for (size_t i = 0; i < n; i += 7) {
        const double *o;
        size_t m;
        rtq_resample_push(r, rows + 2 * i, n - i < 7 ? n - i : 7, &o, &m);
        for (size_t k = 0; k < m; k++) {
            worst = fmax(worst, fabs(o[2 * k + 1] - (-1.5 + 2.25 * o[2 * k])));
            if (isnan(first))
                first = o[0];
            last = o[2 * k];
            grid &= prev < 0 || fabs(o[2 * k] - prev - 0.1) < 1e-12;
            prev = o[2 * k];
        }
        total += m;
    }
    rtq_test_abs(worst, 0, 1e-12, "resampling a linear signal is exact");
    rtq_test_true(grid, "resampled x on a 0.1 grid");
    rtq_test_rel(first, 0.1, 1e-15, "first output at the first multiple of dx >= x0");
    rtq_test_true(last <= rows[2 * (n - 1)] + 1e-12 && last > rows[2 * (n - 1)] - 0.1,
                  "last output within the input");
    rtq_test_int(total, (size_t)floor(rows[2 * (n - 1)] / 0.1 + 1e-9), "output count");
    rtq_resample_free(r);
    rtq_test_int(rtq_resample_alloc(2, 0, &r), RTQ_EINVAL, "resample dx 0");
    rtq_resample_free(NULL);
    free(rows);
}

/* rtq_sliding_array against push on the same rows: windows of up to 32
 * samples and fractional windows bit for bit, a 400-sample window (the
 * running sum) within 1e-13, the same centres and count. */
static void array_case(enum rtq_sliding_kind kind, double length, double step, double tol,
                       const char *desc)
{
    const size_t n = 20000;
    double *rows = malloc(n * 2 * sizeof *rows), *out = malloc(n * 2 * sizeof *out);
    double *v = malloc(n * sizeof *v), *a = malloc(n * sizeof *a);
    unsigned long long r = 99;
    for (size_t i = 0; i < n; i++) {
        r = r * 6364136223846793005ULL + 1442695040888963407ULL;
        v[i] = 1e3 * sin(0.01 * (double)i) + (double)(r >> 40) / 1e4;
        rows[2 * i] = 7.0 + (double)i * 0.25;
        rows[2 * i + 1] = v[i];
    }
    rtq_sliding *s;
    rtq_sliding_alloc(kind, 2, length, step, 0.25, &s);
    size_t m = push_all(s, rows, n, 2, 777, out), na = 0;
    double c0 = 0, worst = 0;
    rtq_test_int(rtq_sliding_array(kind, v, n, 7.0, 0.25, length, step, a, n, &na, &c0),
                 RTQ_SUCCESS, "array");
    rtq_test_int(na, m, "as many values as push");
    for (size_t i = 0; i < m && i < na; i++)
        worst = fmax(worst, fabs(a[i] - out[2 * i + 1]) / fabs(out[2 * i + 1]));
    rtq_test_abs(worst, 0, tol, desc);
    rtq_test_abs(c0, out[0], 0, "first centre as push's");
    rtq_test_int(rtq_sliding_array(kind, v, n, 7.0, 0.25, length, step, a, m - 1, &na, &c0),
                 RTQ_ENUMERIC, "more windows than cap");
    rtq_sliding_free(s);
    free(rows);
    free(out);
    free(v);
    free(a);
}

static void test_sliding_array(void)
{
    array_case(RTQ_SLIDING_MEAN, 2.0, 0.5, 0, "2 m mean every 0.5 m: push's bits");
    array_case(RTQ_SLIDING_RMS, 2.0, 0.5, 0, "2 m rms: push's bits");
    array_case(RTQ_SLIDING_MEAN, 1.3, 0.3, 0, "fractional windows: push's bits");
    array_case(RTQ_SLIDING_RMS, 100.0, 0.5, 1e-13, "100 m rms (running sum) within 1e-13");
    array_case(RTQ_SLIDING_MEAN, 100.0, 0.5, 1e-13, "100 m mean (running sum) within 1e-13");
}

/* rtq_filter_zero_phase2 gives each signal rtq_filter_zero_phase's bits
 * (a low-pass of 2 sections, a band-pass of 4, an odd order's first-order
 * section). */
static void test_zero_phase2(void)
{
    const size_t n = 5000;
    double *x = malloc(4 * n * sizeof *x), *y = x + n, *x1 = y + n, *y1 = x1 + n;
    rtq_filter *f[3] = {NULL, NULL, NULL};
    rtq_filter_butter(RTQ_FILTER_LOWPASS, 4, 0.1, 0, &f[0]);
    rtq_filter_butter(RTQ_FILTER_BANDPASS, 4, 0.01, 0.2, &f[1]);
    rtq_filter_butter(RTQ_FILTER_LOWPASS, 3, 0.05, 0, &f[2]);
    for (size_t k = 0; k < 3; k++) {
        for (size_t i = 0; i < n; i++) {
            x[i] = x1[i] = sin(0.3 * (double)i) + 0.01 * (double)(i % 17);
            y[i] = y1[i] = cos(0.05 * (double)i) * 1e4 - 3.0;
        }
        size_t pad = rtq_filter_padlen(f[k]);
        rtq_test_int(rtq_filter_zero_phase2(f[k], x, y, n, pad), RTQ_SUCCESS, "pair");
        rtq_filter_zero_phase(f[k], x1, n, 1, pad);
        rtq_filter_zero_phase(f[k], y1, n, 1, pad);
        rtq_test_true(memcmp(x, x1, n * sizeof *x) == 0 && memcmp(y, y1, n * sizeof *y) == 0,
                      "the pair gives each signal's own bits");
        rtq_test_int(rtq_filter_zero_phase2(f[k], x, y, pad, pad), RTQ_EDATA, "too short");
        rtq_filter_free(f[k]);
    }
    free(x);
}

/* Reference application: section after section over the whole record, the
 * transposed direct form II written out as in docs/filters.md. */
static void apply_reference(const rtq_filter *f, double *x, size_t n, size_t stride)
{
    for (size_t s = 0; s < f->nsec; s++) {
        const rtq_sos *c = &f->sec[s];
        double z1 = 0, z2 = 0;
        for (size_t k = 0; k < n; k++) {
            double v = x[k * stride], y = c->b0 * v + z1;
            z1 = c->b1 * v - c->a1 * y + z2;
            z2 = c->b2 * v - c->a2 * y;
            x[k * stride] = y;
        }
    }
}

/* rtq_filter_apply groups and pipelines sections (up to four per pass over
 * the record) and must still give the reference's bits: every section count
 * 1..12 (groups of 4 and each remainder), records shorter than the pipeline
 * (n = 1..5), a record in blocks of 1, 2, 3 and 7 samples (state carried
 * over mid-pipeline), strided. */
static void test_grouped_bits(void)
{
    const size_t n = 301, stride = 3;
    double *x = malloc(n * stride * sizeof *x), *want = malloc(n * stride * sizeof *want);
    int same_all = 1, same_short = 1, same_blocks = 1;
    for (int order = 1; order <= 12; order++) {
        rtq_filter *f;
        if (order % 2)
            rtq_filter_butter(RTQ_FILTER_LOWPASS, order, 0.07, 0, &f);
        else
            rtq_filter_butter(RTQ_FILTER_BANDPASS, order / 2 + order % 4, 0.02, 0.3, &f);
        const size_t lens[] = {1, 2, 3, 4, 5, n};
        for (size_t li = 0; li < 6; li++) {
            size_t len = lens[li];
            for (size_t i = 0; i < n * stride; i++)
                x[i] = want[i] = sin(0.37 * (double)i) + 1e-3 * (double)(i % 11);
            apply_reference(f, want, len, stride);
            rtq_filter_state *st;
            rtq_filter_state_alloc(f, &st);
            rtq_filter_apply(f, st, x, len, stride);
            int same = memcmp(x, want, n * stride * sizeof *x) == 0;
            if (len < n)
                same_short &= same;
            else
                same_all &= same;
            rtq_filter_state_free(st);
        }
        static const size_t blocks[] = {1, 2, 3, 7};
        for (size_t b = 0; b < 4; b++) {
            for (size_t i = 0; i < n * stride; i++)
                x[i] = want[i] = cos(0.11 * (double)i) - 0.5;
            apply_reference(f, want, n, stride);
            rtq_filter_state *st;
            rtq_filter_state_alloc(f, &st);
            for (size_t i = 0; i < n; i += blocks[b])
                rtq_filter_apply(f, st, x + i * stride,
                                 n - i < blocks[b] ? n - i : blocks[b], stride);
            same_blocks &= memcmp(x, want, n * stride * sizeof *x) == 0;
            rtq_filter_state_free(st);
        }
        rtq_filter_free(f);
    }
    rtq_test_true(same_all, "grouped sections: the reference's bits, 1..12 sections");
    rtq_test_true(same_short, "grouped sections: records of 1..5 samples");
    rtq_test_true(same_blocks, "grouped sections: blocks of 1, 2, 3, 7 samples");
    free(x);
    free(want);
}

int main(void)
{
    test_sliding_bounds();
    test_design();
    test_errors();
    test_padlen();
    test_measured_cutoff();
    test_zero_phase_symmetric();
    test_band_sines();
    test_streaming_and_steady();
    test_brickwall();
    test_grid();
    test_grid_exact();
    test_sliding_mean_sine();
    test_sliding_linear();
    test_resample();
    test_sliding_array();
    test_zero_phase2();
    test_grouped_bits();
    return rtq_test_summary();
}
