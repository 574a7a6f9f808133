"""Just enough PNG reading for screenshot checks (8-bit RGB/RGBA, no interlace).

Rows filtered with None or Sub do not depend on the row above, so they (and
the Up rows that follow a decoded row) are decoded exactly; the others are
skipped. That is plenty to tell a rendered page from a blank one.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np


def decoded_rows(data: bytes) -> tuple[int, int, list[np.ndarray]]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos : pos + 8])
        chunk = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and colour in (2, 6) and interlace == 0, "unsupported PNG"
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * bpp + 1
    rows, previous = [], None
    for y in range(height):
        ftype, line = raw[y * stride], np.frombuffer(raw[y * stride + 1 : (y + 1) * stride], dtype=np.uint8)
        if ftype == 0:
            row = line.copy()
        elif ftype == 1:
            row = (np.cumsum(line.reshape(width, bpp).astype(np.int64), axis=0) % 256).astype(np.uint8).ravel()
        elif ftype == 2 and previous is not None:
            row = (line.astype(np.int64) + previous) % 256
            row = row.astype(np.uint8)
        else:
            previous = None
            continue
        rows.append(row.reshape(width, bpp))
        previous = row.astype(np.int64)
    return width, height, rows


def distinct_colours(data: bytes) -> int:
    _, _, rows = decoded_rows(data)
    if not rows:
        return 0
    pixels = np.concatenate(rows)[:, :3]
    return len(np.unique(pixels[:, 0].astype(np.int64) << 16 | pixels[:, 1].astype(np.int64) << 8 | pixels[:, 2]))
