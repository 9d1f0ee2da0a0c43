"""Cross-check models 1-8: the shapes of a chain and the alternatives of each parameter.

Where the spread sits (top, after the wagon, mid-chain), rigid and dashpot
coupling, exact slicing at angle 0, massless parts (a massless mat, a nearly
massless ballast as in the paper's Fig. 6), springs given k or s, and the units
an engineer writes (kN/mm, t/m3, km/s, g/cm3, MN, rad, ...).

Each model is (name, tvl text, reference dict in SI values); see cross_check.py.
"""

from __future__ import annotations

from ref_dicts import DEG, collector, layer, load, mass, mat, ms, rock, spread, spring

MODELS: list = []
model = collector(MODELS)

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
