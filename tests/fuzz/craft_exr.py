#!/usr/bin/env python3
"""craft_exr.py IN.exr OUT_DIR: hostile EXR inputs made from one of glint's
own files, for the EXR fuzz target's seeds and committed corpus
(tests/fuzz/fuzz_exr.c): data windows near the int32 limits and offset in
x, channel lists with unknown and duplicate names, chunk tables pointing
outside the file, truncated files, and a tiled image built by hand."""
import os
import struct
import sys


def attributes(b):
    """(name, type, value offset, size) of every header attribute, and the
    offset just past the header's terminating zero."""
    at, out = 8, []
    while b[at] != 0:
        n = b.index(b"\0", at)
        name = b[at:n].decode()
        t = b.index(b"\0", n + 1)
        typ = b[n + 1:t].decode()
        size = struct.unpack_from("<i", b, t + 1)[0]
        out.append((name, typ, t + 5, size))
        at = t + 5 + size
    return out, at + 1


def attr(name, typ, value):
    return name.encode() + b"\0" + typ.encode() + b"\0" + struct.pack("<i", len(value)) + value


def tiled(chlist, w, h):
    """A single-part tiled EXR of w x h half pixels (channels chlist: B, G,
    R), one 8 x 8 tile, uncompressed: what OpenEXR writes, by hand."""
    box = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    head = (attr("channels", "chlist", chlist) + attr("compression", "compression", b"\0") +
            attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box) +
            attr("lineOrder", "lineOrder", b"\0") +
            attr("pixelAspectRatio", "float", struct.pack("<f", 1)) +
            attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
            attr("screenWindowWidth", "float", struct.pack("<f", 1)) +
            attr("tiles", "tiledesc", struct.pack("<IIB", 8, 8, 0)) +
            attr("type", "string", b"tiledimage") + b"\0")
    data = b"".join(struct.pack("<e", 0.25 * (c + 1) + 0.01 * x)
                    for y in range(h) for c in range(3) for x in range(w))
    chunk = struct.pack("<iiiii", 0, 0, 0, 0, len(data)) + data
    start = 8 + len(head) + 8  # magic and version, header, a one-entry offset table
    return (b"\x76\x2f\x31\x01" + b"\x02\x02\x00\x00" + head + struct.pack("<Q", start) +
            chunk)


def main():
    src, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    b = bytearray(open(src, "rb").read())
    attrs, end = attributes(b)
    where = {a[0]: a for a in attrs}

    def save(name, data):
        open(os.path.join(out, name), "wb").write(bytes(data))

    dw = where["dataWindow"][2]
    for name, box in [("window_int32_max.exr", (0, 0, 0x7FFFFFFE, 0x7FFFFFFE)),
                      ("window_int32_min.exr", (-0x80000000, -0x80000000, 0x7FFFFFFF, 0)),
                      ("window_wide.exr", (0, 0, 46340, 46340)),
                      ("window_empty.exr", (5, 5, 4, 4)),
                      ("window_one_row_huge.exr", (0, 0, 0x7FFFFFF0, 0))]:
        c = bytearray(b)
        struct.pack_into("<iiii", c, dw, *box)
        save(name, c)
    ch = where["channels"][2]
    # the entries' names are one byte each here (B, G, R): rename them
    names = [i for i in range(ch, ch + where["channels"][3]) if b[i] in b"BGR" and b[i + 1] == 0]
    for name, new in [("channels_duplicate.exr", b"RRR"), ("channels_unknown.exr", b"QXY"),
                      ("channels_two_r.exr", b"BRR")]:
        c = bytearray(b)
        for i, k in zip(names, new):
            c[i] = k
        save(name, c)
    chunks = (len(b) - end) // 8  # an upper bound; the first offsets are what matters
    for name, off in [("chunk_past_end.exr", 1 << 40), ("chunk_negative.exr", (1 << 64) - 8),
                      ("chunk_zero.exr", 0), ("chunk_at_header.exr", 8)]:
        c = bytearray(b)
        struct.pack_into("<Q", c, end, off)
        save(name, c)
    # a data window offset in x (valid: scanline chunks name their y only)
    c = bytearray(b)
    x0, y0, x1, y1 = struct.unpack_from("<iiii", c, dw)
    struct.pack_into("<iiii", c, dw, x0 - 3, y0, x1 - 3, y1)
    save("window_offset_x.exr", c)
    # a tiled image (one 8 x 8 tile, no compression) with the same channels
    save("tiled_8x8.exr", tiled(b[where["channels"][2]:where["channels"][2] + where["channels"][3]],
                                 x1 - x0 + 1, y1 - y0 + 1))
    save("truncated_header.exr", b[:end - 3])
    save("truncated_chunks.exr", b[:end + 8 * 1 + 5])
    save("magic_only.exr", b[:8])
    del chunks


if __name__ == "__main__":
    main()
