#!/bin/sh
# mix.sh: where the vertex stage's instructions go and what share of the
# machine's measured FP32 ceiling it reaches (never part of make test).
#   usage: bench/mix.sh [GLINT [ROUNDS [TRIANGLES [LIGHTS]]]]
#   make bench-mix
# 1. the vertex stage's time, best of ROUNDS runs of 3 frames (native);
# 2. the ceiling: build/bench-peak (the device line: PoCL's own float8 FMA
#    chains), best of ROUNDS;
# 3. one run under callgrind (first frame + 1 timed frame), counting every
#    instruction of the vertex kernel's work-group function, and
#    bench/mix.py's classes and FLOP count from it.
# Scene: ../shared/tools/gen_scene.py --kind spheres, seed 1 (GLINT_SHARED);
# 100k triangles x 256 lights by default (callgrind takes about a minute).
set -eu
glint=${1:-build/glint} rounds=${2:-3} tris=${3:-100000} lights=${4:-256}
peak_bin=${GLINT_BENCH_PEAK:-$(dirname "$glint")/bench-peak}
shared=${GLINT_SHARED:-../shared}
dir=${GLINT_BENCH_SCRATCH:-${TMPDIR:-/tmp}/glint-bench}/mix
mkdir -p "$dir"
f=$dir/spheres-$tris-$lights.gltf
[ -s "$f" ] || python3 "$shared/tools/gen_scene.py" --kind spheres --triangles "$tris" \
    --lights "$lights" --seed 1 --out "$f" >/dev/null
best=$(for r in $(seq "$rounds"); do
  "$glint" render "$f" -o "$dir/out.ppm" --frames 3 --json
done | python3 -c "
import json, sys
runs = [json.loads(l) for l in sys.stdin if l.startswith('{')]
d = min(runs, key=lambda d: d['vertex_ms'])
print(d['vertex_ms'], d['vertex_light_evals'])")
ms=${best% *} evals=${best#* }
peak=$("$peak_bin" "$rounds" | python3 -c "
import json, sys
for l in sys.stdin:
    d = json.loads(l)
    if d['what'] == 'device': print(d['gflops'])")
echo "scene: $f"
valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file="$dir/callgrind.out" \
    --toggle-collect='*pocl_kernel_glint_vertex*' \
    "$glint" render "$f" -o "$dir/out.ppm" --frames 1 >/dev/null 2>"$dir/callgrind.log"
python3 "$(dirname "$0")/mix.py" "$dir/callgrind.out" 'pocl_kernel_glint_vertex' 2 \
    "$ms" "$evals" "$peak"
