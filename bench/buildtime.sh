#!/bin/sh
# buildtime.sh: what a first run costs, kernel variant by kernel variant.
# Each scene of scenes/ (and the demo with --kernel general and with
# --shading phong) is rendered ROUNDS times, every time with an empty PoCL
# kernel cache (POCL_CACHE_DIR of its own), and the best wall time of the
# whole command, glint's build_ms (clBuildProgram of every program the
# render needs) and first_frame_ms (PoCL compiles the work-group functions
# at the first enqueue) are printed, with each program's build time from
# the -v log. PoCL's cache starts empty, as on a fresh machine (glint's
# binary cache is off, its default: GLINT_CACHE_DIR unset); a warm run (the
# cache kept) is printed beside them. Never part
# of make test; make bench-build; the figures are in docs/bench.md.
# With more binaries after ROUNDS (builds to compare: this VM's speed
# drifts, so they run interleaved, each round every binary in turn), a
# line per binary, marked [1], [2], ... in the order given.
#   usage: bench/buildtime.sh [GLINT [ROUNDS [GLINT2 ...]]]
set -eu
glint=${1:-build/glint} rounds=${2:-3}
[ $# -ge 2 ] && shift 2 || shift $#
bins=$glint
for b in "$@"; do bins="$bins $b"; done

unset GLINT_CACHE_DIR
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$glint" devices | sed 's/^/# /'
printf '%-34s %8s %8s %8s %8s  %s\n' case wall_s build_ms first_ms warm_s programs
run() { # name scene args...
    name=$1; shift
    for r in $(seq "$rounds"); do
        i=0
        for glint in $bins; do
            i=$((i + 1))
            cache=$tmp/cache-$r-$i; rm -rf "$cache"; mkdir -p "$cache"
            t0=$(date +%s.%N)
            POCL_CACHE_DIR=$cache "$glint" render "$@" -o "$tmp/out.png" --width 1920 --height 1080 \
                --json -v > "$tmp/json" 2> "$tmp/log"
            t1=$(date +%s.%N)
            wall=$(awk "BEGIN { print $t1 - $t0 }")
            best=$(cat "$tmp/best-$i" 2>/dev/null || true)
            if [ -z "$best" ] || awk "BEGIN { exit !($wall < $best) }"; then
                echo "$wall" > "$tmp/best-$i"
                b=$(sed -n 's/.*"build_ms":\([0-9.]*\).*/\1/p' "$tmp/json")
                f=$(sed -n 's/.*"first_frame_ms":\([0-9.]*\).*/\1/p' "$tmp/json")
                progs=$(sed -n 's/^glint: info: \([a-z_]*\) kernel program built in \([0-9.]*\) ms/\1 \2/p' \
                    "$tmp/log" | awk '{printf "%s%s %.0f", (NR>1?", ":""), $1, $2}')
                t2=$(date +%s.%N)
                POCL_CACHE_DIR=$cache "$glint" render "$@" -o "$tmp/out.png" > /dev/null 2>&1
                warm=$(awk "BEGIN { print $(date +%s.%N) - $t2 }")
                tag=$name
                [ "$bins" = "$glint" ] || tag="$name [$i]"
                printf '%-34s %8.2f %8.0f %8.0f %8.2f  %s\n' "$tag" "$wall" "$b" "$f" "$warm" \
                    "$progs" > "$tmp/line-$i"
            fi
            rm -rf "$cache"
        done
    done
    i=0
    for glint in $bins; do
        i=$((i + 1))
        cat "$tmp/line-$i"
        rm -f "$tmp/best-$i" "$tmp/line-$i"
    done
}
for s in scenes/*.gltf; do
    run "$(basename "$s" .gltf)" "$s"
done
run "demo --kernel general" scenes/demo.gltf --kernel general
run "demo --shading phong" scenes/demo.gltf --shading phong
run "demo --dither fs" scenes/demo.gltf --dither fs
