#!/bin/sh
# test_cli.sh: end-to-end tests of the glint command-line tool.
# usage: test_cli.sh GLINT_BINARY SCENES_DIR
# Prints one line per check and "N passed, M failed" last; exits non-zero on
# any failure. GLINT_TEST_VALGRIND=1 adds leak checks under valgrind (slow).
glint=$1
scenes=$2
if [ -z "$glint" ] || [ -z "$scenes" ]; then
  echo "usage: $0 GLINT_BINARY SCENES_DIR" >&2
  exit 2
fi
case $glint in /*) ;; *) glint=$(pwd)/$glint ;; esac
header=$(dirname "$0")/../include/glint.h

tmp=$(mktemp -d "${TMPDIR:-/tmp}/glint_cli.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'rm -rf "$tmp"; exit 1' HUP INT TERM

pass=0
fail=0
quad=$scenes/quad.gltf

ok() { pass=$((pass + 1)); echo "ok:   $1"; }
bad() {
  fail=$((fail + 1)); echo "FAIL: $1"
  if [ -s "$tmp/err" ]; then sed 's/^/      stderr: /' "$tmp/err" | head -n 8; fi
}

# run EXPECTED_RC NAME ARGS...: runs glint, stdout to $tmp/out, stderr to $tmp/err.
run() {
  want=$1; name=$2; shift 2
  "$glint" "$@" >"$tmp/out" 2>"$tmp/err"
  got=$?
  if [ "$got" -eq "$want" ]; then ok "$name"; return 0; fi
  bad "$name (exit $got, want $want)"
  return 1
}

# expect_stderr NAME PATTERN: the last run's stderr matches PATTERN (grep -E).
expect_stderr() {
  if grep -Eq "$2" "$tmp/err"; then ok "$1"; else bad "$1 (stderr lacks /$2/)"; fi
}

# magic NAME FILE HEX: FILE exists and starts with the bytes HEX.
magic() {
  n=$((${#3} / 2))
  if [ ! -s "$2" ]; then bad "$1 ($2 missing or empty)"; return; fi
  got=$(od -An -tx1 -N"$n" "$2" | tr -d ' \n')
  if [ "$got" = "$3" ]; then ok "$1"; else bad "$1 (starts with $got, want $3)"; fi
}

have_python=0
if command -v python3 >/dev/null 2>&1; then have_python=1; fi

# json_check NAME PYTHON_ASSERTS: the last run's stdout is one line of JSON
# (bound to d) for which the Python statements hold.
json_check() {
  if [ "$have_python" -eq 0 ]; then echo "skip: $1 (no python3)"; return; fi
  lines=$(wc -l <"$tmp/out" | tr -d ' ')
  if [ "$lines" != 1 ]; then bad "$1 ($lines lines on stdout, want 1)"; return; fi
  if python3 -c '
import json, math, sys
d = json.loads(sys.stdin.read())
def num(x): return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
def has(*keys):
    missing = [k for k in keys if k not in d]
    assert not missing, "missing keys: %s" % missing
'"$2" <"$tmp/out" 2>"$tmp/err"; then
    ok "$1"
  else
    bad "$1"
  fi
}

# ---------------------------------------------------------------- no scene needed
run 0 "--help exits 0" --help
if grep -q "usage" "$tmp/out"; then ok "--help prints usage on stdout"; else bad "--help prints usage on stdout"; fi
run 0 "-h exits 0" -h
run 0 "render --help exits 0" render --help
if grep -q "usage: glint render" "$tmp/out"; then ok "render --help text"; else bad "render --help text"; fi
run 0 "info --help exits 0" info --help
run 0 "devices --help exits 0" devices --help
run 0 "encode --help exits 0" encode --help
if grep -q "usage: glint encode" "$tmp/out" && grep -q -- "--dither" "$tmp/out"; then ok "encode --help text"; else bad "encode --help text"; fi
if "$glint" render --help | grep -q -- "--dither"; then ok "render --help lists the post stage options"; else bad "render --help lists the post stage options"; fi
run 2 "no arguments -> usage error"

run 0 "--version exits 0" --version
if grep -Eq '^glint [0-9]+\.[0-9]+\.[0-9]+$' "$tmp/out"; then ok "--version prints glint X.Y.Z"
else bad "--version prints glint X.Y.Z (got: $(cat "$tmp/out"))"; fi
if [ -f "$header" ]; then
  v=""
  for part in MAJOR MINOR PATCH; do
    n=$(sed -n "s/^#define GLINT_VERSION_$part \\([0-9]*\\).*/\\1/p" "$header")
    v=${v:+$v.}$n
  done
  if [ "$(cat "$tmp/out")" = "glint $v" ]; then ok "--version matches the header ($v)"
  else bad "--version matches the header ($v)"; fi
fi

run 2 "unknown option -> 2" --no-such-option
expect_stderr "unknown option is named" "no-such-option"
run 2 "unknown command -> 2" frobnicate
run 2 "render: unknown option -> 2" render "$quad" -o "$tmp/u.png" --bogus
run 2 "render: option missing its argument -> 2" render "$quad" -o "$tmp/u.png" --width
run 2 "render: flag given an argument -> 2" render "$quad" -o "$tmp/u.png" --json=1

for w in 0 -1 32768 abc 64x "" 1e3 " 64" 99999999999999999999; do
  run 2 "bad --width '$w' -> 2" render "$quad" -o "$tmp/u.png" --width "$w"
done
expect_stderr "bad width names the option" "width"
run 2 "bad --height -> 2" render "$quad" -o "$tmp/u.png" --height 0
expect_stderr "bad height names the option" "height"
for f in -1 100001 2.5 x; do
  run 2 "bad --frames '$f' -> 2" render "$quad" -o "$tmp/u.png" --frames "$f"
done
for g in 0 -2.2 abc inf nan 2.2x; do
  run 2 "bad --gamma '$g' -> 2" render "$quad" -o "$tmp/u.png" --gamma "$g"
done
run 2 "bad --interp -> 2" render "$quad" -o "$tmp/u.png" --interp cubic
run 2 "unknown output extension -> 2" render "$quad" -o "$tmp/u.jpg"
run 2 "output without extension -> 2" render "$quad" -o "$tmp/u"
run 2 "render without -o -> 2" render "$quad"
run 2 "render without SCENE -> 2" render -o "$tmp/u.png"
run 2 "render with two scenes -> 2" render "$quad" "$quad" -o "$tmp/u.png"
run 2 "info without SCENE -> 2" info
run 2 "encode without IN -> 2" encode -o "$tmp/u.png"
run 2 "encode without -o -> 2" encode "$tmp/in.exr"
run 2 "encode to .exr -> 2" encode "$tmp/in.exr" -o "$tmp/u.exr"
for opt in "--dither floyd" "--dither ''" "--bits 0" "--bits 9" "--bits 2.5" "--scan spiral" \
           "--domain log" "--saturate wrap" "--exposure abc" "--exposure 65" "--exposure nan" \
           "--display-max 0" "--display-max -1" "--seed -1" "--seed 4294967296" "--gamma 0"; do
  eval "set -- $opt"
  run 2 "encode: bad $opt -> 2" encode "$tmp/in.exr" -o "$tmp/u.png" "$@"
  run 2 "render: bad $opt -> 2" render "$quad" -o "$tmp/u.png" "$@"
done
expect_stderr "bad post option names it" "gamma"
run 1 "encode: missing input file -> 1" encode "$tmp/no-such.exr" -o "$tmp/m.png"
expect_stderr "encode: missing input: error on stderr" "^glint: error: "
if [ -e "$tmp/u.png" ] || [ -e "$tmp/u.jpg" ]; then bad "usage errors write no file"; else ok "usage errors write no file"; fi

run 1 "missing scene file -> 1" render "$tmp/no-such-scene.gltf" -o "$tmp/m.png" --width 64 --height 48
expect_stderr "missing scene: error on stderr" "^glint: error: "
if [ -s "$tmp/out" ]; then bad "missing scene: nothing on stdout"; else ok "missing scene: nothing on stdout"; fi
run 1 "info: missing scene file -> 1" info "$tmp/no-such-scene.gltf"
expect_stderr "info: missing scene: error on stderr" "^glint: error: "

# ---------------------------------------------------------------- devices
run 0 "devices exits 0" devices
first_dev=$(sed -n 's/^\([0-9]*:[0-9]*\)  .*/\1/p' "$tmp/out" | head -n 1)
if grep -Eq '^[0-9]+:[0-9]+  .+  \[(CPU|GPU|other)\]$' "$tmp/out"; then ok "devices lists P:D  name  [type]"
else bad "devices lists P:D  name  [type] (got: $(head -n 3 "$tmp/out"))"; fi

# ---------------------------------------------------------------- rendering
if [ ! -f "$quad" ]; then
  bad "scene $quad exists"
else
  run 0 "render quad.gltf 64x48 PNG -> 0" render "$quad" -o "$tmp/x.png" --width 64 --height 48
  magic "PNG written with the PNG signature" "$tmp/x.png" 89504e470d0a1a0a
  expect_stderr "human summary on stderr" "^rendered 64 x 48, [0-9]+ triangles, [0-9]+ lights in [0-9.]+ ms -> "
  if [ -s "$tmp/out" ]; then bad "no stdout without --json"; else ok "no stdout without --json"; fi

  run 0 "render PPM -> 0" render "$quad" -o "$tmp/x.ppm" --width 64 --height 48
  magic "PPM written as P6" "$tmp/x.ppm" 5036
  if [ -s "$tmp/x.ppm" ]; then
    size=$(wc -c <"$tmp/x.ppm" | tr -d ' ')
    if [ "$size" -ge $((64 * 48 * 3)) ]; then ok "PPM holds 64x48x3 bytes"; else bad "PPM holds 64x48x3 bytes ($size)"; fi
  fi

  run 0 "render EXR (half) -> 0" render "$quad" -o "$tmp/x.exr" --width 64 --height 48
  magic "EXR written with the OpenEXR magic" "$tmp/x.exr" 762f3101
  run 0 "render EXR --exr-float -> 0" render "$quad" -o "$tmp/f.exr" --width 64 --height 48 --exr-float
  magic "float EXR written" "$tmp/f.exr" 762f3101
  if [ -s "$tmp/x.exr" ] && [ -s "$tmp/f.exr" ]; then
    hs=$(wc -c <"$tmp/x.exr"); fs=$(wc -c <"$tmp/f.exr")
    if [ "$hs" -ne "$fs" ]; then ok "half and float EXR differ in size"; else bad "half and float EXR differ in size"; fi
  fi

  run 0 "--interp linear --gamma 2.2 -> 0" render "$quad" -o "$tmp/g.png" --width 64 --height 48 --interp linear --gamma 2.2
  magic "gamma PNG written" "$tmp/g.png" 89504e470d0a1a0a
  run 0 "--gamma srgb, options before SCENE -> 0" render --width=32 --height=24 --gamma srgb -o "$tmp/s.png" "$quad"
  magic "PNG written (options first)" "$tmp/s.png" 89504e470d0a1a0a

  run 0 "render --json --frames 2 -> 0" render "$quad" -o "$tmp/j.png" --width 64 --height 48 --json --frames 2
  json_check "--json --frames 2: one JSON line with the statistics" '
has("glint_version", "device", "driver", "scene", "triangles", "vertices", "lights", "width",
    "height", "frames", "interp", "load_ms", "upload_ms", "first_frame_ms", "frame_ms_median",
    "frame_ms_min", "readback_ms", "build_ms", "vertex_ms", "setup_ms", "bin_ms", "raster_ms",
    "output_ms", "vertex_light_evals_per_s")
assert d["width"] == 64 and d["height"] == 48 and d["frames"] == 2, d
assert d["interp"] == "perspective", d
assert isinstance(d["device"], str) and d["device"], d
assert isinstance(d["glint_version"], str), d
assert d["scene"].endswith("quad.gltf"), d
assert isinstance(d["triangles"], int) and d["triangles"] >= 1, d
for k in ("load_ms", "upload_ms", "first_frame_ms", "frame_ms_median", "frame_ms_min",
          "readback_ms", "build_ms", "vertex_ms", "setup_ms", "bin_ms", "raster_ms", "output_ms"):
    assert num(d[k]) and d[k] >= 0, (k, d[k])
assert d["frame_ms_min"] <= d["frame_ms_median"], d
assert isinstance(d["device_bytes"], int) and d["device_bytes"] >= 64 * 48 * 19, d
assert d["vertex_light_evals_per_s"] is None or num(d["vertex_light_evals_per_s"]), d
'
  magic "--json output PNG written" "$tmp/j.png" 89504e470d0a1a0a

  run 0 "render --json without --frames -> 0" render "$quad" -o "$tmp/k.ppm" --width 16 --height 16 --json --interp linear
  json_check "--json without frames: medians are null" '
has("frame_ms_median", "frame_ms_min", "vertex_ms", "first_frame_ms")
assert d["frames"] == 0 and d["interp"] == "linear", d
for k in ("frame_ms_median", "frame_ms_min", "vertex_ms", "setup_ms", "bin_ms", "raster_ms", "output_ms"):
    assert d[k] is None, (k, d[k])
assert num(d["first_frame_ms"]), d
'

  # A scene path that needs JSON escaping: copy the quad (and its buffers).
  # shellcheck disable=SC2089,SC2090  # the quotes and backslash are meant literally
  odd="$tmp/odd \"dir\" \\ x"
  mkdir -p "$odd" && cp "$scenes"/quad.* "$odd"/ 2>/dev/null
  # shellcheck disable=SC2090
  GLINT_TEST_SCENE="$odd/quad.gltf"; export GLINT_TEST_SCENE
  run 0 "render a scene path with quotes and backslashes" render "$odd/quad.gltf" -o "$tmp/o.png" --width 8 --height 8 --json
  json_check "scene path JSON-escaped" '
import os
assert d["scene"] == os.environ["GLINT_TEST_SCENE"], d["scene"]
'

  # ------------------------------------------------------------ encode
  run 0 "render PPM and float EXR of the same frame" render "$quad" -o "$tmp/same.ppm" --width 64 --height 48
  run 0 "render float EXR" render "$quad" -o "$tmp/same.exr" --width 64 --height 48 --exr-float
  run 0 "encode float EXR to PPM -> 0" encode "$tmp/same.exr" -o "$tmp/enc.ppm"
  expect_stderr "encode: summary on stderr" "^encoded 64 x 48 -> 64 x 48 "
  if cmp -s "$tmp/same.ppm" "$tmp/enc.ppm"; then ok "encode equals render's own post stage"; else bad "encode equals render's own post stage"; fi
  run 0 "render with Floyd-Steinberg to 2 bits" render "$quad" -o "$tmp/fs2.ppm" --width 64 --height 48 --dither fs --bits 2 --scan serpentine
  run 0 "encode with Floyd-Steinberg to 2 bits" encode "$tmp/same.exr" -o "$tmp/efs2.ppm" --dither fs --bits 2 --scan serpentine
  if cmp -s "$tmp/fs2.ppm" "$tmp/efs2.ppm"; then ok "dithered render equals dithered encode"; else bad "dithered render equals dithered encode"; fi
  if cmp -s "$tmp/fs2.ppm" "$tmp/same.ppm"; then bad "dithering changes the image"; else ok "dithering changes the image"; fi
  run 0 "encode PNG, grey, JJN, linear domain -> 0" encode "$tmp/x.exr" -o "$tmp/g.png" --grey --dither jjn --domain linear --bits 1 --exposure 0.5 --saturate max
  magic "encode PNG written" "$tmp/g.png" 89504e470d0a1a0a
  run 0 "encode halftone3 --json -> 0" encode "$tmp/x.exr" -o "$tmp/h3.ppm" --dither halftone3 --bits 1 --json
  json_check "encode --json: sizes and settings" '
has("input", "output", "width", "height", "out_width", "out_height", "dither", "bits", "grey",
    "gamma", "exposure", "saturate", "scan", "domain", "seed", "read_ms", "encode_ms", "write_ms")
assert d["width"] == 64 and d["height"] == 48, d
assert d["out_width"] == 192 and d["out_height"] == 144, d
assert d["dither"] == "halftone3" and d["bits"] == 1 and d["grey"] is False, d
'
  if [ "$(head -c 20 "$tmp/h3.ppm" | sed -n 2p)" = "192 144" ]; then ok "halftone3 PPM is 3 times larger"; else bad "halftone3 PPM is 3 times larger"; fi
  run 0 "render halftone2 PNG -> 0" render "$quad" -o "$tmp/h2.png" --width 32 --height 24 --dither halftone2 --grey
  magic "halftone PNG written" "$tmp/h2.png" 89504e470d0a1a0a
  for m in none fs jjn stucki sierra atkinson bayer random halftone4; do
    run 0 "encode --dither $m -> 0" encode "$tmp/x.exr" -o "$tmp/m.ppm" --dither "$m" --bits 4 --seed 9
  done
  run 0 "render EXR with post options (ignored) -> 0" render "$quad" -o "$tmp/w.exr" --width 16 --height 16 --dither fs
  expect_stderr "post options on EXR output: warning" "^glint: warning: .*post stage"

  run 1 "unknown device -> 1" render "$quad" -o "$tmp/d.png" --width 8 --height 8 --device no-such-device-xyzzy
  expect_stderr "unknown device: error on stderr" "^glint: error: "
  GLINT_DEVICE=no-such-device-xyzzy "$glint" render "$quad" -o "$tmp/e.png" --width 8 --height 8 >"$tmp/out" 2>"$tmp/err"
  rc=$?
  if [ "$rc" -eq 1 ]; then ok "GLINT_DEVICE is used when --device is absent"; else bad "GLINT_DEVICE is used when --device is absent"; fi
  if GLINT_DEVICE=no-such-device-xyzzy "$glint" render "$quad" -o "$tmp/e.png" --width 8 --height 8 \
      --device "${first_dev:-0:0}" >"$tmp/out" 2>"$tmp/err"; then ok "--device overrides GLINT_DEVICE"; else bad "--device overrides GLINT_DEVICE"; fi

  run 1 "unwritable output -> 1" render "$quad" -o "$tmp/no/such/dir/x.png" --width 8 --height 8
  expect_stderr "unwritable output: error on stderr" "^glint: error: "

  run 0 "-v render -> 0" -v render "$quad" -o "$tmp/v.png" --width 8 --height 8

  run 0 "info exits 0" info "$quad"
  if grep -q "triangles" "$tmp/out"; then ok "info prints counts"; else bad "info prints counts"; fi
  run 0 "info --json exits 0" info "$quad" --json
  json_check "info --json: one JSON line with counts, bounds, features" '
has("triangles", "vertices", "lights", "punctual_lights", "area_lights", "materials",
    "transmissive_materials", "bounds_min", "bounds_max", "features")
assert isinstance(d["features"], list) and all(isinstance(f, str) for f in d["features"]), d
assert len(d["bounds_min"]) == 3 and len(d["bounds_max"]) == 3, d
assert d["triangles"] >= 1, d
assert "-DGLINT_HAS_POSITIONAL=1" in d["kernel_options"], d  # the quad has a point light
'
  run 0 "info lists the specialization" info "$quad"
  if grep -q "^kernel: *compiled in:.* positional" "$tmp/out" && grep -q "left out:" "$tmp/out"; then
    ok "info: kernel compiled in / left out"; else bad "info: kernel compiled in / left out"; fi
  run 0 "render --kernel general exits 0" render "$quad" -o "$tmp/gen.png" --width 32 --height 24 \
    --kernel general --json
  json_check "render --kernel general: recorded" 'assert d["kernel"] == "general", d'
  run 0 "render --area-samples 4 exits 0" render "$scenes/area_light.gltf" -o "$tmp/area.png" \
    --width 32 --height 24 --area-samples 4 --json
  json_check "render --area-samples 4: 16 samples per area light" 'assert d["lights"] >= 16, d'
  run 2 "render --area-samples 0 -> 2" render "$quad" -o "$tmp/gen.png" --area-samples 0
  run 2 "render --kernel bogus -> 2" render "$quad" -o "$tmp/gen.png" --kernel bogus
  expect_stderr "--kernel bogus: names the choices" "specialized' or 'general"
  # shadows: the scene's marks by default, none, and clear errors
  sh=$scenes/shadows.gltf
  run 0 "render shadows.gltf --json" render "$sh" -o "$tmp/sh.png" --width 64 --height 36 \
    --shadow-resolution 256 --json
  json_check "render: the scene's 3 casting lights, 8 maps" \
    'assert d["shadows"] == "scene" and d["shadow_lights"] == 3 and d["shadow_maps"] == 8, d'
  run 0 "render --shadows none" render "$sh" -o "$tmp/sh.png" --width 64 --height 36 \
    --shadows none --json
  json_check "--shadows none: no map" 'assert d["shadow_lights"] == 0 and d["shadow_maps"] == 0, d'
  run 0 "render shadows.gltf --frames 3" render "$sh" -o "$tmp/sh.png" --width 64 --height 36 \
    --shadow-resolution 256 --frames 3 --json
  json_check "--frames 3: the last frame kept its 8 maps" \
    'assert d["shadow_maps"] == 8 and d["shadow_maps_drawn"] == 0, d'
  run 0 "render --shadow-maps redraw" render "$sh" -o "$tmp/sh.png" --width 64 --height 36 \
    --shadow-resolution 256 --frames 3 --shadow-maps redraw --json
  json_check "--shadow-maps redraw: every frame draws its 8 maps" \
    'assert d["shadow_maps_drawn"] == 8 and d["shadow_ms"] > 0, d'
  run 2 "render --shadow-maps bogus -> 2" render "$sh" -o "$tmp/sh.png" --shadow-maps bogus
  expect_stderr "--shadow-maps bogus: names the choices" "'keep' or 'redraw'"
  run 2 "render --shadows bogus -> 2" render "$sh" -o "$tmp/sh.png" --shadows bogus
  expect_stderr "--shadows bogus: names the choices" "'scene', 'none' or 'all'"
  run 2 "render --shadow-resolution 100 -> 2" render "$sh" -o "$tmp/sh.png" --shadow-resolution 100
  expect_stderr "--shadow-resolution 100: names the rule" "multiple of 32"

  # adaptive shading: the choice's figures in the JSON, the tolerance's range
  run 0 "render --shading adaptive --json" render "$quad" -o "$tmp/ad.png" --width 64 --height 36 \
    --shading adaptive --tolerance 2 --json
  json_check "adaptive: the quad's two triangles per pixel" \
    'assert d["shading"] == "adaptive" and d["tolerance"] == 2 and d["adaptive_triangles"] == 2 and d["adaptive_pixel_triangles"] == 2 and d["adaptive_pixel_share"] == 1, d'
  run 2 "render --tolerance 0 -> 2" render "$quad" -o "$tmp/ad.png" --tolerance 0
  expect_stderr "--tolerance 0: names the range" "0.01..255"

  # the vertex width: either one by name, the same image, the JSON says which ran
  for l in 8 16; do
    run 0 "render --lanes $l" render "$quad" -o "$tmp/vl$l.png" --width 64 --height 36 \
      --lanes $l --json
    json_check "--lanes $l: the JSON names it" "assert d['lanes'] == $l, d"
  done
  if cmp -s "$tmp/vl8.png" "$tmp/vl16.png"; then ok "--lanes 8 and 16: the same bytes"
  else bad "--lanes 8 and 16: the same bytes"; fi
  run 2 "render --lanes 4 -> 2" render "$quad" -o "$tmp/vl.png" --lanes 4
  expect_stderr "--lanes 4: names the choices" "'auto', '8' or '16'"

  # buffer URIs outside the scene's directory: refused, unless allowed
  mkdir -p "$tmp/uri/scene"
  cp "$quad" "$tmp/uri/scene/q.gltf"
  cp "${quad%.gltf}.bin" "$tmp/uri/q.bin"
  sed -i 's#"uri" *: *"[^"]*"#"uri": "../q.bin"#' "$tmp/uri/scene/q.gltf"
  run 1 "render a scene whose buffer is in ../ -> 1" render "$tmp/uri/scene/q.gltf" -o "$tmp/u.png" \
    --width 16 --height 16
  expect_stderr "the refusal names the URI and the option" "../q.bin.*allow-outside-uris"
  run 0 "--allow-outside-uris renders it" render "$tmp/uri/scene/q.gltf" -o "$tmp/u.png" \
    --width 16 --height 16 --allow-outside-uris
  run 0 "info --allow-outside-uris" info "$tmp/uri/scene/q.gltf" --allow-outside-uris

  if [ "${GLINT_TEST_VALGRIND:-0}" = 1 ] && command -v valgrind >/dev/null 2>&1; then
    for args in "render $quad -o $tmp/vg.png --width 16 --height 16 --frames 1 --json" \
                "encode $tmp/x.exr -o $tmp/vg.ppm --dither fs --bits 1" \
                "render $tmp/no-such.gltf -o $tmp/vg.png" "info $quad --json"; do
      # shellcheck disable=SC2086
      valgrind -q --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=99 \
        "$glint" $args >"$tmp/out" 2>"$tmp/err"
      if [ $? -ne 99 ]; then ok "valgrind: no leaks: $args"; else bad "valgrind: no leaks: $args"; fi
    done
  fi
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
