/* test_frf.c — FRFs against closed forms, wheelbase filtering, response
 * PSDs and rms against independently computed values
 * (docs/references.md §V1, §V2, §V3, §V8; docs/vehicle-models.md). */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_frf.h"
#include "rtq_json.h"
#include "rtq_psdmodel.h"
#include "rtq_spectrum.h"
#include "rtq_test.h"
#include "rtq_test_vehicle.h"
#include "rtq_vehicle.h"
#include "rtq_vehicle_linear.h"

#define NCH RTQ_NCHANNELS
#define LEVEL RTQ_CHANNEL_LEVEL
#define ALIGN RTQ_CHANNEL_ALIGN

static rtq_vehicle *load(const char *name)
{
    rtq_vehicle *v = NULL;
    if (rtq_vehicle_load(name, &v) != RTQ_SUCCESS)
        fprintf(stderr, "load %s: %s\n", name, rtq_error_message());
    return v;
}

static double complex out_of(rtq_frf *w, const rtq_vehicle *v, const char *name, double f,
                             int ch)
{
    double complex H[64 * NCH];
    long o = rtq_vehicle_find_output(v, name);
    if (o < 0 || rtq_frf_eval(w, f, H) != RTQ_SUCCESS)
        return NAN;
    return H[o * NCH + ch];
}

/* compendium eq. 5-47: H_z = (k + i w c)/(k - m w^2 + i w c) */
static void test_1dof(void)
{
    const double m = 38200, k = 2160e3, c = 160e3;
    const double f[] = {0.5, 1, 2, 5, 10, 20, 100};
    const double hz[] = {1.1972, 1.9884, 0.6763, 0.1524, 0.0690, 0.03362, 0.006669};
    const double ha[] = {11.815, 78.50, 106.80, 150.43, 272.47, 530.97, 2632.6};
    rtq_vehicle *v = load("seed-1dof");
    rtq_frf *w = NULL;
    if (!v || rtq_frf_alloc(v, 27.78, &w) != RTQ_SUCCESS)
        return;
    for (int i = 0; i < 7; i++) {
        double om = 2 * M_PI * f[i];
        double complex S = k + I * om * c, Hc = S / (k - m * om * om + I * om * c);
        double complex H = out_of(w, v, "carbody-z", f[i], LEVEL);
        rtq_test_rel(creal(H), creal(Hc), 1e-12, "1-DOF Re H_z = closed form");
        rtq_test_rel(cimag(H), cimag(Hc), 1e-12, "1-DOF Im H_z = closed form");
        rtq_test_rel(cabs(H), hz[i], 5e-4, "1-DOF |H_z| = references.md §V1.1");
        rtq_test_rel(cabs(out_of(w, v, "carbody-acc", f[i], LEVEL)), ha[i], 5e-4,
                     "1-DOF |H_acc| = references.md §V1.1");
        rtq_test_rel(cabs(out_of(w, v, "suspension-deflection", f[i], LEVEL)), cabs(Hc - 1),
                     1e-10, "1-DOF deflection = H_z - 1");
        rtq_test_rel(cabs(out_of(w, v, "suspension-force", f[i], LEVEL)), cabs(S * (Hc - 1)),
                     1e-10, "1-DOF force = (k + i w c)(H_z - 1)");
        /* dynamic wheel force Q = m z'' (m_w = 0): eq. 5-7b with z up */
        double complex Q = out_of(w, v, "w1-Q", f[i], LEVEL);
        rtq_test_rel(creal(Q), creal(-m * om * om * Hc), 1e-9, "1-DOF wheel force = m z''");
        rtq_test_abs(cabs(out_of(w, v, "carbody-z", f[i], ALIGN)), 0, 0, "1-DOF no align response");
    }
    rtq_test_abs(cabs(out_of(w, v, "carbody-z", 0.0, LEVEL)), 1.0, 1e-12, "1-DOF static H = 1");
    rtq_test_true(rtq_frf_channel_used(w, LEVEL), "1-DOF uses level");
    rtq_test_true(!rtq_frf_channel_used(w, ALIGN), "1-DOF does not use align");
    rtq_test_true(rtq_frf_channel_used(w, RTQ_CHANNEL_CANT) == 0,
                  "1-DOF at the centre line: cant does not act");
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

/* eq. 5-57: D = (k2 - w^2 mc + i w c2)(k1 + k2 - w^2 mb + i w (c1 + c2)) - (k2 + i w c2)^2 */
static void test_2dof(void)
{
    const double mc = 38200, mb = 6000, k2 = 2160e3, c2 = 160e3, k1 = 11200e3, c1 = 240e3;
    const double f[] = {0.5, 1, 2, 5, 10, 20, 100};
    const double hz[] = {1.2538, 2.5038, 0.5813, 0.13961, 0.046872, 0.011234, 4.2558e-4};
    const double ha[] = {12.375, 98.845, 91.797, 137.79, 185.04, 177.40, 168.01};
    rtq_vehicle *v = load("seed-2dof");
    rtq_frf *w = NULL;
    if (!v || rtq_frf_alloc(v, 27.78, &w) != RTQ_SUCCESS)
        return;
    for (int i = 0; i < 7; i++) {
        double om = 2 * M_PI * f[i];
        double complex s2 = k2 + I * om * c2, s1 = k1 + I * om * c1;
        double complex D = (k2 - om * om * mc + I * om * c2) *
                           (k1 + k2 - om * om * mb + I * om * (c1 + c2)) - s2 * s2;
        double complex Hc = s1 * s2 / D, Hb = s1 * (k2 - om * om * mc + I * om * c2) / D;
        rtq_test_abs(cabs(out_of(w, v, "carbody-z", f[i], LEVEL) - Hc), 0, 1e-12 * cabs(Hc),
                     "2-DOF H_zc = closed form");
        rtq_test_abs(cabs(out_of(w, v, "bogie-z", f[i], LEVEL) - Hb), 0, 1e-12 * cabs(Hb),
                     "2-DOF H_zb = closed form");
        rtq_test_rel(cabs(Hc), hz[i], 5e-4, "2-DOF |H_zc| = references.md §V2.1");
        rtq_test_rel(cabs(out_of(w, v, "carbody-acc", f[i], LEVEL)), ha[i], 5e-4,
                     "2-DOF |H_acc| = references.md §V2.1");
    }
    /* plateau c1 c2/(mc mb) = 167.54 1/s^2 at high frequency */
    rtq_test_rel(cabs(out_of(w, v, "carbody-acc", 1e4, LEVEL)), 167.54, 1e-3,
                 "2-DOF acceleration plateau");
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

/* Bounce-pitch body on two wheelsets at +-L [compendium §5.1.3; docs/references.md §V3]:
 * H_z = 2(k + i w c) cos(w L/v)/(-m w^2 + 2 i w c + 2k),
 * H_chi = -2 i L (k + i w c) sin(w L/v)/(-J w^2 + 2 i w c L^2 + 2 k L^2). */
static const char bounce_pitch[] =
    "{\"name\": \"bp\", \"source\": \"test\", \"bodies\": [{\"name\": \"car\", \"mass_kg\": 30000,"
    " \"inertia_kg_m2\": {\"pitch\": 1.5e6}, \"position_m\": [0, 0, 1.5], \"dofs\": [\"z\", \"pitch\"]}],"
    " \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 8}, {\"name\": \"w2\", \"x_m\": -8}],"
    " \"elements\": ["
    "  {\"name\": \"s1\", \"type\": \"spring-damper\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"car\", \"point_m\": [8, 0, 1]}, \"b\": {\"track\": \"w1\"},"
    "   \"stiffness_N_m\": 1e6, \"damping_N_s_m\": 3e4},"
    "  {\"name\": \"s2\", \"type\": \"spring-damper\", \"direction\": \"z\","
    "   \"a\": {\"body\": \"car\", \"point_m\": [-8, 0, 1]}, \"b\": {\"track\": \"w2\"},"
    "   \"stiffness_N_m\": 1e6, \"damping_N_s_m\": 3e4}],"
    " \"outputs\": [{\"name\": \"z\", \"quantity\": \"displacement\", \"body\": \"car\", \"direction\": \"z\"},"
    "  {\"name\": \"chi\", \"quantity\": \"displacement\", \"body\": \"car\", \"direction\": \"pitch\"}]}";

static void test_bounce_pitch(void)
{
    const double m = 30000, J = 1.5e6, k = 1e6, c = 3e4, L = 8, speed = 30;
    rtq_vehicle *v = from_text(bounce_pitch);
    rtq_frf *w = NULL;
    rtq_test_true(v != NULL, "bounce-pitch model loads");
    if (!v || rtq_frf_alloc(v, speed, &w) != RTQ_SUCCESS)
        return;
    const double f[] = {0.3, 0.9, 1.7, 2.6, 4.0};
    for (int i = 0; i < 5; i++) {
        double om = 2 * M_PI * f[i];
        double complex s = k + I * om * c;
        double complex Hz = 2 * s * cos(om * L / speed) / (-m * om * om + 2 * I * om * c + 2 * k);
        double complex Hx = -2 * I * L * s * sin(om * L / speed) /
                            (-J * om * om + 2 * I * om * c * L * L + 2 * k * L * L);
        /* rtq pitch is about +y (left): a point ahead moves -chi x, the
         * compendium's chi with z - chi x_p: the same sign */
        rtq_test_abs(cabs(out_of(w, v, "z", f[i], LEVEL) - Hz), 0, 1e-12 * (1 + cabs(Hz)),
                     "bounce FRF = closed form with wheelbase delay");
        rtq_test_abs(cabs(out_of(w, v, "chi", f[i], LEVEL) - Hx), 0, 1e-12 * (1 + cabs(Hx)),
                     "pitch FRF = closed form with wheelbase delay");
    }
    /* zeros: bounce at f = (2n+1) v/(4L), pitch at f = n v/(2L) */
    for (int n = 0; n < 3; n++) {
        rtq_test_abs(cabs(out_of(w, v, "z", (2 * n + 1) * speed / (4 * L), LEVEL)), 0, 1e-12,
                     "bounce zero at wavelength 4L/(2n+1)");
        rtq_test_abs(cabs(out_of(w, v, "chi", (n + 1) * speed / (2 * L), LEVEL)), 0, 1e-12,
                     "pitch zero at wavelength 2L/n");
    }
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

/* Four-wheelset coach: carbody-centre bounce to level is the product of
 * cos(w a/v) (bogie centres at +-a) and cos(w b/v) (axles at +-b in a bogie)
 * times a delay-free FRF, so it vanishes where either cosine does. */
static void test_coach(void)
{
    rtq_vehicle *v = load("coach-vertical");
    rtq_frf *w = NULL;
    double speed = 200 / 3.6, a = 9.5, b = 1.28;
    if (!v || rtq_frf_alloc(v, speed, &w) != RTQ_SUCCESS)
        return;
    rtq_test_int(rtq_vehicle_ndof(v), 6, "coach: 6 DOFs");
    rtq_test_int(rtq_vehicle_nwheelsets(v), 4, "coach: 4 wheelsets");
    double fa = speed / (4 * a), fb = speed / (4 * b);
    double ref = cabs(out_of(w, v, "carbody-z", 0.9 * fa, LEVEL));
    rtq_test_abs(cabs(out_of(w, v, "carbody-z", fa, LEVEL)), 0, 1e-12 * ref,
                 "coach bounce zero at f = v/(4a)");
    rtq_test_abs(cabs(out_of(w, v, "carbody-z", 3 * fa, LEVEL)), 0, 1e-12 * ref,
                 "coach bounce zero at f = 3v/(4a)");
    rtq_test_abs(cabs(out_of(w, v, "carbody-z", fb, LEVEL)), 0, 1e-12 * ref,
                 "coach bounce zero at f = v/(4b)");
    rtq_test_abs(cabs(out_of(w, v, "carbody-pitch", speed / (2 * a), LEVEL)), 0, 1e-15,
                 "coach pitch zero at f = v/(2a)");
    /* centre floor acceleration = bounce acceleration (pitch does not move it) */
    double f = 1.3, om = 2 * M_PI * f;
    rtq_test_rel(cabs(out_of(w, v, "acc-centre", f, LEVEL)),
                 om * om * cabs(out_of(w, v, "carbody-z", f, LEVEL)), 1e-12,
                 "centre floor acceleration = -w^2 bounce");
    rtq_test_true(cabs(out_of(w, v, "acc-front", 1.0, LEVEL)) > 0, "front floor responds");
    /* named floor point above bogie 1 (x = 9.5 m): z = z_cg - pitch x, and its
     * velocity and acceleration are i w and -w^2 times it */
    for (double fq = 0.7; fq < 30; fq *= 2.3) {
        double o = 2 * M_PI * fq;
        double complex zf = out_of(w, v, "z-front", fq, LEVEL);
        double complex zc = out_of(w, v, "carbody-z", fq, LEVEL);
        double complex ch = out_of(w, v, "carbody-pitch", fq, LEVEL);
        rtq_test_abs(cabs(zf - (zc - a * ch)), 0, 1e-12 * cabs(zf), "floor point: z_cg - pitch x");
        rtq_test_abs(cabs(out_of(w, v, "vel-front", fq, LEVEL) - I * o * zf), 0, 1e-12 * o * cabs(zf),
                     "floor velocity = i w z");
        rtq_test_abs(cabs(out_of(w, v, "acc-front", fq, LEVEL) + o * o * zf), 0, 1e-12 * o * o * cabs(zf),
                     "floor acceleration = -w^2 z");
        /* secondary force = (k2 + i w c2) deflection (tension positive) */
        double complex d2 = out_of(w, v, "secondary-1-deflection", fq, LEVEL);
        rtq_test_abs(cabs(out_of(w, v, "secondary-1-force", fq, LEVEL) -
                          (860e3 + I * o * 40e3) * d2), 0, 1e-12 * 1e6 * cabs(d2),
                     "secondary force = S deflection");
        /* wheel-rail force at w1: the unsprung mass follows the rail (input
         * delayed by x1/v) and carries the primary spring's compression */
        double complex Q = out_of(w, v, "w1-Q", fq, LEVEL);
        double complex Qc = -o * o * 1813 * cexp(I * o * 10.78 / speed) -
                            out_of(w, v, "primary-1-force", fq, LEVEL);
        rtq_test_rel(creal(Q), creal(Qc), 1e-10, "Re w1-Q = -w^2 m_w r - primary force");
        rtq_test_rel(cimag(Q), cimag(Qc), 1e-10, "Im w1-Q = -w^2 m_w r - primary force");
    }
    rtq_test_str(rtq_vehicle_output_unit(v, (size_t)rtq_vehicle_find_output(v, "vel-front")),
                 "m/s", "velocity unit");
    rtq_test_true(!rtq_frf_channel_used(w, ALIGN), "vertical coach: no align input");
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

/* Bridge-paper SDOF at the Klingel frequency (docs/references.md §V8.6):
 * K = 259 kN/m, c = 40 kNs/m, 400 km/h, f = 6.9206 Hz: T = 0.02727,
 * acceleration amplitude 0.3609 m/s^2 for y0 = 7 mm, relative 7.026 mm. */
static void test_bridge(void)
{
    rtq_vehicle *v = load("bridge-1dof-lateral");
    rtq_frf *w = NULL;
    if (!v || rtq_frf_alloc(v, 400 / 3.6, &w) != RTQ_SUCCESS)
        return;
    double f = (400 / 3.6) / 16.055;
    rtq_test_rel(f, 6.9206, 1e-4, "Klingel frequency at 400 km/h");
    rtq_test_rel(cabs(out_of(w, v, "carbody-y", f, ALIGN)), 0.02727, 5e-4, "bridge SDOF T");
    rtq_test_rel(0.007 * cabs(out_of(w, v, "carbody-acc", f, ALIGN)), 0.3609, 5e-4,
                 "bridge SDOF acceleration amplitude");
    rtq_test_rel(7.0 * cabs(out_of(w, v, "relative-y", f, ALIGN)), 7.026, 5e-4,
                 "bridge SDOF relative amplitude (mm)");
    rtq_test_true(!rtq_frf_channel_used(w, LEVEL), "lateral SDOF: no level input");
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

/* Series element (damper with end stiffness ks) in parallel with a spring k:
 * H = (k + S)/(k + S - m w^2), S = 1/(1/ks + 1/(i w c)) [compendium eq. 6-49]. */
static const char series_model[] =
    "{\"name\": \"s\", \"source\": \"test\", \"bodies\": [{\"name\": \"m\", \"mass_kg\": 1000,"
    " \"dofs\": [\"z\"]}], \"wheelsets\": [{\"name\": \"w1\", \"x_m\": 0}], \"elements\": ["
    " {\"name\": \"k\", \"type\": \"spring\", \"direction\": \"z\", \"a\": {\"body\": \"m\"},"
    "  \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 1e5},"
    " {\"name\": \"d\", \"type\": \"series\", \"direction\": \"z\", \"a\": {\"body\": \"m\"},"
    "  \"b\": {\"track\": \"w1\"}, \"stiffness_N_m\": 5e5, \"damping_N_s_m\": 8e3}],"
    " \"outputs\": [{\"name\": \"z\", \"quantity\": \"displacement\", \"body\": \"m\", \"direction\": \"z\"},"
    "  {\"name\": \"fd\", \"quantity\": \"force\", \"element\": \"d\"}]}";

static void test_series(void)
{
    rtq_vehicle *v = from_text(series_model);
    rtq_frf *w = NULL;
    if (!v || rtq_frf_alloc(v, 10, &w) != RTQ_SUCCESS)
        return;
    for (double f = 0.25; f < 40; f *= 2.3) {
        double om = 2 * M_PI * f;
        double complex S = 1.0 / (1.0 / 5e5 + 1.0 / (I * om * 8e3));
        double complex H = (1e5 + S) / (1e5 + S - 1000 * om * om);
        rtq_test_abs(cabs(out_of(w, v, "z", f, LEVEL) - H), 0, 1e-12 * cabs(H),
                     "series element FRF = closed form");
        rtq_test_abs(cabs(out_of(w, v, "fd", f, LEVEL) - S * (H - 1)), 0,
                     1e-9 * cabs(S * (H - 1)), "series element force = S (z - z_t)");
    }
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

/* Carbody acceleration sigma over 0-20 Hz with the compendium spectrum
 * (5-63) as one-sided per rad/m (data/psd/kth-5-63-standard): docs/references.md
 * §V2.2 computed check, scipy quad: 0.16360 / 0.27031 (1-DOF), 0.15930 /
 * 0.25124 (2-DOF) at 100 / 200 km/h. */
static void test_rms(void)
{
    const char *names[] = {"seed-1dof", "seed-2dof"};
    const double speeds[] = {100 / 3.6, 200 / 3.6};
    const double expect[2][2] = {{0.16359696, 0.27030722}, {0.15929762, 0.25124477}};
    rtq_psdmodel *model = NULL;
    rtq_spectrum *psd = NULL;
    if (rtq_psdmodel_load("kth-5-63-standard", &model) != RTQ_SUCCESS ||
        rtq_spectrum_from_model(model, &psd) != RTQ_SUCCESS) {
        rtq_test_true(0, "load kth-5-63-standard");
        return;
    }
    for (int m = 0; m < 2; m++) {
        rtq_vehicle *v = load(names[m]);
        for (int s = 0; v && s < 2; s++) {
            rtq_frf *w = NULL;
            double var[8];
            if (rtq_frf_alloc(v, speeds[s], &w) != RTQ_SUCCESS)
                continue;
            long o = rtq_vehicle_find_output(v, "carbody-acc");
            int st = rtq_frf_band_variance(w, psd, 1e-9, 20.0, var);
            rtq_test_int(st, RTQ_SUCCESS, "band variance");
            rtq_test_rel(sqrt(var[o]), expect[m][s], 1e-6, "carbody acceleration rms (reference)");
            rtq_frf_free(w);
        }
        rtq_vehicle_free(v);
    }
    rtq_spectrum_free(psd);
    rtq_psdmodel_free(model);
}

/* Integrating the response PSD on a grid equals the adaptive band variance,
 * for the coach on ORE B176 low at 200 km/h, every output. */
static void test_grid_vs_adaptive(void)
{
    rtq_vehicle *v = load("coach-vertical");
    rtq_psdmodel *model = NULL;
    rtq_spectrum *psd = NULL;
    rtq_frf *w = NULL;
    if (!v || rtq_psdmodel_load("ore-b176-low", &model) != RTQ_SUCCESS ||
        rtq_spectrum_from_model(model, &psd) != RTQ_SUCCESS ||
        rtq_frf_alloc(v, 200 / 3.6, &w) != RTQ_SUCCESS)
        return;
    size_t no = rtq_vehicle_noutputs(v), N = 40000;
    double f1 = 0.1, f2 = 30, var[16], S[16], prev[16], sum[16] = {0};
    rtq_test_int(rtq_frf_band_variance(w, psd, f1, f2, var), RTQ_SUCCESS, "coach band variance");
    double df = (f2 - f1) / (double)N;
    for (size_t i = 0; i <= N; i++) {
        rtq_frf_response_psd(w, psd, f1 + (double)i * df, S);
        for (size_t o = 0; i > 0 && o < no; o++)
            sum[o] += 0.5 * (S[o] + prev[o]) * df;      /* trapezoid rule */
        for (size_t o = 0; o < no; o++)
            prev[o] = S[o];
    }
    for (size_t o = 0; o < no; o++)
        rtq_test_rel(sum[o], var[o], 1e-5, "grid integral of response PSD = adaptive variance");
    rtq_test_int(rtq_frf_response_psd(w, psd, 0.0, S), RTQ_EINVAL, "PSD at f = 0 refused");
    rtq_test_int(rtq_frf_band_variance(w, psd, 5, 1, var), RTQ_EINVAL, "empty band refused");
    rtq_test_int(rtq_frf_eval(w, -1, NULL), RTQ_EINVAL, "negative frequency refused");
    rtq_frf_free(w);
    rtq_spectrum_free(psd);
    rtq_psdmodel_free(model);
    rtq_vehicle_free(v);
}

/* 3-D coach: vertical and lateral decouple (left-right symmetric layout). */
static void test_manchester(void)
{
    rtq_vehicle *v = load("manchester-coach");
    rtq_frf *w = NULL;
    if (!v || rtq_frf_alloc(v, 50, &w) != RTQ_SUCCESS)
        return;
    for (double f = 0.3; f < 20; f *= 1.7) {
        double zy = cabs(out_of(w, v, "acc-centre-z", f, ALIGN));
        double yz = cabs(out_of(w, v, "acc-centre-y", f, LEVEL));
        double yy = cabs(out_of(w, v, "acc-centre-y", f, ALIGN));
        double zz = cabs(out_of(w, v, "acc-centre-z", f, LEVEL));
        rtq_test_abs(zy, 0, 1e-9 * yy, "no vertical response to alignment");
        rtq_test_abs(yz, 0, 1e-9 * zz, "no lateral response to level");
        rtq_test_true(yy > 0 && zz > 0, "lateral and vertical responses");
    }
    rtq_test_true(rtq_frf_channel_used(w, RTQ_CHANNEL_CANT), "coach: cant acts");
    rtq_test_true(!rtq_frf_channel_used(w, RTQ_CHANNEL_GAUGE), "coach: gauge does not act");
    rtq_test_true(cabs(out_of(w, v, "w1-Y", 2.0, ALIGN)) > 0, "lateral wheel-rail force");
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

/* The displacement outputs of channel ch by the dense dynamic stiffness
 * solve (rtq_frf.h): D X = (Bk + i w Bc + sum_series S g^T h) W_ch, D = K -
 * w^2 M + i w C + sum_series S g^T g, y = row . X. out[o] for each
 * displacement output o (others NAN). */
static int dense_outputs(const rtq_vehicle *v, const rtq_vehicle_linear *l, double f, int ch,
                         double complex *out)
{
    enum { NMAX = 64 };
    size_t n = l->n, nin = l->nin;
    double om = 2 * M_PI * f;
    double complex D[NMAX * NMAX], X[NMAX], Wc[4 * NMAX] = {0};
    lapack_int ipiv[NMAX];
    if (n > NMAX || nin > 4 * NMAX)
        return -1;
    for (size_t i = 0; i < l->nw; i++)
        Wc[NCH * i + (size_t)ch] = cexp(I * om * rtq_vehicle_wheelset_x(v, i) / l->speed);
    for (size_t r = 0; r < n; r++) {
        X[r] = 0;
        for (size_t c = 0; c < nin; c++)
            X[r] += (l->Bk[r * nin + c] + I * om * l->Bc[r * nin + c]) * Wc[c];
        for (size_t c = 0; c < n; c++)
            D[c * n + r] = l->K[r * n + c] - om * om * l->M[r * n + c] + I * om * l->C[r * n + c];
    }
    for (size_t j = 0; j < l->nel; j++) {
        if (!l->series[j])
            continue;
        double complex S = 1.0 / (1.0 / l->k[j] + 1.0 / (I * om * l->c[j])), hw = 0;
        for (size_t c = 0; c < nin; c++)
            hw += l->H[j * nin + c] * Wc[c];
        for (size_t r = 0; r < n; r++) {
            X[r] += S * l->G[j * n + r] * hw;
            for (size_t c = 0; c < n; c++)
                D[c * n + r] += S * l->G[j * n + r] * l->G[j * n + c];
        }
    }
    if (LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, D, (lapack_int)n, ipiv, X,
                      (lapack_int)n) != 0)
        return -1;
    for (size_t o = 0; o < rtq_vehicle_noutputs(v); o++) {
        rtq_vehicle_output_kind kind;
        const double *row;
        rtq_vehicle_output_info(v, o, &kind, &row);
        out[o] = NAN;
        if (kind.quantity == RTQ_Q_DISPLACEMENT) {
            out[o] = 0;
            for (size_t r = 0; r < n; r++)
                out[o] += row[r] * X[r];
        }
    }
    return 0;
}

/* rtq_frf_eval (the Schur form of each component's state matrix at f > 0)
 * against the dense solve, for a vertical coach, a coach with creep and
 * both planes, and a series element: the same to rounding (1e-12 of each
 * output's largest value over the band, measured 7e-15; they differ in the last
 * bits, as any two solvers do). */
static void test_schur_vs_dense(void)
{
    const char *names[] = {"coach-vertical", "manchester-coach", NULL};
    for (int m = 0; m < 3; m++) {
        rtq_vehicle *v = names[m] ? load(names[m]) : from_text(series_model);
        rtq_vehicle_linear *l = NULL;
        rtq_frf *w = NULL;
        double speed = 50;
        if (!v || rtq_vehicle_linearise(v, speed, &l) || rtq_frf_alloc(v, speed, &w)) {
            rtq_test_true(0, "schur vs dense: model");
            continue;
        }
        size_t no = rtq_vehicle_noutputs(v);
        double complex H[64 * NCH], ref[64];
        double worst = 0;
        for (int ch = 0; ch < 2; ch++) {
            double complex got[64][64], want[64][64];
            double scale[64] = {0};
            size_t nf = 0;
            for (double f = 0.05; f < 40 && nf < 64; f *= 1.15, nf++) {
                rtq_test_int(rtq_frf_eval(w, f, H), RTQ_SUCCESS, "schur vs dense: eval");
                rtq_test_int(dense_outputs(v, l, f, ch, ref), 0, "schur vs dense: zgesv");
                for (size_t o = 0; o < no && o < 64; o++) {
                    got[nf][o] = H[o * NCH + (size_t)ch], want[nf][o] = ref[o];
                    if (!isnan(creal(ref[o])))
                        scale[o] = fmax(scale[o], cabs(ref[o]));
                }
            }
            for (size_t k = 0; k < nf; k++)
                for (size_t o = 0; o < no && o < 64; o++)
                    if (scale[o] > 0)
                        worst = fmax(worst, cabs(got[k][o] - want[k][o]) / scale[o]);
        }
        rtq_test_abs(worst, 0, 1e-12, "Schur-form FRF = dense solve");
        rtq_frf_free(w);
        rtq_vehicle_linear_free(l);
        rtq_vehicle_free(v);
    }
}

/* Response PSDs and band rms from a measured (tabulated) track PSD: the
 * band rms against the model it was sampled from, the range check before
 * any quadrature, and the coverage check of the frequencies asked. (The
 * interpolation and the table's error paths: test_spectrum.c.) */
static void test_track(void)
{
    enum { N = 400 };
    static double n[N], g[N * 4];
    rtq_psdmodel *m = NULL;
    rtq_spectrum *ms = NULL, *t = NULL, *tz = NULL;
    rtq_vehicle *v = load("coach-vertical");
    rtq_frf *w = NULL;
    if (rtq_psdmodel_load("ore-b176-low", &m) || rtq_spectrum_from_model(m, &ms) || !v ||
        rtq_frf_alloc(v, 55.56, &w))
        return;
    int all[4] = {1, 1, 1, 1};
    for (int k = 0; k < N; k++) {
        n[k] = 1e-3 * pow(1e4, k / (N - 1.0));
        for (int ch = 0; ch < 4; ch++)
            g[4 * k + ch] = rtq_psdmodel_eval(m, (enum rtq_channel)ch, n[k]);
    }
    rtq_spectrum_tabulated_alloc(n, g, N, all, RTQ_SPECTRUM_OUTSIDE_ERROR, &t);
    size_t no = rtq_vehicle_noutputs(v);
    double vm[16], vt[16], S[16];
    rtq_test_int(rtq_frf_band_variance(w, ms, 0.5, 20, vm), RTQ_SUCCESS, "model band variance");
    rtq_test_int(rtq_frf_band_variance(w, t, 0.5, 20, vt), RTQ_SUCCESS,
                 "measured band variance");
    for (size_t o = 0; o < no; o++)
        rtq_test_rel(sqrt(vt[o]), sqrt(vm[o]), 2e-5, "measured-PSD rms = model rms");
    rtq_test_int(rtq_frf_band_variance(w, t, 0.01, 20, vt), RTQ_EDATA,
                 "band below the measured range");
    rtq_test_int(rtq_frf_response_psd(w, t, 0.01, S), RTQ_EDATA,
                 "response PSD below the measured range");
    /* coverage in Hz at 55.56 m/s: n = 0.001..10 1/m is f = 0.05556..555.6 Hz */
    rtq_test_int(rtq_frf_check_coverage(w, t, 0.1, 30), RTQ_SUCCESS, "grid inside the range");
    rtq_test_int(rtq_frf_check_coverage(w, t, 0.05556 * (1 - 1e-13), 555.6), RTQ_SUCCESS,
                 "the range's own ends pass (relative 1e-12)");
    rtq_test_int(rtq_frf_check_coverage(w, t, 0.05, 30), RTQ_EDATA, "grid below the range");
    rtq_test_contains(rtq_error_message(), "covers f = 0.05556..555.6 Hz at 55.56 m/s, needed "
                      "f = 0.05..30 Hz", "range and need in Hz in the message");
    rtq_test_int(rtq_frf_check_coverage(w, t, 0.1, 600), RTQ_EDATA, "grid above the range");
    rtq_test_int(rtq_frf_check_coverage(w, ms, 1e-6, 1e6), RTQ_SUCCESS,
                 "a model covers every frequency");
    rtq_spectrum_tabulated_alloc(n, g, N, all, RTQ_SPECTRUM_OUTSIDE_ZERO, &tz);
    rtq_test_int(rtq_frf_check_coverage(w, tz, 0.01, 600), RTQ_SUCCESS,
                 "zero outside: any band");
    rtq_test_int(rtq_frf_response_psd(w, tz, 0.01, S), RTQ_SUCCESS, "zero outside: evaluates");
    rtq_test_abs(S[0], 0, 0, "zero outside: no response");
    rtq_spectrum_free(tz);
    rtq_spectrum_free(t);
    rtq_spectrum_free(ms);
    rtq_frf_free(w);
    rtq_vehicle_free(v);
    rtq_psdmodel_free(m);
}

/* rtq_frf_eval_many (4 frequencies per batch, rtq_schur lanes) gives
 * rtq_frf_eval's H bit for bit, f = 0 (dense) and a batch shorter than 4
 * included; rtq_frf_eval_grid (delays by rotation) gives it bit for bit
 * at the anchors j = 0, 16, 32, ... and to rounding between them (1e-13
 * of each output's largest value; measured 1.2e-14 here), the same however
 * the grid is split into calls. */
static void test_many_and_grid(void)
{
    enum { NF = 23, NG = 100, MAXO = 64 };
    const char *names[] = {"coach-vertical", "manchester-coach", NULL};
    static double complex one[NG * MAXO * NCH], many[NG * MAXO * NCH], part[NG * MAXO * NCH];
    for (int m = 0; m < 3; m++) {
        rtq_vehicle *v = names[m] ? load(names[m]) : from_text(series_model);
        rtq_frf *w = NULL;
        if (!v || rtq_frf_alloc(v, 50, &w) || rtq_vehicle_noutputs(v) > MAXO) {
            rtq_test_true(0, "many and grid: model");
            continue;
        }
        size_t no = rtq_vehicle_noutputs(v), row = no * NCH;
        double f[NF];
        int st = RTQ_SUCCESS;
        for (size_t j = 0; j < NF; j++)
            f[j] = j == 6 ? 0 : 0.05 + 1.7 * (double)j;
        for (size_t j = 0; j < NF && !st; j++)
            st = rtq_frf_eval(w, f[j], one + j * row);
        rtq_test_int(st, RTQ_SUCCESS, "many: rtq_frf_eval");
        rtq_test_int(rtq_frf_eval_many(w, NF, f, many), RTQ_SUCCESS, "many: eval");
        rtq_test_true(memcmp(one, many, NF * row * sizeof *one) == 0,
                      "rtq_frf_eval_many = rtq_frf_eval bit for bit");
        double f0 = 0.05, df = 0.37;
        for (size_t j = 0; j < NG && !st; j++)
            st = rtq_frf_eval(w, f0 + (double)j * df, one + j * row);
        rtq_test_int(rtq_frf_eval_grid(w, f0, df, 0, NG, many), RTQ_SUCCESS, "grid: eval");
        int anchors = 1;
        double scale[MAXO * NCH] = {0}, worst = 0;
        for (size_t j = 0; j < NG; j++)
            for (size_t i = 0; i < row; i++)
                scale[i] = fmax(scale[i], cabs(one[j * row + i]));
        for (size_t j = 0; j < NG; j++) {
            if (j % RTQ_FRF_ANCHOR == 0)
                anchors &= memcmp(one + j * row, many + j * row, row * sizeof *one) == 0;
            for (size_t i = 0; i < row; i++)
                if (scale[i] > 0)
                    worst = fmax(worst, cabs(one[j * row + i] - many[j * row + i]) / scale[i]);
        }
        rtq_test_true(anchors, "grid: anchor rows = rtq_frf_eval bit for bit");
        rtq_test_abs(worst, 0, 1e-13, "grid: rotated delays = rtq_frf_eval to rounding");
        rtq_test_int(rtq_frf_eval_grid(w, f0, df, 0, 37, part), RTQ_SUCCESS, "grid: part 1");
        rtq_test_int(rtq_frf_eval_grid(w, f0, df, 37, NG - 37, part + 37 * row), RTQ_SUCCESS,
                     "grid: part 2");
        rtq_test_true(memcmp(part, many, NG * row * sizeof *one) == 0,
                      "grid: the same split into two calls");
        rtq_frf_free(w);
        rtq_vehicle_free(v);
    }
    rtq_vehicle *v = load("coach-vertical");
    rtq_frf *w = NULL;
    if (!v || rtq_frf_alloc(v, 50, &w)) {
        rtq_test_true(0, "many and grid: coach-vertical");
        return;
    }
    double bad[6] = {1, 2, 3, -1, 5, 6};
    rtq_test_int(rtq_frf_eval_many(w, 6, bad, many), RTQ_EINVAL, "many: negative f refused");
    rtq_test_int(rtq_frf_eval_grid(w, 0.1, 0, 0, 4, many), RTQ_EINVAL, "grid: step 0 refused");
    rtq_test_int(rtq_frf_eval_grid(w, -0.1, 0.1, 0, 4, many), RTQ_EINVAL,
                 "grid: f0 < 0 refused");
    rtq_frf_free(w);
    rtq_vehicle_free(v);
}

int main(void)
{
    test_manchester();
    test_1dof();
    test_2dof();
    test_bounce_pitch();
    test_coach();
    test_bridge();
    test_series();
    test_rms();
    test_grid_vs_adaptive();
    test_track();
    test_schur_vs_dense();
    test_many_and_grid();
    return rtq_test_summary();
}
