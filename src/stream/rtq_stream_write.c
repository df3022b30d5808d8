/* rtq_stream_write.c — the stream writer (format: docs/stream.md).
 *
 * Output goes through one big buffer and fwrite(); binary blocks of
 * BINARY_DIRECT bytes or more go straight to fwrite().  Numeric text rows
 * are formatted into the buffer as many per call of rtq_number_format_rows
 * as it holds.  The first write error is kept and
 * returned by every later call, and by rtq_writer_close at the latest.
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

#define WRITE_BUF (1u << 20)
/* Binary rows: blocks from BINARY_DIRECT bytes on go straight to fwrite,
 * smaller ones are gathered in the first BINARY_BUF bytes of the buffer.
 * Copying every block into the whole buffer first touched its 256 pages
 * (a page fault is 15-50 us on a virtual machine: 4-12 ms of a short run)
 * and copied every byte once more; text needs the whole buffer. */
#define BINARY_DIRECT (32u << 10)
#define BINARY_BUF (64u << 10)

struct rtq_writer {
    FILE *f;
    char *name;
    rtq_header *h;
    size_t ncols;
    enum rtq_encoding enc;  /* RTQ_TEXT, RTQ_BINARY, RTQ_CSV or RTQ_TSV */
    char sep;               /* cell separator of text rows */
    int units_in_names;     /* CSV/TSV: "name [unit]" in the names row */
    int table;
    char *buf;
    size_t cap, len;
    size_t rows;            /* rows written */
    int err;                /* first write error (sticky) */
    char errmsg[512];       /* its detail, repeated by rtq_writer_close */
};

static int write_error(rtq_writer *w)
{
    if (!w->err) {
        snprintf(w->errmsg, sizeof w->errmsg, "write error: %s (%s)",
                 strerror(errno), w->name);
        w->err = RTQ_EIO;
    }
    return rtq_error(w->err, "%s", w->errmsg);
}

static int put(rtq_writer *w, const void *p, size_t n)
{
    if (n && fwrite(p, 1, n, w->f) != n)
        return write_error(w);
    return RTQ_SUCCESS;
}

static int flush_buf(rtq_writer *w)
{
    size_t n = w->len;

    w->len = 0;
    return w->err ? w->err : put(w, w->buf, n);
}

/* Room for need more bytes in the buffer. */
static int reserve(rtq_writer *w, size_t need)
{
    int st;

    if (w->cap - w->len >= need)
        return RTQ_SUCCESS;
    if ((st = flush_buf(w)) != RTQ_SUCCESS)
        return st;
    if (w->cap < need) {
        char *nb = realloc(w->buf, need);
        if (!nb)
            return rtq_error(RTQ_ENOMEM, "out of memory writing %s", w->name);
        w->buf = nb;
        w->cap = need;
    }
    return RTQ_SUCCESS;
}

/* One line a b c d + LF into the buffer. */
static int put_line(rtq_writer *w, const char *a, const char *b, const char *c,
                    const char *d)
{
    const char *part[4] = { a, b, c, d };
    size_t len[4], total = 1, i;
    int st;

    for (i = 0; i < 4; i++)
        total += len[i] = strlen(part[i]);
    if ((st = reserve(w, total)) != RTQ_SUCCESS)
        return st;
    for (i = 0; i < 4; i++) {
        memcpy(w->buf + w->len, part[i], len[i]);
        w->len += len[i];
    }
    w->buf[w->len++] = '\n';
    return RTQ_SUCCESS;
}

static int delimited(const rtq_writer *w)
{
    return w->enc == RTQ_CSV || w->enc == RTQ_TSV;
}

/* A CSV/TSV cell needs quotes when it holds the separator, a quote or a
 * line end (RFC 4180 §2.6). */
static int needs_quotes(const rtq_writer *w, const char *t)
{
    for (; *t; t++)
        if (*t == w->sep || *t == '"' || *t == '\n' || *t == '\r')
            return 1;
    return 0;
}

/* Bytes put_cell may write for t. */
static size_t cell_room(const char *t)
{
    return 2 * strlen(t) + 2;
}

/* Copy a text cell to o, quoted (quotes doubled) where it must be. */
static char *put_cell(const rtq_writer *w, char *o, const char *t)
{
    if (!delimited(w) || !needs_quotes(w, t)) {
        size_t l = strlen(t);
        memcpy(o, t, l);
        return o + l;
    }
    *o++ = '"';
    for (; *t; t++) {
        if (*t == '"')
            *o++ = '"';
        *o++ = *t;
    }
    *o++ = '"';
    return o;
}

/* The names row of a CSV/TSV export, instead of the stream header. */
static int write_names(rtq_writer *w)
{
    size_t j, need = 1;
    char *o;
    int st;

    for (j = 0; j < w->ncols; j++)
        need += cell_room(rtq_header_column(w->h, j)) +
                cell_room(rtq_header_unit(w->h, j)) + 4;
    if ((st = reserve(w, need)) != RTQ_SUCCESS)
        return st;
    o = w->buf + w->len;
    for (j = 0; j < w->ncols; j++) {
        const char *col = rtq_header_column(w->h, j);
        const char *unit = rtq_header_unit(w->h, j);
        int with_unit = w->units_in_names && *unit && strcmp(unit, "-") != 0;
        size_t len = strlen(col) + (with_unit ? strlen(unit) + 3 : 0) + 1;
        char *name = malloc(len);
        if (!name)
            return rtq_error(RTQ_ENOMEM, "out of memory writing %s", w->name);
        if (with_unit)
            snprintf(name, len, "%s [%s]", col, unit);
        else
            snprintf(name, len, "%s", col);
        if (j)
            *o++ = w->sep;
        o = put_cell(w, o, name);
        free(name);
    }
    *o++ = '\n';
    w->len = (size_t)(o - w->buf);
    return RTQ_SUCCESS;
}

static int write_header(rtq_writer *w)
{
    size_t i, n = rtq_header_nentries(w->h);
    int st;

    if (delimited(w))
        return write_names(w);
    st = put_line(w, "#@rtq 1", "", "", "");

    for (i = 0; i < n && !st; i++) {
        const char *k = rtq_header_entry_key(w->h, i);
        const char *v = rtq_header_entry_value(w->h, i);
        if (k)
            st = put_line(w, "#@", k, "=", v);
        else
            st = put_line(w, *v ? "# " : "#", v, "", "");
    }
    if (!st && w->enc == RTQ_BINARY)
        st = put_line(w, "#@encoding=f64le\n#@end", "", "", "");
    return st;
}

int rtq_writer_open(FILE *f, const char *name, const rtq_header *h,
                    enum rtq_encoding enc, rtq_writer **out)
{
    rtq_writer *w;
    const char *kind;
    int st;

    if (!out)
        return rtq_error(RTQ_EINVAL, "no writer given");
    *out = NULL;
    name = name ? name : "stdout";
    int units_in_names = (enc & RTQ_UNITS_IN_NAMES) != 0;
    enc = (enum rtq_encoding)((unsigned)enc & ~(unsigned)RTQ_UNITS_IN_NAMES);
    if (!f || !h || enc < RTQ_TEXT || enc > RTQ_TSV ||
        (units_in_names && enc != RTQ_CSV && enc != RTQ_TSV))
        return rtq_error(RTQ_EINVAL, "bad arguments opening writer (%s)", name);
    if ((st = rtq_header_validate(h)) != RTQ_SUCCESS) {
        char msg[900];
        snprintf(msg, sizeof msg, "%s", rtq_error_message());
        return rtq_error(st, "%s (%s)", msg, name);
    }
    w = calloc(1, sizeof *w);
    if (!w)
        return rtq_error(RTQ_ENOMEM, "out of memory opening %s", name);
    w->f = f;
    w->enc = enc;
    w->sep = enc == RTQ_CSV ? ',' : enc == RTQ_TSV ? '\t' : ' ';
    w->units_in_names = units_in_names;
    w->name = strdup(name);
    rtq_header_copy(h, &w->h);
    w->cap = WRITE_BUF;
    w->buf = malloc(w->cap);
    if (!w->name || !w->h || !w->buf) {
        rtq_writer_close(w);
        return rtq_error(RTQ_ENOMEM, "out of memory opening %s", name);
    }
    if (rtq_header_get(w->h, "encoding"))
        rtq_header_remove(w->h, "encoding");
    w->ncols = rtq_header_ncols(w->h);
    kind = rtq_header_kind(w->h);
    w->table = kind && strcmp(kind, "table") == 0;
    if ((st = write_header(w)) != RTQ_SUCCESS) {
        rtq_writer_close(w);
        return st;
    }
    *out = w;
    return RTQ_SUCCESS;
}

int rtq_writer_close(rtq_writer *w)
{
    int st;

    if (!w)
        return RTQ_SUCCESS;
    st = w->buf ? flush_buf(w) : w->err;
    if (!st && w->f && (fflush(w->f) != 0 || ferror(w->f)))
        st = write_error(w);
    if (w->err)
        rtq_error(w->err, "%s", w->errmsg);
    rtq_header_free(w->h);
    free(w->name);
    free(w->buf);
    free(w);
    return st;
}

/* First infinite value in row, or -1. */
static long find_inf(const double *row, size_t n)
{
    size_t j;

    for (j = 0; j < n; j++)
        if (isinf(row[j]))
            return (long)j;
    return -1;
}

static int inf_error(rtq_writer *w, long col)
{
    return rtq_error(RTQ_ENUMERIC, "infinite value in column %s, row %zu (%s)",
                     rtq_header_column(w->h, (size_t)col), w->rows + 1, w->name);
}

/* Numeric rows of a text stream (a gap is "nan" there): as many rows per
 * call of the formatter as the buffer holds, after one vector scan for
 * infinities; the rows before an infinite value are written. */
static int number_rows(rtq_writer *w, const double *rows, size_t nrows)
{
    size_t nc = w->ncols, room = nc * RTQ_NUMBER_BUFSIZE + 1;   /* per row */
    int st;

    while (nrows > 0) {
        size_t k, good = 0;
        long col = -1;
        char *o;
        if ((st = reserve(w, room)) != RTQ_SUCCESS)
            return st;
        k = (w->cap - w->len) / room;
        k = k < nrows ? k : nrows;
        if (rtq_any_inf(rows, k * nc))
            for (; good < k && (col = find_inf(rows + good * nc, nc)) < 0; good++)
                ;
        else
            good = k;
        o = rtq_number_format_rows(rows, good, nc, w->sep, w->buf + w->len);
        w->len = (size_t)(o - w->buf);
        w->rows += good;
        if (col >= 0)
            return inf_error(w, col);
        rows += good * nc;
        nrows -= good;
    }
    return RTQ_SUCCESS;
}

/* One text row; text (may be NULL) replaces numeric cells. A gap is
 * "nan" in a stream and an empty cell in a CSV/TSV export. */
static int text_row(rtq_writer *w, const double *row, const char *const *text)
{
    size_t j, need = w->ncols * (RTQ_NUMBER_BUFSIZE + 1) + 1;
    char *o;
    int st;

    if (!text && !delimited(w))
        return number_rows(w, row, 1);

    for (j = 0; j < w->ncols; j++) {
        if (text && text[j])
            need += cell_room(text[j]);
        else if (isinf(row[j]))
            return inf_error(w, (long)j);
    }
    if ((st = reserve(w, need)) != RTQ_SUCCESS)
        return st;
    o = w->buf + w->len;
    for (j = 0; j < w->ncols; j++) {
        if (j)
            *o++ = w->sep;
        if (text && text[j])
            o = put_cell(w, o, text[j]);
        else if (!(isnan(row[j]) && delimited(w)))
            o += rtq_number_format(row[j], o);
    }
    *o++ = '\n';
    w->len = (size_t)(o - w->buf);
    w->rows++;
    return RTQ_SUCCESS;
}

/* Binary rows: copied to the buffer, or written directly when large. */
static int binary_block(rtq_writer *w, const double *rows, size_t nrows)
{
    size_t n = nrows * w->ncols * sizeof(double);
    int st;

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    size_t i;
    for (i = 0; i < nrows * w->ncols; i++) {
        uint64_t b;
        if ((st = reserve(w, sizeof b)) != RTQ_SUCCESS)
            return st;
        memcpy(&b, &rows[i], sizeof b);
        b = __builtin_bswap64(b);
        memcpy(w->buf + w->len, &b, sizeof b);
        w->len += sizeof b;
    }
    (void)n;
#else
    if (n < BINARY_DIRECT) {
        if (w->len + n > BINARY_BUF && (st = flush_buf(w)) != RTQ_SUCCESS)
            return st;
        if ((st = reserve(w, n)) != RTQ_SUCCESS)
            return st;
        memcpy(w->buf + w->len, rows, n);
        w->len += n;
    } else if ((st = flush_buf(w)) != RTQ_SUCCESS || (st = put(w, rows, n))) {
        return st;
    }
#endif
    w->rows += nrows;
    return RTQ_SUCCESS;
}

static int binary_rows(rtq_writer *w, const double *rows, size_t nrows)
{
    size_t i;
    long col = -1;
    int st;

    if (!rtq_any_inf(rows, nrows * w->ncols))      /* one vector scan first */
        return binary_block(w, rows, nrows);
    for (i = 0; i < nrows && col < 0; i++)
        col = find_inf(rows + i * w->ncols, w->ncols);
    if (col >= 0)
        i--;                            /* rows before the bad one are written */
    if ((st = binary_block(w, rows, i)) != RTQ_SUCCESS)
        return st;
    return col >= 0 ? inf_error(w, col) : RTQ_SUCCESS;
}

int rtq_writer_write(rtq_writer *w, const double *rows, size_t nrows)
{
    size_t i;
    int st = RTQ_SUCCESS;

    if (w->err)
        return write_error(w);
    if (w->enc == RTQ_BINARY)
        return binary_rows(w, rows, nrows);
    if (w->enc == RTQ_TEXT)
        return number_rows(w, rows, nrows);
    for (i = 0; i < nrows && !st; i++)
        st = text_row(w, rows + i * w->ncols, NULL);
    return st;
}

int rtq_writer_write_row(rtq_writer *w, const double *row)
{
    return rtq_writer_write(w, row, 1);
}

static int valid_cell(const char *t)
{
    return *t && *t != '#' && !strpbrk(t, " \t\n\r");
}

int rtq_writer_write_cells(rtq_writer *w, const double *row,
                           const char *const *text)
{
    size_t j;

    if (w->err)
        return write_error(w);
    if (w->enc == RTQ_BINARY)
        return rtq_error(RTQ_EINVAL, "text cells cannot be written to a binary stream (%s)",
                         w->name);
    if (!text)
        return text_row(w, row, NULL);
    if (!w->table)
        return rtq_error(RTQ_EINVAL, "text cells are only allowed in kind=table (%s)",
                         w->name);
    for (j = 0; j < w->ncols; j++)
        if (text[j] && !valid_cell(text[j]))
            return rtq_error(RTQ_EINVAL,
                             "bad text cell '%s' in column %s: must be non-empty, "
                             "without blanks, not starting with '#' (%s)",
                             text[j], rtq_header_column(w->h, j), w->name);
    return text_row(w, row, text);
}
