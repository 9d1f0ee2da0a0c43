"""Cross-check `tvl solve --format json` against the independent NumPy reference.

Every model below is written twice, by hand and independently:

* as `.tvl` text, in the units an engineer would write (mm, MN/m3, kN/mm, t/m3,
  km/s, GPa, %, deg, ...), which this script writes to a temporary folder and
  hands to `tvl solve FILE --format json`;
* as a reference dict in plain SI values, solved by `reference_solver.py`
  (dense numpy.linalg.solve, plain complex cot/csc).

So the check covers the unit conversion and the parser as well as the solver.
Every number tvl reports is compared:

* complex vectors (node displacements, floor force, velocity, acceleration):
  max|tvl − ref| / max|ref| ≤ 1e-9 per vector;
* dB values (band levels, IL per frequency and per band): |tvl − ref| ≤ 1e-9 dB
  (band values: the band's mean energy, each grid point weighted by its cell
  clipped at the band edges; IL: per newton of each track's applied load);
* node names exactly; depths, areas, footprint and the frequency grid within
  1e-12 (relative to max(1, |ref|)); band labels exactly.

Before the models, `self_checks()` tests the reference itself against closed
forms, without tvl: the static limit (F_floor → the sum of the loads), the
the paper's Fig. 6 formula for a nearly massless ballast on a mat, exact slicing
at angle 0, the thick-layer radiation impedance and dashpot → rigid.

The binary is $TVL_BIN (default: target/debug/tvl of this workspace). Arguments, if
any, select models by name (`self` for the self-checks). One line is printed
per model and a final line `N passed, M failed`; the exit status is 1 on any
failure.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reference_solver import Chain, element_matrix, solve_model, solve_track  # noqa: E402

TVL_BIN = os.environ.get(
    "TVL_BIN",
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "target", "debug", "tvl"),
)
TOL_VEC = 1e-9
TOL_DB = 1e-9
TOL_GEOM = 1e-12
DEG = math.pi / 180.0


# --------------------------------------------------------------------------
# reference-dict helpers (SI values)


def ms(name, **p):
    return {"kind": "mass_spring", "name": name, **p}


def mass(name, m):
    return {"kind": "mass", "name": name, "mass": m}


def spring(name, **p):
    return {"kind": "spring", "name": name, **p}


def mat(name, **p):
    return {"kind": "mat", "name": name, **p}


def layer(name, **p):
    return {"kind": "layer", "name": name, **p}


def rock(name, **p):
    return {"kind": "rock", "name": name, **p}


def spread(**p):
    return {"kind": "spread", **p}


def load(target, amplitude, phase=0.0):
    return {"target": target, "amplitude": amplitude, "phase": phase}


# --------------------------------------------------------------------------
# the models: (name, tvl text, reference dict)

MODELS = []


def model(name, tvl, ref):
    MODELS.append((name, tvl, ref))


# 1. Table 2 style, default grid and bands (no frequency/bands statement),
#    axle load, sublayers 3 and 7, kN/mm, t/m3, km/s, mm.
model(
    "table2_axle_sublayers",
    """
track reference {
  mass_spring wagon mass=21300kg f0=3Hz damp=10%
  mass_spring axle  mass=1.2t k=500kN/mm damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2600mm width=300mm
  layer ballast   thickness=0.6m rho=1.8t/m3 E=150MPa damp=15% sublayers=3
  layer levelling thickness=100mm rho=2000kg/m3 E=0.15GPa damp=15%
  rock floor rho=2.7t/m3 cp=5km/s
  load axle 1kN
}
track alt1 {
  mass_spring wagon mass=21300kg f0=3Hz damp=10%
  mass_spring axle  mass=1.2t k=500kN/mm damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2600mm width=300mm
  layer ballast   thickness=0.6m rho=1.8t/m3 E=150MPa damp=15% sublayers=3
  mat   mat       thickness=85mm rho=500kg/m3 s=24MN/m3 damp=15%
  layer fill      thickness=1.6m rho=1900kg/m3 E=100MPa damp=15% sublayers=7
  layer levelling thickness=100mm rho=2000kg/m3 E=0.15GPa damp=15%
  rock floor rho=2.7t/m3 cp=5km/s
  load axle 1kN
}
compare alt1 against reference
""",
    {
        "tracks": [
            {
                "name": "reference",
                "items": [
                    ms("wagon", mass=21300.0, f0=3.0, damp=0.10),
                    ms("axle", mass=1200.0, k=5e8, damp=0.10),
                    mass("sleeper", 300.0),
                    spread(angle=26.6 * DEG, length=2.6, width=0.3),
                    layer("ballast", thickness=0.6, rho=1800.0, E=150e6, damp=0.15, sublayers=3),
                    layer("levelling", thickness=0.1, rho=2000.0, E=150e6, damp=0.15),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("axle", 1000.0)],
            },
            {
                "name": "alt1",
                "items": [
                    ms("wagon", mass=21300.0, f0=3.0, damp=0.10),
                    ms("axle", mass=1200.0, k=5e8, damp=0.10),
                    mass("sleeper", 300.0),
                    spread(angle=26.6 * DEG, length=2.6, width=0.3),
                    layer("ballast", thickness=0.6, rho=1800.0, E=150e6, damp=0.15, sublayers=3),
                    mat("mat", thickness=0.085, rho=500.0, s=24e6, damp=0.15),
                    layer("fill", thickness=1.6, rho=1900.0, E=100e6, damp=0.15, sublayers=7),
                    layer("levelling", thickness=0.1, rho=2000.0, E=150e6, damp=0.15),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("axle", 1000.0)],
            },
        ],
        "comparisons": [{"tracks": ["alt1"], "reference": "reference"}],
    },
)

# 2. Force pair with a phase (roughness), log grid, bands 25..400 Hz, the
#    mat given k (kN/mm) and mass, loss instead of damp.
model(
    "force_pair_log_grid",
    """
tvl 1
frequency 10Hz..500Hz points=300 log
bands third-octave 25Hz..400Hz
track reference {
  mass_spring wagon mass=22.5t k=8MN/m loss=20%
  mass_spring axle  mass=1500kg k=395GN/m damp=10%
  mass sleeper mass=280kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.3m rho=2100kg/m3 E=200MPa loss=30%
  layer ballast2 thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
  load sleeper -1kN phase=30deg
}
track with_mat {
  mass_spring wagon mass=22.5t k=8MN/m loss=20%
  mass_spring axle  mass=1500kg k=395GN/m damp=10%
  mass sleeper mass=280kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.3m rho=2100kg/m3 E=200MPa loss=30%
  layer ballast2 thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%
  mat   mat thickness=40mm k=60kN/mm mass=25kg loss=30%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
  load sleeper -1kN phase=30deg
}
compare with_mat against reference
""",
    {
        "frequency": {"lo": 10.0, "hi": 500.0, "points": 300, "log": True},
        "bands": [25.0, 400.0],
        "tracks": [
            {
                "name": "reference",
                "items": [
                    ms("wagon", mass=22500.0, k=8e6, loss=0.20),
                    ms("axle", mass=1500.0, k=395e9, damp=0.10),
                    mass("sleeper", 280.0),
                    spread(angle=26.6 * DEG, length=2.6, width=0.3),
                    layer("ballast", thickness=0.3, rho=2100.0, E=200e6, loss=0.30),
                    layer("ballast2", thickness=0.3, rho=2100.0, E=160e6, damp=0.15),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("axle", 1000.0), load("sleeper", -1000.0, 30 * DEG)],
            },
            {
                "name": "with_mat",
                "items": [
                    ms("wagon", mass=22500.0, k=8e6, loss=0.20),
                    ms("axle", mass=1500.0, k=395e9, damp=0.10),
                    mass("sleeper", 280.0),
                    spread(angle=26.6 * DEG, length=2.6, width=0.3),
                    layer("ballast", thickness=0.3, rho=2100.0, E=200e6, loss=0.30),
                    layer("ballast2", thickness=0.3, rho=2100.0, E=160e6, damp=0.15),
                    mat("mat", thickness=0.04, k=60e6, mass=25.0, loss=0.30),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("axle", 1000.0), load("sleeper", -1000.0, 30 * DEG)],
            },
        ],
        "comparisons": [{"tracks": ["with_mat"], "reference": "reference"}],
    },
)

# 3. Dashpot coupling, a plain 1-D column (angle 0, area=), rock given E (GPa),
#    a load on an inner slice node and a load on the rock node.
model(
    "dashpot_column_slice_load",
    """
frequency 20Hz..321.5Hz step=2Hz
bands third-octave 25Hz..250Hz
track column {
  mass top mass=150kg
  spread angle=0deg area=1.2m2
  layer ballast thickness=0.5m rho=1800kg/m3 E=120MPa damp=12% sublayers=3
  layer fill thickness=0.9m rho=1900kg/m3 cp=230m/s damp=8%
  rock floor rho=2600kg/m3 E=50GPa coupling=dashpot
  load top 2kN
  load ballast_2 500N phase=-90deg
  load floor 100N phase=45deg
}
""",
    {
        "frequency": {"lo": 20.0, "hi": 320.0, "step": 2.0},
        "bands": [25.0, 250.0],
        "tracks": [
            {
                "name": "column",
                "items": [
                    mass("top", 150.0),
                    spread(angle=0.0, area=1.2),
                    layer("ballast", thickness=0.5, rho=1800.0, E=120e6, damp=0.12, sublayers=3),
                    layer("fill", thickness=0.9, rho=1900.0, cp=230.0, damp=0.08),
                    rock("floor", rho=2600.0, E=50e9, coupling="dashpot"),
                ],
                "loads": [
                    load("top", 2000.0),
                    load("ballast_2", 500.0, -90 * DEG),
                    load("floor", 100.0, 45 * DEG),
                ],
            }
        ],
    },
)

# 4. Spread placed right after the wagon (the axle node has depth 0), a rail
#    pad as a spring with s (bed modulus x area at its depth), mat with s and
#    rho given in g/cm3, three tracks against one reference.
model(
    "spread_after_wagon_spring_s",
    """
frequency 10Hz..400Hz points=391
bands third-octave 20Hz..315Hz
track reference {
  mass_spring wagon mass=20t f0=2.5Hz damp=8%
  spread angle=26.6deg length=2.4m width=0.25m
  mass_spring axle mass=1300kg k=400MN/m damp=5%
  spring pad s=800MN/m3 damp=10%
  mass sleeper mass=250kg
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=4.5km/s
  load axle 1kN
}
track soft_pad {
  mass_spring wagon mass=20t f0=2.5Hz damp=8%
  spread angle=26.6deg length=2.4m width=0.25m
  mass_spring axle mass=1300kg k=400MN/m damp=5%
  spring pad s=200MN/m3 damp=10%
  mass sleeper mass=250kg
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=4.5km/s
  load axle 1kN
}
track mat_s {
  mass_spring wagon mass=20t f0=2.5Hz damp=8%
  spread angle=26.6deg length=2.4m width=0.25m
  mass_spring axle mass=1300kg k=400MN/m damp=5%
  spring pad s=800MN/m3 damp=10%
  mass sleeper mass=250kg
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  mat mat thickness=25mm s=30MN/m3 rho=0.6g/cm3 damp=12%
  rock floor rho=2700kg/m3 cp=4.5km/s
  load axle 1kN
}
track mat_k {
  mass_spring wagon mass=20t f0=2.5Hz damp=8%
  spread angle=26.6deg length=2.4m width=0.25m
  mass_spring axle mass=1300kg k=400MN/m damp=5%
  spring pad s=800MN/m3 damp=10%
  mass sleeper mass=250kg
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  mat mat thickness=25mm k=50MN/m mass=40kg damp=12%
  rock floor rho=2700kg/m3 cp=4.5km/s
  load axle 1kN
}
compare soft_pad mat_s mat_k against reference
""",
    {
        "frequency": {"lo": 10.0, "hi": 400.0, "points": 391},
        "bands": [20.0, 315.0],
        "tracks": [
            {
                "name": nm,
                "items": [
                    ms("wagon", mass=20000.0, f0=2.5, damp=0.08),
                    spread(angle=26.6 * DEG, length=2.4, width=0.25),
                    ms("axle", mass=1300.0, k=400e6, damp=0.05),
                    spring("pad", s=(200e6 if nm == "soft_pad" else 800e6), damp=0.10),
                    mass("sleeper", 250.0),
                    layer("ballast", thickness=0.6, rho=1800.0, E=150e6, damp=0.15),
                ]
                + (
                    [mat("mat", thickness=0.025, s=30e6, rho=600.0, damp=0.12)]
                    if nm == "mat_s"
                    else [mat("mat", thickness=0.025, k=50e6, mass=40.0, damp=0.12)]
                    if nm == "mat_k"
                    else []
                )
                + [rock("floor", rho=2700.0, cp=4500.0)],
                "loads": [load("axle", 1000.0)],
            }
            for nm in ("reference", "soft_pad", "mat_s", "mat_k")
        ],
        "comparisons": [{"tracks": ["soft_pad", "mat_s", "mat_k"], "reference": "reference"}],
    },
)

# 5. Angle 0 with length/width: a layer split into 7 slices against the same
#    layer unsplit (exact split, IL ~ 0), layers given cp, densities in t/m3.
model(
    "angle0_split_vs_unsplit_cp",
    """
frequency 16Hz..250Hz step=0.5Hz
bands third-octave 16Hz..200Hz
track whole {
  mass_spring axle mass=1t k=300MN/m damp=5%
  spread angle=0deg length=2.5m width=0.4m
  layer ballast thickness=700mm rho=1.75t/m3 cp=280m/s damp=10%
  layer level thickness=150mm rho=2.3t/m3 cp=1.2km/s damp=3%
  rock floor rho=2.65t/m3 cp=4800m/s
  load axle 1kN
}
track sliced {
  mass_spring axle mass=1t k=300MN/m damp=5%
  spread angle=0deg length=2.5m width=0.4m
  layer ballast thickness=700mm rho=1.75t/m3 cp=280m/s damp=10% sublayers=7
  layer level thickness=150mm rho=2.3t/m3 cp=1.2km/s damp=3% sublayers=3
  rock floor rho=2.65t/m3 cp=4800m/s
  load axle 1kN
}
compare sliced against whole
""",
    {
        "frequency": {"lo": 16.0, "hi": 250.0, "step": 0.5},
        "bands": [16.0, 200.0],
        "tracks": [
            {
                "name": nm,
                "items": [
                    ms("axle", mass=1000.0, k=300e6, damp=0.05),
                    spread(angle=0.0, length=2.5, width=0.4),
                    layer("ballast", thickness=0.7, rho=1750.0, cp=280.0, damp=0.10, sublayers=n1),
                    layer("level", thickness=0.15, rho=2300.0, cp=1200.0, damp=0.03, sublayers=n2),
                    rock("floor", rho=2650.0, cp=4800.0),
                ],
                "loads": [load("axle", 1000.0)],
            }
            for nm, n1, n2 in (("whole", 1, 1), ("sliced", 7, 3))
        ],
        "comparisons": [{"tracks": ["sliced"], "reference": "whole"}],
    },
)

# 6. Spread at the very top (every node has a depth), area= with 26.6°,
#    a springs-and-masses chain with one layer, dashpot coupling.
model(
    "spread_on_top_area_dashpot",
    """
frequency 10Hz..500Hz points=120 log
bands third-octave 12.5Hz..400Hz
track t {
  spread angle=26.6° area=0.78m2
  mass_spring wagon mass=15000kg k=6MN/m damp=10%
  mass rail mass=120kg
  spring pad k=600MN/m loss=20%
  mass sleeper mass=300kg
  spring ballast s=150MN/m3 damp=15%
  layer sub thickness=0.4m rho=2000kg/m3 E=250MPa damp=5% sublayers=3
  rock floor rho=2700kg/m3 cp=5000m/s coupling=dashpot
  load rail 1kN
}
""",
    {
        "frequency": {"lo": 10.0, "hi": 500.0, "points": 120, "log": True},
        "bands": [12.5, 400.0],
        "tracks": [
            {
                "name": "t",
                "items": [
                    spread(angle=26.6 * DEG, area=0.78),
                    ms("wagon", mass=15000.0, k=6e6, damp=0.10),
                    mass("rail", 120.0),
                    spring("pad", k=600e6, loss=0.20),
                    mass("sleeper", 300.0),
                    spring("ballast", s=150e6, damp=0.15),
                    layer("sub", thickness=0.4, rho=2000.0, E=250e6, damp=0.05, sublayers=3),
                    rock("floor", rho=2700.0, cp=5000.0, coupling="dashpot"),
                ],
                "loads": [load("rail", 1000.0)],
            }
        ],
    },
)

# 7. Massless mat (neither rho nor mass), a mass on the rock node with dashpot
#    coupling, loads in MN and rad, spring given k.
model(
    "massless_mat_mass_on_rock",
    """
frequency 20Hz..200Hz points=181
bands third-octave 20Hz..160Hz
track t {
  mass_spring axle mass=900kg k=250MN/m damp=6%
  spring pad k=1GN/m damp=10%
  mass sleeper mass=260kg
  spread angle=30deg length=2.6m width=0.28m
  layer ballast thickness=0.45m rho=1850kg/m3 E=140MPa damp=15%
  mat mat thickness=30mm s=15MN/m3 damp=10%
  layer base thickness=0.2m rho=2100kg/m3 E=0.4GPa damp=4%
  mass slab mass=2000kg
  rock floor rho=2700kg/m3 cp=3.5km/s coupling=dashpot
  load axle 0.001MN phase=1.2rad
  load sleeper 250N phase=200mrad
}
""",
    {
        "frequency": {"lo": 20.0, "hi": 200.0, "points": 181},
        "bands": [20.0, 160.0],
        "tracks": [
            {
                "name": "t",
                "items": [
                    ms("axle", mass=900.0, k=250e6, damp=0.06),
                    spring("pad", k=1e9, damp=0.10),
                    mass("sleeper", 260.0),
                    spread(angle=30 * DEG, length=2.6, width=0.28),
                    layer("ballast", thickness=0.45, rho=1850.0, E=140e6, damp=0.15),
                    mat("mat", thickness=0.03, s=15e6, damp=0.10),
                    layer("base", thickness=0.2, rho=2100.0, E=0.4e9, damp=0.04),
                    mass("slab", 2000.0),
                    rock("floor", rho=2700.0, cp=3500.0, coupling="dashpot"),
                ],
                "loads": [load("axle", 1000.0, 1.2), load("sleeper", 250.0, 0.2)],
            }
        ],
    },
)

# 8. Table 1 with a nearly massless ballast (the paper's Fig. 6 dash-dot case),
#    mat bed modulus in kN/m3, rigid, IL of two mats against no mat.
model(
    "nearly_massless_ballast",
    """
frequency 10Hz..315Hz step=1Hz
bands third-octave 12.5Hz..250Hz
track no_mat {
  mass_spring unsprung mass=1500kg k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=0.01kg/m3 E=180MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
}
track mat20 {
  mass_spring unsprung mass=1500kg k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=0.01kg/m3 E=180MPa damp=15%
  mat mat thickness=40mm s=20000kN/m3 rho=10kg/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
}
track mat50 {
  mass_spring unsprung mass=1500kg k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=0.01kg/m3 E=180MPa damp=15%
  mat mat thickness=40mm s=50MN/m^3 rho=10kg/m³ damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
}
compare mat20 mat50 against no_mat
""",
    {
        "frequency": {"lo": 10.0, "hi": 315.0, "step": 1.0},
        "bands": [12.5, 250.0],
        "tracks": [
            {
                "name": nm,
                "items": [
                    ms("unsprung", mass=1500.0, k=395e9, damp=0.10),
                    spread(angle=26.6 * DEG, length=2.6, width=0.3),
                    layer("ballast", thickness=0.6, rho=0.01, E=180e6, damp=0.15),
                ]
                + ([] if s is None else [mat("mat", thickness=0.04, s=s, rho=10.0, damp=0.15)])
                + [rock("floor", rho=2700.0, cp=5000.0)],
                "loads": [load("unsprung", 1000.0)],
            }
            for nm, s in (("no_mat", None), ("mat20", 20e6), ("mat50", 50e6))
        ],
        "comparisons": [{"tracks": ["mat20", "mat50"], "reference": "no_mat"}],
    },
)

# 9. Top-level frequency and bands (track a), the same statement repeated
#    inside track b, and a track c with its own grid and bands, not compared,
#    whose upper bound lies 1e-8 Hz short of the last step (reached within the
#    relative 1e-9, so 100 Hz is a grid point). A spread placed below a spring
#    (after the pad), E in kPa, a load on the pad.
#    (tvl rejects `compare` between tracks whose grids are equal point by point
#    but written differently, e.g. `12Hz..300Hz points=73` vs `step=4Hz`: it
#    requires the same `frequency` statement; so b repeats a's statement.)
_T9_TOP = [
    ms("wagon", mass=18000.0, f0=3.2, loss=0.16),
    ms("axle", mass=1100.0, k=450e6),
    spring("pad", k=350e6, damp=0.10),
    spread(angle=20 * DEG, length=2.2, width=0.35),
    mass("sleeper", 320.0),
    layer("ballast", thickness=0.5, rho=1800.0, E=160e6, damp=0.15, sublayers=2),
]
model(
    "per_track_grid_spread_mid_chain",
    """
frequency 12Hz..300Hz step=4Hz
bands third-octave 16Hz..250Hz
track a {
  mass_spring wagon mass=18000kg f0=3.2Hz loss=16%
  mass_spring axle mass=1100kg k=450MN/m
  spring pad k=350kN/mm damp=10%
  spread angle=20deg length=2.2m width=0.35m
  mass sleeper mass=320kg
  layer ballast thickness=0.5m rho=1800kg/m3 E=160000kPa damp=15% sublayers=2
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}
track b {
  frequency 12Hz..300Hz step=4Hz
  mass_spring wagon mass=18000kg f0=3.2Hz loss=16%
  mass_spring axle mass=1100kg k=450MN/m
  spring pad k=350kN/mm damp=10%
  spread angle=20deg length=2.2m width=0.35m
  mass sleeper mass=320kg
  layer ballast thickness=0.5m rho=1800kg/m3 E=160000kPa damp=15% sublayers=2
  mat mat thickness=50mm s=12MN/m3 rho=400kg/m3 damp=15%
  layer fill thickness=1.2m rho=1900kg/m3 E=90MPa damp=15% sublayers=3
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}
track c {
  bands third-octave 6.3Hz..80Hz
  mass_spring wagon mass=18000kg f0=3.2Hz loss=16%
  mass_spring axle mass=1100kg k=450MN/m
  spring pad k=350kN/mm damp=10%
  spread angle=20deg length=2.2m width=0.35m
  mass sleeper mass=320kg
  layer ballast thickness=0.5m rho=1800kg/m3 E=160000kPa damp=15% sublayers=2
  rock floor rho=2700kg/m3 cp=5000m/s
  load pad 1kN
  frequency 5Hz..99.99999999Hz step=0.5Hz
}
compare b against a
""",
    {
        "frequency": {"lo": 12.0, "hi": 300.0, "step": 4.0},
        "bands": [16.0, 250.0],
        "tracks": [
            {
                "name": "a",
                "items": _T9_TOP + [rock("floor", rho=2700.0, cp=5000.0)],
                "loads": [load("axle", 1000.0)],
            },
            {
                "name": "b",
                "frequency": {"lo": 12.0, "hi": 300.0, "step": 4.0},
                "items": _T9_TOP
                + [
                    mat("mat", thickness=0.05, s=12e6, rho=400.0, damp=0.15),
                    layer("fill", thickness=1.2, rho=1900.0, E=90e6, damp=0.15, sublayers=3),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("axle", 1000.0)],
            },
            {
                "name": "c",
                "frequency": {"lo": 5.0, "hi": 99.99999999, "step": 0.5},
                "bands": [6.3, 80.0],
                "items": _T9_TOP + [rock("floor", rho=2700.0, cp=5000.0)],
                "loads": [load("pad", 1000.0)],
            },
        ],
        "comparisons": [{"tracks": ["b"], "reference": "a"}],
    },
)

# 10. Table 2 alternatives 2 and 3 with a rail load, IL of both against the
#     reference, LECA and fill, mat low in the chain, step grid to 500 Hz.
_T2_TOP = [
    ms("wagon", mass=21300.0, f0=3.0, damp=0.10),
    ms("axle", mass=1200.0, k=500e6, damp=0.10),
    mass("sleeper", 300.0),
    spread(angle=26.6 * DEG, length=2.6, width=0.3),
    layer("ballast", thickness=0.6, rho=1800.0, E=150e6, damp=0.15),
]
_T2_END = [
    layer("levelling", thickness=0.1, rho=2000.0, E=150e6, damp=0.15),
    rock("floor", rho=2700.0, cp=5000.0),
]
_T2_MAT = mat("mat", thickness=0.085, rho=500.0, s=24e6, damp=0.15)
model(
    "table2_rail_alt2_alt3",
    """
frequency 10Hz..500Hz step=1Hz
bands third-octave 19.95Hz..316.2Hz
track reference {
  mass_spring wagon mass=21300kg f0=3Hz damp=10%
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  layer levelling thickness=0.1m rho=2000kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper 1kN
}
track alt2 {
  mass_spring wagon mass=21300kg f0=3Hz damp=10%
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  layer fill thickness=1.6m rho=1900kg/m3 E=100MPa damp=15%
  mat mat thickness=85mm rho=500kg/m3 s=24MN/m3 damp=15%
  layer levelling thickness=0.1m rho=2000kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper 1kN
}
track alt3 {
  mass_spring wagon mass=21300kg f0=3Hz damp=10%
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  layer leca thickness=0.8m rho=500kg/m3 E=20MPa damp=15%
  layer fill thickness=0.8m rho=1900kg/m3 E=100MPa damp=15%
  mat mat thickness=85mm rho=500kg/m3 s=24MN/m3 damp=15%
  layer levelling thickness=0.1m rho=2000kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper 1kN
}
compare alt2 alt3 against reference
""",
    {
        "frequency": {"lo": 10.0, "hi": 500.0, "step": 1.0},
        "bands": [20.0, 315.0],
        "tracks": [
            {"name": "reference", "items": _T2_TOP + _T2_END, "loads": [load("sleeper", 1000.0)]},
            {
                "name": "alt2",
                "items": _T2_TOP
                + [layer("fill", thickness=1.6, rho=1900.0, E=100e6, damp=0.15), _T2_MAT]
                + _T2_END,
                "loads": [load("sleeper", 1000.0)],
            },
            {
                "name": "alt3",
                "items": _T2_TOP
                + [
                    layer("leca", thickness=0.8, rho=500.0, E=20e6, damp=0.15),
                    layer("fill", thickness=0.8, rho=1900.0, E=100e6, damp=0.15),
                    _T2_MAT,
                ]
                + _T2_END,
                "loads": [load("sleeper", 1000.0)],
            },
        ],
        "comparisons": [{"tracks": ["alt2", "alt3"], "reference": "reference"}],
    },
)

# 11. Rigid vs dashpot coupling of the same track compared (IL of the coupling
#     choice), rock given E, loads on a component name and on a node name,
#     several phases, mat with loss and rho.
model(
    "rigid_vs_dashpot_compare",
    """
frequency 10Hz..250Hz points=97 log
bands third-octave 12.5Hz..200Hz
track rigid {
  mass_spring wagon mass=19t k=7MN/m damp=10%
  mass_spring axle mass=1400kg k=600MN/m loss=10%
  mass sleeper mass=290kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.5m rho=1800kg/m3 E=130MPa damp=15% sublayers=3
  mat mat thickness=20mm s=40MN/m3 rho=900kg/m3 loss=24%
  layer level thickness=0.1m rho=2200kg/m3 E=2GPa damp=5%
  rock floor rho=2500kg/m3 E=30GPa
  load axle 1kN
  load sleeper 800N phase=-30deg
  load ballast_1 200N phase=135deg
}
track dashpot {
  mass_spring wagon mass=19t k=7MN/m damp=10%
  mass_spring axle mass=1400kg k=600MN/m loss=10%
  mass sleeper mass=290kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.5m rho=1800kg/m3 E=130MPa damp=15% sublayers=3
  mat mat thickness=20mm s=40MN/m3 rho=900kg/m3 loss=24%
  layer level thickness=0.1m rho=2200kg/m3 E=2GPa damp=5%
  rock floor rho=2500kg/m3 E=30GPa coupling=dashpot
  load axle 1kN
  load sleeper 800N phase=-30deg
  load ballast_1 200N phase=135deg
}
compare dashpot against rigid
compare rigid against dashpot
""",
    {
        "frequency": {"lo": 10.0, "hi": 250.0, "points": 97, "log": True},
        "bands": [12.5, 200.0],
        "tracks": [
            {
                "name": nm,
                "items": [
                    ms("wagon", mass=19000.0, k=7e6, damp=0.10),
                    ms("axle", mass=1400.0, k=600e6, loss=0.10),
                    mass("sleeper", 290.0),
                    spread(angle=26.6 * DEG, length=2.6, width=0.3),
                    layer("ballast", thickness=0.5, rho=1800.0, E=130e6, damp=0.15, sublayers=3),
                    mat("mat", thickness=0.02, s=40e6, rho=900.0, loss=0.24),
                    layer("level", thickness=0.1, rho=2200.0, E=2e9, damp=0.05),
                    rock("floor", rho=2500.0, E=30e9, coupling=nm),
                ],
                "loads": [
                    load("axle", 1000.0),
                    load("sleeper", 800.0, -30 * DEG),
                    load("ballast_1", 200.0, 135 * DEG),
                ],
            }
            for nm in ("rigid", "dashpot")
        ],
        "comparisons": [
            {"tracks": ["dashpot"], "reference": "rigid"},
            {"tracks": ["rigid"], "reference": "dashpot"},
        ],
    },
)

# 12. Two mats and a stack of sliced layers with a wide spread, bare SI
#     numbers (thickness=0.3 is metres, damp=0.15 a ratio, angle in rad),
#     a load on a layer's component name (its top node).
model(
    "bare_si_numbers_two_mats",
    """
frequency 10..400 step=3
bands third-octave 12.5Hz..315Hz
track t {
  mass_spring axle mass=1250 k=5e8 damp=0.1
  mass sleeper mass=310
  spread angle=0.4 length=2.5 width=0.26
  mat upper thickness=0.01 s=100e6 rho=1200 damp=0.1
  layer ballast thickness=0.35 rho=1800 E=1.5e8 damp=0.15 sublayers=3
  mat lower thickness=0.06 s=2e7 mass=30 damp=0.15
  layer fill thickness=0.8 rho=1950 E=1.1e8 damp=0.12 sublayers=7
  rock floor rho=2700 cp=5000
  load ballast 1000 phase=0.5
  load axle 1000
}
""",
    {
        "frequency": {"lo": 10.0, "hi": 400.0, "step": 3.0},
        "bands": [12.5, 315.0],
        "tracks": [
            {
                "name": "t",
                "items": [
                    ms("axle", mass=1250.0, k=5e8, damp=0.1),
                    mass("sleeper", 310.0),
                    spread(angle=0.4, length=2.5, width=0.26),
                    mat("upper", thickness=0.01, s=100e6, rho=1200.0, damp=0.1),
                    layer("ballast", thickness=0.35, rho=1800.0, E=1.5e8, damp=0.15, sublayers=3),
                    mat("lower", thickness=0.06, s=2e7, mass=30.0, damp=0.15),
                    layer("fill", thickness=0.8, rho=1950.0, E=1.1e8, damp=0.12, sublayers=7),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("ballast", 1000.0, 0.5), load("axle", 1000.0)],
            }
        ],
    },
)

# 13. Getting-started example (spread under the sleeper mass, mat directly on
#     the rock), rigid, a mat given a `%`-free loss, the step defaulting to 1 Hz
#     in a top-level frequency, default bands, and `load ballast` (a component
#     whose top node is named by the sleeper) against `load sleeper`.
model(
    "getting_started_variant",
    """
frequency 10Hz..500Hz
track ballast {
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper 1kN
}
track ballast_mat {
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  mat mat thickness=25mm s=20MN/m3 loss=0.3
  rock floor rho=2700kg/m3 cp=5000m/s
  load ballast 1kN
}
compare ballast_mat against ballast
""",
    {
        "frequency": {"lo": 10.0, "hi": 500.0, "step": 1.0},
        "tracks": [
            {
                "name": nm,
                "items": [
                    mass("sleeper", 300.0),
                    spread(angle=26.6 * DEG, length=2.6, width=0.3),
                    layer("ballast", thickness=0.6, rho=1800.0, E=150e6, damp=0.15),
                ]
                + ([mat("mat", thickness=0.025, s=20e6, loss=0.3)] if nm == "ballast_mat" else [])
                + [rock("floor", rho=2700.0, cp=5000.0)],
                "loads": [load("sleeper" if nm == "ballast" else "ballast", 1000.0)],
            }
            for nm in ("ballast", "ballast_mat")
        ],
        "comparisons": [{"tracks": ["ballast_mat"], "reference": "ballast"}],
    },
)

# 14. Stiff thin layers at low frequency (κh → 0 branch in tvl), a 3-slice
#     concrete slab on a mat, rock dashpot, force pair with phase.
model(
    "stiff_thin_slab_small_kh",
    """
frequency 2Hz..100Hz points=99
bands third-octave 3.15Hz..80Hz
track slab {
  mass_spring vehicle mass=10000kg k=4MN/m damp=12%
  mass_spring axle mass=800kg k=200MN/m damp=8%
  spread angle=10deg length=3m width=2.4m
  layer slab thickness=0.3m rho=2.4t/m3 E=30GPa damp=2% sublayers=3
  mat mat thickness=25mm s=40MN/m3 rho=300kg/m3 damp=10%
  layer base thickness=0.2m rho=2300kg/m3 cp=3km/s damp=3%
  rock floor rho=2700kg/m3 cp=5000m/s coupling=dashpot
  load axle 1kN
  load slab -500N phase=60deg
}
""",
    {
        "frequency": {"lo": 2.0, "hi": 100.0, "points": 99},
        "bands": [3.15, 80.0],
        "tracks": [
            {
                "name": "slab",
                "items": [
                    ms("vehicle", mass=10000.0, k=4e6, damp=0.12),
                    ms("axle", mass=800.0, k=200e6, damp=0.08),
                    spread(angle=10 * DEG, length=3.0, width=2.4),
                    layer("slab", thickness=0.3, rho=2400.0, E=30e9, damp=0.02, sublayers=3),
                    mat("mat", thickness=0.025, s=40e6, rho=300.0, damp=0.10),
                    layer("base", thickness=0.2, rho=2300.0, cp=3000.0, damp=0.03),
                    rock("floor", rho=2700.0, cp=5000.0, coupling="dashpot"),
                ],
                "loads": [load("axle", 1000.0), load("slab", -500.0, 60 * DEG)],
            }
        ],
    },
)


# 15. A slab track on bearings: a mass_spring below the spread (the slab on the
#     bottom node of the ballast), a spring given s at a non-zero depth as the
#     last component above the rock (footprint = area at its depth), spread
#     given angle and area=, stiffness in GN/m, two bearing stiffnesses.
model(
    "slab_on_bearings_spring_s_last",
    """
frequency 8Hz..250Hz points=243
bands third-octave 10Hz..200Hz
track stiff {
  mass_spring axle mass=1000kg k=0.7GN/m damp=5%
  mass sleeper mass=250kg
  spread angle=26.6deg area=0.9m2
  layer ballast thickness=0.35m rho=1800kg/m3 E=150MPa damp=15% sublayers=2
  mass_spring slab mass=6t k=2.5GN/m damp=4%
  spring bearing s=40MN/m3 damp=8%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}
track soft {
  mass_spring axle mass=1000kg k=0.7GN/m damp=5%
  mass sleeper mass=250kg
  spread angle=26.6deg area=0.9m2
  layer ballast thickness=0.35m rho=1800kg/m3 E=150MPa damp=15% sublayers=2
  mass_spring slab mass=6t k=2.5GN/m damp=4%
  spring bearing s=10MN/m3 loss=16%
  rock floor rho=2700kg/m3 cp=5000m/s coupling=dashpot
  load axle 1kN
}
compare soft against stiff
""",
    {
        "frequency": {"lo": 8.0, "hi": 250.0, "points": 243},
        "bands": [10.0, 200.0],
        "tracks": [
            {
                "name": nm,
                "items": [
                    ms("axle", mass=1000.0, k=0.7e9, damp=0.05),
                    mass("sleeper", 250.0),
                    spread(angle=26.6 * DEG, area=0.9),
                    layer("ballast", thickness=0.35, rho=1800.0, E=150e6, damp=0.15, sublayers=2),
                    ms("slab", mass=6000.0, k=2.5e9, damp=0.04),
                    bearing,
                    rock("floor", rho=2700.0, cp=5000.0, coupling=coupling),
                ],
                "loads": [load("axle", 1000.0)],
            }
            for nm, bearing, coupling in (
                ("stiff", spring("bearing", s=40e6, damp=0.08), "rigid"),
                ("soft", spring("bearing", s=10e6, loss=0.16), "dashpot"),
            )
        ],
        "comparisons": [{"tracks": ["soft"], "reference": "stiff"}],
    },
)


# 16. A thick, damped layer (Im κh down to about −70 at 500 Hz: the far regime
#     where tvl switches to its radiation form; plain cot/csc still fit in a
#     double here), under a 26.6° spread so its mid-depth area is large, on a
#     dashpot, against a thin version of itself.
model(
    "thick_damped_layer",
    """
frequency 50Hz..500Hz step=5Hz
bands third-octave 50Hz..400Hz
track thick {
  mass top mass=500kg
  spread angle=26.6deg length=2m width=1m
  layer fill thickness=20m rho=1800kg/m3 E=50MPa damp=20%
  rock floor rho=2700kg/m3 cp=5000m/s coupling=dashpot
  load top 1kN
}
track thin {
  mass top mass=500kg
  spread angle=26.6deg length=2m width=1m
  layer fill thickness=2m rho=1800kg/m3 E=50MPa damp=20%
  rock floor rho=2700kg/m3 cp=5000m/s coupling=dashpot
  load top 1kN
}
compare thick against thin
""",
    {
        "frequency": {"lo": 50.0, "hi": 500.0, "step": 5.0},
        "bands": [50.0, 400.0],
        "tracks": [
            {
                "name": nm,
                "items": [
                    mass("top", 500.0),
                    spread(angle=26.6 * DEG, length=2.0, width=1.0),
                    layer("fill", thickness=h, rho=1800.0, E=50e6, damp=0.20),
                    rock("floor", rho=2700.0, cp=5000.0, coupling="dashpot"),
                ],
                "loads": [load("top", 1000.0)],
            }
            for nm, h in (("thick", 20.0), ("thin", 2.0))
        ],
        "comparisons": [{"tracks": ["thick"], "reference": "thin"}],
    },
)


# 17. The paper's Table 1 / Fig. 5 as in examples/table1.tvl: 600 log-spaced
#     points from 1 Hz (below the wagon mode), two ballast layers, mat on rock.
_T1_TOP = [
    ms("wagon", mass=22500.0, k=8e6, damp=0.10),
    ms("unsprung", mass=1500.0, k=395e9, damp=0.10),
    spread(angle=26.6 * DEG, length=2.6, width=0.3),
    layer("ballast_upper", thickness=0.3, rho=2100.0, E=200e6, damp=0.15),
    layer("ballast_lower", thickness=0.3, rho=2100.0, E=160e6, damp=0.15),
]
model(
    "paper_table1",
    """
tvl 1
frequency 1Hz..500Hz points=600 log
bands third-octave 20Hz..315Hz
track no_mat {
  mass_spring wagon    mass=22500kg k=8MN/m   damp=10%
  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%
  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
}
track with_mat {
  mass_spring wagon    mass=22500kg k=8MN/m   damp=10%
  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%
  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%
  mat   mat           thickness=40mm rho=10kg/m3   s=20MN/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
}
compare with_mat against no_mat
""",
    {
        "frequency": {"lo": 1.0, "hi": 500.0, "points": 600, "log": True},
        "bands": [20.0, 315.0],
        "tracks": [
            {
                "name": "no_mat",
                "items": _T1_TOP + [rock("floor", rho=2700.0, cp=5000.0)],
                "loads": [load("unsprung", 1000.0)],
            },
            {
                "name": "with_mat",
                "items": _T1_TOP
                + [
                    mat("mat", thickness=0.04, rho=10.0, s=20e6, damp=0.15),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("unsprung", 1000.0)],
            },
        ],
        "comparisons": [{"tracks": ["with_mat"], "reference": "no_mat"}],
    },
)


# 18. Loads of different amplitude and phase but one shape (the IL compares
#     transfer functions, per newton of each track's applied load), a force
#     pair whose resultant is not its sum, and a log grid that covers the
#     10 Hz and 315 Hz bands only in part (their value: the mean over the
#     covered part).
_S_TOP = [
    ms("axle", mass=1500.0, k=395e9, damp=0.10),
    mass("sleeper", 300.0),
    spread(angle=26.6 * DEG, length=2.6, width=0.3),
    layer("ballast", thickness=0.6, rho=2100.0, E=180e6, damp=0.15),
]
model(
    "scaled_loads_partial_bands",
    """
frequency 10Hz..300Hz points=150 log
bands third-octave 10Hz..315Hz
track reference {
  mass_spring axle mass=1500kg k=395GN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=180MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 2kN
  load sleeper -600N phase=20deg
}
track with_mat {
  mass_spring axle mass=1500kg k=395GN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=180MPa damp=15%
  mat mat thickness=40mm rho=10kg/m3 s=20MN/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 500N phase=45deg
  load sleeper -150N phase=65deg
}
compare with_mat against reference
""",
    {
        "frequency": {"lo": 10.0, "hi": 300.0, "points": 150, "log": True},
        "bands": [10.0, 315.0],
        "tracks": [
            {
                "name": "reference",
                "items": _S_TOP + [rock("floor", rho=2700.0, cp=5000.0)],
                "loads": [load("axle", 2000.0), load("sleeper", -600.0, 20 * DEG)],
            },
            {
                "name": "with_mat",
                "items": _S_TOP
                + [
                    mat("mat", thickness=0.04, rho=10.0, s=20e6, damp=0.15),
                    rock("floor", rho=2700.0, cp=5000.0),
                ],
                "loads": [load("axle", 500.0, 45 * DEG), load("sleeper", -150.0, 65 * DEG)],
            },
        ],
        "comparisons": [{"tracks": ["with_mat"], "reference": "reference"}],
    },
)


# --------------------------------------------------------------------------
# comparison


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


def main() -> int:
    passed = failed = 0
    worst = {"vec": (0.0, ""), "db": (0.0, ""), "geom": (0.0, "")}
    only = set(sys.argv[1:])
    if not only or "self" in only:
        errs = self_checks()
        if errs:
            failed += 1
            print("FAIL reference self-checks (closed forms, no tvl)")
            for e in errs:
                print(f"     {e}")
        else:
            passed += 1
            print("ok   reference self-checks (static limit, Fig. 6 closed form, angle-0 slicing, thick layer, stiff dashpot)")
    with tempfile.TemporaryDirectory(prefix="tvl-xcheck-") as tmp:
        for name, text, ref_model in MODELS:
            if only and name not in only:
                continue
            path = os.path.join(tmp, name + ".tvl")
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(text.lstrip("\n"))
            rep = Report()
            proc = subprocess.run([TVL_BIN, "solve", path, "--format", "json"], capture_output=True, text=True)
            if proc.returncode != 0:
                rep.errors.append(f"tvl exited {proc.returncode}: {proc.stderr.strip()[:2000]}")
            else:
                try:
                    out = json.loads(proc.stdout)
                    ref = solve_model(ref_model)
                    compare(out, ref, rep)
                except Exception as exc:  # a crash in the comparison is a failure too
                    rep.errors.append(f"{type(exc).__name__}: {exc}")
            w = rep.worst
            summary = f"vec {w['vec'][0]:.2e}  dB {w['db'][0]:.2e}  geom {w['geom'][0]:.2e}"
            if rep.errors:
                failed += 1
                print(f"FAIL {name}: {summary}")
                for e in rep.errors[:20]:
                    print(f"     {e}")
                if len(rep.errors) > 20:
                    print(f"     ... {len(rep.errors) - 20} more")
            else:
                passed += 1
                print(f"ok   {name}: {summary}")
            for cat in worst:
                if w[cat][0] >= worst[cat][0]:
                    worst[cat] = (w[cat][0], f"{name}: {w[cat][1]}")
    for cat, label in (("vec", "complex vectors (relative)"), ("db", "dB values (absolute)"), ("geom", "grid/depth/area")):
        print(f"worst {label}: {worst[cat][0]:.3e} at {worst[cat][1]}")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
