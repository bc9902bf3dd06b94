# SPDX-License-Identifier: GPL-3.0-or-later
"""refmodel.py - an independent numpy implementation of ditherlab's IMU model,
for tests and benchmarks.

It reads the IMU description file with configparser (not libinih) and
builds the 9-DOF matrices by the DIRECT derivation (M = [[M6 locked, C], [C^T, diag J]],
C column g = [0; J_g n_g]; K = sum T^T k_g T (1 + i eta) + diag k_d (1 + i/Q)),
not by the constrained-multibody route that model/imumodel.c takes.  Only
what the paper files use is supported: includes_gyros = yes, isolators
given by `axis`.

    refmodel.py frf IMU FMIN FMAX STEP      CSV like `ditherlab model frf`
    refmodel.py objective IMU               Eq. 28 F and the dither resonances
    refmodel.py bench-frf IMU N             seconds for N sweeps of 1601 lines
    refmodel.py bench-objective IMU N       seconds for N objective evaluations
    refmodel.py fit-cost IMU ODS.h5[,ODS2.h5..] [NAME=VALUE ...]
                                            the model fit's cost (variable
                                            projection, model/modelfit.h) at
                                            the parameters given
    refmodel.py bench-fit-cost IMU ODS.h5[,..] N NAME=VALUE ...
                                            seconds per fit-cost evaluation
    refmodel.py coupled IMU TORQUES.json    the coupled component of every
                                            accelerometer channel, JSON

Trim masses ([trim NAME] sections, installed mass_g) are point masses on
the block, added here as T^T m T at the centroid of the [imu] section
(ditherlab instead moves the centroid and uses the parallel-axis theorem).
"""
import json
import configparser
import sys
import time

import numpy as np
import scipy.linalg as sla

UNITS = {"mm": 1e-3, "m": 1.0, "kg_mm2": 1e-6, "kg_m2": 1.0,
         "N_per_mm": 1e3, "N_per_m": 1.0, "kg": 1.0, "g": 1e-3}


def nums(s):
    return [float(x) for x in s.split(",")]


def get(sec, base, default=None):
    for unit, f in UNITS.items():
        k = base + "_" + unit
        if k in sec:
            v = nums(sec[k])
            return [x * f for x in v] if len(v) > 1 else v[0] * f
    return default


def skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


class Imu:
    def __init__(self, path):
        cp = configparser.ConfigParser(inline_comment_prefixes=(";",), comment_prefixes=(";", "#"))
        cp.optionxform = str
        cp.read(path)
        imu = cp["imu"]
        self.m = get(imu, "mass")
        self.c = np.array(get(imu, "centroid", [0, 0, 0]))
        self.IG = np.array(get(imu, "inertia")).reshape(3, 3)
        assert imu.get("includes_gyros", "yes") == "yes"
        self.paper = imu.get("damping", "per-element") == "paper"
        idef = cp["isolators"] if "isolators" in cp else {}
        gdef = cp["gyros"] if "gyros" in cp else {}

        def pick(sec, dflt, base):
            v = get(sec, base)
            return v if v is not None else get(dflt, base)

        self.iso = []
        self.gyro = []
        self.acc = []
        self.acc_names = []
        self.trim = []
        for name in cp.sections():
            sec = cp[name]
            if name.startswith("isolator "):
                ax = np.array(nums(sec.get("axis", idef.get("axis"))))
                self.iso.append(dict(
                    pos=np.array(get(sec, "position")), axis=ax / np.linalg.norm(ax),
                    ka=pick(sec, idef, "k_axial"), kr=pick(sec, idef, "k_radial"),
                    eta=float(sec.get("loss_factor", idef.get("loss_factor", "0")))))
            elif name.startswith("gyro "):
                ax = np.array(nums(sec["axis"]))
                J = pick(sec, gdef, "inertia")
                kd = J * (2 * np.pi * float(sec["dither_Hz"])) ** 2
                self.gyro.append(dict(pos=np.array(get(sec, "position")),
                                      n=ax / np.linalg.norm(ax), J=J, kd=kd,
                                      Q=float(sec.get("Q", gdef.get("Q")))))
            elif name.startswith("accel "):
                for a in sec.get("axes", "xyz").strip():
                    e = np.zeros(3)
                    e["xyz".index(a)] = 1
                    self.acc.append((np.array(get(sec, "position")), e))
                    self.acc_names.append(name.split(" ", 1)[1] + a)
            elif name.startswith("trim "):
                self.trim.append((np.array(get(sec, "position")), get(sec, "mass", 0.0)))
        self.build()

    def k6(self, positions=None):
        """Isolator stiffness at c, real and complex."""
        K = np.zeros((6, 6))
        Kc = np.zeros((6, 6), complex)
        for j, o in enumerate(self.iso):
            p = o["pos"] if positions is None else positions[j]
            r = p - self.c
            T = np.hstack([np.eye(3), -skew(r)])
            a = o["axis"]
            kg = o["kr"] * np.eye(3) + (o["ka"] - o["kr"]) * np.outer(a, a)
            Kj = T.T @ kg @ T
            K += Kj
            Kc += Kj * (1 + 1j * o["eta"])
        return K, Kc

    def build(self, positions=None):
        ng = len(self.gyro)
        n = 6 + ng
        M = np.zeros((n, n))
        M[:3, :3] = self.m * np.eye(3)
        M[3:6, 3:6] = self.IG
        for p, mt in self.trim:
            T = np.hstack([np.eye(3), -skew(p - self.c)])
            M[:6, :6] += mt * T.T @ T
        for g, gy in enumerate(self.gyro):
            M[3:6, 6 + g] = M[6 + g, 3:6] = gy["J"] * gy["n"]
            M[6 + g, 6 + g] = gy["J"]
        K6, K6c = self.k6(positions)
        K = np.zeros((n, n))
        Kc = np.zeros((n, n), complex)
        K[:6, :6] = K6
        Kc[:6, :6] = K6c
        for g, gy in enumerate(self.gyro):
            K[6 + g, 6 + g] = gy["kd"]
            Kc[6 + g, 6 + g] = gy["kd"] * (1 + 1j / gy["Q"])
        if self.paper:
            Kc = K * (1 + 0.2j)
        self.M, self.K, self.Kc, self.n, self.ng = M, K, Kc, n, ng

    def point_row(self, p, a):
        r = np.zeros(self.n)
        d = p - self.c
        r[:3] = a
        r[3:6] = -a @ skew(d)
        return r

    def rows(self):
        """Table 2 rows per excitation, then accelerometer rows."""
        out = []
        for g, gy in enumerate(self.gyro):
            R = []
            for a in np.eye(3):
                R.append(self.point_row(gy["pos"], a))
            for a in np.eye(3):
                r = np.zeros(self.n)
                r[3:6] = a
                r[6 + g] = a @ gy["n"]
                R.append(r)
            for p, a in self.acc:
                R.append(self.point_row(p, a))
            out.append(np.array(R))
        return out

    def response(self, w):
        """q for unit dither torques: n x ng."""
        F = np.zeros((self.n, self.ng), complex)
        for g in range(self.ng):
            F[6 + g, g] = 1
        return np.linalg.solve(self.Kc - w * w * self.M, F)

    def frf(self, freqs):
        rows = self.rows()
        na = len(self.acc)
        out = np.zeros((len(freqs), self.ng, 6 + na), complex)
        for l, f in enumerate(freqs):
            w = 2 * np.pi * f
            X = self.response(w)
            for g in range(self.ng):
                v = rows[g] @ X[:, g]
                v[6:] *= -w * w
                out[l, g] = v
        return out

    def dither_freqs(self):
        lam, V = sla.eigh(self.K, self.M)
        ked = V * (self.M @ V)
        ked = ked / ked.sum(axis=0)
        f = np.sqrt(lam) / (2 * np.pi)
        res = []
        used = set()
        # largest KED share first, one mode per gyro
        pairs = sorted(((ked[6 + g, r], g, r) for g in range(self.ng)
                        for r in range(self.n)), reverse=True)
        got = {}
        for _, g, r in pairs:
            if g in got or r in used:
                continue
            got[g] = r
            used.add(r)
        for g in range(self.ng):
            res.append(f[got[g]])
        return np.array(res)

    def coupled(self, torque):
        """Per channel: the acceleration at the in-system resonance of the
        gyro whose axis is along the channel's (the paper's Table 8)."""
        fd = self.dither_freqs()
        out = {}
        for name, (p, e) in zip(self.acc_names, self.acc):
            g = int(np.argmax([abs(gy["n"] @ e) for gy in self.gyro]))
            w = 2 * np.pi * fd[g]
            q = self.response(w)[:, g]
            out[name] = (f"g{g + 1}", fd[g], -w * w * (self.point_row(p, e) @ q) * torque[g])
        return out

    def objective(self, beta1=1.0, beta2=1.0):
        fd = self.dither_freqs()
        F = 0.0
        for fk in fd:
            X = self.response(2 * np.pi * fk)
            for i, gi in enumerate(self.gyro):
                q = X[:, i]
                num = 0.0
                for a in np.eye(3):
                    num += beta1 * abs(self.point_row(gi["pos"], a) @ q)
                for j, gj in enumerate(self.gyro):
                    if j != i:
                        num += beta2 * abs(gj["n"] @ q[3:6])
                F += num / abs(gi["n"] @ q[3:6] + q[6 + i])
        return F, fd


def read_ods(path, imu):
    """An ODS file (formats/ods-file.md) read with h5py: per IMU gyro (the
    ODS gyro on its axis) the frequency found, and the IMU channels'
    responses and coherences."""
    import h5py
    with h5py.File(path, "r") as f:
        G = f["gyros"][()]
        L = f["lines"][()]
    out = []
    for gy in imu.gyro:
        ax = "xyz"[int(np.argmax(np.abs(gy["n"])))]
        k = [i for i in range(len(G)) if G["axis"][i].decode() == ax][0]
        sel = L["gyro"] == k
        names = [c.decode() for c in L["channel"][sel]]
        A = (L["resp_re"] + 1j * L["resp_im"])[sel]
        coh = L["coherence"][sel]
        idx, y, w = [], [], []
        for c, nm in enumerate(imu.acc_names):
            if nm in names:
                j = names.index(nm)
                idx.append(c)
                y.append(A[j])
                w.append(coh[j])
        out.append((float(G["f_Hz"][k]), np.array(idx), np.array(y), np.array(w)))
    return out


class FitCost:
    """The model fit's objective, written from its definition: the model
    with the free parameters set, per measurement and gyro the weighted
    least-squares torque and the squared residual relative to the
    measured shape's weighted norm, summed."""

    def __init__(self, path, meas):
        self.imu = Imu(path)
        self.meas = meas
        self.IG0 = self.imu.IG.copy()
        self.c0 = self.imu.c.copy()
        self.iso0 = [(o["ka"], o["kr"]) for o in self.imu.iso]
        self.gy0 = [(g["J"], g["kd"]) for g in self.imu.gyro]

    def set(self, params):
        imu = self.imu
        imu.IG = self.IG0.copy()
        imu.c = self.c0.copy()
        for o, (ka, kr) in zip(imu.iso, self.iso0):
            o["ka"], o["kr"] = ka, kr
        for g, (J, kd) in zip(imu.gyro, self.gy0):
            g["J"], g["kd"] = J, kd
        for name, v in params:
            if name in ("pxy", "pxz", "pyz"):
                i, j = {"pxy": (0, 1), "pxz": (0, 2), "pyz": (1, 2)}[name]
                imu.IG[i, j] = imu.IG[j, i] = -v * 1e-6
            elif name in ("cx", "cy", "cz"):
                imu.c["xyz".index(name[1])] = v * 1e-3
            elif name == "kiso":
                for o in imu.iso:
                    o["ka"] *= v
                    o["kr"] *= v
            elif name[0] == "J":  # the flexure held
                imu.gyro[int(name[1:]) - 1]["J"] = v * 1e-6
            elif name[0] == "f":
                g = imu.gyro[int(name[1:]) - 1]
                g["kd"] = g["J"] * (2 * np.pi * v) ** 2
            else:
                raise SystemExit("unknown parameter " + name)
        imu.build()

    def cost(self, params):
        self.set(params)
        imu = self.imu
        A = np.array([imu.point_row(p, a) for p, a in imu.acc])
        total = 0.0
        # a cavity or flexure free: the resonances must meet the
        # frequencies measured, in half-power half-widths f / 2Q
        fd = imu.dither_freqs() if any(n[0] in "Jf" for n, _ in params) else None
        for meas in self.meas:
            for g, (f, idx, y, w) in enumerate(meas):
                if fd is not None:
                    total += ((fd[g] - f) * 2 * imu.gyro[g]["Q"] / f) ** 2
                wv = 2 * np.pi * f
                F = np.zeros(imu.n, complex)
                F[6 + g] = 1
                q = np.linalg.solve(imu.Kc - wv * wv * imu.M, F)
                a = -wv * wv * (A[idx] @ q)
                T = np.sum(w * np.conj(a) * y) / np.sum(w * np.abs(a) ** 2)
                total += np.sum(w * np.abs(y - a * T) ** 2) / np.sum(w * np.abs(y) ** 2)
        return total


def parse_params(args):
    return [(a.split("=")[0], float(a.split("=")[1])) for a in args]


def main():
    cmd, path = sys.argv[1], sys.argv[2]
    imu = Imu(path)
    if cmd in ("fit-cost", "bench-fit-cost"):
        fc = FitCost(path, [read_ods(p, imu) for p in sys.argv[3].split(",")])
        if cmd == "fit-cost":
            print(f"{fc.cost(parse_params(sys.argv[4:])):.12g}")
            return
        reps = int(sys.argv[4])
        params = parse_params(sys.argv[5:])
        rng = np.random.default_rng(1)
        t = time.perf_counter()
        for _ in range(reps):
            fc.cost([(n, v * (1 + 0.01 * rng.standard_normal())) for n, v in params])
        print(f"{(time.perf_counter() - t) / reps:.9f}")
    elif cmd == "frf":
        fmin, fmax, step = map(float, sys.argv[3:6])
        n = int(np.floor((fmax - fmin) / step + 1e-9)) + 1
        freqs = fmin + step * np.arange(n)
        H = imu.frf(freqs)
        with np.errstate(divide="ignore"):
            db = np.where(np.abs(H) > 0, 20 * np.log10(np.abs(H)), -400.0)
        ph = np.angle(H, deg=True)
        for l in range(n):
            vals = [f"{freqs[l]:.6g}"]
            for g in range(imu.ng):
                for r in range(H.shape[2]):
                    vals.append(f"{db[l, g, r]:.6f}")
                    vals.append(f"{ph[l, g, r]:.4f}")
            print(",".join(vals))
    elif cmd == "objective":
        F, fd = imu.objective()
        print(f"{F:.12g}", " ".join(f"{x:.9f}" for x in fd))
    elif cmd == "bench-frf":
        reps = int(sys.argv[3])
        freqs = np.arange(1601) * 0.5
        t = time.perf_counter()
        for _ in range(reps):
            imu.frf(freqs)
        print(f"{(time.perf_counter() - t) / reps:.6f}")
    elif cmd == "bench-objective":
        reps = int(sys.argv[3])
        t = time.perf_counter()
        for _ in range(reps):
            imu.build()
            imu.objective()
        print(f"{(time.perf_counter() - t) / reps:.9f}")
    elif cmd == "coupled":
        recs = json.load(open(sys.argv[3]))
        if isinstance(recs, dict):
            recs = recs["torques"]
        T = {r["gyro"]: complex(*r["torque_Nm"]) for r in recs}
        res = imu.coupled([T[f"g{g + 1}"] for g in range(imu.ng)])
        print(json.dumps({k: {"gyro": g, "f_Hz": f, "acc": [a.real, a.imag]}
                          for k, (g, f, a) in res.items()}))
    else:
        sys.exit("unknown command " + cmd)


if __name__ == "__main__":
    main()
