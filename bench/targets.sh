#!/bin/sh
# targets.sh: the speed targets of the issues, glint and gl-peer side by side
# (../shared/tools/vs-peer.sh, interleaved, best frame_ms_min of ROUNDS rounds),
# at 1920x1080 on gen_scene.py spheres scenes (seed 1):
#   1M triangles x 256 lights (lighting), 1M x 1 and 100k x 1 (raster),
#   100k x 8 per-pixel (--shading phong on both)
#   usage: bench/targets.sh [ROUNDS]       (needs ../shared and gl-peer, see vs-peer.sh)
set -eu
rounds=${1:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
shared=${GLINT_SHARED:-$here/../shared}
glint=$here/build/glint
[ -x "$glint" ] || make -C "$here" -s build/glint
scratch=${TMPDIR:-/tmp}/glint-peer-check
mkdir -p "$scratch"
printf '%-28s %10s %10s %10s  %s\n' case "glint ms" "peer ms" "peer/glint" "covered px within 1 step"
for spec in 1000000:256:gouraud:3 1000000:1:gouraud:10 100000:1:gouraud:10 100000:8:phong:5; do
  IFS=: read -r tris lights shading frames <<EOT
$spec
EOT
  scene=$scratch/spheres_${tris}_${lights}.gltf
  [ -f "$scene" ] || python3 "$shared/tools/gen_scene.py" --kind spheres --triangles "$tris" \
      --lights "$lights" --seed 1 --out "$scene" > /dev/null
  best_g=1e30 best_p=1e30 agree=""
  for r in $(seq "$rounds"); do
    out=$(GLINT_OPTS="--shading $shading" PEER_OPTS="--shading $shading" \
          bash "$shared/tools/vs-peer.sh" "$glint" "$scene" 1920 1080 "$frames")
    g=$(echo "$out" | sed -n 's/^frame_ms_min: glint \([0-9.]*\) vs peer \([0-9.]*\).*/\1/p')
    p=$(echo "$out" | sed -n 's/^frame_ms_min: glint \([0-9.]*\) vs peer \([0-9.]*\).*/\2/p')
    best_g=$(python3 -c "print(min($g, $best_g))")
    best_p=$(python3 -c "print(min($p, $best_p))")
    agree=$(echo "$out" | sed -n 's/^covered pixels [0-9]*; within 1 step \([0-9.]*\).*/\1/p')
  done
  printf '%-28s %10.1f %10.1f %10.2f  %s\n' "${tris} x ${lights} $shading" "$best_g" "$best_p" \
    "$(python3 -c "print($best_p / $best_g)")" "$agree"
done
