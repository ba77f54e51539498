//! ELU with the bits of `x > 0 ? x : libm::expm1f(x)`, computed without branches.
//!
//! `expm1f` picks one of five formulas by branches on the argument's magnitude, and ELU adds a
//! branch on its sign. On a layer's pre-activations, whose signs and magnitudes look random to
//! the branch predictor, the mispredictions cost more than the arithmetic: ELU was 10 % of a
//! training iteration's CPU time. Here every lane computes `expm1f`'s argument reduction once
//! (its k = 0 and k = −1 cases are the general reduction with t = 0 and t = −1, exactly) and
//! then all of its negative-argument formulas, and selects the one `expm1f` returns: the same
//! operations in the same order on the same values, so the same bits, and a loop the compiler
//! vectorises. The browser runs it too (plain `f32` arithmetic, no platform maths).

// The constants of libm's expm1f (FreeBSD s_expm1f.c), by their bits.
const LN2_HI: f32 = f32::from_bits(0x3f31_7180);
const LN2_LO: f32 = f32::from_bits(0x3717_f7d1);
const INV_LN2: f32 = f32::from_bits(0x3fb8_aa3b);
const Q1: f32 = f32::from_bits(0xbd08_8868);
const Q2: f32 = f32::from_bits(0x3acf_3010);

/// |x| ≥ 27 ln 2: expm1f returns −1 for a negative x.
const HUGE: u32 = 0x4195_b844;
/// |x| > ln 2 / 2: the argument needs reducing.
const REDUCE: u32 = 0x3eb1_7218;
/// |x| < 1.5 ln 2: the reduction uses k = ±1.
const NEAR: u32 = 0x3f85_1592;
/// 1.5·2²³: adding it rounds a float of magnitude below 2²² to an integer in its low bits.
const ROUND: f32 = 12_582_912.0;
/// |x| < 2⁻²⁵: expm1f returns x.
const TINY: u32 = 0x3300_0000;

/// ELU(x) = x for x > 0, else expm1(x); NaN stays NaN.
#[inline(always)]
pub fn elu(x: f32) -> f32 {
    let bits = x.to_bits();
    let hx = bits & 0x7fff_ffff;
    let negative = bits >> 31 != 0;
    // Everything below assumes x ≤ 0 (the value of a positive x is not used); a positive x
    // still goes through it as −|x| so that no lane sees an infinity or overflow.
    let xn = f32::from_bits(hx | 0x8000_0000);
    // expm1f's k = (INV_LN2·x − 0.5) as i32, a truncation toward zero, i.e. the ceiling of a
    // negative value: rounded to nearest by the 1.5·2²³ trick and stepped up where that fell
    // below, which vectorises where `as i32` does not. The clamp keeps huge or non-finite
    // arguments (whose result is selected away) from shifting exponents out of range.
    let v = (INV_LN2 * xn - 0.5).max(-30.0);
    let rounded = v + ROUND;
    let nearest = rounded.to_bits() as i32 - ROUND.to_bits() as i32;
    let ceiling = if rounded - ROUND < v {
        nearest + 1
    } else {
        nearest
    };
    let k = if hx <= REDUCE {
        0
    } else if hx < NEAR {
        -1
    } else {
        ceiling
    };
    let t = k as f32;
    let hi = xn - t * LN2_HI;
    let lo = t * LN2_LO;
    let r = hi - lo;
    let c = (hi - r) - lo;
    let hfx = 0.5 * r;
    let hxs = r * hfx;
    let r1 = 1.0 + hxs * (Q1 + hxs * Q2);
    let t3 = 3.0 - r1 * hfx;
    let e0 = hxs * ((r1 - t3) / (6.0 - r * t3));
    let small = r - (r * e0 - hxs);
    let e = r * (e0 - c) - c - hxs;
    let minus_one = 0.5 * (r - e) - 0.5;
    let two_pk = f32::from_bits(((0x7f + k) << 23) as u32);
    let general = (r - e + 1.0) * two_pk - 1.0;
    let reduced = if k == 0 {
        small
    } else if k == -1 {
        minus_one
    } else {
        general
    };
    let expm1 = if hx < TINY {
        xn
    } else if hx >= HUGE {
        -1.0
    } else {
        reduced
    };
    if !negative || hx > 0x7f80_0000 {
        // x > 0, +0, +∞ or NaN: ELU is x itself (and ELU(+0) = expm1f(+0) = +0).
        x
    } else {
        expm1
    }
}

/// [`elu`] of every value, in place. On x86-64 the loop runs on the widest vectors the CPU
/// has: the default target stops at SSE2's four lanes, and AVX-512 runs it ≈ 4× as fast
/// (AVX2 ≈ 1.7×). Every lane does the same IEEE operations (no fused multiply-adds: Rust
/// never contracts), so every path gives the portable loop's bits.
pub fn elu_in_place(values: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            #[allow(unsafe_code)]
            // SAFETY: the CPU has AVX-512F, checked just above.
            unsafe {
                elu_in_place_avx512(values)
            };
            return;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            #[allow(unsafe_code)]
            // SAFETY: the CPU has AVX2, checked just above.
            unsafe {
                elu_in_place_avx2(values)
            };
            return;
        }
    }
    elu_in_place_portable(values);
}

/// The loop every path runs; inlined into each, so each compiles it for its own target.
#[inline(always)]
fn elu_in_place_portable(values: &mut [f32]) {
    for v in values {
        *v = elu(*v);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn elu_in_place_avx512(values: &mut [f32]) {
    elu_in_place_portable(values);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn elu_in_place_avx2(values: &mut [f32]) {
    elu_in_place_portable(values);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(x: f32) -> f32 {
        if x > 0.0 { x } else { libm::expm1f(x) }
    }

    /// `got`, computed for `x` by `path`, has expm1f's bits (any NaN for a NaN).
    fn assert_expm1f_bits(path: &str, x: f32, got: f32) {
        let want = reference(x);
        assert!(
            got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
            "{path}({x:e} = {:#010x}) = {got:e}, expm1f gives {want:e}",
            x.to_bits()
        );
    }

    fn check(x: f32) {
        assert_expm1f_bits("elu", x, elu(x));
    }

    #[test]
    fn every_formula_boundary_and_special_value_gives_expm1fs_bits() {
        for bits in [
            TINY,
            REDUCE,
            NEAR,
            HUGE,
            0x7f80_0000,
            0x7fc0_0000,
            0x7f7f_ffff,
            0,
        ] {
            for b in bits.saturating_sub(64)..=bits.saturating_add(64) {
                check(f32::from_bits(b));
                check(f32::from_bits(b | 0x8000_0000));
            }
        }
        for x in [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MIN,
            f32::MAX,
        ] {
            check(x);
        }
    }

    #[test]
    fn a_strided_sweep_of_all_floats_gives_expm1fs_bits() {
        // Every 251st bit pattern, both signs: 17 M values, every exponent and formula. The
        // `exhaustive` test below checks all 2³² in a release build.
        let mut b = 0u32;
        while let Some(next) = b.checked_add(251) {
            check(f32::from_bits(b));
            b = next;
        }
    }

    #[test]
    #[ignore = "all 2^32 floats: run with --release -- --ignored"]
    fn exhaustive() {
        let mut chunk = Vec::with_capacity(1 << 16);
        for high in 0..=u16::MAX as u32 {
            chunk.clear();
            chunk.extend((0..1u32 << 16).map(|low| f32::from_bits(high << 16 | low)));
            elu_in_place(&mut chunk);
            for (low, got) in chunk.iter().enumerate() {
                let x = f32::from_bits(high << 16 | low as u32);
                check(x);
                assert_expm1f_bits("elu_in_place", x, *got);
            }
        }
    }

    /// The strided sweep of floats, through one path of `elu_in_place`, against expm1f.
    fn sweep_in_place(path: impl Fn(&mut [f32])) {
        let mut bits: Vec<u32> = (0..=u32::MAX).step_by(251).collect();
        bits.extend([
            0x7f80_0000,
            0xff80_0000,
            0x7fc0_0000,
            TINY,
            REDUCE,
            NEAR,
            HUGE,
        ]);
        let mut values: Vec<f32> = bits.iter().map(|&b| f32::from_bits(b)).collect();
        path(&mut values);
        for (&b, &got) in bits.iter().zip(&values) {
            assert_expm1f_bits("this path of elu_in_place", f32::from_bits(b), got);
        }
    }

    #[test]
    fn every_vector_path_this_cpu_has_gives_expm1fs_bits() {
        sweep_in_place(elu_in_place_portable);
        sweep_in_place(elu_in_place);
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2.
                sweep_in_place(|v| unsafe { elu_in_place_avx2(v) });
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F.
                sweep_in_place(|v| unsafe { elu_in_place_avx512(v) });
            }
        }
    }

    #[test]
    fn in_place_matches_the_scalar_function() {
        let mut v: Vec<f32> = (0..1003).map(|i| (i as f32 - 500.0) * 0.037).collect();
        let want: Vec<f32> = v.iter().map(|x| reference(*x)).collect();
        elu_in_place(&mut v);
        assert!(v.iter().zip(&want).all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}
