//! Lanes of `f64` for the vectorised kernels, and the instruction set chosen at run time.
//!
//! The kernels ([`crate::fe::box_kernel`], [`crate::de::bond_kernel`]) are written once over
//! [`Lanes<L>`], fixed-size arrays whose arithmetic is a loop over the lanes; each kernel is
//! compiled several times inside functions with `#[target_feature]` (AVX-512, AVX2 + FMA, and
//! the x86-64 baseline SSE2), where the compiler turns the lane loops into vector instructions.
//! [`Isa::detect`] picks the widest the host runs. The shipped library therefore runs on any
//! x86-64 host (no `target-cpu=native`), at full width where the host has it.
//!
//! Every lane of a block runs the same instruction sequence, so an item's result does not
//! depend on the lane or block it is in; results differ between instruction sets (a fused
//! multiply-add rounds once) but not between runs, thread counts or partitions on one host.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The vector instruction set the kernels run with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Isa {
    /// AVX-512F (8 lanes of f64, fused multiply-add).
    Avx512,
    /// AVX2 with FMA (4 lanes).
    Avx2,
    /// What every x86-64 (or any other) host has: SSE2 on x86-64, 2 lanes, no fused multiply-add.
    Baseline,
}

impl Isa {
    /// The widest instruction set this host supports; `LAMINATED_GLASS_ISA` (`avx512`, `avx2`,
    /// `baseline`) can ask for a narrower one (to compare them), never for one the host lacks.
    pub fn detect() -> Isa {
        let best = Isa::host_best();
        let asked = std::env::var("LAMINATED_GLASS_ISA").ok().and_then(|v| match v.to_ascii_lowercase().as_str() {
            "avx512" => Some(Isa::Avx512),
            "avx2" => Some(Isa::Avx2),
            "baseline" => Some(Isa::Baseline),
            _ => None,
        });
        match asked {
            Some(a) if a.lanes() <= best.lanes() => a,
            _ => best,
        }
    }

    /// Every instruction set this host runs, widest first.
    pub fn available() -> Vec<Isa> {
        let best = Isa::host_best().lanes();
        [Isa::Avx512, Isa::Avx2, Isa::Baseline].into_iter().filter(|i| i.lanes() <= best).collect()
    }

    #[cfg(target_arch = "x86_64")]
    fn host_best() -> Isa {
        if std::arch::is_x86_feature_detected!("avx512f") {
            Isa::Avx512
        } else if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            Isa::Avx2
        } else {
            Isa::Baseline
        }
    }

    #[cfg(not(target_arch = "x86_64"))]
    fn host_best() -> Isa {
        Isa::Baseline
    }

    /// Lanes per block: items processed side by side.
    pub fn lanes(self) -> usize {
        match self {
            Isa::Avx512 => 8,
            Isa::Avx2 => 4,
            Isa::Baseline => 2,
        }
    }
}

/// L values processed side by side.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// All lanes zero.
    pub const ZERO: Self = Lanes([0.0; L]);

    /// All lanes `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        Lanes([v; L])
    }

    /// self * b + c, fused (one rounding) if `FMA`: only inside functions compiled with the FMA
    /// feature, where it is one instruction (elsewhere it would be a library call).
    #[inline(always)]
    pub fn mul_add<const FMA: bool>(self, b: Self, c: Self) -> Self {
        let mut out = [0.0; L];
        for l in 0..L {
            out[l] = if FMA { self.0[l].mul_add(b.0[l], c.0[l]) } else { self.0[l] * b.0[l] + c.0[l] };
        }
        Lanes(out)
    }

    /// Lane l = f(l): a short loop the compiler unrolls, so the lanes are built in registers.
    #[inline(always)]
    pub fn gather(f: impl Fn(usize) -> f64) -> Self {
        let mut out = [0.0; L];
        for l in 0..L {
            out[l] = f(l);
        }
        Lanes(out)
    }

    /// Lanes `s[0..L]`: one (unaligned) vector load.
    #[inline(always)]
    pub fn load(s: &[f64]) -> Self {
        Lanes(s[..L].try_into().expect("L values"))
    }

    /// Lane-wise maximum.
    #[inline(always)]
    pub fn max(self, b: Self) -> Self {
        let mut out = [0.0; L];
        for l in 0..L {
            out[l] = self.0[l].max(b.0[l]);
        }
        Lanes(out)
    }

    /// 1 / sqrt of each lane: with AVX-512 (8 lanes and FMA, the AVX-512 variant only) the
    /// 14-bit estimate `vrsqrt14pd` refined by two Newton steps y (3 - x y^2) / 2 (14 -> 28 -> 56
    /// bits: within an ulp or two of 1 / sqrt, at a fraction of the cost of a square root and a
    /// division), elsewhere 1 / sqrt.
    #[inline(always)]
    pub fn rsqrt<const FMA: bool>(self) -> Self {
        #[cfg(target_arch = "x86_64")]
        if L == 8 && FMA {
            // SAFETY: 8 lanes with FMA is the AVX-512 variant alone (`isa_variants`), so the host
            // has AVX-512F; for L = 8, [f64; L] is [f64; 8]
            let y0 = unsafe { rsqrt14(&*(&self.0 as *const [f64; L] as *const [f64; 8])) };
            let y0 = Lanes::<L>(y0[..L].try_into().expect("8 lanes"));
            let half = self * 0.5;
            let step = |y: Self| y * (half * y).mul_add::<FMA>(-y, Lanes::splat(1.5));
            return step(step(y0));
        }
        Lanes::splat(1.0) / self.sqrt()
    }

    /// Square root of each lane.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Lanes(self.0.map(f64::sqrt))
    }

    /// Sum of the first `used` lanes, in lane order.
    #[inline(always)]
    pub fn sum(self, used: usize) -> f64 {
        self.0[..used].iter().sum()
    }
}

/// `vrsqrt14pd`: 1 / sqrt of 8 lanes to 14 bits.
///
/// # Safety
/// The host has AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn rsqrt14(x: &[f64; 8]) -> [f64; 8] {
    use std::arch::x86_64::*;
    let mut out = [0.0; 8];
    // SAFETY: unaligned loads and stores of 8 f64
    unsafe { _mm512_storeu_pd(out.as_mut_ptr(), _mm512_rsqrt14_pd(_mm512_loadu_pd(x.as_ptr()))) };
    out
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: Self) -> Self {
                let mut out = [0.0; L];
                for l in 0..L {
                    out[l] = self.0[l] $op b.0[l];
                }
                Lanes(out)
            }
        }
        impl<const L: usize> $tr<f64> for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: f64) -> Self {
                let mut out = [0.0; L];
                for l in 0..L {
                    out[l] = self.0[l] $op b;
                }
                Lanes(out)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Lanes(self.0.map(|v| -v))
    }
}

/// Defines the wider instruction-set variants of a lane kernel `generic::<L, FMA, ENERGY>`:
/// `avx512` (8 lanes, fused multiply-add) and `avx2` (4 lanes, FMA), each compiled with its
/// features enabled so that the kernel (`#[inline(always)]`) is compiled inside it (x86-64
/// only; callers pick one after [`Isa::detect`], and run `generic::<2, false, ENERGY>` for the
/// baseline).
macro_rules! isa_variants {
    ($avx512:ident, $avx2:ident => $generic:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx2,fma")]
        unsafe fn $avx512<const ENERGY: bool>($($arg: $ty),*) -> $ret {
            $generic::<8, true, ENERGY>($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn $avx2<const ENERGY: bool>($($arg: $ty),*) -> $ret {
            $generic::<4, true, ENERGY>($($arg),*)
        }
    };
}
pub(crate) use isa_variants;
