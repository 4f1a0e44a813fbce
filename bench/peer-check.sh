#!/bin/sh
# glint against gl-peer (Mesa llvmpipe) side by side: for each case, renders
# with both at 1920x1080, interleaved (../shared/tools/vs-peer.sh), ROUNDS
# times, and prints the best frame_ms_min of each, their ratio and the image
# agreement (share of covered pixels within 1 step, from the last round).
#   usage: bench/peer-check.sh [ROUNDS [SET]]   (needs ../shared; builds gl-peer
#   under /tmp/gl-peer with: apt-get install -y libosmesa6-dev nlohmann-json3-dev)
# SET check (default): the end-to-end cross-check, spheres 100k x 8 lights and
#   two real models (DamagedHelmet, UtahTeapot, headlight)
# SET targets: the issues' speed targets on gen_scene.py spheres (seed 1):
#   1M triangles x 256 lights, 1M x 1, 100k x 1, 100k x 8 per-pixel
set -eu
rounds=${1:-3} set=${2:-check}
here=$(cd "$(dirname "$0")/.." && pwd)
shared=${GLINT_SHARED:-$here/../shared}
glint=$here/build/glint
[ -x "$glint" ] || make -C "$here" -s build/glint
scratch=${TMPDIR:-/tmp}/glint-peer-check
mkdir -p "$scratch"
# case specs: SCENE:SHADING:FRAMES, SCENE a file or spheres-TRIANGLES-LIGHTS
case $set in
  check) cases="spheres-100000-8:gouraud:10 $shared/models/DamagedHelmet/DamagedHelmet.gltf:gouraud:10
                $shared/models/UtahTeapot/teapot.gltf:gouraud:10" ;;
  targets) cases="spheres-1000000-256:gouraud:3 spheres-1000000-1:gouraud:10
                  spheres-100000-1:gouraud:10 spheres-100000-8:phong:5" ;;
  *) echo "peer-check.sh: SET must be check or targets, not '$set'" >&2; exit 2 ;;
esac
printf '%-36s %10s %10s %10s  %s\n' case "glint ms" "peer ms" "peer/glint" "covered px within 1 step"
for spec in $cases; do
  scene=${spec%%:*} rest=${spec#*:}
  shading=${rest%%:*} frames=${rest#*:}
  name=$(basename "$scene")
  case $scene in
    spheres-*)
      tris=$(echo "$scene" | cut -d- -f2) lights=$(echo "$scene" | cut -d- -f3)
      scene=$scratch/spheres_${tris}_${lights}.gltf
      [ -f "$scene" ] || python3 "$shared/tools/gen_scene.py" --kind spheres --triangles "$tris" \
          --lights "$lights" --seed 1 --out "$scene" > /dev/null
      name="spheres ${tris} x ${lights}" ;;
  esac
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
  printf '%-36s %10.1f %10.1f %10.2f  %s\n' "$name $shading" "$best_g" "$best_p" \
    "$(python3 -c "print($best_p / $best_g)")" "$agree"
done
