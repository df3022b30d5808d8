/* rtq_schur.h — the real Schur form of a state matrix, for solving
 * (s I - A) x = b at many complex shifts s (frequency responses).
 *
 * A = D Z T Z^T D^-1 with D a diagonal scaling by powers of 2 (LAPACK
 * dgebal, job 'S'), Z orthogonal and T quasi-upper-triangular (dgees: 1 x 1
 * blocks for real eigenvalues, standardised 2 x 2 blocks for complex pairs).
 * Then
 *     x = D Z y,   (s I - T) y = Z^T D^-1 b,
 * and the triangular solve costs n^2/2 real-by-complex multiply-adds per
 * shift instead of an O(n^3) factorisation: the factorisation is done once.
 * This is Laub's method for multivariable frequency responses (A. J. Laub,
 * "Efficient multivariable frequency response computations", IEEE Trans.
 * Automatic Control 26(2), 1981) with the Schur form in place of the
 * Hessenberg form: the form costs more to compute once (the QR iteration)
 * and then saves the elimination at each shift, since T is already
 * triangular; both reductions are orthogonal, hence backward stable.
 */
#ifndef RTQ_SCHUR_H
#define RTQ_SCHUR_H

#include <complex.h>
#include <stddef.h>

/* C11's CMPLX (x + iy, without the arithmetic of x + I*y, which is wrong
 * for an infinite y). glibc's <complex.h> defines it for GCC only; clang
 * (the fuzz build) has the same builtin. */
#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

typedef struct {
    size_t n;
    double *T;      /* n x n, column-major, quasi-upper-triangular */
    double *Z;      /* n x n, column-major, orthogonal */
    double *d;      /* n: the balancing scale D (powers of 2) */
} rtq_schur;

/* Schur form of the n x n matrix A (row-major; copied, not kept).
 * RTQ_ENUMERIC if the QR iteration does not converge or A is not finite,
 * RTQ_EINVAL for n = 0. */
int rtq_schur_alloc(size_t n, const double *A, rtq_schur **out);
void rtq_schur_free(rtq_schur *s);                      /* accepts NULL */

/* Solve (shift I - T) y = c in place (c: n, y on return). RTQ_ENUMERIC
 * if shift I - T is exactly singular (shift an eigenvalue as computed);
 * near an eigenvalue the solution is large, as the exact one is. */
int rtq_schur_shifted_solve(const rtq_schur *s, double complex shift, double complex *c);

/* c[0..m) += t[0..m) x: the solve's kernel, also the way to take a
 * right-hand side to the Schur basis one input row at a time. */
void rtq_schur_axpy(size_t m, const double *restrict t, double complex x,
                    double complex *restrict c);

/* Lanes: RTQ_SCHUR_LANES right-hand sides, each with its own shift, solved
 * together, so that every element of T is loaded once for all of them and
 * the inner loops run over lanes (vectors of 4 doubles) instead of the
 * interleaved complex pairs. Layout of a lane vector of m elements: element
 * k of lane p is y[2 L k + p] (real part) and y[2 L k + L + p] (imaginary
 * part), L = RTQ_SCHUR_LANES. Each lane gets the same operations in the
 * same order as the one-vector functions above, hence the same bits. */
#define RTQ_SCHUR_LANES 4

/* The lanes' shifts shift_re[p] + i shift_im[p]; RTQ_ENUMERIC if a lane's
 * shifted form is exactly singular (the other lanes are still solved). */
int rtq_schur_shifted_solve_lanes(const rtq_schur *s, const double *shift_re,
                                  const double *shift_im, double *y);

/* y[0..m) += t[0..m) x for every lane, x the 2 L parts of one element
 * (x[p] real, x[L + p] imaginary). */
void rtq_schur_axpy_lanes(size_t m, const double *restrict t, const double *restrict x,
                          double *restrict y);

/* y += t[0] x[0], then y += t[1] x[1], ... for r < nr, every lane: the
 * bits of nr rtq_schur_axpy_lanes calls in that order, with one pass over
 * y per two rows. */
void rtq_schur_axpy_rows_lanes(size_t m, size_t nr, const double *const *t,
                               const double *const *x, double *restrict y);

/* x = sum_k t[k] y[k] for every lane (x: 2 L parts), summed in k order;
 * rtq_schur_dot is the same for one interleaved complex vector. */
void rtq_schur_dot_lanes(size_t m, const double *restrict t, const double *restrict y,
                         double *restrict x);
double complex rtq_schur_dot(size_t m, const double *restrict t,
                             const double complex *restrict y);

#endif
