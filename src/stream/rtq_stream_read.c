/* rtq_stream_read.c — the stream reader (format: docs/stream.md).
 *
 * Text is read through one buffer of our own: big fread()s, no allocation
 * per row.  The common data row is parsed straight from the buffer, its line
 * end found by the cell scan (fast_row); every other line is found with
 * memchr and its cells tokenized in place (next_line, parse_cells).  Binary rows
 * are fread() straight into the caller's block.  Every error names the
 * stream and the line (text) or row (binary).
 */
#include "rtq_stream.h"
#include "rtq_error.h"
#include "rtq_finite.h"
#include "rtq_number.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define READ_CHUNK (1u << 20)   /* initial buffer; grows for long lines */
/* What one fill reads while the header is read: a header is a few hundred
 * bytes, and a binary body is read straight into the caller's rows, so a
 * first read of READ_CHUNK would touch 256 fresh pages for nothing (a page
 * fault costs 15-50 us on a virtual machine: 4-12 ms of every process
 * that opens a stream). Text bodies read READ_CHUNK at a time. */
#define HEADER_FILL (16u << 10)
#define BAD_SHOW 40             /* longest bad cell quoted in a message */

struct rtq_reader {
    FILE *f;
    int own;                    /* opened by rtq_reader_open_path */
    char *name;
    rtq_header *h;
    size_t ncols;
    int binary, check_x, allow_text;

    char *buf;                  /* cap + 1 bytes: room for a final NUL */
    size_t cap, pos, end, scan; /* unread data is buf[pos..end) */
    size_t fill_max;            /* most bytes one fill reads */
    int eof;
    size_t line;                /* lines consumed */

    char *pending;              /* first body line, met while reading the header */
    size_t pending_len;

    size_t rows;                /* rows delivered */
    double last_x;
    int have_x;
    const char **cells;         /* text cells of the last row (tables) */
    int status;                 /* sticky error */
};

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

/* ------------------------------------------------------------- buffer */

static int read_error(rtq_reader *r)
{
    return rtq_error(RTQ_EIO, "read error: %s (%s)", strerror(errno), r->name);
}

/* Move unread data to the front, grow when full, read more. */
static int fill(rtq_reader *r)
{
    size_t n;

    if (r->pos > 0) {
        memmove(r->buf, r->buf + r->pos, r->end - r->pos);
        r->end -= r->pos;
        r->scan -= r->pos;
        r->pos = 0;
    }
    if (r->end == r->cap) {
        size_t cap = 2 * r->cap;
        char *nb = realloc(r->buf, cap + 1);
        if (!nb)
            return rtq_error(RTQ_ENOMEM, "out of memory reading %s", r->name);
        r->buf = nb;
        r->cap = cap;
    }
    n = r->cap - r->end < r->fill_max ? r->cap - r->end : r->fill_max;
    n = fread(r->buf + r->end, 1, n, r->f);
    r->end += n;
    if (n == 0) {
        if (ferror(r->f))
            return read_error(r);
        r->eof = 1;
    }
    return RTQ_SUCCESS;
}

static int too_long(rtq_reader *r)
{
    return rtq_error(RTQ_EDATA, "line longer than %u bytes (%s:%zu)",
                     RTQ_STREAM_MAX_LINE, r->name, r->line);
}

/* Take the line at pos, ending at buf + stop (the LF or the data end).
 * A NUL byte is refused here, once for every line: C strings would
 * silently cut a cell or header value at it (docs/stream.md, section 2). */
static int take_line(rtq_reader *r, size_t stop, size_t next, char **s, size_t *len)
{
    *s = r->buf + r->pos;
    *len = stop - r->pos;
    r->pos = r->scan = next;
    r->line++;
    if (*len > 0 && (*s)[*len - 1] == '\r')
        (*len)--;
    if (*len > RTQ_STREAM_MAX_LINE)
        return too_long(r);
    if (memchr(*s, '\0', *len))
        return rtq_error(RTQ_EDATA, "NUL byte in line (%s:%zu)", r->name, r->line);
    return RTQ_SUCCESS;
}

/* Next line without its line end (LF or CRLF); RTQ_EOF at the end. The line
 * stays valid, and may be modified, until the next call. */
static int next_line(rtq_reader *r, char **s, size_t *len)
{
    for (;;) {
        char *nl = memchr(r->buf + r->scan, '\n', r->end - r->scan);
        int st;
        if (nl) {
            size_t stop = (size_t)(nl - r->buf);
            return take_line(r, stop, stop + 1, s, len);
        }
        r->scan = r->end;
        if (r->end - r->pos > RTQ_STREAM_MAX_LINE + 1) {
            r->line++;
            return too_long(r);
        }
        if (r->eof) {
            if (r->pos == r->end)
                return RTQ_EOF;
            return take_line(r, r->end, r->end, s, len);
        }
        if ((st = fill(r)) != RTQ_SUCCESS)
            return st;
    }
}

/* ------------------------------------------------------------- header */

/* Record status with " (name:line)" appended to the current detail. */
static int with_where(rtq_reader *r, int st, int line)
{
    char msg[900];

    snprintf(msg, sizeof msg, "%s", rtq_error_message());
    if (line)
        return rtq_error(st, "%s (%s:%zu)", msg, r->name, r->line);
    return rtq_error(st, "%s (%s)", msg, r->name);
}

static void trim_end(char *s, size_t *len)
{
    while (*len > 0 && (is_blank(s[*len - 1]) || s[*len - 1] == '\r'))
        (*len)--;
    s[*len] = '\0';
}

#define VERSION_SHOW 20   /* longest version number quoted in a message */
_Static_assert(RTQ_STREAM_VERSION >= 0 && RTQ_STREAM_VERSION < 10,
               "read_magic compares the version as one digit");

static int read_magic(rtq_reader *r)
{
    char *s, *p;
    size_t len, ndigits;
    int st = next_line(r, &s, &len);

    if (st == RTQ_EOF)
        return rtq_error(RTQ_EDATA, "empty stream (%s)", r->name);
    if (st)
        return st;
    trim_end(s, &len);
    p = s + 6;
    if (len < 7 || memcmp(s, "#@rtq ", 6) != 0 || strspn(p, "0123456789") != len - 6)
        return rtq_error(RTQ_EDATA,
                         "not an rtq stream: first line must be '#@rtq %d' (%s:1)",
                         RTQ_STREAM_VERSION, r->name);
    /* The version is compared as text (leading zeros dropped), so that any
     * number of digits is reported as written, never as a clipped value. */
    while (p[0] == '0' && p[1] != '\0')
        p++;
    ndigits = strlen(p);
    if (ndigits != 1 || p[0] != '0' + RTQ_STREAM_VERSION)
        return rtq_error(RTQ_EDATA,
                         "unsupported stream version %.*s%s (this reader knows %d) (%s:1)",
                         VERSION_SHOW, p, ndigits > VERSION_SHOW ? "..." : "",
                         RTQ_STREAM_VERSION, r->name);
    return RTQ_SUCCESS;
}

/* One "#@..." line (without the "#@"); *end set for "#@end". */
static int header_entry(rtq_reader *r, char *s, size_t len, int *end)
{
    char *eq;
    int st;

    trim_end(s, &len);
    if (memchr(s, '\r', len))
        return rtq_error(RTQ_EDATA, "carriage return inside a header line (%s:%zu)",
                         r->name, r->line);
    if (strcmp(s, "end") == 0) {
        *end = 1;
        return RTQ_SUCCESS;
    }
    eq = memchr(s, '=', len);
    if (!eq) {
        if (strncmp(s, "rtq", 3) == 0 && (s[3] == ' ' || s[3] == '\0'))
            return rtq_error(RTQ_EDATA,
                             "'#@rtq' line inside the header: two streams concatenated? (%s:%zu)",
                             r->name, r->line);
        return rtq_error(RTQ_EDATA, "header line without '=' (%s:%zu)", r->name, r->line);
    }
    *eq = '\0';
    if (strcmp(s, "history") != 0 && rtq_header_get(r->h, s))
        return rtq_error(RTQ_EDATA, "duplicate header key '%s' (%s:%zu)",
                         s, r->name, r->line);
    st = rtq_header_set(r->h, s, eq + 1);
    if (st == RTQ_EINVAL)
        return rtq_error(RTQ_EDATA, "bad header key '%s' (%s:%zu)", s, r->name, r->line);
    return st;
}

static int header_comment(rtq_reader *r, char *s, size_t len)
{
    trim_end(s, &len);
    if (memchr(s, '\r', len))
        return rtq_error(RTQ_EDATA, "carriage return inside a header line (%s:%zu)",
                         r->name, r->line);
    if (*s == ' ')
        s++;
    return rtq_header_add_comment(r->h, s);
}

/* Settings that follow from a validated header. */
static int apply_header(rtq_reader *r, int saw_end)
{
    const char *kind, *enc;
    int st = rtq_header_validate(r->h);

    if (st)
        return with_where(r, st, 0);
    enc = rtq_header_get(r->h, "encoding");
    r->binary = enc != NULL;
    if (r->binary && !saw_end)
        return rtq_error(RTQ_EDATA, "binary stream header does not end with #@end (%s)",
                         r->name);
    r->ncols = rtq_header_ncols(r->h);
    kind = rtq_header_kind(r->h);
    r->allow_text = kind && strcmp(kind, "table") == 0;
    r->check_x = !r->allow_text;
    if (r->allow_text) {
        r->cells = calloc(r->ncols, sizeof *r->cells);
        if (!r->cells)
            return rtq_error(RTQ_ENOMEM, "out of memory reading %s", r->name);
    }
    return RTQ_SUCCESS;
}

static int read_header(rtq_reader *r)
{
    int st = read_magic(r), saw_end = 0;
    char *s;
    size_t len;

    while (st == RTQ_SUCCESS && !saw_end) {
        st = next_line(r, &s, &len);
        if (st == RTQ_EOF) {
            st = RTQ_SUCCESS;
            break;
        }
        if (st)
            break;
        if (len == 0 || s[0] != '#') {
            r->pending = s;             /* the first row */
            r->pending_len = len;
            break;
        }
        if (len >= 2 && s[1] == '@')
            st = header_entry(r, s + 2, len - 2, &saw_end);
        else
            st = header_comment(r, s + 1, len - 1);
    }
    if (st == RTQ_ENOMEM)
        return with_where(r, st, 1);
    return st ? st : apply_header(r, saw_end);
}

/* --------------------------------------------------------------- open */

void rtq_reader_free(rtq_reader *r)
{
    if (!r)
        return;
    if (r->own && r->f)
        fclose(r->f);
    rtq_header_free(r->h);
    free(r->name);
    free(r->buf);
    free(r->cells);
    free(r);
}

static int reader_new(rtq_reader **out, FILE *f, const char *name, int own)
{
    rtq_reader *r = calloc(1, sizeof *r);
    int st;

    *out = NULL;
    if (!r)
        return rtq_error(RTQ_ENOMEM, "out of memory opening %s", name);
    r->f = f;
    r->own = own;
    r->name = strdup(name);
    rtq_header_alloc(&r->h);
    r->cap = READ_CHUNK;
    r->fill_max = HEADER_FILL;
    r->buf = malloc(r->cap + 1);
    if (!r->name || !r->h || !r->buf) {
        rtq_reader_free(r);
        return rtq_error(RTQ_ENOMEM, "out of memory opening %s", name);
    }
    if ((st = read_header(r)) != RTQ_SUCCESS) {
        rtq_reader_free(r);
        return st;
    }
    r->fill_max = SIZE_MAX;
    *out = r;
    return RTQ_SUCCESS;
}

int rtq_reader_open(FILE *f, const char *name, rtq_reader **r)
{
    if (!r)
        return rtq_error(RTQ_EINVAL, "no reader given");
    *r = NULL;
    if (!f)
        return rtq_error(RTQ_EINVAL, "no input file given (%s)", name ? name : "stdin");
    return reader_new(r, f, name ? name : "stdin", 0);
}

int rtq_reader_open_path(const char *path, rtq_reader **r)
{
    FILE *f;

    if (!r)
        return rtq_error(RTQ_EINVAL, "no reader given");
    *r = NULL;
    if (!path || strcmp(path, "-") == 0)
        return reader_new(r, stdin, "stdin", 0);
    f = fopen(path, "rb");
    if (!f)
        return rtq_error(RTQ_EIO, "cannot open %s: %s", path, strerror(errno));
    return reader_new(r, f, path, 1);
}

const rtq_header *rtq_reader_header(const rtq_reader *r)
{
    return r->h;
}

size_t rtq_reader_ncols(const rtq_reader *r)
{
    return r->ncols;
}

int rtq_reader_is_binary(const rtq_reader *r)
{
    return r->binary;
}

const char *rtq_reader_name(const rtq_reader *r)
{
    return r->name;
}

void rtq_reader_check_increasing(rtq_reader *r, int on)
{
    r->check_x = on != 0;
}

size_t rtq_reader_rows(const rtq_reader *r)
{
    return r->rows;
}

const char *rtq_reader_cell_text(const rtq_reader *r, size_t col)
{
    return r->allow_text && col < r->ncols ? r->cells[col] : NULL;
}

/* ------------------------------------------------------------ checks */

/* Where an error is: " (name:line)" for text, ", row N (name)" for binary. */
static void where(const rtq_reader *r, size_t row, char *buf, size_t size)
{
    if (r->binary)
        snprintf(buf, size, ", row %zu (%s)", row, r->name);
    else
        snprintf(buf, size, " (%s:%zu)", r->name, r->line);
}

/* The message for a column-0 value that check_x refuses. */
static int bad_x(rtq_reader *r, double x, size_t row)
{
    char a[RTQ_NUMBER_BUFSIZE], b[RTQ_NUMBER_BUFSIZE], w[600];
    const char *col = rtq_header_column(r->h, 0);

    if (!isfinite(x)) {
        rtq_number_format(x, a);
        where(r, row, w, sizeof w);
        return rtq_error(RTQ_EDATA, "%s in column %s, which must be finite%s", a, col, w);
    }
    rtq_number_format(x, a);                   /* otherwise: not increasing */
    rtq_number_format(r->last_x, b);
    where(r, row, w, sizeof w);
    return rtq_error(RTQ_EDATA, "%s not increasing: %s after %s%s", col, a, b, w);
}

/* Column 0 finite and strictly increasing; row is the binary row number.
 * Called for every row: the message is built only on failure. */
static int check_x(rtq_reader *r, double x, size_t row)
{
    if (!isfinite(x) || (r->have_x && !(x > r->last_x)))
        return bad_x(r, x, row);
    r->last_x = x;
    r->have_x = 1;
    return RTQ_SUCCESS;
}

/* --------------------------------------------------------- text rows */

static int bad_cell(rtq_reader *r, const char *t, size_t n, size_t j)
{
    return rtq_error(RTQ_EDATA, "non-numeric value '%.*s%s' in column %s (%s:%zu)",
                     (int)(n > BAD_SHOW ? BAD_SHOW : n), t, n > BAD_SHOW ? "..." : "",
                     rtq_header_column(r->h, j), r->name, r->line);
}

/* Split line s[0..len) into row[ncols]; s[len] may be overwritten.
 * Each cell is scanned once: rtq_number_parse_cell reads the number and
 * finds the blank or line end after it. */
static int parse_cells(rtq_reader *r, char *s, size_t len, double *row)
{
    char *p = s, *e = s + len;
    size_t j = 0;

    for (;;) {
        while (p < e && is_blank(*p))
            p++;
        if (p == e)
            break;
        if (j < r->ncols) {
            const char *stop;
            double v;
            if (rtq_number_parse_cell(p, e, &v, &stop) != RTQ_SUCCESS) {
                if (!r->allow_text)
                    return bad_cell(r, p, (size_t)(stop - p), j);
                r->cells[j] = p;
                p += stop - p;
                *p = '\0';              /* a blank or the line end */
                v = NAN;
            } else {
                if (isinf(v))
                    return rtq_error(RTQ_EDATA, "infinite value in column %s (%s:%zu)",
                                     rtq_header_column(r->h, j), r->name, r->line);
                p += stop - p;
            }
            row[j] = v;
        } else {
            while (p < e && !is_blank(*p))
                p++;
        }
        j++;
        if (p < e)
            p++;
    }
    if (j != r->ncols)
        return rtq_error(RTQ_EDATA, "row has %zu values, #@columns names %zu (%s:%zu)",
                         j, r->ncols, r->name, r->line);
    return r->check_x ? check_x(r, row[0], 0) : RTQ_SUCCESS;
}

/* The common data row, read straight from the buffer without finding its
 * end first (one pass over the line instead of memchr, then the cells):
 * blanks, ncols plain decimals (rtq_number_parse_plain_row) each ended by a
 * blank or the line end, blanks, LF or CRLF, all in the buffer.  Returns 1
 * with the line consumed and row filled; 0, consuming nothing, for any
 * other line (comment, blank, gap, a cell only the general rules read, a
 * NUL or a stray CR, too many or too few cells, a line not wholly read
 * yet): text_row then takes the line the general way, which gives the same
 * values and every error message. */
static int fast_row(rtq_reader *r, double *row)
{
    const char *line = r->buf + r->pos, *e = r->buf + r->end, *p;

    if (rtq_number_parse_plain_row(line, e, row, r->ncols, &p) != r->ncols)
        return 0;
    while (p < e && is_blank(*p))
        p++;
    if (p < e && *p == '\r')
        p++;
    if (p == e || *p != '\n' || (size_t)(p - line) > RTQ_STREAM_MAX_LINE)
        return 0;
    r->pos = r->scan = (size_t)(p + 1 - r->buf);
    r->line++;
    return 1;
}

/* Next data row of a text stream, skipping blank and comment lines. */
static int text_row(rtq_reader *r, double *row)
{
    if (!r->pending && !r->allow_text && fast_row(r, row))
        return r->check_x ? check_x(r, row[0], 0) : RTQ_SUCCESS;
    for (;;) {
        char *s, *p, *e;
        size_t len;
        if (r->pending) {
            s = r->pending;
            len = r->pending_len;
            r->pending = NULL;
        } else {
            int st = next_line(r, &s, &len);
            if (st)
                return st;
        }
        for (p = s, e = s + len; p < e && is_blank(*p); p++)
            ;
        if (p == e)
            continue;
        if (*p == '#') {
            if (p + 1 < e && p[1] == '@')
                return rtq_error(RTQ_EDATA, "header line after data rows (%s:%zu)",
                                 r->name, r->line);
            continue;
        }
        if (r->allow_text)
            memset(r->cells, 0, r->ncols * sizeof *r->cells);
        return parse_cells(r, p, (size_t)(e - p), row);
    }
}

/* ------------------------------------------------------- binary rows */

static void swap_if_big_endian(double *v, size_t n)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    size_t i;
    for (i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &v[i], sizeof b);
        b = __builtin_bswap64(b);
        memcpy(&v[i], &b, sizeof b);
    }
#else
    (void)v;
    (void)n;
#endif
}

/* 1 if column 0 of every row passes check_x, recording the last x; a
 * branch-free scan (x > previous and x < inf is false for a NaN and for
 * -inf too), so that check_x runs per row only to find a bad one. */
static int x_increasing(rtq_reader *r, const double *rows, size_t nrows)
{
    size_t i, nc = r->ncols;
    double prev = r->have_x ? r->last_x : -INFINITY;
    int ok = 1;

    for (i = 0; i < nrows; i++) {
        double x = rows[i * nc];
        ok &= (x > prev) & (x < INFINITY);
        prev = x;
    }
    if (ok && nrows > 0) {
        r->last_x = prev;
        r->have_x = 1;
    }
    return ok;
}

/* The inf and x checks over nrows binary rows; *good = rows that passed. */
static int check_binary(rtq_reader *r, const double *rows, size_t nrows, size_t *good)
{
    size_t i, j, nc = r->ncols;
    int st;

    int any_inf = rtq_any_inf(rows, nrows * nc);   /* a vector scan first */
    if (!any_inf && (!r->check_x || x_increasing(r, rows, nrows))) {
        *good = nrows;
        return RTQ_SUCCESS;
    }
    for (i = 0; i < nrows; i++) {
        const double *v = rows + i * nc;
        for (j = 0; any_inf && j < nc; j++)
            if (isinf(v[j])) {
                *good = i;
                return rtq_error(RTQ_EDATA, "infinite value in column %s, row %zu (%s)",
                                 rtq_header_column(r->h, j), r->rows + i + 1, r->name);
            }
        if (r->check_x && (st = check_x(r, v[0], r->rows + i + 1))) {
            *good = i;
            return st;
        }
    }
    *good = nrows;
    return RTQ_SUCCESS;
}

static int binary_rows(rtq_reader *r, double *rows, size_t maxrows, size_t *nread)
{
    size_t rowbytes = r->ncols * sizeof(double), want = maxrows * rowbytes;
    size_t got = 0, full, rest, good;
    char *dst = (char *)rows;
    int st;

    if (r->pos < r->end) {                 /* bytes read along with the header */
        got = r->end - r->pos < want ? r->end - r->pos : want;
        memcpy(dst, r->buf + r->pos, got);
        r->pos += got;
    }
    while (got < want && !r->eof) {
        size_t n = fread(dst + got, 1, want - got, r->f);
        got += n;
        if (got < want) {
            if (ferror(r->f))
                return read_error(r);
            r->eof = 1;
        }
    }
    full = got / rowbytes;
    rest = got % rowbytes;
    swap_if_big_endian(rows, full * r->ncols);
    st = check_binary(r, rows, full, &good);
    *nread = good;
    r->rows += good;
    if (st)
        return st;
    if (rest)
        return rtq_error(RTQ_EDATA, "truncated binary stream: %zu bytes after row %zu (%s)",
                         rest, r->rows, r->name);
    return RTQ_SUCCESS;
}

/* -------------------------------------------------------------- read */

int rtq_reader_read(rtq_reader *r, double *rows, size_t maxrows, size_t *nread)
{
    size_t i;
    int st = RTQ_SUCCESS;

    *nread = 0;
    if (r->status)
        return r->status;
    if (r->binary) {
        st = binary_rows(r, rows, maxrows, nread);
    } else {
        for (i = 0; i < maxrows; i++) {
            st = text_row(r, rows + i * r->ncols);
            if (st)
                break;
        }
        *nread = i;
        r->rows += i;
        if (st == RTQ_EOF)
            st = RTQ_SUCCESS;
    }
    r->status = st;
    return st;
}

int rtq_reader_read_row(rtq_reader *r, double *row)
{
    size_t n = 0;
    int st;

    if (r->status)
        return r->status;
    if (r->binary) {
        st = binary_rows(r, row, 1, &n);
        if (st == RTQ_SUCCESS && n == 0)
            return RTQ_EOF;
    } else {
        st = text_row(r, row);
        if (st == RTQ_EOF)
            return RTQ_EOF;
        if (st == RTQ_SUCCESS)
            r->rows++;
    }
    r->status = st;
    return st;
}
