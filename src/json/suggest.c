/* libeom JSON layer: "did you mean ...?" for misspelt names.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <string.h>

#include "json/suggest.h"

#define MAXL EOMJ_SUGGEST_MAX_LEN

static int min3(int a, int b, int c)
{
    int m = a < b ? a : b;
    return m < c ? m : c;
}

int eomj_edit_distance(const char *a, const char *b)
{
    int n = (int)strlen(a), m = (int)strlen(b);
    if (n > MAXL || m > MAXL)
        return 1 << 20;
    /* three rows of the dynamic programme suffice for the swap rule */
    int rows[3][MAXL + 1];
    int *prev2 = rows[0], *prev = rows[1], *cur = rows[2];
    for (int j = 0; j <= m; j++)
        prev[j] = j;
    for (int i = 1; i <= n; i++) {
        cur[0] = i;
        for (int j = 1; j <= m; j++) {
            int cost = a[i - 1] != b[j - 1];
            cur[j] = min3(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost);
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                prev2[j - 2] + 1 < cur[j])
                cur[j] = prev2[j - 2] + 1;
        }
        int *t = prev2;
        prev2 = prev;
        prev = cur;
        cur = t;
    }
    return prev[m];
}

/* The largest distance still offered as a suggestion: one edit in a short
 * word, about one in three in a longer one, so that "mas" finds "mass"
 * and "stifness" finds "stiffness" but "colour" finds nothing. */
static int max_distance(const char *word)
{
    int len = (int)strlen(word);
    return len <= 4 ? 1 : len <= 8 ? 2 : 3;
}

static void append(char *out, size_t outsize, const char *text)
{
    size_t n = strlen(out);
    if (n + 1 < outsize)
        snprintf(out + n, outsize - n, "%s", text);
}

void eomj_suggest(char *out, size_t outsize, const char *word, int count,
                  eomj_candidate_fn name, const void *user)
{
    int best = max_distance(word) + 1, nbest = 0;
    for (int i = 0; i < count; i++) {
        int d = eomj_edit_distance(word, name(i, user));
        if (d < best) {
            best = d;
            nbest = 0;
        }
        nbest += d == best;
    }
    if (nbest == 0)
        return;
    append(out, outsize, "; did you mean ");
    int shown = 0;
    for (int i = 0; i < count; i++) {
        if (eomj_edit_distance(word, name(i, user)) != best)
            continue;
        append(out, outsize, shown == 0 ? "'" : shown + 1 == nbest ? " or '" : ", '");
        append(out, outsize, name(i, user));
        append(out, outsize, "'");
        shown++;
    }
    append(out, outsize, "?");
}

void eomj_list_candidates(char *out, size_t outsize, const char *prefix, int count,
                          eomj_candidate_fn name, const void *user)
{
    append(out, outsize, prefix);
    for (int i = 0; i < count; i++) {
        append(out, outsize, i ? ", " : "");
        append(out, outsize, name(i, user));
    }
    append(out, outsize, ")");
}
