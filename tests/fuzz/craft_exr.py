#!/usr/bin/env python3
"""craft_exr.py IN.exr OUT_DIR: hostile EXR inputs made from one of glint's
own files, for the EXR fuzz target's seeds and committed corpus
(tests/fuzz/fuzz_exr.c): data windows near the int32 limits, channel lists
with unknown and duplicate names, chunk tables pointing outside the file,
a truncated file."""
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
    save("truncated_header.exr", b[:end - 3])
    save("truncated_chunks.exr", b[:end + 8 * 1 + 5])
    save("magic_only.exr", b[:8])
    del chunks


if __name__ == "__main__":
    main()
