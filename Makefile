# SPDX-License-Identifier: GPL-3.0-or-later
# ditherlab - the one build entry point.
#
#   make          build ./ditherlab (installs missing Debian packages when root)
#   make test     unit + integration tests; last line "N passed, N failed"
#   make demo     the main job on built-in data
#   make bench    benchmarks against the tools users would otherwise use
#   make fuzz     libFuzzer targets for every parser of outside input
#   make SAN=1 test   the same tests under AddressSanitizer + UBSan
#   make install  binary, capture service unit and its system user (root)
#   make check-style / make format   the house style (.clang-format, SPDX lines)
#   make check-layers                the include edges between folders
#
# `make` installs only the Debian packages the build needs; test, demo and
# bench add the test tools, fuzz adds clang (scripts/install-deps says which).
#
# Sources are found by wildcard: a new .c file in a module folder is part of
# libditherlab.a, a new tests/<module>/*_test.c is a new test program.

# Linked dynamically through pkg-config.
PKGS     := fftw3 sndfile nlopt inih libdeflate sqlite3 jansson cminpack
# Compiled against, not linked: libmicrohttpd is loaded by `monitor` alone
# (dlopen, monitor/monserver.c says how), since Debian's is built with
# HTTPS and linking it would load GnuTLS and its ~10 libraries into every
# command at start (tests/cli/t020-startup.sh).
DLOPEN_PKGS := libmicrohttpd
# Linked statically, because each process paid for them at start-up:
# libhdf5.so drags in libcurl and its ~25 TLS/LDAP/Kerberos libraries
# (30 ms of relocations before main), OpenBLAS spun up its thread pool
# (20 ms, 0.1 s on a loaded machine) for a model whose largest matrix is
# 9 x 9.  The model's four LAPACK calls go to the reference LAPACK/BLAS
# (Debian liblapack-dev, libblas-dev), which is as fast as OpenBLAS at that
# size (zgesv 9 x 9: 1.5 us both; dsygv 7.5 vs 9.8 us); libcrypto.a adds
# only its SHA-256.  `make bench` measures the start-up (scripts/bench.d/05-startup.sh).
STATIC_PKGS := hdf5 lapacke libcrypto
LIBDIR   := /usr/lib/x86_64-linux-gnu
STATIC_LIBS = $(shell pkg-config --libs-only-L hdf5 2>/dev/null | sed 's/^-L//;s/ *$$//')/libhdf5.a \
	$(LIBDIR)/liblapacke.a $(LIBDIR)/lapack/liblapack.a $(LIBDIR)/blas/libblas.a \
	$(shell gcc -print-file-name=libgfortran.a) $(shell gcc -print-file-name=libquadmath.a) \
	$(LIBDIR)/libcrypto.a -lsz -lz -ldl
CC       ?= cc
PYTHON   ?= /usr/bin/python3
FUZZ_TIME ?= 20

ifeq ($(SAN),1)
BUILD    ?= build-san
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
else
BUILD    ?= build
SANFLAGS :=
endif

WARN     := -Wall -Wextra -Wshadow -Wno-unused-parameter
ifeq ($(CI),true)
WARN     += -Werror
endif

PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) $(DLOPEN_PKGS) $(STATIC_PKGS) 2>/dev/null)
PKG_LIBS   = $(STATIC_LIBS) $(shell pkg-config --libs $(PKGS) 2>/dev/null)

# `make CFLAGS=-O0` replaces the optimisation only: what the code needs to
# compile and link at all is added with override, so a command-line
# CFLAGS, LDFLAGS or LDLIBS cannot drop it.
CFLAGS   ?= -O2 -g
override CFLAGS  += -std=c11 -D_GNU_SOURCE -pthread $(WARN) $(SANFLAGS) $(PKG_CFLAGS) -I.
override LDLIBS  += $(PKG_LIBS) -lm -pthread
override LDFLAGS += $(SANFLAGS)

MODULES  := common formats model acquire analyze sim report campaign monitor
LIB_SRC  := $(wildcard $(addsuffix /*.c,$(MODULES)))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_SRC  := $(wildcard cli/*.c)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_SRC := $(wildcard tests/*/*_test.c)
TEST_BIN := $(TEST_SRC:%.c=$(BUILD)/%)
TEST_MAIN := $(BUILD)/tests/test_main.o
BENCH_SRC := $(wildcard tests/bench/*_bench.c)
BENCH_BIN := $(BENCH_SRC:%.c=$(BUILD)/%)
FUZZ_SRC := $(wildcard tests/fuzz/*_fuzz.c)

LIB      := $(BUILD)/libditherlab.a
PROG     := $(BUILD)/ditherlab
DEPS_OK  := $(BUILD)/.deps-ok
TEST_DEPS_OK := $(BUILD)/.test-deps-ok

# ditherlab (the link) is phony: with SAN=1 after a plain build the link is
# newer than everything, and make would not look at build-san/ at all.
.PHONY: all test demo bench fuzz fuzz-build clean deps check-style format check-layers install ditherlab
.SECONDARY:
all: ditherlab

# The Debian packages are checked once per build directory: what the
# build needs before the first compile, the test tools before the first
# test, demo or bench run (scripts/install-deps lists both).
$(DEPS_OK):
	@mkdir -p $(BUILD)
	@scripts/install-deps build
	@touch $@
$(TEST_DEPS_OK):
	@mkdir -p $(BUILD)
	@scripts/install-deps build test
	@touch $@

deps:
	@scripts/install-deps build test

ditherlab: $(PROG)
	@ln -sf $(PROG) ditherlab

$(BUILD)/%.o: %.c $(DEPS_OK)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

# The monitor's page (monitor/page.html) as the byte list monitor/page.c
# includes: od and sed are in every Debian base system, so the build needs
# no xxd.  Built in each build folder (build, build-san, build-fuzz).
%/monitor/page-html.inc: monitor/page.html
	@mkdir -p $(dir $@)
	od -An -v -tx1 $< | sed 's/\([0-9a-f][0-9a-f]\)/0x\1,/g' >$@.tmp && mv $@.tmp $@
$(BUILD)/monitor/page.o: $(BUILD)/monitor/page-html.inc
$(BUILD)/monitor/page.o: override CFLAGS += -I$(BUILD)/monitor

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(PROG): $(CLI_OBJ) $(LIB)
	$(CC) $(LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(LDLIBS)

$(BUILD)/tests/%_test: tests/%_test.c $(TEST_MAIN) $(LIB) $(DEPS_OK)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP $(LDFLAGS) -o $@ $< $(TEST_MAIN) $(LIB) $(LDLIBS)

# Benchmark helpers: tests/bench/NAME_bench.c, one program each.
$(BUILD)/tests/bench/%_bench: tests/bench/%_bench.c $(LIB) $(DEPS_OK)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

# test and demo make the ./ditherlab link too: the README's examples use it
test: ditherlab $(TEST_BIN) $(TEST_DEPS_OK)
	@BUILD=$(BUILD) PYTHON=$(PYTHON) DITHERLAB=$(CURDIR)/$(PROG) tests/run

demo: ditherlab $(TEST_DEPS_OK)
	@BUILD=$(BUILD) DITHERLAB=$(CURDIR)/$(PROG) scripts/demo

bench: $(PROG) $(TEST_BIN) $(BENCH_BIN) $(TEST_DEPS_OK)
	@BUILD=$(BUILD) PYTHON=$(PYTHON) DITHERLAB=$(CURDIR)/$(PROG) scripts/bench

# Fuzz targets are built with clang's libFuzzer against the library, compiled
# once into build-fuzz/ (objects with -fsanitize=fuzzer-no-link, so only the
# targets carry libFuzzer's main).  -fno-sanitize-recover=all: a UBSan report
# ends the run with an error like an ASan one, so scripts/run-fuzz (and CI's
# smoke run) fails on any sanitizer report.  FUZZ_FLAGS is expanded when a
# recipe runs (=, not :=), after $(FUZZ_DEPS_OK) has installed the -dev
# packages that pkg-config reports on: on a bare machine, a := expanded
# PKG_CFLAGS to nothing and the first build did not find hdf5.h.
FUZZ_BUILD := build-fuzz
FUZZ_BIN := $(FUZZ_SRC:tests/fuzz/%.c=$(FUZZ_BUILD)/%)
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_FLAGS = -std=c11 -D_GNU_SOURCE -g -O1 -pthread $(FUZZ_SAN) $(PKG_CFLAGS) -I.
FUZZ_OBJ := $(LIB_SRC:%.c=$(FUZZ_BUILD)/%.o)
FUZZ_LIB := $(FUZZ_BUILD)/libditherlab.a
FUZZ_DEPS_OK := $(FUZZ_BUILD)/.deps-ok
$(FUZZ_DEPS_OK):
	@mkdir -p $(FUZZ_BUILD)
	@scripts/install-deps build fuzz
	@touch $@
$(FUZZ_BUILD)/%.o: %.c $(FUZZ_DEPS_OK)
	@mkdir -p $(dir $@)
	clang $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@
$(FUZZ_BUILD)/monitor/page.o: $(FUZZ_BUILD)/monitor/page-html.inc
$(FUZZ_BUILD)/monitor/page.o: FUZZ_FLAGS += -I$(FUZZ_BUILD)/monitor
$(FUZZ_LIB): $(FUZZ_OBJ)
	@rm -f $@
	ar rcs $@ $^
$(FUZZ_BUILD)/%_fuzz: tests/fuzz/%_fuzz.c tests/fuzz/fuzzutil.h $(FUZZ_LIB) $(FUZZ_DEPS_OK)
	@mkdir -p $(FUZZ_BUILD)
	clang $(FUZZ_FLAGS) -fsanitize=fuzzer -MMD -MP -o $@ $< $(FUZZ_LIB) $(PKG_LIBS) -lm -pthread

fuzz-build: $(FUZZ_BIN)

fuzz: $(FUZZ_BIN)
	@FUZZ_TIME=$(FUZZ_TIME) FUZZ_BUILD=$(FUZZ_BUILD) scripts/run-fuzz $(FUZZ_BIN)

# The binary, the capture service and the `ditherlab` system user it runs
# as (systemd-sysusers, or useradd where there is no systemd), and the
# license the binary is distributed under.
# The unit in the tree runs /usr/local/bin/ditherlab; the installed one
# runs the binary where this install put it ($(BINDIR), DESTDIR aside).
# tests/tooling/t010-tooling.sh installs into a DESTDIR and checks.
PREFIX  ?= /usr/local
BINDIR  ?= $(PREFIX)/bin
UNITDIR ?= /etc/systemd/system
SYSUSERSDIR ?= /usr/lib/sysusers.d
DOCDIR  ?= $(PREFIX)/share/doc/ditherlab
install: $(PROG)
	install -D -m 0755 $(PROG) $(DESTDIR)$(BINDIR)/ditherlab
	@mkdir -p $(DESTDIR)$(UNITDIR)
	sed 's|/usr/local/bin/ditherlab|$(BINDIR)/ditherlab|g' scripts/ditherlab-capture@.service \
		>$(DESTDIR)$(UNITDIR)/ditherlab-capture@.service
	chmod 0644 $(DESTDIR)$(UNITDIR)/ditherlab-capture@.service
	install -D -m 0644 scripts/ditherlab.sysusers $(DESTDIR)$(SYSUSERSDIR)/ditherlab.conf
	install -D -m 0644 LICENSE $(DESTDIR)$(DOCDIR)/LICENSE
	install -D -m 0644 README.md $(DESTDIR)$(DOCDIR)/README.md
	@if [ -z "$(DESTDIR)" ]; then \
		systemd-sysusers $(SYSUSERSDIR)/ditherlab.conf 2>/dev/null || \
		id ditherlab >/dev/null 2>&1 || \
		useradd --system --home-dir /var/lib/ditherlab --shell /usr/sbin/nologin ditherlab; \
	fi

# The include edges between folders (scripts/check-layers says which).
check-layers:
	@scripts/check-layers

# The house style: every C file as clang-format leaves it (.clang-format),
# every source file with an SPDX license line.  check-style fails with one
# line per file to fix; format rewrites the C files in place.
check-style:
	@scripts/install-deps style
	@scripts/check-style
format:
	@scripts/install-deps style
	@scripts/check-style --format

clean:
	rm -rf build build-san build-fuzz ditherlab

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_BIN:=.d) $(FUZZ_OBJ:.o=.d) $(FUZZ_BIN:=.d)
