"""Cross-check models 14-18: numerical regimes, the paper's Table 1, and scaled loads.

Stiff thin layers at low frequency (kappa h -> 0), a slab on bearings, a thick
damped layer in the far (radiation) regime, the paper's Table 1 / Fig. 5 on 600
log-spaced points, and loads of different amplitude and phase but one shape on a
grid that covers its outer bands only in part.

Each model is (name, tvl text, reference dict in SI values); see cross_check.py.
"""

from __future__ import annotations

from ref_dicts import DEG, collector, layer, load, mass, mat, ms, rock, spread, spring

MODELS: list = []
model = collector(MODELS)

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
