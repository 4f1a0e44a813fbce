#!/usr/bin/env python3
"""Seed inputs for tests/fuzz/fuzz_gltf.c, from scenes/ and ../shared/models.

The fuzz target loads from memory without a base directory, so every seed
must be self-contained: a .gltf is written with its external buffers inlined
as data: URIs (minified JSON), and again as a .glb with buffer 0 in the
binary chunk; a .glb is copied as it is. Seeds larger than --max-bytes are
skipped (slow to mutate, and they reach no code the small ones miss).

    python3 tests/fuzz/make_seeds.py OUT_DIR [MODEL_DIR...] [--max-bytes N]
"""
import argparse
import base64
import json
import os
import struct
import sys


def glb(doc, bin_data):
    """GLB 2.0 container: 12-byte header, JSON chunk, optional BIN chunk."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if bin_data is not None:
        bin_data += b"\0" * (-len(bin_data) % 4)
        chunks += struct.pack("<II", len(bin_data), 0x004E4942) + bin_data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def inline(path):
    """The .gltf at path with every external buffer read and inlined, and
    the bytes of buffer 0 (None when it has none)."""
    with open(path, "rb") as f:
        doc = json.load(f)
    first = None
    for i, b in enumerate(doc.get("buffers", [])):
        uri = b.get("uri")
        if uri is None:
            continue
        if uri.startswith("data:"):
            data = base64.b64decode(uri.split(",", 1)[1])
        else:
            with open(os.path.join(os.path.dirname(path), uri), "rb") as f:
                data = f.read()
        if i == 0:
            first = data
        b["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    return doc, first


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("dirs", nargs="*", default=["scenes", "../shared/models"])
    ap.add_argument("--max-bytes", type=int, default=256 * 1024)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    written = skipped = 0

    def emit(name, data):
        nonlocal written, skipped
        if len(data) > args.max_bytes:
            skipped += 1
            return
        with open(os.path.join(args.out, name), "wb") as f:
            f.write(data)
        written += 1

    for top in args.dirs:
        if not os.path.isdir(top):
            print(f"make_seeds: {top} absent, skipped", file=sys.stderr)
            continue
        for root, _, files in sorted(os.walk(top)):
            for fn in sorted(files):
                path = os.path.join(root, fn)
                stem = os.path.splitext(fn)[0]
                if fn.endswith(".glb"):
                    with open(path, "rb") as f:
                        emit(stem + ".glb", f.read())
                elif fn.endswith(".gltf"):
                    doc, first = inline(path)
                    emit(stem + ".gltf", json.dumps(doc, separators=(",", ":")).encode())
                    if first is not None:
                        del doc["buffers"][0]["uri"]
                        emit(stem + ".as.glb", glb(doc, first))
    print(f"make_seeds: {written} seeds in {args.out} ({skipped} over {args.max_bytes} bytes)")


if __name__ == "__main__":
    main()
