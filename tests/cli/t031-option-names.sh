#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t031-option-names.sh - one meaning per option name: the spellings that
# changed meaning are usage errors naming the new one, a mistyped command
# or option gets "did you mean", one gyro selector syntax, -f/-q the same
# everywhere, window names in any case.
. "$(dirname "$0")/../lib.sh"

D=$DITHERLAB
CH=$SRC/testdata/paper-imu.channels
cd "$T" || exit 1
"$D" synth -q --channels "$CH" --duration 4 --tone all:490:0.3 -o run.h5 || exit 1
"$D" synth -q --channels "$CH" --duration 400 --rate 8 -o gyro.h5 || exit 1

# ---- old spellings ----
check_fails "accuracy --window names --accuracy-window" 2 "accuracy: error: --window is now --accuracy-window" \
	"$D" accuracy gyro.h5 --window 10
check_fails "allan --window names --accuracy-window" 2 "allan: error: --window is now --accuracy-window" \
	"$D" allan gyro.h5 --window 10
check_fails "acquire --window names --reorder-rows" 2 "acquire: error: --window is now --reorder-rows" \
	"$D" acquire --from x.log --channels "$CH" --window 1024 -o x.h5
check_fails "capture --window names --reorder-rows" 2 "capture: error: --window is now --reorder-rows" \
	"$D" capture --iface vcan0 --channels "$CH" --window 1024 -o x.h5
check_fails "spectrum --channels names --select" 2 "spectrum: error: --channels is now --select" \
	"$D" spectrum run.h5 -o s.h5 --channels 1x
check_fails "peaks --from names --span" 2 "peaks: error: --from is now --span" "$D" peaks run.h5 --from 1
check_fails "report --to names --span" 2 "report: error: --to is now --span" "$D" report --to 3
check_fails "info --channels names --list-channels" 2 "info: error: --channels is now --list-channels" \
	"$D" info --channels run.h5
check_fails "synth --gyro names --gyro-terms" 2 "synth: error: --gyro is now --gyro-terms" \
	"$D" synth --channels "$CH" --gyro 1:arw=0.001 -o y.h5
check_fails "allan -f md: -f is --force now" 2 "allan: error: -f is --force now; the table format is --format md" \
	"$D" allan gyro.h5 -f md
check_fails "accuracy -f csv: -f is --force now" 2 "-f is --force now" "$D" accuracy gyro.h5 -f csv

# ---- one gyro selector: gN ----
check_fails "allan --gyro 1 is refused, naming gN" 2 "'1' is not a gyro: name it g1" "$D" allan gyro.h5 --gyro 1
check "allan --gyro g2,g1" sh -c "'$D' allan gyro.h5 --gyro g2,g1 --no-summary --taus 1,10 --format csv >a.csv"
check "  reports g2 before g1" sh -c "grep -m1 -oE 'g[12]' a.csv | grep -qx g2 && grep -q g1 a.csv && ! grep -q g3 a.csv"
check_fails "synth --gyro-terms 2:... is refused" 2 "'2' is not a gyro" \
	"$D" synth --channels "$CH" --gyro-terms 2:arw=0.001 -o y.h5
check "synth --gyro-terms g2:arw=..." "$D" synth -q --channels "$CH" --duration 2 --gyro-terms g2:arw=0.001 -o y.h5
check_fails "synth --gyro-terms g9 names the count" 2 "no gyro 'g9' \(there are 3\)" \
	"$D" synth --channels "$CH" --gyro-terms g9:arw=0.001 -o z.h5

# ---- did you mean ----
check_fails "mistyped command" 2 "'specturm' is not a ditherlab command; did you mean 'spectrum'\?" "$D" specturm
check_fails "mistyped option" 2 "unknown option '--windwo'; did you mean '--window'\?" \
	"$D" spectrum run.h5 --windwo hann -o s.h5
check_fails "mistyped option of acquire" 2 "did you mean '--reorder-rows'\?" "$D" acquire --reoder-rows 64
check_fails "ambiguous prefix" 2 "'--uff-' is ambiguous: --uff-format or --uff-quantity\?" \
	"$D" spectrum run.h5 --uff- x
check "a unique prefix is the option (as getopt_long took it)" "$D" spectrum -q run.h5 --ov 0.75 -o p.h5
check_fails "nothing close: no suggestion" 2 "unknown option '--zzzzzz'$" "$D" spectrum run.h5 --zzzzzz

# ---- the same short options everywhere ----
for cmd in synth acquire capture spectrum peaks accuracy allan report validate; do
	"$D" help "$cmd" >h.txt
	check "$cmd: -q, --quiet" grep -q -- '-q, --quiet' h.txt
done
for cmd in synth acquire capture spectrum peaks accuracy allan report; do
	"$D" help "$cmd" >h.txt
	check "$cmd: -f, --force and -o, --output" sh -c "grep -q -- '-f, --force' h.txt && grep -q -- '-o, --output' h.txt"
done
check "spectrum -q -f: bundled short flags" sh -c "'$D' spectrum run.h5 -o s.h5 && '$D' spectrum run.h5 -qfo s.h5 2>err && test ! -s err"
check "spectrum --window Hann (any case)" "$D" spectrum -q run.h5 --window Hann -o h1.h5
check "spectrum --window FLAT-TOP" "$D" spectrum -q run.h5 --window FLAT-TOP -o h2.h5
check "spectrum --window=flattop --select=1x" "$D" spectrum -q run.h5 --window=flattop --select=1x -o h3.h5
check "spectrum --span 1:3" "$D" spectrum -q run.h5 --span 1:3 -o h4.h5
check_fails "a flag takes no value" 2 "--asd takes no value" "$D" spectrum run.h5 --asd=yes -o h5.h5
check_fails "a range is said" 2 "--threads must be 1..8" "$D" spectrum run.h5 --threads 9 -o h6.h5
check_fails "an enum lists its names" 2 "--format must be md, csv, json or html \(not 'xml'\)" \
	"$D" peaks run.h5 --format xml
check "validate -q prints nothing for a valid file" sh -c "'$D' validate -q run.h5 >v.txt && test ! -s v.txt"
done_testing
