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
