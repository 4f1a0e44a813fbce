#!/bin/sh
# lights.sh: the vertex stage's cost against the number of lights, up to
# 16384, with the lights read from global memory and staged through local
# memory in tiles (--light-staging), best of ROUNDS, interleaved (never part
# of make test). The cost should grow linearly with lights x vertices: the
# last columns are the time per vertex-light evaluation.
#   usage: bench/lights.sh [GLINT [ROUNDS [TRIANGLES [LIGHTS...]]]]
#   make bench-lights
# Scenes: ../shared/tools/gen_scene.py --kind spheres, seed 1 (GLINT_SHARED).
set -eu
glint=${1:-build/glint} rounds=${2:-3} tris=${3:-100000}
[ $# -gt 3 ] && shift 3 || set --
lights=${*:-256 1024 4096 10000 16384}
shared=${GLINT_SHARED:-../shared}
dir=${GLINT_BENCH_SCRATCH:-${TMPDIR:-/tmp}/glint-bench}/lights
mkdir -p "$dir"
printf '%7s %9s %9s %12s %12s %10s %10s\n' lights vertices "M evals" "global ms" "local ms" \
    "ns/eval g" "ns/eval l"
for n in $lights; do
  f=$dir/spheres-$tris-$n.gltf
  [ -s "$f" ] || python3 "$shared/tools/gen_scene.py" --kind spheres --triangles "$tris" \
      --lights "$n" --seed 1 --out "$f" >/dev/null
  for r in $(seq "$rounds"); do
    for k in global local; do
      "$glint" render "$f" -o "$dir/out.ppm" --light-staging $k --frames 3 --json | sed "s/^/$k /"
    done
  done | python3 -c "
import json, sys
best, ev, nv = {}, 0, 0
for line in sys.stdin:
    k, j = line.split(' ', 1)
    d = json.loads(j)
    assert d['light_staging'] == k, (k, d['light_staging'])
    best[k] = min(best.get(k, 1e30), d['vertex_ms'])
    ev, nv = d['vertex_light_evals'], d['vertices']
g, l = best['global'], best['local']
print('%7d %9d %9.1f %12.1f %12.1f %10.3f %10.3f' % ($n, nv, ev / 1e6, g, l, g * 1e6 / ev, l * 1e6 / ev))"
done
