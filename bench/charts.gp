# charts.gp: the bench's charts from the data glint-bench writes (--out DIR):
#   gnuplot -e "dir='build/bench'" bench/charts.gp      (make bench runs it)
# DIR/accuracy.png|svg  speed against accuracy: PSNR of every series against its
#                       best frame time; left all pixels, right away from silhouettes
# DIR/sweeps.png|svg    best frame time of glint and gl-peer along each sweep
# DIR/dither.png|svg    the output stage: each dither method's error in linear
#                       light against its time, one colour per bit depth; left
#                       after the eye's low-pass (bench/eye.h), right unfiltered
# DIR/memory.png|svg    device memory a render needs (glint_render_stats.device_bytes)
#                       and the host's resident set, against triangles and pixels
#                       (linear axes: both grow linearly, docs/pipeline.md "Limits")
# A data file that is missing (suite not run) leaves its chart out.
if (!exists("dir")) dir = "build/bench"
have(f) = system("test -s '".f."' && echo 1 || echo 0") eq "1"
acc = dir."/accuracy.dat"
dith = dir."/dither.dat"
set datafile columnheaders
set grid
set key outside bottom center horizontal maxrows 3 font ",9"
set logscale x
set format x "%g"
# Okabe-Ito colours (distinct in colour-blind vision too), one per series
array colour[10] = ["#000000", "#E69F00", "#56B4E9", "#009E73", "#0072B2", "#D55E00", \
                    "#CC79A7", "#999999", "#F0E442", "#882255"]
do for [i=1:10] { set linetype i lc rgb colour[i] lw 1.5 pt (i + 3) }

do for [fmt in "png svg"] {
    if (fmt eq "png") {
        set terminal pngcairo size 1280,560 font "sans,10"
    } else {
        set terminal svg size 1280,560 font "sans,10"
    }
    if (have(acc)) {
        stats acc nooutput
        nblocks = STATS_blocks
        set output dir."/accuracy.".fmt
        set multiplot layout 1,2 title "glint: error against the float64 truth vs frame time " . \
            "(1280x720; points along a line: tessellation levels, coarse to fine)"
        set xlabel "frame time, ms (best of the timed frames)"
        set ylabel "PSNR, dB (8-bit sRGB, all pixels)"
        set title "all pixels (silhouettes against the 4x4-supersampled truth)"
        plot for [i=0:nblocks-1] acc index i using 1:2 with linespoints lt (i + 1) \
            title columnheader(1)
        set ylabel "PSNR, dB (pixels away from silhouettes)"
        set title "away from silhouettes (shading error only)"
        plot for [i=0:nblocks-1] acc index i using 1:3 with linespoints lt (i + 1) \
            title columnheader(1)
        unset multiplot
        unset title
    }
    if (have(dith)) {
        stats dith nooutput
        nbits = STATS_blocks
        # the label of method m (its index in glint_bench.c's dither_methods)
        # is raised by dy[m + 1] characters, so that methods of nearly the
        # same time and error stay readable
        nmethods = 12
        array dy[nmethods] = [0, 0.9, 0, 0.9, 0.3, -0.3, 0.3, -0.9, 0, 0, 0.5, -0.5]
        set output dir."/dither.".fmt
        set multiplot layout 1,2 title "glint output stage: error of each dither method in " . \
            "linear light against its time (demo render, 640x360; colour: bits per channel; " . \
            "point: method)"
        set xlabel "output stage time, ms (device, best of the timed renders)"
        set key outside bottom center horizontal maxrows 1 font ",9"
        set autoscale xfix
        set offsets graph 0.03, graph 0.15, graph 0.04, graph 0.04
        do for [col=2:3] {
            if (col == 2) {
                set ylabel "PSNR, dB, after the eye's Gaussian low-pass (sigma 1.5 px)"
                set title "as seen: both images blurred by the eye first"
            } else {
                set ylabel "PSNR, dB, pixel by pixel (no filter)"
                set title "pixel by pixel: the dither noise counts in full"
            }
            plot for [i=0:nbits-1] dith index i using 1:col:(column(8) + 1) with points \
                     lt (i + 2) pt variable ps 1.3 notitle, \
                 for [i=0:nbits-1] for [m=0:nmethods-1] dith index i \
                     using 1:(column(8) == m ? column(col) : NaN):9 with labels left \
                     offset 0.8,dy[m + 1] font ",7" tc lt (i + 2) notitle, \
                 for [i=0:nbits-1] dith index i using 1:(NaN) with points lt (i + 2) pt 7 \
                     ps 1.3 title columnheader(1)
        }
        unset multiplot
        unset title
        set autoscale x
        set offsets 0, 0, 0, 0
        set key outside bottom center horizontal maxrows 3 font ",9"
    }
    names = "triangles lights resolution"
    xlabels = "'triangles' 'lights' 'megapixels'"
    if (have(dir."/sweep-triangles.dat") || have(dir."/sweep-lights.dat") || \
        have(dir."/sweep-resolution.dat")) {
        set output dir."/sweeps.".fmt
        set multiplot layout 1,3 title "glint and gl-peer (llvmpipe): best frame time " . \
            "(spheres scene; 100k triangles, 8 lights, 1920x1080 unless swept)"
        set logscale y
        set ylabel "frame time, ms"
        set key inside top left vertical
        do for [k=1:3] {
            f = dir."/sweep-".word(names, k).".dat"
            if (have(f)) {
                set xlabel word(xlabels, k)
                set title "sweep: ".word(names, k)
                set format x (k == 1 ? "%.0s%c" : "%g")
                plot f using 1:2 with linespoints lt 5 pt 7 title "glint", \
                     f using 1:4 with linespoints lt 6 pt 5 title "gl-peer"
            }
        }
        unset multiplot
        unset logscale y
        unset title
        set key outside bottom center horizontal maxrows 3
        set format x "%g"
    }
    # columns of sweep-*.dat: 13 device_mib, 14 host_rss_mib, 15 host_peak_rss_mib,
    # 16 triangles, 17 megapixels
    mt = dir."/sweep-triangles.dat"
    mr = dir."/sweep-resolution.dat"
    if (have(mt) || have(mr)) {
        set output dir."/memory.".fmt
        set multiplot layout 1,2 title "glint: memory against scene and frame size " . \
            "(spheres scene; 100k triangles, 8 lights, 1920x1080 unless swept)"
        unset logscale x
        set xrange [0:*]
        set yrange [0:*]
        set ylabel "MiB"
        set key inside top left vertical
        if (have(mt)) {
            set xlabel "triangles"
            set format x "%.0s%c"
            set title "sweep: triangles"
            plot mt using 16:13 with linespoints lt 5 pt 7 title "device (stats.device\\_bytes)", \
                 mt using 16:14 with linespoints lt 6 pt 5 title "host resident set"
        }
        if (have(mr)) {
            set xlabel "megapixels"
            set format x "%g"
            set title "sweep: resolution"
            plot mr using 17:13 with linespoints lt 5 pt 7 title "device (stats.device\\_bytes)", \
                 mr using 17:14 with linespoints lt 6 pt 5 title "host resident set"
        }
        unset multiplot
        unset title
        set autoscale x
        set autoscale y
        set logscale x
        set format x "%g"
        set key outside bottom center horizontal maxrows 3
    }
}
