/* rtq_modal_hqr.h — eigenvalues only of a small dense real matrix, for the
 * root locus and the critical-speed scan (rtq_modal.c; docs/vehicle-models.md
 * §3, root locus). Private to the library.
 *
 * LAPACK's dgeev with no vectors is dgebal + dgehrd + dhseqr; for the
 * orders of a vehicle block (tens of states) dhseqr runs dlahqr, whose
 * time goes largely into helper calls (dlarfg, dnrm2, dlapy2, dlamch) for
 * 3-element reflectors. Here balancing, the Hessenberg reduction and the
 * double-shift QR iteration are written out (the programs link the
 * reference BLAS, whose unblocked dgemv/dger made dgehrd a third of the
 * root locus: docs/performance.md).
 */
#ifndef RTQ_MODAL_HQR_H
#define RTQ_MODAL_HQR_H

#include <stddef.h>

/* Balance A (n x n, column-major) in place by a diagonal similarity of
 * powers of 2, so that row and column 1-norms (diagonal excluded) are
 * within a factor 2 [B. N. Parlett, C. Reinsch, Balancing a matrix for
 * calculation of eigenvalues and eigenvectors, Numer. Math. 13 (1969)
 * 293-304, algorithm "balance" without the permutation step]. Scaling by
 * powers of 2 is exact: the eigenvalues are unchanged bit for bit; only
 * the rounding of what follows improves. A row or column without
 * off-diagonal entries is left alone. */
void rtq_hqr_balance(double *A, size_t n);

/* Reduce A (n x n, column-major) in place to upper Hessenberg form by the
 * similarity of n - 2 Householder reflectors [Golub and Van Loan,
 * Algorithm 7.4.2; the reflectors as LAPACK's dlarfg, the order of
 * LAPACK's dgehd2: each from the right, then from the left]. Entries below
 * the subdiagonal become 0; the transformation is not kept (eigenvalues
 * only). w: n doubles of workspace. */
void rtq_hqr_hessenberg(double *A, size_t n, double *w);

/* Eigenvalues of the upper Hessenberg matrix H (n x n, column-major; the
 * entries below the first subdiagonal are ignored and overwritten) by the
 * Francis double-shift QR iteration, updating only the active window
 * (eigenvalues only) [G. H. Golub, C. F. Van Loan, Matrix Computations,
 * 4th ed. 2013, Algorithms 7.5.1 and 7.5.2; deflation test of M. Ahues,
 * F. Tisseur, LAPACK Working Note 122 (1997); exceptional shifts after 10
 * and 20 iterations without deflation]. A complex pair is stored with the
 * positive imaginary part first. Returns 0, or -1 if an eigenvalue did not
 * converge in 30 n iterations (the caller then falls back to LAPACK). */
int rtq_hqr_eigenvalues(double *H, size_t n, double *wr, double *wi);

#endif
