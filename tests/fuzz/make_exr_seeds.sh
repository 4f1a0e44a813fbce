#!/bin/sh
# make_exr_seeds.sh GLINT OUT_DIR: seeds for the EXR fuzz target
# (tests/fuzz/fuzz_exr.c): glint's own EXR files, half and float (the ZIP
# compression glint writes), at sizes that exercise the chunking: 1 x 1,
# 1 x 37 and 37 x 1 (ZIP's 16-row chunks, the last one partial), 16 x 9,
# the demo at 8 x 5, and hostile files made from the 5 x 3 one.
set -e
glint=$1
out=$2
mkdir -p "$out"
here=$(dirname "$0")
scenes=$here/../../scenes
for size in "1 1" "1 37" "37 1" "16 9" "5 3"; do
  set -- $size
  "$glint" render "$scenes/quad.gltf" -o "$out/quad_${1}x${2}_half.exr" --width "$1" --height "$2" \
    >/dev/null 2>&1
  "$glint" render "$scenes/quad.gltf" -o "$out/quad_${1}x${2}_float.exr" --width "$1" --height "$2" \
    --exr-float >/dev/null 2>&1
done
"$glint" render "$scenes/demo.gltf" -o "$out/demo_8x5_half.exr" --width 8 --height 5 \
  >/dev/null 2>&1
"$glint" render "$scenes/demo.gltf" -o "$out/demo_8x5_float.exr" --width 8 --height 5 --exr-float \
  >/dev/null 2>&1
# and hostile ones made from them (tests/fuzz/craft_exr.py)
python3 "$here/craft_exr.py" "$out/quad_5x3_half.exr" "$out"
echo "make_exr_seeds: $(ls "$out" | wc -l) seeds in $out"
