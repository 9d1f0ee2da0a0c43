"""Cross-check models 9-13: grids, bands and comparisons between tracks.

Top-level and per-track `frequency`/`bands` statements, insertion losses of
several alternatives against one reference (the paper's Table 2), the coupling
choice compared, bare SI numbers, and loads given on a component's name or on a
node's name.

Each model is (name, tvl text, reference dict in SI values); see cross_check.py.
"""

from __future__ import annotations

from ref_dicts import DEG, collector, layer, load, mass, mat, ms, rock, spread, spring

MODELS: list = []
model = collector(MODELS)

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
