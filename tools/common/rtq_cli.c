/* rtq_cli.c — the command-line layer shared by every rtq tool.
 *
 * Conventions implemented here are documented in docs/cli.md: shared
 * options, the one-line error format, exit codes, atomic -o, progress on a
 * terminal only, and the #@history line.
 */
#include "rtq_cli.h"

#include <errno.h>
#include <fcntl.h>
#include <malloc.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rtq_alloc.h"
#include "rtq_blas.h"
#include "rtq_data.h"
#include "rtq_error.h"
#include "rtq_finite.h"
#include "rtq_number.h"
#include "rtq_version.h"

#define MAX_READERS ((int)(sizeof(((rtq_cli *)0)->readers) / sizeof(rtq_reader *)))

/* Progress state is process-wide: rtq_cli_progress takes a const cli. */
/* Before main, after the shared libraries' constructors (OpenBLAS's starts
 * its worker threads): stop them while idle (rtq_blas.h). */
__attribute__((constructor)) static void serial_blas(void)
{
    rtq_blas_serial_process();
}

static int progress_shown = 0;
static int progress_last = -1;

/* ------------------------------------------------------------ history */

/* Characters that never need shell quoting. */
static int shell_safe(const char *s)
{
    if (*s == '\0')
        return 0;
    for (; *s; s++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                    "0123456789_-+./=:,@%^", *s))
            return 0;
    return 1;
}

/* Append s to buf (at *len), single-quoted when needed. Newlines cannot
 * appear in a header value, so they become blanks. */
static void append_quoted(char *buf, size_t *len, const char *s)
{
    int quote = !shell_safe(s);
    if (quote)
        buf[(*len)++] = '\'';
    for (; *s; s++) {
        if (*s == '\'') {
            memcpy(buf + *len, "'\\''", 4);
            *len += 4;
        } else {
            buf[(*len)++] = (*s == '\n' || *s == '\r') ? ' ' : *s;
        }
    }
    if (quote)
        buf[(*len)++] = '\'';
    buf[*len] = '\0';
}

static char *make_history(const char *name, int argc, char **argv)
{
    size_t size = strlen(name) + 1;
    for (int i = 1; i < argc; i++)
        size += 4 * strlen(argv[i]) + 3;     /* worst case: every char a quote */
    char *buf = malloc(size);
    if (!buf)
        return NULL;
    size_t len = strlen(name);
    memcpy(buf, name, len + 1);
    for (int i = 1; i < argc; i++) {
        buf[len++] = ' ';
        append_quoted(buf, &len, argv[i]);
    }
    return buf;
}

/* ------------------------------------------------------------ signals */

/* Remove temporary output files, then die of the signal as usual so the
 * parent shell sees the right status. */
static void on_signal(int sig)
{
    rtq_output_abort_all();
    signal(sig, SIG_DFL);
    raise(sig);
}

static void install_signals(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        sigaction(sigs[i], &sa, NULL);
    /* Past the file-size limit (ulimit -f) write(2) then fails with EFBIG
     * instead of the process dying of SIGXFSZ: the error path reports it
     * (exit 5) and removes the temporary output. */
    signal(SIGXFSZ, SIG_IGN);
}

/* ------------------------------------------------------------ init, options */

#define HUGE_PAGE ((uintptr_t)2 << 20)
#define HEAP_PAD ((size_t)8 << 20)

/* The malloc heap in transparent huge pages. A page fault costs 15-50 us
 * on the virtual machines rtq is measured on (a 2 MB huge page about as
 * much as one 4 KB page): the few hundred 4 KB pages a tool touches on its
 * heap (FFTW's planner, the stream and block buffers) were 5-15 ms of a
 * 50 ms process. The heap grows by HEAP_PAD at a time, blocks up to 2 MB
 * come from it (not from mmap, whose fresh pages fault again), freed memory
 * stays for reuse, and the 2 MB-aligned part of the first extension is
 * advised for huge pages (THP "madvise" mode); the stretch below the first
 * aligned address is taken by a block that is never touched, so that the
 * next blocks start in huge pages. Only advice: nothing changes when the
 * heap is not contiguous, THP is off, or a call fails. */
static void *heap_stretch;       /* kept for the life of the process */

static void huge_heap(void)
{
#if defined(__linux__) && defined(M_TOP_PAD) && defined(MADV_HUGEPAGE)
    mallopt(M_MMAP_THRESHOLD, 2 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_TOP_PAD, (int)HEAP_PAD);
    char *p = malloc(256 << 10);         /* extends the heap by HEAP_PAD more */
    void *end = sbrk(0);
    uintptr_t a = ((uintptr_t)p + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    uintptr_t b = (uintptr_t)end & ~(HUGE_PAGE - 1);
    free(p);
    if (!p || end == (void *)-1 || b <= a || (uintptr_t)end - (uintptr_t)p > 2 * HEAP_PAD
        || madvise((void *)a, b - a, MADV_HUGEPAGE) != 0)
        return;
    heap_stretch = malloc(a - (uintptr_t)p - 64);     /* below a: never touched */
#endif
}

void rtq_cli_init(rtq_cli *cli, const char *name, const char *doc,
                  int argc, char **argv)
{
    huge_heap();
    memset(cli, 0, sizeof *cli);
    cli->name = name;
    cli->doc = doc;
    cli->history = make_history(name, argc, argv);
    cli->progress = isatty(STDERR_FILENO);
    install_signals();
}

/* The tool's version and the numeric libraries it has loaded: only those,
 * so that --version does not itself pull every library into every tool
 * (tools are linked --as-needed; `rtq --version` names them all). */
static _Noreturn void print_version(const rtq_cli *cli)
{
    char libs[512];
    printf("%s (rtq) %s\n", cli->name, rtq_version());
    if (rtq_version_libraries_loaded(libs, sizeof libs) == RTQ_SUCCESS)
        printf("%s\n", libs[0] != '\0' ? libs : "no numeric libraries loaded");
    exit(fflush(stdout) == 0 ? RTQ_EXIT_OK : RTQ_EXIT_IO);
}

int rtq_cli_common(rtq_cli *cli, int c, const char *arg)
{
    switch (c) {
    case 'o':
        cli->output = arg;
        return 1;
    case RTQ_OPT_BINARY:
        cli->binary = 1;
        return 1;
    case 'q':
        cli->verbosity = -1;
        cli->progress = 0;
        return 1;
    case 'v':
        cli->verbosity++;
        return 1;
    case RTQ_OPT_HELP:
        fputs(cli->doc, stdout);
        exit(fflush(stdout) == 0 ? RTQ_EXIT_OK : RTQ_EXIT_IO);
    case RTQ_OPT_VERSION:
        print_version(cli);
    default:
        return 0;
    }
}

/* ------------------------------------------------------------ getopt */

/* The name of the long option in argv element arg ("--out=x" -> "--out"),
 * into buf. */
static const char *long_name(const char *arg, char *buf, size_t size)
{
    snprintf(buf, size, "%.*s", (int)strcspn(arg, "="), arg);
    return buf;
}

/* The long options that name (without "--") abbreviates, for an ambiguous
 * abbreviation: "--speed, --section" into buf; their count. */
static int candidates(const char *name, const struct option *longopts, char *buf,
                      size_t size)
{
    size_t len = strlen(name), used = 0;
    int n = 0;
    buf[0] = '\0';
    for (const struct option *o = longopts; o && o->name; o++) {
        if (strncmp(o->name, name, len) != 0)
            continue;
        int w = snprintf(buf + used, size - used, "%s--%s", n ? ", " : "", o->name);
        if (w > 0 && (size_t)w < size - used)
            used += (size_t)w;
        n++;
    }
    return n;
}

/* One usage error for what getopt_long returned as '?' or ':'. optopt is
 * 0 for an unknown or ambiguous long option, the option's value for a long
 * option given a value it does not take or missing one, and the character
 * of a short option. */
static void bad_option(rtq_cli *cli, int c, char **argv, const char *shortopts,
                       const struct option *longopts)
{
    const char *arg = optind > 0 ? argv[optind - 1] : "";
    int is_long = strncmp(arg, "--", 2) == 0 &&
                  (optopt == 0 || optopt >= 0x100 || c == ':' ||
                   strchr(shortopts, optopt) != NULL);
    char name[128], list[512];
    if (!is_long) {
        if (c == ':')
            rtq_cli_usage(cli, "option '-%c' needs a value", optopt);
        else
            rtq_cli_usage(cli, "unknown option '-%c'", optopt);
        return;
    }
    long_name(arg, name, sizeof name);
    if (c == ':')
        rtq_cli_usage(cli, "option '%s' needs a value", name);
    else if (optopt != 0)
        rtq_cli_usage(cli, "option '%s' takes no value (got '%s')", name, arg);
    else if (candidates(name + 2, longopts, list, sizeof list) > 1)
        rtq_cli_usage(cli, "option '%s' is ambiguous (%s)", name, list);
    else
        rtq_cli_usage(cli, "unknown option '%s'", name);
}

int rtq_cli_getopt(rtq_cli *cli, int argc, char **argv, const char *shortopts,
                   const struct option *longopts)
{
    /* A ':' first (after a leading '-' or '+') makes getopt_long silent and
     * tell a missing value (':') from an unknown option ('?'). */
    /* -h is --help in every tool (docs/cli.md), added here so that no tool
     * can miss it; a tool's own -h, if one ever had it, would win. */
    char spec[256];
    size_t mode = shortopts[0] == '-' || shortopts[0] == '+';
    int own_h = strchr(shortopts, 'h') != NULL;
    snprintf(spec, sizeof spec, "%.*s:%s%s", (int)mode, shortopts, shortopts + mode,
             own_h ? "" : "h");
    opterr = 0;
    for (;;) {
        int c = getopt_long(argc, argv, spec, longopts, NULL);
        if (c == 'h' && !own_h)
            return RTQ_OPT_HELP;
        if (c != '?' && c != ':')
            return c;
        bad_option(cli, c, argv, shortopts, longopts);
    }
}

/* ------------------------------------------------------------ messages */

static void end_progress_line(void)
{
    if (progress_shown) {
        fputc('\n', stderr);
        progress_shown = 0;
        progress_last = -1;
    }
}

/* One line on stderr, whatever the quoted option value or file text holds. */
static void vmessage(const char *name, const char *what, const char *fmt, va_list ap)
{
    char msg[2048];
    vsnprintf(msg, sizeof msg, fmt, ap);
    rtq_error_one_line(msg);
    end_progress_line();
    fprintf(stderr, "%s: %s%s\n", name, what, msg);
}

void rtq_cli_usage(rtq_cli *cli, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cli->name, "error: ", fmt, ap);
    va_end(ap);
    cli->usage_errors++;
}

/* Release everything the cli holds; pending output is discarded. */
/* A failing tool ends at once: the output file is already removed, and the
 * memory its callers hold goes with the process. _exit skips the atexit
 * leak check of LeakSanitizer, which would report those live buffers (held
 * only in registers of the abandoned frames) as leaks and mask the exit code;
 * leaks on the success path are still checked. */
static _Noreturn void quit(int code)
{
    fflush(stdout);
    _exit(code);
}

static void release(rtq_cli *cli)
{
    if (cli->writer) {
        rtq_writer_close(cli->writer);
        cli->writer = NULL;
    }
    rtq_output_abort(cli->out);
    cli->out = NULL;
    for (int i = 0; i < cli->nreaders; i++)
        rtq_reader_free(cli->readers[i]);
    cli->nreaders = 0;
    for (size_t j = 0; j < cli->out_ncols; j++)
        free(cli->out_columns[j]);
    free(cli->out_columns);
    cli->out_columns = NULL;
    cli->out_ncols = 0;
    free(cli->history);
    cli->history = NULL;
}

void rtq_cli_usage_done(rtq_cli *cli)
{
    if (cli->usage_errors == 0)
        return;
    fprintf(stderr, "Try '%s --help'.\n", cli->name);
    release(cli);
    quit(RTQ_EXIT_USAGE);
}

_Noreturn void rtq_cli_fail(rtq_cli *cli, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cli->name, "error: ", fmt, ap);
    va_end(ap);
    release(cli);
    quit(code);
}

_Noreturn void rtq_cli_fail_status(rtq_cli *cli, int status)
{
    const char *msg = rtq_error_message();
    if (!msg || !*msg)
        msg = rtq_strerror(status);
    int code = rtq_cli_exit_code(status);
    if (code == RTQ_EXIT_OK)       /* a failure must never exit 0 */
        code = RTQ_EXIT_IO;
    rtq_cli_fail(cli, code, "%s", msg);
}

void rtq_cli_warn(const rtq_cli *cli, const char *fmt, ...)
{
    if (cli->verbosity < 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vmessage(cli->name, "warning: ", fmt, ap);
    va_end(ap);
}

void rtq_cli_info(const rtq_cli *cli, const char *fmt, ...)
{
    if (cli->verbosity < 1)
        return;
    va_list ap;
    va_start(ap, fmt);
    vmessage(cli->name, "", fmt, ap);
    va_end(ap);
}

void rtq_cli_progress(const rtq_cli *cli, double fraction)
{
    if (!cli->progress || cli->verbosity < 0 || !(fraction >= 0))
        return;
    int pct = fraction >= 1 ? 100 : (int)(fraction * 100);
    if (pct == progress_last)      /* print only when the number changes */
        return;
    progress_last = pct;
    progress_shown = 1;
    fprintf(stderr, "\r%s: %d%%", cli->name, pct);
    fflush(stderr);
}

/* ------------------------------------------------------------ option values */

/* Options are named as the user typed them: "--dx" (or "dx" -> "--dx"). */
static const char *dashes(const char *opt)
{
    if (opt[0] == '-')
        return "";
    return opt[0] && opt[1] ? "--" : "-";
}

int rtq_cli_parse_double(rtq_cli *cli, const char *opt, const char *arg, double *v)
{
    double x;
    if (rtq_number_parse(arg, strlen(arg), &x) != RTQ_SUCCESS) {
        rtq_cli_usage(cli, "option %s%s: '%s' is not a number", dashes(opt), opt, arg);
        return RTQ_EINVAL;
    }
    if (!isfinite(x)) {
        rtq_cli_usage(cli, "option %s%s: '%s' is not a finite number",
                      dashes(opt), opt, arg);
        return RTQ_EINVAL;
    }
    *v = x;
    return RTQ_SUCCESS;
}

/* Values separated by sep, e.g. "A:B:STEP" or "0.1,0.2,0.3". */
int rtq_cli_parse_values(rtq_cli *cli, const char *opt, const char *arg, char sep,
                         double *v, size_t n, size_t *got)
{
    char buf[256];
    size_t k = 0;
    if (strlen(arg) >= sizeof buf) {
        rtq_cli_usage(cli, "option %s: argument too long", opt);
        return -1;
    }
    strcpy(buf, arg);
    for (char *p = buf, *end; p; p = end) {
        end = strchr(p, sep);
        if (end)
            *end++ = '\0';
        if (k == n) {
            rtq_cli_usage(cli, "option %s: too many values in '%s'", opt, arg);
            return -1;
        }
        if (rtq_cli_parse_double(cli, opt, p, &v[k++]))
            return -1;
    }
    if (got)
        *got = k;
    else if (k != n) {
        rtq_cli_usage(cli, "option %s: '%s' needs %zu values separated by '%c'", opt, arg, n,
                      sep);
        return -1;
    }
    return 0;
}

int rtq_cli_parse_long(rtq_cli *cli, const char *opt, const char *arg, long *v)
{
    char *end;
    errno = 0;
    long x = strtol(arg, &end, 10);
    if (end == arg || *end != '\0' || arg[0] == ' ' || arg[0] == '\t') {
        rtq_cli_usage(cli, "option %s%s: '%s' is not a whole number",
                      dashes(opt), opt, arg);
        return RTQ_EINVAL;
    }
    if (errno == ERANGE) {
        rtq_cli_usage(cli, "option %s%s: '%s' is out of range", dashes(opt), opt, arg);
        return RTQ_EINVAL;
    }
    *v = x;
    return RTQ_SUCCESS;
}

/* ------------------------------------------------------------ ranges */

/* A range in interval notation, "(0, 3600]", "[1, 65536]", "[-1e9, 1e9]":
 * '(' or ')' excludes the bound, '[' or ']' includes it. */
typedef struct {
    double lo, hi;
    int lo_open, hi_open;
} interval;

/* Parse spec; a malformed spec is the tool's bug, reported as such. */
static interval parse_interval(rtq_cli *cli, const char *opt, const char *spec)
{
    interval r = {0};
    const char *comma = strchr(spec, ','), *end = spec + strlen(spec) - 1;
    r.lo_open = spec[0] == '(';
    r.hi_open = *end == ')';
    if (!comma || (spec[0] != '(' && spec[0] != '[') || (*end != ')' && *end != ']') ||
        rtq_number_parse(spec + 1, (size_t)(comma - spec - 1), &r.lo) != RTQ_SUCCESS ||
        rtq_number_parse(comma + 1 + strspn(comma + 1, " "),
                         (size_t)(end - comma - 1) - strspn(comma + 1, " "),
                         &r.hi) != RTQ_SUCCESS || !(r.lo <= r.hi))
        rtq_cli_fail(cli, RTQ_EXIT_IO, "option %s%s: bad range '%s' (internal error)",
                     dashes(opt), opt, spec);
    return r;
}

/* 0 inside, -1 below, +1 above. */
static int interval_side(const interval *r, double x)
{
    if (r->lo_open ? !(x > r->lo) : !(x >= r->lo))
        return -1;
    if (r->hi_open ? !(x < r->hi) : !(x <= r->hi))
        return 1;
    return 0;
}

static int check_in(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                    double x)
{
    interval r = parse_interval(cli, opt, range);
    int side = interval_side(&r, x);
    if (side == 0)
        return RTQ_SUCCESS;
    rtq_cli_usage(cli, "option %s%s: %s is too %s (range %s)", dashes(opt), opt, arg,
                  side < 0 ? "small" : "large", range);
    return RTQ_EINVAL;
}

int rtq_cli_parse_in(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                     double *v)
{
    double x;
    int status = rtq_cli_parse_double(cli, opt, arg, &x);
    if (status == RTQ_SUCCESS)
        status = check_in(cli, opt, arg, range, x);
    if (status == RTQ_SUCCESS)
        *v = x;
    return status;
}

int rtq_cli_parse_long_in(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                          long *v)
{
    long x;
    int status = rtq_cli_parse_long(cli, opt, arg, &x);
    if (status == RTQ_SUCCESS)
        status = check_in(cli, opt, arg, range, (double)x);
    if (status == RTQ_SUCCESS)
        *v = x;
    return status;
}

int rtq_cli_values_in(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                      const double *v, size_t n)
{
    interval r = parse_interval(cli, opt, range);
    for (size_t i = 0; i < n; i++) {
        int side = interval_side(&r, v[i]);
        if (side != 0) {
            char num[RTQ_NUMBER_BUFSIZE];
            rtq_number_format(v[i], num);
            rtq_cli_usage(cli, "option %s%s: %s in '%s' is too %s (range %s)", dashes(opt),
                          opt, num, arg, side < 0 ? "small" : "large", range);
            return RTQ_EINVAL;
        }
    }
    return RTQ_SUCCESS;
}

/* Points of A, A+STEP, ... <= B, the last one within 1e-9 STEP of B; in
 * double, so that a huge count is seen before any conversion. */
static double grid_points(const double g[3])
{
    return floor((g[1] - g[0]) / g[2] + 1e-9) + 1;
}

int rtq_cli_parse_grid(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                       size_t max_points, double g[3], size_t *npoints)
{
    double v[3];
    if (rtq_cli_parse_values(cli, opt, arg, ':', v, 3, NULL) != 0 ||
        rtq_cli_values_in(cli, opt, arg, range, v, 2) != RTQ_SUCCESS)
        return RTQ_EINVAL;
    if (!(v[0] <= v[1]) || !(v[2] > 0)) {
        rtq_cli_usage(cli, "option %s%s: '%s' is not A:B:STEP with A <= B and STEP > 0",
                      dashes(opt), opt, arg);
        return RTQ_EINVAL;
    }
    double n = grid_points(v);
    if (!(n <= (double)max_points)) {
        rtq_cli_usage(cli, "option %s%s: '%s' is %.3g points (at most %zu)", dashes(opt),
                      opt, arg, n, max_points);
        return RTQ_EINVAL;
    }
    memcpy(g, v, sizeof v);
    if (npoints)
        *npoints = (size_t)n;
    return RTQ_SUCCESS;
}

int rtq_cli_count_in(rtq_cli *cli, const char *opt, const char *what, double count,
                     size_t max)
{
    if (count <= (double)max)
        return RTQ_SUCCESS;
    rtq_cli_usage(cli, "option %s%s: %.3g %s (at most %zu)", dashes(opt), opt, count, what,
                  max);
    return RTQ_EINVAL;
}

/* ------------------------------------------------------------ exit codes */

int rtq_cli_exit_code(int status)
{
    switch (status) {
    case RTQ_SUCCESS:
    case RTQ_EOF:
        return RTQ_EXIT_OK;
    case RTQ_ELIMIT:
        return RTQ_EXIT_LIMIT;
    case RTQ_EINVAL:
    case RTQ_ENOTFOUND:
        return RTQ_EXIT_USAGE;
    case RTQ_EDATA:
        return RTQ_EXIT_DATA;
    case RTQ_ENUMERIC:
        return RTQ_EXIT_NUMERIC;
    default:                       /* RTQ_EIO, RTQ_ENOMEM, anything unknown */
        return RTQ_EXIT_IO;
    }
}

/* ------------------------------------------------------------ speed */

int rtq_cli_speed_option(rtq_cli *cli, int c, const char *arg, int zero_ok,
                         double *speed)
{
    if (c != RTQ_OPT_SPEED && c != RTQ_OPT_KMH)
        return 0;
    const char *opt = c == RTQ_OPT_KMH ? "--kmh" : "--speed";
    double v;
    if (rtq_cli_parse_double(cli, opt, arg, &v) != RTQ_SUCCESS)
        return 1;
    if (c == RTQ_OPT_KMH)
        v /= 3.6;                  /* 1 km/h = 1000 m / 3600 s */
    if (zero_ok ? !(v >= 0) : !(v > 0))
        rtq_cli_usage(cli, "option %s: must be %s 0 (got %s)", opt,
                      zero_ok ? ">=" : ">", arg);
    else if (v != 0 && rtq_cli_values_in(cli, opt, arg, RTQ_CLI_SPEED_RANGE, &v, 1) != 0)
        return 1;
    else
        *speed = v;
    return 1;
}

double rtq_cli_speed(rtq_cli *cli, double option, const rtq_header *h,
                     double model_default, enum rtq_speed_source *from)
{
    enum rtq_speed_source src = RTQ_SPEED_NONE;
    double v = NAN;
    if (!isnan(option)) {
        v = option;
        src = RTQ_SPEED_OPTION;
    } else if (h && rtq_header_get(h, "speed")) {
        if (rtq_header_get_double(h, "speed", &v) != RTQ_SUCCESS)
            rtq_cli_fail(cli, RTQ_EXIT_DATA, "#@speed=%s is not a number",
                         rtq_header_get(h, "speed"));
        src = RTQ_SPEED_STREAM;
    } else if (!isnan(model_default)) {
        v = model_default;
        src = RTQ_SPEED_MODEL;
    }
    if (from)
        *from = src;
    return v;
}

/* ------------------------------------------------------------ channels */

/* A writable copy of an option's list, for strtok_r; exits when out of memory. */
static char *list_copy(rtq_cli *cli, const char *list)
{
    size_t len = strlen(list);
    char *buf = malloc(len + 1);
    if (!buf)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    return memcpy(buf, list, len + 1);
}

size_t rtq_cli_channels(rtq_cli *cli, const char *opt, const char *list,
                        enum rtq_channel *ch)
{
    if (strcmp(list, "all") == 0)
        return 0;
    size_t n = 0;
    char *buf = list_copy(cli, list);
    for (char *save, *tok = strtok_r(buf, ",", &save); tok;
         tok = strtok_r(NULL, ",", &save)) {
        enum rtq_channel c;
        int twice = 0;
        if (rtq_channel_parse(tok, &c) != RTQ_SUCCESS) {
            free(buf);
            rtq_cli_fail(cli, RTQ_EXIT_USAGE, "option %s: %s", opt, rtq_error_message());
        }
        for (size_t i = 0; i < n; i++)
            twice |= ch[i] == c;
        if (twice) {
            free(buf);
            rtq_cli_fail(cli, RTQ_EXIT_USAGE, "option %s: %s given twice", opt,
                         rtq_channel_name(c));
        }
        ch[n++] = c;             /* at most RTQ_NCHANNELS: no channel twice */
    }
    free(buf);
    if (n == 0)
        rtq_cli_fail(cli, RTQ_EXIT_USAGE, "option %s: no channel in '%s'", opt, list);
    return n;
}

size_t rtq_cli_columns(rtq_cli *cli, const char *opt, const char *list,
                       const rtq_header *h, size_t *sel)
{
    size_t n = 0, ncols = rtq_header_ncols(h);
    if (!list) {
        for (size_t j = 1; j < ncols; j++)
            sel[n++] = j;
        if (n == 0)
            rtq_cli_fail(cli, RTQ_EXIT_DATA, "input has no column besides %s",
                         ncols ? rtq_header_column(h, 0) : "the axis");
        return n;
    }
    char *buf = list_copy(cli, list);
    for (char *save, *tok = strtok_r(buf, ",", &save); tok;
         tok = strtok_r(NULL, ",", &save)) {
        size_t idx;
        int twice = 0;
        if (rtq_header_require_column(h, tok, &idx) != RTQ_SUCCESS) {
            free(buf);
            rtq_cli_fail(cli, RTQ_EXIT_USAGE, "option %s: %s", opt, rtq_error_message());
        }
        if (idx == 0) {
            free(buf);
            rtq_cli_fail(cli, RTQ_EXIT_USAGE, "option %s: column %s is the axis", opt,
                         rtq_header_column(h, 0));
        }
        for (size_t i = 0; i < n; i++)
            twice |= sel[i] == idx;
        if (twice) {
            free(buf);
            rtq_cli_fail(cli, RTQ_EXIT_USAGE, "option %s: column %s given twice", opt,
                         rtq_header_column(h, idx));
        }
        sel[n++] = idx;          /* at most ncols - 1: no column twice, not the axis */
    }
    free(buf);
    if (n == 0)
        rtq_cli_fail(cli, RTQ_EXIT_USAGE, "option %s: no columns in '%s'", opt, list);
    return n;
}

/* ------------------------------------------------------------ model */

const char *rtq_cli_model_arg(rtq_cli *cli, const char *given, const char *opt,
                              int argc, char **argv)
{
    int operands = argc - optind;
    if (given && operands > 0) {
        rtq_cli_usage(cli, "give the model once: %s %s or MODEL '%s'", opt, given,
                      argv[optind]);
        return NULL;
    }
    if (given)
        return given;
    if (operands != 1) {
        rtq_cli_usage(cli, operands < 1 ? "missing MODEL (or %s NAME|FILE)"
                                        : "only one MODEL may be given (%s)", opt);
        return NULL;
    }
    return argv[optind];
}

/* ------------------------------------------------------------ headers */

rtq_header *rtq_cli_header_new(rtq_cli *cli)
{
    rtq_header *h;
    int status = rtq_header_alloc(&h);
    if (status != RTQ_SUCCESS)
        rtq_cli_fail_status(cli, status);
    return h;
}

rtq_header *rtq_cli_header_copy(rtq_cli *cli, const rtq_header *h)
{
    rtq_header *c;
    int status = rtq_header_copy(h, &c);
    if (status != RTQ_SUCCESS)
        rtq_cli_fail_status(cli, status);
    return c;
}

void rtq_cli_header_setf(rtq_cli *cli, rtq_header *h, const char *key, const char *fmt, ...)
{
    char v[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(v, sizeof v, fmt, ap);
    va_end(ap);
    rtq_cli_check(cli, rtq_header_set(h, key, v));
}

void rtq_cli_check(rtq_cli *cli, int status)
{
    if (status != RTQ_SUCCESS)
        rtq_cli_fail_status(cli, status);
}

/* ------------------------------------------------------------ streams */

rtq_reader *rtq_cli_open_input(rtq_cli *cli, const char *path)
{
    if (cli->nreaders >= MAX_READERS) {
        rtq_cli_usage(cli, "too many input streams (at most %d)", MAX_READERS);
        rtq_cli_usage_done(cli);
    }
    rtq_reader *r = NULL;
    int status;
    if (!path || strcmp(path, "-") == 0)
        status = rtq_reader_open(stdin, "stdin", &r);
    else
        status = rtq_reader_open_path(path, &r);
    if (status != RTQ_SUCCESS)
        rtq_cli_fail_status(cli, status);
    cli->readers[cli->nreaders++] = r;
    return r;
}

/* Keep what the NaN check of rtq_cli_write needs of the output header. */
static void note_output(rtq_cli *cli, const rtq_header *h)
{
    const char *kind = rtq_header_kind(h);
    size_t n = rtq_header_ncols(h);
    cli->nan_check = !cli->nan_ok && (!kind || strcmp(kind, "table") != 0);
    cli->out_columns = calloc(n ? n : 1, sizeof *cli->out_columns);
    if (!cli->out_columns)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    cli->out_ncols = n;
    for (size_t j = 0; j < n; j++)
        if (!(cli->out_columns[j] = strdup(rtq_header_column(h, j))))
            rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
}

rtq_writer *rtq_cli_open_output(rtq_cli *cli, const rtq_header *h)
{
    if (cli->writer)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "output opened twice (internal error)");
    note_output(cli, h);
    rtq_header *copy = rtq_cli_header_copy(cli, h);
    int status = rtq_header_add_history(copy, cli->history ? cli->history : cli->name);
    if (status == RTQ_SUCCESS)
        status = rtq_output_open(cli->output, &cli->out);
    enum rtq_encoding enc = cli->export_encoding ? (enum rtq_encoding)cli->export_encoding
                            : cli->binary ? RTQ_BINARY : RTQ_TEXT;
    if (status == RTQ_SUCCESS)
        status = rtq_writer_open(rtq_output_file(cli->out),
                                 rtq_output_name(cli->out), copy, enc, &cli->writer);
    rtq_header_free(copy);
    if (status != RTQ_SUCCESS) {
        cli->writer = NULL;
        rtq_cli_fail_status(cli, status);
    }
    return cli->writer;
}

/* A NaN that no input gap explains came from the computation. */
static void check_nan(rtq_cli *cli, const double *rows, size_t nrows)
{
    size_t nc = cli->out_ncols;
    if (!cli->nan_check || cli->input_nan || nc == 0 || !rtq_any_nan(rows, nrows * nc))
        return;
    for (size_t i = 0; i < nrows; i++)
        for (size_t j = 0; j < nc; j++)
            if (isnan(rows[i * nc + j]))
                rtq_cli_fail(cli, RTQ_EXIT_NUMERIC, "NaN from finite input in column %s, "
                             "row %zu: numerical overflow (%s)", cli->out_columns[j],
                             cli->out_rows + i + 1, rtq_output_name(cli->out));
}

void rtq_cli_write(rtq_cli *cli, const double *rows, size_t nrows)
{
    check_nan(cli, rows, nrows);
    int status = rtq_writer_write(cli->writer, rows, nrows);
    if (status != RTQ_SUCCESS)
        rtq_cli_fail_status(cli, status);
    cli->out_rows += nrows;
}

size_t rtq_cli_read(rtq_cli *cli, rtq_reader *r, double *rows, size_t max)
{
    size_t n = 0;
    while (n < max) {
        size_t got;
        int status = rtq_reader_read(r, rows + n * rtq_reader_ncols(r), max - n, &got);
        if (status != RTQ_SUCCESS)
            rtq_cli_fail_status(cli, status);
        if (got == 0)
            break;
        n += got;
    }
    if (!cli->input_nan)
        cli->input_nan = rtq_any_nan(rows, n * rtq_reader_ncols(r));
    return n;
}

/* Blocks of this many rows, doubling the buffer: amortised O(n) copies. */
#define READ_ALL_BLOCK 4096

double *rtq_cli_grow_values(rtq_cli *cli, double *old, size_t n, size_t cap)
{
    double *p = rtq_alloc_large(cap * sizeof *old);
    if (!p)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory (%zu values)", cap);
    if (old)
        memcpy(p, old, n * sizeof *old);
    free(old);
    return p;
}

size_t rtq_cli_rows_hint(const char *path, const rtq_reader *in, size_t ncols, size_t block)
{
    struct stat st;
    size_t start = (size_t)1 << 18;
    if (!path || strcmp(path, "-") == 0 || !rtq_reader_is_binary(in) ||
        stat(path, &st) != 0 || !S_ISREG(st.st_mode))
        return start;
    size_t rows = (size_t)st.st_size / (8 * ncols) + block;
    return rows > start ? rows : start;
}

double *rtq_cli_read_all(rtq_cli *cli, rtq_reader *r, size_t *nrows,
                         int (*check)(void *ctx, const double *rows, size_t n,
                                      size_t ncols),
                         void *ctx)
{
    size_t nc = rtq_reader_ncols(r), cap = 0, n = 0;
    double *all = NULL;
    for (;;) {
        if (n + READ_ALL_BLOCK > cap) {
            size_t want = cap ? 2 * cap : 4 * READ_ALL_BLOCK;
            double *p = want > SIZE_MAX / sizeof *p / nc ? NULL
                        : realloc(all, want * nc * sizeof *p);
            if (!p) {
                free(all);
                rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory reading %s (%zu rows)",
                             rtq_reader_name(r), n);
            }
            all = p;
            cap = want;
        }
        size_t got = rtq_cli_read(cli, r, all + n * nc, READ_ALL_BLOCK);
        if (got == 0)
            break;
        if (check) {
            int status = check(ctx, all + n * nc, got, nc);
            if (status != RTQ_SUCCESS)
                rtq_cli_fail_status(cli, status);
        }
        n += got;
    }
    if (n == 0) {
        free(all);
        all = NULL;
    }
    *nrows = n;
    return all;
}

int rtq_cli_finish(rtq_cli *cli)
{
    end_progress_line();
    if (cli->writer) {
        int status = rtq_writer_close(cli->writer);
        cli->writer = NULL;
        if (status != RTQ_SUCCESS)
            rtq_cli_fail_status(cli, RTQ_EIO);
    }
    if (cli->out) {
        rtq_output *out = cli->out;
        cli->out = NULL;              /* commit frees it, even on failure */
        if (rtq_output_commit(out) != RTQ_SUCCESS)
            rtq_cli_fail_status(cli, RTQ_EIO);
    }
    release(cli);
    return RTQ_EXIT_OK;
}

int rtq_cli_finish_check(rtq_cli *cli, int exceeded)
{
    rtq_cli_finish(cli);
    return exceeded ? RTQ_EXIT_LIMIT : RTQ_EXIT_OK;
}

_Noreturn void rtq_cli_list(rtq_cli *cli, const char *area,
                            int (*describe)(const char *name, const char *path,
                                            void *ctx),
                            void *ctx)
{
    if (cli->output || cli->binary)
        rtq_cli_usage(cli, "--list prints plain text to stdout (no -o, --binary)");
    rtq_cli_usage_done(cli);
    int status = rtq_data_list(area, describe, ctx);
    if (status != RTQ_SUCCESS)
        rtq_cli_fail_status(cli, status);
    if (fflush(stdout) != 0 || ferror(stdout))
        rtq_cli_fail(cli, RTQ_EXIT_IO, "cannot write the list (stdout): %s", strerror(errno));
    exit(rtq_cli_finish(cli));
}

/* ------------------------------------------------------------ mapped input */

const unsigned char *rtq_cli_map_file(const char *path, size_t *bytes)
{
    *bytes = 0;
    int fd = path ? open(path, O_RDONLY) : -1;
    struct stat st;
    void *m = MAP_FAILED;
    if (fd < 0)
        return NULL;
    if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0)
        m = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    close(fd);              /* the mapping keeps the file */
    if (m == MAP_FAILED)
        return NULL;
    *bytes = (size_t)st.st_size;
    return m;
}

void rtq_cli_unmap(const unsigned char *map, size_t bytes)
{
    if (map)
        munmap((void *)(uintptr_t)map, bytes);
}

int rtq_cli_binary_file(const char *path, const rtq_reader *r)
{
    const uint16_t one = 1;
    unsigned char host_le = 0;
    memcpy(&host_le, &one, 1);
    const char *enc = rtq_header_get(rtq_reader_header(r), "encoding");
    struct stat st;
    return path && strcmp(path, "-") != 0 && rtq_reader_is_binary(r) && host_le && enc
           && strcmp(enc, "f64le") == 0 && stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

const unsigned char *rtq_cli_map_binary(const char *path, const rtq_reader *r,
                                        size_t *bytes)
{
    *bytes = 0;
    return rtq_cli_binary_file(path, r) ? rtq_cli_map_file(path, bytes) : NULL;
}

const unsigned char *rtq_cli_mapped_rows(rtq_cli *cli, const unsigned char *map,
                                         size_t bytes, size_t nrows, size_t ncols)
{
    size_t need = nrows * ncols * sizeof(double);
    if (need > bytes)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "the input changed while it was read");
    return map + (bytes - need);
}

static sigjmp_buf mapped_jump;
static volatile sig_atomic_t mapped_guarded;

/* A SIGBUS inside rtq_cli_mapped_call goes back to it; any other one is
 * what it would have been (the default action). */
static void on_sigbus(int sig)
{
    if (mapped_guarded)
        siglongjmp(mapped_jump, 1);
    signal(sig, SIG_DFL);
    raise(sig);
}

int rtq_cli_mapped_call(int (*fn)(void *ctx), void *ctx)
{
    static struct sigaction old;    /* static: the same after the jump */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigbus;
    sigemptyset(&sa.sa_mask);
    if (sigaction(SIGBUS, &sa, &old) != 0)
        return fn(ctx);             /* no guard to be had: as without one */
    if (sigsetjmp(mapped_jump, 1)) {
        mapped_guarded = 0;
        sigaction(SIGBUS, &old, NULL);
        return rtq_error(RTQ_EIO, "a mapped input file became shorter while it was read "
                         "(truncated by another program?)");
    }
    mapped_guarded = 1;
    int st = fn(ctx);
    mapped_guarded = 0;
    sigaction(SIGBUS, &old, NULL);
    return st;
}
