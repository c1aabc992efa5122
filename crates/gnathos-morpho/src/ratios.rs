//! Local and global ratios (the paper's §4.2), their summaries, asymmetry and LR averages.
//!
//! - local ratio `LR(pair) = L(pair) / R` on one specimen, side, observer and session
//!   (computed in [`crate::measure`]);
//! - global ratio `GR(pair) = LR_a(pair) / LR_b(pair)` for specimens a ≠ b, same side,
//!   observer and session (every unordered specimen pair, a before b in study order);
//! - summaries: count, max |GR − 1| and RMS(GR − 1), per side and overall; the reference pair
//!   (GR ≡ 1 by construction) is left out of summaries;
//! - asymmetry: `L_left / L_right − 1` per specimen, observer, session and pair;
//! - LR averages over specimens per observer × session × side × pair (the paper's Figure 7).

use serde::{Deserialize, Serialize};

use crate::scheme::Side;
use crate::stats::{mean, rms, sample_sd};

/// One local ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocalRatioRecord {
    /// Specimen id.
    pub specimen: String,
    /// Observer (`consensus` for the mean marking).
    pub observer: String,
    /// Session (0 for the consensus).
    pub session: u32,
    /// Side.
    pub side: Side,
    /// Base ids.
    pub pair: [String; 2],
    /// Length (mm).
    pub length: f64,
    /// Euclidean length between the snapped points (mm).
    pub euclidean: Option<f64>,
    /// L / R.
    pub local_ratio: f64,
}

/// One global ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GlobalRatioRecord {
    /// Specimen a (numerator).
    pub specimen_a: String,
    /// Specimen b (denominator).
    pub specimen_b: String,
    /// Observer.
    pub observer: String,
    /// Session.
    pub session: u32,
    /// Side.
    pub side: Side,
    /// Base ids.
    pub pair: [String; 2],
    /// LR_a / LR_b.
    pub global_ratio: f64,
}

/// Summary of a set of global ratios.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RatioSummary {
    /// `left`, `right` or `overall`.
    pub scope: String,
    /// Number of ratios.
    pub count: usize,
    /// max |GR − 1|.
    pub max_abs_deviation: Option<f64>,
    /// RMS(GR − 1).
    pub rms_deviation: Option<f64>,
}

/// One left/right comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AsymmetryRecord {
    /// Specimen.
    pub specimen: String,
    /// Observer.
    pub observer: String,
    /// Session.
    pub session: u32,
    /// Base ids.
    pub pair: [String; 2],
    /// Left length (mm).
    pub left: f64,
    /// Right length (mm).
    pub right: f64,
    /// left / right − 1.
    pub asymmetry: f64,
}

/// Mean LR over specimens (Figure 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocalRatioAverage {
    /// Observer.
    pub observer: String,
    /// Session.
    pub session: u32,
    /// Side.
    pub side: Side,
    /// Base ids.
    pub pair: [String; 2],
    /// Number of specimens.
    pub count: usize,
    /// Mean LR.
    pub mean: f64,
    /// Sample SD of LR over specimens.
    pub sd: Option<f64>,
}

/// The global ratio of two local ratios.
pub fn global_ratio(lr_a: f64, lr_b: f64) -> f64 {
    lr_a / lr_b
}

/// Every global ratio between specimens, matching observer, session, side and pair.
pub fn global_ratios(records: &[LocalRatioRecord]) -> Vec<GlobalRatioRecord> {
    let mut specimens: Vec<&str> = Vec::new();
    for r in records {
        if !specimens.contains(&r.specimen.as_str()) {
            specimens.push(&r.specimen);
        }
    }
    let mut out = Vec::new();
    for (i, a) in specimens.iter().enumerate() {
        for b in &specimens[i + 1..] {
            for ra in records.iter().filter(|r| r.specimen == *a) {
                if let Some(rb) = records.iter().find(|r| {
                    r.specimen == *b
                        && r.observer == ra.observer
                        && r.session == ra.session
                        && r.side == ra.side
                        && r.pair == ra.pair
                }) {
                    if rb.local_ratio > 0.0 {
                        out.push(GlobalRatioRecord {
                            specimen_a: a.to_string(),
                            specimen_b: b.to_string(),
                            observer: ra.observer.clone(),
                            session: ra.session,
                            side: ra.side,
                            pair: ra.pair.clone(),
                            global_ratio: global_ratio(ra.local_ratio, rb.local_ratio),
                        });
                    }
                }
            }
        }
    }
    out
}

fn summary(scope: &str, devs: &[f64]) -> RatioSummary {
    RatioSummary {
        scope: scope.into(),
        count: devs.len(),
        max_abs_deviation: devs
            .iter()
            .map(|d| d.abs())
            .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d)))),
        rms_deviation: rms(devs),
    }
}

/// Summaries per side and overall, the reference pair left out.
pub fn summarize(grs: &[GlobalRatioRecord], reference: &[String; 2]) -> Vec<RatioSummary> {
    let dev = |side: Option<Side>| -> Vec<f64> {
        grs.iter()
            .filter(|g| &g.pair != reference && side.is_none_or(|s| g.side == s))
            .map(|g| g.global_ratio - 1.0)
            .collect()
    };
    vec![
        summary("left", &dev(Some(Side::Left))),
        summary("right", &dev(Some(Side::Right))),
        summary("overall", &dev(None)),
    ]
}

/// Left/right asymmetry of every pair measured on both sides.
pub fn asymmetry(records: &[LocalRatioRecord]) -> Vec<AsymmetryRecord> {
    records
        .iter()
        .filter(|r| r.side == Side::Left)
        .filter_map(|l| {
            let r = records.iter().find(|r| {
                r.side == Side::Right
                    && r.specimen == l.specimen
                    && r.observer == l.observer
                    && r.session == l.session
                    && r.pair == l.pair
            })?;
            (r.length > 0.0).then(|| AsymmetryRecord {
                specimen: l.specimen.clone(),
                observer: l.observer.clone(),
                session: l.session,
                pair: l.pair.clone(),
                left: l.length,
                right: r.length,
                asymmetry: l.length / r.length - 1.0,
            })
        })
        .collect()
}

/// Mean LR over specimens per observer × session × side × pair, in first-seen order.
pub fn local_ratio_averages(records: &[LocalRatioRecord]) -> Vec<LocalRatioAverage> {
    let mut keys: Vec<(String, u32, Side, [String; 2])> = Vec::new();
    for r in records {
        let k = (r.observer.clone(), r.session, r.side, r.pair.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .filter_map(|(observer, session, side, pair)| {
            let v: Vec<f64> = records
                .iter()
                .filter(|r| {
                    r.observer == observer
                        && r.session == session
                        && r.side == side
                        && r.pair == pair
                })
                .map(|r| r.local_ratio)
                .collect();
            Some(LocalRatioAverage {
                count: v.len(),
                mean: mean(&v)?,
                sd: sample_sd(&v),
                observer,
                session,
                side,
                pair,
            })
        })
        .collect()
}
