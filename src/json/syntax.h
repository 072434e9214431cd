/* libeom JSON layer: checks of the JSON text made without cJSON and
 * without allocating.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * cJSON answers every failure with NULL, whether the text is malformed or
 * one of its allocations failed, and its error position lives in a
 * process-global variable.  eomj_json_valid tells the two apart: it
 * accepts what cJSON 1.7 accepts (the grammar of RFC 8259 with cJSON's
 * leniencies: any byte below 0x21 is white space, raw control characters
 * inside strings, leading zeros, "1." and "-.5"; and its limit of 1000
 * levels of nesting), so text that it accepts and cJSON did not parse
 * means cJSON ran out of memory.
 *
 * eomj_scan_escapes finds what cJSON would silently turn into a NUL byte
 * inside a string: "\u0000", and a \u escape with a character that is
 * not a hex digit (cJSON reads it as U+0000).
 */
#ifndef EOM_JSON_SYNTAX_H
#define EOM_JSON_SYNTAX_H

#include <stddef.h>

/* 1 when text (len bytes, a NUL at text[len]) is one JSON value that
 * cJSON_ParseWithLengthOpts(text, len + 1, &end, 1) accepts, else 0; the
 * one exception, a \u escape without four hex digits, is refused here
 * (the loader refuses it before, eomj_scan_escapes). */
int eomj_json_valid(const char *text, size_t len);

/* Scans the strings of text.  Returns 0 and counts the "\u0000" escapes in
 * *nuls, or returns -1 with *bad the offset of a \u escape whose four
 * characters are not all hex digits. */
int eomj_scan_escapes(const char *text, size_t len, size_t *nuls, size_t *bad);

/* In text (which eomj_scan_escapes counted nuls in), turns each "\u0000"
 * escape into EOMJ_NUL_MARK followed by "u0000": a byte that is never part
 * of UTF-8, so that the string check after cJSON's parse finds it where a
 * NUL would have cut the string short. */
#define EOMJ_NUL_MARK 0xFF
void eomj_mark_nul_escapes(char *text, size_t len);

#endif
