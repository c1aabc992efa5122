//! The small statistics gnathos-morpho needs: mean, sample SD, Student-t quantiles, a seeded
//! random generator for bootstraps, the generalised technical error of measurement and ICC(2,1).

/// Arithmetic mean; `None` for no values.
pub fn mean(xs: &[f64]) -> Option<f64> {
    if xs.is_empty() {
        None
    } else {
        Some(xs.iter().sum::<f64>() / xs.len() as f64)
    }
}

/// Sample standard deviation (divisor n − 1); `None` for fewer than two values.
pub fn sample_sd(xs: &[f64]) -> Option<f64> {
    if xs.len() < 2 {
        return None;
    }
    let m = mean(xs)?;
    Some((xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt())
}

/// Root mean square.
pub fn rms(xs: &[f64]) -> Option<f64> {
    mean(&xs.iter().map(|x| x * x).collect::<Vec<_>>()).map(f64::sqrt)
}

/// Natural log of the gamma function (Lanczos, g = 7, 9 terms; ~1e-15 relative).
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        std::f64::consts::PI.ln() - (std::f64::consts::PI * x).sin().abs().ln() - ln_gamma(1.0 - x)
    } else {
        let x = x - 1.0;
        let mut a = G[0];
        let t = x + 7.5;
        for (i, g) in G.iter().enumerate().skip(1) {
            a += g / (x + i as f64);
        }
        0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
    }
}

/// Continued fraction for the incomplete beta (Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let tiny = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Regularised incomplete beta I_x(a, b).
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

/// Student-t cumulative distribution with `df` degrees of freedom.
pub fn t_cdf(t: f64, df: f64) -> f64 {
    if t * t < df {
        // Near the centre: P(|T| < t) = I_{t²/(df+t²)}(1/2, df/2), accurate for small t.
        let central = incomplete_beta(0.5, df / 2.0, t * t / (df + t * t));
        return 0.5 + 0.5 * central.copysign(t);
    }
    let x = df / (df + t * t);
    let tail = 0.5 * incomplete_beta(df / 2.0, 0.5, x);
    if t >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// Student-t quantile: the `t` with `t_cdf(t, df) = p` (bisection to 1e-12), for 0 < p < 1.
pub fn t_quantile(p: f64, df: f64) -> f64 {
    if !(p > 0.0 && p < 1.0 && df > 0.0) {
        return f64::NAN;
    }
    let (mut lo, mut hi) = (-1e4, 1e4);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if t_cdf(mid, df) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// A small deterministic generator (SplitMix64) for seeded bootstraps.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform index in `0..n` (n > 0), by rejection (no modulo bias).
    pub fn below(&mut self, n: usize) -> usize {
        let n = n as u64;
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let v = self.next_u64();
            if v < zone {
                return (v % n) as usize;
            }
        }
    }
}

/// Generalised technical error of measurement (Dahlberg) for repeated measurements.
///
/// `groups[i]` are the `k_i ≥ 2` repeated measurements of subject `i` (vectors, e.g. 3D
/// positions: squared deviations are summed over components). With `x̄_i` the subject mean,
///
/// ```text
/// TEM = sqrt( Σ_i Σ_j |x_ij − x̄_i|² / Σ_i (k_i − 1) )
/// ```
///
/// which for k = 2 is Dahlberg's `sqrt(Σ d² / 2N)` (since Σ_j |x_ij − x̄_i|² = d_i²/2).
/// Subjects with fewer than two measurements are skipped; `None` if none remain.
pub fn tem<const D: usize>(groups: &[Vec<[f64; D]>]) -> Option<f64> {
    let mut ss = 0.0;
    let mut dof = 0usize;
    for g in groups {
        if g.len() < 2 {
            continue;
        }
        let mut m = [0.0; D];
        for x in g {
            for d in 0..D {
                m[d] += x[d] / g.len() as f64;
            }
        }
        for x in g {
            for d in 0..D {
                ss += (x[d] - m[d]).powi(2);
            }
        }
        dof += g.len() - 1;
    }
    (dof > 0).then(|| (ss / dof as f64).sqrt())
}

/// ICC(2,1) of Shrout & Fleiss (1979): two-way random effects, absolute agreement, single
/// rater. `data[i][j]` is target `i` rated by rater `j` (complete rows only; rows of a
/// different length than the first are an error, reported as `None`).
///
/// ```text
/// ICC(2,1) = (BMS − EMS) / (BMS + (k − 1)·EMS + k·(JMS − EMS)/n)
/// ```
/// with BMS the between-targets, JMS the between-raters and EMS the residual mean squares.
/// `None` when n < 2, k < 2 or the denominator is zero.
pub fn icc_2_1(data: &[Vec<f64>]) -> Option<f64> {
    let n = data.len();
    let k = data.first()?.len();
    if n < 2 || k < 2 || data.iter().any(|r| r.len() != k) {
        return None;
    }
    let grand = data.iter().flatten().sum::<f64>() / (n * k) as f64;
    let row_means: Vec<f64> = data
        .iter()
        .map(|r| r.iter().sum::<f64>() / k as f64)
        .collect();
    let col_means: Vec<f64> = (0..k)
        .map(|j| data.iter().map(|r| r[j]).sum::<f64>() / n as f64)
        .collect();
    let ss_rows = k as f64 * row_means.iter().map(|m| (m - grand).powi(2)).sum::<f64>();
    let ss_cols = n as f64 * col_means.iter().map(|m| (m - grand).powi(2)).sum::<f64>();
    let ss_total: f64 = data.iter().flatten().map(|x| (x - grand).powi(2)).sum();
    let ss_err = ss_total - ss_rows - ss_cols;
    let bms = ss_rows / (n - 1) as f64;
    let jms = ss_cols / (k - 1) as f64;
    let ems = ss_err / ((n - 1) * (k - 1)) as f64;
    let den = bms + (k as f64 - 1.0) * ems + k as f64 * (jms - ems) / n as f64;
    (den.abs() > 0.0).then(|| (bms - ems) / den)
}
