"""Checks of the reference solver itself against closed forms, without tvl.

The static limit (F_floor tends to the sum of the loads), the paper's Fig. 6
formula for a nearly massless ballast on a mat, exact slicing at angle 0, the
thick-layer radiation impedance, and a dashpot on a very stiff rock tending to
the rigid result.
"""

from __future__ import annotations

import numpy as np

from ref_dicts import DEG, layer, load, mass, mat, ms, rock, spread
from reference_solver import Chain, element_matrix, solve_track


def self_checks() -> list[str]:
    """Checks of the reference against closed forms, independent of tvl."""
    errors = []

    def track(items, loads, coupling="rigid"):
        return {"name": "t", "items": items + [rock("floor", rho=2700.0, cp=5000.0, coupling=coupling)],
                "loads": loads}

    # static limit: the floor force tends to the sum of the loads
    items = [ms("wagon", mass=2e4, k=8e6, damp=0.1), mass("sleeper", 300.0),
             spread(angle=26.6 * DEG, length=2.6, width=0.3),
             layer("ballast", thickness=0.6, rho=1800.0, E=150e6, damp=0.15, sublayers=3),
             mat("mat", thickness=0.03, s=20e6, rho=500.0, damp=0.1)]
    loads = [load("wagon", 700.0), load("sleeper", 300.0, 0.3)]
    total = 700.0 + 300.0 * np.exp(0.3j)
    for coupling in ("rigid", "dashpot"):
        r = solve_track(track(items, loads, coupling), {"lo": 1e-4, "hi": 2e-4, "points": 2}, None)
        e = abs(r["floor"]["force_n"][0] - total) / abs(total)
        if not e < 1e-6:
            errors.append(f"static limit ({coupling}): F_floor off by {e:.2e}")

    # the paper's Fig. 6: a mass on a massless spring s_B on a mat s_M on a rigid floor
    A, h, E, xi = 0.78, 0.6, 180e6, 0.15
    m = 1500.0
    grid = {"lo": 10.0, "hi": 300.0, "step": 10.0}
    ref = solve_track(track([mass("m", m), spread(area=A),
                             layer("b", thickness=h, rho=1e-6, E=E, damp=xi)], [load("m", 1.0)]), grid, None)
    tst = solve_track(track([mass("m", m), spread(area=A),
                             layer("b", thickness=h, rho=1e-6, E=E, damp=xi),
                             mat("mat", thickness=0.04, s=20e6, damp=xi)], [load("m", 1.0)]), grid, None)
    w = 2 * np.pi * ref["frequency_hz"]
    sB = E * (1 + 2j * xi) * A / h
    sM = 20e6 * A * (1 + 2j * xi)
    sS = sB * sM / (sB + sM)
    il_closed = 20 * np.log10(np.abs((1 - w**2 * m / sS) / (1 - w**2 * m / sB)))
    il = 20 * np.log10(np.abs(ref["floor"]["force_n"] / tst["floor"]["force_n"]))
    e = float(np.max(np.abs(il - il_closed)))
    if not e < 1e-6:
        errors.append(f"Wettschureck closed form: IL off by {e:.2e} dB")

    # angle 0: slicing a layer is exact
    grid = {"lo": 10.0, "hi": 500.0, "step": 7.0}
    res = [solve_track(track([mass("m", 300.0), spread(area=1.0),
                              layer("b", thickness=0.8, rho=1800.0, E=150e6, damp=0.15, sublayers=n)],
                             [load("m", 1.0)]), grid, None)["floor"]["force_n"] for n in (1, 7)]
    e = float(np.max(np.abs(res[1] - res[0])) / np.max(np.abs(res[0])))
    if not e < 1e-11:
        errors.append(f"angle-0 slicing not exact: {e:.2e}")

    # a very thick damped layer tends to the rod's radiation impedance i w rho C* A
    ch = Chain(track([spread(area=2.0), layer("b", thickness=20.0, rho=1800.0, E=50e6, damp=0.2)], [load("b", 1.0)]))
    w = 2 * np.pi * 500.0
    K = element_matrix(ch.elements[0], w)
    rad = 1j * w * 1800.0 * np.sqrt(50e6 * (1 + 0.4j) / 1800.0) * 2.0
    e = abs(K[0, 0] - rad) / abs(rad)
    if not (e < 1e-12 and abs(K[0, 1]) < 1e-20 * abs(rad)):
        errors.append(f"thick layer: K11 off the radiation impedance by {e:.2e}")

    # a dashpot on a very stiff rock tends to the rigid result
    items = [ms("axle", mass=1200.0, k=5e8, damp=0.1), spread(angle=26.6 * DEG, length=2.6, width=0.3),
             layer("ballast", thickness=0.6, rho=1800.0, E=150e6, damp=0.15)]
    grid = {"lo": 10.0, "hi": 500.0, "step": 10.0}
    out = []
    for coupling in ("rigid", "dashpot"):
        t = track(items, [load("axle", 1.0)], coupling)
        t["items"][-1]["cp"] = 5e10
        out.append(solve_track(t, grid, None)["floor"]["force_n"])
    e = float(np.max(np.abs(out[1] - out[0])) / np.max(np.abs(out[0])))
    if not e < 1e-4:
        errors.append(f"dashpot does not tend to rigid: {e:.2e}")
    return errors
