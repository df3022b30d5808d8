/* rtq_cli.h — what every rtq tool shares at the command line.
 *
 * This is the only code that prints errors and exits; the library in src/
 * does neither. A tool reads top to bottom:
 *
 *   static const char doc[] = "rtq-cat - one-line purpose\n\nUsage: ...";
 *   int main(int argc, char **argv) {
 *       rtq_cli cli; rtq_cli_init(&cli, "rtq-cat", doc, argc, argv);
 *       ... rtq_cli_getopt loop: default: if (!rtq_cli_common(&cli, c, optarg)) rtq_cli_usage(...);
 *       rtq_cli_usage_done(&cli);           exits 2 if any usage error was reported
 *       rtq_reader *in = rtq_cli_open_input(&cli, path);
 *       rtq_writer *out = rtq_cli_open_output(&cli, header);
 *       ... library calls; on failure rtq_cli_fail_status(&cli, status);
 *       return rtq_cli_finish(&cli);       commits -o FILE atomically
 *   }
 *
 * Exit codes (docs/cli.md): 0 ok, 1 a checked limit exceeded, 2 usage,
 * 3 bad input data, 4 numerical failure, 5 I/O error; rtq_cli_exit_code is
 * the one mapping from library status to exit code.
 *
 * The option vocabulary every tool shares (--speed/--kmh, -c/--columns,
 * --channels, --band, --vehicle/--psd/--limits, --list, --check) is tabled in
 * docs/cli.md; the helpers below implement the parts that are code.
 * Ownership: an rtq_cli borrows name, doc and argv (static or main's) and
 * owns the readers it opened, the writer and the output file.
 */
#ifndef RTQ_CLI_H
#define RTQ_CLI_H

#include <getopt.h>
#include <stdio.h>
#include "rtq_stream.h"
#include "rtq_output.h"
#include "rtq_track.h"            /* enum rtq_channel */

enum {
    RTQ_EXIT_OK = 0, RTQ_EXIT_LIMIT = 1, RTQ_EXIT_USAGE = 2,
    RTQ_EXIT_DATA = 3, RTQ_EXIT_NUMERIC = 4, RTQ_EXIT_IO = 5
};

/* Long-option values of the shared options (beyond any char). A tool's own
 * option values start at 0x2000. */
enum {
    RTQ_OPT_HELP = 0x1000, RTQ_OPT_VERSION, RTQ_OPT_BINARY,
    RTQ_OPT_SPEED, RTQ_OPT_KMH
};

/* Shared options, to be placed first in each tool's long-option table:
 * -o/--output FILE, --binary, -q/--quiet, -v/--verbose, -h/--help, --version
 * (-h is added by rtq_cli_getopt).
 * The short-option string of a tool starts with RTQ_CLI_SHORT. */
#define RTQ_CLI_SHORT "o:qv"
#define RTQ_CLI_LONG_OPTIONS                                   \
    {"output", required_argument, 0, 'o'},                     \
    {"binary", no_argument, 0, RTQ_OPT_BINARY},                \
    {"quiet", no_argument, 0, 'q'},                            \
    {"verbose", no_argument, 0, 'v'},                          \
    {"help", no_argument, 0, RTQ_OPT_HELP},                    \
    {"version", no_argument, 0, RTQ_OPT_VERSION}

/* The speed options of every tool that takes a speed (docs/cli.md, "Option
 * vocabulary"): --speed V in m/s, --kmh V in km/h. Handle them with
 * rtq_cli_speed_option, resolve the speed with rtq_cli_speed. */
/* Every speed option's range, m/s (after the km/h conversion): from walking
 * pace in a depot to beyond any railway record (160 m/s), so that a value
 * such as 1e-300 or 1e300 cannot turn into an endless grid or a time axis
 * of no length. Zero is allowed where the tool says so. */
#define RTQ_CLI_SPEED_RANGE "[0.001, 1000]"
#define RTQ_CLI_SPEED_OPTIONS                                  \
    {"speed", required_argument, 0, RTQ_OPT_SPEED},            \
    {"kmh", required_argument, 0, RTQ_OPT_KMH}

typedef struct {
    const char *name;     /* "rtq-cat" */
    const char *doc;      /* the tool's doc block: --help prints it */
    const char *output;   /* -o FILE, NULL = stdout */
    int binary;           /* --binary */
    int export_encoding;  /* rtq-cat --csv/--tsv: RTQ_CSV or RTQ_TSV (with
                             RTQ_UNITS_IN_NAMES), 0 = write a stream */
    int verbosity;        /* -1 quiet, 0 normal, 1 verbose */
    int usage_errors;     /* counted by rtq_cli_usage */
    char *history;        /* the command line, for #@history */
    rtq_output *out;      /* open output, if any */
    rtq_writer *writer;
    rtq_reader *readers[16];
    int nreaders;
    int progress;         /* stderr is a terminal and not quiet */
    int input_nan;        /* a NaN (gap) was read from an input stream */
    int nan_check;        /* the output is a signal or spectrum: a NaN in it
                           * from gap-free input is a numerical failure */
    int nan_ok;           /* set before rtq_cli_open_output by a tool whose
                           * output has NaN by definition (a lifted wheel,
                           * the ends of a chord): no NaN check */
    char **out_columns;   /* output column names, for that message */
    size_t out_ncols, out_rows;
} rtq_cli;

void rtq_cli_init(rtq_cli *cli, const char *name, const char *doc,
                  int argc, char **argv);

/* Handle a shared option; returns 1 if c was one (--help and --version
 * print and exit 0 here), 0 otherwise. */
int rtq_cli_common(rtq_cli *cli, int c, const char *arg);

/* getopt_long(argc, argv, shortopts, longopts, NULL) for rtq tools: the
 * same options and return values, except that getopt's own messages are
 * never printed. An unknown option, an ambiguous abbreviation, a missing
 * value or a value given to an option that takes none is one usage error in
 * rtq's format (rtq_cli_usage: "rtq-x: error: unknown option '--frob'") and
 * is skipped, so every tool reports it the same way (docs/cli.md). */
int rtq_cli_getopt(rtq_cli *cli, int argc, char **argv, const char *shortopts,
                   const struct option *longopts);

/* Report one usage error (one line, "rtq-x: error: ..."), keep parsing. */
void rtq_cli_usage(rtq_cli *cli, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* After option parsing: if any usage error was reported, print
 * "Try 'rtq-x --help'." and exit 2. */
void rtq_cli_usage_done(rtq_cli *cli);

/* Print "rtq-x: error: <msg>", remove any pending output file, exit code. */
_Noreturn void rtq_cli_fail(rtq_cli *cli, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Same, with the library's last error message and the exit code of status. */
_Noreturn void rtq_cli_fail_status(rtq_cli *cli, int status);

void rtq_cli_warn(const rtq_cli *cli, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void rtq_cli_info(const rtq_cli *cli, const char *fmt, ...)   /* only with -v */
    __attribute__((format(printf, 2, 3)));
/* Progress on stderr, only when stderr is a terminal: "rtq-x: 42%\r". */
void rtq_cli_progress(const rtq_cli *cli, double fraction);

/* Option-argument parsing: a whole number / finite double, or a usage error
 * naming the option. Return 0 on success. */
int rtq_cli_parse_double(rtq_cli *cli, const char *opt, const char *arg, double *v);
int rtq_cli_parse_long(rtq_cli *cli, const char *opt, const char *arg, long *v);
/* n numbers separated by sep ("A:B:STEP", "0.1,0.2"): with got == NULL exactly
 * n are required; otherwise up to n, their count in *got. */
int rtq_cli_parse_values(rtq_cli *cli, const char *opt, const char *arg, char sep,
                         double *v, size_t n, size_t *got);

/* Option values with their range, declared where the option is parsed so
 * that no value can make a tool loop without end or allocate without bound
 * (docs/cli.md, "Option ranges"). range is interval notation, the same text
 * the tool's --help shows: "(0, 3600]" ('(' ')' exclude a bound, '[' ']'
 * include it; "inf" is allowed as a bound). A value outside is a usage error
 * "option --tau: 1e17 is too large (range (0, 3600])". Return 0 on success;
 * *v is only set then. */
int rtq_cli_parse_in(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                     double *v);
int rtq_cli_parse_long_in(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                          long *v);
/* The same check on n values already parsed from arg (a list or A:B). */
int rtq_cli_values_in(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                      const double *v, size_t n);
/* A grid "A:B:STEP": A <= B, both in range, STEP > 0, and at most
 * max_points points A, A+STEP, ... <= B (the last within 1e-9 STEP of B);
 * g[3] = A, B, STEP and *npoints (may be NULL) on success. A grid past its
 * cap is a usage error: "option --freqs: '0.1:1e9:1e-6' is 1e+15 points
 * (at most 1000000)". */
int rtq_cli_parse_grid(rtq_cli *cli, const char *opt, const char *arg, const char *range,
                       size_t max_points, double g[3], size_t *npoints);
/* A count of points or steps that options give together (a scan range over
 * its step): usage error "option --step: 1.5e+14 scan steps over --range
 * (at most 10000)" when count exceeds max (count in double, so a huge one
 * is seen before a cast). what names the things counted. */
int rtq_cli_count_in(rtq_cli *cli, const char *opt, const char *what, double count,
                     size_t max);

/* --speed V (m/s) or --kmh V (km/h) when c is RTQ_OPT_SPEED or RTQ_OPT_KMH:
 * stores the speed in m/s in *speed and returns 1; returns 0 for any other c.
 * The value must be a finite number > 0, or >= 0 when zero_ok (a usage
 * error otherwise: "option --kmh: must be > 0 (got -3)"). */
int rtq_cli_speed_option(rtq_cli *cli, int c, const char *arg, int zero_ok,
                         double *speed);

/* Where a speed came from, for messages and #@ keys. */
enum rtq_speed_source {
    RTQ_SPEED_NONE = 0, RTQ_SPEED_OPTION, RTQ_SPEED_STREAM, RTQ_SPEED_MODEL
};

/* The speed a tool works at, by the one fallback chain of docs/cli.md: the
 * option (--speed/--kmh; NaN = not given), else #@speed of the input
 * stream's header h (NULL = the tool reads no stream), else the model's
 * default (NaN = none). Returns NaN when none applies. A #@speed that is not
 * a number is bad input data (exits 3). *from (may be NULL) says which. */
double rtq_cli_speed(rtq_cli *cli, double option, const rtq_header *h,
                     double model_default, enum rtq_speed_source *from);

/* --channels LIST: track channels (level, align, cant, gauge), comma-
 * separated, in the order given, into ch[RTQ_NCHANNELS]; returns their
 * count. "all" returns 0: the tool's default set. An unknown channel, one
 * given twice or an empty list is a usage error naming opt (exits 2). */
size_t rtq_cli_channels(rtq_cli *cli, const char *opt, const char *list,
                        enum rtq_channel *ch);

/* -c/--columns LIST: the stream columns to work on, comma-separated, in
 * the order given, as indices of h into sel (room for rtq_header_ncols(h)
 * entries); returns their count. NULL: every column but the axis (none is
 * bad input data, exits 3). An unknown column, the axis, one given twice
 * or an empty list is a usage error naming opt (exits 2). */
size_t rtq_cli_columns(rtq_cli *cli, const char *opt, const char *list,
                       const rtq_header *h, size_t *sel);

/* The model a tool works on, given by its model option (--vehicle NAME|FILE:
 * given is its value, NULL when absent; opt its name) or as the one operand
 * left after the options (argv[optind..argc)). The option wins; an operand
 * as well is a usage error, as are none and two operands. NULL after a
 * usage error. */
const char *rtq_cli_model_arg(rtq_cli *cli, const char *given, const char *opt,
                              int argc, char **argv);

/* The exit code documented for a library status (docs/cli.md, "Exit
 * codes"): the only mapping from RTQ_E* to exit codes. 0 ok (RTQ_SUCCESS,
 * RTQ_EOF), 1 RTQ_ELIMIT, 2 RTQ_EINVAL and RTQ_ENOTFOUND, 3 RTQ_EDATA,
 * 4 RTQ_ENUMERIC, 5 RTQ_EIO, RTQ_ENOMEM and any unknown status. */
int rtq_cli_exit_code(int status);

/* Headers that exit on failure (out of memory), for building a tool's
 * output header: an empty one, or a copy of h. Free with rtq_header_free. */
rtq_header *rtq_cli_header_new(rtq_cli *cli);
rtq_header *rtq_cli_header_copy(rtq_cli *cli, const rtq_header *h);
/* Set #@key to a printf-formatted value (up to 1023 characters); exits on
 * failure. */
void rtq_cli_header_setf(rtq_cli *cli, rtq_header *h, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Exit with the library's message and exit code unless status is
 * RTQ_SUCCESS: for calls whose only failure is the caller's to report. */
void rtq_cli_check(rtq_cli *cli, int status);

/* Open an input stream ("-" or NULL: stdin); exits on failure. Readers are
 * freed by rtq_cli_finish. */
rtq_reader *rtq_cli_open_input(rtq_cli *cli, const char *path);

/* Open the output (-o or stdout) and start a stream with header h plus this
 * tool's #@history line, text or --binary. Exits on failure. */
rtq_writer *rtq_cli_open_output(rtq_cli *cli, const rtq_header *h);

/* Read up to max rows (fewer only at the end of the stream); exits on a
 * read error. Returns the number of rows read, 0 at the end. Notes whether
 * the input had NaN (gaps), for the check of rtq_cli_write. */
size_t rtq_cli_read(rtq_cli *cli, rtq_reader *r, double *rows, size_t max);

/* A buffer of cap values for a whole record, holding the n values of old
 * (freed; NULL for none), in transparent huge pages (rtq_alloc_large: page
 * faults on fresh memory, not arithmetic, otherwise dominate). Growth
 * copies, so the peak is the old plus the new buffer. Free it with free().
 * Exits when out of memory. */
double *rtq_cli_grow_values(rtq_cli *cli, double *old, size_t n, size_t cap);

/* Rows to reserve for a whole record: from the size of a binary input file
 * (8 bytes a value) plus `block` rows, so that a buffer is allocated once;
 * else 2^18 (stdin, text). */
size_t rtq_cli_rows_hint(const char *path, const rtq_reader *in, size_t ncols, size_t block);

/* A regular file mapped whole, read-only (the rows of a binary stream read
 * in place, as rtq-safety does): *bytes its size. NULL when it cannot be
 * (not a regular file, empty, mmap refused): read it through the reader
 * then. Unmap with rtq_cli_unmap (accepts NULL). */
const unsigned char *rtq_cli_map_file(const char *path, size_t *bytes);
void rtq_cli_unmap(const unsigned char *map, size_t bytes);

/* Whether the rows of reader r (opened on path) could be used in place: a
 * binary stream (f64le) in a regular file on a little-endian host. */
int rtq_cli_binary_file(const char *path, const rtq_reader *r);

/* That file mapped as above when rtq_cli_binary_file; NULL otherwise
 * (stdin, text, a big-endian host, mmap refused): use the rows read then. */
const unsigned char *rtq_cli_map_binary(const char *path, const rtq_reader *r,
                                        size_t *bytes);

/* The first of the last nrows rows of ncols doubles of a mapped binary
 * stream whose rows the reader has read (it refuses a partial row, so they
 * end the file); 8-byte values, not necessarily aligned (memcpy them).
 * Exits when the file is shorter than that now. */
const unsigned char *rtq_cli_mapped_rows(rtq_cli *cli, const unsigned char *map,
                                         size_t bytes, size_t nrows, size_t ncols);

/* fn(ctx) with its reads of mapped files guarded: a SIGBUS meanwhile (a
 * page of a mapped file that another program truncated: the kernel has no
 * data for it) returns RTQ_EIO, "a mapped input file became shorter while
 * it was read", instead of killing the process without a message or a
 * clean-up. After that return fn's own state (what it allocated, its
 * half-made results) is lost: the caller reports the error and exits
 * (rtq_cli_fail). The SIGBUS disposition before the call is restored. Not
 * reentrant (one guard at a time). */
int rtq_cli_mapped_call(int (*fn)(void *ctx), void *ctx);

/* Read the rest of the stream into memory (for methods that need the whole
 * record): returns rows[*nrows * rtq_reader_ncols(r)], row-major, malloc'ed
 * (the caller frees it; NULL when there are no rows). check, if not NULL,
 * is called on each block as it arrives (a grid or gap check) and a
 * non-zero status from it ends the run as rtq_cli_fail_status does. Exits
 * on a read error or when out of memory. */
double *rtq_cli_read_all(rtq_cli *cli, rtq_reader *r, size_t *nrows,
                         int (*check)(void *ctx, const double *rows, size_t n,
                                      size_t ncols),
                         void *ctx);

/* Write helpers that exit on failure. Overflow is never silent: the stream
 * writer refuses +-inf (exit 4, "infinite value in column zl, row 3"), and
 * in a signal or spectrum output a NaN when no input stream had one (a
 * computation that produced it from finite input, such as inf - inf) is
 * exit 4 as well: "NaN from finite input in column zl, row 3 (stdout)".
 * NaN stays a gap where the input had gaps, and a "not applicable" cell in
 * tables (kind=table is not checked). A tool whose output has NaN by
 * definition (a lifted wheel, the cells of rtq-import's CSV) sets nan_ok. */
void rtq_cli_write(rtq_cli *cli, const double *rows, size_t nrows);

/* Close the writer, commit the output file, free readers; returns 0 or
 * exits with the I/O error. */
int rtq_cli_finish(rtq_cli *cli);

/* The end of a tool with a --check option (a limit check): finish as above
 * (the output is complete and committed either way), then return exit code
 * 1 (RTQ_EXIT_LIMIT) when exceeded is non-zero, else 0. */
int rtq_cli_finish_check(rtq_cli *cli, int exceeded);

/* --list: print the built-in models of a data area ("data/psd",
 * "data/vehicles", "standards", ...) to stdout, one line per name, sorted,
 * each written by describe(name, path, ctx) (return 0 to go on). The list is
 * plain text on stdout: -o and --binary are usage errors with it. Exits 0,
 * or with the error of rtq_data_list or of writing stdout. */
_Noreturn void rtq_cli_list(rtq_cli *cli, const char *area,
                            int (*describe)(const char *name, const char *path,
                                            void *ctx),
                            void *ctx);

#endif
