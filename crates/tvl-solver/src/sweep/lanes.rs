//! The arithmetic of a block: a complex number per lane ([`Cx`]) as a
//! structure of arrays the compiler vectorises, in one of two rounding
//! modes ([`Plain`] as the scalar path rounds, [`Fused`] with one rounding
//! per multiply–add where the target has FMA).

use std::marker::PhantomData;
use std::ops::{Add, Mul, Neg, Sub};

use num_complex::Complex64;

use super::LANES;
use crate::element::Arith;

pub(crate) type Re = [f64; LANES];

/// How a block rounds a product followed by a sum: [`Plain`] (a·b, then + c,
/// two roundings) or [`Fused`] (one fused multiply–add, one rounding; only in
/// code compiled with the `fma` target feature, where it is one instruction).
pub(crate) trait Mode: Copy + std::fmt::Debug + PartialEq + 'static {
    const FUSED: bool;
    fn madd(a: f64, b: f64, c: f64) -> f64;
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Plain;

impl Mode for Plain {
    const FUSED: bool = false;
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Fused;

impl Mode for Fused {
    const FUSED: bool = true;
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

/// A complex number per lane, computed in mode `M`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub(crate) struct Cx<M: Mode = Plain> {
    pub(crate) re: Re,
    pub(crate) im: Re,
    mode: PhantomData<M>,
}

/// `[f(0), …, f(LANES − 1)]`. A plain loop rather than `std::array::from_fn`,
/// which was not always inlined: its copy outside the AVX2 block ran the
/// closures without AVX2 and FMA (the fused multiply–adds became calls).
#[inline(always)]
pub(crate) fn lanes(f: impl Fn(usize) -> f64) -> Re {
    let mut r = [0.0; LANES];
    for (l, v) in r.iter_mut().enumerate() {
        *v = f(l);
    }
    r
}

/// `[f(0), …, f(LANES − 1)]` for a per-lane condition. `std::array::from_fn`
/// here (no floating point in its closures) measured 4 % faster than the loop
/// of [`lanes`] on the peer model.
#[inline(always)]
pub(crate) fn mask(f: impl Fn(usize) -> bool) -> [bool; LANES] {
    std::array::from_fn(f)
}

/// The same storage seen in another mode (the mode is a zero-sized marker, so
/// the layouts are identical).
#[inline(always)]
pub(crate) fn in_mode<M: Mode, N: Mode>(s: &mut [Cx<M>]) -> &mut [Cx<N>] {
    // SAFETY: `Cx` is `repr(C)` and differs between modes only in a
    // `PhantomData`, so both element types have the same size, alignment and
    // field offsets; the new slice borrows the old one exclusively.
    unsafe { std::slice::from_raw_parts_mut(s.as_mut_ptr().cast::<Cx<N>>(), s.len()) }
}

impl<M: Mode> Cx<M> {
    pub(crate) const ZERO: Cx<M> = Cx { re: [0.0; LANES], im: [0.0; LANES], mode: PhantomData };

    #[inline(always)]
    pub(crate) fn new(re: Re, im: Re) -> Cx<M> {
        Cx { re, im, mode: PhantomData }
    }

    /// The same value in another mode.
    #[inline(always)]
    pub(crate) fn to<N: Mode>(self) -> Cx<N> {
        Cx::new(self.re, self.im)
    }

    #[inline(always)]
    pub(crate) fn splat(c: Complex64) -> Cx<M> {
        Cx::new([c.re; LANES], [c.im; LANES])
    }

    #[inline(always)]
    pub(crate) fn get(&self, l: usize) -> Complex64 {
        Complex64::new(self.re[l], self.im[l])
    }

    #[inline(always)]
    pub(crate) fn set(&mut self, l: usize, c: Complex64) {
        self.re[l] = c.re;
        self.im[l] = c.im;
    }

    /// self · c with c one complex number.
    #[inline(always)]
    pub(crate) fn mul_c(self, c: Complex64) -> Cx<M> {
        Cx::new(
            lanes(|l| M::madd(self.re[l], c.re, -(self.im[l] * c.im))),
            lanes(|l| M::madd(self.re[l], c.im, self.im[l] * c.re)),
        )
    }

    /// self − b·c (fused: four multiply–adds, each component rounded twice).
    #[inline(always)]
    pub(crate) fn sub_mul(self, b: Cx<M>, c: Cx<M>) -> Cx<M> {
        if !M::FUSED {
            return self - b * c;
        }
        Cx::new(
            lanes(|l| M::madd(-b.re[l], c.re[l], M::madd(b.im[l], c.im[l], self.re[l]))),
            lanes(|l| M::madd(-b.re[l], c.im[l], M::madd(-b.im[l], c.re[l], self.im[l]))),
        )
    }

    /// |re| + |im| per lane (LAPACK's CABS1, the pivot measure).
    #[inline(always)]
    pub(crate) fn cabs1(&self) -> Re {
        lanes(|l| self.re[l].abs() + self.im[l].abs())
    }

    /// Per lane `if m { a } else { b }`.
    #[inline(always)]
    pub(crate) fn select(m: &[bool; LANES], a: Cx<M>, b: Cx<M>) -> Cx<M> {
        Cx::new(lanes(|l| if m[l] { a.re[l] } else { b.re[l] }), lanes(|l| if m[l] { a.im[l] } else { b.im[l] }))
    }

    /// 1/self, and per lane whether |self|² was a normal number (so the
    /// reciprocal is accurate and the pivot not zero).
    #[inline(always)]
    pub(crate) fn recip_checked(self) -> (Cx<M>, [bool; LANES]) {
        let (r, ok) = self.inverse_norm_sqr();
        (self.conj().scale(r), ok)
    }

    /// 1/|self|² per lane, and whether |self|² was a normal number.
    #[inline(always)]
    pub(crate) fn inverse_norm_sqr(self) -> (Re, [bool; LANES]) {
        let s = lanes(|l| M::madd(self.re[l], self.re[l], self.im[l] * self.im[l]));
        let ok = mask(|l| s[l] >= f64::MIN_POSITIVE && s[l] <= f64::MAX);
        (lanes(|l| 1.0 / s[l]), ok)
    }

    #[inline(always)]
    pub(crate) fn conj(self) -> Cx<M> {
        Cx::new(self.re, lanes(|l| -self.im[l]))
    }

    /// self · r with r real per lane.
    #[inline(always)]
    pub(crate) fn scale(self, r: Re) -> Cx<M> {
        Cx::new(lanes(|l| self.re[l] * r[l]), lanes(|l| self.im[l] * r[l]))
    }

    /// self · conj(o).
    #[inline(always)]
    pub(crate) fn mul_conj(self, o: Cx<M>) -> Cx<M> {
        Cx::new(
            lanes(|l| M::madd(self.re[l], o.re[l], self.im[l] * o.im[l])),
            lanes(|l| M::madd(self.im[l], o.re[l], -(self.re[l] * o.im[l]))),
        )
    }

    /// Zero in the lanes where |re| + |im| < `tiny`.
    #[inline(always)]
    pub(crate) fn zero_below(self, tiny: f64) -> Cx<M> {
        let a = self.cabs1();
        Cx::new(
            lanes(|l| if a[l] < tiny { 0.0 } else { self.re[l] }),
            lanes(|l| if a[l] < tiny { 0.0 } else { self.im[l] }),
        )
    }

    #[inline(always)]
    pub(crate) fn sum(&self, valid: usize) -> f64 {
        (0..valid).map(|l| self.re[l] + self.im[l]).sum()
    }
}

impl<M: Mode> Add for Cx<M> {
    type Output = Cx<M>;
    #[inline(always)]
    fn add(self, o: Cx<M>) -> Cx<M> {
        Cx::new(lanes(|l| self.re[l] + o.re[l]), lanes(|l| self.im[l] + o.im[l]))
    }
}

impl<M: Mode> Sub for Cx<M> {
    type Output = Cx<M>;
    #[inline(always)]
    fn sub(self, o: Cx<M>) -> Cx<M> {
        Cx::new(lanes(|l| self.re[l] - o.re[l]), lanes(|l| self.im[l] - o.im[l]))
    }
}

impl<M: Mode> Mul for Cx<M> {
    type Output = Cx<M>;
    #[inline(always)]
    fn mul(self, o: Cx<M>) -> Cx<M> {
        Cx::new(
            lanes(|l| M::madd(self.re[l], o.re[l], -(self.im[l] * o.im[l]))),
            lanes(|l| M::madd(self.re[l], o.im[l], self.im[l] * o.re[l])),
        )
    }
}

impl<M: Mode> Mul<f64> for Cx<M> {
    type Output = Cx<M>;
    #[inline(always)]
    fn mul(self, r: f64) -> Cx<M> {
        Cx::new(lanes(|l| self.re[l] * r), lanes(|l| self.im[l] * r))
    }
}

impl<M: Mode> Add<f64> for Cx<M> {
    type Output = Cx<M>;
    #[inline(always)]
    fn add(self, r: f64) -> Cx<M> {
        Cx::new(lanes(|l| self.re[l] + r), self.im)
    }
}

impl<M: Mode> Neg for Cx<M> {
    type Output = Cx<M>;
    #[inline(always)]
    fn neg(self) -> Cx<M> {
        Cx::new(lanes(|l| -self.re[l]), lanes(|l| -self.im[l]))
    }
}

impl<M: Mode> Arith for Cx<M> {
    #[inline(always)]
    fn mul_i(self) -> Cx<M> {
        Cx::new(lanes(|l| -self.im[l]), self.re)
    }
    #[inline(always)]
    fn recip(self) -> Cx<M> {
        self.recip_checked().0
    }
}
