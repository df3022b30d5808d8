/* rtq_number.c — locale-independent, correctly rounded text <-> double.
 *
 * Parsing: a scanner collects up to 19 significant digits in a uint64 w and
 * a decimal exponent q, so the value is w * 10^q exactly.  Then, fastest
 * first:
 *  1. Clinger's fast path (W. D. Clinger, "How to read floating point numbers
 *     accurately", PLDI 1990): if w <= 2^53 and |q| <= 22 both w and 10^|q|
 *     are exact doubles and one IEEE multiply or divide is correctly rounded.
 *  2. Eisel-Lemire (D. Lemire, "Number parsing at a gigabyte per second",
 *     Software: Practice and Experience 51(8), 2021): w times
 *     a 128-bit approximation of 5^q gives a 192-bit product whose error is
 *     below w < 2^64; unless that product lies within 2^64 of a midpoint
 *     between two doubles, its top 53 bits rounded are the answer.  The
 *     ambiguity test here is derived directly from that error bound (see
 *     lemire()), a little more conservative than the paper's.
 *  3. Otherwise (ambiguous, subnormal or out-of-range results, more than 19
 *     digits, a text that is not plain decimal) strtod_l() in a C locale
 *     created once.
 * Hexadecimal floats ("0x10") are deliberately not accepted: the stream
 * format is decimal only, and strtod would silently take them.
 *
 * Formatting: the shortest decimal that reads back to the same double, by
 * Ryu (U. Adams, "Ryu: fast float-to-string conversion", PLDI 2018,
 * written from the paper; doubles that are exactly decimals of up to 15
 * digits without it, see short_exact()), then laid out as printf's %g would
 * lay out those digits with precision max(15, digits); see rtq_number.h.
 *
 * Speed of formatting (docs/performance.md, "Text I/O"): each number is a
 * chain of dependent multiplications, and a mispredicted branch costs as
 * much as a dozen of them; so the formatter selects where the data are
 * random (sign, digit count, the last digit step, row ends) and branches
 * only where they are not, and formats blocks of rows, not one call per
 * row.  (The parser keeps its branches: there the position of the next
 * number depends on the length of this one, and predicted branches let
 * the processor run ahead; a branch-free scanner measured slower.)
 *
 * Both use rtq_number_pow5.h, the 128-bit powers of five generated (with
 * exact integers, and checked) by the committed script rtq_number_pow5.py.
 */
#include "rtq_number.h"
#include "rtq_error.h"

#include <float.h>
#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtq_number_pow5.h"

__extension__ typedef unsigned __int128 u128;

/* 5^q as T * 2^shift, T in [2^127, 2^128) (truncated for q >= 0, rounded up
 * for q < 0); q in [RTQ_POW5_MIN, RTQ_POW5_MAX]. */
static const uint64_t *pow5_t(int q)
{
    return rtq_pow5_table[q - RTQ_POW5_MIN];
}

static int pow5_shift(int q)
{
    return rtq_pow5_shift[q - RTQ_POW5_MIN];
}

/* ------------------------------------------------------------ C locale */

static locale_t c_locale = (locale_t)0;
static pthread_once_t c_locale_once = PTHREAD_ONCE_INIT;

static void c_locale_init(void)
{
    c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0);
}

static locale_t get_c_locale(void)
{
    pthread_once(&c_locale_once, c_locale_init);
    return c_locale;
}

/* ------------------------------------------------------------- parsing */

static const uint64_t pow10_u64[20] = {
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000,
    1000000000, 10000000000u, 100000000000u, 1000000000000u,
    10000000000000u, 100000000000000u, 1000000000000000u,
    10000000000000000u, 100000000000000000u, 1000000000000000000u,
    10000000000000000000u
};

static const double pow10_d[23] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

static int lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c + ('a' - 'A') : c;
}

static int equal_nocase(const char *p, size_t n, const char *word)
{
    size_t i;

    if (strlen(word) != n)
        return 0;
    for (i = 0; i < n; i++)
        if (lower((unsigned char)p[i]) != word[i])
            return 0;
    return 1;
}

/* nan / inf / infinity, any case, after the sign. */
static int parse_special(const char *p, size_t n, int neg, double *out)
{
    if (equal_nocase(p, n, "nan")) {
        *out = NAN;
        return RTQ_SUCCESS;
    }
    if (equal_nocase(p, n, "inf") || equal_nocase(p, n, "infinity")) {
        *out = neg ? -INFINITY : INFINITY;
        return RTQ_SUCCESS;
    }
    return RTQ_EDATA;
}

/* The general case: strtod in the C locale on a NUL-terminated copy. */
static int parse_slow(const char *s, size_t len, double *out)
{
    char small[128];
    char *buf = small, *end;
    locale_t loc = get_c_locale();
    double v;

    if (len >= sizeof small) {
        buf = malloc(len + 1);
        if (!buf)
            return RTQ_EDATA;
    }
    memcpy(buf, s, len);
    buf[len] = '\0';
    v = loc ? strtod_l(buf, &end, loc) : strtod(buf, &end);
    if (buf != small)
        free(buf);
    if (end != buf + len)
        return RTQ_EDATA;
    *out = v;
    return RTQ_SUCCESS;
}

static int is_digit(char c)
{
    return (unsigned)(c - '0') < 10u;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

/* The decimal digits of a number, as w * 10^q. */
struct decimal {
    uint64_t w;
    int q;
    int neg;
    int many;       /* more than 19 significant digits: w is not exact */
};

/* SWAR digit scanning (as in Lemire 2021; derived again here): eight
 * bytes at p loaded as one little-endian word w, p[0] in the low byte.
 *
 * digit_run: the number of leading ASCII digits among them.  Per byte,
 * (b & 0xf0) | ((b + 6) & 0xf0) >> 4 is 0x33 exactly for '0'..'9'; a carry
 * out of a byte >= 0xfa only disturbs the bytes after that non-digit.
 *
 * digit_value: the value of the eight digits d0..d7 of w - "00000000":
 *   t = w*10 + (w >> 8)    byte 2i holds the pair 10 d(2i) + d(2i+1);
 *   pairs 0 and 2 (bytes 0, 4) times 100 + 10^6 * 2^32 and pairs 1 and 3
 *   (bytes 2, 6) times 1 + 10^4 * 2^32 sum, in bits 32..63, to
 *   d0d1 * 10^6 + d2d3 * 10^4 + d4d5 * 100 + d6d7 (no carries: < 10^8).
 * Fewer digits n are shifted up to the high bytes first, below them
 * zero digits. */
static uint64_t load8(const char *p)
{
    uint64_t w;

    memcpy(&w, p, 8);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    w = __builtin_bswap64(w);
#endif
    return w;
}

static int digit_run(uint64_t w)
{
    uint64_t x = ((w & UINT64_C(0xf0f0f0f0f0f0f0f0)) |
                  (((w + UINT64_C(0x0606060606060606)) & UINT64_C(0xf0f0f0f0f0f0f0f0)) >> 4)) ^
                 UINT64_C(0x3333333333333333);

    return x ? __builtin_ctzll(x) >> 3 : 8;
}

static uint64_t digit_value(uint64_t d)
{
    uint64_t t = d * 10 + (d >> 8);

    return (((t & UINT64_C(0x000000ff000000ff)) * (100 + (UINT64_C(1000000) << 32))) +
            (((t >> 16) & UINT64_C(0x000000ff000000ff)) * (1 + (UINT64_C(10000) << 32)))) >> 32;
}

/* Digits from p on into *w (wrapping beyond 19: the caller counts).
 * Inlined into its two calls: w then stays in a register. */
#if defined(__GNUC__)
#define ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define ALWAYS_INLINE inline
#endif

ALWAYS_INLINE static const char *scan_digits(const char *p, const char *e, uint64_t *w)
{
    uint64_t v = *w;

    while (e - p >= 8) {
        uint64_t word = load8(p);
        int n = digit_run(word);
        if (n == 0)
            break;
        word -= UINT64_C(0x3030303030303030);
        if (n < 8)
            word <<= 8 * (8 - n);
        v = v * pow10_u64[n] + digit_value(word);
        p += n;
        if (n < 8) {
            *w = v;
            return p;
        }
    }
    for (; p < e && is_digit(*p); p++)
        v = v * 10 + (uint64_t)(*p - '0');
    *w = v;
    return p;
}

/* The first byte from p on that is not '0', not beyond e. */
ALWAYS_INLINE static const char *skip_zeros(const char *p, const char *e)
{
    while (e - p >= 8) {
        uint64_t x = load8(p) ^ UINT64_C(0x3030303030303030);
        if (x)
            return p + (__builtin_ctzll(x) >> 3);
        p += 8;
    }
    while (p < e && *p == '0')
        p++;
    return p;
}

/* An exponent far beyond any double's, yet far from int overflow. */
#define EXP_CLAMP 100000

/* Scan [sign][digits][.digits][(e|E)[sign]digits] from p, not beyond e.
 * Returns the end of the number, or NULL when p does not start one (no
 * digit, or an 'e' without exponent digits).  The scan stops at the first
 * character that cannot continue the number; the caller decides whether
 * that is a valid end. */
ALWAYS_INLINE static const char *scan_decimal(const char *p, const char *e,
                                              struct decimal *d)
{
    const char *digits, *first, *sig;
    uint64_t w = 0;
    int nfrac = 0;
    long nsig;

    d->neg = 0;
    if (p < e && (*p == '-' || *p == '+'))
        d->neg = *p++ == '-';
    digits = p;
    if (e - p >= 2 && p[0] == '0' && p[1] == '.')
        p++;                                /* |x| < 1, the common case */
    else
        p = scan_digits(p, e, &w);
    /* an integer part of zeros only: w is 0, but w also wraps to 0 for more
     * than 19 digits (123008 followed by 83 zeros is a multiple of 2^64) */
    int int_zero = w == 0 && (p - digits <= 19 || skip_zeros(digits, p) == p);
    sig = int_zero ? p : digits;
    if (p < e && *p == '.') {
        const char *f = ++p;
        if (int_zero)                       /* 0.000123: zeros not significant */
            sig = p = skip_zeros(p, e);
        p = scan_digits(p, e, &w);
        nfrac = (int)(p - f);
        if (p - digits == 1)
            return NULL;                    /* "." alone */
    } else if (p == digits) {
        return NULL;
    }
    /* significant digits: from the first nonzero one (w wrapped if > 19);
     * counted from sig, exact unless the integer part has leading zeros */
    nsig = (long)(p - sig) - (sig == digits && (nfrac > 0 || p[-1] == '.'));
    if (nsig > 19) {
        for (first = digits; first < p && (*first == '0' || *first == '.'); first++)
            ;
        nsig = (long)(p - first) - (memchr(first, '.', (size_t)(p - first)) != NULL);
    }
    d->many = nsig > 19;
    d->w = w;
    d->q = -nfrac;
    if (p < e && (*p == 'e' || *p == 'E')) {
        int neg = 0, ev = 0;
        p++;
        if (p < e && (*p == '-' || *p == '+'))
            neg = *p++ == '-';
        if (p == e || !is_digit(*p))
            return NULL;
        for (; p < e && is_digit(*p); p++)
            if (ev < EXP_CLAMP)
                ev = ev * 10 + (*p - '0');
        d->q += neg ? -ev : ev;
    }
    return p;
}

/* w * 10^q by Clinger's fast path; 0 if it does not apply. */
static int clinger(uint64_t w, int q, double *out)
{
#if FLT_EVAL_METHOD == 0
    if (w <= (UINT64_C(1) << 53) && q >= -22 && q <= 22) {
        double v = (double)w;
        *out = q < 0 ? v / pow10_d[-q] : v * pow10_d[q];
        return 1;
    }
#else
    (void)w, (void)q, (void)out;
#endif
    return 0;
}

/* w * 10^q (w != 0) by Eisel-Lemire; 0 when the 192-bit product cannot
 * decide the rounding or the result is not a normal double.
 *
 * With W = w * 2^lz normalized to [2^63, 2^64) and 5^q = T* * 2^shift
 * (T* exact, T the table's 128-bit integer): the exact product P* = W * T*
 * differs from the computed P = W * T by less than W < 2^64, because
 * |T* - T| < 1 (T = T* for 0 <= q <= 55).  P lies in [2^190, 2^192); the
 * double is P's top 53 bits rounded to nearest, ties to even.  Rounding is
 * a step function with steps at the midpoints between doubles, so P and P*
 * round alike unless a midpoint lies within 2^64 of P: in units of 2^64,
 * the bits of P from 2^64 up to the rounding bit are then 1000...0 or
 * 0111...1. */
static int lemire(uint64_t w, int q, double *out)
{
    const uint64_t *t;
    u128 h1, h0, mid;
    uint64_t p2, p1, p0, mant, low, half, bits;
    int lz, top, rb, e2, round;

    if (q < RTQ_POW5_MIN || q > 308)
        return 0;
    t = pow5_t(q);
    lz = __builtin_clzll(w);
    w <<= lz;
    h1 = (u128)w * t[0];
    h0 = (u128)w * t[1];
    p0 = (uint64_t)h0;
    mid = (h0 >> 64) + (uint64_t)h1;
    p1 = (uint64_t)mid;
    p2 = (uint64_t)(h1 >> 64) + (uint64_t)(mid >> 64);

    top = (int)(p2 >> 63);
    rb = 9 + top;                           /* bit of p2 just below the 53 */
    mant = p2 >> (rb + 1);
    low = p2 & ((UINT64_C(2) << rb) - 1);   /* rounding bit and below */
    half = UINT64_C(1) << rb;
    if (q >= 0 && q <= 55) {                /* T exact: P* = P */
        round = low > half || (low == half && ((p1 | p0) != 0 || (mant & 1)));
    } else {
        if ((low == half && p1 == 0) || (low == half - 1 && p1 == UINT64_MAX))
            return 0;
        round = low >= half;
    }
    mant += (uint64_t)round;
    e2 = 129 + rb + pow5_shift(q) + q - lz;  /* value = mant * 2^e2 */
    if (mant == (UINT64_C(1) << 53)) {
        mant >>= 1;
        e2++;
    }
    if (e2 + 1075 < 1 || e2 + 1075 > 2046)
        return 0;                           /* subnormal or overflow */
    bits = ((uint64_t)(e2 + 1075) << 52) | (mant & ((UINT64_C(1) << 52) - 1));
    memcpy(out, &bits, sizeof bits);
    return 1;
}

/* The value of a scanned decimal, or 0 when only strtod can tell. */
ALWAYS_INLINE static int decimal_value(const struct decimal *d, double *out)
{
    double v;

    if (d->many)
        return 0;
    if (d->w == 0) {
        *out = d->neg ? -0.0 : 0.0;
        return 1;
    }
    /* Clinger's product when q >= 0 (one multiply); a division costs more
     * than Eisel-Lemire, so q < 0 takes Clinger only where Lemire cannot
     * decide */
    if (!(d->q >= 0 && clinger(d->w, d->q, &v)) && !lemire(d->w, d->q, &v) &&
        !(d->q < 0 && clinger(d->w, d->q, &v)))
        return 0;
    *out = d->neg ? -v : v;
    return 1;
}

int rtq_number_parse(const char *s, size_t len, double *out)
{
    const char *p = s, *e = s + len;
    struct decimal d = { 0, 0, 0, 0 };

    if (p < e && (*p == '-' || *p == '+'))
        p++;
    if (p == e)
        return RTQ_EDATA;
    if (!is_digit(*p) && *p != '.')
        return parse_special(p, (size_t)(e - p), *s == '-', out);
    if (scan_decimal(s, e, &d) != e)
        return RTQ_EDATA;
    if (decimal_value(&d, out))
        return RTQ_SUCCESS;
    return parse_slow(s, len, out);
}

int rtq_number_parse_plain(const char *s, const char *e, double *out, const char **stop)
{
    struct decimal d = { 0, 0, 0, 0 };
    const char *p = scan_decimal(s, e, &d);

    *stop = p ? p : s;
    return p && decimal_value(&d, out) ? RTQ_SUCCESS : RTQ_EDATA;
}

/* A character that may follow a number of a row: a blank or the line end. */
static int ends_number(char c)
{
    return is_blank(c) || c == '\n' || c == '\r';
}

size_t rtq_number_parse_plain_row(const char *s, const char *e, double *out, size_t n,
                                  const char **stop)
{
    const char *p = s, *last = s;
    size_t j;

    for (j = 0; j < n; j++) {
        struct decimal d = { 0, 0, 0, 0 };
        const char *q;
        while (p < e && is_blank(*p))
            p++;
        q = scan_decimal(p, e, &d);
        if (!q || q == e || !ends_number(*q) || !decimal_value(&d, &out[j]))
            break;
        p = last = q;
    }
    *stop = last;
    return j;
}

int rtq_number_parse_cell(const char *s, const char *e, double *out, const char **stop)
{
    const char *p, *t;
    double v;

    if (rtq_number_parse_plain(s, e, &v, &p) == RTQ_SUCCESS && (p == e || is_blank(*p))) {
        *out = v;
        *stop = p;
        return RTQ_SUCCESS;
    }
    for (t = p; t < e && !is_blank(*t); t++)
        ;
    *stop = t;
    return rtq_number_parse(s, (size_t)(t - s), out);
}

/* The exponent after e/E of a valid number (digits with an optional sign),
 * saturated far outside any double's range but inside long's: a cell of
 * 16 MiB holds fewer than 2^24 digits, so the saturation changes no result. */
#define EXP_SATURATE 1000000000L

static long text_exponent(const char *p, const char *e)
{
    long ev = 0;
    int neg = 0;

    if (p < e && (*p == '-' || *p == '+'))
        neg = *p++ == '-';
    for (; p < e && is_digit(*p); p++)
        if (ev < EXP_SATURATE)
            ev = ev * 10 + (*p - '0');
    return neg ? -ev : ev;
}

int rtq_number_parse_scaled(const char *s, size_t len, int pow10, double *out)
{
    char small[128], *buf = small;
    const char *e = s;
    long ex = 0;
    size_t mant, n;
    double v;
    int st;

    if (rtq_number_parse(s, len, &v) != RTQ_SUCCESS)
        return RTQ_EDATA;
    if (pow10 == 0 || !isfinite(v) || v == 0) {
        *out = v;                           /* nothing to shift */
        return RTQ_SUCCESS;
    }
    while (e < s + len && *e != 'e' && *e != 'E')
        e++;
    mant = (size_t)(e - s);
    if (e < s + len)
        ex = text_exponent(e + 1, s + len);
    ex += pow10;                            /* |ex| <= 1e9 + 2^31: fits long */
    if (mant + 32 > sizeof small && !(buf = malloc(mant + 32)))
        return rtq_error(RTQ_ENOMEM, "out of memory parsing a number");
    memcpy(buf, s, mant);
    n = mant + (size_t)snprintf(buf + mant, 32, "e%ld", ex);
    st = rtq_number_parse(buf, n, out);
    if (buf != small)
        free(buf);
    return st;
}

/* ---------------------------------------------------------- formatting */

/* floor(log10(2^e)) for 0 <= e <= 1650, floor(log10(5^e)) for
 * 0 <= e <= 2620: integer approximations of log10(2) and log10(5),
 * checked over these ranges by rtq_number_pow5.py. */
static int log10_pow2(int e)
{
    return (int)(((uint32_t)e * 78913u) >> 18);
}

static int log10_pow5(int e)
{
    return (int)(((uint32_t)e * 732923u) >> 20);
}

/* floor(m * T / 2^j) for the 128-bit table entry T, m < 2^55 and
 * 64 <= j < 192 (the result then fits 64 bits for Ryu's operands). */
static uint64_t mul_shift(uint64_t m, const uint64_t *t, int j)
{
    u128 lo = (u128)m * t[1], hi = (u128)m * t[0];

    return (uint64_t)((hi + (lo >> 64)) >> (j - 64));
}

/* 5^p divides v (v != 0). */
static int divisible_pow5(uint64_t v, int p)
{
    int n = 0;

    while (v % 5 == 0 && n < p) {
        v /= 5;
        n++;
    }
    return n >= p;
}

/* 2^p divides v (v != 0). */
static int divisible_pow2(uint64_t v, int p)
{
    return (p < 64) & (__builtin_ctzll(v) >= p);   /* no branch: v is random */
}

/* The shortest decimal digits * 10^exp10 that read back as the finite
 * positive double with the given bits (Adams 2018).
 *
 * The double is m2 * 2^e2; the decimals that read back to it fill the
 * interval [mm, mp] * 2^(e2-2) around mv = 4 m2 (bounds included when m2
 * is even: ties round to even).  Step 1 scales the three by 10^-e10 with
 * exact floors vm, vr, vp (Adams 2018 bounds the table precision this
 * needs, below the 128 bits here: a closer approximation of the same
 * rounding direction keeps every floor exact); step 2 drops decimal digits while an integer of the
 * coarser scale remains in the interval, and rounds vr to nearest.  Exact
 * trailing zeros of the scaled mm and mv matter only when the lower bound
 * is included or for a tie; they are tracked exactly. */
struct shortest {
    uint64_t digits;
    int exp10;
};

static struct shortest shortest(uint64_t bits)
{
    uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);
    int bexp = (int)(bits >> 52) & 0x7ff;
    uint64_t m2 = bexp ? frac | (UINT64_C(1) << 52) : frac;
    int e2 = (bexp ? bexp : 1) - 1075 - 2;
    int accept = (m2 & 1) == 0;
    uint64_t mv = 4 * m2, mp = mv + 2;
    uint64_t mm = mv - 1 - (frac != 0 || bexp <= 1);   /* half gap below 2^k */
    uint64_t vr, vp, vm, out;
    int q, e10, removed = 0, last = 0, vm_tz, vr_tz;

    if (e2 >= 0) {
        const uint64_t *t;
        int j;
        q = log10_pow2(e2) - (e2 > 3);      /* one digit to spare */
        e10 = q;
        t = pow5_t(-q);                     /* 2^-shift / 5^q, rounded up */
        j = -(pow5_shift(-q) + e2 - q);
        vr = mul_shift(mv, t, j);
        vp = mul_shift(mp, t, j);
        vm = mul_shift(mm, t, j);
        /* m * 2^(e2-q) / 5^q is an integer iff 5^q | m (none of them when
         * q >= 24: 5^24 > 2^55 > mp) */
        vr_tz = q < 24 && divisible_pow5(mv, q);
        vm_tz = accept && q < 24 && divisible_pow5(mm, q);
        if (!accept && q < 24 && divisible_pow5(mp, q))
            vp--;                           /* mp itself is excluded */
    } else {
        const uint64_t *t;
        int i, j;
        q = log10_pow5(-e2) - (-e2 > 1);
        e10 = q + e2;
        i = -e2 - q;
        t = pow5_t(i);                      /* 5^i * 2^-shift, truncated */
        j = q - pow5_shift(i);
        vr = mul_shift(mv, t, j);
        vp = mul_shift(mp, t, j);
        vm = mul_shift(mm, t, j);
        /* m * 5^i / 2^q is an integer iff 2^q | m */
        vr_tz = divisible_pow2(mv, q);
        vm_tz = accept & divisible_pow2(mm, q);
        vp -= (uint64_t)((accept ^ 1) & divisible_pow2(mp, q));   /* no branch */
    }

    if (vm_tz || vr_tz) {
        /* general case: exact zeros decide the lower bound and the ties;
         * once no integer of the coarser scale is inside, the lower bound
         * itself may still be shorter (vm exact and included) */
        while (vp / 10 > vm / 10 || (vm_tz && vm % 10 == 0)) {
            vm_tz &= vm % 10 == 0;
            vr_tz &= last == 0;
            last = (int)(vr % 10);
            vr /= 10;
            vp /= 10;
            vm /= 10;
            removed++;
        }
        if (vr_tz && last == 5 && vr % 2 == 0)
            last = 4;                       /* exact tie: round half to even */
        out = vr + ((vr == vm && (!accept || !vm_tz)) || last >= 5);
    } else {
        /* common case: no exact zeros, vm is outside, no ties */
        while (vp / 100 > vm / 100) {
            last = (int)(vr % 100);
            vr /= 100;
            vp /= 100;
            vm /= 100;
            removed += 2;
            last = last >= 50 ? 5 : 0;
        }
        {                                   /* one more digit: selected by */
            uint64_t vr10 = vr / 10, vm10 = vm / 10;   /* masks, not branched on */
            int one = vp / 10 > vm10;
            uint64_t take = (uint64_t)0 - (uint64_t)one;
            last = (int)(((uint64_t)last & ~take) | ((vr - 10 * vr10) & take));
            vr = (vr & ~take) | (vr10 & take);
            vm = (vm & ~take) | (vm10 & take);
            removed += one;
        }
        out = vr + ((vr == vm) | (last >= 5));
    }
    return (struct shortest){ out, e10 + removed };
}

/* The shortest digits of a positive double that is exactly a decimal of
 * at most 15 significant digits (0.25, 1234.75, 3e6: grid positions,
 * times, counts); 0 for every other double, which Ryu then takes.
 *
 * With the double m * 2^e (m odd, trailing zero bits moved into e) its
 * value is the integer m * 2^e for e >= 0, and m * 5^-e * 10^e for e < 0:
 * a decimal D * 10^x exactly.  When D < 10^15 (15 digits, DBL_DIG) no other
 * decimal of 15 digits or fewer reads back to the same double (decimals of
 * up to 15 digits are further apart than doubles in every binade: D. W.
 * Matula, "In-and-out conversions", CACM 11(1), 1968), so D without its
 * trailing zeros is the shortest, and, being exact, the nearest: Ryu's
 * result, found with one multiply instead of Ryu's scaled interval.
 * e >= -22 keeps 5^-e below 2^52 and the value normal. */
static int short_exact(uint64_t bits, struct shortest *r)
{
    static const uint64_t pow5[23] = {
        1u, 5u, 25u, 125u, 625u, 3125u, 15625u, 78125u, 390625u, 1953125u,
        9765625u, 48828125u, 244140625u, 1220703125u, 6103515625u,
        30517578125u, 152587890625u, 762939453125u, 3814697265625u,
        19073486328125u, 95367431640625u, 476837158203125u, 2384185791015625u
    };
    const uint64_t max = UINT64_C(1000000000000000);   /* 10^15 */
    int bexp = (int)(bits >> 52);
    uint64_t m = (bits & ((UINT64_C(1) << 52) - 1)) | (UINT64_C(1) << 52);
    int tz, e;
    uint64_t d;

    if (bexp == 0)
        return 0;                           /* subnormal */
    tz = __builtin_ctzll(m);
    m >>= tz;
    e = bexp - 1075 + tz;
    if (e >= 0) {
        if (e > 10 || (d = m << e) >= max)
            return 0;
        e = 0;
    } else {
        if (e < -22 || m >= max / pow5[-e] + 1)
            return 0;
        d = m * pow5[-e];
        if (d >= max)
            return 0;
    }
    while (d % 10 == 0) {
        d /= 10;
        e++;
    }
    r->digits = d;
    r->exp10 = e;
    return 1;
}

static struct shortest shortest_digits(uint64_t bits)
{
    struct shortest r;

    if (short_exact(bits, &r))
        return r;
    return shortest(bits);
}

/* The bits of |x|. */
static uint64_t to_bits_abs(double x)
{
    uint64_t bits;

    memcpy(&bits, &x, sizeof bits);
    return bits & ~(UINT64_C(1) << 63);
}

/* No trailing zero: the result lies in the interval, and a multiple of 10
 * there would have let the loops drop one more digit. */
int rtq_number_shortest(double x, uint64_t *digits, int *exp10)
{
    struct shortest r;

    if (!isfinite(x) || x == 0)
        return RTQ_EINVAL;
    r = shortest_digits(to_bits_abs(x));
    *digits = r.digits;
    *exp10 = r.exp10;
    return RTQ_SUCCESS;
}

/* Number of decimal digits of v (1 <= v < 10^19): from the bit length,
 * t = floor(bits * log10(2)) (1233 / 4096 = 0.30103) is the digit count or
 * one more, the table decides. */
static int decimal_length(uint64_t v)
{
    int t = ((64 - __builtin_clzll(v)) * 1233) >> 12;

    return t + (v >= pow10_u64[t]);
}

/* The eight ASCII digits of v < 10^8, most significant first, as the word
 * a little-endian store writes: no table, no loop, no branch.  Each step
 * splits every lane in two, by multiplying with a scaled reciprocal:
 *   10^4: 32-bit lanes hold v / 10^4 and v % 10^4;
 *   100:  (y * 10486) >> 20 = y / 100 for y < 10^4 (10486 / 2^20 exceeds
 *         1/100 by 2.3e-7, y times that stays below the 0.01 that y % 100
 *         <= 99 leaves); the 32-bit lanes' products (< 2^27) do not meet;
 *   10:   (z * 103) >> 10 = z / 10 for z < 100 (103 / 2^10 exceeds 1/10 by
 *         5.9e-4, times z < 0.059 < 0.1); 16-bit lanes, products < 2^14.
 * The masks drop the bits a lane's product shifts into its neighbour.
 * (Checked for every v < 10^8 by test_number_shortest.) */
ALWAYS_INLINE static uint64_t eight_digits(uint32_t v)
{
    uint64_t x = (v / 10000u) | ((uint64_t)(v % 10000u) << 32);
    uint64_t h = ((x * 10486u) >> 20) & UINT64_C(0x0000007f0000007f);

    x = h | ((x - h * 100u) << 16);
    h = ((x * 103u) >> 10) & UINT64_C(0x000f000f000f000f);
    x = h | ((x - h * 10u) << 8);
    return x + UINT64_C(0x3030303030303030);
}

static void store8(char *o, uint64_t w)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    w = __builtin_bswap64(w);
#endif
    memcpy(o, &w, 8);
}

/* The 17 ASCII digits B[0..17) of 10^16 <= v < 10^17: B[0] in top,
 * B[1..9) in w1 and B[9..17) in w2 (B[i] the byte i - 1 resp. i - 9 of
 * the little-endian word).  Kept in registers: the layout stores them and
 * never reads them back (a wide load of narrower stores just made stalls
 * the pipeline). */
#define DIGITS 17

struct digit_string {
    uint64_t w1, w2;
    char top;
};

ALWAYS_INLINE static struct digit_string seventeen_digits(uint64_t v)
{
    uint64_t hi = v / 100000000u;                  /* < 10^9 */
    uint32_t lo = (uint32_t)(v - hi * 100000000u);
    uint32_t top = (uint32_t)(hi / 100000000u);    /* 1..9 */
    struct digit_string d;

    d.top = (char)('0' + top);
    d.w1 = eight_digits((uint32_t)hi - top * 100000000u);
    d.w2 = eight_digits(lo);
    return d;
}

/* B[0..17) at o (skip 0), or B[0], '.', B[1..17) (skip 1: d.ddd). */
ALWAYS_INLINE static void put_split(char *o, struct digit_string d, int skip)
{
    o[0] = d.top;
    o[1] = '.';
    store8(o + 1 + skip, d.w1);
    store8(o + 9 + skip, d.w2);
}

/* The 17 bytes at o with a '.' after the first k, 2 <= k <= 15: B[0..k),
 * '.', B[k..17), the digits before the point shifted in registers.  First
 * the digits from B[0] on one byte to the right (positions k+1.. are
 * then right), then the first 8 or 16 bytes of the result over them. */
ALWAYS_INLINE static void put_with_point(char *o, struct digit_string d, int k)
{
    u128 head = (uint8_t)d.top | ((u128)d.w1 << 8) | ((u128)d.w2 << 72);  /* B[0..16) */
    u128 keep = ((u128)1 << (8 * k)) - 1;
    u128 out = (head & keep) | ((u128)'.' << (8 * k)) | ((head & ~keep) << 8);

    put_split(o + 1, d, 0);
    store8(o, (uint64_t)out);
    store8(o + 8, (uint64_t)(out >> 64));
}

/* The n digits (decimal exponent x10: the value is d0.d1d2... * 10^x10)
 * at o as %.Pg lays them out, P = max(15, n); returns the end.  ds is the
 * digit string of the digits scaled to 17 (digit_string(): the digits,
 * then '0's), so the digit count costs no branch; the bytes after the end
 * are scratch, at most 24 from o in all. */
ALWAYS_INLINE static char *layout(char *o, struct digit_string ds, int n, int x10)
{
    int prec = n > 15 ? n : 15;

    if (x10 < -4 || x10 >= prec) {          /* d.ddde+XX */
        int ax = x10 < 0 ? -x10 : x10;
        put_split(o, ds, 1);
        o += n + (n > 1);                   /* no point after one digit */
        o[0] = 'e';
        o[1] = x10 < 0 ? '-' : '+';
        o += 2;
        if (ax >= 100) {
            *o++ = (char)('0' + ax / 100);
            ax %= 100;
        }
        o[0] = (char)('0' + ax / 10);
        o[1] = (char)('0' + ax % 10);
        return o + 2;
    }
    if (x10 < 0) {                          /* 0.000ddd */
        memcpy(o, "0.000000", 8);
        o += 1 - x10;
        put_split(o, ds, 0);
        return o + n;
    }
    if (n <= x10 + 1) {                     /* ddd000: n <= 15, x10 <= 14 */
        put_split(o, ds, 0);                /* the '0's are the scaling's */
        return o + x10 + 1;
    }
    if (x10 == 0) {                         /* d.ddd */
        put_split(o, ds, 1);
        return o + n + 1;
    }
    if (x10 < 15) {                         /* ddd.ddd */
        put_with_point(o, ds, x10 + 1);
        return o + n + 1;
    }
    put_split(o, ds, 0);                    /* 16 digits . 1 digit */
    o[17] = o[16];
    o[16] = '.';
    return o + 18;
}

/* 0, an infinity or a NaN, from the bits of |x|. */
static int special(uint64_t abs_bits)
{
    return abs_bits - 1 >= (UINT64_C(0x7ff) << 52) - 1;
}

/* The sign of x at o: '-' is written always and kept for x < 0 (no
 * branch); returns where the digits go. */
ALWAYS_INLINE static char *put_sign(char *o, uint64_t bits)
{
    *o = '-';
    return o + (bits >> 63);
}

/* The special x after its sign at o. */
static char *put_special(char *o, uint64_t bits)
{
    uint64_t abs_bits = bits & ~(UINT64_C(1) << 63);

    if (abs_bits == 0) {
        *o = '0';
        return o + 1;
    }
    if (abs_bits > UINT64_C(0x7ff) << 52) {
        o -= bits >> 63;                    /* a NaN is "nan", whatever its sign */
        memcpy(o, "nan", 3);
    } else {
        memcpy(o, "inf", 3);
    }
    return o + 3;
}

/* The digit string of the n digits d, scaled to 17 digits. */
ALWAYS_INLINE static struct digit_string digit_string(uint64_t d, int n)
{
    return seventeen_digits(d * pow10_u64[DIGITS - n]);
}

ALWAYS_INLINE static char *put_shortest(char *o, struct shortest r)
{
    int n = decimal_length(r.digits);

    return layout(o, digit_string(r.digits, n), n, r.exp10 + n - 1);
}

static uint64_t to_bits(double x)
{
    uint64_t bits;

    memcpy(&bits, &x, sizeof bits);
    return bits;
}

/* x at o; returns the end.  Writes at most 24 bytes from o (bytes after
 * the end are scratch). */
ALWAYS_INLINE static char *format_at(char *o, double x)
{
    uint64_t bits = to_bits(x), abs_bits = bits & ~(UINT64_C(1) << 63);

    o = put_sign(o, bits);
    if (special(abs_bits))
        return put_special(o, bits);
    return put_shortest(o, shortest_digits(abs_bits));
}

size_t rtq_number_format(double x, char *buf)
{
    char *o = format_at(buf, x);

    *o = '\0';
    return (size_t)(o - buf);
}

/* The separator after the number c of a row of ncols: sep, or LF after the
 * last; c then counts on (0 after the last).  Selected, not branched on: a
 * loop per row would end in a mispredicted branch every row. */
ALWAYS_INLINE static char *put_sep(char *o, size_t *c, size_t ncols, char sep)
{
    int end = ++*c == ncols;

    *o = end ? '\n' : sep;
    *c &= (size_t)end - 1;
    return o + 1;
}

/* Two numbers at a time: the digits of both, up to their ASCII strings,
 * are computed before either is stored (the second's place depends on the
 * first's length), so that the processor overlaps the two long chains of
 * multiplications. */
char *rtq_number_format_rows(const double *v, size_t nrows, size_t ncols, char sep,
                             char *o)
{
    const uint64_t abs_mask = ~(UINT64_C(1) << 63);
    size_t i, n = nrows * ncols, c = 0;

    for (i = 0; i + 2 <= n; i += 2) {
        uint64_t a = to_bits(v[i]), b = to_bits(v[i + 1]);
        if (special(a & abs_mask) | special(b & abs_mask)) {
            o = put_sep(format_at(o, v[i]), &c, ncols, sep);
            o = put_sep(format_at(o, v[i + 1]), &c, ncols, sep);
        } else {
            struct shortest ra = shortest_digits(a & abs_mask);
            struct shortest rb = shortest_digits(b & abs_mask);
            int na = decimal_length(ra.digits), nb = decimal_length(rb.digits);
            struct digit_string da = digit_string(ra.digits, na);
            struct digit_string db = digit_string(rb.digits, nb);
            o = layout(put_sign(o, a), da, na, ra.exp10 + na - 1);
            o = put_sep(o, &c, ncols, sep);
            o = layout(put_sign(o, b), db, nb, rb.exp10 + nb - 1);
            o = put_sep(o, &c, ncols, sep);
        }
    }
    if (i < n)
        o = put_sep(format_at(o, v[i]), &c, ncols, sep);
    return o;
}

char *rtq_number_str(double x, char *buf)
{
    rtq_number_format(x, buf);
    return buf;
}
