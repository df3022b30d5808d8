/* test_sim.c — the time-domain simulator against independent oracles
 * (docs/sim.md §4): static loads sum to the weight, free decay identified
 * from the simulated states has the eigenvalues of rtq-modal within 1 %,
 * an undamped model conserves energy, a friction damper in series with a
 * spring dissipates 4 F (x_o - F/k) per cycle (compendium eq. 6-76), and
 * the errors of bad parameters and short tracks. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_json.h"
#include "rtq_modal.h"
#include "rtq_sim.h"
#include "rtq_test.h"
#include "rtq_test_sim.h"
#include "rtq_vehicle.h"
#include "rtq_vehicle_force.h"
#include "rtq_vehicle_linear.h"

/* A run without track from rest; NULL on failure. */
static rtq_sim *free_run(const rtq_vehicle *v, double rtol, double atol, const double *q0,
                         const double *qd0)
{
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 20, p.track = 0, p.rtol = rtol, p.atol = atol, p.hmax = 0.01;
    return started_run(v, &p, NULL, 0, q0, qd0);
}

/* ------------------------------------------------------------ static loads */

static void test_static_loads(const char *name)
{
    rtq_vehicle *v = NULL;
    rtq_test_int(rtq_vehicle_load(name, &v), RTQ_SUCCESS, "load model");
    rtq_sim *s = v ? free_run(v, 1e-6, 1e-10, NULL, NULL) : NULL;
    if (!s) {
        rtq_vehicle_free(v);
        return;
    }
    double *row = calloc(rtq_sim_ncolumns(s), sizeof *row);
    rtq_test_int(rtq_sim_output(s, 0.0, row), RTQ_SUCCESS, "output at t = 0");
    rtq_test_int(rtq_sim_output(s, 1.0, row), RTQ_SUCCESS, "output at t = 1 s");
    double sum = 0;
    for (size_t i = 0; i < rtq_vehicle_nwheelsets(v); i++) {
        char l[64], r[64];
        snprintf(l, sizeof l, "%sl.Q", rtq_vehicle_wheelset_name(v, i));
        snprintf(r, sizeof r, "%sr.Q", rtq_vehicle_wheelset_name(v, i));
        sum += row[column(s, l)] + row[column(s, r)];
    }
    char desc[128];
    snprintf(desc, sizeof desc, "%s: wheel loads at rest sum to the weight", name);
    rtq_test_rel(sum, rtq_vehicle_weight(v), 1e-9, desc);
    free(row);
    rtq_sim_free(s);
    rtq_vehicle_free(v);
}

/* A constant level offset under every wheelset: the equilibrium start
 * lifts the vehicle by it with no transient; the loads stay the weight. */
static void test_equilibrium_on_offset(void)
{
    rtq_vehicle *v = NULL;
    rtq_vehicle_load("coach-vertical", &v);
    if (!v)
        return;
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 50;
    rtq_sim *s = NULL;
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_SUCCESS, "alloc on a track");
    double rows[5 * 200];
    for (int k = 0; k < 200; k++) {
        double *r = rows + 5 * k;
        r[0] = 0.5 * k, r[1] = 0.01, r[2] = 0, r[3] = 0.002, r[4] = 0;
    }
    rtq_test_int(rtq_sim_need_track(s, 0), 1, "track needed before any is pushed");
    rtq_test_int(rtq_sim_push_track(s, rows, 200), RTQ_SUCCESS, "push track");
    rtq_test_int(rtq_sim_need_track(s, 0.5), 0, "track covers t = 0.5 s");
    rtq_test_int(rtq_sim_start(s), RTQ_SUCCESS, "start from the equilibrium");
    double row[64];
    rtq_test_int(rtq_sim_output(s, 0.5, row), RTQ_SUCCESS, "output at 0.5 s");
    long cz = column(s, "carbody-z"), acc = column(s, "acc-front");
    rtq_test_abs(row[cz], 0.01, 1e-9, "carbody lifted by the level offset");
    rtq_test_abs(row[acc], 0, 1e-6, "no transient: acceleration 0");
    rtq_test_rel(row[column(s, "w1l.Q")] + row[column(s, "w1r.Q")] +
                 row[column(s, "w2l.Q")] + row[column(s, "w2r.Q")] +
                 row[column(s, "w3l.Q")] + row[column(s, "w3r.Q")] +
                 row[column(s, "w4l.Q")] + row[column(s, "w4r.Q")],
                 rtq_vehicle_weight(v), 1e-9, "loads on the offset track sum to the weight");
    rtq_test_int(rtq_sim_output(s, 30.0, row), RTQ_EDATA, "beyond the track: EDATA");
    rtq_test_contains(rtq_error_message(), "track input too short", "message says so");
    rtq_sim_free(s);
    rtq_vehicle_free(v);
}

/* ------------------------------------------------------------ free decay */

/* Eigenvalues of the sampled free response u_{k+1} = Phi u_k identified by
 * least squares from m + 1 states (dynamic mode decomposition: Schmid,
 * J. Fluid Mech. 656 (2010)), lambda = log(mu) / dt. */
static int identify(rtq_sim *s, size_t nu, size_t m, double dt, double complex *lam)
{
    double *U = malloc(nu * (m + 1) * sizeof *U), *row = malloc(256 * sizeof *row);
    int ok = U && row;
    for (size_t k = 0; ok && k <= m; k++) {
        const double *q, *qd, *st;
        ok = rtq_sim_output(s, (double)k * dt, row) == RTQ_SUCCESS;
        rtq_sim_state(s, &q, &qd, &st);
        memcpy(U + k * nu, q, nu / 2 * sizeof *U);
        memcpy(U + k * nu + nu / 2, qd, nu / 2 * sizeof *U);
    }
    /* U0^T Phi^T = U1^T: rows k of U0^T are u_k (row-major U has them). */
    double *A = malloc(m * nu * sizeof *A), *B = malloc(m * nu * sizeof *B);
    ok = ok && A && B;
    for (size_t k = 0; ok && k < m; k++)
        for (size_t i = 0; i < nu; i++)
            A[k * nu + i] = U[k * nu + i], B[k * nu + i] = U[(k + 1) * nu + i];
    ok = ok && LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', (lapack_int)m, (lapack_int)nu,
                             (lapack_int)nu, A, (lapack_int)nu, B, (lapack_int)nu) == 0;
    /* B's first nu rows hold Phi^T */
    double *Phi = malloc(nu * nu * sizeof *Phi), *wr = malloc(nu * sizeof *wr),
           *wi = malloc(nu * sizeof *wi);
    ok = ok && Phi && wr && wi;
    for (size_t i = 0; ok && i < nu; i++)
        for (size_t j = 0; j < nu; j++)
            Phi[i * nu + j] = B[j * nu + i];
    ok = ok && LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)nu, Phi, (lapack_int)nu,
                             wr, wi, NULL, 1, NULL, 1) == 0;
    for (size_t i = 0; ok && i < nu; i++)
        lam[i] = clog(wr[i] + I * wi[i]) / dt;
    free(U); free(row); free(A); free(B); free(Phi); free(wr); free(wi);
    return ok;
}

static void test_free_decay(const char *name, double dt, size_t m)
{
    rtq_vehicle *v = NULL;
    rtq_vehicle_load(name, &v);
    if (!v)
        return;
    size_t n = rtq_vehicle_ndof(v), nu = 2 * n;
    double q0[32], qd0[32];
    for (size_t i = 0; i < n; i++)  /* a generic state: every mode excited */
        q0[i] = 1e-3 * (1 + 0.37 * (double)i), qd0[i] = 1e-3 * (0.5 - 0.23 * (double)i);
    rtq_sim *s = free_run(v, 1e-10, 1e-14, q0, qd0);
    rtq_vehicle_linear *lin = NULL;
    rtq_modal *w = NULL;
    rtq_mode modes[64];
    size_t nm = 0;
    double complex lam[64];
    int ok = s && rtq_vehicle_linearise(v, 20, &lin) == RTQ_SUCCESS &&
             rtq_modal_alloc(rtq_vehicle_nstates(lin), &w) == RTQ_SUCCESS &&
             rtq_modal_solve(w, lin, modes, &nm, NULL) == RTQ_SUCCESS &&
             identify(s, nu, m, dt, lam);
    char desc[160];
    snprintf(desc, sizeof desc, "%s: free decay identified", name);
    rtq_test_int(ok, 1, desc);
    for (size_t k = 0; ok && k < nm; k++) {
        double complex ref = modes[k].re + I * modes[k].im;
        size_t best = 0;
        for (size_t i = 1; i < nu; i++)
            if (cabs(lam[i] - ref) < cabs(lam[best] - ref))
                best = i;
        double f = cabs(lam[best]) / (2 * M_PI), z = -creal(lam[best]) / cabs(lam[best]);
        snprintf(desc, sizeof desc, "%s mode %zu: frequency %.4f Hz within 1 %% of rtq-modal",
                 name, k + 1, modes[k].freq_hz);
        rtq_test_rel(f, modes[k].freq_hz, 0.01, desc);
        snprintf(desc, sizeof desc, "%s mode %zu: damping %.4f within 1 %% of rtq-modal",
                 name, k + 1, modes[k].damping);
        rtq_test_rel(z, modes[k].damping, 0.01, desc);
    }
    rtq_modal_free(w);
    rtq_vehicle_linear_free(lin);
    rtq_sim_free(s);
    rtq_vehicle_free(v);
}

/* The classical reading of a 1-DOF decay: damped period from successive
 * upward zero crossings, damping from the logarithmic decrement. */
static void test_log_decrement(void)
{
    rtq_vehicle *v = NULL;
    rtq_vehicle_load("seed-1dof", &v);
    double q0 = 0.01;
    rtq_sim *s = v ? free_run(v, 1e-9, 1e-13, &q0, NULL) : NULL;
    if (!s) {
        rtq_vehicle_free(v);
        return;
    }
    double row[32], prev = q0, tc[3], peak[2] = {0, 0}, dt = 1e-4;
    long cz = column(s, "carbody-z");
    int nc = 0;
    for (size_t k = 1; nc < 3 && k < 100000; k++) {
        rtq_sim_output(s, (double)k * dt, row);
        double z = row[cz];
        if (prev < 0 && z >= 0)
            tc[nc++] = (double)(k - 1) * dt + dt * (-prev) / (z - prev);
        if (nc >= 1 && nc <= 2)
            peak[nc - 1] = fmax(peak[nc - 1], z);
        prev = z;
    }
    double fd = 1 / (tc[1] - tc[0]), delta = log(peak[0] / peak[1]);
    double zeta = delta / sqrt(4 * M_PI * M_PI + delta * delta);
    double m = 38200, k = 2160e3, c = 160e3;   /* seed-1dof (compendium §5.2.1) */
    rtq_test_rel(fd, sqrt(k / m) * sqrt(1 - c * c / (4 * m * k)) / (2 * M_PI), 0.001,
                 "1-DOF damped frequency from zero crossings");
    rtq_test_rel(zeta, c / (2 * sqrt(m * k)), 0.01, "1-DOF damping from the log decrement");
    rtq_sim_free(s);
    rtq_vehicle_free(v);
}

/* ------------------------------------------------------------ energy */

static const char undamped[] =
    "{\"name\": \"undamped\", \"source\": \"test\", \"bodies\": ["
    " {\"name\": \"a\", \"mass_kg\": 1000, \"position_m\": [0, 0, 1], \"dofs\": [\"z\"]},"
    " {\"name\": \"b\", \"mass_kg\": 300, \"position_m\": [0, 0, 0.5], \"dofs\": [\"z\"]}],"
    " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0, \"mass_kg\": 0}],"
    " \"elements\": ["
    "  {\"name\": \"s2\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"a\"},"
    "   \"b\": {\"body\": \"b\"}, \"stiffness_N_m\": 1e6},"
    "  {\"name\": \"s1\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"b\"},"
    "   \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 4e6}],"
    " \"outputs\": [{\"name\": \"a-z\", \"quantity\": \"displacement\", \"body\": \"a\","
    "   \"direction\": \"z\"}]}";

static double energy(const rtq_vehicle *v, const rtq_sim *s)
{
    const double *q, *qd, *st;
    rtq_sim_state(s, &q, &qd, &st);
    size_t n = rtq_vehicle_ndof(v);
    double e = 0;
    for (size_t i = 0; i < n; i++)
        e += 0.5 * rtq_vehicle_dof_mass(v, i) * qd[i] * qd[i];
    for (size_t j = 0; j < rtq_vehicle_nelements(v); j++) {
        const double *g = rtq_vehicle_element_g(v, j);
        double d = 0;
        for (size_t i = 0; i < n; i++)
            d += g[i] * q[i];
        e += 0.5 * rtq_vehicle_element_law(v, j)->k * d * d;
    }
    return e;
}

/* The largest relative energy error over 10 s (about 15 periods). */
static double energy_drift(double rtol)
{
    rtq_vehicle *v = from_text(undamped);
    double q0[2] = {0.01, -0.004};
    rtq_sim *s = v ? free_run(v, rtol, rtol * 1e-4, q0, NULL) : NULL;
    if (!s) {
        rtq_vehicle_free(v);
        return NAN;
    }
    double row[32], e0 = energy(v, s), worst = 0;
    for (int k = 1; k <= 1000; k++) {
        rtq_sim_output(s, 0.01 * k, row);
        worst = fmax(worst, fabs(energy(v, s) - e0) / e0);
    }
    rtq_sim_free(s);
    rtq_vehicle_free(v);
    return worst;
}

/* BDF is not symplectic: the energy of an undamped model drifts, by an
 * amount the tolerance controls. */
static void test_energy(void)
{
    double loose = energy_drift(1e-7), tight = energy_drift(1e-11);
    rtq_test_abs(loose, 0, 1e-3, "undamped, rtol 1e-7: energy within 1e-3 over 10 s");
    rtq_test_abs(tight, 0, 1e-6, "undamped, rtol 1e-11: energy within 1e-6 over 10 s");
    rtq_test_int(tight < loose / 100, 1, "the drift falls with the tolerance");
}

/* ------------------------------------------------------------ friction */

/* A friction damper (F = 1 kN) in series with a spring (k = 1 MN/m)
 * driven with x_o = 5 mm: 4 F (x_o - F/k) = 16 J per cycle at any
 * frequency (compendium eq. 6-76; references.md §V10.4). The
 * slider is a 1 kg body; the friction acts against a wheelset 20 m behind,
 * on track that is still level (a fixed point). */
static const char saint_venant[] =
    "{\"name\": \"saint-venant\", \"source\": \"test\", \"bodies\": ["
    " {\"name\": \"slider\", \"mass_kg\": 1, \"position_m\": [0, 0, 0.5], \"dofs\": [\"z\"]}],"
    " \"wheelsets\": [{\"name\": \"drive\", \"x_m\": 0, \"mass_kg\": 0},"
    "                {\"name\": \"ground\", \"x_m\": -20, \"mass_kg\": 0}],"
    " \"elements\": ["
    "  {\"name\": \"spring\", \"type\": \"spring\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"slider\"}, \"b\": {\"track\": \"drive\"}, \"stiffness_N_m\": 1e6},"
    "  {\"name\": \"friction\", \"type\": \"friction\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"slider\"}, \"b\": {\"track\": \"ground\"},"
    "   \"friction_force_N\": 1000, \"regularisation_velocity_m_s\": 1e-5}],"
    " \"outputs\": [{\"name\": \"spring-force\", \"quantity\": \"force\", \"element\": \"spring\"}]}";

static void test_friction_cycle(void)
{
    rtq_vehicle *v = from_text(saint_venant);
    if (!v)
        return;
    double xo = 0.005, dx = 0.002, speed = 1.0;   /* 1 Hz: wavelength 1 m */
    size_t nrows = 12500;
    double *rows = calloc(5 * nrows, sizeof *rows);
    for (size_t k = 0; k < nrows; k++) {
        double X = (double)k * dx;
        rows[5 * k] = X;
        rows[5 * k + 1] = X >= 20 ? xo * sin(2 * M_PI * (X - 20)) : 0;
    }
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = speed, p.rtol = 1e-8, p.atol = 1e-12, p.hmax = 1e-3;
    rtq_sim *s = NULL;
    int ok = rtq_sim_alloc(v, &p, &s) == RTQ_SUCCESS &&
             rtq_sim_push_track(s, rows, nrows) == RTQ_SUCCESS && rtq_sim_start(s) == 0;
    rtq_test_int(ok, 1, "friction model runs");
    long cf = s ? column(s, "spring-force") : -1;
    double row[32], work = 0, fprev = 0, dt = 1e-4;
    for (size_t k = 0; ok && k <= 30000; k++) {
        double t = (double)k * dt;
        ok = rtq_sim_output(s, t, row) == RTQ_SUCCESS;
        double f = row[cf], wd = 2 * M_PI * xo * cos(2 * M_PI * t);
        if (t > 1 + 0.5 * dt && t <= 2 + 0.5 * dt)   /* the second cycle, trapezoid */
            work += 0.5 * dt * (f * wd + fprev);
        fprev = f * wd;
    }
    rtq_test_int(ok, 1, "three cycles simulated");
    rtq_test_rel(fabs(work), 4 * 1000 * (xo - 1000 / 1e6), 0.01,
                 "friction damper: 4 F (x_o - F/k) = 16 J per cycle");
    free(rows);
    rtq_sim_free(s);
    rtq_vehicle_free(v);
}

/* ------------------------------------------------------------ flexible track */

/* s when ok, else NULL with s freed. */
static rtq_sim *kept_if(rtq_sim *s, int ok)
{
    if (ok)
        return s;
    rtq_sim_free(s);
    return NULL;
}

/* nrows track rows {X, level, 0, 0, 0}: a 5 mm, 3 m sine from X = -40 m
 * every 0.05 m (calloc'ed; NULL when out of memory). */
static double *sine_rows(size_t nrows)
{
    double *rows = calloc(5 * nrows, sizeof *rows);
    for (size_t k = 0; rows && k < nrows; k++) {
        rows[5 * k] = (double)k * 0.05 - 40;
        rows[5 * k + 1] = 0.005 * sin(2 * M_PI * rows[5 * k] / 3.0);
    }
    return rows;
}

/* v on track t made flat (no sleeper modulation, no track input) from
 * its equilibrium for 0.5 s at tight tolerances; the last row in row[32];
 * NULL on failure. */
static rtq_sim *run_flat(const rtq_vehicle *v, rtq_sim_track *t, double *row)
{
    t->pad_alpha = 0;
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 20, p.track = 0, p.flexible = t, p.rtol = 1e-8, p.atol = 1e-12;
    rtq_sim *s = NULL;
    int ok = rtq_sim_alloc(v, &p, &s) == RTQ_SUCCESS && rtq_sim_start(s) == RTQ_SUCCESS &&
             rtq_sim_ncolumns(s) <= 32 && rtq_sim_output(s, 0.5, row) == RTQ_SUCCESS;
    return kept_if(s, ok);
}

/* On a flat track without sleeper modulation the rail sinks by the load
 * over the series stiffness of pad, ballast and ground, the loads still sum
 * to the weight, and the carbody follows the rail down. */
static void test_flexible_static(void)
{
    rtq_vehicle *v = NULL;
    rtq_sim_track t;
    rtq_test_int(rtq_sim_track_load("concrete-summer", &t), RTQ_SUCCESS, "load a track model");
    rtq_test_rel(t.pad_k, 210e6, 0, "concrete summer pad K0 (corrected mapping)");
    rtq_test_rel(t.sleeper_spacing, 0.65, 0, "concrete sleeper spacing");
    rtq_vehicle_load("seed-1dof", &v);
    if (!v)
        return;
    double row[32];
    rtq_sim *s = run_flat(v, &t, row);
    int ok = s != NULL;
    rtq_test_int(ok, 1, "run 0.5 s on a flexible track");
    if (ok) {
        double load = rtq_vehicle_weight(v);   /* seed-1dof: one wheelset */
        double zr = -load * (1 / t.pad_k + 1 / t.ballast_k + 1 / t.ground_k);
        rtq_test_rel(row[column(s, "w1.zr")], zr, 1e-9, "rail deflection = load / series k");
        rtq_test_rel(row[column(s, "carbody-z")], zr, 1e-9, "carbody follows the rail down");
        rtq_test_rel(row[column(s, "w1l.Q")] + row[column(s, "w1r.Q")], load, 1e-9,
                     "loads on the flexible track sum to the weight");
    }
    rtq_sim_free(s);
    rtq_vehicle_free(v);
    rtq_test_int(rtq_sim_track_load("no-such-track", &t), RTQ_ENOTFOUND, "unknown track model");
}

/* The receptance at the rail (force on the rail, no wheelset) of a track
 * at frequency f: the chain's dynamic stiffness solved for the rail. */
static double complex track_receptance(const rtq_sim_track *t, double f)
{
    double complex s = 2 * M_PI * f * I;
    if (t->masses == 1)
        return 1 / (t->pad_k + t->pad_c * s + t->rail_mass * s * s);
    /* from the ground up: each mass node's impedance, couplings in series */
    double complex z = t->ground_k + t->ground_c * s + t->ballast_mass * s * s;
    z = 1 / (1 / z + 1 / (t->ballast_k + t->ballast_c * s)) + t->sleeper_mass * s * s;
    z = 1 / (1 / z + 1 / (t->pad_k + t->pad_c * s)) + t->rail_mass * s * s;
    return 1 / z;
}

/* The one-mass track (compendium §2.4.3) reduced from concrete-summer:
 * the shipped file holds the reduction's values; its static stiffness is
 * the series stiffness; its receptance follows the three-mass track's
 * within 7.5 % in magnitude and 4.5 degrees in phase up to 50 Hz (docs/sim.md §6;
 * measured 7.4 %, 4.1 degrees); the rail sinks by load / K on a flat
 * track. */
static void test_one_mass_track(void)
{
    rtq_sim_track three, one, file;
    int ok = rtq_sim_track_load("concrete-summer", &three) == RTQ_SUCCESS &&
             rtq_sim_track_one_mass(&three, &one) == RTQ_SUCCESS &&
             rtq_sim_track_load("concrete-summer-one-mass", &file) == RTQ_SUCCESS;
    rtq_test_int(ok, 1, "load and reduce concrete-summer");
    if (!ok)
        return;
    rtq_test_int(file.masses, 1, "one-mass file: one mass");
    rtq_test_rel(file.rail_mass, one.rail_mass, 1e-12, "file = reduction: mass");
    rtq_test_rel(file.pad_k, one.pad_k, 1e-12, "file = reduction: stiffness");
    rtq_test_rel(file.pad_c, one.pad_c, 1e-12, "file = reduction: damping");
    rtq_test_rel(file.pad_alpha, one.pad_alpha, 1e-12, "file = reduction: modulation");
    rtq_test_rel(one.pad_k, 1 / (1 / three.pad_k + 1 / three.ballast_k + 1 / three.ground_k),
                 1e-12, "one mass: the series stiffness (references.md §V9.3: 79.16 MN/m)");
    rtq_test_rel(one.pad_k, 79.16e6, 1e-4, "one mass: 79.16 MN/m");
    double worst_mag = 0, worst_phase = 0;
    for (double f = 1; f <= 50; f += 1) {
        double complex a3 = track_receptance(&three, f), a1 = track_receptance(&one, f);
        worst_mag = fmax(worst_mag, fabs(cabs(a1) / cabs(a3) - 1));
        worst_phase = fmax(worst_phase, fabs(carg(a1 / a3)) * 180 / M_PI);
    }
    rtq_test_abs(worst_mag, 0, 0.075, "one mass: receptance magnitude within 7.5 % to 50 Hz");
    rtq_test_abs(worst_phase, 0, 4.5, "one mass: receptance phase within 4.5 deg to 50 Hz");
    rtq_test_int(rtq_sim_track_one_mass(&one, &file), RTQ_EINVAL, "one mass reduced again");

    rtq_vehicle *v = NULL;
    rtq_vehicle_load("seed-1dof", &v);
    if (!v)
        return;
    double row[32];
    rtq_sim *s = run_flat(v, &one, row);
    ok = s != NULL;
    rtq_test_int(ok, 1, "run 0.5 s on one track mass");
    if (ok) {
        double zr = -rtq_vehicle_weight(v) / one.pad_k;
        rtq_test_rel(row[column(s, "w1.zr")], zr, 1e-9, "one mass: deflection = load / K");
        rtq_test_rel(row[column(s, "carbody-z")], zr, 1e-9, "one mass: carbody follows");
    }
    rtq_sim_free(s);
    rtq_vehicle_free(v);
}

/* coach-vertical on one track mass over a 5 mm, 3 m sine at 30 m/s to
 * t = 1 s with the integrator `method`; row[] the last output; NULL on
 * failure. */
static rtq_sim *run_method(const rtq_vehicle *v, enum rtq_sim_method method, double rtol,
                           double atol, double *row)
{
    rtq_sim_track t;
    size_t nrows = 4000;
    double *rows = sine_rows(nrows);
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 30, p.flexible = &t, p.x0 = 0, p.method = method, p.rtol = rtol, p.atol = atol;
    rtq_sim *s = NULL;
    int ok = rows && rtq_sim_track_load("concrete-summer-one-mass", &t) == RTQ_SUCCESS &&
             rtq_sim_alloc(v, &p, &s) == RTQ_SUCCESS &&
             rtq_sim_push_track(s, rows, nrows) == RTQ_SUCCESS &&
             rtq_sim_start(s) == RTQ_SUCCESS && rtq_sim_ncolumns(s) <= 64;
    for (int k = 1; ok && k <= 100; k++)
        ok = rtq_sim_output(s, 0.01 * k, row) == RTQ_SUCCESS;
    free(rows);
    return kept_if(s, ok);
}

/* --method erk (ARKODE's explicit Dormand-Prince 5(4)) integrates the same equations:
 * at tight tolerances it agrees with BDF to 1e-6 of the response, with
 * fewer steps and no Jacobian; an unknown method is refused. */
static void test_erk(void)
{
    rtq_vehicle *v = NULL;
    rtq_vehicle_load("coach-vertical", &v);
    if (!v)
        return;
    double rb[64], re[64];
    rtq_sim *b = run_method(v, RTQ_SIM_BDF, 1e-8, 1e-11, rb);
    rtq_sim *e = run_method(v, RTQ_SIM_ERK, 1e-8, 1e-11, re);
    rtq_test_true(b && e, "one track mass: BDF and ERK runs");
    if (b && e) {
        long cz = column(b, "carbody-z"), cq = column(b, "w1l.Q"), cr = column(b, "w1.zr");
        rtq_test_abs(re[cz] - rb[cz], 0, 1e-6 * 0.005, "ERK = BDF: carbody-z");
        rtq_test_abs(re[cr] - rb[cr], 0, 1e-6 * 0.005, "ERK = BDF: w1.zr");
        rtq_test_rel(re[cq], rb[cq], 1e-6, "ERK = BDF: w1l.Q");
        rtq_sim_stats sb, se;
        rtq_sim_get_stats(b, &sb);
        rtq_sim_get_stats(e, &se);
        rtq_test_true(se.steps > 0 && se.steps < sb.steps, "ERK: fewer steps than BDF");
        rtq_test_int((int)se.jac_evals, 0, "ERK: no Jacobian");
        rtq_test_true(se.rhs_evals >= 6 * se.steps, "ERK: six new stages a step at least");
    }
    rtq_sim_free(b);
    rtq_sim_free(e);
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 10, p.method = (enum rtq_sim_method)7;
    rtq_sim *s = NULL;
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_EINVAL, "unknown integrator method");
    rtq_vehicle_free(v);
}

/* With Hertz contact the wheel sits G_H Q0^(2/3) below the rail: the
 * carbody of coach-vertical (four equal wheel loads) follows the wheels;
 * Hertz needs an unsprung mass. */
static void test_hertz_static(void)
{
    rtq_vehicle *v = NULL;
    rtq_sim_track t;
    rtq_sim_track_load("concrete-summer", &t);
    t.pad_alpha = 0, t.hertz_gh = 4.2e-8;
    rtq_vehicle_load("coach-vertical", &v);
    if (!v)
        return;
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 20, p.track = 0, p.flexible = &t, p.rtol = 1e-8, p.atol = 1e-12;
    rtq_sim *s = NULL;
    int ok = rtq_sim_alloc(v, &p, &s) == RTQ_SUCCESS && rtq_sim_start(s) == RTQ_SUCCESS;
    rtq_test_int(ok, 1, "start with Hertz contact");
    double row[64];
    ok = ok && rtq_sim_output(s, 0.2, row) == RTQ_SUCCESS;
    if (ok) {
        double Q0 = rtq_vehicle_weight(v) / 8, L = 2 * Q0;
        double zr = -L * (1 / t.pad_k + 1 / t.ballast_k + 1 / t.ground_k);
        rtq_test_rel(row[column(s, "w1.zr")], zr, 1e-9, "Hertz: rail deflection");
        rtq_test_rel(row[column(s, "carbody-z")], zr - 4.2e-8 * pow(Q0, 2.0 / 3.0), 1e-9,
                     "Hertz: carbody follows the wheels, G_H Q0^(2/3) below the rail");
        rtq_test_rel(row[column(s, "w2r.Q")], Q0, 1e-9, "Hertz: wheel load Q0");
        rtq_test_rel(row[column(s, "w2r.contact")], 1, 0, "Hertz: in contact");
    }
    rtq_sim_free(s);
    rtq_vehicle_free(v);
    rtq_vehicle_load("seed-2dof", &v);    /* wheelset without mass */
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_EDATA, "Hertz without an unsprung mass");
    rtq_test_contains(rtq_error_message(), "unsprung mass", "message says why");
    rtq_vehicle_free(v);
}

/* ------------------------------------------------------------ Jacobian */

/* Every element law, series states included, between two bodies and the
 * track (the values are arbitrary; the bump stop is in contact). */
static const char all_laws[] =
    "{\"name\": \"all-laws\", \"source\": \"test\", \"bodies\": ["
    " {\"name\": \"a\", \"mass_kg\": 100, \"position_m\": [0, 0, 1], \"dofs\": [\"z\"]},"
    " {\"name\": \"b\", \"mass_kg\": 50, \"position_m\": [0, 0, 0.5], \"dofs\": [\"z\"]}],"
    " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0, \"mass_kg\": 0}],"
    " \"elements\": ["
    "  {\"name\": \"k\", \"type\": \"spring-damper\", \"direction\": \"z\", \"a\": {\"body\": \"a\"},"
    "   \"b\": {\"body\": \"b\"}, \"stiffness_N_m\": 1e5, \"damping_N_s_m\": 1e3},"
    "  {\"name\": \"s\", \"type\": \"series\", \"direction\": \"z\", \"a\": {\"body\": \"a\"},"
    "   \"b\": {\"body\": \"b\"}, \"stiffness_N_m\": 2e5, \"damping_N_s_m\": 3e3},"
    "  {\"name\": \"bs\", \"type\": \"bumpstop\", \"direction\": \"z\", \"a\": {\"body\": \"a\"},"
    "   \"b\": {\"body\": \"b\"}, \"gap_m\": 0, \"stiffness_N_m\": 1e5,"
    "   \"cubic_stiffness_N_m3\": 1e9},"
    "  {\"name\": \"fr\", \"type\": \"friction\", \"direction\": \"z\", \"a\": {\"body\": \"a\"},"
    "   \"b\": {\"body\": \"b\"}, \"friction_force_N\": 100,"
    "   \"regularisation_velocity_m_s\": 0.05},"
    "  {\"name\": \"hd\", \"type\": \"hydraulic-damper\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"a\"}, \"b\": {\"body\": \"b\"}, \"damping_N_s_m\": 2e3,"
    "   \"blowoff_force_N\": 50, \"blowoff_damping_N_s_m\": 300,"
    "   \"series_stiffness_N_m\": 1e5},"
    "  {\"name\": \"hv\", \"type\": \"hydraulic-damper\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"b\"}, \"b\": {\"track\": \"w1\"}, \"damping_N_s_m\": 2e3,"
    "   \"blowoff_force_N\": 1e4, \"blowoff_damping_N_s_m\": 300},"
    "  {\"name\": \"as\", \"type\": \"airspring\", \"direction\": \"z\", \"a\": {\"body\": \"a\"},"
    "   \"b\": {\"body\": \"b\"}, \"effective_area_m2\": 0.1, \"volume_m3\": 0.05,"
    "   \"pressure_Pa\": 4e5},"
    "  {\"name\": \"ns\", \"type\": \"nonlinear-spring\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"b\"}, \"b\": {\"track\": \"w1\"},"
    "   \"deflection_m\": [-0.1, -0.01, 0, 0.01, 0.1], \"force_N\": [-3e5, -2e4, 0, 1e4, 2e5]},"
    "  {\"name\": \"nd\", \"type\": \"nonlinear-damper\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"a\"}, \"b\": {\"track\": \"w1\"},"
    "   \"velocity_m_s\": [-1, -0.1, 0, 0.1, 1], \"force_N\": [-2e3, -800, 0, 500, 1e3]},"
    "  {\"name\": \"fw\", \"type\": \"friction-wedge\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"a\"}, \"b\": {\"body\": \"b\"}, \"stiffness_N_m\": 1e5,"
    "   \"friction_coefficient\": 0.3, \"normal_force_N\": 2e3, \"normal_stiffness_N_m\": 1e5,"
    "   \"slip_band\": 0.05},"
    "  {\"name\": \"ar\", \"type\": \"airspring-reservoir\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"a\"}, \"b\": {\"track\": \"w1\"}, \"effective_area_m2\": 0.1,"
    "   \"volume_m3\": 0.03, \"reservoir_volume_m3\": 0.06, \"pressure_Pa\": 4e5,"
    "   \"pipe_damping_N_s_m\": 1e4, \"area_stiffness_N_m\": 1e4}],"
    " \"outputs\": []}";

/* A run over a sine track (5 mm, 3 m) to t_end, from the state set by
 * q0 (rest start) or the equilibrium; NULL on failure. */
static rtq_sim *run_on_sine(const rtq_vehicle *v, const rtq_sim_track *flex, const double *q0,
                            const double *qd0, double t_end)
{
    size_t nrows = 4000;
    double *rows = sine_rows(nrows);
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 30, p.flexible = flex, p.x0 = 0;
    double row[256];
    rtq_sim *s = rows ? started_run(v, &p, rows, nrows, q0, qd0) : NULL;
    free(rows);
    if (s && (rtq_sim_ncolumns(s) > 256 || rtq_sim_output(s, t_end, row) != RTQ_SUCCESS)) {
        fprintf(stderr, "sim: %s\n", rtq_error_message());
        rtq_sim_free(s);
        s = NULL;
    }
    return s;
}

static size_t state_size(const rtq_sim *s, const rtq_vehicle *v, const rtq_sim_track *flex)
{
    (void)s;
    size_t nw = rtq_vehicle_nwheelsets(v);
    size_t ntd = flex ? (flex->masses == 1 ? 1u : 3u) + (flex->hertz_gh > 0) : 0;
    rtq_vehicle_force *f = NULL;
    size_t nst = rtq_vehicle_force_alloc(v, &f) == RTQ_SUCCESS ? rtq_vehicle_force_nstates(f) : 0;
    rtq_vehicle_force_free(f);
    return 2 * rtq_vehicle_ndof(v) + nst + 2 * ntd * nw;
}

/* The analytic Jacobian CVODE's Newton iterations use equals the
 * difference quotients of the right-hand side: every element law (with
 * its series states) away from its kinks, the flexible track with rigid
 * and with Hertz contact. Central differences with steps ~1e-6 of the
 * state agree to ~1e-8 of a row's scale; 1e-6 leaves room for the
 * curvature of the nonlinear laws. */
static void test_jacobian(void)
{
    rtq_vehicle *v = from_text(all_laws);
    if (v) {
        const double q0[2] = {0.004, -0.003}, qd0[2] = {0.05, -0.12};
        rtq_sim *s = run_on_sine(v, NULL, q0, qd0, 0.013);
        rtq_test_true(s != NULL, "all element laws: run");
        if (s)
            rtq_test_abs(jacobian_mismatch(s, state_size(s, v, NULL)), 0, 1e-6,
                         "all element laws: analytic Jacobian = difference quotients");
        rtq_sim_free(s);
        rtq_vehicle_free(v);
    }
    rtq_vehicle_load("coach-vertical", &v);
    rtq_sim_track t;
    static const char *const tracks[2] = {"concrete-summer", "concrete-summer-one-mass"};
    for (int k = 0; v && k < 4; k++) {
        int hertz = k % 2;
        rtq_sim_track_load(tracks[k / 2], &t);
        t.hertz_gh = hertz ? 4.2e-8 : 0;
        char what[128];
        snprintf(what, sizeof what, "%s%s: analytic Jacobian = difference quotients",
                 tracks[k / 2], hertz ? " with Hertz contact" : "");
        rtq_sim *s = run_on_sine(v, &t, NULL, NULL, 0.137);
        rtq_test_true(s != NULL, what);
        if (s)
            rtq_test_abs(jacobian_mismatch(s, state_size(s, v, &t)), 0, 1e-6, what);
        rtq_sim_free(s);
    }
    rtq_vehicle_free(v);
}

/* ------------------------------------------------------------ dipped joint */

/* A dipped joint of total angle 2 alpha (Jenkins et al., "The effect of
 * track and vehicle parameters on wheel/rail vertical dynamic forces",
 * Railway Engineering Journal 3 (1974); the formulas as reproduced by
 * Mandal, Dhanasekar and Sun, "Impact forces at dipped rail joints", Proc.
 * IMechE Part F, doi 10.1177/0954409714537816; verify against the original): the
 * level falls at slope alpha over 12 m to the joint at X = 17 m and rises
 * at alpha over 12 m, sampled every millimetre (the quintic's rounding of
 * the kink, 33 us at 30 m/s, is well inside a quarter P1 period). The ramps
 * are long so that the transients of their own kinks (-alpha, 0.4 s
 * earlier) have decayed. */
static double *dip_track(double alpha, size_t *n)
{
    double x0 = -30, dx = 0.001;
    *n = 70001;
    double *rows = calloc(5 * *n, sizeof *rows);
    for (size_t k = 0; rows && k < *n; k++) {
        double X = x0 + (double)k * dx, d = fabs(X - 17);
        rows[5 * k] = X;
        rows[5 * k + 1] = d < 12 ? -alpha * (12 - d) : 0;
    }
    return rows;
}

/* coach-vertical at 30 m/s over the dip: w1 at X = 2 m at t = 0, at the
 * joint at t_j = 0.5 s. Records the largest rise over [t_j, t_j + span] of
 * the wheelset's load Q_l + Q_r and of its rail's deflection -z_r, from
 * their values at t_j. 0 on failure. */
static int dip_run(const rtq_sim_track *t, double alpha, double span, double dt, double *dQ,
                   double *dz)
{
    rtq_vehicle *v = NULL;
    rtq_vehicle_load("coach-vertical", &v);
    size_t n = 0;
    double *rows = dip_track(alpha, &n), row[256];
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = 30, p.x0 = 2 - 10.78, p.flexible = t, p.rtol = 1e-7, p.atol = 1e-10;
    p.hmax = 1e-3;
    rtq_sim *s = v && rows ? started_run(v, &p, rows, n, NULL, NULL) : NULL;
    int ok = s != NULL;
    long cl = ok ? column(s, "w1l.Q") : -1, cr = ok ? column(s, "w1r.Q") : -1;
    long cz = ok ? column(s, "w1.zr") : -1;
    double tj = (17.0 - 2.0) / 30, Q0 = 0, z0 = 0;
    *dQ = *dz = 0;
    ok = ok && rtq_sim_output(s, tj, row) == RTQ_SUCCESS;
    if (ok)
        Q0 = row[cl] + row[cr], z0 = row[cz];
    for (double tt = tj + dt; ok && tt <= tj + span; tt += dt) {
        ok = rtq_sim_output(s, tt, row) == RTQ_SUCCESS;
        *dQ = fmax(*dQ, row[cl] + row[cr] - Q0);
        *dz = fmax(*dz, z0 - row[cz]);
    }
    if (!ok)
        fprintf(stderr, "dip: %s\n", rtq_error_message());
    rtq_sim_free(s);
    rtq_vehicle_free(v);
    free(rows);
    return ok;
}

/* P2 (rigid wheel-rail contact): the wheelset (Mu = 1813 kg) and the rail
 * (Mt = 120 kg) share the momentum Mu 2 alpha v at the kink and swing on the
 * pad, the track below made rigid (stiff, overdamped ballast and ground):
 *     P2 - P0 = 2 alpha v sqrt(Mu/(Mu + Mt)) [1 - pi Ct/(4 sqrt(Kt (Mu + Mt)))]
 *               sqrt(Kt Mu)
 * is the force on the track at the deflection peak, Kt (-dz_r). Tolerance
 * 2 %: the bracket is the first-order expansion of the damped peak
 * exp(-zeta atan(sqrt(1 - zeta^2)/zeta)/sqrt(1 - zeta^2)) (0.4 % here), the
 * primary suspension (2.4 MN/m against Kt = 210 MN/m) and the damper's share
 * of the track force at the peak are left out by the formula (~1 %);
 * measured + 0.9 % (16.9 kN against 16.8 kN for 2 alpha = 1 mrad).
 * P1 (Hertz contact, concrete-summer with G_H = 4.2e-8): the wheel and the
 * rail mass Mte = 120 kg on the linearised Hertz spring of the two wheels,
 * K_H = 2 (3/2) Q0^(1/3) / G_H, in the first ~0.3 ms:
 *     P1 - P0 = 2 alpha v sqrt(K_H Mte / (1 + Mte/Mu))
 * Tolerance 10 %: the formula leaves out three effects of about that
 * size, estimated for these values: the Hertz spring stiffens with the load
 * (P1 - P0 is 16 % of P0; energy balance with N ~ delta^(3/2): + 2 %), the
 * P2 swing already rises under the P1 peak (P2 sin(w2 t_P1) ~ + 10 %), and
 * the pad damper acts on the rail during the swing (zeta ~ 0.04: - 6 %);
 * measured + 6 % (17.5 kN against 16.6 kN). */
static void test_dipped_joint(void)
{
    /* alpha is the half angle: 2 alpha = 1 mrad */
    double alpha = 0.5e-3, v = 30, Mu = 1813, Mt = 120, dQ, dz;
    rtq_sim_track t;
    rtq_sim_track_load("concrete-summer", &t);
    t.pad_alpha = 0;
    rtq_sim_track p2 = t;
    p2.ballast_k = p2.ground_k = 1e11, p2.ballast_c = p2.ground_c = 2e7;
    double Kt = 1 / (1 / p2.pad_k + 1 / p2.ballast_k + 1 / p2.ground_k), Ct = p2.pad_c;
    int ok = dip_run(&p2, alpha, 0.03, 5e-5, &dQ, &dz);
    rtq_test_true(ok, "dipped joint, rigid contact: run");
    double P2 = 2 * alpha * v * sqrt(Mu / (Mu + Mt)) *
                (1 - M_PI * Ct / (4 * sqrt(Kt * (Mu + Mt)))) * sqrt(Kt * Mu);
    if (ok)
        rtq_test_rel(Kt * dz, P2, 0.02, "dipped joint: P2 - P0 = Jenkins' formula (2 %)");
    t.hertz_gh = 4.2e-8;
    ok = dip_run(&t, alpha, 0.0015, 2e-6, &dQ, &dz);
    rtq_test_true(ok, "dipped joint, Hertz contact: run");
    rtq_vehicle *veh = NULL;
    rtq_vehicle_load("coach-vertical", &veh);
    double Q0 = veh ? rtq_vehicle_weight(veh) / 8 : NAN;
    rtq_vehicle_free(veh);
    double KH = 3 * cbrt(Q0) / t.hertz_gh;
    double P1 = 2 * alpha * v * sqrt(KH * Mt / (1 + Mt / Mu));
    if (ok)
        rtq_test_rel(dQ, P1, 0.10, "dipped joint: P1 - P0 = Jenkins' formula (10 %)");
}

/* ------------------------------------------------------------ errors */

static void test_errors(void)
{
    rtq_vehicle *v = NULL;
    rtq_vehicle_load("seed-1dof", &v);
    if (!v)
        return;
    rtq_sim_params p;
    rtq_sim *s = NULL;
    rtq_sim_params_default(&p);
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_EINVAL, "speed must be set");
    p.speed = 10, p.rtol = 0.5;
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_EINVAL, "rtol out of range");
    rtq_test_contains(rtq_error_message(), "relative tolerance", "message names it");
    p.rtol = 1e-4, p.atol = 0;
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_EINVAL, "atol out of range");
    p.atol = 1e-7;
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_SUCCESS, "alloc");
    double rows[10] = {0, 0, 0, 0, 0, -1, 0, 0, 0, 0};
    rtq_test_int(rtq_sim_push_track(s, rows, 2), RTQ_EDATA, "x not increasing");
    rtq_test_contains(rtq_error_message(), "not increasing", "message says so");
    rows[5] = 1, rows[6] = NAN;
    rtq_sim_free(s);
    rtq_sim_alloc(v, &p, &s);
    rtq_test_int(rtq_sim_push_track(s, rows, 2), RTQ_EDATA, "NaN in the track");
    rtq_test_int(rtq_sim_start(s), RTQ_EDATA, "start without enough track");
    rtq_sim_free(s);
    rtq_sim_free(NULL);
    rtq_vehicle_free(v);
}

int main(void)
{
    test_static_loads("seed-1dof");
    test_static_loads("seed-2dof");
    test_static_loads("coach-vertical");
    test_static_loads("manchester-coach");
    test_equilibrium_on_offset();
    test_free_decay("seed-1dof", 0.01, 40);
    test_free_decay("seed-2dof", 0.005, 60);
    test_free_decay("coach-vertical", 0.005, 80);
    test_log_decrement();
    test_energy();
    test_friction_cycle();
    test_flexible_static();
    test_hertz_static();
    test_one_mass_track();
    test_erk();
    test_jacobian();
    test_dipped_joint();
    test_errors();
    return rtq_test_summary();
}
