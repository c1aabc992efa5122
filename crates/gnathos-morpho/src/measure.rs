//! Pair lengths per specimen and side, and local ratios.
//!
//! For every scheme pair and side (see [`crate::scheme`]), the landmarks are snapped to the
//! surface, then the **length** L is measured by the chosen [`DistanceMethod`] — a geodesic
//! from `gnathos_geodesic::distance_matrix` (exact, heat or edge graph) or the straight-line
//! distance — together with the Euclidean distance between the snapped points. The **local
//! ratio** is `LR = L / R`, with R the reference pair's length on the same side by the same
//! method (the paper's definition; LR of the reference pair is 1).

use gnathos_geodesic::Method;
use gnathos_mesh::{LandmarkSet, SurfacePoint, TriMesh};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::scheme::{Scheme, Side};
use crate::snap::{snap_to_surface, SnapError, SnapOptions, SnapReport};

/// How a pair length is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DistanceMethod {
    /// Exact polyhedral geodesic (default).
    Exact,
    /// Heat-method geodesic.
    Heat,
    /// Shortest path along mesh edges (an upper bound of the geodesic).
    Graph,
    /// Straight line between the snapped points.
    Euclidean,
}

impl DistanceMethod {
    /// The geodesic method, if this is one.
    pub fn geodesic(self) -> Option<Method> {
        match self {
            DistanceMethod::Exact => Some(Method::Exact),
            DistanceMethod::Heat => Some(Method::Heat),
            DistanceMethod::Graph => Some(Method::Graph),
            DistanceMethod::Euclidean => None,
        }
    }

    /// Lower-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            DistanceMethod::Exact => "exact",
            DistanceMethod::Heat => "heat",
            DistanceMethod::Graph => "graph",
            DistanceMethod::Euclidean => "euclidean",
        }
    }

    /// Parses `exact | heat | graph | euclidean`.
    pub fn from_name(s: &str) -> Option<Self> {
        Some(match s.trim().to_ascii_lowercase().as_str() {
            "exact" => DistanceMethod::Exact,
            "heat" => DistanceMethod::Heat,
            "graph" => DistanceMethod::Graph,
            "euclidean" => DistanceMethod::Euclidean,
            _ => return None,
        })
    }
}

/// One pair on one side of one specimen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairMeasurement {
    /// Base ids of the pair (`["3", "7"]`).
    pub pair: [String; 2],
    /// Side.
    pub side: Side,
    /// Full ids (`["3", "7L"]`).
    pub ids: [String; 2],
    /// Length by the chosen method (mm); `None` if a landmark is missing.
    pub length: Option<f64>,
    /// Geodesic length (mm) when the method is geodesic.
    pub geodesic: Option<f64>,
    /// Euclidean distance between the snapped points (mm).
    pub euclidean: Option<f64>,
    /// `length / reference length` on this side.
    pub local_ratio: Option<f64>,
    /// Whether the pair was measured; never a silent null: see `reason`.
    #[serde(default)]
    pub status: PairStatus,
    /// Why the pair was not measured, or why its local ratio is absent
    /// (`landmark 7R is marked missing (line 12)`); `None` when everything was computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// Whether a pair could be measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PairStatus {
    /// Both landmarks were placed: the length is there.
    #[default]
    Measured,
    /// A landmark is missing or absent: no length (the reason says which and where).
    NotMeasured,
}

/// Why `id` has no snapped position in `set`, for a person.
fn why_missing(set: &LandmarkSet, id: &str) -> String {
    match set.get(id) {
        None => format!("landmark {id} is absent from the file"),
        Some(l) => match &l.place {
            Some(p) => format!("landmark {id} is marked missing ({p})"),
            None => format!("landmark {id} is marked missing"),
        },
    }
}

/// Every pair of a specimen, both sides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecimenMeasurements {
    /// Method of `length`.
    pub method: DistanceMethod,
    /// Reference pair (base ids).
    pub reference_pair: [String; 2],
    /// Reference length per side `[left, right]`.
    pub reference_length: [Option<f64>; 2],
    /// Pairs, left side first, in scheme order.
    pub pairs: Vec<PairMeasurement>,
}

impl SpecimenMeasurements {
    /// The measurement of a base pair on a side.
    pub fn get(&self, pair: &[String; 2], side: Side) -> Option<&PairMeasurement> {
        self.pairs
            .iter()
            .find(|p| &p.pair == pair && p.side == side)
    }
}

/// Why pairs could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum MeasureError {
    /// Snapping failed.
    #[error(transparent)]
    Snap(#[from] SnapError),
    /// The geodesic solver failed.
    #[error("{context}: geodesic ({method}) failed: {source}")]
    Geodesic {
        /// Which set.
        context: String,
        /// Method.
        method: &'static str,
        /// Solver error.
        #[source]
        source: gnathos_geodesic::GeodesicError,
    },
    /// The reference pair is not a scheme pair of known landmarks.
    #[error("reference pair ({}, {}) names landmarks unknown to scheme '{scheme}'", pair[0], pair[1])]
    BadReference {
        /// The pair.
        pair: [String; 2],
        /// Scheme name.
        scheme: String,
    },
}

/// One marking's pairs, snapped and indexed, before any length is computed: the first half
/// of [`measure_pairs`]. A caller measuring several markings of one mesh may compute the
/// geodesic lengths of all their [`PairPlan::wanted`] pairs in one
/// [`gnathos_geodesic::pair_distances`] call and hand each plan its share
/// ([`PairPlan::finish`]).
#[derive(Debug, Clone)]
pub struct PairPlan {
    reference: [String; 2],
    all_pairs: Vec<[String; 2]>,
    report: SnapReport,
    ids: Vec<String>,
    points: Vec<SurfacePoint>,
    positions: Vec<Point3<f64>>,
    wanted: Vec<(usize, usize)>,
}

impl PairPlan {
    /// The snapped landmarks.
    pub fn report(&self) -> &SnapReport {
        &self.report
    }

    /// The snapped landmarks, by value.
    pub fn into_report(self) -> SnapReport {
        self.report
    }

    /// The snapped surface points the pairs index (each landmark once).
    pub fn points(&self) -> &[SurfacePoint] {
        &self.points
    }

    /// The distinct (unordered) pairs of [`PairPlan::points`] whose lengths are needed.
    pub fn wanted(&self) -> &[(usize, usize)] {
        &self.wanted
    }

    /// The measurements, given `geo[k]`, the geodesic length of `wanted()[k]` (`None` when
    /// the method is not geodesic or no pair is wanted).
    pub fn finish(
        &self,
        set: &LandmarkSet,
        scheme: &Scheme,
        method: DistanceMethod,
        geo: Option<&[f64]>,
    ) -> SpecimenMeasurements {
        let PairPlan {
            reference,
            all_pairs,
            report,
            ids,
            positions,
            wanted,
            ..
        } = self;
        let index = |id: &str| ids.iter().position(|x| x == id);
        let lengths = |full: &[String; 2]| -> (Option<f64>, Option<f64>) {
            match (index(&full[0]), index(&full[1])) {
                (Some(a), Some(b)) => {
                    let e = (positions[a] - positions[b]).norm();
                    let g = geo.map(|d| {
                        if a == b {
                            0.0
                        } else {
                            let k = wanted
                                .iter()
                                .position(|&w| w == (a, b) || w == (b, a))
                                .expect("every scheme pair was solved");
                            d[k]
                        }
                    });
                    (g, Some(e))
                }
                _ => (None, None),
            }
        };
        let mut out = SpecimenMeasurements {
            method,
            reference_pair: reference.clone(),
            reference_length: [None, None],
            pairs: Vec::new(),
        };
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            let Some(ref_ids) = scheme.pair_ids(reference, side) else {
                continue;
            };
            let (g, e) = lengths(&ref_ids);
            let r = if method.geodesic().is_some() { g } else { e };
            let unplaced = |full: &[String; 2]| -> Option<String> {
                let why: Vec<String> = full
                    .iter()
                    .filter(|id| report.get(id).is_none())
                    .map(|id| why_missing(set, id))
                    .collect();
                (!why.is_empty()).then(|| why.join("; "))
            };
            let reference_reason = unplaced(&ref_ids);
            out.reference_length[k] = r;
            for p in all_pairs {
                let Some(full) = scheme.pair_ids(p, side) else {
                    continue;
                };
                let (g, e) = lengths(&full);
                let length = if method.geodesic().is_some() { g } else { e };
                let local_ratio = match (length, r) {
                    (Some(l), Some(r)) if r > 0.0 => Some(l / r),
                    _ => None,
                };
                let (status, reason) = match (length, unplaced(&full)) {
                    (None, why) => (
                        PairStatus::NotMeasured,
                        Some(why.unwrap_or_else(|| "no length could be computed".into())),
                    ),
                    (Some(_), _) if local_ratio.is_some() => (PairStatus::Measured, None),
                    (Some(_), _) => (
                        PairStatus::Measured,
                        Some(format!(
                            "local ratio not computed: reference pair ({}, {}) {}",
                            ref_ids[0],
                            ref_ids[1],
                            match &reference_reason {
                                Some(w) => format!("not measured: {w}"),
                                None => "has zero length".into(),
                            }
                        )),
                    ),
                };
                out.pairs.push(PairMeasurement {
                    pair: p.clone(),
                    side,
                    ids: full,
                    length,
                    geodesic: g,
                    euclidean: e,
                    local_ratio,
                    status,
                    reason,
                });
            }
        }
        out
    }
}

/// Snaps `set` and lists the pairs [`measure_pairs`] measures (the scheme's pairs and the
/// reference pair, both sides); `reference_pair` overrides the scheme's.
pub fn plan_pairs(
    mesh: &TriMesh,
    set: &LandmarkSet,
    scheme: &Scheme,
    reference_pair: Option<&[String; 2]>,
    snap: &SnapOptions,
    context: &str,
) -> Result<PairPlan, MeasureError> {
    let reference = reference_pair.unwrap_or(&scheme.reference_pair).clone();
    if scheme.pair_ids(&reference, Side::Left).is_none() {
        return Err(MeasureError::BadReference {
            pair: reference,
            scheme: scheme.name.clone(),
        });
    }
    let report = snap_to_surface(mesh, set, snap, context)?;
    // Points involved in any pair, once each.
    let mut all_pairs: Vec<[String; 2]> = scheme.pairs.clone();
    if !all_pairs.contains(&reference) {
        all_pairs.push(reference.clone());
    }
    let mut ids: Vec<String> = Vec::new();
    for side in Side::BOTH {
        for p in &all_pairs {
            if let Some(full) = scheme.pair_ids(p, side) {
                for id in full {
                    if report.get(&id).is_some() && !ids.contains(&id) {
                        ids.push(id);
                    }
                }
            }
        }
    }
    let points: Vec<SurfacePoint> = ids
        .iter()
        .filter_map(|i| report.get(i).map(|l| l.surface_point))
        .collect();
    let positions: Vec<Point3<f64>> = ids
        .iter()
        .filter_map(|i| report.get(i).map(|l| Point3::from(l.position)))
        .collect();
    let index = |id: &str| ids.iter().position(|x| x == id);
    // Only the pairs the scheme asks for are solved.
    let mut wanted: Vec<(usize, usize)> = Vec::new();
    for side in Side::BOTH {
        for p in &all_pairs {
            if let Some(full) = scheme.pair_ids(p, side) {
                if let (Some(a), Some(b)) = (index(&full[0]), index(&full[1])) {
                    if a != b && !wanted.contains(&(a, b)) && !wanted.contains(&(b, a)) {
                        wanted.push((a, b));
                    }
                }
            }
        }
    }
    Ok(PairPlan {
        reference,
        all_pairs,
        report,
        ids,
        points,
        positions,
        wanted,
    })
}

/// Measures every scheme pair (and the reference pair) on both sides of one specimen.
///
/// Landmarks are snapped first (`snap` options); `reference_pair` overrides the scheme's.
/// [`plan_pairs`], [`gnathos_geodesic::pair_distances`] over the wanted pairs, then
/// [`PairPlan::finish`].
pub fn measure_pairs(
    mesh: &TriMesh,
    set: &LandmarkSet,
    scheme: &Scheme,
    reference_pair: Option<&[String; 2]>,
    method: DistanceMethod,
    snap: &SnapOptions,
    context: &str,
) -> Result<(SpecimenMeasurements, SnapReport), MeasureError> {
    let plan = plan_pairs(mesh, set, scheme, reference_pair, snap, context)?;
    let geo: Option<Vec<f64>> = match method.geodesic() {
        Some(m) if !plan.wanted.is_empty() => Some(
            gnathos_geodesic::pair_distances(mesh, &plan.points, &plan.wanted, m).map_err(
                |source| MeasureError::Geodesic {
                    context: context.into(),
                    method: m.as_str(),
                    source,
                },
            )?,
        ),
        _ => None,
    };
    let out = plan.finish(set, scheme, method, geo.as_deref());
    Ok((out, plan.report))
}
