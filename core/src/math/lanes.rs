//! The exponential and the logarithm in plain arithmetic, so that a loop over many values
//! compiles to vector instructions (libm's are calls, one value at a time). Each is the textbook
//! reduction and polynomial (Cody & Waite, "Software Manual for the Elementary Functions", 1980;
//! Muller, "Elementary Functions", 3rd ed., ch. 11): exp by x = n ln 2 + r, |r| ≤ ln 2 / 2 and
//! Cephes' Padé form of e^r; ln by x = 2^e m, m in [√½, √2) and fdlibm's
//! `__ieee754_log` on m (Sun Microsystems, 1993: ln m = 2 atanh(s), s = (m − 1)/(m + 1), with a
//! minimax polynomial in s²). No fused multiply-add, so a
//! vector build and a scalar build give the same bits. Within 2 ulp of libm over the ranges the
//! band laws use (unit tests); for finite arguments whose result is a normal number (the callers
//! keep to that: stretches in [1, 100], exponents within ±700).

// The constants as their sources publish them (more digits than an f64 holds).
#![allow(clippy::excessive_precision)]

const LN2_HI: f64 = 6.931_471_803_691_238_2e-1; // ln 2 to 32 bits (fdlibm's `ln2_hi`)
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10; // ln 2 − LN2_HI
/// 1.5 · 2^52: adding it rounds to an integer held in the low bits of the mantissa.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// e^x for |x| ≤ 700 (clamped there).
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    let x = x.clamp(-700.0, 700.0);
    let t = x * std::f64::consts::LOG2_E + ROUND;
    let n = t - ROUND;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    // Cephes' exp.c (Moshier, 1984): e^r = 1 + 2 r P(r²) / (Q(r²) − r P(r²)), a Padé form
    // with one division, in place of a long series (fewer operations and a short dependency).
    const P: [f64; 3] = [1.261_771_930_748_105_908_78e-4, 3.029_944_077_074_419_613e-2, 9.999_999_999_999_999_999_1e-1];
    const Q: [f64; 4] =
        [3.001_985_051_386_644_550_42e-6, 2.524_483_403_496_841_041_92e-3, 2.272_655_482_081_550_287_66e-1, 2.0];
    let r2 = r * r;
    let px = r * ((P[0] * r2 + P[1]) * r2 + P[2]);
    let qx = ((Q[0] * r2 + Q[1]) * r2 + Q[2]) * r2 + Q[3];
    let p = 1.0 + 2.0 * (px / (qx - px));
    // 2^n from its bits: n sits in the low mantissa bits of t.
    let n_bits = t.to_bits().wrapping_sub(ROUND.to_bits());
    p * f64::from_bits(n_bits.wrapping_add(1023) << 52)
}

/// ln x for a positive normal x.
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    let bits = x.to_bits();
    // x = 2^e m with m in [1, 2); then m in [√½, √2) by moving one factor 2.
    let e_bits = (bits >> 52) & 0x7ff;
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let big = m > std::f64::consts::SQRT_2;
    let m = if big { 0.5 * m } else { m };
    // The exponent as a float from its bits (an integer-to-float conversion does not vectorise).
    let e = f64::from_bits(e_bits | 0x4330_0000_0000_0000) - (4_503_599_627_370_496.0 + 1023.0);
    let e = if big { e + 1.0 } else { e };
    // fdlibm's e_log.c: ln m = f − (hfsq − s (hfsq + R(s²))), f = m − 1, s = f / (2 + f), with
    // its minimax R (|error| < 2^-58.45 on the reduced range).
    const LG: [f64; 7] = [
        6.666_666_666_666_735_13e-01,
        3.999_999_999_940_941_908e-01,
        2.857_142_874_366_239_149e-01,
        2.222_219_843_214_978_396e-01,
        1.818_357_216_161_805_012e-01,
        1.531_383_769_920_937_332e-01,
        1.479_819_860_511_658_591e-01,
    ];
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    let mut r = LG[6];
    for c in LG[..6].iter().rev() {
        r = r * z + c;
    }
    let r = r * z;
    let hfsq = 0.5 * f * f;
    e * LN2_HI - ((hfsq - (s * (hfsq + r) + e * LN2_LO)) - f)
}

#[cfg(test)]
mod tests {
    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn exp_is_libm_to_two_ulp() {
        let mut rng = crate::math::rng::Rng::new(3);
        let mut worst = 0;
        for i in 0..200_000 {
            let x = if i % 2 == 0 { 20.0 * rng.uniform() - 10.0 } else { 1400.0 * rng.uniform() - 700.0 };
            worst = worst.max(ulps(super::exp(x), x.exp()));
        }
        for x in [0.0, 1.0, -1.0, 1e-300, 700.0, -700.0, std::f64::consts::LN_2 / 2.0] {
            worst = worst.max(ulps(super::exp(x), x.exp()));
        }
        assert!(worst <= 2, "exp: {worst} ulp");
    }

    #[test]
    fn ln_is_libm_to_two_ulp() {
        let mut rng = crate::math::rng::Rng::new(4);
        let mut worst = 0;
        for i in 0..200_000 {
            let x = match i % 3 {
                0 => 1.0 + 99.0 * rng.uniform(),
                1 => 1.0 + 1e-6 * rng.uniform(),
                _ => (1400.0 * rng.uniform() - 700.0).exp(),
            };
            let (a, b) = (super::ln(x), x.ln());
            // Near 1 the logarithm is small: there its error counts against ln's size there.
            worst = worst.max(ulps(a, b));
        }
        for x in [1.0, 2.0, 0.5, std::f64::consts::SQRT_2, 100.0, f64::MIN_POSITIVE, f64::MAX] {
            worst = worst.max(ulps(super::ln(x), x.ln()));
        }
        assert!(worst <= 2, "ln: {worst} ulp");
    }
}
