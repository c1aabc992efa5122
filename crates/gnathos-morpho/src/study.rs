//! The study: manifest (`docs/study-manifest.md`), loading, and the whole analysis.
//!
//! [`Manifest::from_file`] parses and checks the manifest, listing every problem at once.
//! [`load_study`] reads every landmark file (any format gnathos reads), converts a file that
//! *declares* other units or another frame to the manifest's, assumes the manifest's for a file
//! that declares nothing, and validates every set against the scheme (all problems in one
//! error). [`run_study`] snaps, checks sides, measures every marking and the consensus, and
//! computes precision, local and global ratios, summaries, asymmetry and LR averages.
//! Meshes are loaded by a caller-supplied function (the CLI passes `gnathos_io::read_mesh`),
//! so this crate parses no mesh file itself.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use gnathos_io::landmarks::read_landmarks;
use gnathos_mesh::{Frame, LandmarkSet, SurfacePoint, TriMesh, Units};
use serde::{Deserialize, Serialize};

use crate::measure::{measure_pairs, DistanceMethod, MeasureError, SpecimenMeasurements};
use crate::observers::{consensus, precision, Observation, PrecisionReport, SpecimenObservations};
use crate::ratios::{
    asymmetry, global_ratios, local_ratio_averages, summarize, AsymmetryRecord, GlobalRatioRecord,
    LocalRatioAverage, LocalRatioRecord, RatioSummary,
};
use crate::scheme::{Scheme, SchemeError};
use crate::sides::{check_sides, SideCheck, SideCheckOptions};
use crate::snap::{SnapError, SnapOptions, SnapReport};

/// The manifest as written (`study.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Free text.
    pub name: String,
    /// `paper31` or a path to a scheme TOML.
    pub scheme: String,
    /// `mm`, `cm` or `m`.
    pub units: String,
    /// `RAS` or `LPS`.
    pub frame: String,
    /// Optional override of the reference pair.
    #[serde(default)]
    pub reference_pair: Option<[String; 2]>,
    /// Name the landmarks of positional files (TPS, Morphologika, geomorph arrays, Morpho's
    /// `S0000` names) with the scheme's ids in file order, for every observation (the
    /// study-wide `--ids-in-scheme-order`; an observation's own key overrides it).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub ids_in_scheme_order: bool,
    /// Specimens.
    pub specimens: Vec<SpecimenEntry>,
}

/// One specimen of the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecimenEntry {
    /// Unique id.
    pub id: String,
    /// Mesh path.
    pub mesh: PathBuf,
    /// True landmark positions (synthetic data).
    #[serde(default)]
    pub truth: Option<PathBuf>,
    /// Generator parameters (synthetic data).
    #[serde(default)]
    pub parameters: Option<PathBuf>,
    /// Markings.
    #[serde(default)]
    pub observations: Vec<ObservationEntry>,
}

/// One marking of the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationEntry {
    /// Observer name.
    pub observer: String,
    /// Session (1-based).
    pub session: u32,
    /// Landmark file.
    pub landmarks: PathBuf,
    /// Which set of a multi-specimen landmark file (its name, else a 1-based index; the
    /// `--specimen` of other commands). Without it a multi-set file must hold a set named
    /// after the specimen id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specimen: Option<String>,
    /// This observation's `ids_in_scheme_order` (overrides the manifest's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ids_in_scheme_order: Option<bool>,
}

/// A checked manifest with resolved paths.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedManifest {
    /// As written, paths resolved against the manifest's folder.
    pub manifest: Manifest,
    /// The manifest file.
    pub path: PathBuf,
    /// The scheme.
    pub scheme: Scheme,
    /// Units.
    pub units: Units,
    /// Frame.
    pub frame: Frame,
}

/// Study errors.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The manifest could not be read.
    #[error("cannot read study manifest {}: {source}", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// OS error.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax or structure.
    #[error("{}: {message}", path.display())]
    Toml {
        /// File.
        path: PathBuf,
        /// Parser message with line and column.
        message: String,
    },
    /// Every problem found.
    #[error("{}: {} problem(s):\n  - {}", path.display(), problems.len(), problems.join("\n  - "))]
    Invalid {
        /// File.
        path: PathBuf,
        /// Problems.
        problems: Vec<String>,
    },
    /// A mesh could not be loaded.
    #[error("specimen {specimen}: cannot load mesh {}: {message}", path.display())]
    Mesh {
        /// Specimen.
        specimen: String,
        /// Mesh path.
        path: PathBuf,
        /// Loader message.
        message: String,
    },
    /// Snapping refused a set.
    #[error(transparent)]
    Snap(#[from] SnapError),
    /// Measuring failed.
    #[error(transparent)]
    Measure(#[from] MeasureError),
}

impl Manifest {
    /// Reads and checks a manifest (every problem listed in one error).
    pub fn from_file(path: &Path) -> Result<CheckedManifest, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|source| StudyError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str_at(&text, path)
    }

    /// Parses and checks manifest text; `path` locates relative files and names errors.
    pub fn from_str_at(text: &str, path: &Path) -> Result<CheckedManifest, StudyError> {
        let mut m: Manifest = toml::from_str(text).map_err(|e| StudyError::Toml {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut problems = Vec::new();
        let units = m
            .units
            .parse::<Units>()
            .map_err(|e| problems.push(e.to_string()))
            .ok();
        let frame = m
            .frame
            .parse::<Frame>()
            .map_err(|e| problems.push(e.to_string()))
            .ok();
        let scheme = match Scheme::resolve(&m.scheme, &base) {
            Ok(s) => Some(s),
            Err(e) => {
                problems.push(format!("scheme: {e}"));
                None
            }
        };
        if let (Some(s), Some(r)) = (&scheme, &m.reference_pair) {
            for id in r {
                if s.def(id).is_none() {
                    problems.push(format!(
                        "reference_pair names '{id}', unknown to scheme '{}'",
                        s.name
                    ));
                }
            }
        }
        if m.specimens.is_empty() {
            problems.push("no [[specimens]]".into());
        }
        let mut ids = BTreeSet::new();
        let mut first_keys: Option<(String, BTreeSet<(String, u32)>)> = None;
        for s in &mut m.specimens {
            if !ids.insert(s.id.clone()) {
                problems.push(format!("specimen id '{}' is used twice", s.id));
            }
            s.mesh = base.join(&s.mesh);
            if !s.mesh.is_file() {
                problems.push(format!(
                    "specimen {}: mesh {} does not exist",
                    s.id,
                    s.mesh.display()
                ));
            }
            for p in [&mut s.truth, &mut s.parameters].into_iter().flatten() {
                *p = base.join(&*p);
                if !p.is_file() {
                    problems.push(format!(
                        "specimen {}: file {} does not exist",
                        s.id,
                        p.display()
                    ));
                }
            }
            let mut keys = BTreeSet::new();
            for o in &mut s.observations {
                o.landmarks = base.join(&o.landmarks);
                if !o.landmarks.is_file() {
                    problems.push(format!(
                        "specimen {}: landmark file {} does not exist",
                        s.id,
                        o.landmarks.display()
                    ));
                }
                if o.session == 0 {
                    problems.push(format!(
                        "specimen {}: observer {} has session 0; sessions are 1-based",
                        s.id, o.observer
                    ));
                }
                if !keys.insert((o.observer.clone(), o.session)) {
                    problems.push(format!(
                        "specimen {}: observer {} session {} is listed twice",
                        s.id, o.observer, o.session
                    ));
                }
            }
            if s.observations.is_empty() {
                problems.push(format!("specimen {}: no [[specimens.observations]]", s.id));
            }
            match &first_keys {
                None => first_keys = Some((s.id.clone(), keys)),
                Some((fid, fk)) if *fk != keys => {
                    let show = |k: &BTreeSet<(String, u32)>| {
                        k.iter()
                            .map(|(o, s)| format!("{o}/s{s}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    };
                    problems.push(format!("specimen {} has observations [{}] but specimen {fid} has [{}]: every specimen needs the same (observer, session) pairs", s.id, show(&keys), show(fk)));
                }
                _ => {}
            }
        }
        match (problems.is_empty(), scheme, units, frame) {
            (true, Some(scheme), Some(units), Some(frame)) => Ok(CheckedManifest {
                manifest: m,
                path: path.to_path_buf(),
                scheme,
                units,
                frame,
            }),
            _ => Err(StudyError::Invalid {
                path: path.to_path_buf(),
                problems,
            }),
        }
    }
}

/// A loaded study: every marking, converted to the manifest's frame and units, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedStudy {
    /// The manifest.
    pub checked: CheckedManifest,
    /// Markings per specimen, in manifest order.
    pub specimens: Vec<SpecimenObservations>,
}

/// Converts a set to the given frame and units (declared ones are converted; undeclared assumed).
pub fn convert_set(set: &LandmarkSet, frame: Frame, units: Units) -> LandmarkSet {
    gnathos_mesh::convert_landmarks(
        set,
        gnathos_mesh::ConversionTarget::new(Some(frame), Some(units)),
    )
    .0
}

/// Reads every landmark file of a checked manifest (every problem in one error).
pub fn load_study(checked: CheckedManifest) -> Result<LoadedStudy, StudyError> {
    let mut problems = Vec::new();
    let mut specimens = Vec::new();
    for s in &checked.manifest.specimens {
        let mut observations = Vec::new();
        for o in &s.observations {
            let sets = match read_landmarks(&o.landmarks) {
                Ok(v) => v,
                Err(e) => {
                    problems.push(e.to_string());
                    continue;
                }
            };
            let set = if sets.len() == 1 {
                sets.into_iter().next().map(|n| n.set)
            } else {
                let found = sets
                    .iter()
                    .position(|n| n.name.as_deref() == Some(s.id.as_str()));
                match found {
                    Some(i) => sets.into_iter().nth(i).map(|n| n.set),
                    None => {
                        problems.push(format!(
                            "{}: holds {} landmark sets and none is named '{}'",
                            o.landmarks.display(),
                            sets.len(),
                            s.id
                        ));
                        None
                    }
                }
            };
            let Some(set) = set else { continue };
            let set = convert_set(&set, checked.frame, checked.units);
            if let Err(e) = checked
                .scheme
                .validate(&set, &o.landmarks.display().to_string())
            {
                problems.push(e.to_string());
            }
            observations.push(Observation {
                observer: o.observer.clone(),
                session: o.session,
                set,
            });
        }
        specimens.push(SpecimenObservations {
            specimen: s.id.clone(),
            observations,
        });
    }
    if problems.is_empty() {
        Ok(LoadedStudy { checked, specimens })
    } else {
        Err(StudyError::Invalid {
            path: checked.path.clone(),
            problems,
        })
    }
}

/// Options of [`run_study`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyOptions {
    /// Length method.
    pub method: DistanceMethod,
    /// Snapping thresholds.
    pub snap: SnapOptions,
    /// Side check options (`up` for meshes in arbitrary frames).
    pub sides: SideCheckOptions,
    /// Also compute the geodesic EDMA mean form (a full landmark × landmark geodesic matrix
    /// per specimen: the most expensive part of a study).
    pub geodesic_edma: bool,
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            method: DistanceMethod::Exact,
            snap: SnapOptions::default(),
            sides: SideCheckOptions::default(),
            geodesic_edma: true,
        }
    }
}

/// Snapping and side check of one marking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarkingCheck {
    /// Specimen.
    pub specimen: String,
    /// Observer (`consensus` for the mean).
    pub observer: String,
    /// Session (0 for the consensus).
    pub session: u32,
    /// Largest snap offset (mm).
    pub max_snap_offset_mm: f64,
    /// Landmarks moved more than the warning threshold.
    pub snap_warnings: Vec<(String, f64)>,
    /// Side check, when it could run.
    pub sides: Option<SideCheck>,
}

/// Everything a study computes; serialises to JSON, tables via [`StudyResults::write_tables`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyResults {
    /// Study name.
    pub name: String,
    /// Scheme name.
    pub scheme: String,
    /// Length method.
    pub method: DistanceMethod,
    /// The reference pair used.
    pub reference_pair: [String; 2],
    /// Observer precision and the reference-pair choice.
    pub precision: PrecisionReport,
    /// Snap and side checks.
    pub checks: Vec<MarkingCheck>,
    /// Every local ratio (markings and consensus).
    pub local_ratios: Vec<LocalRatioRecord>,
    /// Every global ratio.
    pub global_ratios: Vec<GlobalRatioRecord>,
    /// GR summaries over the observers' markings (consensus excluded).
    pub summaries: Vec<RatioSummary>,
    /// GR summaries of the consensus markings.
    pub consensus_summaries: Vec<RatioSummary>,
    /// Left/right asymmetry.
    pub asymmetry: Vec<AsymmetryRecord>,
    /// LR averages per observer × session (Figure 7).
    pub local_ratio_averages: Vec<LocalRatioAverage>,
    /// EDMA mean forms of the consensus markings, when every specimen has the landmarks.
    pub edma: Option<StudyEdma>,
    /// Every pair a marking could not measure, with why (no local or global ratio for it).
    /// (Absent from results.json files written before it existed: read as none.)
    #[serde(default)]
    pub skipped_pairs: Vec<SkippedPair>,
}

/// EDMA mean forms over the study's specimens (consensus markings, snapped).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyEdma {
    /// Landmark ids (rows and columns), the scheme ids placed on every specimen.
    pub ids: Vec<String>,
    /// Euclidean mean form, Lele's moment estimator (D = 3), mm.
    pub euclidean_mean_form: Vec<Vec<f64>>,
    /// Geodesic mean form (plain mean of the geodesic form matrices) when the method is geodesic, mm.
    pub geodesic_mean_form: Option<Vec<Vec<f64>>>,
}

/// Observer name used for consensus records.
pub const CONSENSUS: &str = "consensus";

fn records_of(
    specimen: &str,
    observer: &str,
    session: u32,
    m: &SpecimenMeasurements,
) -> Vec<LocalRatioRecord> {
    m.pairs
        .iter()
        .filter_map(|p| {
            Some(LocalRatioRecord {
                specimen: specimen.into(),
                observer: observer.into(),
                session,
                side: p.side,
                pair: p.pair.clone(),
                length: p.length?,
                euclidean: p.euclidean,
                local_ratio: p.local_ratio?,
            })
        })
        .collect()
}

/// What every specimen's measurement needs from the whole study, computed from the landmark
/// files alone (no mesh): observer precision, the reference pair, and the landmarks of the
/// EDMA forms. Cheap; a sharded run computes it in every shard (the same bytes each time) and
/// carries it to the merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyPlan {
    /// Study name.
    pub name: String,
    /// Scheme name.
    pub scheme: String,
    /// Length method.
    pub method: DistanceMethod,
    /// Also the geodesic EDMA mean form.
    pub geodesic_edma: bool,
    /// Observer precision and the reference-pair choice.
    pub precision: PrecisionReport,
    /// The reference pair used.
    pub reference_pair: [String; 2],
    /// Scheme landmarks placed in every specimen's consensus marking (the EDMA form's rows and
    /// columns); empty when fewer than two.
    pub edma_ids: Vec<String>,
    /// Number of specimens in the manifest.
    pub specimens: usize,
}

/// One specimen's share of a study: its snap and side checks, its local ratios (markings and
/// consensus) and its EDMA form matrices over [`StudyPlan::edma_ids`]. Everything
/// [`combine_study`] needs, so a study can be measured specimen by specimen (in separate
/// processes) and combined later with the same floating-point results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecimenStudy {
    /// Specimen id.
    pub specimen: String,
    /// Snap and side checks, markings in manifest order, then the consensus.
    pub checks: Vec<MarkingCheck>,
    /// Local ratios, same order.
    pub local_ratios: Vec<LocalRatioRecord>,
    /// Euclidean form matrix (rows) of the snapped consensus; `None` when it could not be formed.
    pub euclidean_form: Option<Vec<Vec<f64>>>,
    /// Geodesic form matrix (rows) when the method is geodesic and it was asked for.
    pub geodesic_form: Option<Vec<Vec<f64>>>,
    /// Pairs a marking could not measure (a landmark marked missing, or absent under
    /// `--allow-missing`), same order as `local_ratios`. (Absent from part files written
    /// before it existed: read as none.)
    #[serde(default)]
    pub skipped_pairs: Vec<SkippedPair>,
}

/// A pair of one marking that has no local ratio (and so no global ratio), with why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SkippedPair {
    /// Specimen id.
    pub specimen: String,
    /// Observer (`consensus` for the consensus marking).
    pub observer: String,
    /// Session (0 for the consensus).
    pub session: u32,
    /// Side.
    pub side: crate::scheme::Side,
    /// Base ids of the pair (`["7", "13"]`).
    pub pair: [String; 2],
    /// Why (`landmark 13R is absent from the file`).
    pub reason: String,
}

/// The pairs of one marking's measurements that [`records_of`] leaves out.
fn skipped_of(
    specimen: &str,
    observer: &str,
    session: u32,
    m: &SpecimenMeasurements,
) -> Vec<SkippedPair> {
    m.pairs
        .iter()
        .filter(|p| p.length.is_none() || p.local_ratio.is_none())
        .map(|p| SkippedPair {
            specimen: specimen.into(),
            observer: observer.into(),
            session,
            side: p.side,
            pair: p.pair.clone(),
            reason: p
                .reason
                .clone()
                .unwrap_or_else(|| "not measured".to_string()),
        })
        .collect()
}

/// The study-wide part of [`run_study`]: precision, reference pair, EDMA landmarks.
pub fn plan_study(study: &LoadedStudy, options: &StudyOptions) -> StudyPlan {
    let c = &study.checked;
    let scheme = &c.scheme;
    let prec = precision(scheme, &study.specimens, c.manifest.reference_pair.as_ref());
    let reference = prec
        .reference
        .as_ref()
        .map(|r| r.pair.clone())
        .unwrap_or_else(|| scheme.reference_pair.clone());
    // A landmark is placed in the consensus iff some observation places it (snapping keeps
    // every placed landmark or refuses the set), so this matches the snapped sets.
    let placed: Vec<BTreeSet<&str>> = study
        .specimens
        .iter()
        .map(|s| {
            s.observations
                .iter()
                .flat_map(|o| o.set.landmarks.iter())
                .filter(|l| l.position.is_some())
                .map(|l| l.id.as_str())
                .collect()
        })
        .collect();
    let mut edma_ids: Vec<String> = scheme
        .ids()
        .into_iter()
        .filter(|id| placed.iter().all(|p| p.contains(id.as_str())))
        .collect();
    if edma_ids.len() < 2 || placed.is_empty() {
        edma_ids.clear();
    }
    StudyPlan {
        name: c.manifest.name.clone(),
        scheme: scheme.name.clone(),
        method: options.method,
        geodesic_edma: options.geodesic_edma,
        precision: prec,
        reference_pair: reference,
        edma_ids,
        specimens: c.manifest.specimens.len(),
    }
}

/// Measures specimen `index` (manifest order) of a study planned by [`plan_study`]: loads its
/// mesh, snaps and checks every marking and the consensus, measures every pair, and forms the
/// EDMA matrices.
pub fn measure_specimen(
    study: &LoadedStudy,
    plan: &StudyPlan,
    index: usize,
    load_mesh: &dyn Fn(&Path) -> Result<TriMesh, String>,
    options: &StudyOptions,
) -> Result<SpecimenStudy, StudyError> {
    let c = &study.checked;
    let scheme = &c.scheme;
    let (Some(entry), Some(obs)) = (c.manifest.specimens.get(index), study.specimens.get(index))
    else {
        return Err(StudyError::Invalid {
            path: c.path.clone(),
            problems: vec![format!(
                "specimen index {index} is out of range: the study has {} specimens",
                c.manifest.specimens.len()
            )],
        });
    };
    let mut mesh = load_mesh(&entry.mesh).map_err(|message| StudyError::Mesh {
        specimen: entry.id.clone(),
        path: entry.mesh.clone(),
        message,
    })?;
    if mesh.frame().is_none() {
        mesh.set_frame(Some(c.frame));
    }
    if mesh.units().is_none() {
        mesh.set_units(Some(c.units));
    }
    let (cons, _) = consensus(
        &obs.observations,
        Some(&mesh),
        &options.snap,
        &format!("specimen {} consensus", entry.id),
    )?;
    let markings: Vec<(&str, u32, &LandmarkSet)> = obs
        .observations
        .iter()
        .map(|o| (o.observer.as_str(), o.session, &o.set))
        .chain(std::iter::once((CONSENSUS, 0, &cons)))
        .collect();
    let measured = match measure_batched(&mesh, &markings, &cons, scheme, plan, options, &entry.id)
    {
        Some(m) => m,
        // Other methods, or a failure: one marking at a time (the failure's own error).
        None => measure_one_by_one(&mesh, &markings, &cons, scheme, plan, options, &entry.id)?,
    };
    let mut checks = Vec::new();
    let mut local = Vec::new();
    let mut skipped = Vec::new();
    for (&(observer, session, set), (m, report)) in markings.iter().zip(&measured.markings) {
        let ctx = format!("specimen {} {observer} s{session}", entry.id);
        let sides = check_sides(set, scheme, Some(&mesh), &options.sides, &ctx).ok();
        checks.push(MarkingCheck {
            specimen: entry.id.clone(),
            observer: observer.into(),
            session,
            max_snap_offset_mm: report.max_offset_mm,
            snap_warnings: report.warnings.clone(),
            sides,
        });
        local.extend(records_of(&entry.id, observer, session, m));
        skipped.extend(skipped_of(&entry.id, observer, session, m));
    }
    let (euclidean_form, geodesic_form) = (measured.euclidean_form, measured.geodesic_form);
    Ok(SpecimenStudy {
        specimen: entry.id.clone(),
        checks,
        local_ratios: local,
        euclidean_form,
        geodesic_form,
        skipped_pairs: skipped,
    })
}

/// One specimen's markings measured (manifest order, then the consensus) and its forms.
struct Measured {
    markings: Vec<(SpecimenMeasurements, SnapReport)>,
    euclidean_form: Option<FormRows>,
    geodesic_form: Option<FormRows>,
}

/// Each marking's pairs by [`measure_pairs`], then the forms by [`specimen_forms`]: one
/// geodesic computation per marking and one per form.
fn measure_one_by_one(
    mesh: &TriMesh,
    markings: &[(&str, u32, &LandmarkSet)],
    cons: &LandmarkSet,
    scheme: &Scheme,
    plan: &StudyPlan,
    options: &StudyOptions,
    specimen: &str,
) -> Result<Measured, StudyError> {
    let mut out = Vec::with_capacity(markings.len());
    for &(observer, session, set) in markings {
        let ctx = format!("specimen {specimen} {observer} s{session}");
        out.push(measure_pairs(
            mesh,
            set,
            scheme,
            Some(&plan.reference_pair),
            options.method,
            &options.snap,
            &ctx,
        )?);
    }
    let (euclidean_form, geodesic_form) = specimen_forms(mesh, cons, plan, options);
    Ok(Measured {
        markings: out,
        euclidean_form,
        geodesic_form,
    })
}

/// The same results as [`measure_one_by_one`] (to the exact engine's direction symmetry,
/// ~1e-13 relative) from **one** exact [`gnathos_geodesic::pair_distances`] call per
/// specimen: every marking's pairs and the geodesic form's, over the distinct surface points
/// (a consensus landmark in the form and in the consensus pairs is one point, its pairs one
/// pair). One solver, one set of graph bounds, and one longest-first schedule over all the
/// rows keep both cores busy to the end. `None` for other methods or when anything fails
/// (the caller then measures one by one and reports that path's error).
fn measure_batched(
    mesh: &TriMesh,
    markings: &[(&str, u32, &LandmarkSet)],
    cons: &LandmarkSet,
    scheme: &Scheme,
    plan: &StudyPlan,
    options: &StudyOptions,
    specimen: &str,
) -> Option<Measured> {
    use crate::measure::plan_pairs;
    if options.method != DistanceMethod::Exact {
        return None;
    }
    let mut plans = Vec::with_capacity(markings.len());
    for &(observer, session, set) in markings {
        let ctx = format!("specimen {specimen} {observer} s{session}");
        plans.push(
            plan_pairs(
                mesh,
                set,
                scheme,
                Some(&plan.reference_pair),
                &options.snap,
                &ctx,
            )
            .ok()?,
        );
    }
    // The Euclidean form as before; the geodesic form's points are the consensus marking's
    // snapped points (the same set snapped with the same options).
    let euclidean_form = if plan.edma_ids.len() < 2 {
        None
    } else {
        crate::edma::specimen_form_matrix(
            mesh,
            cons,
            &plan.edma_ids,
            DistanceMethod::Euclidean,
            &options.snap,
            "consensus",
        )
        .ok()
        .map(|m| to_rows(&m))
    };
    let comp = mesh.topology().face_component();
    let form_points: Option<Vec<SurfacePoint>> = (options.geodesic_edma
        && euclidean_form.is_some())
    .then(|| {
        let report = plans.last()?.report();
        let pts: Vec<SurfacePoint> = plan
            .edma_ids
            .iter()
            .map(|id| report.get(id).map(|l| l.surface_point))
            .collect::<Option<_>>()?;
        // Points on different components: no geodesic form (as `distance_matrix` refuses).
        let c0 = comp[pts.first()?.face as usize];
        pts.iter()
            .all(|p| comp[p.face as usize] == c0)
            .then_some(pts)
    })
    .flatten();
    // Distinct surface points (same face, same barycentric bits), then every pair.
    let mut points: Vec<SurfacePoint> = Vec::new();
    let mut index_of = std::collections::HashMap::new();
    let mut global = |p: &SurfacePoint| -> usize {
        let key = (p.face, p.bary.map(f64::to_bits));
        *index_of.entry(key).or_insert_with(|| {
            points.push(*p);
            points.len() - 1
        })
    };
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    let mut spans = Vec::with_capacity(plans.len());
    for p in &plans {
        let local: Vec<usize> = p.points().iter().map(&mut global).collect();
        let start = pairs.len();
        pairs.extend(p.wanted().iter().map(|&(a, b)| (local[a], local[b])));
        spans.push(start..pairs.len());
    }
    let form_start = pairs.len();
    let form_index: Vec<usize> = form_points.iter().flatten().map(&mut global).collect();
    for i in 0..form_index.len() {
        for j in i + 1..form_index.len() {
            pairs.push((form_index[i], form_index[j]));
        }
    }
    let d = if pairs.is_empty() {
        Vec::new()
    } else {
        gnathos_geodesic::pair_distances(mesh, &points, &pairs, gnathos_geodesic::Method::Exact)
            .ok()?
    };
    let mut out = Vec::with_capacity(plans.len());
    for ((&(_, _, set), p), span) in markings.iter().zip(plans).zip(spans) {
        let geo = (!span.is_empty()).then(|| &d[span]);
        let m = p.finish(set, scheme, options.method, geo);
        out.push((m, p.into_report()));
    }
    // The form as `geodesic_form_matrix` builds it: (d_ij + d_ji) / 2 of a symmetric matrix.
    let geodesic_form = form_points.map(|pts| {
        let k = pts.len();
        let mut rows = vec![vec![0.0; k]; k];
        let mut next = form_start;
        for i in 0..k {
            for j in i + 1..k {
                let x = d[next];
                next += 1;
                rows[i][j] = 0.5 * (x + x);
                rows[j][i] = 0.5 * (x + x);
            }
        }
        rows
    });
    Some(Measured {
        markings: out,
        euclidean_form,
        geodesic_form,
    })
}

/// The study-wide statistics from every specimen's share, in manifest order: global ratios
/// over every specimen pair, summaries, asymmetry, LR averages, EDMA mean forms. The same
/// floating-point operations in the same order as [`run_study`], so results are identical
/// however the specimens were measured.
pub fn combine_study(
    plan: &StudyPlan,
    specimens: Vec<SpecimenStudy>,
) -> Result<StudyResults, StudyError> {
    if specimens.len() != plan.specimens {
        return Err(StudyError::Invalid {
            path: PathBuf::new(),
            problems: vec![format!(
                "{} specimen result(s) for a study of {} specimens",
                specimens.len(),
                plan.specimens
            )],
        });
    }
    let mut checks = Vec::new();
    let mut local = Vec::new();
    let mut skipped = Vec::new();
    let mut euclidean_forms = Some(Vec::new());
    let mut geodesic_forms = Some(Vec::new());
    for s in specimens {
        checks.extend(s.checks);
        local.extend(s.local_ratios);
        skipped.extend(s.skipped_pairs);
        let to_matrix = |rows: Vec<Vec<f64>>| from_rows(&rows);
        euclidean_forms = euclidean_forms
            .zip(s.euclidean_form.and_then(to_matrix))
            .map(|(mut v, f)| {
                v.push(f);
                v
            });
        geodesic_forms =
            geodesic_forms
                .zip(s.geodesic_form.and_then(to_matrix))
                .map(|(mut v, f)| {
                    v.push(f);
                    v
                });
    }
    let edma = study_edma(plan, euclidean_forms, geodesic_forms);
    let reference = plan.reference_pair.clone();
    let grs = global_ratios(&local);
    let (cons_gr, obs_gr): (Vec<_>, Vec<_>) =
        grs.iter().cloned().partition(|g| g.observer == CONSENSUS);
    let obs_local: Vec<LocalRatioRecord> = local
        .iter()
        .filter(|r| r.observer != CONSENSUS)
        .cloned()
        .collect();
    Ok(StudyResults {
        name: plan.name.clone(),
        scheme: plan.scheme.clone(),
        method: plan.method,
        summaries: summarize(&obs_gr, &reference),
        consensus_summaries: summarize(&cons_gr, &reference),
        reference_pair: reference,
        precision: plan.precision.clone(),
        checks,
        asymmetry: asymmetry(&local),
        local_ratio_averages: local_ratio_averages(&obs_local),
        global_ratios: grs,
        local_ratios: local,
        edma,
        skipped_pairs: skipped,
    })
}

/// Runs the analysis; `load_mesh` loads a mesh file (its frame/units default to the manifest's).
/// [`plan_study`], then [`measure_specimen`] for each specimen, then [`combine_study`].
pub fn run_study(
    study: &LoadedStudy,
    load_mesh: &dyn Fn(&Path) -> Result<TriMesh, String>,
    options: &StudyOptions,
) -> Result<StudyResults, StudyError> {
    let plan = plan_study(study, options);
    let specimens = (0..study.specimens.len())
        .map(|i| measure_specimen(study, &plan, i, load_mesh, options))
        .collect::<Result<Vec<_>, _>>()?;
    combine_study(&plan, specimens)
}

/// A form matrix as rows (how [`SpecimenStudy`] and the results carry it).
type FormRows = Vec<Vec<f64>>;

fn to_rows(m: &crate::edma::FormMatrix) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn from_rows(rows: &[Vec<f64>]) -> Option<crate::edma::FormMatrix> {
    let k = rows.len();
    rows.iter()
        .all(|r| r.len() == k)
        .then(|| crate::edma::FormMatrix::from_fn(k, k, |i, j| rows[i][j]))
}

/// One specimen's EDMA form matrices over the plan's landmarks (snapped consensus): Euclidean
/// always, geodesic when the method is geodesic and `geodesic_edma` is set. `None` where a
/// form cannot be built (fewer than two common landmarks, a snapping or geodesic failure).
fn specimen_forms(
    mesh: &TriMesh,
    consensus: &LandmarkSet,
    plan: &StudyPlan,
    options: &StudyOptions,
) -> (Option<FormRows>, Option<FormRows>) {
    use crate::edma::specimen_form_matrix;
    if plan.edma_ids.len() < 2 {
        return (None, None);
    }
    let form = |method| {
        specimen_form_matrix(
            mesh,
            consensus,
            &plan.edma_ids,
            method,
            &options.snap,
            "consensus",
        )
        .ok()
        .map(|m| to_rows(&m))
    };
    let euclidean = form(DistanceMethod::Euclidean);
    let geodesic = match options.method.geodesic() {
        // The geodesic form is only used when every specimen has the Euclidean one.
        Some(_) if options.geodesic_edma && euclidean.is_some() => form(options.method),
        _ => None,
    };
    (euclidean, geodesic)
}

/// Mean forms over the specimens; `None` when fewer than 2 landmarks are common or a
/// specimen's Euclidean form is missing (`geodesic`: `None` when one is missing).
fn study_edma(
    plan: &StudyPlan,
    euclidean: Option<Vec<crate::edma::FormMatrix>>,
    geodesic: Option<Vec<crate::edma::FormMatrix>>,
) -> Option<StudyEdma> {
    use crate::edma::{mean_form, MeanFormEstimator};
    if plan.edma_ids.len() < 2 || plan.specimens == 0 {
        return None;
    }
    let euclidean = mean_form(&euclidean?, MeanFormEstimator::Moments { dimension: 3 }).ok()?;
    let geodesic = match plan.method.geodesic() {
        Some(_) if plan.geodesic_edma => {
            geodesic.and_then(|f| mean_form(&f, MeanFormEstimator::Mean).ok())
        }
        _ => None,
    };
    Some(StudyEdma {
        ids: plan.edma_ids.clone(),
        euclidean_mean_form: to_rows(&euclidean),
        geodesic_mean_form: geodesic.as_ref().map(to_rows),
    })
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v}")).unwrap_or_default()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl StudyResults {
    /// The tables as (file name, CSV text).
    pub fn tables(&self) -> Vec<(&'static str, String)> {
        let f = csv_field;
        let mut lr = String::from(
            "specimen,observer,session,side,pair_a,pair_b,length_mm,euclidean_mm,local_ratio\n",
        );
        for r in &self.local_ratios {
            lr += &format!(
                "{},{},{},{},{},{},{},{},{}\n",
                f(&r.specimen),
                f(&r.observer),
                r.session,
                r.side.as_str(),
                f(&r.pair[0]),
                f(&r.pair[1]),
                r.length,
                opt(r.euclidean),
                r.local_ratio
            );
        }
        let mut gr = String::from(
            "specimen_a,specimen_b,observer,session,side,pair_a,pair_b,global_ratio\n",
        );
        for r in &self.global_ratios {
            gr += &format!(
                "{},{},{},{},{},{},{},{}\n",
                f(&r.specimen_a),
                f(&r.specimen_b),
                f(&r.observer),
                r.session,
                r.side.as_str(),
                f(&r.pair[0]),
                f(&r.pair[1]),
                r.global_ratio
            );
        }
        let mut su = String::from("markings,scope,count,max_abs_deviation,rms_deviation\n");
        for (what, v) in [
            ("observers", &self.summaries),
            ("consensus", &self.consensus_summaries),
        ] {
            for s in v {
                su += &format!(
                    "{what},{},{},{},{}\n",
                    s.scope,
                    s.count,
                    opt(s.max_abs_deviation),
                    opt(s.rms_deviation)
                );
            }
        }
        let mut asy =
            String::from("specimen,observer,session,pair_a,pair_b,left_mm,right_mm,asymmetry\n");
        for r in &self.asymmetry {
            asy += &format!(
                "{},{},{},{},{},{},{},{}\n",
                f(&r.specimen),
                f(&r.observer),
                r.session,
                f(&r.pair[0]),
                f(&r.pair[1]),
                r.left,
                r.right,
                r.asymmetry
            );
        }
        let mut avg =
            String::from("observer,session,side,pair_a,pair_b,count,mean_local_ratio,sd\n");
        for r in &self.local_ratio_averages {
            avg += &format!(
                "{},{},{},{},{},{},{},{}\n",
                f(&r.observer),
                r.session,
                r.side.as_str(),
                f(&r.pair[0]),
                f(&r.pair[1]),
                r.count,
                r.mean,
                opt(r.sd)
            );
        }
        let mut pr = String::from(
            "id,rank,markings,sd_x,sd_y,sd_z,radial_sd,intra_tem_pooled,inter_tem,icc_inter\n",
        );
        for l in &self.precision.landmarks {
            pr += &format!(
                "{},{},{},{},{},{},{},{},{},{}\n",
                f(&l.id),
                l.rank,
                l.markings,
                opt(l.sd_axis[0]),
                opt(l.sd_axis[1]),
                opt(l.sd_axis[2]),
                opt(l.radial_sd),
                opt(l.intra_tem_pooled),
                opt(l.inter_tem),
                opt(l.icc_inter)
            );
        }
        vec![
            ("local_ratios.csv", lr),
            ("global_ratios.csv", gr),
            ("summaries.csv", su),
            ("asymmetry.csv", asy),
            ("local_ratio_averages.csv", avg),
            ("precision.csv", pr),
        ]
    }

    /// Writes `results.json` (with `"schema": "gnathos/study/1"`) and the CSV tables into `dir` (created if needed), each atomically
    /// through [`gnathos_io::write_atomic`].
    pub fn write_tables(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir)?;
        let mut written = Vec::new();
        // `schema` first, then the results (read back ignoring it).
        #[derive(Serialize)]
        struct WithSchema<'a> {
            schema: &'static str,
            #[serde(flatten)]
            results: &'a StudyResults,
        }
        let json = serde_json::to_string_pretty(&WithSchema {
            schema: RESULTS_SCHEMA,
            results: self,
        })
        .map_err(std::io::Error::other)?;
        for (name, text) in std::iter::once(("results.json", json)).chain(self.tables()) {
            let p = dir.join(name);
            gnathos_io::write_atomic(&p, text.as_bytes()).map_err(std::io::Error::other)?;
            written.push(p);
        }
        Ok(written)
    }
}

/// The `schema` of `results.json`.
pub const RESULTS_SCHEMA: &str = "gnathos/study/1";

/// Why saved study results could not be read back.
#[derive(Debug, thiserror::Error)]
pub enum ResultsReadError {
    /// The file could not be read.
    #[error("cannot read study results {}: {source}", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// OS error.
        #[source]
        source: std::io::Error,
    },
    /// Not the JSON `write_tables` writes.
    #[error("{}: line {line}, column {column}: expected the results.json written by `gnathos study`: {message}", path.display())]
    Json {
        /// File.
        path: PathBuf,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// Parser message.
        message: String,
    },
}

impl StudyResults {
    /// Reads `results.json` from a folder written by [`StudyResults::write_tables`] (or the file itself).
    pub fn read(dir_or_file: &Path) -> Result<Self, ResultsReadError> {
        let path = if dir_or_file.is_dir() {
            dir_or_file.join("results.json")
        } else {
            dir_or_file.to_path_buf()
        };
        let text = std::fs::read_to_string(&path).map_err(|source| ResultsReadError::Io {
            path: path.clone(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|e| ResultsReadError::Json {
            path,
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })
    }

    /// Predicts every pair length from the reference length measured on a new subject, from
    /// the consensus markings (one per specimen; see [`crate::predict`]).
    pub fn predict(
        &self,
        reference_length: f64,
        confidence: f64,
    ) -> Result<Vec<crate::predict::PredictedLength>, crate::predict::PredictError> {
        let consensus: Vec<LocalRatioRecord> = self
            .local_ratios
            .iter()
            .filter(|r| r.observer == CONSENSUS)
            .cloned()
            .collect();
        crate::predict::predict_lengths(
            &consensus,
            &self.reference_pair,
            None,
            reference_length,
            confidence,
        )
    }
}

impl From<SchemeError> for StudyError {
    fn from(e: SchemeError) -> Self {
        StudyError::Invalid {
            path: PathBuf::new(),
            problems: vec![e.to_string()],
        }
    }
}
