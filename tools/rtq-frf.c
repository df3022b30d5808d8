/* rtq-frf.c — frequency response functions and response PSDs of linear
 * vehicle models. */
/* Option ranges and caps (docs/cli.md, "Option ranges"): frequencies up
 * to 1 MHz and at most a million grid points (each a complex solve of the
 * model's size). */
#define F_RANGE "[0, 1e6]"
#define MAX_FREQS 1000000

static const char doc[] =
"rtq-frf - frequency response functions and response PSDs of linear vehicle models\n"
"\n"
"Usage: rtq-frf --speed V [options] MODEL\n"
"       rtq-frf --speed V --psd PSDMODEL [--band A:B] [--table] [options] MODEL\n"
"       rtq-psd ... | rtq-frf --speed V --psd - [--psd-outside zero] [options] MODEL\n"
"       rtq-frf --list\n"
"\n"
"  MODEL is a built-in vehicle name (data/vehicles, see --list) or a JSON file,\n"
"  given as the operand or as --vehicle MODEL;\n"
"  its `outputs` name the responses (accelerations and displacements of body\n"
"  points, element deflections and forces, wheel-rail forces).\n"
"  Without --psd: the FRFs from each track input channel (level, align, cant,\n"
"  gauge, those that act on the model) to each output, on a frequency grid,\n"
"  as a spectrum-domain stream with columns  f  OUT.CH.mag OUT.CH.phase ...\n"
"  (phase in degrees) or OUT.CH.re OUT.CH.im with --reim. An FRF is per metre\n"
"  of input (cant = zl - zr and gauge = yl - yr in m). Inputs to successive\n"
"  wheelsets are delayed by their position over v (wheelbase filtering): a\n"
"  wheelset x metres ahead sees the track x/v seconds earlier.\n"
"  With --psd: the response PSDs, one-sided per Hz,\n"
"      S_out(f) = sum over channels |H(f)|^2 G(n = f/v) / v\n"
"  with G the one-sided track PSD per 1/m of PSDMODEL (data/psd) or of a\n"
"  measured spectrum stream; the channels\n"
"  are taken as statistically independent (no cross-spectra). The rms of each\n"
"  output over the --band is written in the header (rms.OUT=...), computed by\n"
"  adaptive integration (GSL QAG, relative accuracy 1e-8), not from the grid.\n"
"\n"
"Options:\n"
"      --vehicle MODEL  the vehicle model (the same as the MODEL operand)\n"
"      --speed V        vehicle speed, m/s (default: the model's speed_m_s)\n"
"      --kmh V          the same in km/h\n"
"      --freqs A:B:STEP frequency grid in Hz (default 0.1:30:0.1); A, B in\n"
"                       " F_RANGE ", A > 0 with --psd, at most 1000000 points\n"
"      --outputs LIST   comma-separated output names (default: all)\n"
"      --channels LIST  input channels, comma-separated (default, or all: those\n"
"                       acting on the model)\n"
"      --reim           real and imaginary parts instead of magnitude and phase\n"
"      --psd PSDMODEL   response PSDs from a track PSD model (name or file), or\n"
"                       from a measured track PSD: a stream file (or - for\n"
"                       stdin) of kind=spectrum, domain=wavenumber, columns n\n"
"                       and any of level align cant gauge in m^2/(1/m), as\n"
"                       written by rtq-psd or rtq-psdmodel. It is interpolated\n"
"                       log-log onto n = f/v (linearly next to a zero value);\n"
"                       a row with n = 0 (the Welch DC bin) is skipped\n"
"      --psd-outside error|zero\n"
"                       a measured PSD outside its wavenumber range: an error\n"
"                       naming the range (default), or zero (the measurement\n"
"                       says nothing there; the rms then covers only the\n"
"                       measured band, #@trackpsd.outside says so)\n"
"      --band A:B       rms band in Hz, in " F_RANGE " (default: the grid's range)\n"
"      --table          with --psd: write a table of the rms values instead:\n"
"                       output rms f1 f2 unit\n"
"      --list           list the built-in vehicle models and their outputs\n"
"                       (plain text on stdout: not with -o)\n"
"  -o, --output FILE    write to FILE (atomically) instead of stdout\n"
"      --binary         write the binary encoding (f64le; not with --table)\n"
"  -q, --quiet          no warnings\n"
"  -v, --verbose        more detail on stderr\n"
"  -h, --help           print this help and exit\n"
"      --version        print the version and exit\n"
"\n"
"Notes:\n"
"  Models and sign conventions: docs/vehicle-models.md. Positive z is up,\n"
"  positive y to the left; a wheel-rail force is the force of the rail on\n"
"  the wheelset (positive up: more load). A channel the PSD model does not\n"
"  define contributes nothing (a warning says so).\n"
"\n"
"Examples:\n"
"  rtq-frf --speed 27.78 --freqs 0.1:20:0.1 seed-1dof\n"
"  rtq-frf --speed 55.56 --psd ore-b176-low --outputs acc-front,acc-centre coach-vertical\n"
"  rtq-frf --speed 55.56 --psd ore-b176-low --band 0.5:20 --table coach-vertical\n"
"  rtq-irr --psd ore-b176-low --length 20000 --combined | rtq-psd --segment 200 |\n"
"    rtq-frf --speed 55.56 --psd - --freqs 0.5:20:0.05 --table coach-vertical\n"
"\n"
"Exit status:\n"
"  0 ok, 2 usage error (also an unknown model, output or channel), 3 bad\n"
"  model file, 4 numerical failure, 5 I/O error.\n";

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_cli.h"
#include "rtq_number.h"
#include "rtq_data.h"
#include "rtq_error.h"
#include "rtq_frf.h"
#include "rtq_psdmodel.h"
#include "rtq_spectrum.h"
#include "rtq_stream.h"
#include "rtq_vehicle.h"

#define NCH RTQ_NCHANNELS

enum { OPT_VEHICLE = 0x2000, OPT_FREQS, OPT_OUTPUTS, OPT_CHANNELS, OPT_REIM, OPT_PSD, OPT_BAND,
       OPT_TABLE, OPT_LIST, OPT_OUTSIDE };

static const struct option options[] = {
    RTQ_CLI_LONG_OPTIONS,
    RTQ_CLI_SPEED_OPTIONS,
    {"vehicle", required_argument, 0, OPT_VEHICLE},
    {"freqs", required_argument, 0, OPT_FREQS},
    {"outputs", required_argument, 0, OPT_OUTPUTS},
    {"channels", required_argument, 0, OPT_CHANNELS},
    {"reim", no_argument, 0, OPT_REIM},
    {"psd", required_argument, 0, OPT_PSD},
    {"band", required_argument, 0, OPT_BAND},
    {"table", no_argument, 0, OPT_TABLE},
    {"list", no_argument, 0, OPT_LIST},
    {"psd-outside", required_argument, 0, OPT_OUTSIDE},
    {0, 0, 0, 0}
};

typedef struct {
    const char *model, *outputs, *channels, *psd;
    double speed;             /* NaN: from the model */
    double freqs[3], band[2];
    int has_band, reim, table, list, outside_given;
    enum rtq_spectrum_outside outside;
} frf_options;

/* The selection: output indices and channels. */
typedef struct {
    size_t no, nch;
    size_t *out;
    enum rtq_channel ch[NCH];
} selection;

/* ------------------------------------------------------------ options */

static void check_options(rtq_cli *cli, frf_options *o, int argc, char **argv)
{
    if (o->list)
        return;
    o->model = rtq_cli_model_arg(cli, o->model, "--vehicle", argc, argv);
    if (!(o->freqs[0] >= 0 && o->freqs[1] >= o->freqs[0] && o->freqs[2] > 0))
        rtq_cli_usage(cli, "option --freqs: need 0 <= A <= B and STEP > 0");
    if (o->psd && !(o->freqs[0] > 0))
        rtq_cli_usage(cli, "option --freqs: response PSDs need A > 0");
    if (o->has_band && !(o->band[0] > 0 && o->band[1] > o->band[0]))
        rtq_cli_usage(cli, "option --band: need 0 < A < B");
    if ((o->has_band || o->table) && !o->psd)
        rtq_cli_usage(cli, "--band and --table need --psd");
    if (o->outside_given && !o->psd)
        rtq_cli_usage(cli, "--psd-outside needs --psd");
    if (o->reim && o->psd)
        rtq_cli_usage(cli, "--reim applies to FRFs, not to --psd");
    if (o->table && cli->binary)
        rtq_cli_usage(cli, "--table writes text cells and cannot be --binary");
}

static void parse_options(rtq_cli *cli, int argc, char **argv, frf_options *o)
{
    int c;
    o->speed = NAN;
    o->freqs[0] = 0.1, o->freqs[1] = 30, o->freqs[2] = 0.1;
    while ((c = rtq_cli_getopt(cli, argc, argv, RTQ_CLI_SHORT, options)) != -1) {
        switch (c) {
        case RTQ_OPT_SPEED:
        case RTQ_OPT_KMH: rtq_cli_speed_option(cli, c, optarg, 0, &o->speed); break;
        case OPT_VEHICLE: o->model = optarg; break;
        case OPT_FREQS:
            rtq_cli_parse_grid(cli, "--freqs", optarg, F_RANGE, MAX_FREQS, o->freqs, NULL);
            break;
        case OPT_OUTPUTS: o->outputs = optarg; break;
        case OPT_CHANNELS: o->channels = optarg; break;
        case OPT_REIM: o->reim = 1; break;
        case OPT_PSD: o->psd = optarg; break;
        case OPT_BAND:
            o->has_band =
                rtq_cli_parse_values(cli, "--band", optarg, ':', o->band, 2, NULL) == 0 &&
                rtq_cli_values_in(cli, "--band", optarg, F_RANGE, o->band, 2) == 0;
            break;
        case OPT_TABLE: o->table = 1; break;
        case OPT_LIST: o->list = 1; break;
        case OPT_OUTSIDE:
            o->outside_given = 1;
            if (strcmp(optarg, "zero") == 0)
                o->outside = RTQ_SPECTRUM_OUTSIDE_ZERO;
            else if (strcmp(optarg, "error") == 0)
                o->outside = RTQ_SPECTRUM_OUTSIDE_ERROR;
            else
                rtq_cli_usage(cli, "option --psd-outside: '%s' is not error or zero", optarg);
            break;
        default:
            if (!rtq_cli_common(cli, c, optarg))
                rtq_cli_usage(cli, "unknown option or missing argument");
        }
    }
    check_options(cli, o, argc, argv);
}

/* ------------------------------------------------------------ selection */

static void select_outputs(rtq_cli *cli, const rtq_vehicle *v, const char *list, selection *s)
{
    size_t n = rtq_vehicle_noutputs(v);
    if (n == 0)
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "model '%s' defines no outputs", rtq_vehicle_name(v));
    s->out = malloc(n * sizeof *s->out * 4 + 64);
    if (!s->out)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    if (!list) {
        for (s->no = 0; s->no < n; s->no++)
            s->out[s->no] = s->no;
        return;
    }
    char *buf = strdup(list);
    s->no = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        long o = rtq_vehicle_find_output(v, tok);
        if (o < 0) {
            char have[1024] = "";
            for (size_t i = 0; i < n && strlen(have) < 900; i++)
                snprintf(have + strlen(have), sizeof have - strlen(have), "%s%s", i ? " " : "",
                         rtq_vehicle_output_name(v, i));
            char name[256];
            snprintf(name, sizeof name, "%s", tok);
            free(buf);
            rtq_cli_fail(cli, RTQ_EXIT_USAGE, "unknown output '%s' (have: %s)", name, have);
        }
        if (s->no < 4 * n)
            s->out[s->no++] = (size_t)o;
    }
    free(buf);
}

static void select_channels(rtq_cli *cli, const rtq_frf *w, const char *list, selection *s)
{
    s->nch = list ? rtq_cli_channels(cli, "--channels", list, s->ch) : 0;
    if (s->nch == 0) {           /* default, or "all": those acting on the model */
        for (int ch = 0; ch < NCH; ch++)
            if (rtq_frf_channel_used(w, (enum rtq_channel)ch))
                s->ch[s->nch++] = (enum rtq_channel)ch;
        if (s->nch == 0)
            rtq_cli_fail(cli, RTQ_EXIT_DATA, "no track input acts on the model");
        return;
    }
    for (size_t i = 0; i < s->nch; i++)
        if (!rtq_frf_channel_used(w, s->ch[i]))
            rtq_cli_warn(cli, "channel %s does not act on this model (its FRFs are 0)",
                         rtq_channel_name(s->ch[i]));
}

/* ------------------------------------------------------------ header */

static rtq_header *base_header(rtq_cli *cli, const rtq_vehicle *v, double speed)
{
    rtq_header *h = rtq_cli_header_new(cli);
    if (rtq_header_set(h, "vehicle", rtq_vehicle_name(v)) ||
        rtq_header_set(h, "vehicle.source", rtq_vehicle_source(v)) ||
        rtq_header_set_double(h, "speed", speed))
        rtq_cli_fail_status(cli, RTQ_ENOMEM);
    return h;
}

static void set_columns(rtq_cli *cli, rtq_header *h, size_t n, char **names, char **units)
{
    if (rtq_header_set_columns(h, n, (const char *const *)names, (const char *const *)units))
        rtq_cli_fail_status(cli, RTQ_EDATA);
    for (size_t i = 0; i < n; i++) {
        free(names[i]);
        free(units[i]);
    }
    free(names);
    free(units);
}

static char *fmt(rtq_cli *cli, const char *f, const char *a, const char *b)
{
    char *s;
    if (asprintf(&s, f, a, b) < 0)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    return s;
}

/* ------------------------------------------------------------ FRF */

static size_t grid_count(const double *g)
{
    return (size_t)floor((g[1] - g[0]) / g[2] + 1e-9) + 1;
}

static void write_frf(rtq_cli *cli, const frf_options *o, const rtq_vehicle *v, rtq_frf *w,
                      const selection *s)
{
    size_t ncol = 1 + 2 * s->no * s->nch, k = 1, no = rtq_vehicle_noutputs(v);
    char **names = calloc(ncol, sizeof *names), **units = calloc(ncol, sizeof *units);
    /* FRF_BATCH frequencies per rtq_frf_eval_grid call (it solves them
     * several at a time), WRITE_ROWS rows per rtq_cli_write: blocks that
     * large go to the file without a copy in the writer's buffer */
    enum { FRF_BATCH = 64, WRITE_ROWS = 1024 };
    double *row = malloc(WRITE_ROWS * ncol * sizeof *row);
    double complex *H = malloc(FRF_BATCH * no * NCH * sizeof *H);
    if (!names || !units || !row || !H)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    names[0] = strdup("f"), units[0] = strdup("Hz");
    for (size_t i = 0; i < s->no; i++)
        for (size_t c = 0; c < s->nch; c++) {
            const char *on = rtq_vehicle_output_name(v, s->out[i]);
            const char *cn = rtq_channel_name(s->ch[c]);
            const char *u = rtq_vehicle_output_unit(v, s->out[i]);
            names[k] = fmt(cli, o->reim ? "%s.%s.re" : "%s.%s.mag", on, cn);
            units[k++] = fmt(cli, "(%s)/m%s", u, "");
            names[k] = fmt(cli, o->reim ? "%s.%s.im" : "%s.%s.phase", on, cn);
            units[k++] = o->reim ? fmt(cli, "(%s)/m%s", u, "") : strdup("deg");
        }
    rtq_header *h = base_header(cli, v, rtq_frf_speed(w));
    if (rtq_header_set(h, "kind", "spectrum") || rtq_header_set(h, "domain", "frequency") ||
        rtq_header_set(h, "psd", o->reim ? "none: frequency response functions (re, im) per m "
                       "of track input" : "none: frequency response functions (magnitude, "
                       "phase in deg) per m of track input"))
        rtq_cli_fail_status(cli, RTQ_ENOMEM);
    set_columns(cli, h, ncol, names, units);
    rtq_cli_open_output(cli, h);
    rtq_header_free(h);
    size_t nf = grid_count(o->freqs), nrow = 0;
    for (size_t j0 = 0; j0 < nf; j0 += FRF_BATCH) {
        size_t nb = nf - j0 < FRF_BATCH ? nf - j0 : FRF_BATCH;
        int st = rtq_frf_eval_grid(w, o->freqs[0], o->freqs[2], j0, nb, H);
        if (st)
            rtq_cli_fail_status(cli, st);
        for (size_t j = 0; j < nb; j++) {
            double *r = row + nrow++ * ncol;
            const double complex *Hj = H + j * no * NCH;
            r[0] = o->freqs[0] + (double)(j0 + j) * o->freqs[2];
            k = 1;
            for (size_t i = 0; i < s->no; i++)
                for (size_t c = 0; c < s->nch; c++) {
                    double complex x = Hj[s->out[i] * NCH + s->ch[c]];
                    r[k++] = o->reim ? creal(x) : cabs(x);
                    r[k++] = o->reim ? cimag(x) : carg(x) * 180.0 / M_PI;
                }
        }
        if (nrow == WRITE_ROWS || j0 + nb == nf) {
            rtq_cli_write(cli, row, nrow);
            nrow = 0;
        }
    }
    free(row);
    free(H);
}

/* ------------------------------------------------------------ response PSD */

/* The track PSD: a model (which the spectrum borrows) or a measured
 * spectrum stream. */
typedef struct {
    rtq_psdmodel *model;
    rtq_spectrum *spectrum;
    char name[512], source[1024];
} track_psd;

/* Whether arg names a stream ("-", or a file that starts with "#@rtq"). */
static int is_stream(const char *arg)
{
    if (strcmp(arg, "-") == 0)
        return 1;
    FILE *f = fopen(arg, "rb");
    char head[6] = "";
    if (!f)
        return 0;
    size_t got = fread(head, 1, 5, f);
    fclose(f);
    return got == 5 && memcmp(head, "#@rtq", 5) == 0;
}

static void check_spectrum_header(rtq_cli *cli, const rtq_header *h, const char *name)
{
    const char *kind = rtq_header_kind(h), *dom = rtq_header_domain(h);
    if (!kind || strcmp(kind, "spectrum") != 0 || !dom || strcmp(dom, "wavenumber") != 0)
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "--psd stream must be kind=spectrum, "
                     "domain=wavenumber (got %s, %s) (%s)", kind ? kind : "none",
                     dom ? dom : "none", name);
    if (!rtq_header_psd_one_sided(h))
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "--psd stream must be a one-sided PSD (#@psd=%s) "
                     "(%s)", rtq_header_get(h, "psd"), name);
}

/* Read a measured wavenumber spectrum: columns level align cant gauge. */
static void load_track(rtq_cli *cli, const char *arg, enum rtq_spectrum_outside outside,
                       track_psd *t)
{
    rtq_reader *r;
    int st = rtq_reader_open_path(arg, &r);
    if (st)
        rtq_cli_fail_status(cli, st);
    const rtq_header *h = rtq_reader_header(r);
    const char *name = rtq_reader_name(r);
    check_spectrum_header(cli, h, name);
    long col[NCH];
    int has[NCH], any = 0;
    for (int ch = 0; ch < NCH; ch++) {
        col[ch] = rtq_header_find_column(h, rtq_channel_name((enum rtq_channel)ch));
        has[ch] = col[ch] > 0;
        any |= has[ch];
        const char *u = has[ch] ? rtq_header_unit(h, (size_t)col[ch]) : "";
        if (has[ch] && *u && strcmp(u, "m^2/(1/m)") != 0)
            rtq_cli_fail(cli, RTQ_EXIT_DATA, "--psd stream: column %s is in %s, expected "
                         "m^2/(1/m) (%s)", rtq_channel_name((enum rtq_channel)ch), u, name);
    }
    if (!any)
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "--psd stream has none of the columns level align "
                     "cant gauge (%s)", name);
    size_t nc = rtq_reader_ncols(r), cap = 1024, k = 0;
    double *row = malloc(nc * sizeof *row), *n = malloc(cap * sizeof *n);
    double *g = malloc(cap * NCH * sizeof *g);
    if (!row || !n || !g)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    while ((st = rtq_reader_read_row(r, row)) == RTQ_SUCCESS) {
        if (row[0] == 0)
            continue;                             /* the Welch DC bin */
        if (k == cap) {
            cap *= 2;
            n = realloc(n, cap * sizeof *n);
            g = realloc(g, cap * NCH * sizeof *g);
            if (!n || !g)
                rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
        }
        n[k] = row[0];
        for (size_t ch = 0; ch < NCH; ch++)
            g[k * NCH + ch] = has[ch] ? row[col[ch]] : 0.0;
        k++;
    }
    if (st != RTQ_EOF)
        rtq_cli_fail_status(cli, st);
    if ((st = rtq_spectrum_tabulated_alloc(n, g, k, has, outside, &t->spectrum)))
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "%s (%s)", rtq_error_message(), name);
    double n0, n1;
    rtq_spectrum_range(t->spectrum, &n0, &n1);
    snprintf(t->name, sizeof t->name, "%s", name);
    snprintf(t->source, sizeof t->source, "measured spectrum %s, n = %g..%g 1/m (%zu rows), "
             "log-log interpolation", name, n0, n1, k);
    free(row);
    free(n);
    free(g);
    rtq_reader_free(r);
}

static void load_psd(rtq_cli *cli, const frf_options *o, track_psd *t)
{
    if (is_stream(o->psd)) {
        load_track(cli, o->psd, o->outside, t);
        return;
    }
    if (o->outside_given)
        rtq_cli_fail(cli, RTQ_EXIT_USAGE, "--psd-outside applies to a measured PSD stream, "
                     "not to the model '%s'", o->psd);
    int st = rtq_psdmodel_load(o->psd, &t->model);
    if (!st)
        st = rtq_spectrum_from_model(t->model, &t->spectrum);
    if (st)
        rtq_cli_fail_status(cli, st);
    snprintf(t->name, sizeof t->name, "%s", rtq_psdmodel_name(t->model));
    snprintf(t->source, sizeof t->source, "%s", rtq_psdmodel_source(t->model));
}

static void band_rms(rtq_cli *cli, rtq_frf *w, const track_psd *t, const double *band,
                     size_t nout, double *rms)
{
    double *var = calloc(nout, sizeof *var);
    if (!var)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    int st = rtq_frf_band_variance(w, t->spectrum, band[0], band[1], var);
    if (st)
        rtq_cli_fail_status(cli, st);
    for (size_t o = 0; o < nout; o++)
        rms[o] = sqrt(var[o]);
    free(var);
}

static void write_psd(rtq_cli *cli, const frf_options *o, const rtq_vehicle *v, rtq_frf *w,
                      const selection *s, const track_psd *m)
{
    size_t nall = rtq_vehicle_noutputs(v);
    double band[2] = {o->has_band ? o->band[0] : o->freqs[0],
                      o->has_band ? o->band[1] : o->freqs[1]};
    double *rms = calloc(nall, sizeof *rms), *S = calloc(nall, sizeof *S);
    if (!rms || !S)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    if (!(band[1] > band[0]))
        rtq_cli_fail(cli, RTQ_EXIT_USAGE, "empty rms band %g:%g Hz", band[0], band[1]);
    if (rtq_frf_check_coverage(w, m->spectrum, fmin(o->freqs[0], band[0]),
                               fmax(o->freqs[1], band[1])))
        rtq_cli_fail(cli, RTQ_EXIT_DATA, "%s by the grid and band: narrow --freqs/--band or "
                     "give --psd-outside zero (%s)", rtq_error_message(), m->name);
    int use[NCH] = {0};
    for (size_t c = 0; c < s->nch; c++)
        use[s->ch[c]] = 1;
    rtq_frf_set_channels(w, use);
    band_rms(cli, w, m, band, nall, rms);
    rtq_header *h = base_header(cli, v, rtq_frf_speed(w));
    char bandtxt[64];
    snprintf(bandtxt, sizeof bandtxt, "%s:%s", RTQ_NUMBER_STR(band[0]), RTQ_NUMBER_STR(band[1]));
    if (rtq_header_set(h, "trackpsd", m->name) ||
        rtq_header_set(h, "trackpsd.source", m->source) ||
        (!m->model && rtq_header_set(h, "trackpsd.outside", o->outside == RTQ_SPECTRUM_OUTSIDE_ZERO
                                    ? "zero: no track input outside the measured wavenumbers"
                                    : "error")) ||
        rtq_header_set(h, "rms.band", bandtxt) ||
        rtq_header_set(h, "rms", "sqrt of the response PSD integral over rms.band (Hz), "
                       "adaptive quadrature; channels independent"))
        rtq_cli_fail_status(cli, RTQ_ENOMEM);
    for (size_t i = 0; i < s->no; i++) {
        char key[300];
        snprintf(key, sizeof key, "rms.%s", rtq_vehicle_output_name(v, s->out[i]));
        if (rtq_header_set_double(h, key, rms[s->out[i]]))
            rtq_cli_fail_status(cli, RTQ_EDATA);
    }
    if (o->table) {
        static const char *const names[] = {"output", "rms", "f1", "f2", "unit"};
        static const char *const units[] = {"-", "-", "Hz", "Hz", "-"};
        if (rtq_header_set(h, "kind", "table") || rtq_header_set_columns(h, 5, names, units))
            rtq_cli_fail_status(cli, RTQ_ENOMEM);
        rtq_cli_open_output(cli, h);
        rtq_header_free(h);
        for (size_t i = 0; i < s->no; i++) {
            double row[5] = {NAN, rms[s->out[i]], band[0], band[1], NAN};
            const char *text[5] = {rtq_vehicle_output_name(v, s->out[i]), NULL, NULL, NULL,
                                   rtq_vehicle_output_unit(v, s->out[i])};
            if (rtq_writer_write_cells(cli->writer, row, text))
                rtq_cli_fail_status(cli, RTQ_EIO);
        }
    } else {
        size_t ncol = 1 + s->no;
        char **names = calloc(ncol, sizeof *names), **units = calloc(ncol, sizeof *units);
        double *row = malloc(ncol * sizeof *row);
        if (!names || !units || !row)
            rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
        names[0] = strdup("f"), units[0] = strdup("Hz");
        for (size_t i = 0; i < s->no; i++) {
            names[1 + i] = strdup(rtq_vehicle_output_name(v, s->out[i]));
            units[1 + i] = fmt(cli, "(%s)^2/Hz%s", rtq_vehicle_output_unit(v, s->out[i]), "");
        }
        if (rtq_header_set(h, "kind", "spectrum") || rtq_header_set(h, "domain", "frequency") ||
            rtq_header_set(h, "psd", "one-sided per Hz: S = sum over channels |H|^2 G(f/v)/v"))
            rtq_cli_fail_status(cli, RTQ_ENOMEM);
        set_columns(cli, h, ncol, names, units);
        rtq_cli_open_output(cli, h);
        rtq_header_free(h);
        size_t nf = grid_count(o->freqs);
        for (size_t j = 0; j < nf; j++) {
            double f = o->freqs[0] + (double)j * o->freqs[2];
            int st = rtq_frf_response_psd(w, m->spectrum, f, S);
            if (st)
                rtq_cli_fail_status(cli, st);
            row[0] = f;
            for (size_t i = 0; i < s->no; i++)
                row[1 + i] = S[s->out[i]];
            rtq_cli_write(cli, row, 1);
        }
        free(row);
    }
    free(rms);
    free(S);
}

/* ------------------------------------------------------------ --list */

static int list_one(const char *name, const char *path, void *ctx)
{
    (void)ctx;
    rtq_vehicle *v;
    if (rtq_vehicle_load(path, &v)) {
        printf("%-22s (unreadable: %s)\n", name, rtq_error_message());
        return 0;
    }
    printf("%-22s", name);
    for (size_t i = 0; i < rtq_vehicle_noutputs(v); i++)
        printf(" %s", rtq_vehicle_output_name(v, i));
    printf("\n");
    rtq_vehicle_free(v);
    return 0;
}

/* ------------------------------------------------------------ main */

int main(int argc, char **argv)
{
    rtq_cli cli;
    frf_options o = {0};
    rtq_cli_init(&cli, "rtq-frf", doc, argc, argv);
    parse_options(&cli, argc, argv, &o);
    rtq_cli_usage_done(&cli);
    if (o.list)
        rtq_cli_list(&cli, "data/vehicles", list_one, NULL);
    rtq_vehicle *v;
    track_psd m = {0};
    rtq_frf *w;
    selection s = {0};
    int st = rtq_vehicle_load(o.model, &v);
    if (st)
        rtq_cli_fail_status(&cli, st);
    double speed = rtq_cli_speed(&cli, o.speed, NULL, rtq_vehicle_default_speed(v), NULL);
    if (isnan(speed))
        rtq_cli_fail(&cli, RTQ_EXIT_USAGE, "give --speed (model '%s' has no speed_m_s)",
                     rtq_vehicle_name(v));
    if ((st = rtq_frf_alloc(v, speed, &w)))
        rtq_cli_fail_status(&cli, st);
    select_outputs(&cli, v, o.outputs, &s);
    select_channels(&cli, w, o.channels, &s);
    if (o.psd) {
        load_psd(&cli, &o, &m);
        for (size_t c = 0; c < s.nch; c++)
            if (!rtq_spectrum_has(m.spectrum, s.ch[c]))
                rtq_cli_warn(&cli, "track PSD '%s' has no %s channel: it contributes nothing",
                             m.name, rtq_channel_name(s.ch[c]));
        write_psd(&cli, &o, v, w, &s, &m);
    } else {
        write_frf(&cli, &o, v, w, &s);
    }
    free(s.out);
    rtq_spectrum_free(m.spectrum);
    rtq_psdmodel_free(m.model);
    rtq_frf_free(w);
    rtq_vehicle_free(v);
    return rtq_cli_finish(&cli);
}
