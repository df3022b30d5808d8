/* rtq-filter.c — Butterworth and brick-wall filters, sliding mean/RMS,
 * resampling, space to time at a speed and back. */
/* Option ranges (docs/cli.md, "Option ranges"): lengths up to 10 000 km
 * (or s); cut-offs any positive number (a filter's design does not grow
 * with them; one past Nyquist is refused when the spacing is known). */
#define LENGTH_RANGE "(0, 1e7]"
#define STEP_RANGE "(0, 1e12]"
#define CUTOFF_RANGE "(0, inf)"

static const char doc[] =
"rtq-filter - band-pass/low-pass/high-pass, sliding mean/RMS, resampling, space to time at a speed\n"
"\n"
"Usage: rtq-filter [options] [FILE]\n"
"\n"
"  Filters every column but x of a signal stream (FILE, or stdin when FILE is\n"
"  absent or \"-\"). Cut-offs are given in the natural unit of the signal:\n"
"  wavelengths in m for space signals (#@domain=space), frequencies in Hz for\n"
"  time signals (#@domain=time). Low and high refer to frequency (wavenumber):\n"
"  for space signals --lowpass 3 passes wavelengths LONGER than 3 m.\n"
"\n"
"Butterworth filters (one per run):\n"
"      --lowpass C      low-pass, cut-off C (m: passes wavelengths > C; Hz);\n"
"                       every cut-off in " CUTOFF_RANGE "\n"
"      --highpass C     high-pass, cut-off C (m: passes wavelengths < C; Hz)\n"
"      --band A:B       band-pass between A < B (m: wavelengths A to B; Hz)\n"
"      --order N        prototype order, 1..20 (default 4); a band-pass has 2N\n"
"                       poles, as scipy.signal.butter(N, [..], 'bandpass')\n"
"      --zero-phase     forward-backward filtering (scipy sosfiltfilt, odd\n"
"                       padding); the magnitude is squared: -6.02 dB at the\n"
"                       cut-off instead of -3.01 dB; holds the stream in memory\n"
"                       Default: causal filtering from rest (scipy sosfilt),\n"
"                       streamed, -3.01 dB at the cut-off.\n"
"      --brickwall A:B  FFT band-pass over the whole record (in memory): DFT\n"
"                       bins outside [A, B] are zeroed; either bound may be\n"
"                       left out (\"3:\" for space keeps all wavelengths >= 3 m)\n"
"\n"
"Sliding windows (centred, full windows only):\n"
"      --mean L         sliding mean over a window of length L (m or s), L in\n"
"                       " LENGTH_RANGE " and at most the record's length\n"
"      --rms L          sliding RMS over a window of length L\n"
"      --step S         output step (default: the input spacing), in " STEP_RANGE "\n"
"                       and >= dx/1000; UIC 518's 2 m mean every 0.5 m is\n"
"                       --mean 2 --step 0.5\n"
"\n"
"Resampling and domain:\n"
"      --resample D     linear interpolation onto x = k*D (whole multiples of\n"
"                       D) from the first to the last x; x may be non-uniform;\n"
"                       D in " STEP_RANGE " and >= 1e-6 of each input step\n"
"      --to-time        space to time at the speed: t = x/v, dt = dx/v\n"
"      --to-space       time to space: x = v t (speed from --speed or #@speed)\n"
"      --speed V        speed in m/s (> 0); default #@speed of the input\n"
"      --kmh V          the same in km/h\n"
"\n"
"  -o, --output FILE    write to FILE (atomically) instead of stdout\n"
"      --binary         write the binary encoding (f64le)\n"
"  -q, --quiet          no warnings\n"
"  -v, --verbose        report rows read and written\n"
"  -h, --help           print this help and exit\n"
"      --version        print the version and exit\n"
"\n"
"Notes:\n"
"  Steps run in this order in one call: Butterworth or brick-wall filter,\n"
"  sliding window, resampling, domain change; chain calls for other orders.\n"
"  Filters and sliding windows need uniform x (#@dx or #@dt, else the first\n"
"  two rows; tolerance 1e-6 dx) and a signal without NaN for the Butterworth\n"
"  and brick-wall filters. The sliding mean is the mean of the linear\n"
"  interpolant of the samples over the window (trapezoid rule); a NaN in a\n"
"  window gives NaN. Windows are centred at x0 + L/2 + k*step. Resampling to a\n"
"  coarser spacing without a low-pass below the new Nyquist warns about\n"
"  aliasing. The header gets #@filter= with each step applied, appended to\n"
"  any earlier value with '; ', and the new #@dx/#@dt. Derivations and\n"
"  definitions: docs/filters.md.\n"
"\n"
"Examples:\n"
"  rtq-irr --psd ore-b176-high --length 2000 -o irr.rtq\n"
"  rtq-filter --band 3:25 --zero-phase irr.rtq     # the D1 band (EN 13848)\n"
"  rtq-filter --mean 2 --step 0.5 irr.rtq          # a 2 m sliding mean (UIC 518)\n"
"  rtq-filter --to-time --speed 55.56 irr.rtq | rtq-filter --lowpass 20\n"
"\n"
"Exit status:\n"
"  0 ok; 2 usage error (also a cut-off beyond Nyquist, order < 1, no speed,\n"
"  a window longer than the record); 3 bad input data (non-uniform x, NaN\n"
"  into a filter, wrong domain); 4 numerical failure (NaN or inf from finite\n"
"  input: overflow); 5 I/O.\n";

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_cli.h"
#include "rtq_domain.h"
#include "rtq_error.h"
#include "rtq_filter.h"
#include "rtq_number.h"
#include "rtq_sliding.h"
#include "rtq_stream.h"

enum {
    OPT_LOWPASS = 0x2000, OPT_HIGHPASS, OPT_BAND, OPT_ORDER, OPT_ZERO_PHASE,
    OPT_BRICKWALL, OPT_MEAN, OPT_RMS, OPT_STEP, OPT_RESAMPLE, OPT_TO_TIME,
    OPT_TO_SPACE
};

static const struct option options[] = {
    RTQ_CLI_LONG_OPTIONS,
    {"lowpass", required_argument, 0, OPT_LOWPASS},
    {"highpass", required_argument, 0, OPT_HIGHPASS},
    {"band", required_argument, 0, OPT_BAND},
    {"order", required_argument, 0, OPT_ORDER},
    {"zero-phase", no_argument, 0, OPT_ZERO_PHASE},
    {"brickwall", required_argument, 0, OPT_BRICKWALL},
    {"mean", required_argument, 0, OPT_MEAN},
    {"rms", required_argument, 0, OPT_RMS},
    {"step", required_argument, 0, OPT_STEP},
    {"resample", required_argument, 0, OPT_RESAMPLE},
    {"to-time", no_argument, 0, OPT_TO_TIME},
    {"to-space", no_argument, 0, OPT_TO_SPACE},
    RTQ_CLI_SPEED_OPTIONS,
    {0, 0, 0, 0}
};

#define BLOCK_ROWS 4096

enum selective { SEL_NONE, SEL_LOW, SEL_HIGH, SEL_BAND, SEL_BRICK };

typedef struct {
    enum selective sel;
    const char *sel_opt;       /* the option that chose it */
    int nsel;
    double lo, hi;             /* user units; has_* for --brickwall bounds */
    int has_lo, has_hi;
    long order;
    int has_order, zero_phase;
    int sliding;               /* 0 none, 1 mean, 2 rms */
    int nsliding;
    double length, step;
    int has_step;
    double resample;
    int to_time, to_space;
    double speed;              /* --speed/--kmh, m/s; NaN: not given */
    int has_speed;
} filter_options;

/* State of one run: the pipeline after the frequency-selective filter. */
typedef struct {
    rtq_cli *cli;
    filter_options *o;
    const rtq_header *out_header;
    size_t ncols;
    int space;                 /* input domain space (else time) */
    double spacing;            /* input dx or dt, 0 if unknown */
    double speed;              /* for --to-time/--to-space */
    rtq_filter *iir;
    rtq_filter_state **state;  /* causal: one per column */
    double brick_f1, brick_f2; /* normalised */
    rtq_sliding *slide;
    rtq_resample *resamp;
    double *scratch;           /* rows for the domain change */
    size_t scratch_cap;
    double spacing_hint;       /* first difference of x, for the aliasing warning */
    size_t rows_in, rows_out;
} run;

/* ------------------------------------------------------------ options */

/* "A:B" with both bounds (need_both) or either one. */
static void parse_pair(rtq_cli *cli, const char *opt, const char *arg, int need_both,
                       filter_options *o)
{
    const char *colon = strchr(arg, ':');
    char lo[64] = "", hi[64] = "";
    size_t nlo = colon ? (size_t)(colon - arg) : 0, nhi = colon ? strlen(colon + 1) : 0;
    if (!colon || strchr(colon + 1, ':') || nlo >= sizeof lo || nhi >= sizeof hi ||
        (need_both && (!nlo || !nhi)) || (!nlo && !nhi)) {
        rtq_cli_usage(cli, "option %s: '%s' is not A:B", opt, arg);
        return;
    }
    memcpy(lo, arg, nlo);
    memcpy(hi, colon + 1, nhi + 1);
    o->has_lo = nlo && rtq_cli_parse_double(cli, opt, lo, &o->lo) == 0;
    o->has_hi = nhi && rtq_cli_parse_in(cli, opt, hi, CUTOFF_RANGE, &o->hi) == 0;
    if ((o->has_lo && o->lo <= 0 && need_both) || (o->has_lo && o->lo < 0) ||
        (o->has_hi && o->hi <= 0))
        rtq_cli_usage(cli, "option %s: bounds must be > 0 in '%s'", opt, arg);
    else if (o->has_lo && o->has_hi && o->lo >= o->hi)
        rtq_cli_usage(cli, "option %s: need A < B in '%s'", opt, arg);
}

static void set_selective(rtq_cli *cli, filter_options *o, enum selective s,
                          const char *opt, const char *arg)
{
    o->sel = s;
    o->sel_opt = opt;
    o->nsel++;
    if (s == SEL_BAND || s == SEL_BRICK) {
        parse_pair(cli, opt, arg, s == SEL_BAND, o);
        return;
    }
    o->has_lo = rtq_cli_parse_double(cli, opt, arg, &o->lo) == 0;
    if (o->has_lo && !(o->lo > 0))
        rtq_cli_usage(cli, "option %s: cut-off must be > 0", opt);
}

static void check_options(rtq_cli *cli, filter_options *o)
{
    if (o->nsel > 1)
        rtq_cli_usage(cli, "give one of --lowpass, --highpass, --band, --brickwall "
                      "(chain rtq-filter calls for more)");
    int butter = o->sel == SEL_LOW || o->sel == SEL_HIGH || o->sel == SEL_BAND;
    if (o->has_order && (o->order < 1 || o->order > 20))
        rtq_cli_usage(cli, "option --order: %ld is not in 1..20", o->order);
    if ((o->has_order || o->zero_phase) && !butter)
        rtq_cli_usage(cli, "--order and --zero-phase need --lowpass, --highpass or --band");
    if (o->nsliding > 1)
        rtq_cli_usage(cli, "give one of --mean and --rms");
    if (o->has_step && !o->sliding)
        rtq_cli_usage(cli, "--step needs --mean or --rms");
    if (o->to_time && o->to_space)
        rtq_cli_usage(cli, "give one of --to-time and --to-space");
    if (o->has_speed && !o->to_time && !o->to_space)
        rtq_cli_usage(cli, "--speed needs --to-time or --to-space");
    if (o->sel == SEL_NONE && !o->sliding && o->resample == 0 && !o->to_time &&
        !o->to_space)
        rtq_cli_usage(cli, "nothing to do: give a filter, --mean, --rms, --resample, "
                      "--to-time or --to-space");
}

static void parse_options(rtq_cli *cli, int argc, char **argv, filter_options *o)
{
    int c;
    o->order = 4;
    o->speed = NAN;
    while ((c = rtq_cli_getopt(cli, argc, argv, RTQ_CLI_SHORT, options)) != -1) {
        switch (c) {
        case OPT_LOWPASS: set_selective(cli, o, SEL_LOW, "--lowpass", optarg); break;
        case OPT_HIGHPASS: set_selective(cli, o, SEL_HIGH, "--highpass", optarg); break;
        case OPT_BAND: set_selective(cli, o, SEL_BAND, "--band", optarg); break;
        case OPT_BRICKWALL: set_selective(cli, o, SEL_BRICK, "--brickwall", optarg); break;
        case OPT_ORDER:
            o->has_order = 1;
            rtq_cli_parse_long(cli, "--order", optarg, &o->order);
            break;
        case OPT_ZERO_PHASE: o->zero_phase = 1; break;
        case OPT_MEAN: o->sliding = 1, o->nsliding++;
            rtq_cli_parse_in(cli, "--mean", optarg, LENGTH_RANGE, &o->length); break;
        case OPT_RMS: o->sliding = 2, o->nsliding++;
            rtq_cli_parse_in(cli, "--rms", optarg, LENGTH_RANGE, &o->length); break;
        case OPT_STEP: o->has_step = 1;
            rtq_cli_parse_in(cli, "--step", optarg, STEP_RANGE, &o->step); break;
        case OPT_RESAMPLE:
            rtq_cli_parse_in(cli, "--resample", optarg, STEP_RANGE, &o->resample); break;
        case OPT_TO_TIME: o->to_time = 1; break;
        case OPT_TO_SPACE: o->to_space = 1; break;
        case RTQ_OPT_SPEED:
        case RTQ_OPT_KMH: o->has_speed = 1; rtq_cli_speed_option(cli, c, optarg, 0, &o->speed); break;
        default:
            if (!rtq_cli_common(cli, c, optarg))
                rtq_cli_usage(cli, "unknown option or missing argument");
        }
    }
    if (argc - optind > 1)
        rtq_cli_usage(cli, "at most one input stream");
    check_options(cli, o);
}

/* ------------------------------------------------------------ header */

/* Domain of the input: #@domain, else the unit of column 0. */
static int input_is_space(rtq_cli *cli, const rtq_reader *in)
{
    const rtq_header *h = rtq_reader_header(in);
    const char *kind = rtq_header_kind(h), *dom = rtq_header_domain(h);
    if (kind && strcmp(kind, "signal") != 0)
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "rtq-filter needs a signal, not kind=%s (%s)",
                     kind, rtq_reader_name(in));
    if (!dom) {
        const char *u = rtq_header_unit(h, 0);
        dom = strcmp(u, "m") == 0 ? "space" : strcmp(u, "s") == 0 ? "time" : "";
    }
    if (strcmp(dom, "space") != 0 && strcmp(dom, "time") != 0)
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "rtq-filter needs #@domain=space or time "
                     "(%s)", rtq_reader_name(in));
    return strcmp(dom, "space") == 0;
}

/* Append one description to #@filter, "; "-separated. */
static void add_filter_note(rtq_cli *cli, rtq_header *h, const char *note)
{
    const char *old = rtq_header_get(h, "filter");
    size_t n = (old ? strlen(old) + 2 : 0) + strlen(note) + 1;
    char *v = malloc(n);
    if (!v)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    snprintf(v, n, "%s%s%s", old ? old : "", old ? "; " : "", note);
    rtq_cli_check(cli, rtq_header_set(h, "filter", v));
    free(v);
}

static const char *fmt(double v, char *buf)
{
    rtq_number_format(v, buf);
    return buf;
}

static void describe(rtq_cli *cli, const filter_options *o, int space, rtq_header *h)
{
    char note[256], a[RTQ_NUMBER_BUFSIZE], b[RTQ_NUMBER_BUFSIZE];
    const char *unit = space ? "m" : "Hz", *xu = space ? "m" : "s";
    static const char *const names[] = {"", "lowpass", "highpass", "bandpass"};
    if (o->sel == SEL_LOW || o->sel == SEL_HIGH) {
        snprintf(note, sizeof note, "butterworth %s order %ld %s %s %s", names[o->sel],
                 o->order, fmt(o->lo, a), unit, o->zero_phase ? "zero-phase" : "causal");
        add_filter_note(cli, h, note);
    } else if (o->sel == SEL_BAND) {
        snprintf(note, sizeof note, "butterworth bandpass order %ld %s:%s %s %s",
                 o->order, fmt(o->lo, a), fmt(o->hi, b), unit,
                 o->zero_phase ? "zero-phase" : "causal");
        add_filter_note(cli, h, note);
    } else if (o->sel == SEL_BRICK) {
        snprintf(note, sizeof note, "brickwall %s:%s %s", o->has_lo ? fmt(o->lo, a) : "",
                 o->has_hi ? fmt(o->hi, b) : "", unit);
        add_filter_note(cli, h, note);
    }
    if (o->sliding) {
        snprintf(note, sizeof note, "sliding-%s %s %s step %s %s",
                 o->sliding == 1 ? "mean" : "rms", fmt(o->length, a), xu,
                 fmt(o->step, b), xu);
        add_filter_note(cli, h, note);
    }
    if (o->resample > 0) {
        snprintf(note, sizeof note, "resample %s %s linear", fmt(o->resample, a), xu);
        add_filter_note(cli, h, note);
    }
}


static enum rtq_domain target_domain(const filter_options *o)
{
    return o->to_time ? RTQ_DOMAIN_TIME : RTQ_DOMAIN_SPACE;
}

/* Output header: #@filter notes, the new spacing and the domain change. */
static rtq_header *output_header(run *r, const rtq_header *in)
{
    rtq_cli *cli = r->cli;
    const filter_options *o = r->o;
    rtq_header *h = rtq_cli_header_copy(cli, in);
    rtq_header_remove(h, "encoding");
    describe(cli, o, r->space, h);
    double sp = o->resample > 0 ? o->resample : o->sliding ? o->step : r->spacing;
    const char *key = r->space ? "dx" : "dt";
    if (sp > 0)
        rtq_cli_check(cli, rtq_header_set_double(h, key, sp));
    if (o->to_time || o->to_space)
        rtq_cli_check(cli, rtq_domain_convert_header(h, target_domain(o), r->speed));
    rtq_cli_check(cli, rtq_header_validate(h));
    return h;
}

/* ------------------------------------------------------------ set-up */

/* Normalised frequency (cycles per sample) of a cut-off in user units. */
static double normalised(const run *r, double value)
{
    return r->space ? r->spacing / value : value * r->spacing;
}

static _Noreturn void fail_nyquist(run *r, const char *opt, double value)
{
    if (r->space)
        rtq_cli_fail(r->cli, RTQ_EXIT_USAGE, "cut-off wavelength %g m is not longer "
                     "than 2*dx = %g m, the Nyquist limit (option %s)", value,
                     2.0 * r->spacing, opt);
    rtq_cli_fail(r->cli, RTQ_EXIT_USAGE, "cut-off %g Hz is not below the Nyquist "
                 "frequency 1/(2 dt) = %g Hz (option %s)", value, 0.5 / r->spacing, opt);
}

static void design_butter(run *r)
{
    const filter_options *o = r->o;
    double f1, f2 = 0;
    enum rtq_filter_type type = o->sel == SEL_LOW ? RTQ_FILTER_LOWPASS
                              : o->sel == SEL_HIGH ? RTQ_FILTER_HIGHPASS
                                                   : RTQ_FILTER_BANDPASS;
    if (type == RTQ_FILTER_BANDPASS) {
        f1 = normalised(r, r->space ? o->hi : o->lo);
        f2 = normalised(r, r->space ? o->lo : o->hi);
        if (!(f2 < 0.5))
            fail_nyquist(r, o->sel_opt, r->space ? o->lo : o->hi);
    } else {
        f1 = normalised(r, o->lo);
        if (!(f1 < 0.5))
            fail_nyquist(r, o->sel_opt, o->lo);
    }
    rtq_cli_check(r->cli, rtq_filter_butter(type, (int)o->order, f1, f2, &r->iir));
    if (o->zero_phase)
        return;
    r->state = calloc(r->ncols, sizeof *r->state);
    if (!r->state)
        rtq_cli_fail(r->cli, RTQ_EXIT_IO, "out of memory");
    for (size_t j = 1; j < r->ncols; j++)
        rtq_cli_check(r->cli, rtq_filter_state_alloc(r->iir, &r->state[j]));
}

static void design_brickwall(run *r)
{
    const filter_options *o = r->o;
    if (r->space) {     /* wavelengths A:B -> wavenumbers 1/B : 1/A */
        r->brick_f1 = o->has_hi ? normalised(r, o->hi) : 0.0;
        r->brick_f2 = o->has_lo && o->lo > 0 ? normalised(r, o->lo) : 1.0;
    } else {
        r->brick_f1 = o->has_lo ? normalised(r, o->lo) : 0.0;
        r->brick_f2 = o->has_hi ? normalised(r, o->hi) : 1.0;
    }
    if (!(r->brick_f1 < 0.5))
        fail_nyquist(r, "--brickwall", r->space ? o->hi : o->lo);
}

/* Upper pass frequency (cycles per unit of x) of the selective filter. */
static double upper_pass(const run *r)
{
    const filter_options *o = r->o;
    switch (o->sel) {
    case SEL_LOW: return r->space ? 1.0 / o->lo : o->lo;
    case SEL_BAND: return r->space ? 1.0 / o->lo : o->hi;
    case SEL_BRICK: return r->brick_f2 / r->spacing;
    default: return INFINITY;
    }
}

static void warn_aliasing(const run *r)
{
    const filter_options *o = r->o;
    double in = o->sliding ? o->step : r->spacing_hint;
    if (!(in > 0) || o->resample <= in * (1 + 1e-9))
        return;
    double nyq = 0.5 / o->resample;
    if (upper_pass(r) <= nyq * (1 + 1e-9))
        return;
    if (r->space)
        rtq_cli_warn(r->cli, "resampling from dx %g m to %g m without a low-pass: "
                     "wavelengths shorter than %g m alias (add --lowpass %g)",
                     in, o->resample, 2 * o->resample, 2 * o->resample);
    else
        rtq_cli_warn(r->cli, "resampling from dt %g s to %g s without a low-pass: "
                     "frequencies above %g Hz alias (add --lowpass %g)",
                     in, o->resample, nyq, nyq);
}

static void find_speed(run *r, const rtq_reader *in)
{
    const filter_options *o = r->o;
    if (!o->to_time && !o->to_space)
        return;
    if (o->to_time != r->space)
        rtq_cli_fail(r->cli, RTQ_EXIT_DATA, "%s needs a %s signal (%s)",
                     o->to_time ? "--to-time" : "--to-space",
                     o->to_time ? "space" : "time", rtq_reader_name(in));
    r->speed = rtq_cli_speed(r->cli, o->speed, rtq_reader_header(in), NAN, NULL);
    if (!(r->speed > 0))
        rtq_cli_fail(r->cli, RTQ_EXIT_USAGE, "%s needs --speed or #@speed > 0 in the "
                     "input (%s)", o->to_time ? "--to-time" : "--to-space",
                     rtq_reader_name(in));
}

static void setup(run *r, const rtq_reader *in)
{
    filter_options *o = r->o;
    if (o->sel == SEL_LOW || o->sel == SEL_HIGH || o->sel == SEL_BAND)
        design_butter(r);
    else if (o->sel == SEL_BRICK)
        design_brickwall(r);
    if (o->sliding) {
        if (!o->has_step)
            o->step = r->spacing;
        if (o->length < r->spacing * (1 - 1e-9))
            rtq_cli_fail(r->cli, RTQ_EXIT_USAGE, "window %g is shorter than the "
                         "spacing %g (option %s)", o->length, r->spacing,
                         o->sliding == 1 ? "--mean" : "--rms");
        rtq_cli_check(r->cli, rtq_sliding_alloc(o->sliding == 1 ? RTQ_SLIDING_MEAN
                    : RTQ_SLIDING_RMS, r->ncols, o->length, o->step, r->spacing,
                    &r->slide));
    }
    if (o->resample > 0) {
        rtq_cli_check(r->cli, rtq_resample_alloc(r->ncols, o->resample, &r->resamp));
        warn_aliasing(r);
    }
    find_speed(r, in);
}

/* ------------------------------------------------------------ processing */

/* Filters cannot cross gaps: a NaN is an error naming column and x. The
 * rows are scanned only once rtq_cli_read has seen a NaN in the input (its
 * vector scan of every block); then this names the first one. */
static void check_gaps(run *r, const rtq_reader *in, const double *rows, size_t n)
{
    if (!r->cli->input_nan)
        return;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 1; j < r->ncols; j++)
            if (isnan(rows[i * r->ncols + j]))
                rtq_cli_fail(r->cli, RTQ_EXIT_DATA, "NaN (gap) in column %s at x = %.17g:"
                             " Butterworth and brick-wall filters cannot cross gaps (%s)",
                             rtq_header_column(rtq_reader_header(in), j),
                             rows[i * r->ncols], rtq_reader_name(in));
}

static double *scratch(run *r, size_t n)
{
    if (n > r->scratch_cap) {
        free(r->scratch);
        r->scratch_cap = n;
        r->scratch = malloc(n * sizeof *r->scratch);
        if (!r->scratch)
            rtq_cli_fail(r->cli, RTQ_EXIT_IO, "out of memory");
    }
    return r->scratch;
}

/* The steps after the selective filter, then the writer. */
static void downstream(run *r, const double *rows, size_t n)
{
    const filter_options *o = r->o;
    if (r->slide)
        rtq_cli_check(r->cli, rtq_sliding_push(r->slide, rows, n, &rows, &n));
    if (r->resamp)
        rtq_cli_check(r->cli, rtq_resample_push(r->resamp, rows, n, &rows, &n));
    if (n == 0)
        return;
    if (o->to_time || o->to_space) {
        double *b = scratch(r, n * r->ncols);
        memcpy(b, rows, n * r->ncols * sizeof *b);
        rtq_cli_check(r->cli, rtq_domain_convert_rows(b, n, r->ncols, target_domain(o),
                                                    r->speed));
        rows = b;
    }
    if (!r->cli->writer)
        rtq_cli_open_output(r->cli, r->out_header);
    rtq_cli_write(r->cli, rows, n);
    r->rows_out += n;
}

static void causal(run *r, double *rows, size_t n)
{
    if (!r->iir || r->o->zero_phase)
        return;
    for (size_t j = 1; j < r->ncols; j++)
        rtq_filter_apply(r->iir, r->state[j], rows + j, n, r->ncols);
}

/* Zero-phase and brick-wall filters: the whole record in memory, planar
 * (column after column, so the filters run on contiguous samples). When
 * the input is a binary file (rtq_cli_binary_file), column 0 (x) is not
 * kept: the output rows take it from the grid when every x was on it bit
 * for bit (rtq_filter_grid_x), else from the file, mapped; only the
 * filtered columns are fresh memory (80 MB instead of the rows' 160 MB for 10^7 rows of x, z:
 * first touches of fresh memory, not the filter, were most of the run). */
typedef struct {
    run *r;
    const rtq_filter_grid *g;
    double *cols;              /* column j at cols + (j - first) * cap */
    size_t cap, n, first;      /* first: 1 when x comes from the map */
    const unsigned char *map;  /* the input file mapped when x is off the grid */
    size_t map_bytes;
    double *block;             /* BLOCK_ROWS rows for the output */
} record;

static double *record_column(const record *rec, size_t j)
{
    return rec->cols + (j - rec->first) * rec->cap;
}

/* Room for cap rows: a new buffer, the columns kept so far copied over. */
static void record_grow(record *rec, size_t cap)
{
    size_t kept = rec->r->ncols - rec->first;
    double *cols = rtq_cli_grow_values(rec->r->cli, NULL, 0, kept * cap);
    for (size_t k = 0; rec->cols && k < kept; k++)
        memcpy(cols + k * cap, rec->cols + k * rec->cap, rec->n * sizeof *cols);
    free(rec->cols);
    rec->cols = cols;
    rec->cap = cap;
}

static void record_keep(record *rec, const double *rows, size_t m)
{
    size_t nc = rec->r->ncols;
    if (rec->n + m > rec->cap)
        record_grow(rec, 2 * rec->cap > rec->n + m ? 2 * rec->cap : rec->n + m);
    for (size_t j = rec->first; j < nc; j++) {
        double *c = record_column(rec, j) + rec->n;
        for (size_t i = 0; i < m; i++)
            c[i] = rows[i * nc + j];
    }
    rec->n += m;
}

/* The filtered columns, two at a time where the filter interleaves two
 * recursions (rtq_filter_zero_phase2: the same bits as one at a time). */
static void record_filter(record *rec)
{
    run *r = rec->r;
    size_t n = rec->n;
    for (size_t j = 1; j < r->ncols; j++) {
        double *c = record_column(rec, j);
        int status;
        if (!r->iir)
            status = rtq_filter_brickwall(c, n, 1, r->brick_f1, r->brick_f2);
        else if (j + 1 < r->ncols)
            status = rtq_filter_zero_phase2(r->iir, c, record_column(rec, ++j), n,
                                            rtq_filter_padlen(r->iir));
        else
            status = rtq_filter_zero_phase(r->iir, c, n, 1, rtq_filter_padlen(r->iir));
        rtq_cli_check(r->cli, status);
    }
}

/* The rows again, block by block, x from the map or from column 0. */
static int record_out(void *ctx)
{
    record *rec = ctx;
    run *r = rec->r;
    size_t nc = r->ncols;
    int from_grid = rec->first == 1 && rec->g->exact;
    const unsigned char *x = rec->first == 1 && !from_grid
                             ? rtq_cli_mapped_rows(r->cli, rec->map, rec->map_bytes, rec->n, nc)
                             : NULL;
    for (size_t i0 = 0; i0 < rec->n; i0 += BLOCK_ROWS) {
        size_t m = rec->n - i0 < BLOCK_ROWS ? rec->n - i0 : BLOCK_ROWS;
        double *b = rec->block;
        for (size_t j = rec->first; j < nc; j++) {
            const double *c = record_column(rec, j) + i0;
            for (size_t i = 0; i < m; i++)
                b[i * nc + j] = c[i];
        }
        if (from_grid)
            rtq_filter_grid_fill(rec->g, i0, m, b, nc);
        for (size_t i = 0; x && i < m; i++)
            memcpy(&b[i * nc], x + ((i0 + i) * nc) * sizeof(double), sizeof(double));
        downstream(r, b, m);
    }
    return RTQ_SUCCESS;
}

static void whole_record(run *r, rtq_reader *in, rtq_filter_grid *g,
                         double *block, size_t n, size_t cap, const char *path)
{
    record rec = {.r = r, .g = g, .block = block};
    rec.first = rtq_cli_binary_file(path, in) ? 1 : 0;
    record_grow(&rec, cap);
    while (n > 0) {
        record_keep(&rec, block, n);
        if ((n = rtq_cli_read(r->cli, in, block, BLOCK_ROWS)) > 0) {
            rtq_cli_check(r->cli, rtq_filter_grid_check(g, block, n, r->ncols));
            check_gaps(r, in, block, n);
        }
    }
    r->rows_in = rec.n;
    record_filter(&rec);
    int status;
    if (rec.first == 1 && !g->exact) {          /* x off the grid: from the file */
        rec.map = rtq_cli_map_binary(path, in, &rec.map_bytes);
        if (!rec.map)
            rtq_cli_fail(r->cli, RTQ_EXIT_IO, "cannot map %s again to copy its x column: %s",
                         rtq_reader_name(in), strerror(errno));
        status = rtq_cli_mapped_call(record_out, &rec);
    } else {
        status = record_out(&rec);
    }
    if (status != RTQ_SUCCESS)
        rtq_cli_fail(r->cli, RTQ_EXIT_IO, "%s (%s)", rtq_error_message(), rtq_reader_name(in));
    rtq_cli_unmap(rec.map, rec.map_bytes);
    free(rec.cols);
}

static void streamed(run *r, rtq_reader *in, rtq_filter_grid *g, double *block,
                     size_t n, int uniform)
{
    while (n > 0) {
        if (r->iir)
            check_gaps(r, in, block, n);
        causal(r, block, n);
        downstream(r, block, n);
        r->rows_in += n;
        n = rtq_cli_read(r->cli, in, block, BLOCK_ROWS);
        if (uniform)
            rtq_cli_check(r->cli, rtq_filter_grid_check(g, block, n, r->ncols));
    }
}

static void free_run(run *r)
{
    if (r->state)
        for (size_t j = 1; j < r->ncols; j++)
            rtq_filter_state_free(r->state[j]);
    free(r->state);
    rtq_filter_free(r->iir);
    rtq_sliding_free(r->slide);
    rtq_resample_free(r->resamp);
    free(r->scratch);
}

/* ------------------------------------------------------------ main */

int main(int argc, char **argv)
{
    rtq_cli cli;
    filter_options o = {0};
    rtq_cli_init(&cli, "rtq-filter", doc, argc, argv);
    parse_options(&cli, argc, argv, &o);
    rtq_cli_usage_done(&cli);

    rtq_reader *in = rtq_cli_open_input(&cli, optind < argc ? argv[optind] : NULL);
    const rtq_header *hin = rtq_reader_header(in);
    run r = {.cli = &cli, .o = &o, .ncols = rtq_reader_ncols(in)};
    r.space = input_is_space(&cli, in);
    if (rtq_header_get_double(hin, r.space ? "dx" : "dt", &r.spacing) != 0)
        r.spacing = 0;

    double *block = malloc(BLOCK_ROWS * r.ncols * sizeof *block);
    if (!block)
        rtq_cli_fail(&cli, RTQ_EXIT_IO, "out of memory");
    size_t n = rtq_cli_read(&cli, in, block, BLOCK_ROWS);
    int uniform = o.sel != SEL_NONE || o.sliding;
    rtq_filter_grid g;
    rtq_filter_grid_init(&g, r.spacing, rtq_reader_name(in));
    if (uniform) {
        rtq_cli_check(&cli, rtq_filter_grid_check(&g, block, n, r.ncols));
        if (n < 2)
            rtq_cli_fail(&cli, RTQ_EXIT_DATA, "filters need at least 2 rows, the "
                         "stream has %zu (%s)", n, rtq_reader_name(in));
        r.spacing = g.dx;
    }
    r.spacing_hint = r.spacing;
    if (r.spacing == 0 && n >= 2)
        r.spacing_hint = block[r.ncols] - block[0];
    setup(&r, in);
    rtq_header *hout = output_header(&r, hin);
    r.out_header = hout;

    if ((r.iir && o.zero_phase) || o.sel == SEL_BRICK) {
        check_gaps(&r, in, block, n);
        const char *path = optind < argc ? argv[optind] : NULL;
        whole_record(&r, in, &g, block, n, rtq_cli_rows_hint(path, in, r.ncols, BLOCK_ROWS),
                     path);
    } else {
        streamed(&r, in, &g, block, n, uniform);
    }
    if (o.sliding && r.rows_out == 0)    /* as rtq-psd: a window needs the record */
        rtq_cli_fail(&cli, RTQ_EXIT_USAGE, "window of %g is longer than the record "
                     "(%zu samples, %g) (option --%s)", o.length, r.rows_in,
                     r.rows_in > 0 ? (double)(r.rows_in - 1) * r.spacing : 0.0,
                     o.sliding == 1 ? "mean" : "rms");
    if (!cli.writer)
        rtq_cli_open_output(&cli, hout);
    rtq_cli_info(&cli, "%zu rows read, %zu written", r.rows_in, r.rows_out);
    free_run(&r);
    free(block);
    rtq_header_free(hout);
    return rtq_cli_finish(&cli);
}
