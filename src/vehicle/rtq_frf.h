/* rtq_frf.h — frequency response functions of linear vehicle models and
 * response PSDs from track PSDs (docs/vehicle-models.md).
 *
 * For harmonic track input r(s) = exp(i 2 pi n s) in channel ch the input at
 * wheelset i (position x_i forward of the reference) is exp(i w t) exp(i w x_i/v):
 * the leading wheelset sees the irregularity first [compendium §5.1.3]. The
 * FRF of output o to channel ch sums the per-wheelset responses with these
 * delays (wheelbase filtering):
 *     (K - w^2 M + i w C + sum_series S_j g_j^T g_j) X = Bk + i w Bc + ...
 *     H_o,ch(f) = sum_i y_o(X, column (i, ch)) exp(i w x_i / v).
 * Response PSD (one-sided, per Hz), the channels taken as independent:
 *     S_o(f) = sum_ch |H_o,ch(f)|^2 G_ch(n = f/v) / v      [compendium §5.4, eq. 5-61]
 * with G_ch the one-sided track PSD per 1/m (rtq_spectrum.h: a model or a
 * measured spectrum).
 * Method (docs/vehicle-models.md §4): each connected component of the DOFs
 * in first-order form through the real Schur form of its state matrix,
 * made once in rtq_frf_alloc (rtq_schur.h; Laub 1981), so a frequency
 * costs a quasi-triangular back substitution; the dense solve of D at
 * f = 0 and for a component without a Schur form (a DOF without mass).
 */
#ifndef RTQ_FRF_H
#define RTQ_FRF_H

#include <complex.h>
#include <stddef.h>
#include "rtq_spectrum.h"
#include "rtq_track.h"
#include "rtq_vehicle.h"

typedef struct rtq_frf rtq_frf;

/* Linearise v at speed (m/s) and allocate the workspace; *w is NULL on
 * error. The workspace borrows v (wheelset positions, output definitions),
 * which must outlive it; spectra are borrowed only for the call that takes
 * them. A workspace is not thread-safe (it holds solver buffers). */
int rtq_frf_alloc(const rtq_vehicle *v, double speed, rtq_frf **w);
void rtq_frf_free(rtq_frf *w);                        /* accepts NULL */

double rtq_frf_speed(const rtq_frf *w);
size_t rtq_frf_noutputs(const rtq_frf *w);
/* Whether track channel ch acts on the model at all. */
int rtq_frf_channel_used(const rtq_frf *w, enum rtq_channel ch);

/* Restrict response PSDs and band variances to the channels with use[ch]
 * non-zero (all four by default), e.g. for the contribution of one channel. */
void rtq_frf_set_channels(rtq_frf *w, const int use[RTQ_NCHANNELS]);

/* H[o * RTQ_NCHANNELS + ch] at frequency f >= 0 (Hz) for every output of
 * the model. RTQ_ENUMERIC if the dynamic stiffness matrix is singular. */
int rtq_frf_eval(rtq_frf *w, double f, double complex *H);

/* The same at the nf frequencies f[j]: H[(j * noutputs + o) * RTQ_NCHANNELS
 * + ch], bit for bit what nf calls of rtq_frf_eval give, several
 * frequencies solved together (rtq_schur.h lanes: T is read once for all
 * of them). On error the status and message of the first frequency whose
 * rtq_frf_eval fails; H is then undefined. */
int rtq_frf_eval_many(rtq_frf *w, size_t nf, const double *f, double complex *H);

/* The same on the grid f_j = f0 + j df (the expression as written), j =
 * j0 .. j0 + nf - 1: H[((j - j0) * noutputs + o) * RTQ_NCHANNELS + ch].
 * The delays e^{i w_j x_i/v} are taken by rotation, e_j = e_{j-1}
 * e^{i (2 pi df) x_i/v}, afresh (cexp) at every j that is a multiple of
 * RTQ_FRF_ANCHOR: at those j, H is rtq_frf_eval's bit for bit; between
 * them each delay differs from cexp by at most about 3.3 k eps after k
 * rotations (k < RTQ_FRF_ANCHOR; one rounded complex product each,
 * Brent, Percival and Zimmermann, Math. Comp. 76 (2007) 1469-1481, plus
 * r's own rounding) — below 1e-14, of the order of the rounding of w x/v
 * itself — and the outputs by as much relative to their size. The result
 * does not depend on how a grid is split into calls. RTQ_EINVAL for
 * f0 < 0 or df <= 0; otherwise as rtq_frf_eval_many. */
#define RTQ_FRF_ANCHOR 16
int rtq_frf_eval_grid(rtq_frf *w, double f0, double df, size_t j0, size_t nf,
                      double complex *H);

/* S[o] at f > 0 (Hz) for the track spectrum s evaluated at n = f/v (a
 * channel it lacks counts as 0). RTQ_EINVAL for f not > 0; the spectrum's
 * error outside a measured range (RTQ_EDATA). */
int rtq_frf_response_psd(rtq_frf *w, const rtq_spectrum *s, double f, double *S);

/* Variance of each output over [f1, f2] (Hz, 0 < f1 < f2) of the response
 * PSD for spectrum s, by GSL adaptive integration, relative accuracy 1e-8,
 * independent of any frequency grid: QAG (21-point Gauss-Kronrod) for a
 * model; QAGP for a tabulated spectrum, with its nodes (f = v n_k) as break
 * points so that each piece is smooth. */
int rtq_frf_band_variance(rtq_frf *w, const rtq_spectrum *s, double f1, double f2,
                          double *var);

/* Whether the spectrum can be evaluated over [f1, f2] (Hz) at the
 * workspace's speed (rtq_spectrum_covers on n = f/v): RTQ_SUCCESS, or
 * RTQ_EDATA "measured track PSD covers f = A..B Hz at V m/s, needed
 * f = C..D Hz" for a measured spectrum whose range is an error outside. */
int rtq_frf_check_coverage(const rtq_frf *w, const rtq_spectrum *s, double f1, double f2);

#endif
