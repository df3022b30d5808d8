/* test_sim_hertz.c — Hertz wheel-rail contact on the rigid track
 * (docs/sim.md §6): N = C delta^(3/2) per wheel, C = G_H^(-3/2)
 * [Hertz theory; references.md §C2]. At rest the wheel sits
 * delta0 = (Q0/C)^(2/3) = G_H Q0^(2/3) below the rail; a small dip rings
 * the wheel on the spring at the damped frequency rtq-modal gives for the
 * same model with the linearised spring dN/d delta = 1.5 C^(2/3) Q0^(1/3)
 * per wheel; a deep dip lifts the wheel (flag 0, Q = 0, finite values).
 * The analytic Jacobian equals the difference quotients. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_json.h"
#include "rtq_modal.h"
#include "rtq_sim.h"
#include "rtq_test.h"
#include "rtq_test_sim.h"
#include "rtq_vehicle.h"
#include "rtq_vehicle_linear.h"

#define G_H 4.2e-8          /* m/N^(2/3), a 0.46 m wheel on a rail (docs/sim.md §6) */
#define M_CAR 38200.0
#define M_WHEEL 1500.0
#define K_SUSP 2160e3
#define C_SUSP 160e3
#define SPEED 20.0

/* seed-1dof's carbody on a wheelset of 1500 kg that follows the rail. */
static const char quarter_car[] =
    "{\"name\": \"quarter-car\", \"source\": \"rtq test\", \"units\": \"SI\","
    " \"bodies\": [{\"name\": \"car\", \"mass_kg\": 38200, \"position_m\": [0, 0, 1.5],"
    "   \"dofs\": [\"z\"]}],"
    " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0, \"mass_kg\": 1500}],"
    " \"elements\": [{\"name\": \"susp\", \"type\": \"spring-damper\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"car\"}, \"b\": {\"track\": \"w1\"},"
    "   \"stiffness_N_m\": 2160e3, \"damping_N_s_m\": 160e3}],"
    " \"outputs\": [{\"name\": \"car-z\", \"quantity\": \"displacement\", \"body\": \"car\","
    "   \"direction\": \"z\"}]}";

/* The same with the wheel as a body on the linearised Hertz spring of the
 * two wheels, 2 * 1.5 C^(2/3) Q0^(1/3) = 3 Q0^(1/3) / G_H (for rtq-modal). */
static const char linearised_fmt[] =
    "{\"name\": \"quarter-car-lin\", \"source\": \"rtq test\", \"units\": \"SI\","
    " \"bodies\": [{\"name\": \"car\", \"mass_kg\": 38200, \"position_m\": [0, 0, 1.5],"
    "   \"dofs\": [\"z\"]},"
    "  {\"name\": \"wheel\", \"mass_kg\": 1500, \"position_m\": [0, 0, 0.46], \"dofs\": [\"z\"]}],"
    " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0, \"mass_kg\": 0}],"
    " \"elements\": [{\"name\": \"susp\", \"type\": \"spring-damper\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"car\"}, \"b\": {\"body\": \"wheel\"},"
    "   \"stiffness_N_m\": 2160e3, \"damping_N_s_m\": 160e3},"
    "  {\"name\": \"hertz\", \"type\": \"spring\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"wheel\"}, \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": %.17g}],"
    " \"outputs\": []}";

/* A flat track from -10 m to 30 m (1 mm samples) with a cosine dip of
 * depth and length at X = 5 m; a run from the equilibrium with Hertz
 * contact on the rigid track. */
static rtq_sim *dip_run(const rtq_vehicle *v, double depth, double length)
{
    size_t n = 40001;
    double *rows = calloc(5 * n, sizeof *rows);
    for (size_t k = 0; rows && k < n; k++) {
        double X = -10 + 0.001 * (double)k, u = (X - 5) / length;
        rows[5 * k] = X;
        rows[5 * k + 1] = u >= 0 && u <= 1 ? -0.5 * depth * (1 - cos(2 * M_PI * u)) : 0;
    }
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = SPEED, p.x0 = 0, p.hertz_gh = G_H, p.rtol = 1e-9, p.atol = 1e-13;
    p.hmax = 1e-4;
    rtq_sim *s = rows ? started_run(v, &p, rows, n, NULL, NULL) : NULL;
    free(rows);
    return s;
}

/* At rest: the car sits delta0 = G_H Q0^(2/3) below the rail (it follows
 * the wheel), each wheel carries Q0, in contact. */
static void test_static(const rtq_vehicle *v)
{
    rtq_sim *s = dip_run(v, 0, 1);
    double row[64], Q0 = (M_CAR + M_WHEEL) * RTQ_GRAVITY / 2;
    int ok = s && rtq_sim_output(s, 0.1, row) == RTQ_SUCCESS;
    rtq_test_true(ok, "rigid track, Hertz contact: run");
    if (ok) {
        rtq_test_rel(row[column(s, "car-z")], -G_H * pow(Q0, 2.0 / 3.0), 1e-9,
                     "static deflection delta0 = (Q0/C)^(2/3)");
        rtq_test_rel(row[column(s, "w1l.Q")], Q0, 1e-9, "static wheel load Q0");
        rtq_test_rel(row[column(s, "w1r.contact")], 1, 0, "in contact");
    }
    rtq_sim_free(s);
}

/* The damped frequency of the wheel mode (the largest) of the linearised
 * model, by rtq-modal. */
static double modal_wheel_hz(double Q0)
{
    char text[sizeof linearised_fmt + 64];
    snprintf(text, sizeof text, linearised_fmt, 3 * cbrt(Q0) / G_H);
    rtq_vehicle *v = from_text(text);
    rtq_vehicle_linear *lin = NULL;
    rtq_modal *w = NULL;
    rtq_mode modes[8];
    size_t nm = 0;
    double fd = NAN;
    if (v && rtq_vehicle_linearise(v, SPEED, &lin) == RTQ_SUCCESS &&
        rtq_modal_alloc(rtq_vehicle_nstates(lin), &w) == RTQ_SUCCESS &&
        rtq_modal_solve(w, lin, modes, &nm, NULL) == RTQ_SUCCESS)
        for (size_t k = 0; k < nm; k++)
            fd = isnan(fd) || modes[k].fd_hz > fd ? modes[k].fd_hz : fd;
    rtq_modal_free(w);
    rtq_vehicle_linear_free(lin);
    rtq_vehicle_free(v);
    return fd;
}

/* A 1 um dip 20 mm long (1 ms at 20 m/s) rings the wheel: its damped
 * period from the upward zero crossings of Q - Q0 over 20 ms after the
 * dip, against rtq-modal. */
static void test_linearised_frequency(const rtq_vehicle *v)
{
    rtq_sim *s = dip_run(v, 1e-6, 0.02);
    double row[64], Q0 = (M_CAR + M_WHEEL) * RTQ_GRAVITY / 2, dt = 1e-6;
    double t0 = 5.03 / SPEED, prev = NAN, prev_t = 0, first = NAN, last = NAN;
    int crossings = 0, ok = s != NULL;
    long cq = s ? column(s, "w1l.Q") : -1;
    for (double t = t0; ok && t < t0 + 0.02; t += dt) {
        ok = rtq_sim_output(s, t, row) == RTQ_SUCCESS;
        double d = row[cq] - Q0;
        if (ok && prev < 0 && d >= 0) {
            double tc = prev_t + dt * (-prev) / (d - prev);
            if (!crossings++)
                first = tc;
            last = tc;
        }
        prev = d, prev_t = t;
    }
    rtq_test_true(ok && crossings > 3, "small dip: the wheel rings");
    double f_sim = (crossings - 1) / (last - first), f_modal = modal_wheel_hz(Q0);
    printf("# Hertz on rigid track: wheel mode %.4f Hz (sim), %.4f Hz (rtq-modal, "
           "linearised spring)\n", f_sim, f_modal);
    rtq_test_rel(f_sim, f_modal, 0.005, "wheel mode: damped frequency within 0.5 % of rtq-modal");
    rtq_sim_free(s);
}

/* A 2 mm dip 0.2 m long (10 ms at 20 m/s) falls away faster than the wheel
 * can follow: it lifts (flag 0, Q = 0), lands, and every value stays
 * finite. */
static void test_loss_of_contact(const rtq_vehicle *v)
{
    rtq_sim *s = dip_run(v, 0.002, 0.2);
    double row[64], peak = 0;
    int ok = s != NULL, lifted = 0, finite = 1, zero_when_lifted = 1;
    long cq = s ? column(s, "w1l.Q") : -1, cc = s ? column(s, "w1l.contact") : -1;
    for (double t = 0.2; ok && t < 0.35; t += 1e-5) {
        ok = rtq_sim_output(s, t, row) == RTQ_SUCCESS;
        for (size_t k = 0; ok && k < rtq_sim_ncolumns(s); k++)
            finite &= isfinite(row[k]) != 0;
        if (ok && row[cc] == 0)
            lifted++, zero_when_lifted &= row[cq] == 0;
        peak = fmax(peak, row[cq]);
    }
    rtq_test_true(ok, "deep dip: the run goes on");
    rtq_test_true(lifted > 0, "deep dip: the wheel lifts (contact 0)");
    rtq_test_true(zero_when_lifted, "lifted: Q = 0");
    rtq_test_true(finite, "no NaN");
    rtq_test_true(ok && row[cc] == 1, "landed again");
    printf("# Hertz on rigid track, 2 mm dip: lifted for %d of 15000 rows, peak Q %.0f N\n",
           lifted, peak);
    rtq_sim_free(s);
}

/* The analytic Jacobian with the wheel's DOF equals central differences
 * (in the dip, away from the lift-off kink). */
static void test_jacobian(const rtq_vehicle *v)
{
    rtq_sim *s = dip_run(v, 1e-5, 0.2);
    double row[64];
    int ok = s && rtq_sim_output(s, 5.05 / SPEED, row) == RTQ_SUCCESS;
    size_t nu = 2 * 1 + 2 * 1;   /* car z, z'; wheel z, z' */
    double worst = ok ? jacobian_mismatch(s, nu) : 1;
    rtq_test_abs(worst, 0, 1e-6, "rigid track, Hertz: analytic Jacobian = difference quotients");
    rtq_sim_free(s);
}

static void test_errors(const rtq_vehicle *v)
{
    rtq_sim_params p;
    rtq_sim_params_default(&p);
    p.speed = SPEED, p.track = 0, p.hertz_gh = -1;
    rtq_sim *s = NULL;
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_EINVAL, "negative Hertz constant");
    rtq_test_contains(rtq_error_message(), "Hertz constant", "message names it");
    p.hertz_gh = NAN;
    rtq_test_int(rtq_sim_alloc(v, &p, &s), RTQ_EINVAL, "NaN Hertz constant");
    rtq_vehicle *nomass = NULL;
    rtq_vehicle_load("seed-1dof", &nomass);   /* wheelset mass 0 */
    p.hertz_gh = G_H;
    rtq_test_int(nomass ? rtq_sim_alloc(nomass, &p, &s) : -1, RTQ_EDATA,
                 "Hertz without an unsprung mass");
    rtq_vehicle_free(nomass);
}

int main(void)
{
    rtq_vehicle *v = from_text(quarter_car);
    rtq_test_true(v != NULL, "quarter-car model");
    if (v) {
        test_static(v);
        test_linearised_frequency(v);
        test_loss_of_contact(v);
        test_jacobian(v);
        test_errors(v);
    }
    rtq_vehicle_free(v);
    return rtq_test_summary();
}
