#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t010-tooling.sh - the build's own checks tell the truth: on a copy of the
# tree (the files git tracks), `make check-layers` and `make check-style`
# pass, and fail with the right line once an include against the layers,
# an include circle, a badly formatted function or a file without its
# license line is planted.  The copy is formatted first (scripts/add-spdx,
# `make format`), so this holds before and after the tree is reformatted.
# Then the Makefile: a command-line CFLAGS/LDLIBS keeps what the build
# needs, FUZZ_FLAGS is expanded late, and `make install` into a DESTDIR
# puts the binary, the unit (running the installed binary) and the
# sysusers file in place.
. "$(dirname "$0")/../lib.sh"

if ! git -C "$SRC" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
	ok "the checks on a copy of the tree # SKIP $SRC is not a git checkout"
	done_testing
fi
tree=$T/tree
mkdir -p "$tree"
(cd "$SRC" && git ls-files -z | xargs -0 tar cf -) | tar xf - -C "$tree"
check "the copy has the Makefile and the checks" test -x "$tree/scripts/check-layers" -a -x "$tree/scripts/check-style"
# the copy's make runs as a top-level one even under `make test`: its
# errors then say "make: ***", not "make[1]: ***"
m() { env -u MAKELEVEL -u MAKEFLAGS -u MFLAGS -u BUILD -u SAN make -s -C "$tree" "$@"; }

# ---- layers ----
# The clean copy passes, and says nothing on stderr: that is the baseline
# a plant must add exactly its own line to.
check "check-layers passes on the clean copy" m check-layers
m check-layers >/dev/null 2>"$T/layers0.txt"
check "and prints nothing on stderr" test ! -s "$T/layers0.txt"
# layers_fail NAME PATTERN: check-layers must fail, print PATTERN, and
# print nothing else than the baseline besides it.
layers_fail() {
	check_fails "$1" 2 "$2" m check-layers
	# make's own "make[1]: *** ... Error 1" line is not check-layers' output
	grep -v -E -e "$2" -e '^make(\[[0-9]+\])?: \*\*\*' "$T/.err" >"$T/layers1.txt" || true
	grep -v -E -e '^make(\[[0-9]+\])?: \*\*\*' "$T/layers0.txt" >"$T/layers0b.txt" || true
	if cmp -s "$T/layers0b.txt" "$T/layers1.txt"; then ok "$1: nothing else reported"; else
		not_ok "$1: nothing else reported"; diff "$T/layers0b.txt" "$T/layers1.txt" | sed 's/^/# /' | head; fi
}
cp "$tree/formats/dbc.c" "$T/dbc.c"
sed -i '0,/^#include/s//#include "..\/analyze\/spectrum.h"\n#include/' "$tree/formats/dbc.c"
layers_fail "formats including analyze fails check-layers" \
	'^formats/dbc\.c: includes "\.\./analyze/spectrum\.h": formats \(layer 1\) may not include analyze \(layer 3\)'
cp "$T/dbc.c" "$tree/formats/dbc.c"
cp "$tree/acquire/assemble.c" "$T/assemble.c"
sed -i '0,/^#include/s//#include "..\/sim\/synth.h"\n#include/' "$tree/acquire/assemble.c"
layers_fail "a peer include (acquire -> sim) fails check-layers" \
	'^acquire/assemble\.c: includes "\.\./sim/synth\.h": acquire \(layer 3\) may not include sim \(layer 3\)'
cp "$T/assemble.c" "$tree/acquire/assemble.c"
printf '#include "planted_b.h"\n' >"$tree/common/planted_a.h"
printf '#include "planted_a.h"\n' >"$tree/common/planted_b.h"
check_fails "two files including each other fail check-layers" 2 \
	'^include circle between files:' m check-layers
check "naming both" sh -c 'grep -q "^  common/planted_a$" "$1" && grep -q "^  common/planted_b$" "$1"' sh "$T/.err"
rm "$tree/common/planted_a.h" "$tree/common/planted_b.h"
m check-layers >/dev/null 2>"$T/layers2.txt"
check "check-layers gives the clean copy's result again once the plants are gone" cmp "$T/layers0.txt" "$T/layers2.txt"

# ---- style ----
check "scripts/add-spdx and make format on the copy" sh -c 'cd "$1" && scripts/add-spdx . >/dev/null && make -s format' sh "$tree"
check "check-style passes on the formatted copy" m check-style
n=$(cd "$tree" && scripts/add-spdx . | wc -l)
check "add-spdx is idempotent (second run changes $n files)" test "$n" = 0
cp "$tree/common/dl.c" "$T/dl.c"
printf 'int  dl_planted( int x ){ return x;}\n' >>"$tree/common/dl.c"
check_fails "a badly formatted function fails check-style, naming the file" 2 \
	'^common/dl\.c: [0-9]+ places differ from \.clang-format' m check-style
cp "$T/dl.c" "$tree/common/dl.c"
sed -i '/SPDX-License-Identifier/d' "$tree/scripts/demo"
check_fails "a script without its SPDX line fails check-style" 2 \
	'^scripts/demo: no SPDX-License-Identifier line' m check-style
(cd "$tree" && scripts/add-spdx . >/dev/null)
check "check-style passes again once add-spdx put it back" m check-style

# ---- Makefile flags ----
m -n -B CFLAGS=-O0 build/common/dl.o >"$T/cc.txt" 2>&1
check "make CFLAGS=-O0 keeps -std=c11, -I. and the pkg-config flags" \
	sh -c 'grep " -O0 " "$1" | grep -- "-std=c11" | grep -- " -I\. " | grep -q -- "-I/usr/include/hdf5/serial"' sh "$T/cc.txt"
m -n -B LDLIBS=-lrt LDFLAGS=-s build/ditherlab >"$T/ld.txt" 2>&1
check "make LDLIBS=... LDFLAGS=... keeps the libraries" \
	sh -c 'grep -- "-o build/ditherlab" "$1" | grep -- " -s " | grep -- "-lrt" | grep -- "libhdf5.a" | grep -q -- "-lfftw3"' sh "$T/ld.txt"
check "FUZZ_FLAGS expands PKG_CFLAGS when a recipe runs (after install-deps), not at parse time" \
	sh -c 'test "$(make -s -C "$1" --eval "flavor: ; @echo \$(flavor FUZZ_FLAGS)" flavor)" = recursive' sh "$tree"

# ---- install ----
root=$T/root
check "make install into a DESTDIR (PREFIX=/opt/dl)" \
	make -s -C "$tree" -o "$DITHERLAB" PROG="$DITHERLAB" DESTDIR="$root" PREFIX=/opt/dl install
check "the binary is installed" cmp "$DITHERLAB" "$root/opt/dl/bin/ditherlab"
check "the installed binary runs" "$root/opt/dl/bin/ditherlab" --version
unit=$root/etc/systemd/system/ditherlab-capture@.service
check "the unit runs the installed binary" grep -q '^ExecStart=.* exec /opt/dl/bin/ditherlab capture ' "$unit"
check "and no other" sh -c '! grep -n "/usr/local/bin" "$1"' sh "$unit"
check "the sysusers file is installed" grep -q '^u ditherlab ' "$root/usr/lib/sysusers.d/ditherlab.conf"
check "the license is installed beside the binary's documentation" cmp "$SRC/LICENSE" "$root/opt/dl/share/doc/ditherlab/LICENSE"
check "make install with the default PREFIX: /usr/local/bin" \
	make -s -C "$tree" -o "$DITHERLAB" PROG="$DITHERLAB" DESTDIR="$T/root2" install
check "whose unit runs /usr/local/bin/ditherlab" \
	grep -q '^ExecStart=.* exec /usr/local/bin/ditherlab capture ' "$T/root2/etc/systemd/system/ditherlab-capture@.service"
done_testing
