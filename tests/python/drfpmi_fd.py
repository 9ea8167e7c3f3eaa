"""An independent frequency-domain model of the DRFPMI of
boxes/interferometers.xml, written at the level of beams for the tests.

Every port's leaving field is a linear function of the fields entering its
component; the network at one frequency is one linear system. The static
fields are solved at each line the two modulators make; a mirror's motion
x(t) = 2·cos(Ωt) makes signal sidebands at each line ± Ω, solved the same
way with every space's delay at its own frequency, and beaten with the
static lines to give each photodiode's response at Ω.

Conventions are the engine's (docs/optics.md): fields in √W in the laser's
frame; a space delays by e^{−2πi·f·L/c}, f the offset from the laser's
frequency (the carrier's macroscopic phase a whole number of turns); a
surface moved by x reflects with e^{−i·k·lever·(x + offset)},
k = 2π(ν0 + f)/c; I + iQ = 2·Σ E_j·conj(E_k)·e^{−i·phase} over the pairs
with f_j − f_k = f_demod; a force is Σ ±P/c of the light arriving at and
leaving each face, times cos of the angle of incidence.
"""

import numpy as np
from scipy.special import jv

C = 299792458.0
NU0 = C / 1.064e-6


def params(**over):
    p = dict(
        power=1.0,
        L_arm=3994.5,
        l_prm=52.8,
        l_srm=SRM_DISTANCE,
        lx=4.89,
        ly=4.81,
        depth1=0.2,
        depth2=0.2,
        T_prm=0.03,
        T_srm=0.35,
        T_itm=0.014,
        T_etm=5e-6,
        loss=3e-5,
        darm_offset=1e-11,
        srm_tuning=SRM_TUNING,
    )
    p["f1"] = 242.5 * C / (2 * p["L_arm"])
    p.update(over)
    p.setdefault("f2", 5 * p["f1"])
    return p


SRM_DISTANCE = 51.1
SRM_TUNING = 1.064e-6 / 4


class Network:
    """Components by name, each with ports; joins between ports."""

    def __init__(self, p):
        self.p = p
        self.parts = {}  # name -> (kind, ports, data)
        self.partner = {}

    def add(self, name, kind, ports, **data):
        self.parts[name] = (kind, ports, data)

    def join(self, a, b):
        self.partner[a] = b
        self.partner[b] = a

    def ports(self):
        return [(n, q) for n, (_, ports, _) in self.parts.items() for q in ports]

    # (from, to, amplitude, lever) of each coupling at offset f, the motion's
    # lever 0 where the coupling does not move.
    def couplings(self, name, f):
        kind, ports, d = self.parts[name]
        k = 2 * np.pi * (NU0 + f) / C
        out = []
        if kind == "mirror":
            r, t = np.sqrt(1 - d["T"] - d["loss"]), np.sqrt(d["T"])
            x0 = d["offset"]
            out += [("front", "front", r * np.exp(-1j * k * 2 * x0), 2)]
            out += [("back", "back", -r * np.exp(1j * k * 2 * x0), -2)]
            out += [("front", "back", t, 0), ("back", "front", t, 0)]
        elif kind == "splitter":
            r, t = np.sqrt(1 - d["T"]), np.sqrt(d["T"])
            a = np.cos(np.pi / 4)
            x0 = d["offset"]
            for u, v in [("front1", "front2"), ("front2", "front1")]:
                out += [(u, v, r * np.exp(-1j * k * 2 * a * x0), 2 * a)]
            for u, v in [("back1", "back2"), ("back2", "back1")]:
                out += [(u, v, -r * np.exp(1j * k * 2 * a * x0), -2 * a)]
            for u, v in [("front1", "back1"), ("front2", "back2")]:
                out += [(u, v, t, 0), (v, u, t, 0)]
        elif kind == "space":
            z = np.exp(-2j * np.pi * f * d["L"] / C)
            out += [("a", "b", z, 0), ("b", "a", z, 0)]
        elif kind == "pd":
            out += [("in", "out", 1.0, 0), ("out", "in", 1.0, 0)]
        return out

    def solve(self, f, sources):
        """Leaving fields at offset f with `sources`: {(name, port): field}."""
        index = {q: i for i, q in enumerate(self.ports())}
        n = len(index)
        m = np.eye(n, dtype=complex)
        b = np.zeros(n, dtype=complex)
        for name in self.parts:
            for u, v, amp, _ in self.couplings(name, f):
                src = self.partner.get((name, u))
                if src is not None:
                    m[index[(name, v)], index[src]] -= amp
        for q, e in sources.items():
            b[index[q]] += e
        x = np.linalg.solve(m, b)
        return {q: x[i] for q, i in index.items()}

    def entering(self, fields, q):
        src = self.partner.get(q)
        return 0 if src is None else fields[src]


def build(p, arms=True):
    """The DRFPMI box's network: its components, offsets and joins; without
    `arms`, the dual-recycled Michelson of its vertex (the ITMs the
    Michelson's end mirrors, nothing beyond them)."""
    net = Network(p)
    add = net.add
    add("laser", "source", ["out"])
    add("refl45", "pd", ["in", "out"])
    add("refl9", "pd", ["in", "out"])
    add("prm", "mirror", ["front", "back"], T=p["T_prm"], loss=0, offset=p.get("offset_prm", 0))
    add("pop9", "pd", ["in", "out"])
    add("pop45", "pd", ["in", "out"])
    add("prc", "space", ["a", "b"], L=p["l_prm"])
    add("bs", "splitter", ["front1", "front2", "back1", "back2"], T=0.5,
        offset=p.get("offset_bs", 0))
    add("sx", "space", ["a", "b"], L=p["lx"])
    add("sy", "space", ["a", "b"], L=p["ly"])
    for arm in "xy":
        add("itm" + arm, "mirror", ["front", "back"], T=p["T_itm"], loss=p["loss"],
            offset=p.get("offset_itm" + arm, 0))
    add("src", "space", ["a", "b"], L=p["l_srm"])
    add("srm", "mirror", ["front", "back"], T=p["T_srm"], loss=0,
        offset=p["srm_tuning"] + p.get("offset_srm", 0))
    add("as", "pd", ["in", "out"])
    j = net.join
    j(("laser", "out"), ("refl45", "out"))
    j(("refl45", "in"), ("refl9", "out"))
    j(("refl9", "in"), ("prm", "back"))
    j(("prm", "front"), ("pop9", "in"))
    j(("pop9", "out"), ("pop45", "in"))
    j(("pop45", "out"), ("prc", "a"))
    j(("prc", "b"), ("bs", "front1"))
    j(("bs", "back1"), ("sx", "a"))
    j(("sx", "b"), ("itmx", "back"))
    j(("bs", "front2"), ("sy", "a"))
    j(("sy", "b"), ("itmy", "back"))
    j(("bs", "back2"), ("src", "a"))
    j(("src", "b"), ("srm", "front"))
    j(("srm", "back"), ("as", "in"))
    if not arms:
        return net
    for arm in "xy":
        add("arm" + arm, "space", ["a", "b"], L=p["L_arm"])
    add("etmx", "mirror", ["front", "back"], T=p["T_etm"], loss=p["loss"], offset=p["darm_offset"])
    add("etmy", "mirror", ["front", "back"], T=p["T_etm"], loss=p["loss"], offset=-p["darm_offset"])
    add("trx", "pd", ["in", "out"])
    add("try", "pd", ["in", "out"])
    j(("itmx", "front"), ("armx", "a"))
    j(("armx", "b"), ("etmx", "front"))
    j(("etmx", "back"), ("trx", "in"))
    j(("itmy", "front"), ("army", "a"))
    j(("army", "b"), ("etmy", "front"))
    j(("etmy", "back"), ("try", "in"))
    return net


def lines(p):
    """(offset, amplitude at the laser's port) of each line of the two
    modulators, to first order in each (the box's accuracy of 1e-4 keeps
    orders −1 … 1 at depth 0.2)."""
    out = []
    for m1 in (-1, 0, 1):
        for m2 in (-1, 0, 1):
            a = np.sqrt(p["power"]) * jv(m1, p["depth1"]) * jv(m2, p["depth2"])
            out.append((m1 * p["f1"] + m2 * p["f2"], a))
    return out


# Photodiodes and the frequency each demodulates at.
DEMOD = {"refl9": "f1", "refl45": "f2", "pop9": "f1", "pop45": "f2", "as": "f2"}
FORCES = {
    "prm": (["front"], ["back"], 1.0),
    "srm": (["front"], ["back"], 1.0),
    "bs": (["front1", "front2"], ["back1", "back2"], np.cos(np.pi / 4)),
    **{m: (["front"], ["back"], 1.0) for m in ["itmx", "itmy", "etmx", "etmy"]},
}


class Solution:
    def __init__(self, arms=True, **over):
        self.p = params(**over)
        self.net = build(self.p, arms)
        self.lines = lines(self.p)
        self.static = [
            self.net.solve(f, {("laser", "out"): a}) for f, a in self.lines
        ]

    def field(self, fields, pd):
        return self.net.entering(fields, (pd, "in"))

    def power(self, pd):
        return sum(abs(self.field(s, pd)) ** 2 for s in self.static)

    def beat(self, pd, phase_deg, u=None, l=None):
        """I + iQ at the photodiode (static), or with signal sidebands u, l
        (lists per line) the pair (I, Q) of its response at Ω."""
        fd = self.p[DEMOD[pd]]
        rot = np.exp(-1j * np.radians(phase_deg))
        z_static = 0
        a = b = 0
        for j, (fj, _) in enumerate(self.lines):
            for k, (fk, _) in enumerate(self.lines):
                if abs(fj - fk - fd) > 1e-3:
                    continue
                ej, ek = self.field(self.static[j], pd), self.field(self.static[k], pd)
                z_static += 2 * ej * np.conj(ek) * rot
                if u is not None:
                    a += 2 * rot * (self.field(u[j], pd) * np.conj(ek) + ej * np.conj(self.field(l[k], pd)))
                    b += 2 * rot * (self.field(l[j], pd) * np.conj(ek) + ej * np.conj(self.field(u[k], pd)))
        if u is None:
            return z_static
        return (a + np.conj(b)) / 2, (a - np.conj(b)) / 2j

    def force(self, name):
        front, back, along = FORCES[name]
        total = 0
        for s in self.static:
            for q, sign in [(x, along) for x in front] + [(x, -along) for x in back]:
                total += sign * (abs(self.net.entering(s, (name, q))) ** 2 + abs(s[(name, q)]) ** 2)
        return total / C

    def sidebands(self, motion, freq, sign):
        """The signal fields at each line + sign·freq for the motion
        {mirror: weight} of x(t) = 2·cos(2π·freq·t)."""
        out = []
        for (fj, _), s in zip(self.lines, self.static):
            k = 2 * np.pi * (NU0 + fj) / C
            src = {}
            for name, w in motion.items():
                for u, v, amp, lever in self.net.couplings(name, fj):
                    if lever:
                        e = self.net.entering(s, (name, u))
                        src[(name, v)] = src.get((name, v), 0) - 1j * k * lever * w * amp * e
            out.append(self.net.solve(fj + sign * freq, src))
        return out

    def response(self, motion, pd, what, freq, phase_deg=0.0):
        """The response of the photodiode's P, I or Q to the motion at freq."""
        u = self.sidebands(motion, freq, +1)
        l = self.sidebands(motion, freq, -1)
        if what == "P":
            return sum(
                np.conj(self.field(s, pd)) * self.field(uj, pd)
                + self.field(s, pd) * np.conj(self.field(lj, pd))
                for s, uj, lj in zip(self.static, u, l)
            )
        i, q = self.beat(pd, phase_deg, u, l)
        return i if what == "I" else q
