//! Four f64 lanes as one value, for the lane kernel of [`super::lanes`]: [`Avx`] holds them in
//! one 256-bit AVX register and each operation is one AVX instruction; [`Portable`] holds them
//! in an array and loops over the lanes (the build for CPUs without AVX2, and off x86-64).
//!
//! Why a type of our own rather than arrays or a SIMD crate: the kernel written on `[f64; 4]`
//! arrays left the vectorising to LLVM's SLP pass, which split much of it into 128-bit halves,
//! scalar lanes and shuffles (in one build 827 256-bit against 479 128-bit and 162 scalar
//! arithmetic instructions, 1,200 shuffles); portable `std::simd` is not stable, and the SIMD
//! crates choose their instruction set when the crate is compiled, not at run time as this
//! kernel must (see [`crate::cpu`]).
//!
//! Every operation is the IEEE operation of the scalar kernel, lane by lane: add, subtract,
//! multiply, divide and square root correctly rounded, no fused multiply-add, so the two types
//! give the same bits as `f64` arithmetic in the same order.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Four f64 lanes and the operations the lane kernel needs, each the per-lane IEEE operation.
pub trait F64x4:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// One flag per lane.
    type Mask: Mask;
    /// All lanes `x`.
    fn splat(x: f64) -> Self;
    /// Lanes in array order.
    fn new(a: [f64; 4]) -> Self;
    /// The lanes in order.
    fn to_array(self) -> [f64; 4];
    /// Square root (correctly rounded).
    fn sqrt(self) -> Self;
    /// Larger of the two per lane; the lanes must not be NaN (where `f64::max` and the
    /// instruction differ).
    fn max(self, o: Self) -> Self;
    /// `self > o` (false where either is NaN).
    fn gt(self, o: Self) -> Self::Mask;
    /// `self <= o` (false where either is NaN).
    fn le(self, o: Self) -> Self::Mask;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> Self::Mask;
    /// `a` in the lanes of `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
}

/// Per-lane flags of an [`F64x4`].
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// From one flag per lane.
    fn from_bools(b: [bool; 4]) -> Self;
    /// One flag per lane.
    fn to_bools(self) -> [bool; 4];
    /// Any lane set.
    fn any(self) -> bool;
    /// All lanes set.
    fn all(self) -> bool;
}

/// The portable lanes: an array and a loop per operation.
#[derive(Clone, Copy, Debug)]
pub struct Portable([f64; 4]);

/// Flags of [`Portable`].
#[derive(Clone, Copy, Debug)]
pub struct Flags([bool; 4]);

macro_rules! portable_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Portable {
            type Output = Portable;
            #[inline(always)]
            fn $f(self, o: Portable) -> Portable {
                Portable(std::array::from_fn(|l| self.0[l] $op o.0[l]))
            }
        }
    };
}
portable_op!(Add, add, +);
portable_op!(Sub, sub, -);
portable_op!(Mul, mul, *);
portable_op!(Div, div, /);

impl Neg for Portable {
    type Output = Portable;
    #[inline(always)]
    fn neg(self) -> Portable {
        Portable(self.0.map(|a| -a))
    }
}

impl F64x4 for Portable {
    type Mask = Flags;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Portable([x; 4])
    }
    #[inline(always)]
    fn new(a: [f64; 4]) -> Self {
        Portable(a)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        self.0
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Portable(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Portable(std::array::from_fn(|l| self.0[l].max(o.0[l])))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Flags {
        Flags(std::array::from_fn(|l| self.0[l] > o.0[l]))
    }
    #[inline(always)]
    fn le(self, o: Self) -> Flags {
        Flags(std::array::from_fn(|l| self.0[l] <= o.0[l]))
    }
    #[inline(always)]
    fn is_finite(self) -> Flags {
        Flags(self.0.map(f64::is_finite))
    }
    #[inline(always)]
    fn select(m: Flags, a: Self, b: Self) -> Self {
        Portable(std::array::from_fn(
            |l| if m.0[l] { a.0[l] } else { b.0[l] },
        ))
    }
}

impl BitAnd for Flags {
    type Output = Flags;
    #[inline(always)]
    fn bitand(self, o: Flags) -> Flags {
        Flags(std::array::from_fn(|l| self.0[l] & o.0[l]))
    }
}

impl BitOr for Flags {
    type Output = Flags;
    #[inline(always)]
    fn bitor(self, o: Flags) -> Flags {
        Flags(std::array::from_fn(|l| self.0[l] | o.0[l]))
    }
}

impl Not for Flags {
    type Output = Flags;
    #[inline(always)]
    fn not(self) -> Flags {
        Flags(self.0.map(|b| !b))
    }
}

impl Mask for Flags {
    #[inline(always)]
    fn from_bools(b: [bool; 4]) -> Self {
        Flags(b)
    }
    #[inline(always)]
    fn to_bools(self) -> [bool; 4] {
        self.0
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.iter().any(|&b| b)
    }
    #[inline(always)]
    fn all(self) -> bool {
        self.0.iter().all(|&b| b)
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::Avx;

/// The AVX lanes. Their operations execute AVX instructions, so values of these types exist
/// only inside functions compiled with AVX2 enabled that run where AVX2 was detected (the
/// `avx2_build` of [`super::lanes::batch`]); the methods are `#[inline(always)]` so that they
/// compile into that function's body. The operations are safe functions, sound only under that
/// rule, which is why this module is private to the crate.
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{F64x4, Mask};
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// Four f64 in one 256-bit register.
    #[derive(Clone, Copy, Debug)]
    pub struct Avx(__m256d);

    /// All bits set in the lanes that are on (the compare instructions' result).
    #[derive(Clone, Copy, Debug)]
    pub struct AvxMask(__m256d);

    macro_rules! avx_op {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for Avx {
                type Output = Avx;
                #[inline(always)]
                fn $f(self, o: Avx) -> Avx {
                    // SAFETY: see the module: only reached where AVX2 is present.
                    Avx(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    avx_op!(Add, add, _mm256_add_pd);
    avx_op!(Sub, sub, _mm256_sub_pd);
    avx_op!(Mul, mul, _mm256_mul_pd);
    avx_op!(Div, div, _mm256_div_pd);

    impl Neg for Avx {
        type Output = Avx;
        #[inline(always)]
        fn neg(self) -> Avx {
            // The sign bit flipped, as f64 negation.
            // SAFETY: see the module.
            Avx(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl F64x4 for Avx {
        type Mask = AvxMask;
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: see the module.
            Avx(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn new(a: [f64; 4]) -> Self {
            // SAFETY: see the module; the pointer reads four f64 of `a`.
            Avx(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut a = [0.0; 4];
            // SAFETY: see the module; the pointer writes four f64 of `a`.
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
            a
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: see the module.
            Avx(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // SAFETY: see the module.
            Avx(unsafe { _mm256_max_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn gt(self, o: Self) -> AvxMask {
            // Ordered, non-signalling: false where either is NaN, as `>`.
            // SAFETY: see the module.
            AvxMask(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn le(self, o: Self) -> AvxMask {
            // SAFETY: see the module.
            AvxMask(unsafe { _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn is_finite(self) -> AvxMask {
            // |x| < infinity: false for both infinities and NaN.
            // SAFETY: see the module.
            unsafe {
                let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0);
                AvxMask(_mm256_cmp_pd::<_CMP_LT_OQ>(
                    abs,
                    _mm256_set1_pd(f64::INFINITY),
                ))
            }
        }
        #[inline(always)]
        fn select(m: AvxMask, a: Self, b: Self) -> Self {
            // SAFETY: see the module.
            Avx(unsafe { _mm256_blendv_pd(b.0, a.0, m.0) })
        }
    }

    macro_rules! mask_op {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for AvxMask {
                type Output = AvxMask;
                #[inline(always)]
                fn $f(self, o: AvxMask) -> AvxMask {
                    // SAFETY: see the module.
                    AvxMask(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    mask_op!(BitAnd, bitand, _mm256_and_pd);
    mask_op!(BitOr, bitor, _mm256_or_pd);

    impl Not for AvxMask {
        type Output = AvxMask;
        #[inline(always)]
        fn not(self) -> AvxMask {
            // SAFETY: see the module.
            AvxMask(unsafe { _mm256_xor_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
        }
    }

    impl Mask for AvxMask {
        #[inline(always)]
        fn from_bools(b: [bool; 4]) -> Self {
            let m = |on: bool| if on { -1 } else { 0 };
            // SAFETY: see the module.
            AvxMask(unsafe {
                _mm256_castsi256_pd(_mm256_setr_epi64x(m(b[0]), m(b[1]), m(b[2]), m(b[3])))
            })
        }
        #[inline(always)]
        fn to_bools(self) -> [bool; 4] {
            // SAFETY: see the module.
            let bits = unsafe { _mm256_movemask_pd(self.0) };
            std::array::from_fn(|l| bits & (1 << l) != 0)
        }
        #[inline(always)]
        fn any(self) -> bool {
            // SAFETY: see the module.
            unsafe { _mm256_movemask_pd(self.0) != 0 }
        }
        #[inline(always)]
        fn all(self) -> bool {
            // SAFETY: see the module.
            unsafe { _mm256_movemask_pd(self.0) == 0b1111 }
        }
    }
}
