#!/usr/bin/env python3
"""Writes the PNG seeds of tests/fuzz/corpus/png/: tiny images (5 x 3 pixels) in every colour
type and bit depth stb_image reads, a palette with transparency, Adam7-interlaced ones, and each
row filter, so that the fuzzer starts from every decoder path. Run it again to regenerate:
    tests/fuzz/make_png_corpus.py tests/fuzz/corpus/png"""
import struct
import sys
import zlib

W, H = 5, 3


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def samples(x, y, channels, depth):
    top = (1 << depth) - 1
    return [((x * 7 + y * 13 + c * 29) * 37) % (top + 1) for c in range(channels)]


def pack_row(values, depth):
    if depth == 16:
        return b"".join(struct.pack(">H", v) for v in values)
    if depth == 8:
        return bytes(values)
    bits, out, acc, n = depth, bytearray(), 0, 0
    for v in values:
        acc = (acc << bits) | v
        n += bits
        if n == 8:
            out.append(acc)
            acc, n = 0, 0
    if n:
        out.append(acc << (8 - n))
    return bytes(out)


def filtered(row, prev, bpp, kind):
    out = bytearray([kind])
    for i, b in enumerate(row):
        a = row[i - bpp] if i >= bpp else 0
        up = prev[i] if prev else 0
        ul = prev[i - bpp] if prev and i >= bpp else 0
        if kind == 0:
            p = 0
        elif kind == 1:
            p = a
        elif kind == 2:
            p = up
        elif kind == 3:
            p = (a + up) // 2
        else:
            pa, pb, pc = abs(up - ul), abs(a - ul), abs(a + up - 2 * ul)
            p = a if pa <= pb and pa <= pc else (up if pb <= pc else ul)
        out.append((b - p) & 0xFF)
    return bytes(out)


def image_data(xs, ys, channels, depth, palette_size):
    raw, prev = bytearray(), None
    bpp = max(1, channels * depth // 8)
    for n, y in enumerate(ys):
        values = []
        for x in xs:
            if palette_size:
                values.append((x + 2 * y) % palette_size)
            else:
                values += samples(x, y, channels, depth)
        row = pack_row(values, depth)
        raw += filtered(row, prev, bpp, n % 5)
        prev = row
    return bytes(raw)


ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
         (0, 1, 1, 2)]


def png(color_type, depth, interlace=False, trns=False):
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[color_type]
    palette_size = min(1 << depth, 6) if color_type == 3 else 0
    out = b"\x89PNG\r\n\x1a\n"
    out += chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, depth, color_type, 0, 0, int(interlace)))
    if color_type == 3:
        out += chunk(b"PLTE", bytes(c for i in range(palette_size)
                                     for c in ((i * 40) % 256, (i * 90) % 256, (i * 150) % 256)))
        if trns:
            out += chunk(b"tRNS", bytes((i * 50) % 256 for i in range(palette_size)))
    elif trns and color_type in (0, 2):
        out += chunk(b"tRNS", struct.pack(">" + "H" * channels, *samples(1, 1, channels, depth)))
    if interlace:
        raw = b"".join(image_data(range(x0, W, dx), range(y0, H, dy), channels, depth, palette_size)
                       for x0, y0, dx, dy in ADAM7 if x0 < W and y0 < H)
    else:
        raw = image_data(range(W), range(H), channels, depth, palette_size)
    data = zlib.compress(raw, 9)
    out += chunk(b"IDAT", data[: len(data) // 2]) + chunk(b"IDAT", data[len(data) // 2:])
    return out + chunk(b"IEND", b"")


CASES = {
    "gray1.png": (0, 1), "gray4.png": (0, 4), "gray8_trns.png": (0, 8, False, True),
    "gray16.png": (0, 16), "rgb8.png": (2, 8), "rgb16_trns.png": (2, 16, False, True),
    "palette2.png": (3, 2), "palette8_trns.png": (3, 8, False, True), "gray_alpha8.png": (4, 8),
    "gray_alpha16.png": (4, 16), "rgba8.png": (6, 8), "rgba16.png": (6, 16),
    "rgba8_interlaced.png": (6, 8, True), "palette4_interlaced.png": (3, 4, True, True),
}

if __name__ == "__main__":
    for name, args in CASES.items():
        with open(f"{sys.argv[1]}/{name}", "wb") as f:
            f.write(png(*args))
