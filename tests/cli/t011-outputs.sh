#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t011-outputs.sh - every command's outputs go through common/outfile: an
# input is never overwritten (same file, hard link or symlink, --force or
# not), a device or FIFO is written as it is and never replaced, a symlink
# planted at the temporary name is never followed, an in-place output
# refuses a symlink, outputs are checked before any work and appear only
# when all of them are complete, SIGINT/SIGTERM leave no temporary file,
# validate/info name one that a kill -9 left, and a full stdout is exit 1.
# Checked on the file system (sha256 of inputs, file types, listings).
. "$(dirname "$0")/../lib.sh"
TAB=$SRC/testdata/paper-imu.channels
IMU=$SRC/testdata/paper-imu-before.imu
D=$DITHERLAB

sum() { sha256sum "$1" 2>/dev/null | cut -c1-64; }
# unchanged NAME FILE CMD... : CMD must exit 1 saying why, FILE untouched
unchanged() {
	name=$1 f=$2; shift 2
	before=$(sum "$f")
	"$@" >"$T/.out" 2>"$T/.err"
	st=$?
	if [ $st = 1 ] && [ "$(sum "$f")" = "$before" ] && [ -e "$f" ] && [ ! -L "$f" ] &&
		grep -Eq 'input|symbolic link|regular file|exists' "$T/.err"; then ok "$name"; else
		not_ok "$name"; echo "# exit $st, $(head -2 "$T/.err")"; fi
}

cp "$TAB" "$T/in.channels"
check "synth inputs" $D synth -q --channels "$T/in.channels" --duration 4 --seed 3 \
	-o "$T/in.h5" --candump "$T/in.log"
check "a second run" $D synth -q --channels "$TAB" --duration 4 --seed 4 -o "$T/b.h5"
cp "$T/in.h5" "$T/in2.h5"
cp "$T/in.h5" "$T/pristine.h5"   # an old binary destroys in.h5: restored per section
ln "$T/in.h5" "$T/hard.h5"
ln -s "$T/in.h5" "$T/soft.h5"

# --- issue 12: an output that is an input ---
unchanged "spectrum -o INPUT --force" "$T/in.h5" $D spectrum "$T/in.h5" -o "$T/in.h5" --force --quiet
unchanged "spectrum --csv INPUT --force" "$T/in.h5" $D spectrum "$T/in.h5" --csv "$T/in.h5" --force --quiet
unchanged "spectrum --uff INPUT --force" "$T/in.h5" $D spectrum "$T/in.h5" --uff "$T/in.h5" --force --quiet
unchanged "spectrum -o HARDLINK-of-input" "$T/in.h5" $D spectrum "$T/in.h5" -o "$T/hard.h5" --force --quiet
unchanged "spectrum SYMLINK -o its target" "$T/in.h5" $D spectrum "$T/soft.h5" -o "$T/in.h5" --force --quiet
unchanged "peaks -o INPUT --force" "$T/in2.h5" $D peaks "$T/in.h5" "$T/in2.h5" -o "$T/in2.h5" --force --quiet
unchanged "allan --output INPUT --force" "$T/in.h5" $D allan "$T/in.h5" --output "$T/in.h5" --force
unchanged "accuracy --output INPUT --force" "$T/in.h5" $D accuracy "$T/in.h5" --output "$T/in.h5" --force
unchanged "report -o INPUT --force" "$T/b.h5" $D report --before "$T/in.h5" --after "$T/b.h5" -o "$T/b.h5" --force --quiet
unchanged "acquire --from LOG -o LOG --force" "$T/in.log" $D acquire --from "$T/in.log" --channels "$TAB" -o "$T/in.log" --force -q
unchanged "acquire -o CHANNELS --force" "$T/in.channels" $D acquire --from "$T/in.log" --channels "$T/in.channels" -o "$T/in.channels" --force -q
unchanged "synth -o CHANNELS --force" "$T/in.channels" $D synth -q --channels "$T/in.channels" -o "$T/in.channels" --force
unchanged "synth --candump CHANNELS --force" "$T/in.channels" $D synth -q --channels "$T/in.channels" --candump "$T/in.channels" --force
cp "$IMU" "$T/a.imu"
unchanged "model frf -o IMU --force" "$T/a.imu" $D model frf "$T/a.imu" -o "$T/a.imu" --force
unchanged "model optimize -o IMU --force" "$T/a.imu" $D model optimize "$T/a.imu" -o "$T/a.imu" --force --quiet
check_fails "one file named as two outputs" 1 "two outputs" \
	$D spectrum "$T/in.h5" -o "$T/twice" --csv "$T/./twice" --quiet
[ ! -e "$T/twice" ] && ok "... and not written" || not_ok "... and not written"

cp "$T/pristine.h5" "$T/in.h5"
# --- issue 12: devices and FIFOs are written directly, never replaced ---
if mknod "$T/null" c 1 3 2>/dev/null; then
	check "model optimize -o CHARDEV --force" $D model optimize "$IMU" -o "$T/null" --force --quiet --max-global 50 --max-local 20
	[ -c "$T/null" ] && ok "the character device is still one" || not_ok "the character device was replaced: $(ls -l "$T/null")"
	unchanged "HDF5 output to a character device is refused" "$T/null" $D spectrum "$T/in.h5" -o "$T/null" --force --quiet
	[ -c "$T/null" ] && ok "... and it is still a device" || not_ok "... and it is still a device"
else
	not_ok "mknod (needs root) for the character-device check"
fi
mkfifo "$T/fifo"
timeout 30 cat "$T/fifo" >"$T/fifo.got" &
check "spectrum --csv FIFO" $D spectrum "$T/in.h5" --csv "$T/fifo" --quiet
# a FIFO replaced by a file leaves its reader waiting: end it
[ -p "$T/fifo" ] || kill %% 2>/dev/null
wait
$D spectrum "$T/in.h5" --csv "$T/direct.csv" --quiet
[ -p "$T/fifo" ] && cmp -s "$T/fifo.got" "$T/direct.csv" && ok "the FIFO got the CSV and stays a FIFO" ||
	not_ok "FIFO: $(ls -l "$T/fifo"), $(wc -c <"$T/fifo.got") bytes"
$D spectrum "$T/in.h5" --csv - --quiet >"$T/stdout.csv"
cmp -s "$T/stdout.csv" "$T/direct.csv" && ok "--csv - writes standard output" || not_ok "--csv - writes standard output"
(cd "$T" && exec $D spectrum "$T/in.h5" -o - --quiet) >"$T/.o" 2>"$T/.e"; st=$?
[ $st = 2 ] && grep -q "standard output" "$T/.e" && [ ! -e "$T/-" ] && ok "HDF5 output to - is refused" || not_ok "HDF5 output to - (exit $st): $(cat "$T/.e")"

# --- issue 12: a symlink planted at the temporary name is not followed ---
# tests/cli/tmprace.c replants PATH.tmp-PID (the old, predictable name)
# in a tight loop while synth writes a candump log; the victim must stay.
# (The old code lost 3 of 20 tries here: the window between its unlink
# and its open is short; the new names are random and created O_EXCL.)
cc -O2 -o "$T/tmprace" "$SRC/tests/cli/tmprace.c" || not_ok "cc tmprace.c"
raced=0
for i in $(seq 30); do
	rm -f "$T"/race.log*
	echo precious >"$T/victim"
	"$T/tmprace" "$T/victim" "$T/race.log" \
		$D synth -q --channels "$TAB" --duration 1 --candump "$T/race.log" 2>/dev/null
	[ "$(cat "$T/victim")" = precious ] || raced=$((raced + 1))
done
[ $raced = 0 ] && ok "temporary name race: victim intact in 30 of 30 tries" ||
	not_ok "temporary name race: victim overwritten in $raced of 30 tries"
rm -f "$T"/race.log*

# --- issue 12: in-place outputs (synth --live, capture) refuse symlinks ---
ln -s "$T/made-through-link.h5" "$T/dangling.h5"
check_fails "synth --live to a dangling symlink" 1 "symbolic link" \
	$D synth -q --channels "$TAB" --duration 1 --live 0.01 -o "$T/dangling.h5"
[ ! -e "$T/made-through-link.h5" ] && ok "... its target was not created" || not_ok "... its target was created"
cp "$T/b.h5" "$T/precious.h5"
ln -s "$T/precious.h5" "$T/live.h5"
unchanged "synth --live --force to a symlink" "$T/precious.h5" \
	$D synth -q --channels "$TAB" --duration 1 --live 0.01 --force -o "$T/live.h5"
unchanged "capture --log to a symlink" "$T/precious.h5" \
	$D capture -q --iface vcan0 --channels "$TAB" -o "$T/cap.h5" --log "$T/live.h5" --force
check_fails "capture -o a symlink" 1 "symbolic link" \
	$D capture -q --iface vcan0 --channels "$TAB" -o "$T/dangling.h5"

cp "$T/pristine.h5" "$T/in.h5"
# --- issue 10/11: every output checked before the work, none committed
# by a failed command ---
touch "$T/existing.csv" "$T/existing.log" "$T/existing.h5"
check_fails "spectrum -o new --csv existing" 1 "existing.csv: file exists" \
	$D spectrum "$T/in.h5" -o "$T/new.h5" --csv "$T/existing.csv" --quiet
[ ! -e "$T/new.h5" ] && ok "... new.h5 not written" || not_ok "... new.h5 was committed"
check_fails "synth -o new --candump existing" 1 "existing.log: file exists" \
	$D synth -q --channels "$TAB" --duration 2 -o "$T/new2.h5" --candump "$T/existing.log"
[ ! -e "$T/new2.h5" ] && ok "... new2.h5 not written" || not_ok "... new2.h5 was committed"
check_fails "spectrum: a later output fails" 1 "nodir/x.csv" \
	$D spectrum "$T/in.h5" -o "$T/new3.h5" --csv "$T/nodir/x.csv" --quiet
[ ! -e "$T/new3.h5" ] && ok "... the earlier output new3.h5 not committed" || not_ok "... new3.h5 was committed"
ls "$T" | grep -q '\.tmp-' && not_ok "temporary files left: $(ls "$T" | grep '\.tmp-')" || ok "no temporary file left"
# the existing output is named, not the (missing) input that the work would read first
for cmd in "spectrum $T/missing.h5 -o $T/existing.h5" "peaks $T/missing.h5 -o $T/existing.h5" \
	"allan $T/missing.h5 --output $T/existing.h5" "accuracy $T/missing.h5 --output $T/existing.h5" \
	"report --before $T/missing.h5 --after $T/missing.h5 -o $T/existing.h5" \
	"acquire --from $T/missing.log --channels $TAB -o $T/existing.h5" \
	"synth --channels $T/missing.channels -o $T/existing.h5" \
	"model optimize $T/missing.imu -o $T/existing.h5"; do
	check_fails "exists checked first: ${cmd%% *}" 1 "existing.h5: file exists" $D $cmd
done

cp "$T/pristine.h5" "$T/in.h5"
# --- issue 10: signals remove temporary files ---
# kill_mid_write SIG OUT CMD... : sends SIG once OUT's temporary file exists
kill_mid_write() {
	sig=$1 out=$2; shift 2
	# as a foreground command would: SIGINT not ignored, even when this
	# test runs in the background (a shell cannot un-ignore it)
	$PYTHON -c 'import os, signal, sys
signal.signal(signal.SIGINT, signal.SIG_DFL)
os.execv(sys.argv[1], sys.argv[1:])' "$@" >/dev/null 2>&1 &
	pid=$!
	seen=0
	for ((i = 0; i < 200000; i++)); do
		tmps=("$out".tmp-*)
		if [ -e "${tmps[0]}" ]; then seen=1; break; fi
		kill -0 $pid 2>/dev/null || break
	done
	kill -"$sig" $pid 2>/dev/null
	wait $pid
	st=$?
	left=$(ls "$out".tmp-* 2>/dev/null | wc -l)
	if [ $seen = 1 ] && [ $left = 0 ] && [ $st -gt 128 ] && [ ! -e "$out" ]; then
		ok "SIG$sig during ${1##*/} $2: no temporary file left (status $st)"; else
		not_ok "SIG$sig during ${1##*/} $2: seen $seen, $left temporary file(s) left, status $st"; fi
}
check "a 10-minute run and log" $D synth -q --channels "$TAB" --duration 600 --seed 6 -o "$T/ten.h5"
check "a 2-minute log" $D synth -q --channels "$TAB" --duration 120 --seed 7 --candump "$T/two.log"
kill_mid_write TERM "$T/k1.h5" $D synth -q --channels "$TAB" --duration 600 -o "$T/k1.h5"
kill_mid_write INT "$T/k2.h5" $D synth -q --channels "$TAB" --duration 600 -o "$T/k2.h5"
kill_mid_write TERM "$T/k3.h5" $D acquire -q --from "$T/two.log" --channels "$TAB" -o "$T/k3.h5"
kill_mid_write INT "$T/k4.h5" $D acquire -q --from "$T/two.log" --channels "$TAB" -o "$T/k4.h5"
kill_mid_write TERM "$T/k5.h5" $D spectrum "$T/ten.h5" -o "$T/k5.h5" --csv "$T/k5.csv" \
	--resolution 0.01 --fmax 0 --quiet --no-wisdom
kill_mid_write INT "$T/k6.h5" $D spectrum "$T/ten.h5" -o "$T/k6.h5" --csv "$T/k6.csv" \
	--resolution 0.01 --fmax 0 --quiet --no-wisdom

cp "$T/pristine.h5" "$T/in.h5"
# --- issue 10: validate and info name what a kill -9 left ---
"$D" synth -q --channels "$TAB" --duration 600 -o "$T/k9.h5" &
pid=$!
for ((i = 0; i < 200000; i++)); do tmps=("$T/k9.h5".tmp-*); [ -e "${tmps[0]}" ] && break; done
kill -KILL $pid; wait $pid 2>/dev/null
cp "$T/b.h5" "$T/k9.h5"
check_fails "validate names the stale temporary file" 0 "k9.h5.tmp-$pid-.*process is gone" $D validate "$T/k9.h5"
check_fails "info names it" 0 "k9.h5.tmp-$pid-.*unfinished write" $D info "$T/k9.h5"
rm -f "$T/k9.h5"
check_fails "... also when the run itself is missing" 1 "k9.h5.tmp-$pid-" $D info "$T/k9.h5"

cp "$T/pristine.h5" "$T/in.h5"
# --- issue 11: a full standard output is an error ---
for cmd in "info $T/in.h5" "validate $T/in.h5" "acquire --dump-dbc" "acquire --decode $T/in.log" \
	"help" "help synth" "synth --help" "--version" "peaks $T/in.h5 --quiet"; do
	check_fails "$cmd >/dev/full exits 1" 1 "^ditherlab: error: .*standard output" \
		sh -c "exec $D $cmd >/dev/full"
done
done_testing
