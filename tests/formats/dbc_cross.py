# SPDX-License-Identifier: GPL-3.0-or-later
"""dbc_cross.py DITHERLAB SRC TMP - cross-checks ditherlab's DBC reader
against canmatrix (python3-canmatrix, an independent DBC reader):
1. formats/ditherlab.dbc: the same messages, IDs, sizes, FD flags,
   signals, bit positions, lengths, byte orders, signedness, scalings,
   ranges and units as `ditherlab acquire --dump-dbc` prints;
2. bits: a generated DBC with Intel and Motorola signals of every length
   at shifting positions in classic and 64-byte FD messages; canmatrix
   encodes random values into frames and decodes them again; `ditherlab
   acquire --decode` must read the same values from the same bytes."""
import random
import re
import subprocess
import sys
import canmatrix.formats

dl, src, tmp = sys.argv[1:4]
bad = []


def dump(dbc):
    out = subprocess.run([dl, "acquire", "--dbc", dbc, "--dump-dbc"], check=True,
                         capture_output=True, text=True).stdout
    msgs, cur = {}, None
    for line in out.splitlines():
        kv = dict(re.findall(r'(\w+)=("[^"]*"|\S+)', line))
        if line.startswith("message"):
            cur = msgs[line.split()[1]] = {"kv": kv, "sig": {}}
        else:
            cur["sig"][line.split()[1]] = kv
    return msgs


ours = dump(src + "/formats/ditherlab.dbc")
db = canmatrix.formats.loadp_flat(src + "/formats/ditherlab.dbc")
if sorted(ours) != sorted(f.name for f in db.frames):
    bad.append("message names differ")
for f in db.frames:
    m = ours.get(f.name)
    if not m:
        continue
    kv = m["kv"]
    if (int(kv["id"], 16), kv["extended"], kv["fd"], int(kv["size"])) != \
            (f.arbitration_id.id, str(int(f.arbitration_id.extended)), str(int(f.is_fd)), f.size):
        bad.append("message %s: %s vs canmatrix %x %s %s %s" % (f.name, kv, f.arbitration_id.id,
                   f.arbitration_id.extended, f.is_fd, f.size))
    if sorted(m["sig"]) != sorted(s.name for s in f.signals):
        bad.append("signals of %s differ" % f.name)
    for s in f.signals:
        o = m["sig"].get(s.name)
        if not o:
            continue
        want = (s.get_startbit(bit_numbering=1, start_little=True) if not s.is_little_endian else s.start_bit,
                s.size, "intel" if s.is_little_endian else "motorola", int(s.is_signed),
                float(s.factor), float(s.offset), float(s.min), float(s.max), s.unit)
        got = (int(o["start"]), int(o["length"]), o["order"], int(o["signed"]),
               float(o["factor"]), float(o["offset"]), float(o["min"]), float(o["max"]),
               o["unit"].strip('"'))
        if want != got:
            bad.append("signal %s: ours %s, canmatrix %s" % (s.name, got, want))
nsig = sum(len(m["sig"]) for m in ours.values())

# 2. bit positions, both byte orders
rnd = random.Random(5)
lines = ['VERSION ""', "", "BU_: X", ""]
for mi, (size, fd) in enumerate([(8, False), (8, False), (64, True), (64, True), (32, True)]):
    lines.append("BO_ %d M%d: %d X" % (0x200 + mi, mi, size))
    bit, k, used = rnd.randrange(0, 5), 0, set()
    while True:
        ln = rnd.choice([1, 3, 7, 8, 12, 16, 20, 24, 31, 32])
        if bit + ln > 8 * size:
            break
        motorola = rnd.random() < 0.5
        signed = rnd.random() < 0.5 and ln > 1
        # payload bits (Intel numbering) of each order: the two numberings
        # can make signals overlap, which a DBC reader must refuse, so the
        # other order is tried, then the next position
        net = {8 * (b // 8) + 7 - b % 8 for b in range(bit, bit + ln)}
        lsb = set(range(bit, bit + ln))
        if (net if motorola else lsb) & used:
            motorola = not motorola
        if (net if motorola else lsb) & used:
            bit += 1
            continue
        used |= net if motorola else lsb
        if motorola:        # bits bit..bit+ln-1 in network order, MSB first
            start = 8 * (bit // 8) + 7 - bit % 8
            order = 0
        else:               # Intel: LSB at bit (little-endian numbering)
            start, order = bit, 1
        lines.append(' SG_ S%d_%d : %d|%d@%d%s (1,0) [0|0] "" X' % (mi, k, start, ln, order,
                     "-" if signed else "+"))
        k += 1
        bit += ln + rnd.randrange(0, 3)
    lines.append("")
lines.append('BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","r","r","r","r","r","r","r","r","r","r","r","r","StandardCAN_FD","ExtendedCAN_FD";')
lines.append('BA_DEF_DEF_ "VFrameFormat" "StandardCAN";')
for mi in (2, 3, 4):
    lines.append('BA_ "VFrameFormat" BO_ %d 14;' % (0x200 + mi))
open(tmp + "/bits.dbc", "w").write("\n".join(lines) + "\n")
db2 = canmatrix.formats.loadp_flat(tmp + "/bits.dbc")
log, expect = [], []
for n in range(300):
    f = rnd.choice(db2.frames)
    vals = {}
    for s in f.signals:
        lo, hi = (-(1 << (s.size - 1)), (1 << (s.size - 1)) - 1) if s.is_signed else (0, (1 << s.size) - 1)
        vals[s.name] = rnd.randint(lo, hi)
    # canmatrix's bytes are compared decode against decode
    data = f.encode(vals)
    line = "(1.%06d) can0 %03X#%s%s" % (n, f.arbitration_id.id, "#1" if f.is_fd else "", bytes(data).hex().upper())
    log.append(line)
    dec = {k: float(v.raw_value if hasattr(v, "raw_value") else v) for k, v in f.decode(bytes(data)).items()}
    expect.append((f.name, dec))
open(tmp + "/bits.log", "w").write("\n".join(log) + "\n")
out = subprocess.run([dl, "acquire", "--dbc", tmp + "/bits.dbc", "--decode", tmp + "/bits.log"],
                     check=True, capture_output=True, text=True).stdout.splitlines()
if len(out) != len(expect):
    bad.append("decoded %d frames, want %d" % (len(out), len(expect)))
nval = 0
for line, (name, dec) in zip(out, expect):
    parts = line.split()
    got = {k: float(v) for k, v in (p.split("=") for p in parts[2:])}
    if parts[1] != name or got != dec:
        diff = {k: (got.get(k), v) for k, v in dec.items() if got.get(k) != v}
        bad.append("line %s %s: ours vs canmatrix %s" % (parts[0], name, list(diff.items())[:3]))
        if len(bad) > 10:
            break
    nval += len(dec)
for b in bad:
    print("dbc_cross:", b)
print("dbc_cross: %d signals of ditherlab.dbc and %d decoded values (%d frames) agree" % (nsig, nval, len(out)))
sys.exit(1 if bad or nval < 1000 else 0)
