/* rtq_modal.c — eigen-analysis of linear vehicle models (LAPACKE dgeev). */
#include "rtq_modal.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_blas.h"
#include "rtq_error.h"
#include "rtq_modal_hqr.h"

/* Eigenvalues without vectors go block by block (docs/vehicle-models.md
 * §3, root locus). The states are split into the strongly connected components of
 * the graph of A (an edge i -> j where A_ij != 0): ordered by the
 * components' topological order, A is block upper triangular, so its
 * eigenvalues are those of the diagonal blocks [Golub & Van Loan, Matrix
 * Computations, 4th ed. 2013, §7.1.1 (block triangular spectra) and
 * §7.5.7 (the permutation step of balancing, which finds the 1 x 1 blocks
 * only)]. A vehicle whose vertical and lateral motions do not couple gives
 * two blocks, and a block without creep does not depend on the speed: the
 * blocks of the last call are kept with their eigenvalues, and a block
 * equal bit for bit to a kept one is not solved again (the same input
 * gives the same result: LAPACK is deterministic on one thread). */
typedef struct {
    size_t start, size;        /* states perm[start .. start + size) */
} block;

typedef struct {               /* the blocks of one call, their eigenvalues */
    size_t nblk;
    block *blk;                /* cap */
    size_t *states;            /* cap: the states of the blocks, by block */
    size_t *off;               /* cap: offset of block b's entries in A */
    double *A;                 /* cap^2: each block column-major */
    double *wr, *wi;           /* cap: eigenvalues, by block */
} block_set;

struct rtq_modal {
    size_t cap;
    double *A, *wr, *wi, *vr;
    size_t *order;
    rtq_mode *tmp;
    double amax;               /* largest |A_ij| of the last solve */
    /* Tarjan's components: DFS index, low link, next column, path, stack */
    size_t *idx, *low, *next, *path, *stk;
    unsigned char *on;         /* on stk */
    block_set set[2];          /* this call's blocks and the last call's */
    int cur;
    unsigned char *pat;        /* cap^2: A_ij != 0 of the last call's A */
    size_t pat_n;              /* its order; 0: none (set[!cur] not its blocks) */
    double *Ab, *work;         /* dgeev's copy of a block, its work */
    size_t lwork;
};

static void block_set_free(block_set *b)
{
    free(b->blk); free(b->states); free(b->off); free(b->A); free(b->wr); free(b->wi);
}

static int block_set_alloc(block_set *b, size_t n)
{
    b->nblk = 0;
    b->blk = malloc(n * sizeof *b->blk);
    b->states = malloc(n * sizeof *b->states);
    b->off = malloc(n * sizeof *b->off);
    b->A = malloc(n * n * sizeof *b->A);
    b->wr = malloc(n * sizeof *b->wr);
    b->wi = malloc(n * sizeof *b->wi);
    return b->blk && b->states && b->off && b->A && b->wr && b->wi ? 0 : -1;
}

void rtq_modal_free(rtq_modal *w)
{
    if (!w)
        return;
    free(w->A); free(w->wr); free(w->wi); free(w->vr); free(w->order); free(w->tmp);
    free(w->idx); free(w->low); free(w->next); free(w->path); free(w->stk); free(w->on);
    block_set_free(&w->set[0]);
    block_set_free(&w->set[1]);
    free(w->Ab); free(w->work); free(w->pat);
    free(w);
}

/* LAPACK work for up to cap states: dgeev's optimum (eigenvalues only;
 * it grows with the order, so the query at cap covers every block), at
 * least the n doubles of rtq_hqr_hessenberg and the 3 n of rtq_hqr_eigenvalues. */
static int alloc_work(rtq_modal *w)
{
    double q = 0;
    lapack_int n = (lapack_int)w->cap;
    if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', n, w->Ab, n, w->wr, w->wi, NULL, 1,
                           NULL, 1, &q, -1) != 0)
        return -1;
    w->lwork = (size_t)fmax(q, 4.0 * (double)w->cap);
    w->work = malloc(w->lwork * sizeof *w->work);
    return w->work ? 0 : -1;
}

int rtq_modal_alloc(size_t nstates, rtq_modal **out)
{
    rtq_blas_serial();
    *out = NULL;
    rtq_modal *w = calloc(1, sizeof *w);
    size_t n = nstates ? nstates : 1;
    if (!w)
        return rtq_error(RTQ_ENOMEM, "out of memory (modal workspace, %zu states)", nstates);
    w->cap = n;
    w->A = malloc(n * n * sizeof *w->A);
    w->vr = malloc(n * n * sizeof *w->vr);
    w->wr = malloc(n * sizeof *w->wr);
    w->wi = malloc(n * sizeof *w->wi);
    w->order = malloc(n * sizeof *w->order);
    w->tmp = malloc(n * sizeof *w->tmp);
    w->idx = malloc(n * sizeof *w->idx);
    w->low = malloc(n * sizeof *w->low);
    w->next = malloc(n * sizeof *w->next);
    w->path = malloc(n * sizeof *w->path);
    w->stk = malloc(n * sizeof *w->stk);
    w->on = malloc(n);
    w->Ab = malloc(n * n * sizeof *w->Ab);
    w->pat = calloc(n * n, 1);        /* read before the first pattern is kept */
    int sets = block_set_alloc(&w->set[0], n) | block_set_alloc(&w->set[1], n);
    if (!w->A || !w->vr || !w->wr || !w->wi || !w->order || !w->tmp || !w->idx || !w->low ||
        !w->next || !w->path || !w->stk || !w->on || !w->Ab || !w->pat || sets || alloc_work(w)) {
        rtq_modal_free(w);
        return rtq_error(RTQ_ENOMEM, "out of memory (modal workspace, %zu states)", nstates);
    }
    *out = w;
    return RTQ_SUCCESS;
}

/* ------------------------------------------------------------ blocks */

/* Push state v on the DFS path and Tarjan's stack. */
static void visit(rtq_modal *w, size_t v, size_t *count, size_t *np, size_t *ns)
{
    w->idx[v] = w->low[v] = (*count)++;
    w->next[v] = 0;
    w->on[v] = 1;
    w->path[(*np)++] = v;
    w->stk[(*ns)++] = v;
}

/* The strongly connected components of A (N x N, row-major) into set b:
 * Tarjan's algorithm [R. Tarjan, Depth-first search and linear graph
 * algorithms, SIAM J. Comput. 1 (1972) 146-160], with an explicit path
 * instead of recursion; O(N^2) on the dense pattern. */
static void components(rtq_modal *w, size_t N, block_set *b)
{
    const double *A = w->A;
    size_t count = 0, np = 0, ns = 0, filled = 0;
    for (size_t i = 0; i < N; i++)
        w->idx[i] = SIZE_MAX, w->on[i] = 0;
    b->nblk = 0;
    for (size_t s = 0; s < N; s++) {
        if (w->idx[s] != SIZE_MAX)
            continue;
        visit(w, s, &count, &np, &ns);
        while (np > 0) {
            size_t v = w->path[np - 1];
            if (w->next[v] < N) {
                size_t j = w->next[v]++;
                if (j == v || A[v * N + j] == 0)
                    continue;
                if (w->idx[j] == SIZE_MAX)
                    visit(w, j, &count, &np, &ns);
                else if (w->on[j] && w->idx[j] < w->low[v])
                    w->low[v] = w->idx[j];
                continue;
            }
            np--;
            if (w->low[v] == w->idx[v]) {          /* v roots a component */
                block *k = &b->blk[b->nblk++];
                k->start = filled;
                size_t u;
                do {
                    u = w->stk[--ns];
                    w->on[u] = 0;
                    b->states[filled++] = u;
                } while (u != v);
                k->size = filled - k->start;
            }
            if (np > 0 && w->low[v] < w->low[w->path[np - 1]])
                w->low[w->path[np - 1]] = w->low[v];
        }
    }
}

/* Whether block k of the last call had the states and entries of block b
 * of this call; if so its eigenvalues are copied. */
static int reuse(const block_set *old, const block_set *now, const block *b)
{
    for (size_t k = 0; k < old->nblk; k++) {
        const block *o = &old->blk[k];
        size_t m = b->size;
        if (o->size != m ||
            memcmp(old->states + o->start, now->states + b->start, m * sizeof(size_t)) ||
            memcmp(old->A + old->off[k], now->A + now->off[b - now->blk], m * m * sizeof(double)))
            continue;
        memcpy(now->wr + b->start, old->wr + o->start, m * sizeof(double));
        memcpy(now->wi + b->start, old->wi + o->start, m * sizeof(double));
        return 1;
    }
    return 0;
}

/* Eigenvalues of B (m x m, column-major, kept): balanced (rtq_hqr_balance),
 * reduced to Hessenberg form (rtq_hqr_hessenberg), then rtq_hqr_eigenvalues; should
 * the QR iteration not converge, LAPACK's dgeev on B instead. */
static int dense_eigenvalues(rtq_modal *w, const double *B, size_t m, double *wr, double *wi)
{
    lapack_int n = (lapack_int)m, lw = (lapack_int)w->lwork;
    memcpy(w->Ab, B, m * m * sizeof *B);
    rtq_hqr_balance(w->Ab, m);
    rtq_hqr_hessenberg(w->Ab, m, w->work);
    if (rtq_hqr_eigenvalues(w->Ab, m, wr, wi, w->work) == 0)
        return RTQ_SUCCESS;
    memcpy(w->Ab, B, m * m * sizeof *B);
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', n, w->Ab, n, wr, wi, NULL,
                                         1, NULL, 1, w->work, lw);
    if (info != 0)
        return rtq_error(RTQ_ENUMERIC, "eigenvalue solver dgeev failed (info %d)", (int)info);
    return RTQ_SUCCESS;
}

/* Eigenvalues of block b (kb-th of the set), or those kept from the last call. */
static int block_eigenvalues(rtq_modal *w, size_t N, block_set *now, size_t kb)
{
    const block *b = &now->blk[kb];
    size_t m = b->size, off = kb ? now->off[kb - 1] + now->blk[kb - 1].size *
                                       now->blk[kb - 1].size : 0;
    const size_t *st = now->states + b->start;
    double *B = now->A + off;
    now->off[kb] = off;
    for (size_t c = 0; c < m; c++)
        for (size_t r = 0; r < m; r++)
            B[c * m + r] = w->A[st[r] * N + st[c]];
    if (m == 1) {                                  /* an isolated eigenvalue */
        now->wr[b->start] = B[0], now->wi[b->start] = 0;
        return RTQ_SUCCESS;
    }
    if (reuse(&w->set[!w->cur], now, b))
        return RTQ_SUCCESS;
    return dense_eigenvalues(w, B, m, now->wr + b->start, now->wi + b->start);
}

/* Whether w->A (N x N) has the zero pattern of the last call's, whose
 * blocks are then those of set[!cur]; the pattern is kept for the next. */
static int same_pattern(rtq_modal *w, size_t N)
{
    int same = rtq_hqr_pattern(w->A, N * N, w->pat) && w->pat_n == N;
    w->pat_n = N;
    return same;
}

/* The blocks of set src into dst (the same pattern: the same components). */
static void copy_blocks(block_set *dst, const block_set *src, size_t N)
{
    dst->nblk = src->nblk;
    memcpy(dst->blk, src->blk, src->nblk * sizeof *src->blk);
    memcpy(dst->states, src->states, N * sizeof *src->states);
}

/* Eigenvalues of w->A (N x N) into wr, wi, block by block. The components
 * depend on the zero pattern alone: along a root locus it stays, and
 * Tarjan's search (a branch per entry) runs once. */
static int eigenvalues_by_block(rtq_modal *w, size_t N)
{
    block_set *now = &w->set[w->cur];
    if (same_pattern(w, N))
        copy_blocks(now, &w->set[!w->cur], N);
    else
        components(w, N, now);
    int st = RTQ_SUCCESS;
    for (size_t k = 0; k < now->nblk && !st; k++)
        st = block_eigenvalues(w, N, now, k);
    if (st) {
        now->nblk = 0;                            /* keep nothing half-made */
        w->pat_n = 0;
        return st;
    }
    memcpy(w->wr, now->wr, N * sizeof *w->wr);
    memcpy(w->wi, now->wi, N * sizeof *w->wi);
    w->cur = !w->cur;
    return RTQ_SUCCESS;
}

/* ------------------------------------------------------------ solve */

/* The state matrix of lin and its eigenvalues: with vectors (VR) by dgeev
 * on the whole matrix, without them block by block. */
static int eigen(rtq_modal *w, const rtq_vehicle_linear *lin, int want_vectors, size_t *N)
{
    *N = rtq_vehicle_nstates(lin);
    if (*N > w->cap)
        return rtq_error(RTQ_EINVAL, "modal workspace for %zu states, model has %zu",
                         w->cap, *N);
    int st = rtq_vehicle_state_matrix(lin, w->A);
    if (st)
        return st;
    if (!rtq_hqr_max_abs(w->A, *N * *N, &w->amax))
        return rtq_error(RTQ_ENUMERIC, "state matrix is not finite");
    if (!want_vectors)
        return eigenvalues_by_block(w, *N);
    lapack_int n = (lapack_int)*N;
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, w->A, n, w->wr, w->wi,
                                    NULL, 1, w->vr, n);
    if (info != 0)
        return rtq_error(RTQ_ENUMERIC, "eigenvalue solver dgeev failed (info %d)", (int)info);
    return RTQ_SUCCESS;
}

static void fill_mode(rtq_mode *m, double re, double im)
{
    double mag = hypot(re, im);
    m->re = re;
    m->im = fabs(im);
    m->freq_hz = mag / (2.0 * M_PI);
    m->fd_hz = fabs(im) / (2.0 * M_PI);
    m->damping = mag > 0 ? -re / mag : NAN;
    m->dominant = 0;
}

/* DOF part of eigenvector j (complex pair j, j+1 when wi[j] > 0). */
static double complex vec(const rtq_modal *w, size_t N, size_t j, size_t r)
{
    double re = w->vr[r * N + j];
    double im = w->wi[j] != 0 ? w->vr[r * N + j + 1] : 0.0;
    return re + I * im;
}

/* Dominant DOF by kinetic-energy share M_ii |phi_i|^2 (unit-consistent for
 * mixed translations and rotations); shape scaled so that it is 1. */
static void shape(const rtq_modal *w, const rtq_vehicle_linear *lin, size_t N, size_t j,
                  rtq_mode *m, double complex *out)
{
    size_t n = lin->n, best = 0;
    double emax = -1;
    for (size_t r = 0; r < n; r++) {
        double complex p = vec(w, N, j, r);
        double e = lin->M[r * n + r] * creal(p * conj(p));
        if (e > emax)
            emax = e, best = r;
    }
    m->dominant = best;
    if (!out)
        return;
    double complex ref = vec(w, N, j, best);
    for (size_t r = 0; r < n; r++)
        out[r] = ref != 0 ? vec(w, N, j, r) / ref : 0;
}

static int before(const rtq_mode *x, const rtq_mode *y)
{
    if (x->freq_hz != y->freq_hz)
        return x->freq_hz < y->freq_hz;
    return x->re < y->re;
}

/* Insertion sort of an index by frequency (mode counts are small and this
 * keeps no global state, unlike qsort with a file-scope base). */
static void sort_modes(const rtq_mode *m, size_t *idx, size_t k)
{
    for (size_t i = 1; i < k; i++) {
        size_t t = idx[i], j = i;
        for (; j > 0 && before(&m[t], &m[idx[j - 1]]); j--)
            idx[j] = idx[j - 1];
        idx[j] = t;
    }
}

static int solve_modes(rtq_modal *w, const rtq_vehicle_linear *lin, int vectors,
                       rtq_mode *modes, size_t *nmodes, double complex *shapes)
{
    size_t N, n = lin->n, k = 0;
    int st = eigen(w, lin, vectors, &N);
    if (st)
        return st;
    double complex *sh = NULL;
    if (shapes && !(sh = malloc(N * n * sizeof *sh)))
        return rtq_error(RTQ_ENOMEM, "out of memory");
    size_t *col = w->order;
    for (size_t j = 0; j < N; j++) {
        if (w->wi[j] < 0)
            continue;                     /* the conjugate of j - 1 */
        fill_mode(&w->tmp[k], w->wr[j], w->wi[j]);
        if (vectors)
            shape(w, lin, N, j, &w->tmp[k], sh ? sh + k * n : NULL);
        else
            w->tmp[k].dominant = (size_t)-1;
        col[k++] = j;
    }
    /* sort an index, then copy modes and shapes in order */
    size_t *idx = malloc(k * sizeof *idx + 1);
    if (!idx) {
        free(sh);
        return rtq_error(RTQ_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < k; i++)
        idx[i] = i;
    sort_modes(w->tmp, idx, k);
    for (size_t i = 0; i < k; i++) {
        modes[i] = w->tmp[idx[i]];
        if (sh)
            memcpy(shapes + i * n, sh + idx[i] * n, n * sizeof *sh);
    }
    *nmodes = k;
    free(idx);
    free(sh);
    return RTQ_SUCCESS;
}

int rtq_modal_solve(rtq_modal *w, const rtq_vehicle_linear *lin, rtq_mode *modes,
                    size_t *nmodes, double complex *shapes)
{
    return solve_modes(w, lin, 1, modes, nmodes, shapes);
}

int rtq_modal_eigenvalues(rtq_modal *w, const rtq_vehicle_linear *lin, rtq_mode *modes,
                          size_t *nmodes)
{
    return solve_modes(w, lin, 0, modes, nmodes, NULL);
}

/* The largest real part of lin's modes above the rigid-body threshold. */
static int max_real_of(rtq_modal *w, const rtq_vehicle_linear *lin, double *max_re)
{
    size_t N;
    int st = eigen(w, lin, 0, &N);
    if (st)
        return st;
    double tiny = 1e-7 * w->amax, best = -INFINITY;
    for (size_t j = 0; j < N; j++)
        if (hypot(w->wr[j], w->wi[j]) > tiny)
            best = fmax(best, w->wr[j]);
    *max_re = best;
    return RTQ_SUCCESS;
}

int rtq_modal_max_real(rtq_modal *w, const rtq_vehicle *v, double speed, double *max_re)
{
    rtq_vehicle_linear *lin;
    int st = rtq_vehicle_linearise(v, speed, &lin);
    if (st)
        return st;
    st = max_real_of(w, lin, max_re);
    rtq_vehicle_linear_free(lin);
    return st;
}

/* max_real at another speed of the same model: the creep terms only
 * (rtq_vehicle_linear_set_speed, the same bits as rtq_modal_max_real). */
static int max_real_at(rtq_modal *w, const rtq_vehicle *v, rtq_vehicle_linear *lin,
                       double speed, double *max_re)
{
    int st = rtq_vehicle_linear_set_speed(v, speed, lin);
    return st ? st : max_real_of(w, lin, max_re);
}

int rtq_modal_critical_speed(const rtq_vehicle *v, double vmin, double vmax, double step,
                             double tol, double *vc, enum rtq_critical_outcome *outcome)
{
    *vc = NAN;
    if (!(vmin > 0) || !(vmax > vmin) || !(step > 0) || !(tol > 0))
        return rtq_error(RTQ_EINVAL, "critical speed: need 0 < vmin < vmax, step > 0, tol > 0");
    if (!((vmax - vmin) / step <= RTQ_MODAL_MAX_SCAN))
        return rtq_error(RTQ_EINVAL, "critical speed: %g to %g m/s by %g is %.3g scan steps "
                         "(at most %d)", vmin, vmax, step, (vmax - vmin) / step,
                         RTQ_MODAL_MAX_SCAN);
    rtq_vehicle_linear *lin;
    int st = rtq_vehicle_linearise(v, vmin, &lin);
    if (st)
        return st;
    rtq_modal *w = NULL;
    if ((st = rtq_modal_alloc(rtq_vehicle_nstates(lin), &w))) {
        rtq_vehicle_linear_free(lin);
        return st;
    }
    double lo = vmin, g;
    if ((st = max_real_at(w, v, lin, vmin, &g)))
        goto done;
    if (g > 0) {
        *outcome = RTQ_CRITICAL_UNSTABLE_AT_VMIN;
        goto done;
    }
    double hi = NAN;
    for (double k = 1; !st; k++) {                    /* bracketing */
        double sp = fmin(vmin + k * step, vmax);      /* by index: no drift, always on */
        if ((st = max_real_at(w, v, lin, sp, &g)))
            goto done;
        if (g > 0) {
            hi = sp;
            break;
        }
        lo = sp;
        if (sp >= vmax)
            break;
    }
    if (isnan(hi)) {
        *outcome = RTQ_CRITICAL_STABLE_TO_VMAX;
        goto done;
    }
    while (hi - lo > tol) {                           /* bisection */
        double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)     /* adjacent doubles: tol below precision */
            break;
        if ((st = max_real_at(w, v, lin, mid, &g)))
            goto done;
        if (g > 0)
            hi = mid;
        else
            lo = mid;
    }
    *vc = 0.5 * (lo + hi);
    *outcome = RTQ_CRITICAL_FOUND;
done:
    rtq_modal_free(w);
    rtq_vehicle_linear_free(lin);
    return st;
}
