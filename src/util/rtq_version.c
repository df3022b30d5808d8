/* rtq_version.c — rtq's version and the libraries this program runs with.
 *
 * Every library is referenced weakly here: the reference is NULL unless the
 * library is in the program for another reason (a module of the program
 * uses it), so a tool's --version names exactly what the tool runs with and
 * costs no start-up of its own (OpenBLAS starts a thread pool when it is
 * loaded). rtq_version_libraries() (rtq_version_libraries.c) references
 * them all strongly.
 *
 * Whether a library is in the program is asked of a symbol every use of it
 * reaches, not of its version string: the programs link FFTW, GSL and
 * LAPACKE from static archives (CMakeLists.txt, RTQ_STATIC_DEPS), where the
 * build pulls the version objects into every program (-u) and only the
 * members a program calls otherwise. The markers: FFTW's planner entry
 * fftw_mkapiplan (every fftw_plan_* goes through it), GSL's error handler
 * gsl_error (called by the GSL routines rtq uses on bad input), LAPACKE's
 * LAPACKE_xerbla (every LAPACKE_*_work reports illegal arguments through
 * it). In a shared link each marker is there exactly when its library is
 * loaded. tests/cli/docs.bats checks the markers against each tool. */
#include "rtq_version.h"

#include <stdarg.h>
#include <stdio.h>

#include <cJSON.h>
#include <fftw3.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_version.h>
#include <lapacke.h>
#include <lapacke_utils.h>
#include <sundials/sundials_version.h>

#include "rtq_error.h"

#ifndef RTQ_VERSION_STRING
#error "RTQ_VERSION_STRING must be defined by the build"
#endif

/* FFTW's planner entry is internal (not in fftw3.h); only its address is
 * taken. */
void fftw_mkapiplan(void);

#pragma weak fftw_version
#pragma weak gsl_version
#pragma weak LAPACKE_ilaver
#pragma weak fftw_mkapiplan
#pragma weak gsl_error
#pragma weak LAPACKE_xerbla
#pragma weak SUNDIALSGetVersion
#pragma weak cJSON_Version

const char *rtq_version(void)
{
    return RTQ_VERSION_STRING;
}

/* Append ", " (unless first) and a formatted part to buf; *used counts the
 * characters the whole line needs, even past size. */
static void append(char *buf, size_t size, size_t *used, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static void append(char *buf, size_t size, size_t *used, const char *fmt, ...)
{
    va_list ap;
    size_t at = *used < size ? *used : size - 1;
    int n;

    if (*used > 0)
        *used += (size_t)snprintf(buf + at, size - at, ", ");
    at = *used < size ? *used : size - 1;
    va_start(ap, fmt);
    n = vsnprintf(buf + at, size - at, fmt, ap);
    va_end(ap);
    if (n > 0)
        *used += (size_t)n;
}

int rtq_version_libraries_loaded(char *buf, size_t size)
{
    size_t used = 0;

    if (buf == NULL || size == 0)
        return rtq_error(RTQ_EINVAL, "no buffer for the library versions");
    buf[0] = '\0';
    if (fftw_mkapiplan != NULL && fftw_version != NULL)
        append(buf, size, &used, "FFTW %s", fftw_version);
    if (gsl_error != NULL && &gsl_version != NULL)
        append(buf, size, &used, "GSL %s", gsl_version);
    if (LAPACKE_xerbla != NULL && LAPACKE_ilaver != NULL) {
        lapack_int major = 0, minor = 0, patch = 0;
        LAPACKE_ilaver(&major, &minor, &patch);
        append(buf, size, &used, "LAPACK %d.%d.%d (LAPACKE)",
               (int)major, (int)minor, (int)patch);
    }
    if (SUNDIALSGetVersion != NULL) {
        char sundials[64];
        if (SUNDIALSGetVersion(sundials, (int)sizeof sundials) != 0)
            snprintf(sundials, sizeof sundials, "unknown");
        append(buf, size, &used, "SUNDIALS %s", sundials);
    }
    if (cJSON_Version != NULL)
        append(buf, size, &used, "cJSON %s", cJSON_Version());
    if (used >= size)
        return rtq_error(RTQ_EINVAL,
                         "buffer of %zu bytes too small for the library versions (%zu needed)",
                         size, used + 1);
    return RTQ_SUCCESS;
}
