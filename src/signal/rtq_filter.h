/* rtq_filter.h — digital filters on uniformly sampled signals: Butterworth
 * low-, high- and band-pass designs as cascades of second-order sections,
 * causal (streaming) and zero-phase (forward-backward) application, an FFT
 * brick-wall band-pass, and the uniform-spacing check that filters need.
 *
 * Frequencies are normalised: f = (cycles per unit of x) * dx, so that the
 * Nyquist frequency is 0.5 whatever the domain (space: 1/m * m; time: Hz * s).
 * The derivation of the design is in docs/filters.md.
 *
 * Ownership: an rtq_filter owns its sections; an rtq_filter_state keeps no
 * pointer to the filter it was sized for (the filter is passed again to
 * every call), but must only be used with that filter or one with the same
 * number of sections.  Constructors return a status and the object through
 * their last parameter (NULL on failure); the _free functions accept NULL.
 */
#ifndef RTQ_FILTER_H
#define RTQ_FILTER_H

#include <stddef.h>

/* One second-order section, a0 = 1:
 *   H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)
 * A first-order section has b2 = a2 = 0. */
typedef struct {
    double b0, b1, b2, a1, a2;
} rtq_sos;

/* A cascade of sections; any linear filter expressible as SOS (weighting
 * filters of other modules, too) can be applied with the functions below. */
typedef struct {
    size_t nsec;
    rtq_sos *sec;
} rtq_filter;

enum rtq_filter_type {
    RTQ_FILTER_LOWPASS = 0,
    RTQ_FILTER_HIGHPASS = 1,
    RTQ_FILTER_BANDPASS = 2
};

/* nsec sections, zeroed. RTQ_ENOMEM. */
int rtq_filter_alloc(size_t nsec, rtq_filter **out);
void rtq_filter_free(rtq_filter *f);         /* accepts NULL */

/* Butterworth design of prototype order `order` (>= 1; a band-pass has
 * 2*order poles, as in scipy.signal.butter). f1 is the -3.01 dB cut-off of a
 * low- or high-pass; f1 < f2 are the band edges of a band-pass (f2 ignored
 * otherwise). Normalised frequencies, 0 < f < 0.5. RTQ_EINVAL on bad input. */
int rtq_filter_butter(enum rtq_filter_type type, int order, double f1, double f2,
                      rtq_filter **out);

/* Complex frequency response at normalised frequency fn: *re + i *im. */
void rtq_filter_response(const rtq_filter *f, double fn, double *re, double *im);

/* Causal filtering state: two delays per section (transposed direct form II). */
typedef struct {
    size_t nsec;
    double *z;      /* z[2*s], z[2*s+1] for section s */
} rtq_filter_state;

/* A zero state for filter f. RTQ_ENOMEM. */
int rtq_filter_state_alloc(const rtq_filter *f, rtq_filter_state **out);
void rtq_filter_state_free(rtq_filter_state *s);                /* accepts NULL */

/* Set the state to the steady state reached after a constant input x0 for
 * ever (scipy.signal.sosfilt_zi(sos) * x0). */
void rtq_filter_state_steady(const rtq_filter *f, rtq_filter_state *s, double x0);

/* Filter n samples x[0], x[stride], ... in place, continuing from state s:
 * successive calls on consecutive blocks give the result of one call. */
void rtq_filter_apply(const rtq_filter *f, rtq_filter_state *s,
                      double *x, size_t n, size_t stride);

/* Edge padding of scipy.signal.sosfiltfilt: 3 * (2*nsec + 1 - m), m the
 * number of first-order sections. */
size_t rtq_filter_padlen(const rtq_filter *f);

/* Zero-phase forward-backward filtering of n samples (stride apart) in place,
 * with odd extension of padlen samples at each end and steady-state initial
 * conditions, exactly as scipy.signal.sosfiltfilt(padtype='odd'). Requires
 * n > padlen (RTQ_EDATA otherwise); RTQ_ENOMEM. */
int rtq_filter_zero_phase(const rtq_filter *f, double *x, size_t n,
                          size_t stride, size_t padlen);

/* The same for two contiguous signals x and y of n samples each, filtered
 * together (the two recursions interleaved: nearly twice the throughput of
 * two calls on a processor that waits on each recursion's latency); each
 * result equal to rtq_filter_zero_phase's, bit for bit. */
int rtq_filter_zero_phase2(const rtq_filter *f, double *x, double *y, size_t n,
                           size_t padlen);

/* Brick-wall band-pass by FFT over the whole record (FFTW): the DFT bins at
 * normalised frequency k/n outside [f1, f2] are zeroed (f1 = 0 keeps the
 * mean; f2 >= 0.5 keeps up to Nyquist). The record is treated as one period.
 * n >= 2. RTQ_EINVAL, RTQ_ENOMEM. */
int rtq_filter_brickwall(double *x, size_t n, size_t stride, double f1, double f2);

/* Uniform-spacing check of column 0, block by block. dx <= 0 means "take dx
 * from the first two rows". A row whose x differs from x0 + i*dx by more
 * than 1e-6*dx is RTQ_EDATA ("x not uniform: ... (name, row r)"). */
typedef struct {
    double x0, dx;
    size_t n;          /* rows seen */
    int exact;         /* every x seen is rtq_filter_grid_x(g, row), bit for bit */
    const char *name;  /* stream name for messages */
} rtq_filter_grid;

void rtq_filter_grid_init(rtq_filter_grid *g, double dx, const char *name);
int rtq_filter_grid_check(rtq_filter_grid *g, const double *rows, size_t nrows,
                          size_t ncols);

/* x of row i on the grid: x0 for row 0, else x0 + i*dx (what the check
 * compares with). Where g->exact, this is the input's x, so a tool that
 * holds a whole record need not keep that column. */
double rtq_filter_grid_x(const rtq_filter_grid *g, size_t i);

/* rtq_filter_grid_x of rows first .. first + n - 1 into x[0], x[stride], ... */
void rtq_filter_grid_fill(const rtq_filter_grid *g, size_t first, size_t n, double *x,
                          size_t stride);

#endif
