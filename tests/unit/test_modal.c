/* test_modal.c — eigenvalues, mode shapes, Klingel and critical speed
 * against the compendium's printed values and closed forms
 * (docs/references.md §V1.1, §V2.1, §V5; docs/vehicle-models.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_json.h"
#include "rtq_modal.h"
#include "rtq_test.h"
#include "rtq_test_vehicle.h"
#include "rtq_vehicle.h"

/* All modes of v at speed; returns the count. */
static size_t modes_of(const rtq_vehicle *v, double speed, rtq_mode *m, double complex *sh)
{
    rtq_vehicle_linear *lin = NULL;
    size_t nm = 0;
    if (rtq_vehicle_linearise(v, speed, &lin) != RTQ_SUCCESS)
        return 0;
    rtq_modal *w = NULL;
    if (rtq_modal_alloc(rtq_vehicle_nstates(lin), &w) != RTQ_SUCCESS ||
        rtq_modal_solve(w, lin, m, &nm, sh) != RTQ_SUCCESS)
        nm = 0;
    rtq_modal_free(w);
    rtq_vehicle_linear_free(lin);
    return nm;
}

static void test_1dof(void)
{
    rtq_vehicle *v = NULL;
    rtq_test_int(rtq_vehicle_load("seed-1dof", &v), RTQ_SUCCESS, "load seed-1dof");
    if (!v)
        return;
    rtq_mode m[4];
    size_t nm = modes_of(v, 10.0, m, NULL);
    rtq_test_int(nm, 1, "1-DOF: one complex mode");
    /* printed: f0 = 1.20 Hz, zeta = 0.278, lambda = -2.09 +- 7.22i (§5.2.1) */
    rtq_test_abs(m[0].freq_hz, 1.20, 0.005, "1-DOF f0 = 1.20 Hz as printed");
    rtq_test_abs(m[0].damping, 0.278, 0.0006, "1-DOF zeta = 0.278 as printed");
    rtq_test_abs(m[0].re, -2.09, 0.005, "1-DOF Re lambda = -2.09 as printed");
    rtq_test_abs(m[0].im, 7.22, 0.005, "1-DOF Im lambda = 7.22 as printed");
    /* computed: sqrt(k/m), c/(2 sqrt(mk)) */
    double w0 = sqrt(2160e3 / 38200.0), z = 160e3 / (2 * sqrt(38200.0 * 2160e3));
    rtq_test_rel(m[0].freq_hz, w0 / (2 * M_PI), 1e-12, "1-DOF f0 closed form");
    rtq_test_rel(m[0].damping, z, 1e-12, "1-DOF zeta closed form");
    rtq_test_rel(m[0].fd_hz, w0 * sqrt(1 - z * z) / (2 * M_PI), 1e-12, "1-DOF fd closed form");
    rtq_test_int(m[0].dominant, 0, "1-DOF dominant DOF");
    rtq_test_str(rtq_vehicle_dof_label(v, 0), "carbody.z", "DOF label");
    rtq_vehicle_free(v);
}

static const char two_dof_undamped[] =
    "{\"name\": \"u2\", \"source\": \"test\", \"bodies\": ["
    " {\"name\": \"carbody\", \"mass_kg\": 38200, \"dofs\": [\"z\"]},"
    " {\"name\": \"bogie\", \"mass_kg\": 6000, \"dofs\": [\"z\"]}],"
    " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0}],"
    " \"elements\": ["
    "  {\"name\": \"k2\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"carbody\"},"
    "   \"b\": {\"body\": \"bogie\"}, \"stiffness_N_m\": 2160e3},"
    "  {\"name\": \"k1\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"bogie\"},"
    "   \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 11200e3}]}";

static void test_2dof(void)
{
    rtq_vehicle *v = from_text(two_dof_undamped);
    rtq_test_true(v != NULL, "undamped 2-DOF loads");
    if (!v)
        return;
    rtq_mode m[4];
    double complex sh[8];
    size_t nm = modes_of(v, 10.0, m, sh);
    rtq_test_int(nm, 2, "2-DOF: two modes");
    /* printed: 1.09 and 7.53 Hz, shapes {1; 0.165} and {-0.026; 1} (§5.2.2) */
    rtq_test_abs(m[0].freq_hz, 1.09, 0.005, "2-DOF f1 = 1.09 Hz as printed");
    rtq_test_abs(m[1].freq_hz, 7.53, 0.005, "2-DOF f2 = 7.53 Hz as printed");
    rtq_test_rel(m[0].freq_hz, 1.0935, 1e-4, "2-DOF f1 recomputed 1.0935");
    rtq_test_rel(m[1].freq_hz, 7.5259, 1e-4, "2-DOF f2 recomputed 7.5259");
    rtq_test_int(m[0].dominant, 0, "mode 1 dominated by the carbody");
    rtq_test_int(m[1].dominant, 1, "mode 2 dominated by the bogie");
    rtq_test_abs(creal(sh[0]), 1.0, 1e-12, "mode 1 carbody component 1");
    rtq_test_abs(creal(sh[1]), 0.165, 0.0005, "mode 1 bogie 0.165 as printed");
    rtq_test_abs(creal(sh[2]), -0.026, 0.0005, "mode 2 carbody -0.026 as printed");
    rtq_test_abs(creal(sh[3]), 1.0, 1e-12, "mode 2 bogie component 1");
    rtq_test_abs(cimag(sh[1]), 0.0, 1e-9, "undamped mode shape is real (0 deg)");
    /* ratio y_b/y_c = (k2 - m_c w^2)/k2 [standard relation] */
    double w1 = 2 * M_PI * m[0].freq_hz;
    rtq_test_rel(creal(sh[1]), (2160e3 - 38200 * w1 * w1) / 2160e3, 1e-9,
                 "mode 1 ratio closed form");
    rtq_test_abs(m[0].damping, 0.0, 1e-9, "undamped: zeta 0");
    rtq_vehicle_free(v);

    /* damped, seed-2dof: computed check -1.5553 +- 6.7629i, -33.872 +- 32.319i */
    rtq_test_int(rtq_vehicle_load("seed-2dof", &v), RTQ_SUCCESS, "load seed-2dof");
    if (!v)
        return;
    nm = modes_of(v, 10.0, m, NULL);
    rtq_test_int(nm, 2, "damped 2-DOF: two complex modes");
    rtq_test_rel(m[0].re, -1.5553, 1e-4, "damped mode 1 Re");
    rtq_test_rel(m[0].im, 6.7629, 1e-4, "damped mode 1 Im");
    rtq_test_rel(m[1].re, -33.872, 1e-4, "damped mode 2 Re");
    rtq_test_rel(m[1].im, 32.319, 1e-4, "damped mode 2 Im");
    rtq_test_rel(m[1].damping, 0.7235, 2e-4, "damped mode 2 zeta");
    rtq_vehicle_free(v);
}

/* ------------------------------------------------------------ lateral */

static char model_text[4096];

/* A wheelset with creep forces: free (ky = kp = 0 leaves out the ground
 * springs) or held by a lateral and a yaw spring to the ground. */
static rtq_vehicle *wheelset_model(double lambda, double ky, double kp)
{
    char springs[1024] = "";
    if (ky > 0)
        snprintf(springs, sizeof springs,
                 ", \"elements\": ["
                 "{\"name\": \"ky\", \"type\": \"spring\", \"direction\": \"y\","
                 " \"a\": {\"body\": \"ws\"}, \"b\": {\"track\": \"ground\"}, \"stiffness_N_m\": %.17g},"
                 "{\"name\": \"kp\", \"type\": \"spring\", \"direction\": \"yaw\","
                 " \"a\": {\"body\": \"ws\"}, \"b\": {\"track\": \"ground\"}, \"stiffness_N_m_rad\": %.17g}]",
                 ky, kp);
    snprintf(model_text, sizeof model_text,
             "{\"name\": \"ws\", \"source\": \"test\", \"bodies\": ["
             " {\"name\": \"ws\", \"mass_kg\": 1250, \"inertia_kg_m2\": {\"yaw\": 700},"
             "  \"dofs\": [\"y\", \"yaw\"]}],"
             " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0, \"body\": \"ws\", \"b0_m\": 0.75,"
             "  \"r0_m\": %s, \"lateral\": {\"model\": \"creep\", \"conicity\": %.17g,"
             "  \"f11_N\": 10e6, \"f22_N\": 10e6}},"
             " {\"name\": \"ground\", \"x_m\": 0}]%s}",
             ky > 0 ? "0.45" : "0.5", lambda, springs);
    return from_text(model_text);
}

/* The oscillatory mode of the smallest |Re| (the kinematic/hunting mode). */
static const rtq_mode *kinematic_mode(const rtq_mode *m, size_t nm)
{
    const rtq_mode *best = NULL;
    for (size_t i = 0; i < nm; i++)
        if (m[i].im > 0 && (!best || fabs(m[i].re) < fabs(best->re)))
            best = &m[i];
    return best;
}

static void test_klingel(void)
{
    rtq_vehicle *v = wheelset_model(0.5, 0, 0);
    rtq_test_true(v != NULL, "free wheelset loads");
    if (!v)
        return;
    rtq_mode m[8];
    double speed = 1.0;
    size_t nm = modes_of(v, speed, m, NULL);
    const rtq_mode *k = kinematic_mode(m, nm);
    double L = 2 * M_PI * sqrt(0.75 * 0.5 / 0.5);   /* Klingel, eq. 7-10: 5.441 m */
    rtq_test_rel(L, 5.441, 1e-3, "Klingel wavelength 5.44 m");
    rtq_test_true(k != NULL, "free wheelset has a kinematic mode");
    if (k)
        rtq_test_rel(k->fd_hz / speed, 1.0 / L, 0.01, "free wheelset f/v = 1/L within 1 %");
    rtq_vehicle_free(v);

    /* rigid two-axle bogie, half wheelbase a = 1.25 m: L * sqrt(1 + (a/b0)^2) */
    static const char bogie[] =
        "{\"name\": \"b\", \"source\": \"test\", \"bodies\": ["
        " {\"name\": \"bogie\", \"mass_kg\": 3000, \"inertia_kg_m2\": {\"yaw\": 3000},"
        "  \"dofs\": [\"y\", \"yaw\"]}],"
        " \"wheelsets\": ["
        "  {\"name\": \"w1\", \"x_m\": 1.25, \"body\": \"bogie\", \"b0_m\": 0.75, \"r0_m\": 0.5,"
        "   \"lateral\": {\"model\": \"creep\", \"conicity\": 0.5, \"f11_N\": 10e6, \"f22_N\": 10e6}},"
        "  {\"name\": \"w2\", \"x_m\": -1.25, \"body\": \"bogie\", \"b0_m\": 0.75, \"r0_m\": 0.5,"
        "   \"lateral\": {\"model\": \"creep\", \"conicity\": 0.5, \"f11_N\": 10e6, \"f22_N\": 10e6}}]}";
    v = from_text(bogie);
    rtq_test_true(v != NULL, "rigid bogie loads");
    if (!v)
        return;
    nm = modes_of(v, speed, m, NULL);
    k = kinematic_mode(m, nm);
    double Lb = L * sqrt(1 + (1.25 / 0.75) * (1.25 / 0.75));  /* eq. 7-23: 10.576 m */
    rtq_test_rel(Lb, 10.576, 1e-3, "rigid bogie wavelength 10.58 m");
    if (k)
        rtq_test_rel(k->fd_hz / speed, 1.0 / Lb, 0.01, "rigid bogie f/v = 1/L within 1 %");
    rtq_vehicle_free(v);
}

/* Critical speed of a wheelset with lateral and yaw springs to the ground,
 * derived by the Hurwitz criterion (docs/vehicle-models.md):
 * vc^2 = 4 b0 r0 A (b0^2 f11 ky + f22 kp) / (4 lambda A^2 - b0 r0 (J ky - m kp)^2),
 * A = J f22 + b0^2 f11 m. */
static double vc_analytic(double lambda)
{
    double b0 = 0.75, r0 = 0.45, m = 1250, J = 700, f11 = 10e6, f22 = 10e6, ky = 1e6, kp = 5e6;
    double A = J * f22 + b0 * b0 * f11 * m;
    double d = J * ky - m * kp;
    return sqrt(4 * b0 * r0 * A * (b0 * b0 * f11 * ky + f22 * kp) /
                (4 * lambda * A * A - b0 * r0 * d * d));
}

static void test_critical(void)
{
    double lambdas[] = {0.05, 0.1, 0.2, 0.4}, prev = INFINITY;
    rtq_test_rel(vc_analytic(0.2), 84.632, 1e-4, "analytic critical speed, lambda 0.2");
    for (size_t i = 0; i < 4; i++) {
        rtq_vehicle *v = wheelset_model(lambdas[i], 1e6, 5e6);
        double vc = NAN;
        enum rtq_critical_outcome out = RTQ_CRITICAL_STABLE_TO_VMAX;
        rtq_test_true(v != NULL, "held wheelset loads");
        if (!v)
            continue;
        int st = rtq_modal_critical_speed(v, 1.0, 400.0, 5.0, 1e-3, &vc, &out);
        rtq_test_int(st, RTQ_SUCCESS, "critical speed search runs");
        rtq_test_int(out, RTQ_CRITICAL_FOUND, "critical speed found");
        rtq_test_rel(vc, vc_analytic(lambdas[i]), 0.01, "critical speed = analytic within 1 %");
        rtq_test_rel(vc, vc_analytic(lambdas[i]), 1e-4, "critical speed = analytic (bisection tol)");
        rtq_test_true(vc < prev, "critical speed falls as conicity rises");
        prev = vc;
        rtq_vehicle_free(v);
    }
    /* Issue 16 defect 5: a tolerance below double precision ends at the
     * precision limit instead of looping; a scan of too many steps is refused */
    rtq_vehicle *vt = wheelset_model(0.2, 1e6, 5e6);
    double vct = NAN;
    enum rtq_critical_outcome ot = RTQ_CRITICAL_STABLE_TO_VMAX;
    rtq_test_int(vt ? rtq_modal_critical_speed(vt, 1.0, 400.0, 5.0, 1e-14, &vct, &ot) : -1,
                 RTQ_SUCCESS, "tol 1e-14 m/s ends");
    rtq_test_rel(vct, vc_analytic(0.2), 1e-4, "at the critical speed");
    rtq_test_int(vt ? rtq_modal_critical_speed(vt, 1.0, 150.0, 1e-12, 1e-3, &vct, &ot) : -1,
                 RTQ_EINVAL, "step 1e-12 over 149 m/s refused");
    rtq_vehicle_free(vt);
    /* the free wheelset is unstable at every speed (no suspension) */
    rtq_vehicle *v = wheelset_model(0.2, 0, 0);
    double vc;
    enum rtq_critical_outcome out;
    rtq_test_int(rtq_modal_critical_speed(v, 1.0, 100.0, 5.0, 1e-3, &vc, &out), RTQ_SUCCESS,
                 "free wheelset search runs");
    rtq_test_int(out, RTQ_CRITICAL_UNSTABLE_AT_VMIN, "free wheelset unstable at vmin");
    rtq_test_true(isnan(vc), "no critical speed for the free wheelset");
    rtq_test_int(rtq_modal_critical_speed(v, 10.0, 5.0, 1.0, 1e-3, &vc, &out), RTQ_EINVAL,
                 "vmax < vmin refused");
    rtq_vehicle_free(v);
    /* conicity override */
    v = wheelset_model(0.05, 1e6, 5e6);
    rtq_test_int(rtq_vehicle_set_conicity(v, 0.4), RTQ_SUCCESS, "set conicity");
    rtq_modal_critical_speed(v, 1.0, 400.0, 5.0, 1e-3, &vc, &out);
    rtq_test_rel(vc, vc_analytic(0.4), 1e-4, "critical speed after conicity override");
    rtq_test_int(rtq_vehicle_set_conicity(v, -1), RTQ_EINVAL, "negative conicity refused");
    rtq_vehicle_free(v);
    rtq_test_int(rtq_vehicle_load("seed-1dof", &v), RTQ_SUCCESS, "load seed-1dof");
    rtq_test_int(rtq_vehicle_set_conicity(v, 0.2), RTQ_EINVAL, "no creep: conicity refused");
    rtq_vehicle_free(v);
}

/* Series element (end stiffness ks, damper c) in parallel with k: the state
 * gains one internal DOF; the eigenvalues are the roots of
 * m c s^3 + m ks s^2 + (k + ks) c s + k ks = 0 (det of k + ks c s/(ks + c s) + m s^2). */
static void test_series(void)
{
    static const char text[] =
        "{\"name\": \"s\", \"source\": \"test\", \"bodies\": [{\"name\": \"m\", \"mass_kg\": 1000,"
        " \"dofs\": [\"z\"]}], \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0}], \"elements\": ["
        " {\"name\": \"k\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"m\"},"
        "  \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 1e5},"
        " {\"name\": \"d\", \"type\": \"series\", \"direction\": \"z\", \"a\": {\"body\": \"m\"},"
        "  \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 5e5, \"damping_N_s_m\": 8e3}]}";
    const double m = 1000, k = 1e5, ks = 5e5, c = 8e3;
    rtq_vehicle *v = from_text(text);
    rtq_mode md[4];
    if (!v)
        return;
    size_t nm = modes_of(v, 10, md, NULL);
    rtq_test_int(nm, 2, "series: a complex pair and a real root");
    for (size_t i = 0; i < nm; i++) {
        double complex s = md[i].re + I * md[i].im;
        double complex p = m * c * s * s * s + m * ks * s * s + (k + ks) * c * s + k * ks;
        rtq_test_abs(cabs(p) / (k * ks), 0, 1e-10, "series eigenvalue is a root");
    }
    rtq_vehicle_free(v);
}

/* Manchester benchmark coach (3-D, linear creep; several values are
 * estimates, docs/vehicle-models.md §5): structural checks only. */
static void test_manchester(void)
{
    rtq_vehicle *v = NULL;
    rtq_test_int(rtq_vehicle_load("manchester-coach", &v), RTQ_SUCCESS, "load manchester-coach");
    if (!v)
        return;
    rtq_test_int(rtq_vehicle_ndof(v), 23, "3 x 5 + 4 x 2 DOFs");
    rtq_mode m[64];
    size_t nm = modes_of(v, 50, m, NULL), bounce = 0;
    for (size_t i = 0; i < nm; i++)
        if (strcmp(rtq_vehicle_dof_label(v, m[i].dominant), "carbody.z") == 0)
            bounce++, rtq_test_true(m[i].freq_hz > 0.8 && m[i].freq_hz < 1.4,
                                    "carbody bounce near 1 Hz");
    rtq_test_int(bounce, 1, "one carbody bounce mode");
    double prev = INFINITY, lambdas[] = {0.1, 0.2, 0.3};
    for (int i = 0; i < 3; i++) {
        double vc;
        enum rtq_critical_outcome out;
        rtq_vehicle_set_conicity(v, lambdas[i]);
        rtq_modal_critical_speed(v, 5, 200, 5, 0.01, &vc, &out);
        rtq_test_int(out, RTQ_CRITICAL_FOUND, "coach hunts below 200 m/s");
        rtq_test_true(vc < prev, "coach critical speed falls as conicity rises");
        prev = vc;
    }
    rtq_vehicle_free(v);
}

/* Eigenvalues only go block by block (strongly connected components of
 * A, blocks kept across calls): the same modes as dgeev on the whole
 * state matrix (rtq_modal_solve), and a kept block gives what a fresh
 * workspace computes, bit for bit. */
static size_t eigenvalues_at(rtq_modal *w, const rtq_vehicle *v, double speed, rtq_mode *m)
{
    rtq_vehicle_linear *lin = NULL;
    size_t nm = 0;
    if (rtq_vehicle_linearise(v, speed, &lin) != RTQ_SUCCESS ||
        rtq_modal_eigenvalues(w, lin, m, &nm) != RTQ_SUCCESS)
        nm = 0;
    rtq_vehicle_linear_free(lin);
    return nm;
}

static void test_blocks(void)
{
    rtq_vehicle *v = NULL;
    rtq_test_int(rtq_vehicle_load("manchester-coach", &v), RTQ_SUCCESS, "load manchester-coach");
    if (!v)
        return;
    rtq_mode full[64], a[64], b[64], fresh[64];
    rtq_modal *w = NULL, *w2 = NULL;
    rtq_test_int(rtq_modal_alloc(64, &w), RTQ_SUCCESS, "workspace");
    rtq_test_int(rtq_modal_alloc(64, &w2), RTQ_SUCCESS, "second workspace");
    const double speeds[] = {20, 40, 20, 60};
    for (int s = 0; s < 4 && w && w2; s++) {
        size_t nf = modes_of(v, speeds[s], full, NULL), na = eigenvalues_at(w, v, speeds[s], a);
        rtq_test_int(na, nf, "as many modes as dgeev on the whole matrix");
        double big = 0, worst = 0;
        for (size_t i = 0; i < nf && i < na; i++)
            big = fmax(big, hypot(full[i].re, full[i].im));
        for (size_t i = 0; i < nf && i < na; i++)
            worst = fmax(worst, hypot(a[i].re - full[i].re, a[i].im - full[i].im));
        rtq_test_abs(worst, 0, 1e-12 * big, "block eigenvalues = dgeev's on the whole matrix");
        if (s == 2) {
            /* back at 20 m/s: against the first call and a fresh workspace */
            rtq_modal_free(w2);
            w2 = NULL;
            rtq_modal_alloc(64, &w2);
            size_t nfr = w2 ? eigenvalues_at(w2, v, 20, fresh) : 0;
            rtq_test_int(nfr, na, "fresh workspace: same count");
            rtq_test_true(nfr == na && memcmp(fresh, a, na * sizeof *a) == 0,
                          "kept blocks give a fresh workspace's modes bit for bit");
            rtq_test_true(memcmp(b, a, na * sizeof *a) == 0,
                          "the same speed again gives the same modes bit for bit");
        }
        if (s == 0)
            memcpy(b, a, na * sizeof *a);
    }
    rtq_modal_free(w);
    rtq_modal_free(w2);
    rtq_vehicle_free(v);
}

/* The two bodies of two_dof_undamped each on its own spring to the track:
 * two blocks of 2 states where two_dof_undamped has one of 4. */
static const char two_dof_apart[] =
    "{\"name\": \"a2\", \"source\": \"test\", \"bodies\": ["
    " {\"name\": \"carbody\", \"mass_kg\": 38200, \"dofs\": [\"z\"]},"
    " {\"name\": \"bogie\", \"mass_kg\": 6000, \"dofs\": [\"z\"]}],"
    " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0}],"
    " \"elements\": ["
    "  {\"name\": \"k2\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"carbody\"},"
    "   \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 2160e3},"
    "  {\"name\": \"k1\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"bogie\"},"
    "   \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 11200e3}]}";

/* The blocks are found again when the zero pattern changes: one workspace
 * across models of the same size with other blocks (two of 2 states, one
 * of 4, two again) gives a fresh workspace's modes bit for bit; the blocks
 * of the last call are reused only for the same pattern. */
static void test_pattern_change(void)
{
    rtq_vehicle *apart = from_text(two_dof_apart), *joined = from_text(two_dof_undamped);
    rtq_modal *w = NULL, *w2 = NULL;
    rtq_test_int(rtq_modal_alloc(4, &w), RTQ_SUCCESS, "workspace");
    const rtq_vehicle *seq[] = {apart, joined, apart};
    for (int c = 0; c < 3 && w && apart && joined; c++) {
        rtq_mode a[4], fresh[4];
        size_t na = eigenvalues_at(w, seq[c], 1, a);
        rtq_modal_alloc(4, &w2);
        size_t nf = w2 ? eigenvalues_at(w2, seq[c], 1, fresh) : 0;
        rtq_modal_free(w2);
        w2 = NULL;
        rtq_test_true(na == 2 && na == nf && memcmp(a, fresh, na * sizeof *a) == 0,
                      "other blocks: modes = a fresh workspace's, bit for bit");
    }
    rtq_modal_free(w);
    rtq_vehicle_free(apart);
    rtq_vehicle_free(joined);
}

int main(void)
{
    test_blocks();
    test_pattern_change();
    test_manchester();
    test_series();
    test_1dof();
    test_2dof();
    test_klingel();
    test_critical();
    return rtq_test_summary();
}
