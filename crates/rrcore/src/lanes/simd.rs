//! Runtime CPU dispatch: one build runs everywhere and uses the widest vectors the CPU has.
//!
//! The kernels are generic `#[inline(always)]` code over [`crate::lanes::real::Lanes`]; [`dispatch`]
//! calls them from a function compiled for AVX-512 or AVX2 when the CPU supports it, so the
//! same source is vectorized for each target. No kernel fuses multiply-add except the
//! polynomial `sin_cos`, whose fused operation is correctly rounded on every path, so the
//! result bits do not depend on the path taken. `RRPLANE_SIMD=baseline|avx2|avx512` forces a path
//! (for benchmarks and tests); an unsupported request falls back to what the CPU has.
//!
//! The one fused operation, the polynomial `sin_cos`'s multiply-add, is fused only where the
//! CPU has FMA ([`fused`]): without it (an x86-64 before Haswell) the baseline uses separate
//! multiplies and adds, not libm's software `fma`; its bits may then differ in the last place
//! from an FMA machine's. `RRPLANE_SIMD=nofma` forces that path on any CPU (tests, benches).

use std::sync::OnceLock;

/// The instruction sets a kernel can be compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// x86-64 with AVX-512F/DQ.
    Avx512,
    /// x86-64 with AVX2 and FMA.
    Avx2,
    /// Whatever the build targets (SSE2 on x86-64, NEON on aarch64).
    Baseline,
}

impl Isa {
    /// Lower-case name, as `RRPLANE_SIMD` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Baseline => "baseline",
        }
    }
}

fn supported() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512dq") {
            return Isa::Avx512;
        }
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return Isa::Avx2;
        }
    }
    Isa::Baseline
}

/// The path [`dispatch`] takes on this machine (detected once).
pub fn isa() -> Isa {
    static ISA: OnceLock<Isa> = OnceLock::new();
    *ISA.get_or_init(|| {
        let best = supported();
        let rank = |i: Isa| match i {
            Isa::Baseline => 0,
            Isa::Avx2 => 1,
            Isa::Avx512 => 2,
        };
        let wanted = match std::env::var("RRPLANE_SIMD").as_deref() {
            Ok("baseline" | "nofma") => Isa::Baseline,
            Ok("avx2") => Isa::Avx2,
            _ => best,
        };
        if rank(wanted) <= rank(best) {
            wanted
        } else {
            best
        }
    })
}

/// Whether the polynomial `sin_cos` fuses its multiply-adds (decided once per process, so
/// every thread computes the same bits): where the CPU has hardware FMA (x86-64 with the
/// `fma` feature; aarch64 and other targets, whose `mul_add` is an instruction or a correct
/// libm), unless `RRPLANE_SIMD=nofma` asks for separate multiplies and adds.
#[inline(always)]
pub fn fused() -> bool {
    static FUSED: OnceLock<bool> = OnceLock::new();
    *FUSED.get_or_init(|| {
        if std::env::var("RRPLANE_SIMD").as_deref() == Ok("nofma") {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        {
            is_x86_feature_detected!("fma")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            true
        }
    })
}

/// A piece of work compiled once per instruction set. Implementations mark `run` as
/// `#[inline(always)]` so that its body is compiled inside the dispatched function, with that
/// function's target features (a closure would be compiled on its own, for the baseline).
pub trait Kernel {
    /// What the work returns.
    type Output;
    /// Does the work.
    fn run(self) -> Self::Output;
}

/// Runs `k` compiled for the best instruction set available (see the module docs).
#[inline(always)]
#[allow(unsafe_code)]
pub fn dispatch<K: Kernel>(k: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        match isa() {
            // SAFETY: `isa()` returns these only when the CPU reports the features.
            Isa::Avx512 => return unsafe { avx512(k) },
            Isa::Avx2 => return unsafe { avx2(k) },
            Isa::Baseline => {}
        }
    }
    baseline(k)
}

/// The baseline path, out of line like the others: one kernel per frame.
#[inline(never)]
fn baseline<K: Kernel>(k: K) -> K::Output {
    k.run()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
#[allow(unsafe_code)]
unsafe fn avx512<K: Kernel>(k: K) -> K::Output {
    k.run()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(unsafe_code)]
unsafe fn avx2<K: Kernel>(k: K) -> K::Output {
    k.run()
}
