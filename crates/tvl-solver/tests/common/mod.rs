//! IR builders for the solver tests: tracks are built directly as checked IR
//! (the parser is not a dependency of these tests).
#![allow(dead_code)]

use tvl_parser::ir::*;
use tvl_solver::kinds::layer::Layer;
use tvl_solver::kinds::mass::Mass;
use tvl_solver::kinds::mass_spring::MassSpring;
use tvl_solver::kinds::mat::{Mat, MatMass};
use tvl_solver::kinds::rock::{Coupling, Rock};
use tvl_solver::kinds::spring::{Spring, Stiffness};
use tvl_solver::kinds::KindExt;

pub fn mass(m: f64) -> ComponentKind {
    ComponentKind::new(Mass { mass: m })
}

pub fn spring(k: f64, xi: f64) -> ComponentKind {
    ComponentKind::new(Spring { stiffness: Stiffness::Total(k), damping: xi })
}

pub fn spring_s(s: f64, xi: f64) -> ComponentKind {
    ComponentKind::new(Spring { stiffness: Stiffness::PerArea(s), damping: xi })
}

pub fn mass_spring(m: f64, k: f64, xi: f64) -> ComponentKind {
    ComponentKind::new(MassSpring { mass: m, k, damping: xi })
}

/// A mat given its bed modulus `s` and density `rho`.
pub fn mat(thickness: f64, s: f64, rho: f64, xi: f64) -> ComponentKind {
    ComponentKind::new(Mat { thickness, stiffness: Stiffness::PerArea(s), mass: MatMass::Density(rho), damping: xi })
}

pub fn layer(thickness: f64, rho: f64, e: f64, xi: f64) -> ComponentKind {
    layer_n(thickness, rho, e, xi, 1)
}

pub fn layer_n(thickness: f64, rho: f64, e: f64, xi: f64, sublayers: u32) -> ComponentKind {
    ComponentKind::new(Layer { thickness, rho, e, damping: xi, sublayers, slice_e: None })
}

pub fn rock(rho: f64, cp: f64) -> ComponentKind {
    ComponentKind::new(Rock { rho, cp, coupling: Coupling::Rigid })
}

pub fn rock_dashpot(rho: f64, cp: f64) -> ComponentKind {
    ComponentKind::new(Rock { rho, cp, coupling: Coupling::Dashpot })
}

#[allow(dead_code)]
pub fn rock_cone(rho: f64, cp: f64, nu: f64) -> ComponentKind {
    ComponentKind::new(Rock { rho, cp, coupling: Coupling::Cone { nu } })
}

/// Builds a [`Track`] top to bottom, naming nodes as the parser does.
#[derive(Debug, Clone)]
pub struct TrackBuilder {
    track: Track,
    node: usize,
    next_source: u32,
}

impl TrackBuilder {
    pub fn new(name: &str) -> TrackBuilder {
        TrackBuilder {
            track: Track {
                name: name.to_string(),
                source: SourceId(0),
                grid: Grid::default(),
                bands: Bands::default(),
                spread: None,
                components: vec![],
                nodes: vec![],
                loads: vec![],
            },
            node: 0,
            next_source: 1,
        }
    }

    fn source(&mut self) -> SourceId {
        self.next_source += 1;
        SourceId(self.next_source - 1)
    }

    /// `spread angle=… length=… width=…` before the next component.
    pub fn spread(mut self, angle_deg: f64, length: f64, width: f64) -> TrackBuilder {
        let source = self.source();
        self.track.spread = Some(Spread {
            angle: angle_deg.to_radians(),
            length,
            width,
            before_component: self.track.components.len(),
            shape: SpreadShape::Prism,
            source,
        });
        self
    }

    /// `spread … shape=cone` before the next component.
    pub fn cone_spread(mut self, angle_deg: f64, length: f64, width: f64) -> TrackBuilder {
        self = self.spread(angle_deg, length, width);
        if let Some(s) = self.track.spread.as_mut() {
            s.shape = SpreadShape::Cone;
        }
        self
    }

    pub fn add(mut self, name: &str, kind: ComponentKind) -> TrackBuilder {
        let source = self.source();
        if self.track.nodes.len() == self.node {
            self.track.nodes.push(name.to_string());
        }
        if let Some(&Layer { sublayers, .. }) = kind.get::<Layer>() {
            for i in 1..sublayers {
                self.track.nodes.push(format!("{name}_{i}"));
            }
        }
        let added = kind.added_nodes();
        self.track.components.push(Component { name: name.to_string(), source, node: self.node, kind });
        self.node += added;
        self
    }

    /// `load NAME AMPLITUDE phase=…`.
    pub fn load_phase(mut self, component: &str, amplitude: f64, phase: f64) -> TrackBuilder {
        let source = self.source();
        let (ci, c) =
            self.track.components.iter().enumerate().find(|(_, c)| c.name == component).expect("load on a component");
        let node = c.node;
        self.track.loads.push(Load { component: ci, node, amplitude, phase, source });
        self
    }

    pub fn load(self, component: &str, amplitude: f64) -> TrackBuilder {
        self.load_phase(component, amplitude, 0.0)
    }

    pub fn grid(mut self, grid: Grid) -> TrackBuilder {
        self.track.grid = grid;
        self
    }

    pub fn bands(mut self, first: i32, last: i32) -> TrackBuilder {
        self.track.bands = Bands { first, last };
        self
    }

    pub fn build(self) -> Track {
        assert_eq!(self.track.nodes.len(), self.node + 1, "a track ends with a rock");
        self.track
    }
}

/// The paper's Table 1: wagon, unsprung mass, two ballast layers, optionally a mat,
/// rock; 1 kN on the unsprung mass; spread 26.6° under a 2.6 m × 0.3 m sleeper.
pub fn table1(with_mat: bool) -> Track {
    let mut b = TrackBuilder::new(if with_mat { "mat" } else { "reference" })
        .add("wagon", mass_spring(22_500.0, 8e6, 0.10))
        .add("axle", mass_spring(1_500.0, 395e9, 0.10))
        .spread(26.6, 2.6, 0.3)
        .add("ballast_top", layer(0.3, 2100.0, 200e6, 0.15))
        .add("ballast_bottom", layer(0.3, 2100.0, 160e6, 0.15));
    if with_mat {
        b = b.add("mat", mat(0.04, 20e6, 10.0, 0.15));
    }
    b.add("floor", rock(2700.0, 5000.0)).load("axle", 1000.0).build()
}

/// The NumPy peer's benchmark chain (bench/table2-alt3.tvl: Table 2, alternative 3).
pub fn table2_alt3() -> Track {
    let f0: f64 = 3.0;
    let k_wagon = 21_300.0 * (std::f64::consts::TAU * f0).powi(2);
    TrackBuilder::new("alt3")
        .spread(26.6, 2.6, 0.3)
        .add("wagon", mass_spring(21_300.0, k_wagon, 0.1))
        .add("axle", mass_spring(1_200.0, 5e8, 0.1))
        .add("sleeper", mass(300.0))
        .add("ballast", layer(0.6, 1800.0, 150e6, 0.15))
        .add("leca", layer(0.8, 500.0, 20e6, 0.15))
        .add("fill", layer(0.8, 1900.0, 100e6, 0.15))
        .add("mat", mat(0.085, 24e6, 500.0, 0.15))
        .add("levelling", layer(0.1, 2000.0, 150e6, 0.15))
        .add("floor", rock(2700.0, 5000.0))
        .load("axle", 1000.0)
        .build()
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: num_complex::Complex64, b: num_complex::Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

pub const TAU: f64 = std::f64::consts::TAU;

/// Solves `track` at `hz` on the reference (scalar) path.
pub fn solve_hz(track: &Track, hz: f64) -> (Vec<num_complex::Complex64>, tvl_solver::Floor) {
    let plan = tvl_solver::Plan::new(track).expect("plan");
    let mut work = plan.work();
    let r = plan.solve_at(TAU * hz, &mut work).expect("solve");
    (r.displacement.to_vec(), r.floor)
}

/// The sum of a track's loads as a complex force.
pub fn total_load(track: &Track) -> num_complex::Complex64 {
    track.loads.iter().map(|l| num_complex::Complex64::from_polar(l.amplitude, l.phase)).sum()
}

/// Proptest settings for this crate: `cases` cases from a fixed seed (so CI is
/// reproducible), no regression files.
pub fn proptest_config(cases: u32) -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x7e1_2005),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}
