/* rtq_modal.h — eigenvalues of a linear vehicle model, mode shapes, root
 * locus and hunting critical speed (docs/vehicle-models.md).
 *
 * The first-order system u' = A u of rtq_vehicle_state_matrix is solved with
 * LAPACKE dgeev [compendium §5.2, eq. 5-22]. Per mode: lambda,
 * f0 = |lambda|/2pi, zeta = -Re lambda/|lambda|, fd = |Im lambda|/2pi
 * [docs/references.md §V4]. One mode per complex-conjugate pair (Im > 0) and
 * one per real eigenvalue, sorted by f0.
 */
#ifndef RTQ_MODAL_H
#define RTQ_MODAL_H

#include <complex.h>
#include <stddef.h>
#include "rtq_vehicle_linear.h"

typedef struct {
    double re, im;        /* eigenvalue, 1/s (im >= 0) */
    double freq_hz;       /* |lambda| / 2 pi */
    double fd_hz;         /* |Im lambda| / 2 pi */
    double damping;       /* -Re lambda / |lambda|; NaN for lambda = 0 */
    size_t dominant;      /* DOF with the largest share M_ii |phi_i|^2 */
} rtq_mode;

typedef struct rtq_modal rtq_modal;

/* Workspace for systems of up to nstates first-order states; it borrows
 * nothing (each call passes the system it solves; it keeps copies of the
 * blocks of the last eigenvalue call). RTQ_ENOMEM. */
int rtq_modal_alloc(size_t nstates, rtq_modal **out);
void rtq_modal_free(rtq_modal *w);                  /* accepts NULL */

/* All modes of lin into modes[] (room for nstates), their count in *nmodes.
 * shapes (may be NULL): nmodes x n complex, the DOF part of each
 * eigenvector scaled so that its dominant DOF is 1 (phase 0).
 * RTQ_ENUMERIC if dgeev fails, RTQ_EINVAL if lin is larger than w. */
int rtq_modal_solve(rtq_modal *w, const rtq_vehicle_linear *lin, rtq_mode *modes,
                    size_t *nmodes, double complex *shapes);

/* The same without eigenvectors, for root loci: dominant is (size_t)-1.
 * The state matrix is split into the diagonal blocks of its block
 * triangular form (strongly connected components; searched again only
 * when the zero pattern of A changes), each solved by balancing,
 * Hessenberg reduction and a double-shift QR (rtq_modal_hqr.h); a block equal
 * bit for bit to one of the previous call on w (a part of the model that
 * does not depend on the speed) reuses its eigenvalues. The eigenvalues
 * agree with rtq_modal_solve's to rounding (about 1e-14 of max |lambda|),
 * not bit for bit. */
int rtq_modal_eigenvalues(rtq_modal *w, const rtq_vehicle_linear *lin, rtq_mode *modes,
                          size_t *nmodes);

/* The largest real part over the modes with |lambda| above a rigid-body
 * threshold (1e-7 of the largest |A_ij|): > 0 means unstable. */
int rtq_modal_max_real(rtq_modal *w, const rtq_vehicle *v, double speed, double *max_re);

enum rtq_critical_outcome {
    RTQ_CRITICAL_FOUND = 0,        /* stable at vmin, unstable below vmax */
    RTQ_CRITICAL_UNSTABLE_AT_VMIN, /* no stable speed at vmin */
    RTQ_CRITICAL_STABLE_TO_VMAX    /* stable over the whole scan */
};

/* Hunting critical speed: scan [vmin, vmax] (m/s) by step for the first
 * speed whose max_real > 0, then bisect the bracket until it is narrower
 * than tol (m/s) or as narrow as double precision allows (a tol below it
 * ends there, not in an endless loop); *vc is the bracket's midpoint (NaN
 * if not found). More than RTQ_MODAL_MAX_SCAN scan steps is RTQ_EINVAL. */
#define RTQ_MODAL_MAX_SCAN 1000000
int rtq_modal_critical_speed(const rtq_vehicle *v, double vmin, double vmax, double step,
                             double tol, double *vc, enum rtq_critical_outcome *outcome);

#endif
