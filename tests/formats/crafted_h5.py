#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""crafted_h5.py - hostile copies of a good run file and a good spectrum
file, made with h5py, for tests/formats/t130-crafted-h5.sh.

    crafted_h5.py GOOD_RUN.h5 GOOD_SPEC.h5 OUTDIR

Writes OUTDIR/<case>.h5 and prints one manifest line per case:

    <case> <run|spec> <good|bad> <object>

`object` is what the error message must name (an attribute or dataset
name, or "-" where only the file can be named: a truncated file).  A
"good" case is unusual but valid (variable-length or space-padded strings,
a 100 kB command line) and every command must accept it.

The cases: every scalar attribute the readers use written as an array;
attributes of the wrong type class; datasets of the wrong rank and of the
wrong type class; extents far beyond what the file stores (2^40 rows of
/rlg/second_index, 1e8 events, 1e9 spectrum lines); files cut short.
"""
import os
import shutil
import sys

import h5py
import numpy as np

good_run, good_spec, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
cases = []


def case(name, kind, verdict, obj, change):
    """A copy of the good file of `kind`, changed by change(f)."""
    path = os.path.join(out, name + ".h5")
    shutil.copyfile(good_run if kind == "run" else good_spec, path)
    with h5py.File(path, "r+") as f:
        change(f)
    cases.append((name, kind, verdict, obj))


def as_array(loc, name, n=1000):
    """Attribute `name` of loc rewritten as an n-element array of its own
    type (what overflowed a scalar buffer)."""
    def change(f):
        a = f[loc].attrs
        v = a[name]
        tid = a.get_id(name).get_type()
        del a[name]
        m = max(2, min(n, 32000 // tid.get_size()))  # an object header holds 64 kB
        space = h5py.h5s.create_simple((m,))
        att = h5py.h5a.create(f[loc].id, name.encode(), tid, space)
        if tid.get_class() == h5py.h5t.STRING:
            size = tid.get_size()
            buf = np.array([np.bytes_(v)] * m, dtype="S%d" % size)
        else:
            buf = np.array([v] * m, dtype=tid.dtype)
        att.write(buf)
    return change


def set_attr(loc, name, value, dtype=None):
    def change(f):
        a = f[loc].attrs
        del a[name]
        if dtype is None:
            a[name] = value
        else:
            a.create(name, value, dtype=dtype)
    return change


def replace(path, data=None, shape=None, dtype=None, maxshape=None,
            chunks=None):
    """Dataset `path` replaced by new data, or by an unwritten chunked
    dataset of a (huge) shape that reads as fill values."""
    def change(f):
        old = f[path]
        dt = dtype if dtype is not None else old.dtype
        del f[path]
        if data is not None:
            f.create_dataset(path, data=data(old) if callable(data) else data)
        else:
            f.create_dataset(path, shape=shape, dtype=dt, maxshape=maxshape,
                             chunks=chunks, compression="gzip")
    return change


def keep(f):
    pass


# ---- run files: attributes the readers use, written as arrays ----
run_attrs = {
    "/": ["format", "format_version", "ditherlab_version"],
    "/accel": ["sample_rate_Hz"],
    "/rlg": ["rate_Hz"],
    "/run": ["imu_serial", "label", "operator", "test_number", "location",
             "description", "temperature_C", "start_time_unix_ns",
             "start_time_utc"],
    "/provenance": ["command_line", "source_file", "source_kind",
                    "source_sha256"],
}
with h5py.File(good_run, "r") as g:
    for loc, names in run_attrs.items():
        for name in names:
            if name in g[loc].attrs:
                case("run-array-%s-%s" % (loc.strip("/") or "root", name),
                     "run", "bad", name, as_array(loc, name))

# ---- run files: attributes of the wrong type class ----
case("run-str-format_version", "run", "bad", "format_version",
     set_attr("/", "format_version", np.bytes_("1")))
case("run-str-sample_rate", "run", "bad", "sample_rate_Hz",
     set_attr("/accel", "sample_rate_Hz", np.bytes_("2048")))
case("run-num-imu_serial", "run", "bad", "imu_serial",
     set_attr("/run", "imu_serial", 42.0))
case("run-num-format", "run", "bad", "format", set_attr("/", "format", 7))
case("run-rate-huge", "run", "bad", "sample_rate_Hz",
     set_attr("/accel", "sample_rate_Hz", 1e12))
case("run-compound-start_ns", "run", "bad", "start_time_unix_ns",
     set_attr("/run", "start_time_unix_ns",
              np.zeros((), dtype=[("a", "<i8"), ("b", "<f8")])))

# ---- run files: strings that are unusual but valid ----
def vlen_strings(f):
    for loc, names in run_attrs.items():
        for name in names:
            a = f[loc].attrs
            if name in a and isinstance(a[name], bytes):
                v = a[name].decode()
                del a[name]
                a[name] = v               # h5py: variable-length UTF-8
case("run-vlen-strings", "run", "good", "-", vlen_strings)


def spacepad(f):
    a = f["/run"].attrs
    v = a["label"]
    del a["label"]
    t = h5py.h5t.C_S1.copy()
    t.set_size(64)
    t.set_strpad(h5py.h5t.STR_SPACEPAD)
    att = h5py.h5a.create(f["/run"].id, b"label", t, h5py.h5s.create(h5py.h5s.SCALAR))
    att.write(np.array(v.ljust(64), dtype="S64"))
case("run-spacepad-label", "run", "good", "-", spacepad)
case("run-long-command_line", "run", "good", "-",
     set_attr("/provenance", "command_line", np.bytes_("x" * 100000)))

# ---- run files: datasets of the wrong rank ----
case("run-rank-status", "run", "bad", "/quality/status",
     replace("quality/status", data=lambda d: np.array([[d[()]] * 2] * 2)))
case("run-rank-conversion", "run", "bad", "/accel/conversion",
     replace("accel/conversion", data=lambda d: np.tile(d[...], (24, 1))))
case("run-rank-offset", "run", "bad", "/accel/offset",
     replace("accel/offset", data=lambda d: np.tile(d[...], (3, 1))))
# 1-D tables made 2-D (each row repeated across a second axis)
for path in ("accel/channels", "quality/gaps", "rlg/gyros", "events",
             "quality/frame_counts", "quality/completeness", "rlg/second_index"):
    case("run-rank-" + path.split("/")[-1], "run", "bad", "/" + path,
         replace(path, data=lambda d: np.stack([d[...]] * 2, axis=1)))
case("run-rank-rlg_counts", "run", "bad", "/rlg/counts",
     replace("rlg/counts", data=lambda d: d[...].ravel()))
case("run-rank-rlg_valid", "run", "bad", "/rlg/valid",
     replace("rlg/valid", data=lambda d: d[...].ravel()))
case("run-rank-counts", "run", "bad", "/accel/counts",
     replace("accel/counts", data=lambda d: d[:100].reshape(100, 24, 1)))
case("run-cols-counts", "run", "bad", "/accel/counts",
     replace("accel/counts", data=lambda d: d[:, :12]))

# ---- run files: datasets of the wrong type class ----
case("run-type-counts", "run", "bad", "/accel/counts",
     replace("accel/counts", data=lambda d: d[...].astype(np.float32)))
case("run-type-channels", "run", "bad", "/accel/channels",
     replace("accel/channels", data=np.arange(24, dtype=np.int32)))
case("run-type-conversion", "run", "bad", "/accel/conversion",
     replace("accel/conversion", data=np.array([b"x"] * 24)))
case("run-type-second_index", "run", "bad", "/rlg/second_index",
     replace("rlg/second_index", data=lambda d: d[...].astype(np.float64)))
case("run-type-gaps", "run", "bad", "/quality/gaps",
     replace("quality/gaps", data=np.zeros(5, dtype=np.float64)))
case("run-type-status", "run", "bad", "/quality/status",
     replace("quality/status", data=np.int64(1)))

# ---- run files: extents the file does not hold ----
with h5py.File(good_run, "r") as g:
    ng = g["rlg/counts"].shape[1]
big = 2 ** 40


def huge_rlg(f):
    for p, shape, dt in (("rlg/second_index", (big,), np.int64),
                         ("rlg/counts", (big, ng), np.int32),
                         ("rlg/valid", (big, ng), np.uint8)):
        del f[p]
        f.create_dataset(p, shape=shape, dtype=dt, maxshape=(None,) + shape[1:],
                         chunks=(4096,) + shape[1:])
case("run-huge-second_index", "run", "bad", "/rlg/second_index", huge_rlg)
case("run-huge-second_index-alone", "run", "bad", "/rlg/second_index",
     replace("rlg/second_index", shape=(big,), maxshape=(None,), chunks=(4096,)))
case("run-huge-events", "run", "bad", "/events",
     replace("events", shape=(10 ** 8,), maxshape=(None,), chunks=(4096,)))
case("run-huge-gaps", "run", "bad", "/quality/gaps",
     replace("quality/gaps", shape=(10 ** 9,), maxshape=(None,), chunks=(4096,)))
case("run-huge-counts", "run", "bad", "/accel/counts",
     replace("accel/counts", shape=(big, 24), maxshape=(None, 24), chunks=(2048, 24)))
case("run-huge-channels", "run", "bad", "/accel/channels",
     replace("accel/channels", shape=(10 ** 6,), maxshape=(None,), chunks=(64,)))

# ---- spectrum files ----
spec_attrs = {
    "/": ["format", "format_version", "run_label", "imu_serial"],
    "/provenance": ["ditherlab_version", "created_utc", "command_line",
                    "source_file", "source_sha256"],
    "/spectrum": ["sample_rate_Hz", "resolution_Hz", "window", "averaging",
                  "segment_length", "unit"],
}
for loc, names in spec_attrs.items():
    for name in names:
        case("spec-array-%s-%s" % (loc.strip("/") or "root", name), "spec",
             "bad", name, as_array(loc, name))
case("spec-str-segment_length", "spec", "bad", "/spectrum",
     set_attr("/spectrum", "segment_length", np.bytes_("4096")))
case("spec-huge-frequency", "spec", "bad", "/spectrum/frequency_Hz",
     replace("spectrum/frequency_Hz", shape=(10 ** 9,), dtype=np.float64,
             maxshape=(None,), chunks=(65536,)))
case("spec-rank-frequency", "spec", "bad", "frequency_Hz",
     replace("spectrum/frequency_Hz", data=lambda d: np.stack([d[...]] * 2)))
case("spec-rank-peak", "spec", "bad", "peak",
     replace("spectrum/peak", data=lambda d: d[...].ravel()))
case("spec-type-psd", "spec", "bad", "psd",
     replace("spectrum/psd", data=lambda d: d[...].astype(np.int32)))
case("spec-rank-channels", "spec", "bad", "channels",
     replace("channels", data=lambda d: np.stack([d[...]] * 2, axis=1)))
case("spec-huge-channels", "spec", "bad", "channels",
     replace("channels", shape=(2 ** 40,), maxshape=(None,), chunks=(64,)))
case("spec-type-gyros", "spec", "bad", "gyros",
     replace("gyros", data=np.zeros(3, dtype=np.float64)))

# ---- files cut short ----
for kind, src in (("run", good_run), ("spec", good_spec)):
    size = os.path.getsize(src)
    for frac in (0.01, 0.1, 0.5, 0.9, 0.999):
        name = "%s-cut-%g" % (kind, frac)
        with open(src, "rb") as i, open(os.path.join(out, name + ".h5"), "wb") as o:
            o.write(i.read(int(size * frac)))
        cases.append((name, kind, "bad", "-"))

for c in cases:
    print(*c)
