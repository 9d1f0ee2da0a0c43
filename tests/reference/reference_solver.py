"""An independent reference implementation of the tvl model (docs/language.md and docs/model.md).

Written from docs/model.md and the paper alone, *without* reading the Rust solver, so
that `cross_check.py` can compare `tvl solve --format json` against it. It uses
numpy only and is deliberately plain: every element matrix is written out as in
docs/model.md, the layer is evaluated with numpy's complex cos/sin (keep κh moderate
in test models), the global matrix is assembled as a dense (N+1)×(N+1) array and
solved with `numpy.linalg.solve` (LAPACK `?gesv`), not a tridiagonal solver.

A model is a plain dict (or the equivalent JSON) in SI units:

    {
      "frequency": {"lo": 10.0, "hi": 500.0, "step": 1.0}      # or
                   {"lo": 1.0, "hi": 500.0, "points": 600, "log": True},
      "bands": [20.0, 315.0],                   # nominal (or exact) centres, Hz
      "tracks": [
        {"name": "reference",
         "frequency": {...}, "bands": [...],    # optional per-track overrides
         "items": [                             # top to bottom, in file order
           {"kind": "mass_spring", "name": "wagon", "mass": 21300.0, "f0": 3.0, "damp": 0.1},
           {"kind": "mass", "name": "sleeper", "mass": 300.0},
           {"kind": "spread", "angle": 0.4642575810304917, "length": 2.6, "width": 0.3},
           {"kind": "layer", "name": "ballast", "thickness": 0.6, "rho": 1800.0,
            "E": 150e6, "damp": 0.15, "sublayers": 3},
           {"kind": "mat", "name": "mat", "thickness": 0.085, "s": 24e6, "rho": 500.0, "loss": 0.3},
           {"kind": "spring", "name": "pad", "k": 5e8},
           {"kind": "rock", "name": "floor", "rho": 2700.0, "cp": 5000.0, "coupling": "rigid"},
         ],
         "loads": [{"target": "axle", "amplitude": 1000.0, "phase": 0.0}]},
      ],
      "comparisons": [{"tracks": ["alt1", "alt2"], "reference": "reference"}],
    }

Parameter alternatives (docs/language.md): spring `k` | `s`; mass_spring `k` | `f0`;
mat `s` | `k` and `rho` | `mass` (default mass 0); layer `E` | `cp`; rock
`cp` | `E`; every damped kind `damp` (ξ) | `loss` (η = 2ξ), default 0; spread
`length`+`width` | `area` (a square), `angle` default 0.

`solve_model(model)` returns a dict shaped like `tvl solve --format json` (docs/schema/solve.schema.json) (complex values
as numpy complex arrays, not [re, im] pairs).
"""

from __future__ import annotations

import math

import numpy as np

DEFAULT_FREQUENCY = {"lo": 10.0, "hi": 500.0, "step": 1.0}
DEFAULT_BANDS = [20.0, 315.0]
TWO_NODE_KINDS = ("spring", "mass_spring", "mat", "layer")
V_REF = 1e-9  # m/s, docs/model.md
F_REF = 1.0  # N


# --------------------------------------------------------------------------
# frequency grid (docs/language.md)


def frequency_grid(spec: dict) -> np.ndarray:
    lo, hi = float(spec["lo"]), float(spec["hi"])
    if "points" in spec:
        n = int(spec["points"])
        i = np.arange(n, dtype=float)
        if spec.get("log", False):
            return lo * (hi / lo) ** (i / (n - 1))
        return lo + i * (hi - lo) / (n - 1)
    step = float(spec.get("step", 1.0))
    # equal steps lo + i*step up to and including hi, hi reached within a relative 1e-9
    limit = hi * (1.0 + 1e-9)
    n = int(math.floor((hi - lo) / step)) + 1  # an estimate, corrected below
    while n > 1 and lo + (n - 1) * step > limit:
        n -= 1
    while lo + n * step <= limit:
        n += 1
    return lo + np.arange(n, dtype=float) * step


# --------------------------------------------------------------------------
# third-octave bands (docs/model.md)

_PREFERRED = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0]


def band_index(f_hz: float) -> int:
    """Index n of the third-octave band whose exact centre is 10^(n/10)."""
    return int(round(10.0 * math.log10(f_hz)))


def nominal(n: int) -> float:
    decade, r = divmod(n, 10)
    return round(_PREFERRED[r] * 10.0**decade, 6)


def bands_of(range_hz) -> list[int]:
    lo, hi = band_index(range_hz[0]), band_index(range_hz[1])
    return list(range(lo, hi + 1))


def band_rms(f: np.ndarray, x: np.ndarray, n: int) -> float:
    """Root of the band's mean energy, (1/(f_u - f_l)) * integral |x|^2 df over
    the part of the band the grid covers: each grid point stands for its cell,
    from the midpoint with its lower neighbour to the midpoint with its upper
    one (the end cells end at the grid's ends), clipped at the band edges."""
    centre = 10.0 ** (n / 10.0)
    lo, hi = centre * 10.0 ** (-1.0 / 20.0), centre * 10.0 ** (1.0 / 20.0)
    inside = (f >= lo) & (f < hi)
    if not inside.any():
        raise ValueError(f"band {nominal(n)} Hz holds no grid point")
    mid = 0.5 * (f[1:] + f[:-1])
    left = np.concatenate(([f[0]], mid))
    right = np.concatenate((mid, [f[-1]]))
    share = np.clip(np.minimum(right, hi) - np.maximum(left, lo), 0.0, None)
    return float(np.sqrt(np.sum(share * np.abs(x) ** 2) / np.sum(share)))


def applied_load(loads) -> float:
    """The magnitude of the resultant of the load phasors; where the loads
    cancel (below 1e-9 of the sum of their magnitudes), that sum."""
    phasors = [float(ld["amplitude"]) * np.exp(1j * float(ld.get("phase", 0.0))) for ld in loads]
    resultant = abs(sum(phasors))
    total = sum(abs(p) for p in phasors)
    return resultant if resultant > 1e-9 * total else total


# --------------------------------------------------------------------------
# the chain: nodes, depths, areas, elements (docs/model.md)


def _xi(p: dict) -> float:
    if "damp" in p and "loss" in p:
        raise ValueError("damp and loss are exclusive")
    if "loss" in p:
        return 0.5 * float(p["loss"])
    return float(p.get("damp", 0.0))


class Chain:
    """Nodes 0..N, their names, depths, areas, masses and the element list."""

    def __init__(self, track: dict):
        self.names: list[str | None] = [None]
        self.depth: list[float | None] = [None]
        self.node_mass = [0.0]
        self.elements: list[dict] = []  # {"kind", "top", "params", "area", ...}
        self.component_node: dict[str, int] = {}
        self.spread = None
        self.rock = None
        j = 0  # the current node
        z = None  # depth of the current node (None above the spread)
        items = track["items"]
        for idx, it in enumerate(items):
            kind = it["kind"]
            if kind == "spread":
                if self.spread is not None:
                    raise ValueError("one spread per track")
                self.spread = self._spread(it)
                z = 0.0
                self.depth[j] = 0.0
                continue
            name = it["name"]
            if name in self.component_node:
                raise ValueError(f"duplicate component {name}")
            if kind == "rock":
                if idx != len(items) - 1:
                    raise ValueError("rock must be last")
                self.rock = it
                self.component_node[name] = j
                self.names[j] = name  # node N is named after the rock
                break
            if self.names[j] is None:
                self.names[j] = name
            self.component_node[name] = j
            if kind == "mass":
                self.node_mass[j] += float(it["mass"])
                continue
            if kind not in TWO_NODE_KINDS:
                raise ValueError(f"unknown kind {kind}")
            if kind == "layer":
                n = int(it.get("sublayers", 1))
                h = float(it["thickness"]) / n
                if z is None:
                    raise ValueError("layer needs a spread")
                z_top = z
                for i in range(n):
                    mid = z_top + (i + 0.5) * h
                    self.elements.append(
                        {"kind": "layer", "top": j, "p": it, "h": h, "area": self.area(mid)}
                    )
                    j += 1
                    z = z_top + (i + 1) * h
                    self._new_node(f"{name}_{i + 1}" if i + 1 < n else None, z)
                continue
            if kind == "mat":
                if z is None:
                    raise ValueError("mat needs a spread")
                t = float(it["thickness"])
                self.elements.append({"kind": "mat", "top": j, "p": it, "area": self.area(z + 0.5 * t)})
                z = z + t
            elif kind == "spring":
                area = None
                if "s" in it:
                    if z is None:
                        raise ValueError("spring with s needs a spread")
                    area = self.area(z)
                self.elements.append({"kind": "spring", "top": j, "p": it, "area": area})
            else:  # mass_spring
                self.elements.append({"kind": "mass_spring", "top": j, "p": it, "area": None})
            j += 1
            self._new_node(None, z)
        if self.rock is None:
            raise ValueError("track has no rock")
        self.N = j
        for k, nm in enumerate(self.names):
            if nm is None:
                self.names[k] = f"node{k}"
        if self.spread is None:
            raise ValueError("the floor velocity needs a spread (footprint)")
        self.footprint = self.area(self.depth[self.N])
        self.node_index = {nm: k for k, nm in enumerate(self.names)}

    def _new_node(self, name, z):
        self.names.append(name)
        self.depth.append(z)
        self.node_mass.append(0.0)

    @staticmethod
    def _spread(it: dict):
        theta = float(it.get("angle", 0.0))
        if "area" in it:
            L = B = math.sqrt(float(it["area"]))
        else:
            L, B = float(it["length"]), float(it["width"])
        return (L, B, math.tan(theta))

    def area(self, z):
        if z is None:
            return None
        L, B, t = self.spread
        return (L + 2.0 * z * t) * (B + 2.0 * z * t)

    def areas(self):
        return [self.area(z) for z in self.depth]

    def load_node(self, target: str) -> int:
        if target in self.component_node:
            return self.component_node[target]
        return self.node_index[target]


# --------------------------------------------------------------------------
# element matrices (the paper's eqs. 1–3)


def element_matrix(el: dict, w: float) -> np.ndarray:
    p = el["p"]
    xi = _xi(p)
    kind = el["kind"]
    if kind == "spring":
        k = float(p["k"]) if "k" in p else float(p["s"]) * el["area"]
        ks = k * (1.0 + 2.0j * xi)
        return np.array([[ks, -ks], [-ks, ks]], dtype=complex)
    if kind == "mass_spring":
        m = float(p["mass"])
        k = float(p["k"]) if "k" in p else m * (2.0 * math.pi * float(p["f0"])) ** 2
        ks = k * (1.0 + 2.0j * xi)
        return np.array([[ks - m * w * w, -ks], [-ks, ks]], dtype=complex)
    if kind == "mat":
        A = el["area"]
        t = float(p["thickness"])
        k_static = float(p["k"]) if "k" in p else float(p["s"]) * A
        ki = 2.0 * k_static * (1.0 + 2.0j * xi)
        if "rho" in p:
            m = float(p["rho"]) * t * A
        else:
            m = float(p.get("mass", 0.0))
        d = ki - m * w * w
        f = ki / (2.0 * ki - m * w * w)
        return f * np.array([[d, -ki], [-ki, d]], dtype=complex)
    if kind == "layer":
        rho = float(p["rho"])
        E = float(p["E"]) if "E" in p else rho * float(p["cp"]) ** 2
        Es = E * (1.0 + 2.0j * xi)
        C = np.sqrt(Es / rho)  # principal root
        x = (w / C) * el["h"]
        pref = w * Es * el["area"] / C
        cot = np.cos(x) / np.sin(x)
        csc = 1.0 / np.sin(x)
        return pref * np.array([[cot, -csc], [-csc, cot]], dtype=complex)
    raise ValueError(kind)


def rock_impedance(rock: dict, area: float) -> float:
    rho = float(rock["rho"])
    cp = float(rock["cp"]) if "cp" in rock else math.sqrt(float(rock["E"]) / rho)
    return rho * cp * area


# --------------------------------------------------------------------------
# solving (the paper's eqs. 5–8)


def solve_track(track: dict, grid_spec: dict, bands_range) -> dict:
    ch = Chain(track)
    f = frequency_grid(grid_spec)
    N = ch.N
    Q = np.zeros(N + 1, dtype=complex)
    for ld in track["loads"]:
        Q[ch.load_node(ld["target"])] += float(ld["amplitude"]) * np.exp(1j * float(ld.get("phase", 0.0)))
    coupling = ch.rock.get("coupling", "rigid")
    if coupling == "rigid" and Q[N] != 0:
        raise ValueError("load on the rigid rock node")
    Z = rock_impedance(ch.rock, ch.footprint)
    U = np.zeros((len(f), N + 1), dtype=complex)
    F = np.zeros(len(f), dtype=complex)
    v = np.zeros(len(f), dtype=complex)
    for i, fi in enumerate(f):
        w = 2.0 * math.pi * fi
        K = np.zeros((N + 1, N + 1), dtype=complex)
        for el in ch.elements:
            a = el["top"]
            K[a : a + 2, a : a + 2] += element_matrix(el, w)
        K[np.arange(N + 1), np.arange(N + 1)] -= np.array(ch.node_mass) * w * w
        if coupling == "rigid":
            u = np.linalg.solve(K[:N, :N], Q[:N])
            U[i, :N] = u
            F[i] = -K[N, N - 1] * u[N - 1]
            v[i] = F[i] / Z
        elif coupling == "dashpot":
            K[N, N] += 1j * w * Z
            u = np.linalg.solve(K, Q)
            U[i] = u
            v[i] = 1j * w * u[N]
            F[i] = 1j * w * Z * u[N]
        else:
            raise ValueError(coupling)
    a_t = 1j * 2.0 * math.pi * f * v
    ns = bands_of(bands_range) if bands_range is not None else []
    out = {
        "name": track["name"],
        "frequency_hz": f,
        "footprint_area_m2": ch.footprint,
        "nodes": [
            {"name": ch.names[k], "depth_m": ch.depth[k], "area_m2": ch.area(ch.depth[k]), "displacement_m": U[:, k]}
            for k in range(N + 1)
        ],
        "floor": {"force_n": F, "velocity_m_s": v, "acceleration_m_s2": a_t},
        "bands": {
            "nominal_hz": [nominal(n) for n in ns],
            "floor_velocity_db": [20.0 * math.log10(band_rms(f, v, n) / V_REF) for n in ns],
            "floor_force_db": [20.0 * math.log10(band_rms(f, F, n) / F_REF) for n in ns],
        },
        "_bands_n": ns,
        "_load": applied_load(track["loads"]),
    }
    return out


def solve_model(model: dict) -> dict:
    top_grid = model.get("frequency", DEFAULT_FREQUENCY)
    top_bands = model.get("bands", DEFAULT_BANDS)
    tracks = {}
    order = []
    for tr in model["tracks"]:
        res = solve_track(tr, tr.get("frequency", top_grid), tr.get("bands", top_bands))
        tracks[tr["name"]] = res
        order.append(tr["name"])
    comparisons = []
    for cmp_ in model.get("comparisons", []):
        R = tracks[cmp_["reference"]]
        for name in cmp_["tracks"]:
            T = tracks[name]
            f = T["frequency_hz"]
            if len(f) != len(R["frequency_hz"]) or np.max(np.abs(f - R["frequency_hz"])) > 0:
                raise ValueError("compared tracks must share a grid")
            # Transfer functions: each track's responses per newton of its applied load.
            FR, FT = R["floor"]["force_n"] / R["_load"], T["floor"]["force_n"] / T["_load"]
            aR, aT = R["floor"]["acceleration_m_s2"] / R["_load"], T["floor"]["acceleration_m_s2"] / T["_load"]
            ns = T["_bands_n"]
            comparisons.append(
                {
                    "track": name,
                    "reference": cmp_["reference"],
                    "il_force_db": 20.0 * np.log10(np.abs(FR / FT)),
                    "il_acceleration_db": 20.0 * np.log10(np.abs(aR / aT)),
                    "bands": {
                        "nominal_hz": [nominal(n) for n in ns],
                        "il_force_db": [
                            20.0 * math.log10(band_rms(f, FR, n) / band_rms(f, FT, n)) for n in ns
                        ],
                        "il_acceleration_db": [
                            20.0 * math.log10(band_rms(f, aR, n) / band_rms(f, aT, n)) for n in ns
                        ],
                    },
                }
            )
    return {"tracks": [tracks[n] for n in order], "comparisons": comparisons}


if __name__ == "__main__":  # solve a JSON model given on the command line
    import json
    import sys

    with open(sys.argv[1]) as fh:
        res = solve_model(json.load(fh))

    def enc(o):
        if isinstance(o, np.ndarray):
            if np.iscomplexobj(o):
                return [[z.real, z.imag] for z in o]
            return o.tolist()
        raise TypeError(type(o))

    for t in res["tracks"]:
        t.pop("_bands_n", None)
        t.pop("_load", None)
    json.dump(res, sys.stdout, default=enc)
