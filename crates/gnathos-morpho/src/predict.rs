//! Predicting every pair length from one measured length (the paper's hypothesis: lengths are
//! proportional within an age group).
//!
//! For a measured pair m of length `L_m` on a new subject, and every pair p on each side, the
//! study gives per specimen (and observer × session marking) the quotient
//! `q = LR(p) / LR(m) = L(p) / L(m)` (m on the same side as p, or on the measured side when
//! `measured_side` is given). With `q̄`, `s` and `n` their mean, sample SD and count:
//!
//! ```text
//! predicted L_p = q̄ · L_m
//! interval      = (q̄ ± t_{(1+c)/2, n−1} · s · sqrt(1 + 1/n)) · L_m
//! ```
//! the usual prediction interval for one new observation from a normal sample (c = the
//! confidence, e.g. 0.95). Markings of one specimen by several observers are not independent:
//! feed consensus records (one per specimen) for an honest `n`.

use serde::{Deserialize, Serialize};

use crate::ratios::LocalRatioRecord;
use crate::scheme::Side;
use crate::stats::{mean, sample_sd, t_quantile};

/// One predicted length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PredictedLength {
    /// Base ids.
    pub pair: [String; 2],
    /// Side.
    pub side: Side,
    /// Predicted length (mm).
    pub length: f64,
    /// Lower prediction bound (mm); `None` if n < 2.
    pub lower: Option<f64>,
    /// Upper prediction bound (mm).
    pub upper: Option<f64>,
    /// Mean quotient q̄.
    pub mean_ratio: f64,
    /// SD of q.
    pub sd_ratio: Option<f64>,
    /// Number of study markings used.
    pub n: usize,
}

/// Why no prediction could be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PredictError {
    /// The measured length is not a positive number.
    #[error("the measured length must be a positive number of millimetres, got {0}")]
    BadLength(f64),
    /// The confidence is outside (0, 1).
    #[error("the confidence must be between 0 and 1 (e.g. 0.95), got {0}")]
    BadConfidence(f64),
    /// The study has no record of the measured pair.
    #[error("the study has no measurement of pair ({}, {}); measure one of its pairs", .0[0], .0[1])]
    UnknownPair([String; 2]),
}

/// Predicts every pair length from `measured_length` of `measured_pair` (see the module docs).
pub fn predict_lengths(
    records: &[LocalRatioRecord],
    measured_pair: &[String; 2],
    measured_side: Option<Side>,
    measured_length: f64,
    confidence: f64,
) -> Result<Vec<PredictedLength>, PredictError> {
    if !(measured_length.is_finite() && measured_length > 0.0) {
        return Err(PredictError::BadLength(measured_length));
    }
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(PredictError::BadConfidence(confidence));
    }
    if !records.iter().any(|r| &r.pair == measured_pair) {
        return Err(PredictError::UnknownPair(measured_pair.clone()));
    }
    let mut keys: Vec<([String; 2], Side)> = Vec::new();
    for r in records {
        if !keys.contains(&(r.pair.clone(), r.side)) {
            keys.push((r.pair.clone(), r.side));
        }
    }
    let mut out = Vec::new();
    for (pair, side) in keys {
        let ref_side = measured_side.unwrap_or(side);
        let q: Vec<f64> = records
            .iter()
            .filter(|r| r.pair == pair && r.side == side)
            .filter_map(|r| {
                let m = records.iter().find(|x| {
                    &x.pair == measured_pair
                        && x.side == ref_side
                        && x.specimen == r.specimen
                        && x.observer == r.observer
                        && x.session == r.session
                })?;
                (m.length > 0.0).then(|| r.length / m.length)
            })
            .collect();
        let Some(qm) = mean(&q) else { continue };
        let sd = sample_sd(&q);
        let n = q.len();
        let half = sd.map(|s| {
            t_quantile(0.5 + confidence / 2.0, (n - 1) as f64) * s * (1.0 + 1.0 / n as f64).sqrt()
        });
        out.push(PredictedLength {
            pair,
            side,
            length: qm * measured_length,
            lower: half.map(|h| (qm - h) * measured_length),
            upper: half.map(|h| (qm + h) * measured_length),
            mean_ratio: qm,
            sd_ratio: sd,
            n,
        });
    }
    Ok(out)
}
