//! The Rust SDK in-process: `export_plugin!` in this test binary, its
//! descriptor read back by the host's checks, and panics caught at the
//! boundary.

mod common;

use std::path::Path;

use common::RESERVED;
use tvl_plugin::abi::{self, Dimension, STATUS_OUT_OF_RANGE, STATUS_PANIC};
use tvl_plugin::host::{self, PluginError, StiffnessError};
use tvl_plugin::{Complex, ComponentKind, DynamicStiffness, KindError, Param};

/// A slab of modulus E: K = (E·A/h)·[[1, −1], [−1, 1]]; needs an area.
struct Slab;

impl ComponentKind for Slab {
    const NAME: &'static str = "slab";
    const DOC: &'static str = "an elastic slab, static";
    const HAS_THICKNESS: bool = true;
    const PARAMS: &'static [Param] = &[
        Param::required("thickness", Dimension::LENGTH, "slab thickness").greater_than(0.0),
        Param::required("E", Dimension::PRESSURE, "Young's modulus").greater_than(0.0),
        Param::optional("slices", Dimension::DIMENSIONLESS, 1.0, "slices").at_least(1.0).at_most(100.0).integer(),
    ];
    fn stiffness(values: &[f64], _omega: f64, area: f64, _depth: f64) -> Result<DynamicStiffness, KindError> {
        let &[h, e, _] = values else { unreachable!() };
        if area.is_nan() {
            return Err(KindError::out_of_range("a slab needs a `spread` above it"));
        }
        Ok(DynamicStiffness::spring(Complex::real(e * area / h)))
    }
}

/// Panics, or fails with a bare message.
struct Boom;

impl ComponentKind for Boom {
    const NAME: &'static str = "boom";
    const DOC: &'static str = "";
    const PARAMS: &'static [Param] = &[];
    fn stiffness(_: &[f64], omega: f64, _: f64, _: f64) -> Result<DynamicStiffness, KindError> {
        if omega < 0.0 {
            return Err("negative frequency".into());
        }
        let v: Vec<f64> = Vec::new();
        Ok(DynamicStiffness::spring(Complex::real(v[omega as usize])))
    }
}

tvl_plugin::export_plugin! {
    name: "sdk-test",
    version: "9.9.9",
    kinds: [Slab, Boom],
}

fn loaded() -> host::LoadedPlugin {
    let d = tvl_plugin_entry();
    assert!(!d.is_null());
    // SAFETY: the descriptor of this binary's own entry, static for its life.
    unsafe { host::read_descriptor(Path::new("<in-process>"), d, RESERVED) }.unwrap()
}

#[test]
fn the_descriptor_passes_the_host_checks() {
    let d = tvl_plugin_entry();
    assert_eq!(d, tvl_plugin_entry(), "built once");
    // SAFETY: as in `loaded`.
    let raw = unsafe { *d };
    assert_eq!(raw.abi_version, abi::ABI_VERSION);
    assert_eq!(raw.struct_size as usize, size_of::<abi::TvlPluginDescriptor>());

    let p = loaded();
    assert_eq!((p.name.as_str(), p.version.as_str()), ("sdk-test", "9.9.9"));
    let slab = &p.kinds[0];
    assert_eq!((slab.name.as_str(), slab.doc.as_str()), ("slab", "an elastic slab, static"));
    assert!(slab.has_thickness);
    let t = &slab.params[0];
    assert!(t.required() && t.min_exclusive && t.dimension == Dimension::LENGTH);
    let n = &slab.params[2];
    assert!(n.integer && n.default == Some(1.0) && n.range_text() == "[1, 100]");
    assert_eq!(slab.params[1].dimension, Dimension::PRESSURE);
    assert_eq!(p.kinds[1].name, "boom");
    assert!(p.kinds[1].params.is_empty() && !p.kinds[1].has_thickness);
}

#[test]
fn stiffness_and_errors_through_the_abi() {
    let p = loaded();
    let slab = &p.kinds[0];
    let k = slab.stiffness(&[0.5, 100e6, 1.0], 10.0, 2.0, 0.25).unwrap();
    assert_eq!(k, [(4e8, 0.0), (-4e8, -0.0), (-4e8, -0.0), (4e8, 0.0)]);
    let e = slab.stiffness(&[0.5, 100e6, 1.0], 10.0, f64::NAN, f64::NAN).unwrap_err();
    assert_eq!(
        e,
        StiffnessError::Status { code: STATUS_OUT_OF_RANGE, message: "a slab needs a `spread` above it".into() }
    );
    let boom = &p.kinds[1];
    let e = boom.stiffness(&[], -1.0, 1.0, 0.0).unwrap_err();
    assert_eq!(e, StiffnessError::Status { code: 1, message: "negative frequency".into() });
}

#[test]
fn a_panic_becomes_status_4_in_process_too() {
    let p = loaded();
    let e = p.kinds[1].stiffness(&[], 3.0, 1.0, 0.0).unwrap_err();
    let StiffnessError::Status { code, message } = &e else { panic!("{e:?}") };
    assert_eq!(*code, STATUS_PANIC);
    assert!(message.starts_with("panicked: index out of bounds"), "{message}");
}

#[test]
fn reserved_names_apply_to_sdk_plugins() {
    let d = tvl_plugin_entry();
    // SAFETY: as in `loaded`.
    let e = unsafe { host::read_descriptor(Path::new("x"), d, &["boom"]) }.unwrap_err();
    assert_eq!(e, PluginError::ReservedKind { kind: "boom".into() });
}

#[test]
fn a_name_with_a_nul_byte_gives_a_null_descriptor() {
    use tvl_plugin::sdk::__private::{entry, DescriptorCell, KindSpec};
    static CELL: DescriptorCell = DescriptorCell::new();
    assert!(entry(&CELL, "bad\0name", "1", Vec::new).is_null());
    static CELL2: DescriptorCell = DescriptorCell::new();
    assert!(!entry(&CELL2, "good", "1", || vec![KindSpec::of::<Slab>()]).is_null());
}

#[test]
fn a_message_longer_than_the_buffer_is_cut_at_a_char_boundary() {
    struct Long;
    impl ComponentKind for Long {
        const NAME: &'static str = "long";
        const DOC: &'static str = "";
        const PARAMS: &'static [Param] = &[];
        fn stiffness(_: &[f64], _: f64, _: f64, _: f64) -> Result<DynamicStiffness, KindError> {
            Err(KindError::internal("ω".repeat(2000)))
        }
    }
    use tvl_plugin::sdk::__private::{entry, DescriptorCell, KindSpec};
    static CELL: DescriptorCell = DescriptorCell::new();
    let d = entry(&CELL, "long", "1", || vec![KindSpec::of::<Long>()]);
    // SAFETY: a descriptor built by the SDK, leaked, valid forever.
    let p = unsafe { host::read_descriptor(Path::new("x"), d, RESERVED) }.unwrap();
    let StiffnessError::Status { code: 3, message } = p.kinds[0].stiffness(&[], 1.0, 1.0, 0.0).unwrap_err() else {
        panic!()
    };
    // 1023 bytes fit before the NUL; 'ω' is 2 bytes, so 511 of them
    assert_eq!(message, "ω".repeat(511));
}

#[test]
fn complex_arithmetic() {
    let a = Complex::new(3.0, 4.0);
    assert_eq!(a.abs(), 5.0);
    let q = a / Complex::new(1.0, 2.0);
    assert!((q.re - 2.2).abs() < 1e-15 && (q.im + 0.4).abs() < 1e-15, "{q:?}");
    let q = Complex::new(1e300, 1e300) / Complex::new(1e300, 1e300);
    assert!((q.re - 1.0).abs() < 1e-15 && q.im.abs() < 1e-15, "no overflow: {q:?}");
    let r = Complex::new(-4.0, 0.0).sqrt();
    assert!(r.re.abs() < 1e-15 && (r.im - 2.0).abs() < 1e-15);
    let i = Complex::I.powf(0.5);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!((i.re - h).abs() < 1e-15 && (i.im - h).abs() < 1e-15);
    assert_eq!(Complex::ZERO.powf(0.7), Complex::ZERO);
    assert_eq!(a * a.conj(), Complex::real(25.0));
    assert_eq!(2.0 * a - a, a);
    assert_eq!(DynamicStiffness::spring(a).to_pairs()[1], (-3.0, -4.0));
}
