//! Run-time CPU dispatch for the hot kernels: the default x86-64 target compiles them for SSE2
//! (4 f32 / 2 f64 lanes); where the CPU has AVX2 the same body, compiled with AVX2 enabled,
//! runs 8 / 4 lanes wide. Both builds perform the same IEEE operations in the same order (Rust
//! never contracts a * b + c into a fused multiply-add on its own), so they give the same bits.

/// Whether this CPU has AVX2 (detected at run time; false off x86-64). Cheap (a cached flag);
/// kernels that loop read it once before the loop.
#[inline]
pub fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Defines `fn $name(args) -> ret` that runs `$body(args)` compiled with AVX2 enabled when
/// `$wide` holds, else the portable build of `$body` (which should be `#[inline(always)]` so
/// that each build compiles its own copy). Extra parameters after `;` belong to the dispatcher
/// only (e.g. the `wide` flag a loop read once with [`has_avx2`]); `$wide` must hold only where
/// AVX2 is present.
macro_rules! avx2_dispatch {
    (
        $(#[$m:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(; $xarg:ident: $xty:ty)? $(,)?)
            $(-> $ret:ty)? => $body:path, if $wide:expr
    ) => {
        $(#[$m])*
        #[inline]
        #[allow(clippy::too_many_arguments)]
        $vis fn $name($($arg: $ty,)* $($xarg: $xty)?) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                #[allow(clippy::too_many_arguments)]
                fn avx2_build($($arg: $ty),*) $(-> $ret)? {
                    $body($($arg),*)
                }
                if $wide {
                    // SAFETY: the dispatcher's condition holds only where AVX2 was detected.
                    return unsafe { avx2_build($($arg),*) };
                }
            }
            $body($($arg),*)
        }
    };
}
pub(crate) use avx2_dispatch;

/// Run `f` with subnormal floats flushed to zero on this thread: the x86 MXCSR register's
/// flush-to-zero (FTZ, bit 15: subnormal results become 0) and denormals-are-zero (DAZ, bit 6:
/// subnormal inputs read as 0) bits set, and the register restored afterwards (Intel 64 and
/// IA-32 Architectures Software Developer's Manual, vol. 1, sec. 10.2.3). A field that
/// evaporates by a factor each step decays toward 0 through the subnormal range, where x86
/// cores take a microcode assist per operation (on the order of 100 cycles); with the bits set
/// the same sweep stays at full speed and every value that would have been below
/// `f32::MIN_POSITIVE` (1.2e-38) is 0 instead. The same on every thread, so results still do
/// not depend on the thread count. A plain call off x86-64.
#[inline]
pub fn without_subnormals<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    // The intrinsics are deprecated in favour of inline assembly for general use (changing
    // MXCSR under code that does not expect it); here the change is scoped to `f` and undone
    // before returning, and SSE2 is part of the x86-64 baseline.
    #[allow(deprecated)]
    {
        use std::arch::x86_64::{_mm_getcsr, _mm_setcsr};
        const FTZ_DAZ: u32 = (1 << 15) | (1 << 6);
        // SAFETY: reading and writing MXCSR is always valid on x86-64 (SSE2 baseline); only
        // the FTZ and DAZ bits change, and the old value is restored.
        let old = unsafe { _mm_getcsr() };
        // SAFETY: as above.
        unsafe { _mm_setcsr(old | FTZ_DAZ) };
        let r = f();
        // SAFETY: as above.
        unsafe { _mm_setcsr(old) };
        r
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        f()
    }
}
