/* rtq-safety.c — running safety, track loading and ride quantities per
 * section as UIC 518 / EN 14363 process them (library: rtq_safety). */
#define SECTION_RANGE "[1, 1e7]"    /* m: a 2 m window needs sections of some length */
#define F0_RANGE "(0, 1e4]"         /* Hz: its band must lie below Nyquist anyway */
#define LOWPASS_RANGE "[0, 1e6]"    /* Hz; 0: none */
#define Q0_RANGE "[1, 1e7]"         /* N, as rtq-assess's --q0 */
static const char doc[] =
"rtq-safety - Y/Q, sum Y, Q, quasi-static forces, carbody accelerations and the\n"
"instability criterion per track section, processed as UIC 518 / EN 14363\n"
"\n"
"Usage: rtq-safety [options] [FILE]\n"
"\n"
"  Reads a signal stream (FILE or stdin) of wheel forces and carbody\n"
"  accelerations, uniformly sampled in space (x, m) or time (t, s) at one\n"
"  speed, with the column names of rtq-sim: per wheel w1l.Q, w1l.Y (N), per\n"
"  axle w1.sumY (N), accelerations by model output name (acc-front-y, m/s^2).\n"
"  A binary FILE (rtq-* --binary) is read from a memory mapping of the file,\n"
"  not copied: the fastest input for long records.\n"
"  Writes a kind=table stream, one row per section (wide):\n"
"\n"
"    section x_start x_end speed_kmh\n"
"    <w>.YQ_F1 <w>.YQ_F2 <w>.YQ <w>.Qmax <w>.Yqst <w>.Qqst          per wheel\n"
"    <a>.sumY2m_F1 <a>.sumY2m_F2 <a>.sumY2m <a>.sumYrms <a>.f0       per axle\n"
"    <c>.ay_F1 <c>.ay_F2 <c>.ay_max <c>.ay_rms <c>.ay_qst            lateral acc.\n"
"    <c>.az_F1 <c>.az_F2 <c>.az_max <c>.az_rms                       vertical acc.\n"
"\n"
"  F1, F2 are the 0.15 % and 99.85 % values, qst the 50 % values (numpy's\n"
"  'linear' percentiles); YQ, sumY2m, ay_max, az_max = max(|F1|, |F2|);\n"
"  Qmax the 99.85 % value of Q; sumYrms the largest 100 m sliding rms of sum Y\n"
"  band-passed to f0 +- 2 Hz (the instability criterion), f0 that band's\n"
"  centre. Processing (docs/safety.md): forces low-passed at 20 Hz, (Y/Q) and\n"
"  sum Y as 2 m sliding means sampled every 0.5 m, accelerations band-passed\n"
"  0.4-10 Hz (Butterworth, zero-phase). Units SI (N, m/s^2).\n"
"\n"
"Options:\n"
"      --speed V        speed, m/s (or --kmh V), in [0.001, 1000] m/s; default:\n"
"                       the #@speed header\n"
"      --kmh V          speed, km/h\n"
"      --section L      section length, m, in " SECTION_RANGE "; default: the rule\n"
"                       of the --limits set at the speed (UIC 518: 250 m up to\n"
"                       220 km/h, 500 m above). Sections start at the first sample; a partial\n"
"                       last section is kept (x_end shows its length)\n"
"      --limits SET     the standards/ set whose section_m rule applies\n"
"                       (default uic518)\n"
"      --map LIST       NAME=COLUMN pairs: read rtq's channel NAME (w1l.Q, ...)\n"
"                       from the input's COLUMN (measured data)\n"
"      --wheels LIST    wheels to process (w1l,w1r,...); default: every wheel\n"
"                       with both <w>.Q and <w>.Y\n"
"      --axles LIST     axles (w1,...); default: every <a>.sumY column\n"
"      --ay LIST        lateral carbody accelerations; default: acc-*-y columns\n"
"      --az LIST        vertical ones; default: acc-*-z columns\n"
"      --f0 HZ          centre of the instability band, in " F0_RANGE "; default:\n"
"                       the peak of the Welch PSD of sum Y above 1 Hz\n"
"      --lowpass HZ     force low-pass, Hz, in " LOWPASS_RANGE " (default 20; 0: none)\n"
"      --q0 N           static wheel load written as #@Q0 for rtq-assess, in\n"
"                       " Q0_RANGE "; default: the mean of the Q channels\n"
"      --summary        one row for the whole run (section -1) instead\n"
"      --series COLUMN  write instead the processed signal that result COLUMN\n"
"                       is taken from (w1l.YQ: the 2 m sliding mean of Y/Q\n"
"                       every 0.5 m; acc-centre-y.ay_rms: the band-passed\n"
"                       acceleration), a space-domain signal x COLUMN\n"
"  -o, --output FILE    write to FILE (atomically) instead of stdout\n"
"  -q, --quiet          no warnings\n"
"  -v, --verbose        report the sections and f0\n"
"  -h, --help           print this help and exit\n"
"      --version        print the version and exit\n"
"\n"
"Examples:\n"
"  rtq-irr --psd ore-b176-low --length 2000 | rtq-sim --vehicle manchester-coach \\\n"
"      --kmh 160 --duration 10 | rtq-safety --kmh 160 -o safety.rtq\n"
"  rtq-assess --limits uic518 --vehicle-type passenger --check safety.rtq\n"
"\n"
"Exit status:\n"
"  0 ok, 2 usage error (also a named channel that is not in the input), 3 bad\n"
"  input data (missing columns, NaN, x not uniform or not increasing, a speed\n"
"  no section row holds, a lifted wheel), 4 numerical failure, 5 I/O error.\n";

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_cli.h"
#include "rtq_number.h"
#include "rtq_error.h"
#include "rtq_filter.h"
#include "rtq_limits.h"
#include "rtq_safety.h"
#include "rtq_stream.h"

enum { OPT_SECTION = 0x2000, OPT_LIMITS, OPT_MAP, OPT_WHEELS, OPT_AXLES,
       OPT_AY, OPT_AZ, OPT_F0, OPT_LOWPASS, OPT_Q0, OPT_SUMMARY, OPT_SERIES };

#define MAX_CH 256

typedef struct {
    double speed, section, f0, lowpass, q0;
    const char *limits, *map, *wheels, *axles, *ay, *az, *series;
    int summary;
} options;

typedef struct {
    rtq_cli *cli;
    const options *o;
    const rtq_header *h;
    size_t ncols, nrows;
    double **col;              /* the columns used, one array each (NULL: unused) */
    rtq_filter_grid grid;      /* x (or t) uniformity, checked block by block */
    const unsigned char *map;  /* a binary file mapped whole (the columns unused) */
    size_t map_bytes;
} input;

/* A channel to process: its kind (0 wheel, 1 axle, 2 lateral, 3 vertical
 * acceleration, 4 a track condition averaged per section), name and input
 * columns. */
typedef struct {
    int kind;
    char name[64];
    size_t c1, c2;
} chan;

/* The input column of rtq channel `name`: --map NAME=COLUMN, else the name. */
static long column_of(const input *in, const char *name)
{
    const char *m = in->o->map;
    size_t ln = strlen(name);
    while (m && *m) {
        const char *end = strchr(m, ',');
        size_t len = end ? (size_t)(end - m) : strlen(m);
        if (len > ln && strncmp(m, name, ln) == 0 && m[ln] == '=') {
            char col[256];
            snprintf(col, sizeof col, "%.*s", (int)(len - ln - 1), m + ln + 1);
            return rtq_header_find_column(in->h, col);
        }
        m = end ? end + 1 : NULL;
    }
    return rtq_header_find_column(in->h, name);
}

static void check_map(const input *in)
{
    const char *m = in->o->map;
    while (m && *m) {
        const char *end = strchr(m, ','), *eq = strchr(m, '=');
        size_t len = end ? (size_t)(end - m) : strlen(m);
        if (!eq || eq >= m + len || eq == m)
            rtq_cli_fail(in->cli, RTQ_EXIT_USAGE, "--map: '%.*s' is not NAME=COLUMN",
                         (int)len, m);
        char col[256];
        snprintf(col, sizeof col, "%.*s", (int)(m + len - eq - 1), eq + 1);
        if (rtq_header_find_column(in->h, col) < 0)
            rtq_cli_fail(in->cli, RTQ_EXIT_USAGE, "--map: no column '%s' in the input", col);
        m = end ? end + 1 : NULL;
    }
}

/* Every channel name a column (or a --map key) offers, e.g. "w1l" of w1l.Q. */
static int has_suffix(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a > b && strcmp(s + a - b, suf) == 0;
}

typedef struct {
    char name[MAX_CH][64];
    size_t n;
} names;

static void add_name(names *ns, const char *s, size_t len)
{
    for (size_t i = 0; i < ns->n; i++)
        if (strlen(ns->name[i]) == len && strncmp(ns->name[i], s, len) == 0)
            return;
    if (ns->n < MAX_CH && len < sizeof ns->name[0])
        snprintf(ns->name[ns->n++], sizeof ns->name[0], "%.*s", (int)len, s);
}

/* The candidate channel names: input columns and --map keys. */
static void each_candidate(const input *in, const char *suffix, int keep_suffix, names *ns)
{
    for (size_t j = 1; j < in->ncols; j++) {
        const char *c = rtq_header_column(in->h, j);
        if (has_suffix(c, suffix))
            add_name(ns, c, strlen(c) - (keep_suffix ? 0 : strlen(suffix)));
    }
    for (const char *m = in->o->map; m && *m;) {
        const char *eq = strchr(m, '='), *end = strchr(m, ',');
        char key[128];
        snprintf(key, sizeof key, "%.*s", (int)(eq - m), m);
        if (has_suffix(key, suffix))
            add_name(ns, key, strlen(key) - (keep_suffix ? 0 : strlen(suffix)));
        m = end ? end + 1 : NULL;
    }
}

static void from_list(const input *in, const char *list, names *ns)
{
    char *copy = strdup(list);
    if (!copy)
        rtq_cli_fail(in->cli, RTQ_EXIT_IO, "out of memory");
    for (char *save = NULL, *t = strtok_r(copy, ",", &save); t; t = strtok_r(NULL, ",", &save))
        add_name(ns, t, strlen(t));
    free(copy);
}

static size_t require(const input *in, const char *name, const char *opt)
{
    long c = column_of(in, name);
    if (c < 0)
        rtq_cli_fail(in->cli, opt ? RTQ_EXIT_USAGE : RTQ_EXIT_DATA, "%s%sno column '%s' in "
                     "the input (give it, or name its column with --map %s=COLUMN)",
                     opt ? opt : "", opt ? ": " : "", name, name);
    return (size_t)c;
}

/* ------------------------------------------------------------ input */

/* Read the stream block by block into the columns the channels use (one
 * pass over the rows: a strided gather per channel would read them all once
 * per channel), checking the spacing of x as it goes. The columns are
 * reserved once for a binary file (rtq_cli_rows_hint) in huge pages. */
static void read_columns(input *in, rtq_reader *r, const char *path, const chan *ch,
                         size_t nch, int time)
{
    enum { BLOCK = 2048 };      /* 2048 rows of 24 columns: 384 KiB, in cache */
    in->col = calloc(in->ncols, sizeof *in->col);
    double *block = malloc(BLOCK * in->ncols * sizeof *block);
    size_t *used = calloc(in->ncols, sizeof *used), nused = 0;
    if (!in->col || !block || !used)
        rtq_cli_fail(in->cli, RTQ_EXIT_IO, "out of memory");
    for (size_t j = 0; j < in->ncols; j++) {
        int u = 0;              /* x is checked block by block, not kept */
        for (size_t i = 0; i < nch; i++)
            u |= ch[i].c1 == j || ch[i].c2 == j;
        if (u)
            used[nused++] = j;
    }
    /* A #@dx/#@dt the rows contradict is bad data, as in rtq-tq and rtq-filter. */
    double step = 0;
    if (rtq_header_get_double(rtq_reader_header(r), time ? "dt" : "dx", &step) != RTQ_SUCCESS)
        step = 0;                       /* absent: the spacing of the first rows */
    rtq_filter_grid_init(&in->grid, step, time ? "t" : "x");
    size_t cap = 0, got;
    size_t hint = rtq_cli_rows_hint(path, r, in->ncols, BLOCK);
    while ((got = rtq_cli_read(in->cli, r, block, BLOCK)) > 0) {
        int st = rtq_filter_grid_check(&in->grid, block, got, in->ncols);
        if (st)
            rtq_cli_fail_status(in->cli, st);
        if (in->map) {          /* read for its checks; the samples come from the map */
            in->nrows += got;
            continue;
        }
        if (in->nrows + got > cap) {
            size_t c = cap ? 2 * cap : hint;
            for (size_t u = 0; u < nused; u++)
                in->col[used[u]] = rtq_cli_grow_values(in->cli, in->col[used[u]], in->nrows, c);
            cap = c;
        }
        for (size_t i = 0; i < got; i++) {
            const double *row = block + i * in->ncols;
            for (size_t u = 0; u < nused; u++)
                in->col[used[u]][in->nrows + i] = row[used[u]];
        }
        in->nrows += got;
    }
    free(block);
    free(used);
}

/* A binary stream in a regular file, mapped whole read-only: the library
 * then reads the channels from the rows in the page cache (no copy of the
 * record, no fresh pages; 0.8 GB for 1000 km at 0.25 m). The rows are
 * still read through the reader first, for its checks. NULL when the input
 * is stdin, text, not little-endian like this machine, or cannot be mapped
 * (rtq_cli_map_binary): the columns are read then. */
static const unsigned char *mapped_rows(const input *in)
{
    return rtq_cli_mapped_rows(in->cli, in->map, in->map_bytes, in->nrows, in->ncols);
}

static double section_length(rtq_cli *cli, const options *o, double kmh)
{
    if (o->section > 0)
        return o->section;
    rtq_json_doc *set = NULL;
    rtq_json root, rows;
    rtq_limits_row row;
    double len = NAN;
    int st = rtq_limits_load(o->limits, &set);
    if (!st) {
        root = rtq_json_root(set);
        st = rtq_json_member(&root, "section_m", &rows);
    }
    if (!st) st = rtq_limits_row_find(&rows, kmh, &row);
    if (!st && row.index < 0)
        st = rtq_error(RTQ_EDATA, "%s: no section_m row holds %g km/h (give --section)",
                       o->limits, kmh);
    if (!st) st = rtq_json_positive(&row.node, "length_m", &len);
    rtq_json_free(set);
    if (st)
        rtq_cli_fail(cli, st == RTQ_ENOTFOUND ? RTQ_EXIT_USAGE : RTQ_EXIT_DATA,
                     "--limits %s: %s", o->limits, rtq_error_message());
    return len;
}

static void parse_options(rtq_cli *cli, int argc, char **argv, options *o)
{
    static const struct option long_options[] = {
        RTQ_CLI_LONG_OPTIONS,
        RTQ_CLI_SPEED_OPTIONS,
        {"section", required_argument, 0, OPT_SECTION},
        {"limits", required_argument, 0, OPT_LIMITS}, {"map", required_argument, 0, OPT_MAP},
        {"wheels", required_argument, 0, OPT_WHEELS},
        {"axles", required_argument, 0, OPT_AXLES}, {"ay", required_argument, 0, OPT_AY},
        {"az", required_argument, 0, OPT_AZ}, {"f0", required_argument, 0, OPT_F0},
        {"lowpass", required_argument, 0, OPT_LOWPASS}, {"q0", required_argument, 0, OPT_Q0},
        {"summary", no_argument, 0, OPT_SUMMARY}, {"series", required_argument, 0, OPT_SERIES},
        {0, 0, 0, 0}};
    int c;
    while ((c = rtq_cli_getopt(cli, argc, argv, RTQ_CLI_SHORT, long_options)) != -1) {
        if (rtq_cli_speed_option(cli, c, optarg, 0, &o->speed))
            continue;
        switch (c) {
        case OPT_SECTION:
            rtq_cli_parse_in(cli, "--section", optarg, SECTION_RANGE, &o->section);
            break;
        case OPT_LIMITS: o->limits = optarg; break;
        case OPT_MAP: o->map = optarg; break;
        case OPT_WHEELS: o->wheels = optarg; break;
        case OPT_AXLES: o->axles = optarg; break;
        case OPT_AY: o->ay = optarg; break;
        case OPT_AZ: o->az = optarg; break;
        case OPT_F0: rtq_cli_parse_in(cli, "--f0", optarg, F0_RANGE, &o->f0); break;
        case OPT_LOWPASS:
            rtq_cli_parse_in(cli, "--lowpass", optarg, LOWPASS_RANGE, &o->lowpass);
            break;
        case OPT_Q0: rtq_cli_parse_in(cli, "--q0", optarg, Q0_RANGE, &o->q0); break;
        case OPT_SUMMARY: o->summary = 1; break;
        case OPT_SERIES: o->series = optarg; break;
        default:
            if (!rtq_cli_common(cli, c, optarg))
                rtq_cli_usage(cli, "unknown option");
        }
    }
    if (argc - optind > 1)
        rtq_cli_usage(cli, "at most one input file");
}

/* The domain of the input: 1 for time (x = v t), 0 for space. */
static int time_domain(const input *in)
{
    const char *domain = rtq_header_domain(in->h);
    const char *kind = rtq_header_kind(in->h);
    if (!kind || strcmp(kind, "signal") != 0)
        rtq_cli_fail(in->cli, RTQ_EXIT_DATA, "kind %s: rtq-safety reads a signal stream",
                     kind ? kind : "(none)");
    int time = domain && strcmp(domain, "time") == 0;
    if (domain && !time && strcmp(domain, "space") != 0)
        rtq_cli_fail(in->cli, RTQ_EXIT_DATA, "domain %s: rtq-safety reads space or time "
                     "signals", domain);
    return time;
}

static void resolve_channels(const input *in, names *w, names *a, names *ay, names *az,
                             chan *ch, size_t *nch)
{
    const options *o = in->o;
    if (o->wheels) from_list(in, o->wheels, w); else each_candidate(in, ".Q", 0, w);
    if (o->axles) from_list(in, o->axles, a); else each_candidate(in, ".sumY", 0, a);
    if (o->ay) from_list(in, o->ay, ay); else each_candidate(in, "-y", 1, ay);
    if (o->az) from_list(in, o->az, az); else each_candidate(in, "-z", 1, az);
    if (w->n + a->n + ay->n + az->n == 0)
        rtq_cli_fail(in->cli, RTQ_EXIT_DATA, "no wheel force, axle or acceleration columns "
                     "in the input (w1l.Q and w1l.Y, w1.sumY, acc-*-y: see --map)");
    *nch = 0;
    /* the design geometry of rtq-sim --curve/--design, first: the section's
     * mean curvature and cant deficiency for rtq-assess (radius ranges,
     * --regression) */
    static const char *const conditions[] = {"curvature", "cant_deficiency"};
    for (size_t i = 0; i < 2; i++) {
        long c = column_of(in, conditions[i]);
        if (c > 0) {
            ch[*nch] = (chan){4, "", (size_t)c, (size_t)c};
            snprintf(ch[(*nch)++].name, sizeof ch[0].name, "%s", conditions[i]);
        }
    }
    char q[80], y[80];
    for (size_t i = 0; i < w->n; i++, (*nch)++) {
        snprintf(q, sizeof q, "%s.Q", w->name[i]);
        snprintf(y, sizeof y, "%s.Y", w->name[i]);
        ch[*nch] = (chan){0, "", require(in, q, o->wheels ? "--wheels" : NULL), require(in, y, NULL)};
        snprintf(ch[*nch].name, sizeof ch[0].name, "%s", w->name[i]);
    }
    for (size_t i = 0; i < a->n; i++, (*nch)++) {
        snprintf(q, sizeof q, "%s.sumY", a->name[i]);
        size_t c = require(in, q, o->axles ? "--axles" : NULL);
        ch[*nch] = (chan){1, "", c, c};
        snprintf(ch[*nch].name, sizeof ch[0].name, "%s", a->name[i]);
    }
    for (size_t k = 0; k < 2; k++) {
        const names *acc = k ? az : ay;
        for (size_t i = 0; i < acc->n; i++, (*nch)++) {
            size_t c = require(in, acc->name[i], k ? (o->az ? "--az" : NULL) : (o->ay ? "--ay" : NULL));
            ch[*nch] = (chan){2 + (int)k, "", c, c};
            snprintf(ch[*nch].name, sizeof ch[0].name, "%s", acc->name[i]);
        }
    }
}

static void add_channels(const input *in, rtq_safety *s, const chan *ch, size_t nch)
{
    int st = RTQ_SUCCESS;
    static const enum rtq_safety_kind kinds[] = {RTQ_SAFETY_WHEEL, RTQ_SAFETY_AXLE,
                                                 RTQ_SAFETY_ACC_Y, RTQ_SAFETY_ACC_Z};
    const unsigned char *rows = in->map ? mapped_rows(in) : NULL;
    size_t rowbytes = in->ncols * sizeof(double);
    for (size_t i = 0; !st && i < nch; i++) {
        const char *unit = rtq_header_unit(in->h, ch[i].c1);
        if (ch[i].kind == 4)
            st = rows ? rtq_safety_add_mean(s, ch[i].name, unit ? unit : "-",
                                            rows + ch[i].c1 * sizeof(double), rowbytes)
                      : rtq_safety_add_mean(s, ch[i].name, unit ? unit : "-",
                                            in->col[ch[i].c1], sizeof(double));
    }
    for (size_t i = 0; !st && rows && i < nch; i++)
        if (ch[i].kind != 4)
            st = rtq_safety_add_bytes(s, kinds[ch[i].kind], ch[i].name,
                                  rows + ch[i].c1 * sizeof(double),
                                  ch[i].kind == 0 ? rows + ch[i].c2 * sizeof(double) : NULL,
                                  rowbytes);
    for (size_t i = 0; !st && !rows && i < nch; i++) {
        const double *a = in->col[ch[i].c1], *b = in->col[ch[i].c2];
        if (ch[i].kind == 4)
            continue;
        st = ch[i].kind == 0 ? rtq_safety_add_wheel(s, ch[i].name, a, b, 1)
           : ch[i].kind == 1 ? rtq_safety_add_axle(s, ch[i].name, a, 1)
           : rtq_safety_add_acc(s, ch[i].name, ch[i].kind == 2, a, 1);
    }
    if (st)
        rtq_cli_fail_status(in->cli, st);
}

/* The input's vehicle type (rtq-assess picks Prud'homme's alpha by it). */
static int pass_vehicle_type(const rtq_header *in, rtq_header *out)
{
    const char *t = rtq_header_get(in, "vehicle.type");
    return t ? rtq_header_set(out, "vehicle.type", t) : RTQ_SUCCESS;
}

static void write_table(rtq_cli *cli, rtq_safety *s, const input *in, double q0,
                        double section, int summary)
{
    size_t nc = rtq_safety_ncols(s);
    const char **nm = malloc(nc * sizeof *nm), **un = malloc(nc * sizeof *un);
    double *row = malloc(nc * sizeof *row);
    rtq_header *h = rtq_cli_header_new(cli);
    if (!nm || !un || !row || !h)
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    for (size_t i = 0; i < nc; i++) {
        nm[i] = rtq_safety_column(s, i);
        un[i] = rtq_safety_unit(s, i);
    }
    char buf[64];
    rtq_number_format(in->o->speed, buf);
    if (rtq_header_set(h, "kind", "table") || rtq_header_set_columns(h, nc, nm, un)
        || rtq_header_set(h, "speed", buf)
        || (isfinite(q0) && (rtq_header_set_double(h, "Q0", q0)
            || rtq_header_set(h, "Q0.source", isfinite(in->o->q0) ? "--q0"
                              : "mean of the Q channels over the run")))
        || rtq_header_set_double(h, "section_m", section) || pass_vehicle_type(in->h, h)
        || rtq_header_set(h, "safety.processing", "UIC 518 / EN 14363 (docs/safety.md): "
                          "forces low-pass 20 Hz, 2 m sliding means every 0.5 m, "
                          "accelerations band-pass 0.4-10 Hz, numpy linear percentiles"))
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    rtq_cli_open_output(cli, h);
    rtq_header_free(h);
    size_t ns = rtq_safety_nsections(s);
    for (size_t k = summary ? ns : 0; k <= ns; k++) {
        if (k == ns && !summary)
            break;
        int st = rtq_safety_row(s, k, row);
        if (st)
            rtq_cli_fail_status(cli, st);
        rtq_cli_write(cli, row, 1);
    }
    free(nm);
    free(un);
    free(row);
}

static void write_series(rtq_cli *cli, rtq_safety *s, const char *column)
{
    const double *v;
    size_t n;
    double x0, step;
    if (rtq_safety_series(s, column, &v, &n, &x0, &step))
        rtq_cli_fail(cli, RTQ_EXIT_USAGE, "--series: %s", rtq_error_message());
    const char *unit = NULL;
    for (size_t i = 0; i < rtq_safety_ncols(s); i++)
        if (strcmp(rtq_safety_column(s, i), column) == 0)
            unit = rtq_safety_unit(s, i);
    const char *cols[] = {"x", column}, *units[] = {"m", unit};
    rtq_header *h = rtq_cli_header_new(cli);
    if (!h || rtq_header_set(h, "kind", "signal") || rtq_header_set(h, "domain", "space")
        || rtq_header_set_columns(h, 2, cols, units) || rtq_header_set_double(h, "dx", step))
        rtq_cli_fail(cli, RTQ_EXIT_IO, "out of memory");
    rtq_cli_open_output(cli, h);
    rtq_header_free(h);
    for (size_t i = 0; i < n; i++) {
        double row[2] = {x0 + (double)i * step, v[i]};
        rtq_cli_write(cli, row, 1);
    }
}

static int run_safety(void *s)
{
    return rtq_safety_run(s);
}

int main(int argc, char **argv)
{
    rtq_cli cli;
    rtq_cli_init(&cli, "rtq-safety", doc, argc, argv);
    options o = {.f0 = NAN, .lowpass = 20, .q0 = NAN, .limits = "uic518"};
    parse_options(&cli, argc, argv, &o);
    rtq_cli_usage_done(&cli);

    rtq_reader *r = rtq_cli_open_input(&cli, optind < argc ? argv[optind] : NULL);
    input in = {.cli = &cli, .o = &o, .h = rtq_reader_header(r), .ncols = rtq_reader_ncols(r)};
    if (!(o.speed > 0) && rtq_header_get_double(in.h, "speed", &o.speed) != RTQ_SUCCESS)
        rtq_cli_fail(&cli, RTQ_EXIT_USAGE, "no speed: give --speed or --kmh (the input has "
                     "no #@speed)");
    if (!(o.speed > 0))
        rtq_cli_fail(&cli, RTQ_EXIT_DATA, "#@speed %g: must be > 0 m/s", o.speed);
    check_map(&in);
    static names w, a, ay, az;
    static chan ch[4 * MAX_CH + 2];
    size_t nch = 0;
    resolve_channels(&in, &w, &a, &ay, &az, ch, &nch);
    int time = time_domain(&in);
    in.map = rtq_cli_map_binary(optind < argc ? argv[optind] : NULL, r, &in.map_bytes);
    read_columns(&in, r, optind < argc ? argv[optind] : NULL, ch, nch, time);
    if (in.nrows < 2)
        rtq_cli_fail(&cli, RTQ_EXIT_DATA, "%zu rows: too few to process", in.nrows);
    double x0 = time ? o.speed * in.grid.x0 : in.grid.x0;
    double dx = time ? o.speed * in.grid.dx : in.grid.dx;
    double section = section_length(&cli, &o, o.speed * 3.6);

    rtq_safety_config c;
    rtq_safety_config_init(&c, dx, o.speed, section);
    c.f0_hz = o.f0;
    c.lowpass_hz = o.lowpass;
    c.keep_series = o.series || o.summary;  /* else only the section values are kept */
    rtq_safety *s = NULL;
    int st = rtq_safety_alloc(&c, x0, in.nrows, &s);
    if (st)
        rtq_cli_fail(&cli, RTQ_EXIT_DATA, "%s", rtq_error_message());
    add_channels(&in, s, ch, nch);
    /* borrows the columns (or the map) until it returns; a mapped file cut
     * short meanwhile is an I/O error, not a SIGBUS */
    st = in.map ? rtq_cli_mapped_call(run_safety, s) : rtq_safety_run(s);
    if (st == RTQ_EIO && in.map)
        rtq_cli_fail(&cli, RTQ_EXIT_IO, "%s (%s)", rtq_error_message(), argv[optind]);
    double q0 = isfinite(o.q0) ? o.q0 : rtq_safety_mean_q(s);
    for (size_t j = 0; j < in.ncols; j++) {
        free(in.col[j]);
        in.col[j] = NULL;
    }
    if (st)
        rtq_cli_fail_status(&cli, st);
    rtq_cli_info(&cli, "%zu samples, dx %g m, %zu sections of %g m", in.nrows, dx,
                 rtq_safety_nsections(s), section);
    if (o.series)
        write_series(&cli, s, o.series);
    else
        write_table(&cli, s, &in, q0, section, o.summary);
    rtq_safety_free(s);
    for (size_t j = 0; j < in.ncols; j++)
        free(in.col[j]);
    free(in.col);
    rtq_cli_unmap(in.map, in.map_bytes);
    return rtq_cli_finish(&cli);
}
