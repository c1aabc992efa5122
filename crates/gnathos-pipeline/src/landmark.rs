//! Automatic landmarks on a mesh from several templates (`gnathos landmark MESH --templates
//! DIR|MANIFEST -o OUT [--scheme paper31] [--json]`): reads the templates, runs
//! [`gnathos_fit::landmark`] (FPFH + RANSAC similarity, scaled ICP, two-stage CPD, normal-matching
//! refinement, geometric median per landmark), writes the landmark file in the format of its
//! extension and a provenance sidecar `OUT.provenance.json` (method, templates, per-landmark
//! spread, warnings).
//!
//! Templates (`--templates`):
//! * a study manifest (`*.toml`), or a folder holding `study.toml` (what `gnathos synth`
//!   writes): every specimen is a template, with its `truth` landmarks when it has them, else its
//!   first observation; landmarks are converted to the manifest's frame and units;
//! * any other folder: every mesh file `X.ply|stl|obj|off|glb|gltf` with exactly one landmark file
//!   `X.*` beside it (`X.truth.json` is preferred when there are several).

use std::path::{Path, PathBuf};

use gnathos_fit::landmark::{place_landmarks, LandmarkOptions, Template};
use gnathos_io::landmarks::{LandmarkFormat, NamedLandmarkSet};

use crate::stdio::write_landmarks;
use gnathos_io::MeshFormat;
use gnathos_mesh::nalgebra::Vector3;
use gnathos_mesh::{Frame, LandmarkSet, Units};
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::sides::{check_sides, SideCheck, SideCheckOptions};
use gnathos_morpho::study::Manifest;
use serde::Serialize;

use crate::error::{Context, OrInput, PipelineError, Result};
use crate::inputs::{load_landmarks, load_mesh, shown, LoadOptions, SetChoice};
use crate::progress::Progress;

/// Where and how a landmark job writes its result (shared by `gnathos landmark` and
/// `gnathos transfer-landmarks`).
#[derive(Debug, Clone, PartialEq)]
pub struct LandmarkOutput {
    /// Output landmark file; `OUT.provenance.json` is written beside it.
    pub output: PathBuf,
    /// Output format name (None: from the extension).
    pub format: Option<String>,
    /// Name of the landmark set in the output (None: the mesh's file stem).
    pub name: Option<String>,
    /// Label the output with this frame (RAS or LPS) without changing coordinates.
    pub declare_frame: Option<String>,
}

impl LandmarkOutput {
    /// The output format: `--format`, else from the extension.
    pub fn landmark_format(&self) -> Result<LandmarkFormat> {
        match &self.format {
            Some(name) => LandmarkFormat::from_name(name)
                .or_input(|| format!("--format {name}: unknown landmark format")),
            None => LandmarkFormat::from_path(&self.output).or_input(|| {
                format!(
                    "{}: cannot tell the landmark format from the extension; give --format",
                    self.output.display()
                )
            }),
        }
    }

    /// The frame of `--declare-frame`, parsed.
    pub fn declared_frame(&self) -> Result<Option<Frame>> {
        match &self.declare_frame {
            Some(f) => Ok(Some(f.parse::<Frame>().map_err(|e| {
                PipelineError::input(format!("--declare-frame {f}: {e}"))
            })?)),
            None => Ok(None),
        }
    }

    /// Checks, before anything is read or computed, that the output and its provenance
    /// sidecar can be written (`flag` names the output option in errors).
    pub fn check(&self, flag: &str) -> Result<()> {
        let sidecar =
            (!crate::stdio::is_stream(&self.output)).then(|| provenance_path(&self.output));
        crate::outputs::check_output_files(&[
            (flag, Some(&self.output)),
            (
                &format!("{flag} (its provenance sidecar)"),
                sidecar.as_deref(),
            ),
        ])
    }

    /// Writes `set` (named `--name`, else after `mesh`'s file stem) in `format`, then the
    /// provenance record beside it ([`provenance_path`]); both atomically. With the output `-`
    /// (standard output) there is no file to put the sidecar beside: it is not written.
    pub fn write(
        &self,
        mesh: &Path,
        set: LandmarkSet,
        format: LandmarkFormat,
        provenance: &serde_json::Value,
    ) -> Result<PathBuf> {
        let name = self
            .name
            .clone()
            .or_else(|| mesh.file_stem().map(|s| s.to_string_lossy().into_owned()));
        write_landmarks(&self.output, &[NamedLandmarkSet::new(name, set)], format)
            .with_context(|| format!("writing {}", self.output.display()))?;
        let sidecar = provenance_path(&self.output);
        let mut text = serde_json::to_string_pretty(provenance)?;
        text.push('\n');
        if !crate::stdio::is_stream(&self.output) {
            gnathos_io::write_atomic(&sidecar, text.as_bytes())?;
        }
        Ok(sidecar)
    }
}

/// What `gnathos landmark` does.
#[derive(Debug, Clone, PartialEq)]
pub struct LandmarkJobOptions {
    /// The mesh that receives the landmarks.
    pub mesh: PathBuf,
    /// A folder of templates or a study manifest (module docs).
    pub templates: PathBuf,
    /// Output file, format, set name, declared frame.
    pub out: LandmarkOutput,
    /// Scheme (`paper31` or a scheme TOML): the output holds its ids, in its order.
    pub scheme: String,
    /// Flag a landmark whose spread between templates exceeds this, mm.
    pub spread_warning: f64,
    /// Seed of the RANSAC draws (same seed, same output).
    pub seed: Option<u64>,
    /// Deform the template onto the mesh only (no backward registration, about a third faster,
    /// less accurate: docs/landmarks.md).
    pub no_backward: bool,
}

/// A template as read from `--templates`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TemplateSource {
    /// Template name (specimen id or file stem).
    pub name: String,
    /// Its mesh file.
    pub mesh: String,
    /// Its landmark file.
    pub landmarks: String,
}

/// One template's registration, as reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TemplateReport {
    /// Template name.
    pub template: String,
    /// Scale of the similarity (target / template).
    pub scale: f64,
    /// Symmetric trimmed RMS after the similarity ICP, mm.
    pub similarity_rms: f64,
    /// Trimmed RMS of the deformed template surface to the target, mm.
    pub deformed_rms: f64,
    /// Left out of the median (its registration failed).
    pub rejected: bool,
}

/// One placed landmark, as reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlacedLandmark {
    /// Id.
    pub id: String,
    /// Position on the target surface, target frame, mm (None: no template had it).
    pub position: Option<[f64; 3]>,
    /// Templates that predicted it.
    pub templates: usize,
    /// Median distance of the templates' predictions from the position, mm (the confidence:
    /// small is good).
    pub spread: f64,
    /// Largest distance of a template's prediction from the position, mm.
    pub max_deviation: f64,
    /// `spread` exceeds the warning threshold.
    pub warning: bool,
}

/// What `gnathos landmark --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandmarkJobReport {
    /// Target mesh.
    pub mesh: String,
    /// Output landmark file.
    pub output: String,
    /// Provenance sidecar.
    pub provenance: String,
    /// Scheme name.
    pub scheme: String,
    /// The templates read.
    pub template_sources: Vec<TemplateSource>,
    /// Per template: registration summary.
    pub templates: Vec<TemplateReport>,
    /// Per landmark of the scheme, in scheme order.
    pub landmarks: Vec<PlacedLandmark>,
    /// Mean spread over the placed landmarks, mm.
    pub mean_spread: f64,
    /// Left/right check (when the templates declare RAS or LPS, whose +z is superior).
    pub side_check: Option<SideCheck>,
    /// Warnings (high spread, rejected templates, scheme ids no template has).
    pub warnings: Vec<String>,
    /// Lines for the user (reader notes).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// The sidecar path for an output: `OUT.provenance.json`.
pub fn provenance_path(output: &Path) -> PathBuf {
    let mut name = output
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".provenance.json");
    output.with_file_name(name)
}

/// A template's files, and the frame and units to convert its landmarks to (manifests).
type SourceFiles = (TemplateSource, PathBuf, PathBuf, Option<(Frame, Units)>);

/// Lists the templates of `--templates` (module docs) without reading them.
fn template_sources(path: &Path) -> Result<Vec<SourceFiles>> {
    let manifest = if path.is_dir() {
        let m = path.join("study.toml");
        m.is_file().then_some(m)
    } else if path.is_file() {
        Some(path.to_path_buf())
    } else {
        return Err(PipelineError::input(format!(
            "--templates {}: no such folder or manifest",
            path.display()
        )));
    };
    let mut out = Vec::new();
    if let Some(m) = manifest {
        let checked = Manifest::from_file(&m)?;
        for s in &checked.manifest.specimens {
            let landmarks = match (&s.truth, s.observations.first()) {
                (Some(t), _) => t.clone(),
                (None, Some(o)) => o.landmarks.clone(),
                (None, None) => {
                    return Err(PipelineError::input(format!(
                        "specimen {} has neither truth nor observations: it cannot be a template",
                        s.id
                    ))
                    .with_file(&m))
                }
            };
            out.push((
                TemplateSource {
                    name: s.id.clone(),
                    mesh: shown(&s.mesh),
                    landmarks: shown(&landmarks),
                },
                s.mesh.clone(),
                landmarks,
                Some((checked.frame, checked.units)),
            ));
        }
        return Ok(out);
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| PipelineError::io("listing", path, &e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    for mesh in files.iter().filter(|p| MeshFormat::from_path(p).is_some()) {
        let Some(stem) = mesh.file_stem().map(|s| s.to_string_lossy().into_owned()) else {
            continue;
        };
        let prefix = format!("{stem}.");
        let candidates: Vec<&PathBuf> = files
            .iter()
            .filter(|p| *p != mesh && MeshFormat::from_path(p).is_none())
            .filter(|p| LandmarkFormat::from_path(p).is_some())
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with(&prefix))
            })
            .filter(|p| !p.to_string_lossy().ends_with(".provenance.json"))
            .collect();
        let chosen = match candidates.as_slice() {
            [] => {
                return Err(PipelineError::input(format!(
                    "template mesh {} has no landmark file {prefix}* beside it",
                    mesh.display()
                )))
            }
            [one] => *one,
            many => many
                .iter()
                .find(|p| p.to_string_lossy().contains(".truth."))
                .copied()
                .or_input(|| {
                    format!(
                        "template mesh {} has several landmark files ({}); keep one, or name one X.truth.*",
                        mesh.display(),
                        many.iter()
                            .map(|p| p.display().to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })?,
        };
        out.push((
            TemplateSource {
                name: stem,
                mesh: shown(mesh),
                landmarks: shown(chosen),
            },
            mesh.clone(),
            chosen.clone(),
            None,
        ));
    }
    if out.is_empty() {
        return Err(PipelineError::input(format!(
            "--templates {}: no template meshes (X.ply, X.stl, X.obj, X.off, X.glb with X.* landmarks) and no study.toml",
            path.display()
        )));
    }
    Ok(out)
}

/// Reads the templates and the mesh, places the landmarks, writes the landmark file and its
/// provenance sidecar.
pub fn landmark(
    options: &LandmarkJobOptions,
    progress: &dyn Progress,
) -> Result<LandmarkJobReport> {
    options.out.check("--output")?;
    let scheme = Scheme::resolve(&options.scheme, Path::new("."))?;
    let scheme_ids = scheme.ids();
    let format = options.out.landmark_format()?;
    let declared = options.out.declared_frame()?;
    let mut fit_options = LandmarkOptions {
        spread_warning: options.spread_warning,
        backward: !options.no_backward,
        ..LandmarkOptions::default()
    };
    if let Some(seed) = options.seed {
        fit_options.ransac.seed = seed;
    }

    let sources = template_sources(&options.templates)?;
    let mut notes = Vec::new();
    let mut templates = Vec::with_capacity(sources.len());
    let mut template_frames = Vec::with_capacity(sources.len());
    let count = sources.len() + 2;
    // The mesh first: a bad mesh is found before the templates' features are computed.
    progress.stage(1, count, "reading the mesh");
    let target = load_mesh(&options.mesh, "the mesh")?;
    for (k, (source, mesh_path, landmarks_path, convert_to)) in sources.iter().enumerate() {
        progress.stage(k + 2, count, &format!("preparing template {}", source.name));
        let mesh = load_mesh(mesh_path, &format!("template mesh {}", source.name))?;
        let loaded = load_landmarks(
            landmarks_path,
            Some(&mesh),
            None,
            &LoadOptions {
                role: Some(format!("template landmarks {}", source.name)),
                set: SetChoice::Named(source.name.clone()),
                convert_to: *convert_to,
                ..LoadOptions::default()
            },
        )
        .or_else(|_| {
            load_landmarks(
                landmarks_path,
                Some(&mesh),
                None,
                &LoadOptions {
                    role: Some(format!("template landmarks {}", source.name)),
                    convert_to: *convert_to,
                    ..LoadOptions::default()
                },
            )
        })?;
        notes.extend(loaded.notes);
        template_frames.push(loaded.set.frame);
        templates.push(
            Template::new(source.name.clone(), mesh, loaded.set, &fit_options)
                .map_err(|e| PipelineError::from(e).with_file(landmarks_path))?,
        );
    }
    progress.stage(count, count, "registering the templates");
    let refs: Vec<&Template> = templates.iter().collect();
    let result = place_landmarks(&refs, &target, &fit_options)
        .with_context(|| format!("landmarking {}", options.mesh.display()))?;
    progress.finish();

    // The output: the scheme's ids in scheme order.
    let mut warnings = result.warnings.clone();
    let mut set = LandmarkSet {
        landmarks: Vec::with_capacity(scheme_ids.len()),
        frame: declared,
        units: result.landmarks.units,
        positional: false,
    };
    let mut placed = Vec::with_capacity(scheme_ids.len());
    for id in scheme_ids.iter().cloned() {
        match result.combined.iter().find(|c| c.id == id) {
            Some(c) => {
                set.push(id.clone(), Some(c.position.into()));
                placed.push(PlacedLandmark {
                    id,
                    position: Some(c.position),
                    templates: c.templates,
                    spread: c.spread,
                    max_deviation: c.max_deviation,
                    warning: c.warning,
                });
            }
            None => {
                warnings.push(format!(
                    "landmark {id} of scheme {}: no template has it; written as missing",
                    scheme.name
                ));
                set.push(id.clone(), None);
                placed.push(PlacedLandmark {
                    id,
                    position: None,
                    templates: 0,
                    spread: 0.0,
                    max_deviation: 0.0,
                    warning: false,
                });
            }
        }
    }
    let extra: Vec<&str> = result
        .combined
        .iter()
        .map(|c| c.id.as_str())
        .filter(|id| !scheme_ids.iter().any(|s| s == id))
        .collect();
    if !extra.is_empty() {
        warnings.push(format!(
            "template landmarks not in scheme {} left out: {}",
            scheme.name,
            extra.join(", ")
        ));
    }
    if placed.iter().all(|p| p.position.is_none()) {
        return Err(PipelineError::input(format!(
            "no landmark of scheme {} is in the templates (do they use its ids?)",
            scheme.name
        )));
    }

    // Left/right check in the target: the templates' superior axis (+z of RAS/LPS) mapped by
    // their similarities.
    let side_check = if template_frames.iter().all(|f| f.is_some()) {
        let up = result
            .fits
            .iter()
            .filter(|f| !f.rejected)
            .map(|f| f.similarity.apply_vector(&Vector3::z()).normalize())
            .fold(Vector3::zeros(), |a, b| a + b);
        (up.norm() > 0.0)
            .then(|| {
                check_sides(
                    &set,
                    &scheme,
                    Some(&target),
                    &SideCheckOptions {
                        up: Some(up.normalize()),
                        ..SideCheckOptions::default()
                    },
                    &options.mesh.display().to_string(),
                )
                .ok()
            })
            .flatten()
    } else {
        None
    };

    let mut provenance = result.provenance(&fit_options);
    if let Some(obj) = provenance.as_object_mut() {
        obj.insert("mesh".into(), shown(&options.mesh).into());
        obj.insert("output".into(), shown(&options.out.output).into());
        obj.insert("scheme".into(), scheme.name.clone().into());
        obj.insert(
            "template_sources".into(),
            serde_json::to_value(sources.iter().map(|s| &s.0).collect::<Vec<_>>())?,
        );
        obj.insert("seed".into(), fit_options.ransac.seed.into());
        obj.insert("warnings".into(), serde_json::to_value(&warnings)?);
    }
    let sidecar = options.out.write(&options.mesh, set, format, &provenance)?;

    let spreads: Vec<f64> = placed
        .iter()
        .filter(|p| p.position.is_some())
        .map(|p| p.spread)
        .collect();
    Ok(LandmarkJobReport {
        mesh: shown(&options.mesh),
        output: shown(&options.out.output),
        provenance: shown(&sidecar),
        scheme: scheme.name.clone(),
        template_sources: sources.into_iter().map(|s| s.0).collect(),
        templates: result
            .fits
            .iter()
            .map(|f| TemplateReport {
                template: f.template.clone(),
                scale: f.scale,
                similarity_rms: f.similarity_rms,
                deformed_rms: f.deformed_rms,
                rejected: f.rejected,
            })
            .collect(),
        mean_spread: spreads.iter().sum::<f64>() / spreads.len().max(1) as f64,
        landmarks: placed,
        side_check,
        warnings,
        notes,
    })
}
