//! Runtime choice of SIMD instruction set for the step.
//!
//! The step body is compiled three times: for x86-64 with AVX-512, with AVX2, and for the
//! baseline, and the widest one the CPU supports is called. The binary therefore runs on any
//! x86-64 machine and uses AVX-512 where it exists. The three copies give bit-identical results:
//! the kernels use only IEEE `+ - * / sqrt`, comparisons and selects (see `math.rs`), and Rust
//! never fuses a multiply and an add, so a wider register changes how many lanes are computed at
//! once, never what is computed (`tests/isa.rs` checks this on every instruction set the machine
//! has).
#![allow(unsafe_code)]

use crate::plan::Plan;
use crate::step::Engine;

/// An instruction-set level the step can be compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// x86-64 baseline (SSE2), or the only level on other architectures.
    Baseline,
    /// AVX2 + FMA (x86-64-v3).
    Avx2,
    /// AVX-512 F/DQ/VL (x86-64-v4).
    Avx512,
}

impl Isa {
    /// The widest level this CPU supports (detected once).
    pub fn best() -> Isa {
        static BEST: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *BEST.get_or_init(Isa::detect)
    }

    fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512vl")
            {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }

    /// Whether this CPU can run code for this level.
    pub fn available(self) -> bool {
        match self {
            Isa::Baseline => true,
            Isa::Avx2 => matches!(Isa::best(), Isa::Avx2 | Isa::Avx512),
            Isa::Avx512 => Isa::best() == Isa::Avx512,
        }
    }

    /// Name for logs and benchmark tables.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }
}

fn steps_baseline(plan: &Plan, b: &mut Engine, n: u64) {
    for _ in 0..n {
        b.step_body(plan);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn steps_avx2(plan: &Plan, b: &mut Engine, n: u64) {
    for _ in 0..n {
        b.step_body(plan);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2,fma")]
fn steps_avx512(plan: &Plan, b: &mut Engine, n: u64) {
    for _ in 0..n {
        b.step_body(plan);
    }
}

/// `n` steps at `isa`, or at the baseline if this CPU lacks it. The loop sits inside the
/// compiled copy, so the plan's constants are loaded once per call, not once per step.
pub(crate) fn steps(plan: &Plan, b: &mut Engine, isa: Isa, n: u64) {
    #[cfg(target_arch = "x86_64")]
    {
        if isa.available() {
            match isa {
                // SAFETY: `available()` checked at run time that the CPU has these features.
                Isa::Avx512 => return unsafe { steps_avx512(plan, b, n) },
                // SAFETY: as above.
                Isa::Avx2 => return unsafe { steps_avx2(plan, b, n) },
                Isa::Baseline => {}
            }
        }
    }
    let _ = isa;
    steps_baseline(plan, b, n);
}
