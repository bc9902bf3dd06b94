#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# t061-short-spectra.sh - spectra that used to come out empty or wrong
# without a word (issue 11): a run shorter than one segment is refused by
# `spectrum` and `peaks` with its length and the segment it needs (it was
# all-zero spectra blamed on "a gap", 0.000 amplitudes and 100 %
# attenuation, exit 0); a spectrum file with no averaged segment or NaN
# amplitudes is refused by `peaks`; "at least N averages" is the fewest of
# both inputs (Welch with 50 % overlap: floor((R - N) / H) + 1 segments);
# the resolution `spectrum` suggests for a sample rate it does not divide
# is accepted, and the one used is exactly fs / N (checked with h5py).
. "$(dirname "$0")/../lib.sh"
export DITHERLAB_FFTW_WISDOM="$T/fftw-wisdom"
CH="$SRC/testdata/paper-imu.channels"
cd "$T" || exit 1
for d in 1.5:short 8:before 4:after; do
	"$DITHERLAB" synth --channels "$CH" --duration ${d%%:*} --tone all:490.13:0.3 \
		--tone all:570.37:0.2 --tone all:670.2:0.1 --noise 0.01 -q -o ${d##*:}.h5 || exit 1
done

check_fails "spectrum refuses a run shorter than one segment, with both lengths" 1 \
	"short.h5: the run holds 1.500 s \(3072 samples at 2048 S/s\), shorter than one spectral segment of 4096 samples \(2 s at 0.5 Hz resolution\); a resolution that fits: --resolution 0.6666666667 Hz" \
	"$DITHERLAB" spectrum short.h5 -o short-spec.h5 --quiet
if [ -e short-spec.h5 ]; then not_ok "no spectrum file for the short run"; else ok "no spectrum file for the short run"; fi
check_fails "peaks refuses the short run as the after input" 1 "short.h5: the run holds 1.500 s" \
	"$DITHERLAB" peaks before.h5 short.h5 --quiet
check_fails "peaks refuses a span shorter than one segment" 1 \
	"before.h5: the span analysed holds 1.000 s \(2048 samples" \
	"$DITHERLAB" peaks before.h5 after.h5 --span 2:3 --quiet

# at least N averages: the fewer of the two (8 s: 7 segments, 4 s: 3)
"$DITHERLAB" peaks before.h5 after.h5 --quiet >t9.md 2>/dev/null
want=$("$PYTHON" -c "print(min((int(r*2048) - 4096) // 2048 + 1 for r in (8, 4)))")
if grep -q "at least $want averages" t9.md; then ok "at least $want averages (the shorter input)"; else
	not_ok "at least $want averages (the shorter input)"; grep -o "at least [0-9]* averages" t9.md | sed 's/^/# /'; fi

# spectrum files: one with no averaged segment, one with NaN amplitudes
"$DITHERLAB" spectrum before.h5 -o b-spec.h5 --quiet || exit 1
"$DITHERLAB" spectrum after.h5 -o a-spec.h5 --quiet || exit 1
"$PYTHON" - <<'PY' || exit 1
import h5py, numpy as np, shutil
shutil.copy("a-spec.h5", "zero-spec.h5")
with h5py.File("zero-spec.h5", "r+") as f:
    ch = f["channels"][...]
    ch["n_averages"] = 0
    f["channels"][...] = ch
    for q in ("peak", "rms", "psd"):
        f["spectrum/" + q][...] = 0
shutil.copy("a-spec.h5", "nan-spec.h5")
with h5py.File("nan-spec.h5", "r+") as f:
    p = f["spectrum/peak"][...]
    p[4, 1120:1140] = np.nan
    f["spectrum/peak"][...] = p
PY
check_fails "peaks refuses a spectrum file that averaged no segment" 1 \
	"zero-spec.h5: channel 1x: no segment averaged" "$DITHERLAB" peaks b-spec.h5 zero-spec.h5
check_fails "peaks refuses a spectrum file with NaN amplitudes, naming the line" 1 \
	"nan-spec.h5: channel 2y: amplitude nan at 560 Hz" "$DITHERLAB" peaks b-spec.h5 nan-spec.h5

# --resolution 0.3 at 2048 S/s: the suggestion is accepted as given
"$DITHERLAB" spectrum before.h5 -o r.h5 --resolution 0.3 --quiet 2>r.err
sug=$(sed -n 's/.*; use \([0-9.]*\) Hz (\([0-9]*\) samples).*/\1/p' r.err)
check "the suggested resolution ($sug Hz) is accepted" "$DITHERLAB" spectrum before.h5 -o r.h5 \
	--resolution "$sug" --quiet
"$PYTHON" - "$sug" <<'PY' && ok "resolution used is exactly 2048/6827 Hz" || not_ok "resolution used is exactly 2048/6827 Hz"
import h5py, sys
with h5py.File("r.h5") as f:
    s = f["spectrum"]
    n, res = int(s.attrs["segment_length"]), float(s.attrs["resolution_Hz"])
    fr = f["spectrum/frequency_Hz"][...]
ok = n == 6827 and res == 2048 / 6827 and abs(fr[100] - 100 * 2048 / 6827) < 1e-12
print("# N", n, "res %.17g" % res, file=sys.stderr)
sys.exit(0 if ok else 1)
PY
done_testing
