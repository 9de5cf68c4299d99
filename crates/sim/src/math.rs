//! Elementary functions written in plain IEEE arithmetic, for the step loop.
//!
//! The standard library's `sin`, `atan2`, `exp` and `ln` call libm, one lane at a time, which stops
//! the compiler from vectorising a kernel. These versions use only `+ - * /`, `sqrt`, comparisons,
//! selects and integer bit operations, so a loop over lanes becomes SIMD code. They are also
//! exactly reproducible: the same operations in the same order on every CPU and at every SIMD
//! width (Rust never contracts `a * b + c` into a fused multiply-add), which is what makes a run
//! bit-identical whether it is dispatched to AVX-512, AVX2 or plain SSE2 code.
//!
//! Accuracy: a few ulp on the ranges the engine uses (tests below compare with libm).

// Coefficients are quoted with the digits their sources (Cephes, fdlibm) publish.
#![allow(clippy::excessive_precision)]

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// 1.5 * 2^52: adding and subtracting it rounds a double to the nearest integer (ties to even)
/// in pure arithmetic, for |x| < 2^51.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// Nearest integer (ties to even), valid for |x| < 2^51.
#[inline(always)]
pub fn round(x: f64) -> f64 {
    (x + ROUND_MAGIC) - ROUND_MAGIC
}

/// `x` wrapped into the closed [-pi/2, pi/2] (crest axes are defined modulo pi): both ends occur
/// (a tie rounds to even), unlike `topology::wrap_half_open`, which never returns -pi/2. This
/// one is branch-free and vectorises; the kernels use it.
#[inline(always)]
pub fn wrap_half_closed(x: f64) -> f64 {
    let k = round(x * (1.0 / PI));
    ((x - k * 3.141_592_502_593_994) - k * 1.509_957_883_172_319_3e-7)
        - k * 1.078_060_571_631_623_8e-14
}

// Cephes minimax coefficients for sin and cos on [-pi/4, pi/4].
const S1: f64 = -1.666_666_666_666_663_1e-1;
const S2: f64 = 8.333_333_333_322_118_9e-3;
const S3: f64 = -1.984_126_982_958_954e-4;
const S4: f64 = 2.755_731_362_138_572_5e-6;
const S5: f64 = -2.505_074_776_285_780_7e-8;
const S6: f64 = 1.589_623_015_765_465_6e-10;
const C1: f64 = 4.166_666_666_666_659_4e-2;
const C2: f64 = -1.388_888_888_887_305_6e-3;
const C3: f64 = 2.480_158_728_885_170_3e-5;
const C4: f64 = -2.755_731_417_929_673_7e-7;
const C5: f64 = 2.087_570_084_197_473_2e-9;
const C6: f64 = -1.135_853_652_138_768_2e-11;

/// (sin x, cos x) for |x| < 1e6.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // x = k pi/2 + r, |r| <= pi/4, with pi/2 split in three parts (Cody-Waite). Adding
    // ROUND_MAGIC leaves k in the low mantissa bits of `t`, so the quadrant k mod 4 is an
    // integer AND (two's complement, also for negative k).
    let t = x * (2.0 / PI) + ROUND_MAGIC;
    let k = t - ROUND_MAGIC;
    let r = ((x - k * 1.570_796_251_296_997) - k * 7.549_789_415_861_596e-8)
        - k * 5.390_302_858_158_119e-15;
    let (s, c) = sin_cos_reduced(r);
    quadrant(s, c, t.to_bits())
}

/// (sin r, cos r) for |r| <= pi/4 (Cephes minimax polynomials, Estrin's scheme: depth 3
/// instead of Horner's 6).
#[inline(always)]
fn sin_cos_reduced(r: f64) -> (f64, f64) {
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = ((S1 + z * S2) + z2 * (S3 + z * S4)) + z4 * (S5 + z * S6);
    let pc = ((C1 + z * C2) + z2 * (C3 + z * C4)) + z4 * (C5 + z * C6);
    (r + r * z * ps, 1.0 - 0.5 * z + z2 * pc)
}

/// (sin, cos) of q pi/2 + r from (sin r, cos r), where q is the low two bits of `q`: a swap and
/// two sign flips, by selects and XORs so the lane loop stays SIMD code.
#[inline(always)]
fn quadrant(s: f64, c: f64, q: u64) -> (f64, f64) {
    let odd = q & 1 != 0;
    let (sn, cs) = if odd { (c, s) } else { (s, c) };
    // sin is negated in quadrants 2 and 3, cos in quadrants 1 and 2.
    let sn = f64::from_bits(sn.to_bits() ^ ((q & 2) << 62));
    let cs = f64::from_bits(cs.to_bits() ^ ((q.wrapping_add(1) & 2) << 62));
    (sn, cs)
}

/// atan(x) for x in [0, 1] (Cephes rational approximation after reduction at tan(pi/8)).
#[inline(always)]
fn atan_unit(x: f64) -> f64 {
    const P0: f64 = -8.750_608_600_031_904e-1;
    const P1: f64 = -1.615_753_718_733_365_2e1;
    const P2: f64 = -7.500_855_792_314_705e1;
    const P3: f64 = -1.228_866_684_490_136_1e2;
    const P4: f64 = -6.485_021_904_942_025e1;
    const Q0: f64 = 2.485_846_490_142_306_3e1;
    const Q1: f64 = 1.650_270_098_316_988_5e2;
    const Q2: f64 = 4.328_810_604_912_903e2;
    const Q3: f64 = 4.853_903_996_359_137e2;
    const Q4: f64 = 1.945_506_571_482_614e2;
    // Above tan(pi/8) use atan(x) = pi/4 + atan((x - 1) / (x + 1)).
    let big = x > 0.414_213_562_373_095_03;
    let t = if big { (x - 1.0) / (x + 1.0) } else { x };
    let z = t * t;
    let p = (((P0 * z + P1) * z + P2) * z + P3) * z + P4;
    let q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
    let y = t + t * z * p / q;
    if big { y + FRAC_PI_4 } else { y }
}

/// atan2(y, x) in [-pi, pi]; (0, 0) gives 0.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ax < ay { (ax, ay) } else { (ay, ax) };
    let ratio = if hi > 0.0 { lo / hi } else { 0.0 };
    let mut a = atan_unit(ratio);
    if ay > ax {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 { -a } else { a }
}

/// e^x for x in [-700, 700] (range reduction by ln 2, degree-13 Taylor on |r| <= ln2/2).
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    let x = x.clamp(-700.0, 700.0);
    let k = round(x * std::f64::consts::LOG2_E);
    let r = (x - k * 6.931_471_803_691_238e-1) - k * 1.908_214_929_270_587_7e-10;
    let mut p = 1.0 / 6_227_020_800.0;
    for c in [
        1.0 / 479_001_600.0,
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ] {
        p = p * r + c;
    }
    // 2^k from the exponent bits.
    let two_k = f64::from_bits(((k as i64 + 1023) as u64) << 52);
    p * two_k
}

/// ln(x) for x in (0, inf) normal numbers (mantissa reduction to [sqrt(1/2), sqrt(2)), atanh series).
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let z = s * s;
    // sum_{k=0}^{10} z^k / (2k + 1), by Estrin's scheme: the same value in a fixed order, with a
    // dependency chain of depth 5 instead of 10 (Horner would leave the FPU waiting).
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let p01 = 1.0 + z * (1.0 / 3.0);
    let p23 = 0.2 + z * (1.0 / 7.0);
    let p45 = 1.0 / 9.0 + z * (1.0 / 11.0);
    let p67 = 1.0 / 13.0 + z * (1.0 / 15.0);
    let p89 = 1.0 / 17.0 + z * (1.0 / 19.0);
    let p03 = p01 + z2 * p23;
    let p47 = p45 + z2 * p67;
    let p8a = p89 + z2 * (1.0 / 21.0);
    let p = (p03 + z4 * p47) + z8 * p8a;
    let ef = e as f64;
    (ef * 6.931_471_803_691_238e-1 + 2.0 * s * p) + ef * 1.908_214_929_270_587_7e-10
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    #[test]
    fn sin_cos_matches_libm() {
        let mut x = -50.0;
        while x < 50.0 {
            let (s, c) = sin_cos(x);
            assert!(
                close(s, x.sin(), 2e-15) && close(c, x.cos(), 2e-15),
                "x = {x}: {s} {c}"
            );
            x += 0.001_234_5;
        }
        for x in [0.0, FRAC_PI_2, PI, -PI, 3.0 * FRAC_PI_4, 1e5 + 0.3] {
            let (s, c) = sin_cos(x);
            assert!(
                close(s, x.sin(), 1e-11) && close(c, x.cos(), 1e-11),
                "x = {x}"
            );
        }
    }

    #[test]
    fn atan2_matches_libm_in_every_quadrant() {
        for i in 0..2000 {
            let t = i as f64 * 0.003_17 - 3.17;
            for r in [1e-8, 0.3, 1.0, 7.0] {
                let (y, x) = (r * t.sin(), r * t.cos());
                assert!(close(atan2(y, x), y.atan2(x), 3e-16 * 8.0), "{y} {x}");
            }
        }
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert!(close(atan2(0.0, -1.0), PI, 1e-16));
        assert!(close(atan2(1.0, 0.0), FRAC_PI_2, 1e-16));
    }

    #[test]
    fn exp_and_ln_match_libm() {
        let mut x = -30.0;
        while x < 30.0 {
            assert!(close(exp(x), x.exp(), 4e-15), "exp {x}");
            x += 0.0137;
        }
        let mut u = 1e-300_f64;
        while u < 1e300 {
            assert!(
                (ln(u) - u.ln()).abs() < 4e-15 * (1.0 + u.ln().abs()),
                "ln {u}"
            );
            u *= 1.37;
        }
        assert_eq!(ln(1.0), 0.0);
    }

    #[test]
    fn wraps() {
        // Both ends of the closed range come out.
        assert_eq!(wrap_half_closed(FRAC_PI_2), FRAC_PI_2);
        assert_eq!(wrap_half_closed(-FRAC_PI_2), -FRAC_PI_2);
        assert!(close(wrap_half_closed(PI - 0.1), -0.1, 1e-14));
        assert!(
            close(wrap_half_closed(0.3 + 5.0 * PI), 0.3 - PI, 1e-13)
                || close(wrap_half_closed(0.3 + 5.0 * PI), 0.3, 1e-13)
        );
        assert!(close(wrap_half_closed(0.3 + 4.0 * PI), 0.3, 1e-13));
    }
}
