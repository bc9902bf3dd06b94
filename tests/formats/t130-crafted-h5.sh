#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Hostile run and spectrum files (tests/formats/crafted_h5.py: scalar
# attributes written as arrays, wrong type classes and ranks, extents the
# file does not hold, files cut short) through every command that reads
# them: each is refused with a one-line error naming the file and the
# object, exit 1, never a signal or a hang; the unusual but valid ones
# (variable-length or space-padded strings, a 100 kB command line) are
# accepted.
. "$(dirname "$0")/../lib.sh"

CH="$SRC/testdata/paper-imu.channels"
"$DITHERLAB" synth --channels "$CH" --duration 30 -q --tone all:490:0.3 --gap 2:1:0.5 \
	--label before -o "$T/good.h5"
"$DITHERLAB" spectrum "$T/good.h5" -o "$T/spec.h5" >/dev/null 2>&1
"$PYTHON" "$SRC/tests/formats/crafted_h5.py" "$T/good.h5" "$T/spec.h5" "$T/c" >"$T/manifest" ||
	not_ok "crafted_h5.py made the cases"
# found by specfile_fuzz: an unfiltered chunk stored shorter than a chunk,
# which HDF5 1.10 copies a whole chunk out of (a heap over-read)
cp "$SRC/tests/fuzz/corpus/specfile/unfiltered-short-chunk.h5" "$T/c/"
echo "unfiltered-short-chunk spec bad frequency_Hz" >>"$T/manifest"

# the commands that read a run (R) or spectrum (S) file FILE
run_cmds() {
	echo "info R"; echo "info --list-channels R"; echo "validate R"; echo "spectrum R -o $T/o-spec.h5 --force"
	echo "peaks R"; echo "accuracy R --accuracy-window 10"; echo "allan R"
	echo "report --before R --after $T/good.h5 -o $T/o.html --force"
}
spec_cmds() { echo "peaks S"; echo "peaks $T/spec.h5 S"; }

# verdict CASE KIND GOOD|BAD OBJECT CMD... : one command on one case
verdict() {
	name=$1 kind=$2 want=$3 obj=$4; shift 4
	timeout 120 "$@" >"$T/.out" 2>"$T/.err"
	st=$?
	what="$kind $name: ${*#$DITHERLAB}"
	if [ "$want" = good ]; then
		if [ $st = 0 ]; then ok "$what"; else not_ok "$what: exit $st"; sed 's/^/# /' "$T/.err" | head -3; fi
		return
	fi
	lines=$(grep -c . "$T/.err")
	file="$T/c/$name.h5"
	pat="^ditherlab: error: .*$file"
	[ "$obj" != - ] && pat="$pat.*$obj"
	if [ $st = 124 ]; then not_ok "$what: hang (killed after 120 s)"
	elif [ $st != 1 ]; then not_ok "$what: exit $st"; sed 's/^/# /' "$T/.err" | head -3
	elif ! grep -q -- "$pat" "$T/.err"; then not_ok "$what: no error naming the file and '$obj'"; sed 's/^/# /' "$T/.err" | head -3
	elif [ "$1" != "$DITHERLAB" ] || { [ "$2" != validate ] && [ "$lines" != 1 ]; }; then
		not_ok "$what: $lines lines on stderr"; sed 's/^/# /' "$T/.err" | head -3
	else ok "$what"; fi
}

while read -r name kind want obj; do
	f="$T/c/$name.h5"
	if [ "$kind" = run ]; then cmds=$(run_cmds | sed "s#\bR\b#$f#g")
	else cmds=$(spec_cmds | sed "s#\bS\b#$f#g"); fi
	while read -r cmd; do
		# shellcheck disable=SC2086
		verdict "$name" "$kind" "$want" "$obj" "$DITHERLAB" $cmd
	done <<<"$cmds"
done <"$T/manifest"
done_testing
