#!/bin/bash
# t010-check-layers.sh - scripts/check-layers passes on the tree and fails
# on a planted violation of each kind, on a copy of the tree's sources: an
# include of a higher layer, of a peer on the same layer, of a folder in no
# layer, and two files that include each other around a circle.
. "$(dirname "$0")/../lib.sh"

copy() {
	rm -rf "$T/tree"
	mkdir -p "$T/tree"
	for d in common formats model acquire analyze sim report campaign monitor cli; do
		[ -d "$SRC/$d" ] && cp -r "$SRC/$d" "$T/tree/"
	done
	true
}
layers() { "$SRC/scripts/check-layers" "$T/tree"; }

copy
check "the tree keeps its layers" layers

copy
printf '#include "../analyze/allan.h"\n' >>"$T/tree/formats/chantab.h"
check_fails "formats including analyze fails" 1 \
	'formats/chantab.h: includes "../analyze/allan.h": formats \(layer 1\) may not include analyze \(layer 3\)' layers

copy
printf '#include "../sim/synth.h"\n' >>"$T/tree/acquire/import.h"
check_fails "acquire including its peer sim fails" 1 \
	'acquire/import.h: includes "../sim/synth.h": acquire \(layer 3\) may not include sim \(layer 3\)' layers

copy
printf '#include "../tests/test.h"\n' >>"$T/tree/model/imumodel.c"
check_fails "an include of a folder in no layer fails" 1 'model/imumodel.c: includes "../tests/test.h", which is in no layer' layers

copy
printf '#include "allan.h"\n' >"$T/tree/analyze/circa.h"
printf '#include "circa.h"\n' >>"$T/tree/analyze/allan.c"
printf '#include "circb.h"\n' >"$T/tree/analyze/circa.c"
printf '#include "circa.h"\n' >"$T/tree/analyze/circb.h"
check_fails "files including each other around a circle fail" 1 'include circle between files' layers

copy
printf '#include "../analyze/allan.h"\n' >>"$T/tree/cli/cli.h"
check "cli may include any layer below" layers

done_testing
