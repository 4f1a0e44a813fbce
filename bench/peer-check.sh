#!/bin/sh
# The end-to-end cross-check against gl-peer (Mesa llvmpipe): for each scene,
# renders with glint and gl-peer at 1920x1080, interleaved, ROUNDS times, and
# prints the best frame time of each, their ratio and the image agreement
# (share of covered pixels within 1, 2 and 8 steps, from the last round).
#   usage: bench/peer-check.sh [ROUNDS]      (needs ../shared; builds gl-peer
#   under /tmp/gl-peer with: apt-get install -y libosmesa6-dev nlohmann-json3-dev)
set -eu
rounds=${1:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
shared=${GLINT_SHARED:-$here/../shared}
glint=$here/build/glint
[ -x "$glint" ] || make -C "$here" -s build/glint
scratch=${TMPDIR:-/tmp}/glint-peer-check
mkdir -p "$scratch"
spheres=$scratch/spheres_100000_8.gltf
[ -f "$spheres" ] || python3 "$shared/tools/gen_scene.py" --kind spheres --triangles 100000 \
    --lights 8 --seed 1 --out "$spheres" > /dev/null
for scene in "$spheres" "$shared/models/DamagedHelmet/DamagedHelmet.gltf" \
             "$shared/models/UtahTeapot/teapot.gltf"; do
  best_g=""; best_p=""; agree=""
  for r in $(seq "$rounds"); do
    out=$(bash "$shared/tools/vs-peer.sh" "$glint" "$scene" 1920 1080 10)
    g=$(echo "$out" | sed -n 's/^frame_ms_min: glint \([0-9.]*\) vs peer \([0-9.]*\).*/\1/p')
    p=$(echo "$out" | sed -n 's/^frame_ms_min: glint \([0-9.]*\) vs peer \([0-9.]*\).*/\2/p')
    best_g=$(python3 -c "print(min(x for x in [$g${best_g:+,$best_g}]))")
    best_p=$(python3 -c "print(min(x for x in [$p${best_p:+,$best_p}]))")
    agree=$(echo "$out" | grep '^covered pixels')
  done
  printf '%s\n  best frame_ms_min over %s rounds: glint %.1f, gl-peer %.1f, peer/glint %.2f\n  %s\n' \
    "$(basename "$scene")" "$rounds" "$best_g" "$best_p" \
    "$(python3 -c "print($best_p / $best_g)")" "$agree"
done
