/* rtq_frf.c — FRFs, response PSDs and band variances of linear vehicle
 * models (formulas in rtq_frf.h and docs/vehicle-models.md). */
#include <complex.h>
#include "rtq_frf.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_blas.h"
#include "rtq_error.h"
#include "rtq_schur.h"
#include "rtq_vehicle_linear.h"

#define NCH RTQ_NCHANNELS

/* A component in first-order form, solved at each frequency through the
 * real Schur form of its state matrix (rtq_schur.h; docs/vehicle-models.md
 * §4): local states {q; q'; s}, q its m DOFs, s the ns damper deflections
 * of its series elements. The input reaches the q' rows (generalised
 * force / mass) and the s rows; the outputs read q. */
typedef struct {
    rtq_schur *sf;                 /* NULL: the component is solved densely */
    size_t N, m, ns;
    size_t *series;                /* ns: its series elements */
    double *Zv, *Zs;               /* m x N, ns x N: rows of Z^T D^-1 b per input row */
    double *Zq;                    /* nq x N: rows of D Z for the DOFs outputs read */
    size_t *q, nq;                 /* nq local DOF indices of Zq's rows */
    double *y, *f;                 /* N, m lane vectors (rtq_schur.h), scratch */
    const double **rows, **mult;   /* m: the rows of Zv and f of one input transform */
    size_t *in_rows, n_in[NCH];    /* nused x m: the local DOFs an input term or a
                                    * series element can drive, per solved channel */
} schur_block;

struct rtq_frf {
    const rtq_vehicle *v;
    rtq_vehicle_linear *lin;
    size_t n, nin, no, nw;
    double complex *D;             /* a component's block of D (column-major) */
    /* Per frequency of a batch (rtq_frf_eval_many solves up to
     * RTQ_SCHUR_LANES together): X, S and E point into slot p of
     * Xall, Sall and Eall (set_slot). */
    double complex *X, *S;         /* n x NCH, per element */
    double complex *E;             /* nw: the delays e^{i w x_i / v}; the delayed unit
                                    * input of channel ch is E[i] at column (i, ch) */
    double complex *Xall, *Sall, *Eall;
    double complex *Egrid;         /* (RTQ_SCHUR_LANES + 1) x nw: rtq_frf_eval_grid's
                                    * delays of a batch and its rotations */
    size_t nused, chan[NCH];       /* the channels that act, in order */
    lapack_int *ipiv;
    int used[NCH];
    int mask[NCH];                 /* channels counted in response PSDs */
    double complex *Hbuf;          /* no x NCH, for PSDs */
    /* The dynamic stiffness matrix is block diagonal over the connected
     * components of the DOF graph (r ~ c where M, C, K or a series element
     * couples them): each component is solved alone, for the channels
     * that drive it (docs/vehicle-models.md §4). */
    size_t ncomp, *comp_dofs, *comp_start;  /* DOFs by component, ascending */
    unsigned char *drives;         /* ncomp x NCH: channel k drives component */
    double complex *Xb;            /* a component's right-hand sides (its block: D) */
    /* the non-zero input terms of the solved channels, in the order the
     * right-hand side sums them: X[k n + r] += (bk + i w bc) E[i] */
    struct input_term { size_t r, k, i; double bk, bc; } *terms;
    size_t nterms;
    schur_block *blocks;           /* ncomp */
    size_t *comp_of;               /* n: the component of each DOF */
    unsigned char *need;           /* n: whether an output reads X at the DOF */
    size_t *need_list, nneed;      /* those DOFs, ascending */
    /* each output's kind and, for a motion output, its row's non-zeros
     * among need_list, in that order: row_dot without the scan */
    struct output_plan { rtq_vehicle_output_kind kind; size_t start, count; } *plans;
    size_t *plan_r;
    double *plan_g;
    int need_S;                    /* S is read at f > 0: by an output (element or
                                    * wheel-rail force) or a dense component */
    const rtq_spectrum *psd;       /* band-variance integrand state */
    size_t out;
};

static void blocks_free(rtq_frf *w)
{
    for (size_t c = 0; w->blocks && c < w->ncomp; c++) {
        schur_block *b = &w->blocks[c];
        rtq_schur_free(b->sf);
        free(b->series); free(b->Zv); free(b->Zs); free(b->Zq); free(b->q);
        free(b->y); free(b->f); free(b->rows); free(b->mult); free(b->in_rows);
    }
    free(w->blocks);
}

void rtq_frf_free(rtq_frf *w)
{
    if (!w)
        return;
    rtq_vehicle_linear_free(w->lin);
    free(w->D); free(w->Xall); free(w->Sall); free(w->Eall); free(w->Egrid); free(w->ipiv); free(w->Hbuf);
    free(w->comp_dofs); free(w->comp_start); free(w->drives); free(w->Xb); free(w->terms);
    blocks_free(w);
    free(w->comp_of); free(w->need); free(w->need_list);
    free(w->plans); free(w->plan_r); free(w->plan_g);
    free(w);
}

double rtq_frf_speed(const rtq_frf *w) { return w->lin->speed; }
size_t rtq_frf_noutputs(const rtq_frf *w) { return w->no; }

int rtq_frf_channel_used(const rtq_frf *w, enum rtq_channel ch)
{
    return (unsigned)ch < NCH && w->used[ch];
}

/* A channel acts if any input column of it is non-zero: in the generalised
 * forces, an element's track term, a creep force or a rigid wheelset mass. */
static void find_used(rtq_frf *w)
{
    const rtq_vehicle_linear *l = w->lin;
    for (size_t c = 0; c < w->nin; c++) {
        int any = 0;
        for (size_t r = 0; r < w->n; r++)
            any |= l->Bk[r * w->nin + c] != 0 || l->Bc[r * w->nin + c] != 0;
        for (size_t j = 0; j < l->nel; j++)
            any |= l->H[j * w->nin + c] != 0;
        for (size_t i = 0; i < w->nw; i++)
            any |= l->Fw[i * w->nin + c] != 0;
        w->used[c % NCH] |= any;
    }
}

/* Root of DOF r in the union-find forest parent[] (path halving). */
static size_t root(size_t *parent, size_t r)
{
    while (parent[r] != r)
        r = parent[r] = parent[parent[r]];
    return r;
}

static void join(size_t *parent, size_t a, size_t b)
{
    a = root(parent, a), b = root(parent, b);
    if (a != b)
        parent[a > b ? a : b] = a < b ? a : b;
}

/* Whether row r of the right-hand side of channel ch can be non-zero:
 * an input column of ch in Bk or Bc, or a series element through r whose
 * track term has one. */
static int drives_row(const rtq_frf *w, size_t r, size_t ch)
{
    const rtq_vehicle_linear *l = w->lin;
    for (size_t i = 0; i < w->nw; i++) {
        size_t c = NCH * i + ch;
        if (l->Bk[r * w->nin + c] != 0 || l->Bc[r * w->nin + c] != 0)
            return 1;
    }
    for (size_t j = 0; j < l->nel; j++)
        for (size_t i = 0; l->series[j] && l->G[j * w->n + r] != 0 && i < w->nw; i++)
            if (l->H[j * w->nin + NCH * i + ch] != 0)
                return 1;
    return 0;
}

/* The connected components of the DOF graph, their DOFs in ascending
 * order, and which channels drive each. parent: n scratch. */
static void find_components(rtq_frf *w, size_t *parent)
{
    const rtq_vehicle_linear *l = w->lin;
    size_t n = w->n;
    for (size_t r = 0; r < n; r++)
        parent[r] = r;
    for (size_t r = 0; r < n; r++)
        for (size_t c = 0; c < n; c++)
            if (l->M[r * n + c] != 0 || l->C[r * n + c] != 0 || l->K[r * n + c] != 0)
                join(parent, r, c);
    for (size_t j = 0; j < l->nel; j++) {
        if (!l->series[j])
            continue;
        size_t first = n;
        for (size_t r = 0; r < n; r++)
            if (l->G[j * n + r] != 0) {
                if (first == n)
                    first = r;
                join(parent, first, r);
            }
    }
    /* components in the order of their smallest DOF; DOFs ascending */
    w->ncomp = 0;
    size_t k = 0;
    for (size_t r = 0; r < n; r++) {
        if (root(parent, r) != r)
            continue;
        w->comp_start[w->ncomp] = k;
        for (size_t q = r; q < n; q++)
            if (root(parent, q) == r)
                w->comp_dofs[k++] = q;
        for (size_t ch = 0; ch < NCH; ch++) {
            int any = 0;
            for (size_t i = w->comp_start[w->ncomp]; i < k && !any; i++)
                any = drives_row(w, w->comp_dofs[i], ch);
            w->drives[w->ncomp * NCH + ch] = (unsigned char)any;
        }
        w->ncomp++;
    }
    w->comp_start[w->ncomp] = k;
}

static void *xcalloc(size_t n, size_t size);

/* The input terms of the solved channels (w->chan, w->nused), by row,
 * wheelset and channel, as solve sums them. */
static int list_terms(rtq_frf *w)
{
    const rtq_vehicle_linear *l = w->lin;
    size_t count = 0;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1 && !(w->terms = xcalloc(count, sizeof *w->terms)))
            return -1;
        w->nterms = 0;
        for (size_t r = 0; r < w->n; r++)
            for (size_t i = 0; i < w->nw; i++)
                for (size_t k = 0; k < w->nused; k++) {
                    size_t ch = w->chan[k], c = NCH * i + ch;
                    double b = l->Bk[r * w->nin + c], bc = l->Bc[r * w->nin + c];
                    if (b == 0 && bc == 0)
                        continue;
                    if (pass == 1)
                        w->terms[w->nterms] = (struct input_term){r, k, i, b, bc};
                    w->nterms++;
                }
        count = w->nterms;
    }
    return 0;
}

static void *xcalloc(size_t n, size_t size)
{
    return calloc(n ? n : 1, size);
}

/* Whether an output reads X at DOF r: the rows of motion outputs, and
 * (over-approximated) every element's row and every creep row when an
 * output reads element deflections or wheel-rail forces. Every row the
 * outputs take a dot product with (row_dot) is non-zero only there. */
static void find_needed(rtq_frf *w)
{
    const rtq_vehicle_linear *l = w->lin;
    size_t n = w->n;
    int elements = 0, creep = 0;
    for (size_t o = 0; o < w->no; o++) {
        rtq_vehicle_output_kind kind;
        const double *row;
        rtq_vehicle_output_info(w->v, o, &kind, &row);
        if (kind.quantity <= RTQ_Q_ACCELERATION)
            for (size_t r = 0; r < n; r++)
                w->need[r] |= row[r] != 0;
        else
            elements = 1, creep |= kind.quantity == RTQ_Q_WHEEL_RAIL_FORCE;
    }
    for (size_t r = 0; r < n; r++) {
        for (size_t j = 0; elements && j < l->nel; j++)
            w->need[r] |= l->G[j * n + r] != 0;
        for (size_t i = 0; creep && i < w->nw; i++)
            w->need[r] |= l->Fq[i * n + r] != 0 || l->Fv[i * n + r] != 0;
        if (w->need[r])
            w->need_list[w->nneed++] = r;
    }
}

/* The component of series element j (one past the last if its end rows
 * are all 0: its state is driven but moves no DOF). */
static size_t series_component(const rtq_frf *w, size_t j)
{
    const double *g = w->lin->G + j * w->n;
    for (size_t r = 0; r < w->n; r++)
        if (g[r] != 0)
            return w->comp_of[r];
    return w->ncomp;
}

/* Component c's block of the whole state matrix A (NA states, u = {q; q';
 * s}, rtq_vehicle_state_matrix), its Schur form and the input and output
 * rows in that basis. A block whose form fails stays dense (b->sf NULL);
 * only running out of memory is an error. */
static int setup_block(rtq_frf *w, size_t c, const double *A, size_t NA, const size_t *spos)
{
    const rtq_vehicle_linear *l = w->lin;
    schur_block *b = &w->blocks[c];
    const size_t *dof = w->comp_dofs + w->comp_start[c];
    size_t n = w->n, m = w->comp_start[c + 1] - w->comp_start[c], ns = 0;
    for (size_t j = 0; j < l->nel; j++)
        ns += l->series[j] && series_component(w, j) == c;
    size_t N = 2 * m + ns;
    b->m = m, b->ns = ns, b->N = N;
    size_t *gi = xcalloc(N, sizeof *gi);
    double *Ac = xcalloc(N * N, sizeof *Ac);
    b->series = xcalloc(ns, sizeof *b->series);
    b->q = xcalloc(m, sizeof *b->q);
    if (!gi || !Ac || !b->series || !b->q) {
        free(gi), free(Ac);
        return -1;
    }
    for (size_t a = 0; a < m; a++)
        gi[a] = dof[a], gi[m + a] = n + dof[a];
    for (size_t j = 0, t = 0; j < l->nel; j++)
        if (l->series[j] && series_component(w, j) == c)
            b->series[t] = j, gi[2 * m + t++] = 2 * n + spos[j];
    for (size_t r = 0; r < N; r++)
        for (size_t q = 0; q < N; q++)
            Ac[r * N + q] = A[gi[r] * NA + gi[q]];
    free(gi);
    int st = rtq_schur_alloc(N, Ac, &b->sf);
    free(Ac);
    if (st == RTQ_ENOMEM)
        return -1;
    if (st)
        return 0;
    b->Zv = xcalloc(m * N, sizeof *b->Zv);
    b->Zs = xcalloc(ns * N, sizeof *b->Zs);
    b->Zq = xcalloc(m * N, sizeof *b->Zq);
    b->y = xcalloc(2 * RTQ_SCHUR_LANES * N, sizeof *b->y);
    b->f = xcalloc(2 * RTQ_SCHUR_LANES * m, sizeof *b->f);
    b->rows = xcalloc(m, sizeof *b->rows), b->mult = xcalloc(m, sizeof *b->mult);
    if (!b->Zv || !b->Zs || !b->Zq || !b->y || !b->f || !b->rows || !b->mult)
        return -1;
    const double *Z = b->sf->Z, *d = b->sf->d;
    for (size_t a = 0; a < m; a++)            /* q' row: generalised force / mass */
        for (size_t k = 0; k < N; k++)
            b->Zv[a * N + k] = Z[k * N + m + a] / (d[m + a] * l->M[dof[a] * n + dof[a]]);
    for (size_t t = 0; t < ns; t++) {         /* s row: -(k/c) h w (rtq_vehicle_state_matrix) */
        size_t j = b->series[t];
        for (size_t k = 0; k < N; k++)
            b->Zs[t * N + k] = -l->k[j] / l->c[j] * Z[k * N + 2 * m + t] / d[2 * m + t];
    }
    for (size_t a = 0; a < m; a++)
        if (w->need[dof[a]]) {
            for (size_t k = 0; k < N; k++)
                b->Zq[b->nq * N + k] = d[a] * Z[k * N + a];
            b->q[b->nq++] = a;
        }
    return 0;
}

/* Every component's Schur block, from the whole state matrix; all stay
 * dense if it cannot be formed (a DOF without mass). */
static int setup_blocks(rtq_frf *w)
{
    const rtq_vehicle_linear *l = w->lin;
    size_t NA = rtq_vehicle_nstates(l);
    w->blocks = xcalloc(w->ncomp, sizeof *w->blocks);
    w->comp_of = xcalloc(w->n, sizeof *w->comp_of);
    w->need = xcalloc(w->n, sizeof *w->need);
    w->need_list = xcalloc(w->n, sizeof *w->need_list);
    double *A = xcalloc(NA * NA, sizeof *A);
    size_t *spos = xcalloc(l->nel, sizeof *spos);
    int st = w->blocks && w->comp_of && w->need && w->need_list && A && spos ? 0 : -1;
    if (!st)
        find_needed(w);
    for (size_t c = 0; !st && c < w->ncomp; c++)
        for (size_t i = w->comp_start[c]; i < w->comp_start[c + 1]; i++)
            w->comp_of[w->comp_dofs[i]] = c;
    if (!st && rtq_vehicle_state_matrix(l, A) == RTQ_SUCCESS) {
        for (size_t j = 0, t = 0; j < l->nel; j++)
            if (l->series[j])
                spos[j] = t++;
        for (size_t c = 0; c < w->ncomp && !st; c++)
            st = setup_block(w, c, A, NA, spos);
    }
    free(A);
    free(spos);
    return st;
}

/* w->plans from the outputs' definitions (after find_needed). */
static int plan_outputs(rtq_frf *w)
{
    w->plans = xcalloc(w->no, sizeof *w->plans);
    w->plan_r = xcalloc(w->no * w->nneed, sizeof *w->plan_r);
    w->plan_g = xcalloc(w->no * w->nneed, sizeof *w->plan_g);
    if (!w->plans || !w->plan_r || !w->plan_g)
        return -1;
    size_t count = 0;
    for (size_t o = 0; o < w->no; o++) {
        struct output_plan *pl = &w->plans[o];
        const double *row;
        rtq_vehicle_output_info(w->v, o, &pl->kind, &row);
        pl->start = count;
        for (size_t t = 0; pl->kind.quantity <= RTQ_Q_ACCELERATION && t < w->nneed; t++) {
            size_t r = w->need_list[t];
            if (row[r] != 0)
                w->plan_r[count] = r, w->plan_g[count++] = row[r];
        }
        pl->count = count - pl->start;
        w->need_S |= pl->kind.quantity == RTQ_Q_FORCE ||
                     pl->kind.quantity == RTQ_Q_WHEEL_RAIL_FORCE;
    }
    for (size_t c = 0; c < w->ncomp; c++)
        w->need_S |= w->blocks[c].sf == NULL;
    return 0;
}

/* Each Schur block's in_rows: the rows of f (local DOFs) that can be
 * non-zero for the k-th solved channel, ascending; the other rows of f
 * are 0 at every frequency, and adding their 0 to y would change no bit
 * (y starts at +0 and a sum is -0 only if both terms are). */
static int list_input_rows(rtq_frf *w)
{
    const rtq_vehicle_linear *l = w->lin;
    for (size_t c = 0; c < w->ncomp; c++) {
        schur_block *b = &w->blocks[c];
        const size_t *dof = w->comp_dofs + w->comp_start[c];
        if (!b->sf)
            continue;
        if (!(b->in_rows = xcalloc(w->nused * b->m, sizeof *b->in_rows)))
            return -1;
        for (size_t k = 0; k < w->nused; k++)
            for (size_t a = 0; a < b->m; a++) {
                int any = 0;
                for (size_t t = 0; t < w->nterms && !any; t++)
                    any = w->terms[t].k == k && w->terms[t].r == dof[a];
                for (size_t t = 0; t < b->ns && !any; t++)
                    any = l->G[b->series[t] * w->n + dof[a]] != 0;
                if (any)
                    b->in_rows[k * b->m + b->n_in[k]++] = a;
            }
    }
    return 0;
}

/* Point X, S and E at frequency slot p of a batch. */
static void set_slot(rtq_frf *w, size_t p)
{
    w->X = w->Xall + p * w->n * NCH;
    w->S = w->Sall + p * w->lin->nel;
    w->E = w->Eall + p * w->nw;
}

int rtq_frf_alloc(const rtq_vehicle *v, double speed, rtq_frf **out)
{
    rtq_blas_serial();
    *out = NULL;
    rtq_frf *w = xcalloc(1, sizeof *w);
    if (!w)
        return rtq_error(RTQ_ENOMEM, "out of memory");
    int st = rtq_vehicle_linearise(v, speed, &w->lin);
    if (st) {
        free(w);
        return st;
    }
    w->v = v;
    w->n = w->lin->n, w->nin = w->lin->nin, w->no = rtq_vehicle_noutputs(v);
    w->nw = rtq_vehicle_nwheelsets(v);
    w->D = xcalloc(w->n * w->n, sizeof *w->D);
    w->Xall = xcalloc(RTQ_SCHUR_LANES * w->n * NCH, sizeof *w->Xall);
    w->Sall = xcalloc(RTQ_SCHUR_LANES * w->lin->nel, sizeof *w->Sall);
    w->Eall = xcalloc(RTQ_SCHUR_LANES * w->nw, sizeof *w->Eall);
    w->Egrid = xcalloc((RTQ_SCHUR_LANES + 1) * w->nw, sizeof *w->Egrid);
    w->ipiv = xcalloc(w->n, sizeof *w->ipiv);
    w->Hbuf = xcalloc(w->no * NCH, sizeof *w->Hbuf);
    w->comp_dofs = xcalloc(w->n, sizeof *w->comp_dofs);
    w->comp_start = xcalloc(w->n + 1, sizeof *w->comp_start);
    w->drives = xcalloc(w->n * NCH, sizeof *w->drives);
    w->Xb = xcalloc(w->n * NCH, sizeof *w->Xb);
    if (!w->D || !w->Xall || !w->Sall || !w->Eall || !w->Egrid || !w->ipiv || !w->Hbuf || !w->comp_dofs ||
        !w->comp_start || !w->drives || !w->Xb) {
        rtq_frf_free(w);
        return rtq_error(RTQ_ENOMEM, "out of memory");
    }
    set_slot(w, 0);
    find_used(w);
    size_t *parent = xcalloc(w->n, sizeof *parent);
    if (!parent) {
        rtq_frf_free(w);
        return rtq_error(RTQ_ENOMEM, "out of memory");
    }
    find_components(w, parent);
    free(parent);
    for (int ch = 0; ch < NCH; ch++) {
        w->mask[ch] = 1;
        if (w->used[ch])
            w->chan[w->nused++] = (size_t)ch;
    }
    if (list_terms(w) || setup_blocks(w) || plan_outputs(w) || list_input_rows(w)) {
        rtq_frf_free(w);
        return rtq_error(RTQ_ENOMEM, "out of memory");
    }
    *out = w;
    return RTQ_SUCCESS;
}

/* Dynamic stiffness of element j: k + i w c, or the series form
 * 1/(1/k + 1/(i w c)) [compendium §6.3.1, eq. 6-49 with k_p = 0]. */
static double complex element_stiffness(const rtq_vehicle_linear *l, size_t j, double om)
{
    if (!l->series[j])
        return l->k[j] + I * om * l->c[j];
    if (om == 0)
        return 0;
    return 1.0 / (1.0 / l->k[j] + 1.0 / (I * om * l->c[j]));
}

/* h . W_ch, ch = chan[k]: an input row applied to the k-th solved channel. */
static double complex input_dot(const rtq_frf *w, const double *h, size_t k)
{
    size_t ch = w->chan[k];
    double complex s = 0;
    for (size_t i = 0; i < w->nw; i++) {
        size_t c = NCH * i + ch;
        if (h[c] != 0)
            s += h[c] * w->E[i];
    }
    return s;
}

/* Solve component c of D X = R in place of its rows of X (see solve):
 * its block of D, gathered column-major, is factored even when no solved
 * channel drives it, so that a singular D is reported as it would be
 * whole; the right-hand sides of the other channels are 0 there, and so
 * are their solutions (X keeps its zeros). The block's entries are those
 * of D bit for bit; the LU of the block alone rounds differently from the
 * LU of the whole D only in the last bits. */
static int solve_component(rtq_frf *w, size_t c, double om)
{
    const rtq_vehicle_linear *l = w->lin;
    const size_t *dof = w->comp_dofs + w->comp_start[c];
    size_t n = w->n, m = w->comp_start[c + 1] - w->comp_start[c], kk[NCH], nk = 0;
    for (size_t k = 0; k < w->nused; k++)
        if (w->drives[c * NCH + w->chan[k]])
            kk[nk++] = k;
    double complex *D = w->D, *X = w->Xb;
    for (size_t b = 0; b < m; b++)
        for (size_t a = 0; a < m; a++) {
            size_t i = dof[a] * n + dof[b];
            D[b * m + a] = l->K[i] - om * om * l->M[i] + I * om * l->C[i];
        }
    for (size_t j = 0; j < l->nel; j++) {
        if (!l->series[j])
            continue;
        const double *g = l->G + j * n;
        for (size_t a = 0; a < m; a++) {
            if (g[dof[a]] == 0)
                continue;
            for (size_t b = 0; b < m; b++)
                D[b * m + a] += w->S[j] * g[dof[a]] * g[dof[b]];
        }
    }
    for (size_t t = 0; t < nk; t++)
        for (size_t a = 0; a < m; a++)
            X[t * m + a] = w->X[kk[t] * n + dof[a]];
    lapack_int info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)m, (lapack_int)nk, D,
                                         (lapack_int)m, w->ipiv, X, (lapack_int)m);
    if (info != 0)
        return rtq_error(RTQ_ENUMERIC, "dynamic stiffness matrix is singular at %g rad/s "
                         "(zgesv info %d)", om,
                         info > 0 ? (int)dof[info - 1] + 1 : (int)info);
    for (size_t t = 0; t < nk; t++)
        for (size_t a = 0; a < m; a++)
            w->X[kk[t] * n + dof[a]] = X[t * m + a];
    return RTQ_SUCCESS;
}

/* Whether component c is solved through its Schur form at om: always
 * but at om = 0, where the dense solve reports a singular static
 * stiffness (a free body) as before. */
static int use_schur(const rtq_frf *w, size_t c, double om)
{
    return om != 0 && w->blocks[c].sf != NULL;
}

/* y += t x for the nl lanes of the vector (1: interleaved complex;
 * RTQ_SCHUR_LANES: the lane layout), and x = t . y. */
static void lane_axpy(size_t nl, size_t N, const double *t, const double *x, double *y)
{
    if (nl == 1)
        rtq_schur_axpy(N, t, CMPLX(x[0], x[1]), (double complex *)y);
    else
        rtq_schur_axpy_lanes(N, t, x, y);
}

static double complex lane_dot(size_t nl, size_t N, const double *t, const double *y,
                               size_t p)
{
    if (nl == 1)
        return rtq_schur_dot(N, t, (const double complex *)y);
    double x[2 * RTQ_SCHUR_LANES];
    rtq_schur_dot_lanes(N, t, y, x);
    return CMPLX(x[p], x[RTQ_SCHUR_LANES + p]);
}

/* Component c in first-order form (schur_block) at the nb frequencies om
 * of the batch (all > 0), one lane each (nb = 1: one interleaved vector;
 * else RTQ_SCHUR_LANES lanes, those past nb solved at om[0] with a zero
 * input and thrown away): for each channel k that drives it, the
 * right-hand side b(w) = B0 W + i w B1 W, already summed over wheelsets
 * (the delays), is taken to the Schur basis, (i w I - T) y = Z^T D^-1 b
 * is solved, and the DOFs the outputs read are X = (D Z y)_q. On entry
 * X holds (Bk + i w Bc) W_k at the component's rows; its series elements
 * add k_j g_j (h_j W) to the q' rows and -(k_j/c_j) h_j W to their s rows
 * (rtq_vehicle_state_matrix). Each lane gets the operations of nb = 1. */
static int solve_schur(rtq_frf *w, size_t c, size_t nb, const double *om)
{
    const rtq_vehicle_linear *l = w->lin;
    schur_block *b = &w->blocks[c];
    const size_t *dof = w->comp_dofs + w->comp_start[c];
    size_t n = w->n, N = b->N, m = b->m, nl = nb == 1 ? 1 : RTQ_SCHUR_LANES;
    double *y = b->y, *f = b->f, hw[2 * RTQ_SCHUR_LANES], sr[RTQ_SCHUR_LANES],
           si[RTQ_SCHUR_LANES];
    for (size_t p = 0; p < nl; p++)
        sr[p] = 0, si[p] = om[p < nb ? p : 0];
    int driven = 0;
    for (size_t k = 0; k < w->nused; k++)
        driven |= w->drives[c * NCH + w->chan[k]];
    for (size_t k = 0; k < w->nused; k++) {
        if (!w->drives[c * NCH + w->chan[k]] && (driven || k > 0))
            continue;
        memset(y, 0, 2 * nl * N * sizeof *y);
        const size_t *in = b->in_rows + k * m;
        for (size_t p = 0; p < nl; p++) {   /* f at in_rows only: no other row is read */
            if (p < nb)
                set_slot(w, p);
            for (size_t t = 0; t < b->n_in[k]; t++) {
                double complex x = p < nb ? w->X[k * n + dof[in[t]]] : 0;
                f[2 * nl * in[t] + p] = creal(x), f[2 * nl * in[t] + nl + p] = cimag(x);
            }
        }
        for (size_t t = 0; t < b->ns; t++) {
            size_t j = b->series[t];
            const double *g = l->G + j * n;
            memset(hw, 0, sizeof hw);
            for (size_t p = 0; p < nb; p++) {
                set_slot(w, p);
                double complex h = input_dot(w, l->H + j * w->nin, k);
                hw[p] = creal(h), hw[nl + p] = cimag(h);
            }
            for (size_t q = 0; q < b->n_in[k]; q++)   /* g is 0 on the other rows */
                for (size_t p = 0; p < 2 * nl; p++)
                    f[2 * nl * in[q] + p] += l->k[j] * g[dof[in[q]]] * hw[p];
            lane_axpy(nl, N, b->Zs + t * N, hw, y);
        }
        size_t nr = b->n_in[k];
        for (size_t t = 0; t < nr; t++)
            b->rows[t] = b->Zv + in[t] * N, b->mult[t] = f + 2 * nl * in[t];
        if (nl == 1)
            for (size_t r = 0; r < nr; r++)
                lane_axpy(1, N, b->rows[r], b->mult[r], y);
        else
            rtq_schur_axpy_rows_lanes(N, nr, b->rows, b->mult, y);
        int st = nl == 1 ? rtq_schur_shifted_solve(b->sf, CMPLX(sr[0], si[0]),
                                                   (double complex *)y)
                         : rtq_schur_shifted_solve_lanes(b->sf, sr, si, y);
        if (st)
            return rtq_error(RTQ_ENUMERIC, "dynamic stiffness matrix is singular at %g rad/s "
                             "(component of DOF %zu)", om[0], dof[0] + 1);
        if (!w->drives[c * NCH + w->chan[k]])
            continue;               /* solved only to report a singular block */
        for (size_t p = 0; p < nb; p++) {
            set_slot(w, p);
            double complex *X = w->X + k * n;
            for (size_t a = 0; a < m; a++)
                X[dof[a]] = 0;
        }
        for (size_t t = 0; t < b->nq; t++) {
            if (nl == 1) {
                w->X[k * n + dof[b->q[t]]] = lane_dot(1, N, b->Zq + t * N, y, 0);
                continue;
            }
            double x[2 * RTQ_SCHUR_LANES];
            rtq_schur_dot_lanes(N, b->Zq + t * N, y, x);
            for (size_t p = 0; p < nb; p++)
                w->Xall[p * n * NCH + k * n + dof[b->q[t]]] = CMPLX(x[p], x[nl + p]);
        }
    }
    return RTQ_SUCCESS;
}

/* E[i] = e^{i w x_i / v}, the delay of each wheelset at om. */
static void delays(const rtq_frf *w, double om, double complex *E)
{
    double v = w->lin->speed;
    for (size_t i = 0; i < w->nw; i++)
        E[i] = cexp(I * om * rtq_vehicle_wheelset_x(w->v, i) / v);
}

/* The right-hand sides of D X = R at om in the current slot: the delays
 * E (given: nw values to take instead), the input terms, the element stiffnesses S and, for the components
 * solved densely, the series elements' terms. The wheelbase delays are
 * folded into the right-hand side: channel ch drives the model with the
 * input vector W_ch (e^{i w x_i/v} at column (i, ch), 0 elsewhere), so one
 * solve per channel replaces one per wheelset and channel:
 *     R_ch = (Bk + i w Bc + sum_series S g^T h) W_ch.
 * Every output is linear in (X_ch, W_ch), so the sum over wheelsets of
 * rtq_frf.h is exact. */
static void right_hand_sides(rtq_frf *w, double om, const double complex *given)
{
    const rtq_vehicle_linear *l = w->lin;
    size_t n = w->n, nin = w->nin, nr = w->nused;
    if (given)
        memcpy(w->E, given, w->nw * sizeof *w->E);
    else
        delays(w, om, w->E);
    memset(w->X, 0, n * nr * sizeof *w->X);
    /* X += (bk + i w bc) E, the product written out as C evaluates it for
     * finite operands ((a + ib)(c + id) = (ac - bd) + i(ad + bc), C11 G.5.1),
     * without the check for a NaN result */
    for (size_t t = 0; t < w->nterms; t++) {
        const struct input_term *e = &w->terms[t];
        double a = e->bk, b = om * e->bc, c = creal(w->E[e->i]), d = cimag(w->E[e->i]);
        double complex *x = &w->X[e->k * n + e->r];
        *x = CMPLX(creal(*x) + (a * c - b * d), cimag(*x) + (a * d + b * c));
    }
    for (size_t j = 0; j < l->nel && (w->need_S || om == 0); j++) {
        w->S[j] = element_stiffness(l, j, om);
        if (!l->series[j])
            continue;
        const double *g = l->G + j * n;
        for (size_t r = 0; r < n; r++)
            if (g[r] != 0 && !use_schur(w, w->comp_of[r], om))
                for (size_t k = 0; k < nr; k++)
                    w->X[k * n + r] += w->S[j] * g[r] * input_dot(w, l->H + j * nin, k);
    }
}

/* D X = R with D = K - w^2 M + i w C + sum_series S g^T g at the nb
 * frequencies om of a batch (slots 0..nb; all > 0 when nb > 1), solved
 * one connected component of the DOFs at a time: in first-order form
 * through its Schur form, all frequencies together (solve_schur; its
 * series elements then enter there, not through S), or densely, one
 * frequency at a time (solve_component). */
static int solve(rtq_frf *w, size_t nb, const double *om, const double complex *given)
{
    for (size_t p = 0; p < nb; p++) {
        set_slot(w, p);
        right_hand_sides(w, om[p], given ? given + p * w->nw : NULL);
    }
    if (w->nused == 0)
        return RTQ_SUCCESS;
    for (size_t c = 0; c < w->ncomp; c++) {
        int st = RTQ_SUCCESS;
        if (use_schur(w, c, om[0]))
            st = solve_schur(w, c, nb, om);
        for (size_t p = 0; p < nb && !st && !use_schur(w, c, om[0]); p++) {
            set_slot(w, p);
            st = solve_component(w, c, om[p]);
        }
        if (st)
            return st;
    }
    return RTQ_SUCCESS;
}

/* g . X[:, k] */
static double complex row_dot(const rtq_frf *w, const double *g, size_t k)
{
    double complex s = 0;
    for (size_t t = 0; t < w->nneed; t++) {  /* the rows any output reads, ascending */
        size_t r = w->need_list[t];
        if (g[r] != 0)
            s += g[r] * w->X[k * w->n + r];
    }
    return s;
}

static double complex deflection(const rtq_frf *w, size_t j, size_t k)
{
    const rtq_vehicle_linear *l = w->lin;
    return row_dot(w, l->G + j * w->n, k) - input_dot(w, l->H + j * w->nin, k);
}

/* Force of the rail on wheelset i along axis (N per unit input of the k-th
 * solved channel): N = m_w (i w)^2 r_axis - sum_j sign_j f_j e_j.axis
 * (elements ending on the track at i; the force on end b is +f e) + the
 * lateral creep force. */
static double complex wheel_force(const rtq_frf *w, size_t i, int axis, size_t k, double om)
{
    const rtq_vehicle_linear *l = w->lin;
    double complex s = 0;
    size_t a = axis == RTQ_DOF_Y ? 1 : 2;
    size_t ch = axis == RTQ_DOF_Y ? RTQ_CHANNEL_ALIGN : RTQ_CHANNEL_LEVEL;
    if (w->chan[k] == ch)
        s += -om * om * rtq_vehicle_wheelset_rigid_mass(w->v, i) * w->E[i];
    for (size_t j = 0; j < l->nel; j++) {
        double dir[3];
        int sign = rtq_vehicle_element_on_track(w->v, j, i, dir);
        if (sign && dir[a] != 0)
            s -= sign * w->S[j] * deflection(w, j, k) * dir[a];
    }
    if (axis == RTQ_DOF_Y) {
        const double *fq = l->Fq + i * w->n, *fv = l->Fv + i * w->n;
        s += row_dot(w, fq, k) + I * om * row_dot(w, fv, k) +
             input_dot(w, l->Fw + i * w->nin, k);
    }
    return s;
}

/* row . X[:, k] for a motion output's plan: row_dot's sum, term for term */
static double complex plan_dot(const rtq_frf *w, const struct output_plan *pl, size_t k)
{
    const double complex *X = w->X + k * w->n;
    double complex s = 0;
    for (size_t t = pl->start; t < pl->start + pl->count; t++)
        s += w->plan_g[t] * X[w->plan_r[t]];
    return s;
}

static double complex output_value(const rtq_frf *w, size_t o, size_t k, double om)
{
    const struct output_plan *pl = &w->plans[o];
    rtq_vehicle_output_kind kind = pl->kind;
    switch (kind.quantity) {
    case RTQ_Q_DISPLACEMENT: return plan_dot(w, pl, k);
    case RTQ_Q_VELOCITY: return I * om * plan_dot(w, pl, k);
    case RTQ_Q_ACCELERATION: return -om * om * plan_dot(w, pl, k);
    case RTQ_Q_DEFLECTION: return deflection(w, (size_t)kind.element, k);
    case RTQ_Q_FORCE: return w->S[kind.element] * deflection(w, (size_t)kind.element, k);
    case RTQ_Q_WHEEL_RAIL_FORCE:
        return wheel_force(w, (size_t)kind.wheelset, kind.axis, k, om);
    }
    return 0;
}

void rtq_frf_set_channels(rtq_frf *w, const int use[NCH])
{
    for (int ch = 0; ch < NCH; ch++)
        w->mask[ch] = use[ch] != 0;
}

/* H at the nb frequencies f of a batch (nb = 1, or up to RTQ_SCHUR_LANES
 * frequencies all > 0), H[p] of size no x NCH for f[p]; E: NULL, or the
 * nb x nw delays to use. */
static int eval_batch(rtq_frf *w, size_t nb, const double *f, const double complex *E,
                      double complex *H)
{
    double om[RTQ_SCHUR_LANES];
    for (size_t p = 0; p < nb; p++) {
        if (!(f[p] >= 0) || !isfinite(f[p]))
            return rtq_error(RTQ_EINVAL, "frequency must be >= 0 Hz (got %g)", f[p]);
        om[p] = 2.0 * M_PI * f[p];
    }
    int st = solve(w, nb, om, E);
    if (st)
        return st;
    for (size_t p = 0; p < nb; p++) {
        double complex *Hp = H + p * w->no * NCH;
        set_slot(w, p);
        memset(Hp, 0, w->no * NCH * sizeof *Hp);
        for (size_t k = 0; k < w->nused; k++)
            for (size_t o = 0; o < w->no; o++)
                Hp[o * NCH + w->chan[k]] = output_value(w, o, k, om[p]);
    }
    return RTQ_SUCCESS;
}

/* H at the nf frequencies f (E: NULL, or their nf x nw delays), in
 * batches of up to RTQ_SCHUR_LANES frequencies > 0 (f = 0 alone). */
static int eval_list(rtq_frf *w, size_t nf, const double *f, const double complex *E,
                     double complex *H)
{
    for (size_t j = 0; j < nf;) {
        size_t nb = 1;
        while (f[j] > 0 && isfinite(f[j]) && nb < RTQ_SCHUR_LANES && j + nb < nf &&
               f[j + nb] > 0 && isfinite(f[j + nb]))
            nb++;
        const double complex *Ej = E ? E + j * w->nw : NULL;
        int st = eval_batch(w, nb, f + j, Ej, H + j * w->no * NCH);
        /* a failing batch again one frequency at a time, for the first
         * failing frequency's own status and message */
        if (st && nb > 1)
            for (size_t p = 0; p < nb; p++)
                if ((st = eval_batch(w, 1, f + j + p, Ej ? Ej + p * w->nw : NULL,
                                     H + (j + p) * w->no * NCH)))
                    break;
        if (st)
            return st;
        j += nb;
    }
    return RTQ_SUCCESS;
}

int rtq_frf_eval_many(rtq_frf *w, size_t nf, const double *f, double complex *H)
{
    return eval_list(w, nf, f, NULL, H);
}

/* E[i] *= r[i]: (a + i b)(c + i d) = (ac - bd) + i (ad + bc), written out
 * (no C99 Annex G recovery of infinities: all values are on the unit
 * circle). */
static void rotate(size_t nw, double complex *E, const double complex *r)
{
    for (size_t i = 0; i < nw; i++) {
        double a = creal(E[i]), b = cimag(E[i]), c = creal(r[i]), d = cimag(r[i]);
        E[i] = CMPLX(a * c - b * d, a * d + b * c);
    }
}

int rtq_frf_eval_grid(rtq_frf *w, double f0, double df, size_t j0, size_t nf,
                      double complex *H)
{
    if (!(f0 >= 0) || !isfinite(f0) || !(df > 0) || !isfinite(df))
        return rtq_error(RTQ_EINVAL, "frequency grid needs f0 >= 0 and step > 0 Hz (got %g, "
                         "%g)", f0, df);
    size_t nw = w->nw, L = RTQ_SCHUR_LANES, j = j0 - j0 % RTQ_FRF_ANCHOR;
    double complex *E = w->Egrid, *r = w->Egrid + L * nw;
    double f[RTQ_SCHUR_LANES];
    delays(w, 2.0 * M_PI * df, r);
    delays(w, 2.0 * M_PI * (f0 + (double)j * df), E);
    for (; j < j0; j++)
        rotate(nw, E, r);
    for (size_t q = 0; q < nf; q += L) {
        size_t nb = nf - q < L ? nf - q : L;
        for (size_t p = 0; p < nb; p++, j++) {
            double complex *Ep = E + p * nw;
            f[p] = f0 + (double)j * df;
            if (p > 0)
                memcpy(Ep, Ep - nw, nw * sizeof *Ep);
            if (j % RTQ_FRF_ANCHOR == 0)
                delays(w, 2.0 * M_PI * f[p], Ep);
            else if (p > 0 || q > 0)
                rotate(nw, Ep, r);
        }
        int st = eval_list(w, nb, f, E, H + q * w->no * NCH);
        if (st)
            return st;
        memcpy(E, E + (nb - 1) * nw, nw * sizeof *E);   /* the last, for the next */
    }
    return RTQ_SUCCESS;
}

int rtq_frf_eval(rtq_frf *w, double f, double complex *H)
{
    return rtq_frf_eval_many(w, 1, &f, H);
}

/* S[o] from the track PSD values g[ch] = G_ch(f/v), eq. 5-61. */
static void response_from_values(rtq_frf *w, const double *g, double *S)
{
    double v = w->lin->speed;
    for (size_t o = 0; o < w->no; o++) {
        double s = 0;
        for (size_t ch = 0; ch < NCH; ch++) {
            double complex h = w->Hbuf[o * NCH + ch];
            if (g[ch] != 0 && w->mask[ch])
                s += creal(h * conj(h)) * g[ch] / v;   /* eq. 5-61: S(n)/v */
        }
        S[o] = s;
    }
}

int rtq_frf_response_psd(rtq_frf *w, const rtq_spectrum *psd, double f, double *S)
{
    double g[NCH];
    if (!(f > 0))
        return rtq_error(RTQ_EINVAL, "response PSD needs f > 0 Hz (got %g)", f);
    int st = rtq_spectrum_eval(psd, f / w->lin->speed, g);
    if (!st)
        st = rtq_frf_eval(w, f, w->Hbuf);
    if (!st)
        response_from_values(w, g, S);
    return st;
}

int rtq_frf_check_coverage(const rtq_frf *w, const rtq_spectrum *psd, double f1, double f2)
{
    double v = w->lin->speed, n0, n1;
    if (rtq_spectrum_covers(psd, f1 / v, f2 / v))
        return RTQ_SUCCESS;
    rtq_spectrum_range(psd, &n0, &n1);
    return rtq_error(RTQ_EDATA, "measured track PSD covers f = %g..%g Hz at %g m/s, needed "
                     "f = %g..%g Hz", n0 * v, n1 * v, v, f1, f2);
}

/* ------------------------------------------------------------ band variance */

typedef struct {
    rtq_frf *w;
    double *S;
    int status;
} integrand_ctx;

static double integrand(double f, void *p)
{
    integrand_ctx *ctx = p;
    if (ctx->status)
        return 0;
    ctx->status = rtq_frf_response_psd(ctx->w, ctx->w->psd, f, ctx->S);
    return ctx->status ? 0 : ctx->S[ctx->w->out];
}

/* Integrate every output over [f1, f2]; pts (npts >= 2, with f1 and f2 at
 * the ends) are break points for QAGP, NULL for plain QAG. */
static int integrate(rtq_frf *w, double f1, double f2, const double *pts, size_t npts,
                     double *var)
{
    size_t limit = 2000 + 2 * npts;
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(limit);
    double *S = malloc((w->no ? w->no : 1) * sizeof *S);
    double *p = pts ? malloc(npts * sizeof *p) : NULL;
    if (!ws || !S || (pts && !p)) {
        gsl_integration_workspace_free(ws);
        free(S);
        free(p);
        return rtq_error(RTQ_ENOMEM, "out of memory");
    }
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    integrand_ctx ctx = {w, S, RTQ_SUCCESS};
    gsl_function fn = {integrand, &ctx};
    int st = RTQ_SUCCESS;
    for (size_t o = 0; o < w->no && !st; o++) {
        double result, abserr;
        int gs;
        w->out = o;
        if (pts) {
            memcpy(p, pts, npts * sizeof *p);      /* qagp may reorder its copy */
            gs = gsl_integration_qagp(&fn, p, npts, 0.0, 1e-8, limit, ws, &result, &abserr);
        } else {
            gs = gsl_integration_qag(&fn, f1, f2, 0.0, 1e-8, limit, GSL_INTEG_GAUSS21, ws,
                                     &result, &abserr);
        }
        if (ctx.status)
            st = ctx.status;
        else if (gs && abserr > 1e-6 * fabs(result))
            st = rtq_error(RTQ_ENUMERIC, "band variance of output %zu did not converge "
                           "(%s)", o, gsl_strerror(gs));
        else
            var[o] = result;
    }
    gsl_set_error_handler(old);
    gsl_integration_workspace_free(ws);
    free(S);
    free(p);
    return st;
}

/* Break points for a tabulated spectrum: f1, the nodes f = v n_k strictly
 * inside, f2. The band's ends are evaluated first, so that a measured
 * range that is an error outside fails before any quadrature. */
static int node_breaks(const rtq_frf *w, const rtq_spectrum *psd, double f1, double f2,
                       double **pts, size_t *np)
{
    double v = w->lin->speed, g[NCH];
    const double *n;
    size_t count = rtq_spectrum_nodes(psd, &n);
    int st;
    if ((st = rtq_spectrum_eval(psd, f1 / v, g)) || (st = rtq_spectrum_eval(psd, f2 / v, g)))
        return st;
    double *p = malloc((count + 4) * sizeof *p);
    if (!p)
        return rtq_error(RTQ_ENOMEM, "out of memory");
    size_t k = 0;
    p[k++] = f1;
    for (size_t i = 0; i < count; i++)
        if (n[i] * v > f1 && n[i] * v < f2)
            p[k++] = n[i] * v;
    p[k++] = f2;
    *pts = p;
    *np = k;
    return RTQ_SUCCESS;
}

int rtq_frf_band_variance(rtq_frf *w, const rtq_spectrum *psd, double f1, double f2,
                          double *var)
{
    if (!(f1 > 0) || !(f2 > f1) || !isfinite(f2))
        return rtq_error(RTQ_EINVAL, "band needs 0 < f1 < f2 (got %g, %g)", f1, f2);
    const double *n;
    double *pts = NULL;
    size_t np = 0;
    int st = RTQ_SUCCESS;
    if (rtq_spectrum_nodes(psd, &n) > 0)
        st = node_breaks(w, psd, f1, f2, &pts, &np);
    if (st)
        return st;
    w->psd = psd;
    st = integrate(w, f1, f2, pts, np, var);
    w->psd = NULL;
    free(pts);
    return st;
}
