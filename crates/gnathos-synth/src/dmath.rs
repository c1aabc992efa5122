//! Deterministic elementary functions.
//!
//! `f64::sin`, `cos` and `ln` call the platform's libm, whose last bits differ between
//! machines. The generator promises the same bytes for the same seed on any machine, so
//! every transcendental function it needs is written here with `+ - * /` and `sqrt` only
//! (all correctly rounded under IEEE 754). Accuracy is about 1e-15 relative, ample for
//! geometry in millimetres.

use std::f64::consts::{FRAC_PI_2, LN_2, PI};

/// Sine, deterministic across platforms.
pub fn sin(x: f64) -> f64 {
    if !x.is_finite() {
        return f64::NAN;
    }
    // Reduce to r in [-pi/4, pi/4] and a quadrant.
    let q = (x / FRAC_PI_2).round();
    let r = x - q * FRAC_PI_2;
    let quadrant = (q.rem_euclid(4.0)) as i64;
    match quadrant {
        0 => sin_kernel(r),
        1 => cos_kernel(r),
        2 => -sin_kernel(r),
        _ => -cos_kernel(r),
    }
}

/// Cosine, deterministic across platforms.
pub fn cos(x: f64) -> f64 {
    sin(x + FRAC_PI_2)
}

// Taylor coefficients 1/n! (alternating signs applied below); |r| <= pi/4 so the
// truncation error after r^17 / r^16 is below 1e-16.
const S: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];
const C: [f64; 8] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

fn sin_kernel(r: f64) -> f64 {
    let r2 = r * r;
    let mut p = S[7];
    for k in (0..7).rev() {
        p = p * r2 + S[k];
    }
    r + r * r2 * p
}

fn cos_kernel(r: f64) -> f64 {
    let r2 = r * r;
    let mut p = C[7];
    for k in (0..7).rev() {
        p = p * r2 + C[k];
    }
    1.0 + r2 * p
}

/// Natural logarithm of a positive finite number (NaN otherwise), deterministic.
pub fn ln(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 || !x.is_finite() {
        return f64::NAN;
    }
    // x = m * 2^e with m in [1, 2), handled through the bit pattern (subnormals scaled first).
    let (x, extra) = if x < f64::MIN_POSITIVE {
        (x * 2f64.powi(54), -54i64)
    } else {
        (x, 0)
    };
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023 + extra;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let mut e = e as f64;
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1.0;
    }
    // ln m = 2 atanh(z), z = (m-1)/(m+1), |z| < 0.172.
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let mut term = z;
    let mut sum = z;
    for n in 1..14 {
        term *= z2;
        sum += term / (2 * n + 1) as f64;
    }
    e * LN_2 + 2.0 * sum
}

/// Degrees to radians.
pub fn radians(deg: f64) -> f64 {
    deg * (PI / 180.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_libm_closely() {
        for i in -2000..2000 {
            let x = i as f64 * 0.0137;
            assert!((sin(x) - x.sin()).abs() < 1e-14, "sin {x}");
            assert!((cos(x) - x.cos()).abs() < 1e-14, "cos {x}");
        }
        for i in 1..3000 {
            let x = i as f64 * 0.173;
            assert!(
                (ln(x) - x.ln()).abs() < 1e-13 * x.ln().abs().max(1.0),
                "ln {x}"
            );
        }
        assert!((ln(1e-310) - 1e-310f64.ln()).abs() < 1e-12);
        assert!(ln(0.0).is_nan() && ln(-1.0).is_nan());
    }
}
