# glint: OpenCL renderer of the classic illumination model.
#   make            libglint.a, libglint.so and the glint CLI under build/
#   make demo       install missing packages, render scenes/demo.gltf to out/demo.png
#   make test       install missing packages, build and run the cmocka tests
#   make deps       install missing Debian packages (apt-get; sudo when not root)
#   make bench      build/glint-bench: the default benchmark suite and its charts (not in test)
#   make fuzz       fuzz the glTF loader with libFuzzer (clang); not part of make test
#   make install    PREFIX=/usr/local DESTDIR=
#   SANITIZER=address|undefined   V=1 (verbose)   BUILD_DIR=build
BUILD_DIR ?= build
PREFIX ?= /usr/local
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
BINDIR ?= $(PREFIX)/bin
PKG_CONFIG ?= pkg-config

# Everything a fresh Debian 12 (make, gcc, g++, git) lacks for build, demo and tests.
DEB_PACKAGES := pkg-config pocl-opencl-icd ocl-icd-opencl-dev opencl-c-headers \
                libtinygltf-dev nlohmann-json3-dev libopenexr-dev libpng-dev zlib1g-dev libcmocka-dev \
                python3 valgrind

# Version from the header (one source of truth): soname libglint.so.MAJOR,
# or libglint.so.0.MINOR while the major version is 0 (every 0.x may break
# the ABI: 0.2 gave every struct a leading size field)
VERSION_MAJOR := $(shell sed -n 's/^\#define GLINT_VERSION_MAJOR \([0-9]*\).*/\1/p' include/glint.h)
VERSION_MINOR := $(shell sed -n 's/^\#define GLINT_VERSION_MINOR \([0-9]*\).*/\1/p' include/glint.h)
VERSION_PATCH := $(shell sed -n 's/^\#define GLINT_VERSION_PATCH \([0-9]*\).*/\1/p' include/glint.h)
VERSION := $(VERSION_MAJOR).$(VERSION_MINOR).$(VERSION_PATCH)
SONAME := libglint.so.$(if $(filter 0,$(VERSION_MAJOR)),0.$(VERSION_MINOR),$(VERSION_MAJOR))

ifeq ($(V),1)
Q :=
else
Q := @
endif

CC ?= cc
CXX ?= c++
OPT ?= -O2 -g
WARN := -Wall -Wextra -Wshadow -Wno-unused-parameter
DEPFLAGS = -MMD -MP
PKGS := OpenCL libpng OpenEXR
PKG_CFLAGS := $(shell $(PKG_CONFIG) --cflags $(PKGS) 2>/dev/null)
PKG_LIBS := $(shell $(PKG_CONFIG) --libs OpenCL libpng zlib 2>/dev/null) -lOpenEXRCore-3_1
CMOCKA_LIBS := $(shell $(PKG_CONFIG) --libs cmocka 2>/dev/null)

ifeq ($(SANITIZER),)
SAN :=
else ifeq ($(SANITIZER),address)
SAN := -fsanitize=address -fno-omit-frame-pointer
else ifeq ($(SANITIZER),undefined)
SAN := -fsanitize=undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
else
$(error SANITIZER must be address or undefined, not '$(SANITIZER)')
endif

# PoCL and LLVM keep process-lifetime allocations: suppressed by library name
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
           LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
           UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

CPPFLAGS += -Iinclude -I$(BUILD_DIR)/gen -D_GNU_SOURCE
CFLAGS ?=
CFLAGS += -std=c11 $(OPT) $(WARN) -fPIC -fvisibility=hidden $(SAN) $(PKG_CFLAGS)
CXXFLAGS ?=
CXXFLAGS += -std=c++17 $(OPT) -Wall -Wextra -Wno-unused-parameter -fPIC -fvisibility=hidden \
            $(SAN) $(PKG_CFLAGS)
LDFLAGS += $(SAN)
LDLIBS := $(PKG_LIBS) -lstdc++ -lm -lpthread

LIB_C := $(wildcard host/*.c)
LIB_CXX := $(wildcard host/*.cpp)
LIB_OBJ := $(LIB_C:%.c=$(BUILD_DIR)/%.o) $(LIB_CXX:%.cpp=$(BUILD_DIR)/%.o)
KERNEL_SRC := kernels/glint_abi.h kernels/glint_target.h kernels/lighting.cl kernels/vertex.cl \
              kernels/raster.cl kernels/shadow.cl kernels/shade.cl kernels/glint_post.h \
              kernels/output.cl \
              kernels/dither.cl
CLI_OBJ := $(patsubst %.c,$(BUILD_DIR)/%.o,$(wildcard host/cli/*.c))
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD_DIR)/tests/%)
TEST_COMMON := $(patsubst %.c,$(BUILD_DIR)/%.o,$(filter-out $(TEST_SRC),$(wildcard tests/*.c)))

STATIC := $(BUILD_DIR)/libglint.a
SHARED := $(BUILD_DIR)/libglint.so.$(VERSION)
CLI := $(BUILD_DIR)/glint

all: $(STATIC) $(SHARED) $(CLI)

# Kernels embedded as byte arrays, one per file: the library reads no files
# at run time; host/program.c lists the files of each stage's program.
$(BUILD_DIR)/gen/kernels_embed.h: $(KERNEL_SRC) $(BUILD_DIR)/embed
	@mkdir -p $(@D)
	$(Q)$(BUILD_DIR)/embed $(KERNEL_SRC) > $@.tmp && mv $@.tmp $@

$(BUILD_DIR)/embed: host/tools/embed.c
	@mkdir -p $(@D)
	$(Q)$(CC) -O1 -o $@ $<

$(BUILD_DIR)/host/program.o $(BUILD_DIR)/tests/test_kernels.o: $(BUILD_DIR)/gen/kernels_embed.h

$(BUILD_DIR)/%.o: %.c
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CC   $<")
	$(Q)$(CC) $(CPPFLAGS) $(CFLAGS) $(DEPFLAGS) -c -o $@ $<

$(BUILD_DIR)/%.o: %.cpp
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX  $<")
	$(Q)$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(DEPFLAGS) -c -o $@ $<

$(STATIC): $(LIB_OBJ)
	$(Q)rm -f $@ && ar rcs $@ $^

$(SHARED): $(LIB_OBJ) host/glint.map
	$(Q)$(CXX) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=host/glint.map $(LDFLAGS) \
	    -o $@ $(LIB_OBJ) $(LDLIBS)
	$(Q)ln -sf libglint.so.$(VERSION) $(BUILD_DIR)/$(SONAME)
	$(Q)ln -sf $(SONAME) $(BUILD_DIR)/libglint.so

$(CLI): $(CLI_OBJ) $(STATIC)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# Tests link the static library (they reach internal functions) and wrap a
# few OpenCL entry points for fault injection (tests/cl_wrap.c).
TEST_WRAP := -Wl,--wrap=clBuildProgram -Wl,--wrap=clCreateBuffer -Wl,--wrap=clEnqueueNDRangeKernel
$(BUILD_DIR)/tests/%: $(BUILD_DIR)/tests/%.o $(TEST_COMMON) $(STATIC)
	$(Q)$(CC) $(LDFLAGS) $(TEST_WRAP) -o $@ $^ $(CMOCKA_LIBS) $(LDLIBS)

# The corpus replay links the fuzz target itself (without libFuzzer); the eye
# filter's test, the bench's metric (bench/eye.c).
$(BUILD_DIR)/tests/test_fuzz_corpus: $(BUILD_DIR)/tests/fuzz/fuzz_gltf.o \
    $(BUILD_DIR)/tests/fuzz/fuzz_exr_replay.o $(BUILD_DIR)/tests/fuzz/fuzz_api_replay.o
# the EXR and API targets under entry names of their own beside the glTF one
$(BUILD_DIR)/tests/fuzz/fuzz_%_replay.o: tests/fuzz/fuzz_%.c
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CC   $< (replay)")
	$(Q)$(CC) $(CPPFLAGS) $(CFLAGS) $(DEPFLAGS) -DFUZZ_ENTRY=glint_fuzz_$*_one -c -o $@ $<
$(BUILD_DIR)/tests/test_eye: $(BUILD_DIR)/bench/eye.o
# the stability suite's topics (tests/stability/)
$(BUILD_DIR)/tests/test_stability: $(patsubst %.c,$(BUILD_DIR)/%.o,$(wildcard tests/stability/*.c))

tests: $(TEST_BIN)

# The README's test command. GLINT_SHARED: the models folder (skipped when absent).
GLINT_SHARED ?= $(abspath ../shared)
test: deps
	$(Q)$(MAKE) --no-print-directory tests $(CLI)
	$(Q)GLINT_SHARED=$(GLINT_SHARED) $(SAN_ENV) sh tests/run.sh $(CLI) $(TEST_BIN)

# The tests under valgrind's memcheck (slow: PoCL's JIT runs under it too).
VALGRIND := valgrind -q --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite \
            --show-leak-kinds=definite --suppressions=$(CURDIR)/tests/valgrind.supp
valgrind: deps
	$(Q)$(MAKE) --no-print-directory tests $(CLI)
	$(Q)GLINT_SHARED=$(GLINT_SHARED) TEST_WRAPPER="$(VALGRIND)" sh tests/run.sh $(CLI) $(TEST_BIN)

# libFuzzer on the glTF loader (tests/fuzz/): the library and the target built
# with clang under ASan + UBSan in $(FUZZ_DIR), seeded from scenes/ and the
# shared models, run for FUZZ_TIME seconds by FUZZ_JOBS processes (fork mode:
# a crash is saved and fuzzing goes on). New inputs go to $(FUZZ_DIR)/corpus,
# crashes to $(FUZZ_DIR)/crash-*. make fuzz-merge
# minimizes them into the committed tests/fuzz/corpus; a fixed crasher goes
# to tests/fuzz/crashers. make test replays both (tests/test_fuzz_corpus.c).
FUZZ_CC ?= clang-15
FUZZ_CXX ?= clang++-15
FUZZ_DIR ?= build-fuzz
FUZZ_TIME ?= 600
FUZZ_JOBS ?= 2
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_ABS := $(abspath $(FUZZ_DIR))
FUZZ_FLAGS := -dict=$(CURDIR)/tests/fuzz/gltf.dict -max_len=65536 -timeout=10 -rss_limit_mb=2048

FUZZ_TARGETS := gltf exr api
fuzz-build:
	$(Q)$(MAKE) --no-print-directory BUILD_DIR=$(FUZZ_DIR) CC=$(FUZZ_CC) CXX=$(FUZZ_CXX) \
	    SAN="-fsanitize=fuzzer-no-link $(FUZZ_SAN)" $(FUZZ_DIR)/libglint.a
	$(Q)for t in $(FUZZ_TARGETS); do \
	    $(FUZZ_CC) $(CPPFLAGS) $(OPT) $(WARN) -std=c11 -fsanitize=fuzzer $(FUZZ_SAN) \
	        -c -o $(FUZZ_DIR)/fuzz_$$t.o tests/fuzz/fuzz_$$t.c && \
	    $(FUZZ_CXX) -fsanitize=fuzzer $(FUZZ_SAN) -o $(FUZZ_DIR)/fuzz_$$t \
	        $(FUZZ_DIR)/fuzz_$$t.o $(FUZZ_DIR)/libglint.a $(LDLIBS) || exit 1; done

# The EXR reader's campaign (as make fuzz): seeds are glint's own EXR files
# (tests/fuzz/make_exr_seeds.sh: half and float, odd sizes, every
# compression glint writes), the dictionary tests/fuzz/exr.dict; the
# committed corpus is tests/fuzz/exr_corpus.
FUZZ_EXR_FLAGS := -dict=$(CURDIR)/tests/fuzz/exr.dict -max_len=16384 -timeout=10 -rss_limit_mb=4096
fuzz-exr: fuzz-build $(CLI)
	$(Q)mkdir -p $(FUZZ_DIR)/exr_corpus $(FUZZ_DIR)/exr_seeds
	$(Q)sh tests/fuzz/make_exr_seeds.sh $(CLI) $(FUZZ_DIR)/exr_seeds
	$(Q)cd $(FUZZ_DIR) && ./fuzz_exr $(FUZZ_EXR_FLAGS) -fork=$(FUZZ_JOBS) -ignore_crashes=1 \
	    -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(FUZZ_ABS)/exr- exr_corpus \
	    $(CURDIR)/tests/fuzz/exr_corpus exr_seeds
# The API's campaign: programs of calls (tests/fuzz/fuzz_api.c) on PoCL's
# CPU device, seeded from tests/fuzz/api_corpus (tests/fuzz/make_api_seeds.py).
FUZZ_API_FLAGS := -max_len=4096 -timeout=60 -rss_limit_mb=6144
fuzz-api: fuzz-build
	$(Q)mkdir -p $(FUZZ_DIR)/api_corpus
	$(Q)cd $(FUZZ_DIR) && LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp ./fuzz_api $(FUZZ_API_FLAGS) -fork=$(FUZZ_JOBS) -ignore_crashes=1 \
	    -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(FUZZ_ABS)/api- api_corpus \
	    $(CURDIR)/tests/fuzz/api_corpus
fuzz-exr-merge: fuzz-build
	$(Q)rm -rf $(FUZZ_DIR)/exr_merged && mkdir -p $(FUZZ_DIR)/exr_merged tests/fuzz/exr_corpus
	$(Q)$(FUZZ_DIR)/fuzz_exr -set_cover_merge=1 $(FUZZ_EXR_FLAGS) $(FUZZ_DIR)/exr_merged \
	    tests/fuzz/exr_corpus $(FUZZ_DIR)/exr_corpus $(FUZZ_DIR)/exr_seeds
	$(Q)rm -f tests/fuzz/exr_corpus/* && mv $(FUZZ_DIR)/exr_merged/* tests/fuzz/exr_corpus/
	@echo "fuzz-exr-merge: $$(ls tests/fuzz/exr_corpus | wc -l) inputs," \
	    "$$(cat tests/fuzz/exr_corpus/* | wc -c) bytes in tests/fuzz/exr_corpus"

fuzz: fuzz-build
	$(Q)mkdir -p $(FUZZ_DIR)/corpus
	$(Q)python3 tests/fuzz/make_seeds.py $(FUZZ_DIR)/seeds scenes $(GLINT_SHARED)/models
	$(Q)cd $(FUZZ_DIR) && ./fuzz_gltf $(FUZZ_FLAGS) -fork=$(FUZZ_JOBS) -ignore_crashes=1 \
	    -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(FUZZ_ABS)/ corpus \
	    $(CURDIR)/tests/fuzz/corpus $(CURDIR)/tests/fuzz/crashers seeds

# The committed corpus: the inputs up to FUZZ_MERGE_MAX bytes (~90% of the
# coverage of everything, in a few hundred KB), reduced to a set cover.
FUZZ_MERGE_MAX ?= 2048
fuzz-merge: fuzz-build
	$(Q)rm -rf $(FUZZ_DIR)/small $(FUZZ_DIR)/merged
	$(Q)mkdir -p $(FUZZ_DIR)/small $(FUZZ_DIR)/merged $(FUZZ_DIR)/corpus tests/fuzz/corpus
	$(Q)find tests/fuzz/corpus $(FUZZ_DIR)/corpus $(FUZZ_DIR)/seeds -type f \
	    -size -$$(($(FUZZ_MERGE_MAX) + 1))c -exec cp {} $(FUZZ_DIR)/small/ \;
	$(Q)$(FUZZ_DIR)/fuzz_gltf -set_cover_merge=1 $(FUZZ_FLAGS) $(FUZZ_DIR)/merged $(FUZZ_DIR)/small
	$(Q)rm -f tests/fuzz/corpus/* && mv $(FUZZ_DIR)/merged/* tests/fuzz/corpus/
	@echo "fuzz-merge: $$(ls tests/fuzz/corpus | wc -l) inputs," \
	    "$$(cat tests/fuzz/corpus/* | wc -c) bytes in tests/fuzz/corpus"

# The bench (bench/; never part of make test): build/glint-bench runs the
# suite BENCH_SUITE into BENCH_OUT (JSON lines, CSV, gnuplot data) and
# bench/charts.gp draws its charts there. gnuplot is a bench-only package
# (BENCH_PACKAGES, installed by this target alone). gl-peer runs beside glint
# when GLINT_PEER names it (default: $TMPDIR/gl-peer/gl-peer when built there).
# BENCH_QUICK=1: a smoke run. docs/bench/ is make bench BENCH_OUT=docs/bench.
# BENCH_SUITE=scale: the largest frames and scenes (not in default).
BENCH_PACKAGES := gnuplot-nox
BENCH := $(BUILD_DIR)/glint-bench
BENCH_OBJ := $(patsubst %.c,$(BUILD_DIR)/%.o,bench/glint_bench.c bench/runner.c bench/suite_speed.c \
             bench/suite_accuracy.c bench/suite_models.c bench/suite_dither.c \
             bench/suite_transparency.c bench/suite_shadows.c \
             bench/report.c host/cli/shared.c) \
             $(BUILD_DIR)/bench/accuracy.o \
             $(BUILD_DIR)/bench/eye.o $(BUILD_DIR)/tests/reference.o
BENCH_OUT ?= $(BUILD_DIR)/bench
BENCH_SUITE ?= default
GLINT_PEER ?= $(wildcard $(or $(TMPDIR),/tmp)/gl-peer/gl-peer)

$(BENCH): $(BENCH_OBJ) $(STATIC)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

bench: deps
	$(Q)$(MAKE) --no-print-directory deps DEB_PACKAGES="$(BENCH_PACKAGES)"
	$(Q)$(MAKE) --no-print-directory $(BENCH)
	$(Q)GLINT_SHARED=$(GLINT_SHARED) GLINT_PEER=$(GLINT_PEER) $(BENCH) --suite $(BENCH_SUITE) \
	    --out $(BENCH_OUT)
	$(Q)gnuplot -e "dir='$(BENCH_OUT)'" bench/charts.gp
	@echo "bench: wrote $(BENCH_OUT)/ (charts: accuracy.png, sweeps.png, dither.png, memory.png and their .svg)"

# The post stage's bench (bench/dither.c; never part of make test): the
# device's Floyd-Steinberg wavefront against the serial C reference, the
# ordered dither as the floor, ImageMagick when installed, quality figures
# per method and every float of the 8-bit tables. BENCH_DITHER_ARGS: e.g.
# --rounds 11 --no-lut.
BENCH_DITHER := $(BUILD_DIR)/bench-dither
$(BENCH_DITHER): $(BUILD_DIR)/bench/dither.o $(BUILD_DIR)/bench/eye.o $(STATIC)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

bench-dither: deps
	$(Q)$(MAKE) --no-print-directory $(BENCH_DITHER)
	$(Q)$(BENCH_DITHER) $(BENCH_DITHER_ARGS)

# What kernel specialization buys (bench/specialize.sh; never part of make test).
bench-specialize: deps
	$(Q)$(MAKE) --no-print-directory $(CLI)
	$(Q)GLINT_SHARED=$(GLINT_SHARED) sh bench/specialize.sh $(CLI) $(or $(BENCH_ROUNDS),5)

# What a first run costs: every scene of scenes/ rendered with an empty PoCL
# kernel cache, best of BENCH_ROUNDS (bench/buildtime.sh; never part of make test).
bench-build: deps
	$(Q)$(MAKE) --no-print-directory $(CLI) $(BUILD_DIR)/bench-buildprog
	$(Q)sh bench/buildtime.sh $(CLI) $(or $(BENCH_ROUNDS),3)

# One program's build and first launches alone (bench/buildprog.c).
$(BUILD_DIR)/bench-buildprog: $(BUILD_DIR)/bench/buildprog.o
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# The vertex stage against the number of lights, global and local staging
# (bench/lights.sh; never part of make test).
bench-lights: deps
	$(Q)$(MAKE) --no-print-directory $(CLI)
	$(Q)GLINT_SHARED=$(GLINT_SHARED) sh bench/lights.sh $(CLI) $(or $(BENCH_ROUNDS),3)

# The FP32 ceiling this machine delivers, on the host and through the
# OpenCL device (bench/peak.c), and the vertex kernel's instruction mix,
# FLOP per frame and GFLOP/s against that ceiling under callgrind
# (bench/mix.sh, valgrind); neither is part of make test.
BENCH_PEAK := $(BUILD_DIR)/bench-peak
$(BENCH_PEAK): $(BUILD_DIR)/bench/peak.o
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

bench-peak: deps
	$(Q)$(MAKE) --no-print-directory $(BENCH_PEAK)
	$(Q)$(BENCH_PEAK) $(or $(BENCH_ROUNDS),3)

# The soak at length (never part of make test, which runs 100 frames): one
# context, 10^4 frames, 50 states a round (tests/test_soak.c).
SOAK_FRAMES ?= 10000
bench-soak: deps
	$(Q)$(MAKE) --no-print-directory $(BUILD_DIR)/tests/test_soak
	$(Q)GLINT_SOAK_FRAMES=$(SOAK_FRAMES) GLINT_SOAK_PERIOD=50 $(BUILD_DIR)/tests/test_soak

# The shadows' speed-accuracy chart (bench/shadows.c; never part of make test).
BENCH_SHADOWS := $(BUILD_DIR)/bench-shadows
$(BENCH_SHADOWS): $(BUILD_DIR)/bench/shadows.o $(BUILD_DIR)/tests/reference.o $(STATIC)
	$(Q)$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

bench-shadows: deps
	$(Q)$(MAKE) --no-print-directory $(BENCH_SHADOWS)
	$(Q)$(BENCH_SHADOWS) $(or $(BENCH_ROUNDS),3)

bench-mix: deps
	$(Q)$(MAKE) --no-print-directory $(CLI) $(BENCH_PEAK)
	$(Q)GLINT_SHARED=$(GLINT_SHARED) sh bench/mix.sh $(CLI) $(or $(BENCH_ROUNDS),3)

demo: deps
	$(Q)$(MAKE) --no-print-directory $(CLI)
	@mkdir -p out
	$(Q)$(CLI) render scenes/demo.gltf -o out/demo.png --width 1280 --height 720
	@echo "demo: wrote out/demo.png"

deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  echo "deps: installing$$missing"; \
	  for p in $$missing; do apt-cache show $$p >/dev/null 2>&1 || { $$SUDO apt-get update -qq; break; }; done; \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD_DIR)/glint.pc: glint.pc.in include/glint.h
	@mkdir -p $(@D)
	$(Q)sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' \
	    -e 's|@VERSION@|$(VERSION)|' $< > $@

install: all $(BUILD_DIR)/glint.pc
	install -d $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(BINDIR)
	install -m 644 include/glint.h $(DESTDIR)$(INCLUDEDIR)/
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/
	ln -sf libglint.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libglint.so
	install -m 644 $(BUILD_DIR)/glint.pc $(DESTDIR)$(LIBDIR)/pkgconfig/
	install -m 755 $(CLI) $(DESTDIR)$(BINDIR)/

uninstall:
	rm -f $(DESTDIR)$(INCLUDEDIR)/glint.h $(DESTDIR)$(LIBDIR)/libglint.a \
	      $(DESTDIR)$(LIBDIR)/libglint.so* $(DESTDIR)$(LIBDIR)/pkgconfig/glint.pc \
	      $(DESTDIR)$(BINDIR)/glint

clean:
	rm -rf $(BUILD_DIR)

.PHONY: all tests test valgrind demo deps install uninstall clean fuzz fuzz-build fuzz-merge fuzz-exr fuzz-exr-merge fuzz-api bench-soak bench bench-shadows \
        bench-dither bench-specialize bench-lights bench-peak bench-mix bench-build
.SECONDARY:

-include $(shell find $(BUILD_DIR) -name '*.d' 2>/dev/null)
