#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t020-startup.sh - what every process pays before main(): the program must
# not load OpenBLAS (its thread pool started at load took ~0.1 s on a busy
# machine, for 9 x 9 solves) nor the libcurl/TLS/Kerberos chain that the
# shared libhdf5 drags in (30 ms of relocations); both are linked
# statically (reference LAPACK, libhdf5.a: see the Makefile).  The time
# itself is measured by `make bench` (scripts/bench.d/05-startup.sh), never
# here.
. "$(dirname "$0")/../lib.sh"

ldd "$DITHERLAB" >"$T/ldd.txt"
check "ldd works on the program" grep -q "libc.so" "$T/ldd.txt"
for lib in libopenblas libgfortran libcurl libgnutls libldap libkrb5 libhdf5; do
	check "no $lib loaded at start" sh -c '! grep -q "$0" "$1"' "$lib" "$T/ldd.txt"
done
check "and LAPACK still answers (model modes)" sh -c '"$0" model modes "$1" | grep -q "in-system"' \
	"$DITHERLAB" "$SRC/testdata/paper-imu-before.imu"
done_testing
