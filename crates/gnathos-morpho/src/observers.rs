//! Observer reliability: consensus markings, SD, TEM, ICC, ranking, reference pair.
//!
//! A study has, per specimen, several observers × sessions marking the same landmarks.
//! Per landmark (pooled over specimens; all in mm):
//!
//! - **SD per axis** and **radial SD**: pooled sample SD of all markings around their
//!   specimen mean, `sqrt(Σ_s Σ_i (x_si − x̄_s)² / Σ_s (n_s − 1))`; the radial SD uses
//!   `|p_si − p̄_s|²` (3D), so radial² = Σ axis².
//! - **intra-observer TEM** of observer o: generalised Dahlberg TEM
//!   ([`crate::stats::tem`]) over groups = o's sessions on each specimen; the pooled intra TEM
//!   takes every (specimen, observer) group.
//! - **inter-observer TEM**: groups = the observers' means (over their sessions) on each specimen.
//! - **ICC(2,1)** (Shrout & Fleiss: two-way random, absolute agreement, single rater) on the
//!   coordinates: targets = (specimen, axis), raters = observers (their session means) for
//!   `icc_inter`, sessions for each observer's `icc_intra`. Coordinates spread widely between
//!   targets, so coordinate ICCs are close to 1 unless marking is poor; TEM and SD are the
//!   primary precision measures.
//!
//! **Ranking**: landmarks by radial SD, most precise first. **Reference pair** (the paper's
//! criterion): among scheme pairs whose two base landmarks are palpable, the one with the
//! smallest `sqrt(sd_a² + sd_b²)`, the SD of a bilateral base being the mean of its L and R
//! radial SDs — unless the user fixes it.

use std::collections::BTreeMap;

use gnathos_mesh::{LandmarkSet, TriMesh};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::scheme::Scheme;
use crate::snap::{snap_to_surface, SnapError, SnapOptions, SnapReport};
use crate::stats::{icc_2_1, tem};

/// One marking of one specimen.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Observer name.
    pub observer: String,
    /// Session number.
    pub session: u32,
    /// The landmarks marked.
    pub set: LandmarkSet,
}

/// All markings of one specimen.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecimenObservations {
    /// Specimen id.
    pub specimen: String,
    /// Markings.
    pub observations: Vec<Observation>,
}

/// Mean marking over every observation (ids in order of first appearance; a landmark placed by
/// nobody is missing), snapped to `mesh` if given.
pub fn consensus(
    observations: &[Observation],
    mesh: Option<&TriMesh>,
    snap: &SnapOptions,
    context: &str,
) -> Result<(LandmarkSet, Option<SnapReport>), SnapError> {
    let mut order: Vec<String> = Vec::new();
    let mut acc: BTreeMap<String, (nalgebra::Vector3<f64>, usize)> = BTreeMap::new();
    let mut out = LandmarkSet::new();
    if let Some(o) = observations.first() {
        out.frame = o.set.frame;
        out.units = o.set.units;
    }
    for o in observations {
        for l in &o.set.landmarks {
            if !order.contains(&l.id) {
                order.push(l.id.clone());
            }
            let e = acc
                .entry(l.id.clone())
                .or_insert((nalgebra::Vector3::zeros(), 0));
            if let Some(p) = l.position {
                e.0 += p.coords;
                e.1 += 1;
            }
        }
    }
    for id in order {
        let (s, n) = acc[&id];
        out.push(id, (n > 0).then(|| Point3::from(s / n as f64)));
    }
    match mesh {
        Some(m) => {
            let report = snap_to_surface(m, &out, snap, context)?;
            let snapped = report.to_set(out.frame, out.units);
            let mut ordered = LandmarkSet::new();
            ordered.frame = out.frame;
            ordered.units = out.units;
            for l in &out.landmarks {
                ordered.push(l.id.clone(), snapped.position(&l.id));
            }
            Ok((ordered, Some(report)))
        }
        None => Ok((out, None)),
    }
}

/// Precision of one landmark.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LandmarkPrecision {
    /// Landmark id.
    pub id: String,
    /// Number of placed markings (all specimens).
    pub markings: usize,
    /// Pooled SD per axis (mm).
    pub sd_axis: [Option<f64>; 3],
    /// Pooled radial SD (mm).
    pub radial_sd: Option<f64>,
    /// Intra-observer TEM per observer (mm).
    pub intra_tem: BTreeMap<String, Option<f64>>,
    /// Intra-observer TEM pooled over observers (mm).
    pub intra_tem_pooled: Option<f64>,
    /// Inter-observer TEM (mm).
    pub inter_tem: Option<f64>,
    /// ICC(2,1) between observers on the coordinates.
    pub icc_inter: Option<f64>,
    /// ICC(2,1) between sessions of each observer.
    pub icc_intra: BTreeMap<String, Option<f64>>,
    /// 1 = most precise.
    pub rank: usize,
}

/// The chosen reference pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceChoice {
    /// Base ids.
    pub pair: [String; 2],
    /// Combined SD `sqrt(sd_a² + sd_b²)` (mm), if known.
    pub combined_sd: Option<f64>,
    /// True when fixed by the user rather than chosen.
    pub fixed_by_user: bool,
    /// Candidates considered with their combined SD, best first.
    pub candidates: Vec<([String; 2], f64)>,
}

/// The precision analysis of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrecisionReport {
    /// Per landmark, in scheme order.
    pub landmarks: Vec<LandmarkPrecision>,
    /// Ids from most to least precise.
    pub ranking: Vec<String>,
    /// Reference pair.
    pub reference: Option<ReferenceChoice>,
}

fn pooled_sd(groups: &[Vec<[f64; 3]>], axis: Option<usize>) -> Option<f64> {
    match axis {
        Some(a) => {
            let g1: Vec<Vec<[f64; 1]>> = groups
                .iter()
                .map(|g| g.iter().map(|p| [p[a]]).collect())
                .collect();
            tem(&g1)
        }
        None => tem(groups),
    }
}

fn mean3(v: &[[f64; 3]]) -> [f64; 3] {
    let n = v.len() as f64;
    let mut m = [0.0; 3];
    for p in v {
        for a in 0..3 {
            m[a] += p[a] / n;
        }
    }
    m
}

/// Computes SD, TEM, ICC and the ranking for every scheme landmark; the reference pair is
/// `fixed` if given, else chosen by the paper's criterion (see the module docs).
pub fn precision(
    scheme: &Scheme,
    specimens: &[SpecimenObservations],
    fixed: Option<&[String; 2]>,
) -> PrecisionReport {
    let observers: Vec<String> = {
        let mut v: Vec<String> = specimens
            .iter()
            .flat_map(|s| s.observations.iter().map(|o| o.observer.clone()))
            .collect();
        v.sort();
        v.dedup();
        v
    };
    let mut landmarks = Vec::new();
    for id in scheme.ids() {
        let get = |o: &Observation| o.set.position(&id).map(|p| [p.x, p.y, p.z]);
        let all: Vec<Vec<[f64; 3]>> = specimens
            .iter()
            .map(|s| s.observations.iter().filter_map(get).collect())
            .collect();
        let markings = all.iter().map(Vec::len).sum();
        let mut intra = BTreeMap::new();
        let mut icc_intra = BTreeMap::new();
        let mut pooled_groups = Vec::new();
        let mut observer_means: Vec<Vec<Option<[f64; 3]>>> = Vec::new();
        for s in specimens {
            let mut row = Vec::new();
            for ob in &observers {
                let g: Vec<[f64; 3]> = s
                    .observations
                    .iter()
                    .filter(|o| &o.observer == ob)
                    .filter_map(get)
                    .collect();
                row.push((!g.is_empty()).then(|| mean3(&g)));
            }
            observer_means.push(row);
        }
        for ob in &observers {
            let groups: Vec<Vec<[f64; 3]>> = specimens
                .iter()
                .map(|s| {
                    s.observations
                        .iter()
                        .filter(|o| &o.observer == ob)
                        .filter_map(get)
                        .collect()
                })
                .collect();
            intra.insert(ob.clone(), tem(&groups));
            pooled_groups.extend(groups);
            // Intra ICC: targets (specimen, axis), raters = sessions (complete only).
            let mut sessions: Vec<u32> = specimens
                .iter()
                .flat_map(|s| {
                    s.observations
                        .iter()
                        .filter(|o| &o.observer == ob)
                        .map(|o| o.session)
                })
                .collect();
            sessions.sort();
            sessions.dedup();
            let mut rows = Vec::new();
            for s in specimens {
                let vals: Vec<Option<[f64; 3]>> = sessions
                    .iter()
                    .map(|ss| {
                        s.observations
                            .iter()
                            .find(|o| &o.observer == ob && o.session == *ss)
                            .and_then(get)
                    })
                    .collect();
                if vals.iter().all(Option::is_some) {
                    for a in 0..3 {
                        rows.push(vals.iter().flatten().map(|p| p[a]).collect::<Vec<f64>>());
                    }
                }
            }
            icc_intra.insert(ob.clone(), icc_2_1(&rows));
        }
        let inter_groups: Vec<Vec<[f64; 3]>> = observer_means
            .iter()
            .map(|r| r.iter().flatten().copied().collect())
            .collect();
        let mut icc_rows = Vec::new();
        for r in &observer_means {
            if r.iter().all(Option::is_some) {
                for a in 0..3 {
                    icc_rows.push(r.iter().flatten().map(|p| p[a]).collect::<Vec<f64>>());
                }
            }
        }
        landmarks.push(LandmarkPrecision {
            id: id.clone(),
            markings,
            sd_axis: [
                pooled_sd(&all, Some(0)),
                pooled_sd(&all, Some(1)),
                pooled_sd(&all, Some(2)),
            ],
            radial_sd: pooled_sd(&all, None),
            intra_tem: intra,
            intra_tem_pooled: tem(&pooled_groups),
            inter_tem: tem(&inter_groups),
            icc_inter: icc_2_1(&icc_rows),
            icc_intra,
            rank: 0,
        });
    }
    let mut order: Vec<usize> = (0..landmarks.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (
            landmarks[a].radial_sd.unwrap_or(f64::INFINITY),
            landmarks[b].radial_sd.unwrap_or(f64::INFINITY),
        );
        x.total_cmp(&y)
    });
    for (r, &i) in order.iter().enumerate() {
        landmarks[i].rank = r + 1;
    }
    let ranking = order.iter().map(|&i| landmarks[i].id.clone()).collect();
    let reference = choose_reference(scheme, &landmarks, fixed);
    PrecisionReport {
        landmarks,
        ranking,
        reference,
    }
}

/// The radial SD of a base landmark (mean of L and R for a bilateral one).
fn base_sd(scheme: &Scheme, landmarks: &[LandmarkPrecision], base: &str) -> Option<f64> {
    let sd = |id: String| {
        landmarks
            .iter()
            .find(|l| l.id == id)
            .and_then(|l| l.radial_sd)
    };
    let d = scheme.def(base)?;
    if d.bilateral {
        let v: Vec<f64> = [sd(format!("{base}L")), sd(format!("{base}R"))]
            .into_iter()
            .flatten()
            .collect();
        crate::stats::mean(&v)
    } else {
        sd(base.to_string())
    }
}

/// Chooses the reference pair (see the module docs).
pub fn choose_reference(
    scheme: &Scheme,
    landmarks: &[LandmarkPrecision],
    fixed: Option<&[String; 2]>,
) -> Option<ReferenceChoice> {
    let combined = |p: &[String; 2]| -> Option<f64> {
        let a = base_sd(scheme, landmarks, &p[0])?;
        let b = base_sd(scheme, landmarks, &p[1])?;
        Some((a * a + b * b).sqrt())
    };
    let mut candidates: Vec<([String; 2], f64)> = scheme
        .pairs
        .iter()
        .filter(|p| p.iter().all(|b| scheme.def(b).is_some_and(|d| d.palpable)))
        .filter_map(|p| combined(p).map(|c| (p.clone(), c)))
        .collect();
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    if let Some(f) = fixed {
        return Some(ReferenceChoice {
            pair: f.clone(),
            combined_sd: combined(f),
            fixed_by_user: true,
            candidates,
        });
    }
    let best = candidates.first()?.clone();
    Some(ReferenceChoice {
        pair: best.0,
        combined_sd: Some(best.1),
        fixed_by_user: false,
        candidates,
    })
}
