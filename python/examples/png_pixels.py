#!/usr/bin/env python3
"""png_pixels.py A.png B.png: compares the decoded pixels of two 8-bit,
non-interlaced PNGs (standard library only) and reports the first difference.
Exit status 0 if the pixels are equal."""

import struct
import sys
import zlib


def decode(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, color, _, _, interlace = ihdr
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[color]
    if depth != 8 or interlace:
        raise ValueError(f"{path}: only 8-bit non-interlaced PNGs are supported")
    raw, stride, bpp = zlib.decompress(idat), w * channels, channels
    out, prev = bytearray(), bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out += line
        prev = line
    return w, h, channels, bytes(out)


def main():
    a, b = decode(sys.argv[1]), decode(sys.argv[2])
    if a[:3] != b[:3]:
        print(f"size/channels differ: {a[:3]} vs {b[:3]}")
        return 1
    w, _, ch, pa = a
    pb = b[3]
    diff = [i for i in range(len(pa)) if pa[i] != pb[i]]
    if not diff:
        print("decoded pixels are equal (the files differ only in encoding)")
        return 0
    i = diff[0]
    p = i // ch
    print(f"{len(diff)} channel values differ; first at pixel ({p % w}, {p // w}): "
          f"{tuple(pa[p * ch:(p + 1) * ch])} vs {tuple(pb[p * ch:(p + 1) * ch])}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
