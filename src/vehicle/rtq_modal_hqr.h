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

/* Reduce A (n x n, column-major) in place to upper Hessenberg form H =
 * Q^T A Q by Householder reflectors [Golub & Van Loan, 4th ed., Algorithm
 * 7.4.2; the reflector as LAPACK's dlarfg, applied from the right, then
 * the left, as dgehd2]. Entries below the subdiagonal become 0; Q is not
 * kept (eigenvalues only). work: n doubles. Written out (not dgehrd)
 * because at the orders of a vehicle block (tens of states) dgehrd runs
 * the unblocked dgehd2, whose dgemv/dger calls are only as fast as the
 * BLAS they are linked with: with the reference BLAS, a third of the root
 * locus. Four columns per pass over the rows, dot products in four
 * partial sums: 1.5x the plain loops; the same bits from every clone
 * (nothing reassociated: the partial sums are fixed in the source). */
void rtq_hqr_hessenberg(double *A, size_t n, double *work);

/* Eigenvalues of the upper Hessenberg matrix H (n x n, column-major; the
 * entries below the first subdiagonal are ignored and overwritten) by the
 * Francis double-shift QR iteration, updating only the active window
 * (eigenvalues only) [G. H. Golub, C. F. Van Loan, Matrix Computations,
 * 4th ed. 2013, Algorithms 7.5.1 and 7.5.2; deflation test of M. Ahues,
 * F. Tisseur, LAPACK Working Note 122 (1997); exceptional shifts after 10
 * and 20 iterations without deflation]. A complex pair is stored with the
 * positive imaginary part first. work: 3 n doubles. Returns 0, or -1 if an
 * eigenvalue did not converge in 30 n iterations (the caller then falls
 * back to LAPACK). */
int rtq_hqr_eigenvalues(double *H, size_t n, double *wr, double *wi, double *work);

/* The scans of a state matrix before its blocks are solved, here for the
 * -O3 vectorisation of this file (branch-free loops over N^2 entries):
 * rtq_hqr_max_abs sets *amax = max |a_i| of a[0 .. count-1] and returns
 * 1, or 0 if an entry is NaN or infinite; rtq_hqr_pattern stores a_i != 0
 * in pat[i] and returns 1 if pat held that pattern already. */
int rtq_hqr_max_abs(const double *a, size_t count, double *amax);
int rtq_hqr_pattern(const double *a, size_t count, unsigned char *pat);

#endif
