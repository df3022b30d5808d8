/* test_number_shortest.c — the shortest round-trip formatter and the fast
 * parser of rtq_number.c on millions of doubles and decimal strings.
 *
 * Formatting (Ryu): for every double tested,
 *   1. the text reads back (strtod, C locale, and rtq_number_parse) to the
 *      identical bits;
 *   2. no shorter decimal reads back: with n the number of digits printed,
 *      the two (n-1)-digit decimals on either side of x (the one printf's
 *      %.*e rounds to and its neighbour towards x) both read back to other
 *      doubles; every shorter decimal lies outside them, so none reads back;
 *   3. of the n-digit decimals it is the nearest: printf's correctly rounded
 *      n digits, when they read back, are the digits printed;
 *   4. the layout is printf's %.Pg, P = max(15, n), whenever that prints
 *      the same digits;
 * and on a sample, the digit count is never above the one of the search
 * "smallest p in 1..17 such that %.pg reads back" (it is below it only at
 * powers of two, where the gap below x is half the gap above).
 * Doubles: uniform random bit patterns (all exponents, both signs), random
 * subnormals, every binary exponent with random mantissas, every power of
 * two and its neighbours, powers of ten and their neighbours, integers.
 *
 * Parsing (Clinger / Eisel-Lemire / strtod): random decimal strings of
 * every length and exponent, 17- and 16-digit prints of random doubles, and
 * 19-digit decimals next to midpoints between doubles (the cases the fast
 * path must hand on) parse to strtod's bits; rtq_number_parse_cell agrees
 * with rtq_number_parse on cells followed by blanks or garbage.
 *
 * Run time: about 2 s on an idle machine by default (RTQ_NUMBER_N = 3000000
 * random doubles, a sixteenth of them and 30 per binary exponent checked in
 * full, N/12 random decimal strings parsed; a quarter of that under the
 * sanitizers).  The long run: RTQ_NUMBER_N=300000000 (about 100 times the
 * default: some minutes).
 */
#include "rtq_number.h"
#include "rtq_error.h"
#include "rtq_test.h"
#include "rtq_test_bits.h"

#include <float.h>
#include <inttypes.h>
#include <locale.h>
#include <stdint.h>

static uint64_t rng_state = 0x2545f4914f6cdd1du;

static uint64_t rnd(void)
{
    return rtq_test_xorshift(&rng_state);
}

#define from_bits rtq_test_from_bits
#define to_bits rtq_test_to_bits

static locale_t c_loc;

static double c_strtod(const char *s)
{
    return strtod_l(s, NULL, c_loc);
}

struct counts {
    long tested, full, round_trip, shorter, nearest, layout, search, below_search;
    long layout_skipped;
};

static struct counts cnt;
static int shown;

static void show(const char *what, double x, const char *s)
{
    if (shown++ < 10)
        fprintf(stderr, "  %s: %a printed \"%s\"\n", what, x, s);
}

/* The k-digit decimal D * 10^X (10^(k-1) <= D < 10^k) from printf's %.*e. */
static void printf_digits(double x, int k, uint64_t *d, int *xp)
{
    char b[64], *p = b, *e;
    uint64_t v = 0;

    snprintf(b, sizeof b, "%.*e", k - 1, fabs(x));
    for (; *p && *p != 'e'; p++)
        if (*p >= '0' && *p <= '9')
            v = v * 10 + (uint64_t)(*p - '0');
    e = p + 1;
    *d = v;
    *xp = atoi(e) - (k - 1);
}

static uint64_t pow10_u(int k)
{
    uint64_t p = 1;
    while (k-- > 0)
        p *= 10;
    return p;
}

/* D * 10^X as a double (sign of x), via strtod. */
static double decimal_value(double x, uint64_t d, int xp)
{
    char b[64];
    snprintf(b, sizeof b, "%s%" PRIu64 "e%d", signbit(x) ? "-" : "", d, xp);
    return c_strtod(b);
}

/* The k-digit neighbour of D * 10^X one unit towards x. */
static void neighbour(double x, int k, uint64_t *d, int *xp)
{
    double v = decimal_value(x, *d, *xp);
    int up = fabs(v) < fabs(x);

    if (up) {
        if (++*d == pow10_u(k)) {
            *d = pow10_u(k - 1);
            ++*xp;
        }
    } else if (--*d < pow10_u(k - 1)) {
        *d = pow10_u(k) - 1;
        --*xp;
    }
}

/* The significant digits of a printed number as an integer, and their
 * count (the zeros that end an integer such as "100" are not digits). */
static uint64_t text_digits(const char *s, int *n)
{
    uint64_t v = 0;
    int started = 0, zeros = 0;

    *n = 0;
    for (; *s && *s != 'e'; s++) {
        if (*s < '0' || *s > '9')
            continue;
        started |= *s != '0';
        if (!started)
            continue;
        if (*s == '0') {
            zeros++;                        /* kept back until a nonzero digit */
            continue;
        }
        for (; zeros > 0; zeros--, ++*n)
            v *= 10;
        v = v * 10 + (uint64_t)(*s - '0');
        ++*n;
    }
    return v;
}

/* Conditions 2-4 of the file comment. */
static void check_full(double x, const char *s, uint64_t digits, int n)
{
    uint64_t d;
    int xp;

    cnt.full++;
    if (text_digits(s, &xp) != digits) {
        cnt.nearest++;
        show("text and rtq_number_shortest differ", x, s);
    }
    if (n > 1) {                            /* 2: no n-1 digit decimal reads back */
        printf_digits(x, n - 1, &d, &xp);
        if (decimal_value(x, d, xp) == x) {
            cnt.shorter++;
            show("a shorter decimal reads back", x, s);
        } else {
            neighbour(x, n - 1, &d, &xp);
            if (decimal_value(x, d, xp) == x) {
                cnt.shorter++;
                show("a shorter decimal (other side) reads back", x, s);
            }
        }
    }
    printf_digits(x, n, &d, &xp);           /* 3: the nearest n-digit decimal */
    if (decimal_value(x, d, xp) == x) {
        if (d != digits) {
            cnt.nearest++;
            show("not the nearest shortest decimal", x, s);
        } else {
            char ref[64];                   /* 4: printf's layout */
            locale_t old = uselocale(c_loc);
            if (fabs(x) >= DBL_MIN)
                snprintf(ref, sizeof ref, "%.*g", n > 15 ? n : 15, x);
            else                            /* %.15g would print 15 digits */
                snprintf(ref, sizeof ref, "%.*e", n - 1, x);
            uselocale(old);
            if (strcmp(ref, s) != 0) {
                cnt.layout++;
                show("layout differs from %.Pg", x, s);
            }
        }
    } else {
        cnt.layout_skipped++;               /* asymmetric gap: the other one */
        neighbour(x, n, &d, &xp);
        if (d != digits) {
            cnt.nearest++;
            show("not the n-digit neighbour", x, s);
        }
    }
}

/* The old definition of shortest: smallest p with %.pg reading back. */
static void check_search(double x, const char *s, int n)
{
    char b[64];
    int p;
    locale_t old = uselocale(c_loc);

    for (p = 1; p <= 17; p++) {
        snprintf(b, sizeof b, "%.*g", p, x);
        if (c_strtod(b) == x)
            break;
    }
    uselocale(old);
    cnt.search++;
    if (n > p) {
        cnt.below_search++;                 /* counted as a failure */
        show("longer than the %.pg search", x, s);
    }
}

/* Format x and run the checks; full: conditions 2-4, search: the %g search. */
static void check(double x, int full, int search)
{
    char s[RTQ_NUMBER_BUFSIZE];
    size_t len = rtq_number_format(x, s);
    uint64_t digits = 0;
    int exp10 = 0, n;
    double back = 0, libc;

    cnt.tested++;
    if (!isfinite(x))
        return;
    libc = c_strtod(s);
    if (len != strlen(s) || to_bits(libc) != to_bits(x) ||
        rtq_number_parse(s, len, &back) != RTQ_SUCCESS || to_bits(back) != to_bits(x)) {
        cnt.round_trip++;
        show("does not read back", x, s);
        return;
    }
    if (x == 0)
        return;
    rtq_number_shortest(x, &digits, &exp10);
    text_digits(s, &n);
    if (full)
        check_full(x, s, digits, n);
    if (search)
        check_search(x, s, n);
}

/* A random decimal of nd significant digits with its point anywhere in
 * or around them ("0.00ddd", "dd.ddd", "ddd000"), as text. */
static void random_decimal_digits(char *s, int nd)
{
    int i, shift = (int)(rnd() % 24) - 12;
    char *o = s;

    for (i = 0; i < nd; i++)
        *o++ = (char)('0' + (i == 0 ? 1 + rnd() % 9 : rnd() % 10));
    sprintf(o, "e%d", shift);
}

static long sample_size(void)
{
    const char *v = getenv("RTQ_NUMBER_N"), *san = getenv("RTQ_SANITIZE");
    long n = v ? atol(v) : 3000000;

    if (!v && san && strcmp(san, "ON") == 0)
        n /= 4;                             /* the sanitizers are slow */
    return n > 1000 ? n : 1000;
}

static void test_format_random(long n)
{
    long i;

    for (i = 0; i < n; i++) {
        uint64_t b = rnd();
        if (i % 32 == 1)                    /* subnormals */
            b &= UINT64_C(0x800fffffffffffff);
        check(from_bits(b), i % 32 <= 1, i % 512 == 0);
    }
}

static void test_format_exponents(long per)
{
    long i;
    uint64_t e;

    for (e = 0; e < 2047; e++)
        for (i = 0; i < per; i++) {
            uint64_t b = (e << 52) | (rnd() & ((UINT64_C(1) << 52) - 1));
            check(from_bits(b), 1, i == 0);
        }
}

static void test_format_structured(void)
{
    uint64_t e, k;
    int p;

    for (e = 0; e < 2047; e++) {            /* powers of two and neighbours */
        uint64_t b = e << 52;
        for (k = 0; k < 3; k++) {
            if (b + k < (UINT64_C(0x7ff) << 52))
                check(from_bits(b + k), 1, 1);
            if (b >= k + 1)
                check(from_bits(b - k - 1), 1, 1);
        }
    }
    for (p = -325; p <= 309; p++) {         /* powers of ten and neighbours */
        char s[32];
        double x;
        snprintf(s, sizeof s, "1e%d", p);
        x = c_strtod(s);
        check(x, 1, 1);
        check(nextafter(x, 0), 1, 1);
        check(nextafter(x, INFINITY), 1, 1);
        check(-x, 1, 1);
    }
    for (k = 0; k < 100000; k++) {          /* integers */
        check((double)k, k % 64 == 0, 0);
        check((double)(rnd() >> 11), k % 4 == 0, 0);
        check((double)(rnd() >> (rnd() % 64)), k % 4 == 0, 0);
    }
    check(0.0, 1, 1);
    check(-0.0, 1, 1);
    check(DBL_MAX, 1, 1);
    check(DBL_MIN, 1, 1);
    check(from_bits(1), 1, 1);
    check(from_bits(UINT64_C(0x000fffffffffffff)), 1, 1);
    check(DBL_EPSILON, 1, 1);
    check(1 + DBL_EPSILON, 1, 1);
    check(9007199254740991.0, 1, 1);
    check(9007199254740992.0, 1, 1);
    check(9007199254740994.0, 1, 1);
}

static void test_format_examples(void)
{
    const struct { double x; const char *s; } t[] = {
        { 5e-324, "5e-324" }, { 1e-323, "1e-323" }, { 2.2250738585072014e-308, "2.2250738585072014e-308" },
        { 2.225073858507201e-308, "2.225073858507201e-308" }, { 9007199254740992.0, "9007199254740992" },
        { 1e21, "1e+21" }, { 123456789012345.0, "123456789012345" }, { 1234567890123456.0, "1234567890123456" },
        { 12345678901234568.0, "12345678901234568" }, { 0.1, "0.1" }, { 1.5e-5, "1.5e-05" },
        { 2.0, "2" }, { 1024.0, "1024" }, { 0.3, "0.3" }, { 2.5e300, "2.5e+300" },
        /* a power of two where the gap below is half the gap above: 9.86e-32
         * reads back, although printf's 16 digits 9.860761315262648e-32
         * are the nearest; the %.pg search gives 17 digits */
        { 0x1p-103, "9.860761315262648e-32" },
    };
    char buf[RTQ_NUMBER_BUFSIZE];
    size_t i;

    for (i = 0; i < sizeof t / sizeof t[0]; i++) {
        rtq_number_format(t[i].x, buf);
        rtq_test_str(buf, t[i].s, "shortest text");
    }
}

/* Doubles that are exactly short decimals (the formatter's path without
 * Ryu: k * 2^-j, grid positions such as 1234.75, integers times powers of
 * ten, decimals of up to 15 digits read back) and their neighbours (which
 * must leave that path), all fully checked. */
static void test_format_short_decimals(long n)
{
    long i;

    for (i = 0; i < n; i++) {
        uint64_t k = rnd() >> (11 + rnd() % 53);
        int j = (int)(rnd() % 40);
        double x = ldexp((double)k, -j);
        char s[40];
        check(x, 1, i % 16 == 0);
        check(-x, 0, 0);
        check(nextafter(x, INFINITY), 1, 0);
        check((double)(rnd() % 100000) * pow(10, (double)(rnd() % 12)), 1, 0);
        random_decimal_digits(s, 1 + (int)(rnd() % 15));
        check(c_strtod(s), 1, 0);
    }
}

/* Every integer 10^8 <= N < 2 * 10^8 prints as itself: its 9 digits go
 * through the eight-digit conversion with each value below 10^8 (every
 * seventh under the sanitizers). */
static void test_format_eight_digits(void)
{
    const char *san = getenv("RTQ_SANITIZE");
    uint32_t step = san && strcmp(san, "ON") == 0 ? 7 : 1, v, k;
    long bad = 0;
    char want[16] = "100000000", got[RTQ_NUMBER_BUFSIZE];

    for (v = 0; v < 100000000u; v += step) {
        rtq_number_format(100000000.0 + v, got);
        if (memcmp(want, got, 10) != 0 && bad++ < 10)
            fprintf(stderr, "  %s printed \"%s\"\n", want, got);
        for (k = 0; k < step; k++) {        /* want + 1, decimal */
            int i = 8;
            while (want[i] == '9')
                want[i--] = '0';
            want[i]++;
        }
    }
    rtq_test_int(bad, 0, "every 9-digit integer 1xxxxxxxx prints as itself");
}

/* rtq_number_format_rows gives the bytes of rtq_number_format joined by the
 * separator, rows ended by LF, whatever the values (specials included)
 * and the number of columns. */
static void test_format_rows(void)
{
    const double special[] = { 0.0, -0.0, NAN, -NAN, INFINITY, -INFINITY, 5e-324,
                               0.25, 1e21, -1e-5, 123456.75, 1e15, 9007199254740993.0 };
    double v[7 * 50];
    char got[7 * 50 * RTQ_NUMBER_BUFSIZE + 50], want[sizeof got], *o, *w;
    size_t ncols, i, bad = 0;

    for (ncols = 1; ncols <= 7; ncols++) {
        size_t nrows = 50 - ncols, r, c;
        for (i = 0; i < nrows * ncols; i++)
            v[i] = rnd() % 3 ? from_bits(rnd())
                             : special[rnd() % (sizeof special / sizeof special[0])];
        o = rtq_number_format_rows(v, nrows, ncols, ncols == 3 ? '\t' : ' ', got);
        w = want;
        for (r = 0; r < nrows; r++)
            for (c = 0; c < ncols; c++) {
                w += rtq_number_format(v[r * ncols + c], w);
                *w++ = c + 1 < ncols ? (ncols == 3 ? '\t' : ' ') : '\n';
            }
        if (o - got != w - want || memcmp(got, want, (size_t)(w - want)) != 0)
            bad++;
    }
    o = rtq_number_format_rows(v, 0, 5, ' ', got);
    rtq_test_true(o == got, "no rows, no bytes");
    rtq_test_int((long)bad, 0, "format_rows is format joined, for 1..7 columns");
}

/* ---------------------------------------------------------------- parse */

static long parse_fails, plain_decided;

static void parse_check(const char *s)
{
    double a = -1, b = c_strtod(s);
    const char *stop = NULL;
    char cell[96];
    size_t n = strlen(s);

    if (rtq_number_parse(s, n, &a) != RTQ_SUCCESS || to_bits(a) != to_bits(b)) {
        if (parse_fails++ < 10)
            fprintf(stderr, "  parse(\"%s\") = %a, strtod %a\n", s, a, b);
        return;
    }
    snprintf(cell, sizeof cell, "%s \t1", s);  /* a cell followed by blanks */
    a = -1;
    if (rtq_number_parse_cell(cell, cell + strlen(cell), &a, &stop) != RTQ_SUCCESS ||
        to_bits(a) != to_bits(b) || stop != cell + n) {
        if (parse_fails++ < 10)
            fprintf(stderr, "  parse_cell(\"%s\") = %a, strtod %a\n", cell, a, b);
    }
    {                                           /* far from the end: the */
        char padded[160];                       /* wide digit scan */
        snprintf(padded, sizeof padded, "%s %64s", s, "x");
        a = -1;
        if (rtq_number_parse_plain(padded, padded + strlen(padded), &a, &stop) == RTQ_SUCCESS &&
            (to_bits(a) != to_bits(b) || stop != padded + n) && parse_fails++ < 10)
            fprintf(stderr, "  parse_plain(\"%s\" + blanks) = %a, strtod %a\n", s, a, b);
    }
    a = -1;                                     /* the reader's fast path */
    if (rtq_number_parse_plain(cell, cell + strlen(cell), &a, &stop) == RTQ_SUCCESS) {
        plain_decided++;
        if (to_bits(a) != to_bits(b) || stop != cell + n) {
            if (parse_fails++ < 10)
                fprintf(stderr, "  parse_plain(\"%s\") = %a, strtod %a\n", cell, a, b);
        }
    }
}

/* nd random digits, a point somewhere (or none), an exponent maybe. */
static void random_decimal(char *s, int nd, int emin, int emax)
{
    int i, dot = (int)(rnd() % (uint64_t)(nd + 2));
    char *o = s;

    if (rnd() & 1)
        *o++ = rnd() & 1 ? '-' : '+';
    for (i = 0; i < nd; i++) {
        if (i == dot)
            *o++ = '.';
        *o++ = (char)('0' + rnd() % 10);
    }
    if (emax > emin || rnd() % 4)
        sprintf(o, "e%d", emin + (int)(rnd() % (uint64_t)(emax - emin + 1)));
    else
        *o = '\0';
}

/* The 19-digit decimals next to the midpoint between x and its successor. */
static void midpoint_decimals(double x)
{
    long double mid = ((long double)x + (long double)nextafter(x, INFINITY)) / 2;
    char s[64], t[64];
    uint64_t d;
    int xp, k;

    if (!isfinite(mid))
        return;
    snprintf(s, sizeof s, "%.18Le", mid);   /* 19 digits, nearest */
    parse_check(s);
    d = 0;
    for (char *p = s; *p && *p != 'e'; p++)
        if (*p >= '0' && *p <= '9')
            d = d * 10 + (uint64_t)(*p - '0');
    xp = atoi(strchr(s, 'e') + 1) - 18;
    for (k = -2; k <= 2; k++) {
        snprintf(t, sizeof t, "%" PRIu64 "e%d", d + (uint64_t)k, xp);
        parse_check(t);
    }
    snprintf(s, sizeof s, "%.17Le", mid);   /* 18 digits */
    parse_check(s);
}

static void test_parse(long n)
{
    char s[96];
    long i;

    for (i = 0; i < n; i++) {
        double x = from_bits(rnd());
        switch (i % 8) {
        case 0:
            random_decimal(s, 1 + (int)(rnd() % 19), -345, 312);
            break;
        case 1:
            random_decimal(s, 15 + (int)(rnd() % 5), -30, 30);
            break;
        case 2:
            random_decimal(s, 20 + (int)(rnd() % 30), -360, 330);
            break;
        case 3:
            random_decimal(s, 1 + (int)(rnd() % 19), 0, 0);
            break;
        case 4:
            if (!isfinite(x))
                continue;
            snprintf(s, sizeof s, "%.17g", x);
            break;
        case 5:
            if (!isfinite(x))
                continue;
            snprintf(s, sizeof s, "%.16g", x * 1e-3);
            break;
        case 6:
            if (isfinite(x))
                midpoint_decimals(x);
            continue;
        default:                            /* irregularity-like magnitudes */
            snprintf(s, sizeof s, "%.17g", (double)(int64_t)(rnd() >> 1) * 1e-21);
            break;
        }
        parse_check(s);
    }
    rtq_test_int(parse_fails, 0, "random decimals parse as strtod");
    rtq_test_true(plain_decided > 0, "parse_plain decides most random decimals");
}

static void test_parse_cell(void)
{
    const char *cells[] = { "1e5x 2", "nan 1", "NaN", "-inf", "0x10 1", "1.5.", "abc def",
                            "1e", "1e+ 3", ".", "- 1", "+.5 e", "1,5 2", "7\t8", "9" };
    size_t i;

    for (i = 0; i < sizeof cells / sizeof cells[0]; i++) {
        const char *c = cells[i], *e = c + strlen(c), *stop = NULL, *t;
        double a = 42, b = 42;
        int sa, sb;
        for (t = c; t < e && *t != ' ' && *t != '\t'; t++)
            ;
        sa = rtq_number_parse_cell(c, e, &a, &stop);
        sb = rtq_number_parse(c, (size_t)(t - c), &b);
        rtq_test_true(sa == sb && stop == t && (sa || to_bits(a) == to_bits(b)),
                      "parse_cell agrees with parse on the cell");
    }
}

/* parse_plain: decided cells give strtod's bits and stop after the number;
 * the rest are refused, stop at the start or after the scanned number. */
static void test_parse_plain(void)
{
    const char *yes[] = { "0.000345584192064786 1", "-0.00016290994799305277\n",
                          "0.00000000000000000000000000012345678901234567", "00.5", "0.",
                          ".0", "5.", "0", "-0.0", "000123.25e-3x", "0.1234567890123456789",
                          "1234567890123456789", "2.842224131579679e-05\r\n", "+.5e3" };
    const char *no[] = { "1e400", "12345678901234567890", "0.12345678901234567891", "nan",
                         "-inf", ".", "- 1", "e5", "1e", "1e+", "4.9e-324", "" };
    size_t i;

    for (i = 0; i < sizeof yes / sizeof yes[0]; i++) {
        const char *c = yes[i], *e = c + strlen(c), *stop = NULL;
        char *end;
        double a = 42, b = strtod_l(c, &end, c_loc);
        int st = rtq_number_parse_plain(c, e, &a, &stop);
        rtq_test_true(st == RTQ_SUCCESS && to_bits(a) == to_bits(b) && stop == end,
                      "parse_plain reads a plain decimal as strtod");
    }
    for (i = 0; i < sizeof no / sizeof no[0]; i++) {
        const char *c = no[i], *stop = NULL;
        double a = 42;
        int st = rtq_number_parse_plain(c, c + strlen(c), &a, &stop);
        rtq_test_true(st == RTQ_EDATA && a == 42 && stop >= c && stop <= c + strlen(c),
                      "parse_plain leaves the rest to the general rules");
    }
    struct {
        const char *row;
        size_t n, read, end;        /* asked, read, offset of *stop */
    } rows[] = { { "  1.5 -0.25\t3e2 \r\n", 3, 3, 15 }, { "0 1\n", 2, 2, 3 },
                 { "1 2x 3\n", 3, 1, 1 }, { "1 2", 2, 1, 1 }, { "1 nan 3\n", 3, 1, 1 },
                 { "# 1 2\n", 2, 0, 0 }, { "\n", 1, 0, 0 }, { "1\r2\n", 2, 1, 1 },
                 { "4 5 6\n", 2, 2, 3 } };
    const double want[3] = { 1.5, -0.25, 300 };
    for (i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        const char *c = rows[i].row, *stop = NULL;
        double v[3] = { 0, 0, 0 };
        size_t got = rtq_number_parse_plain_row(c, c + strlen(c), v, rows[i].n, &stop);
        int ok = got == rows[i].read && stop == c + rows[i].end;
        if (i == 0)
            ok &= v[0] == want[0] && v[1] == want[1] && v[2] == want[2];
        if (!ok)
            fprintf(stderr, "  parse_plain_row(\"%s\"): %zu read, stop at %td\n", c, got,
                    stop - c);
        rtq_test_true(ok, "parse_plain_row reads the plain numbers of a row");
    }
}

int main(void)
{
    long n = sample_size();

    c_loc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    test_format_examples();
    test_format_structured();
    test_format_exponents(n / 100000 > 4 ? n / 100000 : 4);
    test_format_random(n);
    test_format_short_decimals(n / 200);
    printf("formatting: %ld doubles, %ld fully checked, %ld against the %%.pg search\n",
           cnt.tested, cnt.full, cnt.search);
    printf("  (%ld with printf's nearest n digits not reading back)\n", cnt.layout_skipped);
    rtq_test_int(cnt.round_trip, 0, "every printed double reads back bit-exactly");
    rtq_test_int(cnt.shorter, 0, "no shorter decimal reads back");
    rtq_test_int(cnt.nearest, 0, "the nearest of the shortest decimals");
    rtq_test_int(cnt.layout, 0, "layout of %.Pg, P = max(15, digits)");
    rtq_test_int(cnt.below_search, 0, "never longer than the %.pg search");
    test_format_eight_digits();
    test_format_rows();
    test_parse(n / 12);
    test_parse_cell();
    test_parse_plain();
    freelocale(c_loc);
    return rtq_test_summary();
}
