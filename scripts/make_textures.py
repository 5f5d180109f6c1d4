#!/usr/bin/env python3
"""Writes the sprite texture of assets/scenes/ (standard library only, deterministic):

  smoke_flipbook.png  256 x 256: a 4 x 4 flipbook of a smoke puff that swells, breaks up and
                       fades over its 16 frames (row by row from the top left), grey-white
                       RGB with the puff's density in alpha

Run from the repository root: python3 scripts/make_textures.py
"""
import math
import struct
import zlib


def write_png(path, width, height, pixels):
    """pixels: rows top first of (r, g, b, a) tuples, 8 bits a channel."""
    raw = bytearray()
    for row in pixels:
        raw.append(0)  # filter: none
        for r, g, b, a in row:
            raw += bytes((r, g, b, a))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def byte(v):
    return max(0, min(255, int(round(v * 255.0))))


def lattice(ix, iy, seed):
    """A value in [0, 1) from integer coordinates: a small integer hash, the same everywhere."""
    h = (ix * 374761393 + iy * 668265263 + seed * 2147483647) & 0xFFFFFFFF
    h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
    return ((h ^ (h >> 16)) & 0xFFFF) / 65536.0


def value_noise(x, y, seed):
    ix, iy = math.floor(x), math.floor(y)
    fx, fy = x - ix, y - iy
    sx, sy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)
    a = lattice(ix, iy, seed) + (lattice(ix + 1, iy, seed) - lattice(ix, iy, seed)) * sx
    b = lattice(ix, iy + 1, seed) + (lattice(ix + 1, iy + 1, seed) - lattice(ix, iy + 1, seed)) * sx
    return a + (b - a) * sy


def smoke_flipbook(cell=64, columns=4, rows=4):
    frames = columns * rows
    size_x, size_y = cell * columns, cell * rows
    image = [[(0, 0, 0, 0)] * size_x for _ in range(size_y)]
    for f in range(frames):
        t = f / (frames - 1)  # 0 .. 1 over the puff's life
        radius = 0.45 + 0.5 * t  # of the half cell
        density = (1.0 - t) ** 1.5
        cx, cy = f % columns, f // columns
        for y in range(cell):
            for x in range(cell):
                dx = (x + 0.5) / cell * 2.0 - 1.0
                dy = (y + 0.5) / cell * 2.0 - 1.0
                r = math.sqrt(dx * dx + dy * dy) / radius
                if r >= 1.0:
                    continue
                n = 0.65 * value_noise(dx * 3.0 + t * 2.0, dy * 3.0 - t * 3.0, 1)
                n += 0.35 * value_noise(dx * 7.0 - t * 4.0, dy * 7.0 + t, 2)
                a = (1.0 - r * r) ** 2 * (0.45 + 0.9 * n) * density
                grey = 0.75 + 0.25 * n
                image[cy * cell + y][cx * cell + x] = (byte(grey), byte(grey), byte(grey * 0.97),
                                                       byte(min(a, 1.0)))
    return image


if __name__ == "__main__":
    write_png("assets/scenes/smoke_flipbook.png", 256, 256, smoke_flipbook())
