/* libeom-report: a PNG image of a map (the gain maps of a sweep), so that
 * pgfplots places one picture instead of drawing thousands of cells.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The PNG is written uncompressed: 8-bit indices into a palette of at
 * most 256 colours, zlib "stored" blocks (no compression library needed; a
 * 201 x 96 map is 19 kB, and pdfTeX copies it into the PDF as it is, once
 * per map), each chunk with its CRC-32 and the zlib stream with its
 * Adler-32 (RFC 1950, 1951, the PNG specification).
 */
#define _POSIX_C_SOURCE 200809L

#include "report_internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint32_t crc32_update(uint32_t crc, const unsigned char *p, size_t n)
{
    crc = ~crc;
    for (size_t i = 0; i < n; i++) {
        crc ^= p[i];
        for (int k = 0; k < 8; k++)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

static void put32(texbuf *b, uint32_t x)
{
    char s[4] = {(char)(x >> 24), (char)(x >> 16), (char)(x >> 8), (char)x};
    tb_putn(b, s, 4);
}

/* A chunk: length, type, data, CRC of type and data. */
static void chunk(texbuf *b, const char *type, const unsigned char *data, size_t n)
{
    put32(b, (uint32_t)n);
    size_t at = b->n;
    tb_putn(b, type, 4);
    tb_putn(b, (const char *)data, n);
    if (!b->oom)
        put32(b, crc32_update(0, (const unsigned char *)b->p + at, n + 4));
}

/* The zlib stream of raw (filter byte 0 before every row) in stored
 * blocks of at most 65535 bytes. */
static int zlib_stored(const unsigned char *raw, size_t n, texbuf *z)
{
    tb_putn(z, "\x78\x01", 2); /* deflate, 32 K window, no dictionary */
    uint32_t a = 1, b = 0;
    for (size_t i = 0; i < n; i++) {
        a = (a + raw[i]) % 65521u;
        b = (b + a) % 65521u;
    }
    size_t at = 0;
    do {
        size_t len = n - at < 65535 ? n - at : 65535;
        unsigned char head[5] = {at + len == n, (unsigned char)len, (unsigned char)(len >> 8),
                                 (unsigned char)~len, (unsigned char)(~len >> 8)};
        tb_putn(z, (const char *)head, 5);
        tb_putn(z, (const char *)raw + at, len);
        at += len;
    } while (at < n);
    put32(z, (b << 16) | a);
    return z->oom ? EOM_ERR_NOMEM : EOM_OK;
}

int rep_write_png(rep *r, const char *name, int w, int h, const unsigned char *index,
                  const unsigned char *palette, int colours)
{
    size_t row = (size_t)w + 1, n = row * (size_t)h;
    unsigned char *raw = malloc(n ? n : 1);
    texbuf z, png;
    tb_init(&z);
    tb_init(&png);
    if (raw) {
        for (int y = 0; y < h; y++) {
            raw[row * y] = 0; /* filter: none */
            memcpy(raw + row * y + 1, index + (size_t)w * y, (size_t)w);
        }
        zlib_stored(raw, n, &z);
        free(raw);
        unsigned char ihdr[13] = {(unsigned char)(w >> 24), (unsigned char)(w >> 16),
                                  (unsigned char)(w >> 8), (unsigned char)w,
                                  (unsigned char)(h >> 24), (unsigned char)(h >> 16),
                                  (unsigned char)(h >> 8), (unsigned char)h,
                                  8, 3, 0, 0, 0}; /* 8 bits, palette, deflate, no filter, no interlace */
        tb_putn(&png, "\x89PNG\r\n\x1a\n", 8);
        chunk(&png, "IHDR", ihdr, sizeof ihdr);
        chunk(&png, "PLTE", palette, 3 * (size_t)colours);
        chunk(&png, "IDAT", (const unsigned char *)(z.p ? z.p : ""), z.n);
        chunk(&png, "IEND", (const unsigned char *)"", 0);
        png.oom |= z.oom;
    } else {
        png.oom = 1;
    }
    tb_free(&z);
    int st = rep_write_file(r, name, &png);
    tb_free(&png);
    return st;
}
