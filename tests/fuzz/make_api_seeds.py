#!/usr/bin/env python3
"""make_api_seeds.py OUT_DIR: seed programs for the API fuzz target
(tests/fuzz/fuzz_api.c): a scene built call by call and rendered in each
shading mode, with glass, shadows and an area light, and a few hostile
ones (NaN positions, out-of-range indices, absurd frames, NULLs). Each
byte is read as fuzz_api.c reads it: an opcode (mod 14), then its
arguments (a float is one byte < 200, (b - 100) / 25, or 200+ and raw
bits)."""
import os
import random
import struct
import sys

F = lambda x: bytes([max(0, min(199, int(round(x * 25 + 100))))])  # a small float
RAW = lambda f: bytes([255]) + struct.pack("<f", f)  # raw bits


def material(kd=(0.8, 0.6, 0.4), ks=0.5, ns=2.0, kt=0.0):
    b = bytes([1])
    for k in range(3):
        b += F(0.1) + F(kd[k]) + F(ks)
    b += F(ns) + (bytes([0]) if kt == 0 else bytes([200]) + F(kt))
    b += bytes([0, 0]) + F(1.5) + F(0) + F(0)
    return b


def mesh(tris, indexed=True, nan=False):
    verts = []
    for t in tris:
        verts += t
    b = bytes([2, len(verts)])
    for v in verts:
        for k in range(3):
            b += (RAW(float("nan")) if nan and k == 0 else F(v[k])) + F((0, 0, 1)[k]) + bytes([200])
    flags = 2 | (8 if indexed else 0)
    b += bytes([flags])
    if indexed:
        b += bytes([len(verts)]) + b"".join(bytes([0, i]) for i in range(len(verts)))
    b += bytes([0, 0])  # material 0
    return b


def light(kind, pos, d=(0, 0, -1), shadows=0):
    b = bytes([3, kind])
    for k in range(3):
        b += F(pos[k]) + F(d[k]) + F(1.0)
    b += F(2.0) + bytes([3]) + F(1) + F(1) + F(0.1) + F(0.01) + F(0.2) + F(0.6) + bytes([0]) + F(1)
    b += bytes([shadows])
    return b


def frame(w, h):
    return bytes([8, 0, w - 1, h - 1])


def render(shading, shadows=0, refraction=0):
    return bytes([9, shading, 0, 0, refraction, shadows, 0, 1, 0])


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    quad = [[(-1, -1, 0), (1, -1, 0), (1, 1, 0)], [(-1, -1, 0), (1, 1, 0), (-1, 1, 0)]]
    base = bytes([0]) + material() + mesh(quad) + light(1, (0, 0, 1.5))
    seeds = {}
    for sh in range(3):
        seeds[f"quad_shading{sh}"] = base + frame(32, 24) + render(sh)
    seeds["glass"] = (bytes([0]) + material() + material(kt=0.6) + mesh(quad) +
                      light(1, (0, 0, 2)) + frame(16, 16) + render(0) + render(1))
    seeds["shadows"] = base + light(2, (0, 0, 2), shadows=1) + frame(24, 24) + render(0, 2) + render(2, 2)
    seeds["area"] = base + bytes([4, 0]) + F(1) + F(1) + bytes([0, 2, 2]) + F(1) * 3 + F(1) + bytes([0]) + frame(16, 16) + render(0)
    seeds["nan_mesh"] = bytes([0]) + material() + mesh(quad, nan=True) + frame(8, 8) + render(0)
    seeds["bad_indices"] = (bytes([0]) + material() + bytes([2, 3]) + (F(0) * 9) * 3 +
                            bytes([8 | 2, 6]) + bytes([250]) + struct.pack("<I", 99) + bytes([0, 1] * 5) + bytes([0, 0]) + frame(8, 8) + render(0))
    seeds["absurd_frame"] = base + bytes([8, 255]) + struct.pack("<II", 0xFFFFFFFF, 7) + render(0)
    seeds["nulls"] = base + frame(8, 8) + bytes([11, 0, 11, 1, 11, 2, 11, 3, 11, 4, 12, 0, 12, 200, 13]) + render(0)
    seeds["camera_settings"] = (base + bytes([5]) + F(0) * 16 + bytes([0, 0]) + F(0.8) + F(1) + F(0.1) + F(0) +
                                bytes([6]) + F(0.1) * 3 + bytes([1, 1, 0]) + frame(20, 10) + render(0) + render(2))
    rng = random.Random(1)
    for i in range(4):
        seeds[f"random{i}"] = base + bytes(rng.randrange(256) for _ in range(200))
    for name, b in seeds.items():
        open(os.path.join(out, name), "wb").write(b)
    print(f"make_api_seeds: {len(seeds)} seeds in {out}")


if __name__ == "__main__":
    main()
