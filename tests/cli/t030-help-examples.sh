#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t030-help-examples.sh - the help is the first manual a technician reads,
# so it must not lie: every `example:` line of every command's help runs
# and exits 0 on demo data made here (small and fast, the way scripts/demo
# makes it), and every option of every command's option table is named in
# that command's help.  (capture's example needs a CAN interface: the VM
# tests run capture; here it is only checked to be there.)
. "$(dirname "$0")/../lib.sh"

cd "$T" || exit 1
mkdir data && cd data || exit 1
ln -s "$SRC/testdata" testdata
CH=testdata/paper-imu.channels
syn() { "$DITHERLAB" synth -q --channels "$CH" "$@" || { not_ok "demo data: synth $*"; done_testing; }; }

# ---- the files the examples name ----
for label in before after; do
	syn --scenario testdata/paper-$label.scenario --duration 8 --label $label --test-number 1 -o $label.h5
done
cp before.h5 run.h5
syn --duration 3700 --rate 8 --seed 1 --label before -o run1.h5
for t in 1 2; do
	syn --duration 400 --rate 8 --seed $t --label before --test-number $t -o b$t.h5
	syn --duration 400 --rate 8 --seed $((t + 10)) --label after --test-number $t -o a$t.h5
done
cp b1.h5 gyro-b1.h5
cp a1.h5 gyro-a1.h5
cp testdata/paper-imu-before.imu before.imu
cp testdata/paper-imu-after.imu after.imu
syn --duration 3 --tone all:490:0.3 --candump run42.log
syn --duration 3 --tone all:490:0.3 --audio rec.wav --candump rec-rlg.log
# catalog and campaign: a catalog of the two runs, a campaign pairing them
"$DITHERLAB" catalog runs.db add -q before.h5 after.h5 || not_ok "demo data: catalog"
printf '[campaign]\ncatalog = camp.db\noutput = camp-out\npairs = explicit\n[pair t1]\nbefore = before.h5\nafter = after.h5\n[spectrum]\n[peaks]\nwindow = flattop\n' >camp.ini
ok "demo data made"

# The example lines of one command's help, continuation lines joined.
examples() {
	"$DITHERLAB" help "$1" | awk '
		/^examples?( \(.*\))?:$/ { on = 1; next }
		on && !NF { on = 0 }
		on {
			sub(/^ +/, "")
			line = line $0
			if (line ~ /\\$/) { sub(/\\$/, "", line); next }
			print line
			line = ""
		}'
}

cmds=$("$DITHERLAB" help | awk '/^commands:/{on=1; next} on && !NF {exit} on {print $1}')
n=0
for cmd in $cmds; do
	check "help $cmd has an example" sh -c "'$DITHERLAB' help $cmd | grep -qE '^examples?( \\(.*\\))?:'"
	[ "$cmd" = capture ] && continue
	while IFS= read -r ex; do
		case "$ex" in ditherlab\ *) ;; *) not_ok "$cmd: example is not a ditherlab command: $ex"; continue ;; esac
		n=$((n + 1))
		# a fresh directory per example, holding the demo data except
		# what the example writes (-o FILE)
		d="$T/ex$n"
		mkdir "$d"
		out=$(printf '%s\n' "$ex" | grep -oE -- '(-o|--output) [^ ]+' | awk '{print $2}')
		for f in "$T"/data/*; do
			b=$(basename "$f")
			printf '%s\n' "$out" | grep -qxF "$b" || ln -s "$f" "$d/$b"
		done
		check "$cmd example exits 0: $ex" sh -c "cd '$d' && \"\$0\" ${ex#ditherlab }" "$DITHERLAB"
	done < <(examples "$cmd")
done
check "the examples were found ($n)" test "$n" -ge 15

# ---- every option of a table is in its command's help ----
for cmd in $cmds; do
	"$DITHERLAB" help "$cmd" >"$T/help.txt"
	missing=
	for opt in $("$DITHERLAB" help --options "$cmd"); do
		grep -qE -- "(^|[ ,\`(/])$opt([ ,=)\`/]|\$)" "$T/help.txt" || missing="$missing $opt"
	done
	check "help $cmd names every option of its table${missing:+ (missing:$missing)}" test -z "$missing"
done
check "help --options lists a table" sh -c "'$DITHERLAB' help --options spectrum | grep -qx -- --select"
done_testing
