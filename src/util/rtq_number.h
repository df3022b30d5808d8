/* rtq_number.h — locale-independent conversion between text and double.
 *
 * Streams are exchanged between machines and locales, so numbers are always
 * written with '.' as decimal point, whatever setlocale() the program made.
 * Formatting gives the shortest decimal that reads back to the identical
 * double (Ryu, Adams 2018), so text streams round-trip bit-exactly and stay
 * readable: 0.1 is "0.1", never "0.10000000000000001".  Those digits are
 * laid out as printf's %.Pg lays out digits, P = max(15, number of digits):
 * exponent form ("1e+22", "2.5e-07", at least two exponent digits) when the
 * decimal exponent is below -4 or at least P, plain otherwise ("100",
 * "0.0001").  For every normal double whose shortest form has 15 digits or fewer
 * this is exactly %.15g, and the text of the earlier rule (the shortest of
 * %.15g, %.16g, %.17g that reads back) differs only for subnormals and for
 * a few powers of two, where the new text is shorter.
 * NaN (a gap) is written "nan"; the parser accepts nan, NaN, NAN.
 */
#ifndef RTQ_NUMBER_H
#define RTQ_NUMBER_H

#include <stddef.h>
#include <stdint.h>

/* Parse one number from s[0..len). The whole range must be the number
 * (no leading/trailing blanks). Accepts decimal and exponent forms and
 * nan/inf spellings; result is correctly rounded (same as strtod in the
 * C locale). Returns RTQ_SUCCESS or RTQ_EDATA (not a number); on RTQ_EDATA
 * *out is untouched and no detail message is recorded (the caller knows
 * the file and line). */
int rtq_number_parse(const char *s, size_t len, double *out);

/* Parse the cell that starts at s: the characters up to the first blank
 * (' ' or tab) or e, whichever comes first; *stop is set to that end in
 * every case.  Status and value are those of rtq_number_parse on the cell,
 * but the common cell is read in one pass (the stream reader's path). */
int rtq_number_parse_cell(const char *s, const char *e, double *out,
                          const char **stop);

/* The plain decimal ([sign]digits[.digits][(e|E)[sign]digits]) that
 * starts at s, read no further than e, when its value is decided without
 * strtod (at most 19 significant digits and a normal or zero result: the
 * common case; the value is then finite and correctly rounded).  *stop is
 * set to the first character after the number (s if none starts there),
 * whatever that character is: the caller decides whether it ends the
 * number.  RTQ_EDATA otherwise, *out untouched: rtq_number_parse_cell or
 * rtq_number_parse then gives the status and value of the general rules. */
int rtq_number_parse_plain(const char *s, const char *e, double *out,
                           const char **stop);

/* Up to n plain decimals from s on, not beyond e, as rtq_number_parse_plain
 * reads them: each after optional blanks, each ended by a blank, CR or LF
 * (before e).  Returns how many were read into out[0..); *stop is the end of
 * the last one read (s if none).  The stream reader reads a whole row with
 * it before finding the line end (one call per row, the scanner inlined). */
size_t rtq_number_parse_plain_row(const char *s, const char *e, double *out, size_t n,
                                  const char **stop);

/* Parse s[0..len) as rtq_number_parse does and multiply it by 10^pow10
 * exactly: the decimal exponent is shifted before rounding, so "18.94" with
 * pow10 = -3 gives the double nearest 0.01894 (18.94 * 1e-3 in doubles is
 * 0.018940000000000002). Any exponent in the text is accepted: one far
 * beyond a double's range gives 0 or infinity, correctly signed. Same
 * status and detail rules as rtq_number_parse. */
int rtq_number_parse_scaled(const char *s, size_t len, int pow10, double *out);

/* Largest text a formatted double can take, including the terminating NUL. */
#define RTQ_NUMBER_BUFSIZE 32

/* Format x into buf (size >= RTQ_NUMBER_BUFSIZE); returns the length written.
 * Shortest round-trip form as described above; NaN -> "nan",
 * infinities -> "inf" / "-inf". */
size_t rtq_number_format(double x, char *buf);

/* The nrows x ncols values v (row after row) formatted as
 * rtq_number_format formats each, sep between two of a row, each row
 * ended by LF, at o (not NUL-terminated); returns the end.  o must have
 * room for nrows * (ncols * RTQ_NUMBER_BUFSIZE + 1) bytes: each number is
 * laid out with fixed-size moves that may run past its end, so the bytes
 * after the returned end are scratch.  The stream writer formats a block
 * of rows with one call (docs/performance.md, "Text I/O"). */
char *rtq_number_format_rows(const double *v, size_t nrows, size_t ncols, char sep,
                             char *o);

/* rtq_number_format(x, buf) returning buf, for printf arguments:
 *     snprintf(s, n, "%s:%s", RTQ_NUMBER_STR(a), RTQ_NUMBER_STR(b));
 * RTQ_NUMBER_STR gives each call its own buffer, alive to the end of the
 * enclosing block.  Header values and text for people use this (0.1, not
 * %.17g's 0.10000000000000001). */
char *rtq_number_str(double x, char *buf);
#define RTQ_NUMBER_STR(x) rtq_number_str((x), (char[RTQ_NUMBER_BUFSIZE]){0})

/* The shortest decimal of a finite nonzero x: |x| reads back from
 * digits * 10^exp10, digits has no trailing zero and as few digits as any
 * decimal that reads back to x, and of those it is the nearest to x.
 * RTQ_EINVAL (outputs untouched, no detail) for 0, NaN, infinities. */
int rtq_number_shortest(double x, uint64_t *digits, int *exp10);

#endif
