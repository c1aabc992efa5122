//! Landmark files on their own: `gnathos landmarks convert` (frame and units, any format to
//! any format, no mesh) and `gnathos landmarks check` (against a scheme, optionally a mesh).
//!
//! Both read through [`crate::inputs::load_landmarks`], the path every command uses, so a file
//! that `check` passes is read the same way by `measure`, `study` and the rest.

use std::path::{Path, PathBuf};

use gnathos_io::landmarks::{LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::{convert_landmarks, Conversion, ConversionTarget, LandmarkSet, SourcePlace};
pub use gnathos_mesh::{Frame, Units};
pub use gnathos_morpho::scheme::CheckOptions;
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::snap::{snap_to_surface, SnapOptions};
use serde::Serialize;

use crate::error::{ErrorKind, OrInput, PipelineError, Result};
use crate::inputs::{load_landmarks, load_mesh, shown, LoadOptions, SetChoice};

use crate::inputs::{landmark_format_of as format_of, read_landmark_sets as read_landmarks};
use crate::stdio::write_landmarks;

/// What `gnathos landmarks convert` does.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConvertOptions {
    /// Input landmark file.
    pub input: PathBuf,
    /// Output landmark file (format from the extension).
    pub output: PathBuf,
    /// Frame to write (`None`: keep the file's).
    pub to_frame: Option<Frame>,
    /// Units to write (`None`: keep the file's).
    pub to_units: Option<Units>,
    /// The input's frame when the file declares none (TPS, .pts, Morphologika, CSV).
    pub from_frame: Option<Frame>,
    /// The input's units when the file declares none.
    pub from_units: Option<Units>,
    /// Only this specimen (name or 1-based index); `None`: every set of the file.
    pub specimen: Option<String>,
}

/// One set written by `convert`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvertedSet {
    /// The set's name in the file, if any.
    pub name: Option<String>,
    /// Landmarks written (missing ones included, written as missing).
    pub landmarks: usize,
    /// Landmarks without a position.
    pub missing: usize,
    /// What was converted.
    pub conversion: Conversion,
}

/// What `gnathos landmarks convert --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvertReport {
    /// Input file.
    pub input: String,
    /// Its format (`tps`, `slicer-mrk-json`, …).
    pub input_format: Option<String>,
    /// Output file.
    pub output: String,
    /// Its format.
    pub output_format: String,
    /// Every set written, in file order.
    pub sets: Vec<ConvertedSet>,
    /// Lines for the user.
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Declares `from` on a set that declares nothing; refuses a declaration that contradicts
/// the file's.
fn declare<T: Copy + PartialEq + std::fmt::Display>(
    declared: &mut Option<T>,
    from: Option<T>,
    what: &str,
    flag: &str,
    path: &Path,
) -> Result<()> {
    match (*declared, from) {
        (Some(a), Some(b)) if a != b => Err(PipelineError::new(
            ErrorKind::FrameOrUnits,
            format!(
                "{}: the file declares {what} {a} but {flag} {b} was given: drop {flag} (it is only for files that declare no {what})",
                path.display()
            ),
        )
        .with_file(path)),
        (None, Some(b)) => {
            *declared = Some(b);
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Converts a landmark file's frame and units and writes it in the output's format
/// (atomically). Nothing is assumed: converting a file that declares no frame (or units)
/// needs `from_frame` (or `from_units`).
pub fn convert(options: &ConvertOptions) -> Result<ConvertReport> {
    let input = &options.input;
    let output_format = crate::stdio::landmark_output_format(&options.output)?.or_input(|| {
        format!(
            "cannot tell the landmark format from '{}': use .json, .mrk.json, .fcsv, .csv, .pts, .tps or .txt",
            options.output.display()
        )
    })?;
    let sets: Vec<NamedLandmarkSet> = match &options.specimen {
        Some(choice) => {
            let loaded = load_landmarks(
                input,
                None,
                None,
                &LoadOptions {
                    set: SetChoice::Specimen(Some(choice.clone())),
                    ..LoadOptions::default()
                },
            )?;
            vec![NamedLandmarkSet::new(loaded.name, loaded.set)]
        }
        None => {
            let count = read_landmarks(input)?.len();
            let mut all = Vec::with_capacity(count);
            for index in 0..count {
                let loaded = load_landmarks(
                    input,
                    None,
                    None,
                    &LoadOptions {
                        set: SetChoice::Index(index),
                        ..LoadOptions::default()
                    },
                )?;
                all.push(NamedLandmarkSet::new(loaded.name, loaded.set));
            }
            all
        }
    };
    let mut notes = Vec::new();
    let mut out = Vec::with_capacity(sets.len());
    let mut report_sets = Vec::with_capacity(sets.len());
    for NamedLandmarkSet { name, mut set } in sets {
        declare(
            &mut set.frame,
            options.from_frame,
            "frame",
            "--from-frame",
            input,
        )?;
        declare(
            &mut set.units,
            options.from_units,
            "units",
            "--from-units",
            input,
        )?;
        if let (Some(to), None) = (options.to_frame, set.frame) {
            return Err(PipelineError::new(
                ErrorKind::FrameOrUnits,
                format!(
                    "{}: the file declares no coordinate frame, so it cannot be converted to {}: say which frame it is in with --from-frame RAS|LPS",
                    input.display(),
                    to
                ),
            )
            .with_file(input));
        }
        if let (Some(to), None) = (options.to_units, set.units) {
            return Err(PipelineError::new(
                ErrorKind::FrameOrUnits,
                format!(
                    "{}: the file declares no units, so it cannot be converted to {}: say which units it is in with --from-units mm|cm|m|um",
                    input.display(),
                    to
                ),
            )
            .with_file(input));
        }
        let target = ConversionTarget::new(
            options.to_frame.or(set.frame),
            options.to_units.or(set.units),
        );
        let (converted, conversion) = convert_landmarks(&set, target);
        let converted = LandmarkSet {
            // No units declared anywhere: keep it undeclared rather than claim mm.
            units: set.units.and(converted.units),
            ..converted
        };
        report_sets.push(ConvertedSet {
            name: name.clone(),
            landmarks: converted.len(),
            missing: converted
                .landmarks
                .iter()
                .filter(|l| l.position.is_none())
                .count(),
            conversion,
        });
        out.push(NamedLandmarkSet::new(name, converted));
    }
    if matches!(
        output_format,
        LandmarkFormat::Tps | LandmarkFormat::Pts | LandmarkFormat::Morphologika
    ) {
        if let Some(s) = out.first() {
            let frame = s.set.frame.map(|f| f.to_string());
            let units = s.set.units.map(|u| u.to_string());
            if frame.is_some() || units.is_some() {
                notes.push(format!(
                    "note: {} ({}) records no frame or units: whoever reads it must be told {}",
                    options.output.display(),
                    output_format.as_str(),
                    [frame, units]
                        .into_iter()
                        .flatten()
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
        }
    }
    write_landmarks(&options.output, &out, output_format)?;
    Ok(ConvertReport {
        input: shown(input),
        input_format: format_of(input).map(|f| f.as_str().to_string()),
        output: shown(&options.output),
        output_format: output_format.as_str().to_string(),
        sets: report_sets,
        notes,
    })
}

/// What `gnathos landmarks check` does.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckFileOptions {
    /// The landmark file.
    pub input: PathBuf,
    /// Scheme (`paper31` or a TOML file); `None`: no scheme check.
    pub scheme: Option<String>,
    /// Mesh the landmarks belong to: frame/units conversion and distances to the surface.
    pub mesh: Option<PathBuf>,
    /// Only this specimen (name or 1-based index); `None`: every set of the file.
    pub specimen: Option<String>,
    /// `--allow-missing`, `--ids-in-scheme-order`.
    pub check: CheckOptions,
    /// Landmarks farther than this from the surface are problems (mm).
    pub max_offset: f64,
}

impl Default for CheckFileOptions {
    fn default() -> Self {
        Self {
            input: PathBuf::new(),
            scheme: None,
            mesh: None,
            specimen: None,
            check: CheckOptions::default(),
            max_offset: SnapOptions::default().refuse_mm,
        }
    }
}

/// A landmark marked missing in the file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissingLandmark {
    /// The id.
    pub id: String,
    /// Where the file marks it (line or JSON path).
    pub place: Option<SourcePlace>,
}

/// A landmark's distance to the mesh surface.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceOffset {
    /// The id.
    pub id: String,
    /// Distance to the closest surface point, mm (after conversion to the mesh's units).
    pub offset_mm: f64,
}

/// One set of the file, checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetCheck {
    /// 1-based index in the file.
    pub index: usize,
    /// Name in the file (TPS `ID=`, Morphologika label, markup name), if any.
    pub name: Option<String>,
    /// True when the set passed every check.
    pub ok: bool,
    /// Landmarks in the set (missing ones included).
    pub landmarks: usize,
    /// Landmarks with a position.
    pub placed: usize,
    /// Declared frame (`RAS`, `LPS`), if any.
    pub frame: Option<Frame>,
    /// Declared units, if any.
    pub units: Option<Units>,
    /// True when the file stores no ids, only the order.
    pub positional: bool,
    /// True when the ids were given from the scheme in order (`--ids-in-scheme-order`).
    pub mapped_in_order: bool,
    /// Landmarks marked missing.
    pub marked_missing: Vec<MissingLandmark>,
    /// Scheme ids absent from the file (listed with `--allow-missing`; otherwise problems).
    pub absent: Vec<String>,
    /// Conversion to the mesh's frame and units (with `--mesh`).
    pub conversion: Option<Conversion>,
    /// Largest distance to the surface, mm (with `--mesh`).
    pub max_offset_mm: Option<f64>,
    /// Landmarks farther from the surface than the warning distance (1 mm).
    pub far_from_surface: Vec<SurfaceOffset>,
    /// Every problem, one line each, naming the file and the place.
    pub problems: Vec<String>,
}

/// What `gnathos landmarks check --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// The file.
    pub file: String,
    /// Its format.
    pub format: Option<String>,
    /// The scheme checked against.
    pub scheme: Option<String>,
    /// Its ids in order (the order `--ids-in-scheme-order` assigns).
    pub scheme_ids: Option<Vec<String>>,
    /// The mesh, if given.
    pub mesh: Option<String>,
    /// Sets in the file.
    pub sets_in_file: usize,
    /// True when every checked set passed.
    pub ok: bool,
    /// Every checked set.
    pub sets: Vec<SetCheck>,
    /// Lines for the user (conversions, mapping notes).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Problem lines of an error: its message split at line breaks, trimmed.
fn problem_lines(e: &PipelineError) -> Vec<String> {
    let text = e.to_string();
    let lines: Vec<String> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect();
    if lines.len() > 1 && lines[0].ends_with(':') {
        lines[1..].to_vec()
    } else {
        lines
    }
}

/// Checks every set of a landmark file (or the chosen specimen): the file parses, ids fit
/// the scheme (duplicates, unknown, absent, positional), and with a mesh, frame and units
/// are converted to the mesh's and every landmark's distance to the surface is measured.
///
/// A file that cannot be read at all is an `Err`; problems of a readable file are listed in
/// the report (`ok: false`).
pub fn check(options: &CheckFileOptions) -> Result<CheckReport> {
    let input = &options.input;
    let scheme = match &options.scheme {
        Some(s) => Some(Scheme::resolve(s, Path::new("."))?),
        None => None,
    };
    let mesh = match &options.mesh {
        Some(p) => Some(load_mesh(p, "--mesh")?),
        None => None,
    };
    let sets = read_landmarks(input)?;
    let count = sets.len();
    let indices: Vec<usize> = match &options.specimen {
        Some(choice) => {
            let chosen = gnathos_io::landmarks::select_specimen(sets.clone(), Some(choice), input)
                .map_err(|e| PipelineError::input(e.to_string()).with_file(input))?;
            vec![chosen.index]
        }
        None => (0..count).collect(),
    };
    let mut notes = Vec::new();
    let mut checks = Vec::with_capacity(indices.len());
    for index in indices {
        let declared = &sets[index];
        let mut check = SetCheck {
            index: index + 1,
            name: declared.name.clone(),
            ok: false,
            landmarks: declared.set.len(),
            placed: declared
                .set
                .landmarks
                .iter()
                .filter(|l| l.position.is_some())
                .count(),
            frame: declared.set.frame,
            units: declared.set.units,
            positional: declared.set.positional,
            mapped_in_order: false,
            marked_missing: Vec::new(),
            absent: Vec::new(),
            conversion: None,
            max_offset_mm: None,
            far_from_surface: Vec::new(),
            problems: Vec::new(),
        };
        {
            match load_landmarks(
                input,
                mesh.as_ref(),
                scheme.as_ref(),
                &LoadOptions {
                    set: SetChoice::Index(index),
                    check: options.check,
                    ..LoadOptions::default()
                },
            ) {
                Ok(loaded) => {
                    notes.extend(loaded.notes.iter().cloned());
                    check.mapped_in_order = loaded.mapped_in_order;
                    check.absent = loaded.absent.clone();
                    check.marked_missing = loaded
                        .marked_missing
                        .iter()
                        .map(|(id, place)| MissingLandmark {
                            id: id.clone(),
                            place: place.clone(),
                        })
                        .collect();
                    check.conversion = loaded.conversion;
                    if let Some(mesh) = &mesh {
                        let snap = SnapOptions {
                            refuse_mm: f64::INFINITY,
                            ..SnapOptions::default()
                        };
                        match snap_to_surface(mesh, &loaded.set, &snap, &shown(input)) {
                            Ok(report) => {
                                check.max_offset_mm = Some(report.max_offset_mm);
                                check.far_from_surface = report
                                    .warnings
                                    .iter()
                                    .map(|(id, d)| SurfaceOffset {
                                        id: id.clone(),
                                        offset_mm: *d,
                                    })
                                    .collect();
                                for (id, d) in &report.warnings {
                                    if *d > options.max_offset {
                                        check.problems.push(format!(
                                            "{}: landmark {id} is {d:.2} mm from the surface of {} (more than {} mm): wrong mesh, wrong units or a misplaced point",
                                            shown(input),
                                            options.mesh.as_deref().map(shown).unwrap_or_default(),
                                            options.max_offset
                                        ));
                                    }
                                }
                            }
                            Err(e) => check.problems.push(e.to_string()),
                        }
                    }
                }
                Err(e) => check.problems.extend(problem_lines(&e)),
            }
        }
        check.ok = check.problems.is_empty();
        checks.push(check);
    }
    Ok(CheckReport {
        file: shown(input),
        format: format_of(input).map(|f| f.as_str().to_string()),
        scheme_ids: scheme.as_ref().map(Scheme::ids),
        scheme: scheme.map(|s| s.name),
        mesh: options.mesh.as_deref().map(shown),
        sets_in_file: count,
        ok: checks.iter().all(|c| c.ok),
        sets: checks,
        notes,
    })
}
