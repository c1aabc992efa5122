//! The study: load a manifest (every landmark file through [`crate::inputs::load_landmarks`]),
//! run the analysis of `gnathos_morpho::study`, write its tables and figures.

use std::path::{Path, PathBuf};

use gnathos_mesh::TriMesh;
use gnathos_morpho::measure::DistanceMethod;
use gnathos_morpho::observers::{Observation, ReferenceChoice, SpecimenObservations};
pub use gnathos_morpho::ratios::RatioSummary;
use gnathos_morpho::scheme::CheckOptions;
use gnathos_morpho::study::{
    combine_study, measure_specimen, plan_study, CheckedManifest, LoadedStudy, Manifest,
    SpecimenStudy, StudyError, StudyOptions, StudyPlan, StudyResults,
};
use serde::Serialize;

use crate::error::{PipelineError, Result};
use crate::figures;
use crate::inputs::{load_landmarks, LoadOptions, SetChoice};
use crate::progress::Progress;
use crate::shard::{PartKind, Shard, ShardReport};

/// Reads every marking of a checked manifest through [`load_landmarks`]: the set the
/// observation's `specimen` key names, else the set named after the specimen in multi-set
/// files; positional files named in scheme order where `ids_in_scheme_order` says so; converted to the manifest's frame and units, checked
/// against the scheme. Every problem is listed in one error.
pub fn load(checked: CheckedManifest) -> Result<LoadedStudy> {
    let n = checked.manifest.specimens.len();
    load_some(checked, &|i| i < n, false)
}

/// [`load`] for the specimens `wanted` selects (by manifest index); the others keep no
/// observations. A shard of `gnathos validate` reads only the specimens its pairs need.
/// `allow_missing` (`--allow-missing`): a file may lack scheme ids (absent = not placed; the
/// set then simply has no such landmark); otherwise every absent id is a problem, all listed
/// in one error naming the specimen, observer, session and file.
pub fn load_some(
    checked: CheckedManifest,
    wanted: &dyn Fn(usize) -> bool,
    allow_missing: bool,
) -> Result<LoadedStudy> {
    let mut problems = Vec::new();
    let mut specimens = Vec::new();
    for (index, s) in checked.manifest.specimens.iter().enumerate() {
        let mut observations = Vec::new();
        for o in s.observations.iter().filter(|_| wanted(index)) {
            let options = LoadOptions {
                role: None,
                set: match &o.specimen {
                    Some(choice) => SetChoice::Specimen(Some(choice.clone())),
                    None => SetChoice::Named(s.id.clone()),
                },
                convert_to: Some((checked.frame, checked.units)),
                check: CheckOptions {
                    allow_missing,
                    ids_in_scheme_order: o
                        .ids_in_scheme_order
                        .unwrap_or(checked.manifest.ids_in_scheme_order),
                },
                ..LoadOptions::default()
            };
            match load_landmarks(&o.landmarks, None, Some(&checked.scheme), &options) {
                Ok(loaded) => observations.push(Observation {
                    observer: o.observer.clone(),
                    session: o.session,
                    set: loaded.set,
                }),
                Err(e) => problems.push(format!(
                    "specimen {} (observer {}, session {}): {e}",
                    s.id, o.observer, o.session
                )),
            }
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
        }
        .into())
    }
}

/// Reads and checks the manifest at `path`, then [`load`]s it.
pub fn load_file(path: &Path) -> Result<LoadedStudy> {
    load_file_with(path, false)
}

/// [`load_file`]; `allow_missing` (`--allow-missing`): files may lack scheme ids ([`load_some`]).
pub fn load_file_with(path: &Path, allow_missing: bool) -> Result<LoadedStudy> {
    let checked = Manifest::from_file(path)?;
    let n = checked.manifest.specimens.len();
    load_some(checked, &|i| i < n, allow_missing)
}

fn read_mesh(p: &Path) -> std::result::Result<TriMesh, String> {
    gnathos_io::read_mesh(p)
        .map(|f| f.mesh)
        .map_err(|e| e.to_string())
}

fn study_options(method: DistanceMethod, geodesic_edma: bool) -> StudyOptions {
    StudyOptions {
        method,
        geodesic_edma,
        ..StudyOptions::default()
    }
}

/// Loads and runs a study (`geodesic_edma`: also the geodesic EDMA mean form, the slowest part).
/// One progress step per specimen.
pub fn compute(
    manifest: &Path,
    method: DistanceMethod,
    geodesic_edma: bool,
    progress: &dyn Progress,
) -> Result<StudyResults> {
    compute_with(manifest, method, geodesic_edma, false, progress)
}

/// [`compute`] with partial landmark sets allowed or not (`allow_missing`, `--allow-missing`:
/// a file may lack scheme ids; the pairs needing one are skipped and listed in
/// [`StudyResults::skipped_pairs`], like the pairs of a landmark marked missing).
pub fn compute_with(
    manifest: &Path,
    method: DistanceMethod,
    geodesic_edma: bool,
    allow_missing: bool,
    progress: &dyn Progress,
) -> Result<StudyResults> {
    progress.stage(1, 2, "reading the manifest, landmarks and meshes");
    let loaded = load_file_with(manifest, allow_missing)?;
    // Every mesh is read before the first expensive step, so a bad mesh late in the
    // manifest is reported before any computing; all bad ones in one error.
    let paths: Vec<PathBuf> = loaded
        .checked
        .manifest
        .specimens
        .iter()
        .map(|s| s.mesh.clone())
        .collect();
    progress.set_len(paths.len() as u64);
    let mut meshes = std::collections::HashMap::new();
    let mut problems = Vec::new();
    for p in &paths {
        if !meshes.contains_key(p) {
            match gnathos_io::read_mesh(p) {
                Ok(f) => {
                    meshes.insert(p.clone(), f.mesh);
                }
                Err(e) => problems.push(PipelineError::from(e)),
            }
        }
        progress.inc(1);
    }
    progress.finish();
    if problems.len() == 1 {
        // One bad mesh: its own error (kind, file and place of the mesh).
        return Err(problems.remove(0));
    }
    if !problems.is_empty() {
        return Err(StudyError::Invalid {
            path: loaded.checked.path.clone(),
            problems: problems.iter().map(|e| e.to_string()).collect(),
        }
        .into());
    }
    progress.stage(2, 2, "measuring the specimens");
    progress.set_len(paths.len() as u64);
    let meshes = std::sync::Mutex::new(meshes);
    let load_mesh = |p: &Path| -> std::result::Result<TriMesh, String> {
        progress.inc(1);
        let cached = meshes.lock().ok().and_then(|mut m| m.remove(p));
        match cached {
            Some(mesh) => Ok(mesh),
            // The same mesh for two specimens: read it again.
            None => gnathos_io::read_mesh(p)
                .map(|f| f.mesh)
                .map_err(|e| e.to_string()),
        }
    };
    let opts = study_options(method, geodesic_edma);
    let plan = plan_study(&loaded, &opts);
    let all = 0..loaded.specimens.len();
    let specimens = measure_specimens(
        &loaded,
        &plan,
        all,
        &opts,
        &load_mesh,
        &crate::progress::NoProgress,
    )?;
    let results = combine_study(&plan, specimens)?;
    progress.finish();
    Ok(results)
}

/// Measures the specimens `range` (manifest order) of a planned study, one progress step each.
fn measure_specimens(
    loaded: &LoadedStudy,
    plan: &StudyPlan,
    range: std::ops::Range<usize>,
    options: &StudyOptions,
    load_mesh: &dyn Fn(&Path) -> std::result::Result<TriMesh, String>,
    progress: &dyn Progress,
) -> Result<Vec<SpecimenStudy>> {
    progress.set_len(range.len() as u64);
    let mut out = Vec::with_capacity(range.len());
    for i in range {
        out.push(measure_specimen(loaded, plan, i, load_mesh, options)?);
        progress.inc(1);
    }
    Ok(out)
}

/// One shard of a study (`gnathos study --shard K/N`): the study-wide plan (precision and
/// reference pair, from every landmark file), then the specimens of the shard's slice
/// ([`Shard::range`] over the manifest's specimens), written as one part file into
/// `options.out` ([`crate::shard::part_file_name`]). [`crate::shard::merge`] combines the
/// parts into exactly the files [`run`] writes.
pub fn run_shard(
    options: &StudyRunOptions,
    shard: Shard,
    progress: &dyn Progress,
) -> Result<ShardReport> {
    progress.stage(1, 1, "study shard");
    let manifest_text = crate::shard::read_manifest_bytes(&options.manifest)?;
    let loaded = load_file_with(&options.manifest, options.allow_missing)?;
    let opts = study_options(options.method, options.geodesic_edma);
    let plan = plan_study(&loaded, &opts);
    let range = shard.range(loaded.specimens.len());
    let specimens = measure_specimens(&loaded, &plan, range.clone(), &opts, &read_mesh, progress)?;
    progress.finish();
    let header = crate::shard::PartHeader::new(
        PartKind::Study,
        shard,
        loaded.specimens.len(),
        range,
        &options.manifest,
        &manifest_text,
        format!(
            "method={} geodesic_edma={}{}",
            options.method.as_str(),
            options.geodesic_edma,
            // Only when set, so a run without it has the fingerprint it always had.
            if options.allow_missing {
                " allow_missing=true"
            } else {
                ""
            }
        ),
    );
    crate::shard::write_part(
        &options.out,
        &crate::shard::Part {
            header,
            study: Some(crate::shard::StudyBody { plan, specimens }),
            validate: None,
        },
    )
}

/// Writes the tables and the figures of `results` into `dir`; returns the files written and
/// notes (`note: precision.svg not drawn: ...` when the study has no data for a figure, e.g.
/// the precision plot when every specimen has a single observation).
pub fn write_outputs(results: &StudyResults, dir: &Path) -> Result<(Vec<PathBuf>, Vec<String>)> {
    let mut files = results
        .write_tables(dir)
        .map_err(|e| PipelineError::io("cannot write the study tables into", dir, &e))?;
    let mut notes = Vec::new();
    let figs: [(
        &str,
        std::result::Result<String, gnathos_report::plot::PlotError>,
    ); 3] = [
        (
            "global_ratios.svg",
            figures::global_ratio_plot(results).to_svg(),
        ),
        (
            "lr_averages.svg",
            figures::lr_average_plot(results).to_svg(),
        ),
        ("precision.svg", figures::precision_plot(results).to_svg()),
    ];
    for (name, svg) in figs {
        match svg {
            Ok(svg) => {
                let p = dir.join(name);
                gnathos_io::write_atomic(&p, svg.as_bytes())?;
                files.push(p);
            }
            Err(e) => notes.push(format!("note: {name} not drawn: {e}")),
        }
    }
    Ok((files, notes))
}

/// What `gnathos study` runs.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRunOptions {
    /// Study manifest (TOML).
    pub manifest: PathBuf,
    /// Output folder for tables and figures.
    pub out: PathBuf,
    /// How pair lengths are measured.
    pub method: DistanceMethod,
    /// Also the geodesic EDMA mean form.
    pub geodesic_edma: bool,
    /// Partial landmark sets (`--allow-missing`): files may lack scheme ids; the pairs that
    /// need one are skipped and listed (`skipped_pairs`). Without it every absent id is an
    /// error (all listed, naming the file and specimen).
    pub allow_missing: bool,
}

/// The summary `gnathos study --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyReport {
    /// Study name.
    pub name: String,
    /// Length method.
    pub method: String,
    /// The reference pair used.
    pub reference_pair: [String; 2],
    /// The reference-pair choice by the paper's criterion.
    pub reference_choice: Option<ReferenceChoice>,
    /// GR summaries over the observers' markings.
    pub summaries: Vec<RatioSummary>,
    /// GR summaries of the consensus markings.
    pub consensus_summaries: Vec<RatioSummary>,
    /// The five most precise landmarks (lowest radial SD over repeated markings); empty when no
    /// landmark has a spread to compute (one observation per specimen), see
    /// `most_precise_landmarks_reason`.
    pub most_precise_landmarks: Vec<String>,
    /// Why `most_precise_landmarks` is empty (null when it is not).
    pub most_precise_landmarks_reason: Option<String>,
    /// Every pair a marking could not measure (a landmark marked missing, or absent under
    /// `--allow-missing`), with why: no local or global ratio for it.
    pub skipped_pairs: Vec<gnathos_morpho::study::SkippedPair>,
    /// Every file written.
    pub files: Vec<String>,
    /// Lines for the user (figures not drawn).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Runs a study and writes its outputs.
pub fn run(options: &StudyRunOptions, progress: &dyn Progress) -> Result<StudyReport> {
    // The output folder is checked (and prepared) before any computing.
    crate::outputs::prepare_output_dir(&options.out)?;
    let results = compute_with(
        &options.manifest,
        options.method,
        options.geodesic_edma,
        options.allow_missing,
        progress,
    )?;
    finish(&results, &options.out)
}

/// Writes the outputs of computed study results into `out` ([`write_outputs`]) and builds the
/// report: what [`run`] does after computing, and what merging a sharded study does.
pub fn finish(results: &StudyResults, out: &Path) -> Result<StudyReport> {
    let (mut files, notes) = write_outputs(results, out)?;
    crate::outputs::write_manifest(out, "study")?;
    files.push(out.join(crate::outputs::MANIFEST));
    // Only landmarks whose precision could be computed are ranked.
    let most_precise: Vec<String> = results
        .precision
        .ranking
        .iter()
        .filter(|id| {
            results
                .precision
                .landmarks
                .iter()
                .any(|l| &l.id == *id && l.radial_sd.is_some())
        })
        .take(5)
        .cloned()
        .collect();
    Ok(StudyReport {
        name: results.name.clone(),
        method: results.method.as_str().to_string(),
        reference_pair: results.reference_pair.clone(),
        reference_choice: results.precision.reference.clone(),
        summaries: results.summaries.clone(),
        consensus_summaries: results.consensus_summaries.clone(),
        most_precise_landmarks: most_precise.clone(),
        most_precise_landmarks_reason: most_precise.is_empty().then(|| {
            "no landmark has a spread: precision needs at least two observations (observers or sessions) of a specimen".to_string()
        }),
        skipped_pairs: results.skipped_pairs.clone(),
        files: files.iter().map(|p| p.display().to_string()).collect(),
        notes,
    })
}
