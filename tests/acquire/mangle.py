# SPDX-License-Identifier: GPL-3.0-or-later
"""mangle.py IN.log OUT.log EXPECT.json - damages a clean candump log of
the default protocol in known ways (drops, duplicates, reordering, a late
frame, garbage, a DROPCOUNT line, unknown IDs, an error frame, a wrong
payload length) and writes what an importer must report: the gaps, the
frame counts by cause and the line numbers of the malformed lines.  Run
with a 1024-sample reorder window."""
import json
import sys

lines = open(sys.argv[1]).read().splitlines()


def key(line):
    ts, iface, frame = line.split()
    cid, data = frame.split("#", 1)
    data = data.lstrip("#")[1:] if "##" in frame else data
    idx = int.from_bytes(bytes.fromhex(data[:8]), "little")
    return int(cid, 16), idx


pos = {key(l): i for i, l in enumerate(lines)}
n_frames = len(lines)
drop = [(0x101, 600), (0x101, 606), (0x101, 612), (0x104, 0), (0x107, 6138),
        (0x80, 1)]
gaps = [[2, 600, 18], [5, 0, 6], [8, 6138, 6], [7, 1800, 6], [1000, 1, 1]]
out = list(lines)
mark = {}
for k in drop:
    out[pos[k]] = None
# reorder within the window: swap two point-4 frames, move one forward
a, b = pos[(0x103, 300)], pos[(0x103, 306)]
out[a], out[b] = out[b], out[a]
moved = out[pos[(0x105, 900)]]
out[pos[(0x105, 900)]] = None
late = out[pos[(0x106, 1800)]]
out[pos[(0x106, 1800)]] = None
res = []
for i, l in enumerate(out):
    if i == pos[(0x105, 900)] + 200:
        res.append(moved)
    if l is None:
        continue
    res.append(l)
    if i == pos[(0x102, 1200)]:
        res.append(l)                                    # duplicate
    if i == pos[(0x82, 0)]:
        res.append(l)                                    # RLG duplicate
    if i == 5000:
        res.append("hello world")                        # garbage
        res.append(l[:70])                               # truncated line
        ts = l.split()[0]
        res.append(ts + " can0 100##1" + "00" * 48)      # 48 bytes, DBC: 64
        res.append("DROPCOUNT: dropped 5 CAN frames on 'can0' socket (total drops 5)")
        res.append(ts + " can0 7FF#0011")                # unknown ID
        res.append(ts + " can0 20000080#0000000000000000")  # error frame
res.append(lines[pos[(0x102, 60)]])                      # very late duplicate
res.append(late)                                         # late: its rows are a gap now
bad_lines = [i + 1 for i, l in enumerate(res)
             if l == "hello world" or len(l) == 70 or "##1" + "00" * 48 in l]
open(sys.argv[2], "w").write("\n".join(res) + "\n")
expect = {
    "gaps": sorted(gaps),
    "frames": {"stored": n_frames - len(drop) - 1, "duplicate": 3, "late": 1,
               "unknown_id": 1, "malformed": 3, "error_frame": 1, "dropped": 5},
    "malformed_lines": bad_lines,
}
json.dump(expect, open(sys.argv[3], "w"))
