/* rtq_test_sim.h — helpers shared by the simulator's unit tests
 * (test_sim*.c): a model from JSON text, a started run, a column by name,
 * the mismatch of the analytic and the difference-quotient Jacobian. */
#ifndef RTQ_TEST_SIM_H
#define RTQ_TEST_SIM_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_error.h"
#include "rtq_json.h"
#include "rtq_sim.h"
#include "rtq_test_vehicle.h"
#include "rtq_vehicle.h"

/* A run of v with p, its track rows (nrows x 5; NULL for none) pushed,
 * started from q0, qd0 (rest start) or the equilibrium (q0 NULL); NULL,
 * with the library's message on stderr, on failure. */
static inline rtq_sim *started_run(const rtq_vehicle *v, const rtq_sim_params *p,
                                   const double *rows, size_t nrows, const double *q0,
                                   const double *qd0)
{
    rtq_sim *s = NULL;
    if (rtq_sim_alloc(v, p, &s) != RTQ_SUCCESS ||
        (rows && rtq_sim_push_track(s, rows, nrows) != RTQ_SUCCESS) ||
        (q0 && rtq_sim_set_initial(s, q0, qd0) != RTQ_SUCCESS) || rtq_sim_start(s) != RTQ_SUCCESS) {
        fprintf(stderr, "sim: %s\n", rtq_error_message());
        rtq_sim_free(s);
        return NULL;
    }
    return s;
}

/* The output column of that name, or -1. */
static inline long column(const rtq_sim *s, const char *name)
{
    for (size_t k = 0; k < rtq_sim_ncolumns(s); k++)
        if (strcmp(rtq_sim_column_name(s, k), name) == 0)
            return (long)k;
    return -1;
}

/* The largest difference between the analytic and the central-difference
 * Jacobian of the run's right-hand side (state size nu), each row relative
 * to its largest entry; 1 when either fails. */
static inline double jacobian_mismatch(rtq_sim *s, size_t nu)
{
    double *Ja = calloc(nu * nu, sizeof *Ja), *Jd = calloc(nu * nu, sizeof *Jd), worst = 1;
    if (Ja && Jd && rtq_sim_jacobian(s, 1, Ja) == RTQ_SUCCESS &&
        rtq_sim_jacobian(s, 0, Jd) == RTQ_SUCCESS) {
        worst = 0;
        for (size_t r = 0; r < nu; r++) {
            double scale = 0, diff = 0;
            for (size_t c = 0; c < nu; c++) {
                scale = fmax(scale, fabs(Ja[r * nu + c]));
                diff = fmax(diff, fabs(Ja[r * nu + c] - Jd[r * nu + c]));
            }
            worst = fmax(worst, scale > 0 ? diff / scale : diff);
        }
    }
    free(Ja);
    free(Jd);
    return worst;
}

#endif
