#!/bin/sh
# specialize.sh: what kernel specialization buys. Renders three scenes with
# the program built for their features and with the general program (every
# feature compiled in), interleaved, best of ROUNDS, and prints the vertex
# stage and frame times and their ratios (never part of make test).
#   usage: bench/specialize.sh [GLINT [ROUNDS [TRIANGLES]]]
#   make bench-specialize
# Scenes (from ../shared/tools/gen_scene.py, seed 1, GLINT_SHARED):
#   dir-infinite  spheres, 256 lights all made directional, infinite viewer
#                 (H constant per light: no per-vertex light vector at all)
#   ks0           spheres, 256 mixed lights, ks = 0 everywhere (no specular)
#   mixed         spheres, 256 mixed lights as generated (every light kind)
set -eu
glint=${1:-build/glint} rounds=${2:-5} tris=${3:-200000}
shared=${GLINT_SHARED:-../shared}
dir=${GLINT_BENCH_SCRATCH:-${TMPDIR:-/tmp}/glint-bench}/specialize
mkdir -p "$dir"
base=$dir/mixed.gltf
[ -s "$base" ] || python3 "$shared/tools/gen_scene.py" --kind spheres --triangles "$tris" \
    --lights 256 --seed 1 --out "$base" >/dev/null
python3 - "$base" <<'PY'
import json, os, sys
base = sys.argv[1]
d = json.load(open(base))
def write(name, edit):
    e = json.loads(json.dumps(d))
    edit(e)
    out = os.path.join(os.path.dirname(base), name + ".gltf")
    for b in e.get("buffers", []):  # the .bin stays next to mixed.gltf
        b["uri"] = os.path.basename(b["uri"])
    json.dump(e, open(out, "w"))
def directional(e):
    for l in e["extensions"]["KHR_lights_punctual"]["lights"]:
        l["type"] = "directional"
        l.pop("spot", None); l.pop("range", None); l.pop("extras", None)
    s = e["scenes"][e.get("scene", 0)]
    s.setdefault("extras", {})["infinite_viewer"] = True
def ks0(e):
    for m in e["materials"]:
        ph = m.get("extras", {}).get("phong")
        if ph is not None:
            ph["ks"] = [0, 0, 0]
            ph.pop("fresnel", None)
write("dir-infinite", directional)
write("ks0", ks0)
PY
printf '%-13s %10s %10s %7s %10s %10s %7s\n' scene "vertex sp" "general" ratio "frame sp" general ratio
for sc in dir-infinite ks0 mixed; do
  f=$dir/$sc.gltf
  "$glint" info "$f" | sed -n 's/^kernel: *compiled in:/  compiled in:/p; s/^ *left out:/  left out:/p' >&2
  for r in $(seq "$rounds"); do
    for k in specialized general; do
      "$glint" render "$f" -o "$dir/out.ppm" --kernel $k --frames 5 --json |
        sed "s/^/$k /"
    done
  done | python3 -c "
import json, sys
best = {}
for line in sys.stdin:
    k, j = line.split(' ', 1)
    d = json.loads(j)
    v, fr = best.get(k, (1e30, 1e30))
    best[k] = (min(v, d['vertex_ms']), min(fr, d['frame_ms_min']))
s, g = best['specialized'], best['general']
print('%-13s %10.1f %10.1f %7.2f %10.1f %10.1f %7.2f' % ('$sc', s[0], g[0], g[0] / s[0], s[1], g[1], g[1] / s[1]))"
done
