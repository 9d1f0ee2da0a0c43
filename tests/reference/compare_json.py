"""The comparison of `tvl solve --format json` with the reference's result.

`Report` collects the errors of one model and the worst error per category;
`compare(out, ref, rep)` walks every number tvl reports (the tolerances below
are those stated in cross_check.py's docstring).
"""

from __future__ import annotations

import numpy as np

TOL_VEC = 1e-9
TOL_DB = 1e-9
TOL_GEOM = 1e-12


class Report:
    def __init__(self):
        self.errors: list[str] = []
        self.worst = {"vec": (0.0, ""), "db": (0.0, ""), "geom": (0.0, "")}

    def _note(self, cat, err, where):
        if err > self.worst[cat][0] or not self.worst[cat][1]:
            self.worst[cat] = (err, where)

    def vec(self, where, got, ref):
        got = np.asarray(got, dtype=float)
        got = got[:, 0] + 1j * got[:, 1]
        ref = np.asarray(ref, dtype=complex)
        if got.shape != ref.shape:
            self.errors.append(f"{where}: length {got.shape} != {ref.shape}")
            return
        scale = np.max(np.abs(ref))
        err = np.max(np.abs(got - ref)) / scale if scale > 0 else np.max(np.abs(got))
        self._note("vec", err, where)
        if not err <= TOL_VEC:
            self.errors.append(f"{where}: relative error {err:.3e}")

    def db(self, where, got, ref):
        got = np.asarray(got, dtype=float)
        ref = np.asarray(ref, dtype=float)
        if got.shape != ref.shape:
            self.errors.append(f"{where}: length {got.shape} != {ref.shape}")
            return
        err = float(np.max(np.abs(got - ref))) if len(ref) else 0.0
        self._note("db", err, where)
        if not err <= TOL_DB:
            self.errors.append(f"{where}: dB error {err:.3e}")

    def geom(self, where, got, ref):
        if ref is None or got is None:
            if not (ref is None and got is None):
                self.errors.append(f"{where}: {got!r} != {ref!r}")
            return
        got = np.atleast_1d(np.asarray(got, dtype=float))
        ref = np.atleast_1d(np.asarray(ref, dtype=float))
        if got.shape != ref.shape:
            self.errors.append(f"{where}: length {got.shape} != {ref.shape}")
            return
        err = float(np.max(np.abs(got - ref) / np.maximum(1.0, np.abs(ref)))) if len(ref) else 0.0
        self._note("geom", err, where)
        if not err <= TOL_GEOM:
            self.errors.append(f"{where}: {got.tolist()[:4]} != {ref.tolist()[:4]} (err {err:.3e})")

    def exact(self, where, got, ref):
        if got != ref:
            self.errors.append(f"{where}: {got!r} != {ref!r}")


def compare(out: dict, ref: dict, rep: Report):
    rep.exact("track names", [t["name"] for t in out["tracks"]], [t["name"] for t in ref["tracks"]])
    for t, r in zip(out["tracks"], ref["tracks"]):
        n = t["name"]
        rep.geom(f"{n}.frequency_hz", t["frequency_hz"], r["frequency_hz"])
        rep.geom(f"{n}.footprint_area_m2", t["footprint_area_m2"], r["footprint_area_m2"])
        rep.exact(f"{n}.node names", [x["name"] for x in t["nodes"]], [x["name"] for x in r["nodes"]])
        for x, y in zip(t["nodes"], r["nodes"]):
            rep.geom(f"{n}.{y['name']}.depth_m", x["depth_m"], y["depth_m"])
            rep.geom(f"{n}.{y['name']}.area_m2", x["area_m2"], y["area_m2"])
            rep.vec(f"{n}.{y['name']}.displacement_m", x["displacement_m"], y["displacement_m"])
        for q in ("force_n", "velocity_m_s", "acceleration_m_s2"):
            rep.vec(f"{n}.floor.{q}", t["floor"][q], r["floor"][q])
        rep.exact(f"{n}.bands.nominal_hz", [float(v) for v in t["bands"]["nominal_hz"]], r["bands"]["nominal_hz"])
        for q in ("floor_velocity_db", "floor_force_db"):
            rep.db(f"{n}.bands.{q}", t["bands"][q], r["bands"][q])
    key = lambda c: (c["track"], c["reference"])  # noqa: E731
    rep.exact("comparisons", [key(c) for c in out.get("comparisons", [])], [key(c) for c in ref["comparisons"]])
    for c, r in zip(out.get("comparisons", []), ref["comparisons"]):
        w = f"{c['track']}~{c['reference']}"
        for q in ("il_force_db", "il_acceleration_db"):
            rep.db(f"{w}.{q}", c[q], r[q])
            rep.db(f"{w}.bands.{q}", c["bands"][q], r["bands"][q])
        rep.exact(f"{w}.bands.nominal_hz", [float(v) for v in c["bands"]["nominal_hz"]], r["bands"]["nominal_hz"])
