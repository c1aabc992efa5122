//! Reading inputs: meshes, and the single path by which every command reads a landmark file
//! for use on a mesh ([`load_landmarks`]).
//!
//! `measure`, `consensus`, `study`, `validate`, `scale`, `register`, `transfer-landmarks` and
//! `geodesic FILE#ID` all read landmark files through [`load_landmarks`]; what differs between
//! them (which set of a multi-set file, conversion to a study's frame and units, a scheme
//! check, a frame/units check against the mesh) is said in [`LoadOptions`] and the optional
//! mesh and scheme arguments, so a rule added here holds for every command.

use std::path::{Path, PathBuf};

use gnathos_io::landmarks::{read_landmarks, select_specimen, LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::{
    convert_landmarks, Conversion, ConversionTarget, Frame, LandmarkSet, SourcePlace, SurfacePoint,
    TriMesh, Units,
};
use gnathos_morpho::scheme::{CheckOptions, Scheme, SetProblem};
use gnathos_morpho::{snap_to_surface, SnapOptions};

use crate::error::{Context, PipelineError, Result};

/// Reads a mesh file; errors start with `reading {role}` (e.g. `the source mesh`, `--target-mesh`).
/// `-` is standard input as handed over with [`crate::stdio::provide_input`].
pub fn load_mesh(path: &Path, role: &str) -> Result<TriMesh> {
    Ok(read_mesh_file(path)
        .with_context(|| format!("reading {role}"))?
        .mesh)
}

/// Reads a mesh file; errors are the reader's own (`jaw.stl:line 3: ...`). `-` is standard
/// input (see [`crate::stdio`]).
pub fn load_mesh_plain(path: &Path) -> Result<TriMesh> {
    Ok(read_mesh_file(path)?.mesh)
}

/// Reads a mesh file with what the file declared; `-` is standard input.
pub fn read_mesh_file(path: &Path) -> Result<gnathos_io::MeshFile> {
    if crate::stdio::is_stream(path) {
        return crate::stdio::read_mesh_input();
    }
    Ok(gnathos_io::read_mesh(path)?)
}

/// Reads every landmark set of a file (format from its name and content); `-` is standard
/// input (format named with [`crate::stdio::provide_input`]).
pub fn read_landmark_sets(path: &Path) -> Result<Vec<NamedLandmarkSet>> {
    if crate::stdio::is_stream(path) {
        return Ok(crate::stdio::read_landmarks_input()?.0);
    }
    Ok(read_landmarks(path)?)
}

/// The landmark format a file is read in (`-`: standard input's), None when unknown.
pub fn landmark_format_of(path: &Path) -> Option<LandmarkFormat> {
    if crate::stdio::is_stream(path) {
        return crate::stdio::read_landmarks_input().ok().map(|(_, f)| f);
    }
    let text = std::fs::read_to_string(path).unwrap_or_default();
    gnathos_io::landmarks::detect_format(path, &text)
}

/// Which landmark set of a file to use.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum SetChoice {
    /// The first set (a note says so when the file holds more).
    #[default]
    First,
    /// The only set, or else the set with this name (study manifests: the specimen id).
    Named(String),
    /// The first set that holds a landmark with this id (`FILE#ID` points).
    WithLandmark(String),
    /// `--specimen NAME|INDEX`: the set with this name, else the 1-based index; `None`: the
    /// file's only set, and an error listing the specimens when it holds several (nothing
    /// is picked silently).
    Specimen(Option<String>),
    /// The set at this 0-based index (`landmarks check` and `convert` walk every set).
    Index(usize),
}

/// What [`load_landmarks`] does with a positional set (a file that stores no ids: TPS,
/// Morphologika, geomorph arrays, Morpho's `S0000` names) when no scheme check is asked for.
/// With a scheme check, [`Scheme::check_set`] decides ([`CheckOptions::ids_in_scheme_order`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Positional {
    /// Keep the numbered ids (`landmarks convert`, `view`: nothing is matched by id).
    #[default]
    Keep,
    /// Refuse the file, saying how to name its landmarks (`--ids-in-scheme-order`): its
    /// numbers are not landmark ids and matching by them would measure the wrong points.
    Refuse,
    /// Name the landmarks, in file order, with this scheme's ids (`--ids-in-scheme-order`).
    NameFrom(Scheme),
}

/// `--specimen NAME|INDEX` and `--ids-in-scheme-order` as every command that reads a
/// landmark file takes them ([`load_chosen`]).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FileChoice {
    /// Which specimen of a multi-specimen file (its name, else a 1-based index); `None`:
    /// the file's only one (several without a choice is an error listing them).
    pub specimen: Option<String>,
    /// Name the landmarks of a positional file with the scheme's ids in file order.
    pub ids_in_scheme_order: bool,
    /// The scheme whose ids [`FileChoice::ids_in_scheme_order`] assigns: `paper31` (None)
    /// or a scheme TOML file.
    pub scheme: Option<String>,
}

/// How [`load_landmarks`] reads a file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoadOptions {
    /// What the file is for, prefixed to errors as `reading {role}: ...` (None: no prefix).
    pub role: Option<String>,
    /// Which set of a multi-set file.
    pub set: SetChoice,
    /// Convert the set to this frame and units: declared ones are converted, undeclared ones
    /// are assumed (study manifests). With a mesh, the mesh's declared frame and units win
    /// and this fills in what the mesh does not declare.
    pub convert_to: Option<(Frame, Units)>,
    /// How the set is checked against the scheme, when one is given
    /// (`--allow-missing`, `--ids-in-scheme-order`).
    pub check: CheckOptions,
    /// Positional sets when `scheme` is `None` (with a scheme, [`LoadOptions::check`] decides).
    pub positional: Positional,
}

impl LoadOptions {
    /// `e` prefixed with `reading {role}` when the options name a role.
    fn with_role(&self, e: PipelineError) -> PipelineError {
        match &self.role {
            Some(role) => e.context(format!("reading {role}")),
            None => e,
        }
    }
}

/// A landmark set read by [`load_landmarks`].
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    /// The set (in the mesh's frame and units when a mesh was given; renamed in scheme
    /// order when that was asked for).
    pub set: LandmarkSet,
    /// The set's name in the file, if any.
    pub name: Option<String>,
    /// Lines for the user (`warning: ...`, `note: ...`): several sets, a conversion, ids
    /// mapped in order, absent or missing landmarks.
    pub notes: Vec<String>,
    /// What was converted to reach the mesh's (or `convert_to`'s) frame and units.
    pub conversion: Option<Conversion>,
    /// Scheme ids the file lacks (only with [`CheckOptions::allow_missing`]).
    pub absent: Vec<String>,
    /// Ids the file marks missing (no position), with their place.
    pub marked_missing: Vec<(String, Option<SourcePlace>)>,
    /// True when the ids were assigned from the file order (`--ids-in-scheme-order`).
    pub mapped_in_order: bool,
}

/// Reads one landmark set from `path` for use on `mesh` (the single entry point).
///
/// In order, for every command:
/// 1. the set is chosen ([`LoadOptions::set`]);
/// 2. duplicated ids are refused (with or without a scheme: which point is the landmark
///    cannot be guessed);
/// 3. the set is brought into the mesh's frame and units (what the mesh does not declare:
///    [`LoadOptions::convert_to`]'s; units default to mm) with [`convert_landmarks`] —
///    declared differences are converted and a note says what was done;
/// 4. `scheme` given: [`Scheme::check_set`] with [`LoadOptions::check`] (unknown and absent
///    ids, positional files; every problem in one error naming the file, the id and its
///    place).
pub fn load_landmarks(
    path: &Path,
    mesh: Option<&TriMesh>,
    scheme: Option<&Scheme>,
    options: &LoadOptions,
) -> Result<Loaded> {
    let with_role = |e: PipelineError| options.with_role(e);
    let sets = read_landmark_sets(path).map_err(with_role)?;
    load_from_sets(sets, path, mesh, scheme, options)
}

/// [`load_landmarks`] of landmark text already in memory (`bytes` in `format`; `name`
/// names it in messages): the same choice, checks and conversion.
pub fn load_landmarks_bytes(
    bytes: &[u8],
    format: LandmarkFormat,
    name: &Path,
    mesh: Option<&TriMesh>,
    scheme: Option<&Scheme>,
    options: &LoadOptions,
) -> Result<Loaded> {
    let with_role = |e: PipelineError| options.with_role(e);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let offset = e.valid_up_to();
        with_role(
            PipelineError::new(
                crate::ErrorKind::LandmarkFormat,
                format!(
                    "{}: expected UTF-8 text, found an invalid byte at offset {offset}",
                    name.display()
                ),
            )
            .with_file(name),
        )
    })?;
    let sets = gnathos_io::landmarks::parse_landmarks(text, format, name)
        .map_err(|e| with_role(e.into()))?;
    load_from_sets(sets, name, mesh, scheme, options)
}

fn load_from_sets(
    sets: Vec<NamedLandmarkSet>,
    path: &Path,
    mesh: Option<&TriMesh>,
    scheme: Option<&Scheme>,
    options: &LoadOptions,
) -> Result<Loaded> {
    let with_role = |e: PipelineError| options.with_role(e);
    let n = sets.len();
    if n == 0 {
        let message = match &options.role {
            Some(role) => format!("{role} {}: holds no landmark set", path.display()),
            None => format!("{}: no landmarks in the file", path.display()),
        };
        return Err(PipelineError::new(crate::ErrorKind::LandmarkFormat, message).with_file(path));
    }
    let mut notes = Vec::new();
    let chosen: NamedLandmarkSet = match &options.set {
        SetChoice::First => {
            if n > 1 {
                notes.push(format!(
                    "warning: {} holds {n} landmark sets; using the first",
                    path.display()
                ));
            }
            sets.into_iter().next().expect("n > 0")
        }
        SetChoice::Specimen(choice) => {
            let selected = select_specimen(sets, choice.as_deref(), path)
                .map_err(|e| with_role(PipelineError::input(e.to_string()).with_file(path)))?;
            if let Some(note) = selected.note(path) {
                notes.push(format!("note: {note}"));
            }
            selected.specimen
        }
        SetChoice::Index(index) => {
            if *index >= n {
                return Err(with_role(
                    PipelineError::input(format!(
                        "{}: holds {n} landmark sets; there is no set {}",
                        path.display(),
                        index + 1
                    ))
                    .with_file(path),
                ));
            }
            sets.into_iter().nth(*index).expect("index checked")
        }
        SetChoice::Named(name) => {
            if n == 1 {
                sets.into_iter().next().expect("n == 1")
            } else {
                let found = sets
                    .iter()
                    .position(|s| s.name.as_deref() == Some(name.as_str()));
                match found {
                    Some(i) => sets.into_iter().nth(i).expect("index found"),
                    None => {
                        return Err(with_role(
                            PipelineError::input(format!(
                                "{}: holds {n} landmark sets and none is named '{name}'",
                                path.display()
                            ))
                            .with_file(path),
                        ))
                    }
                }
            }
        }
        SetChoice::WithLandmark(id) => match sets.iter().position(|s| s.set.get(id).is_some()) {
            Some(i) => sets.into_iter().nth(i).expect("index found"),
            None => {
                let ids: Vec<&str> = sets
                    .iter()
                    .flat_map(|s| s.set.landmarks.iter().map(|l| l.id.as_str()))
                    .collect();
                return Err(with_role(
                    PipelineError::input(format!(
                        "{}: no landmark with id '{id}' (ids in the file: {})",
                        path.display(),
                        ids.join(", ")
                    ))
                    .with_file(path),
                ));
            }
        },
    };
    let NamedLandmarkSet { name, set } = chosen;
    let shown_path = path.display().to_string();
    // Duplicates are refused whatever the command (a scheme check below lists them with the
    // other problems).
    if scheme.is_none() {
        let duplicates: Vec<SetProblem> = set
            .duplicate_ids()
            .into_iter()
            .map(|id| SetProblem::Duplicate {
                places: set.places_of(&id).into_iter().map(|p| p.cloned()).collect(),
                id,
            })
            .collect();
        if !duplicates.is_empty() {
            let lines: Vec<String> = duplicates.iter().map(|p| p.describe(&shown_path)).collect();
            let place = duplicates.iter().find_map(|p| match p {
                SetProblem::Duplicate { places, .. } => places.last().cloned().flatten(),
                _ => None,
            });
            let mut e =
                PipelineError::new(crate::ErrorKind::Scheme, lines.join("\n")).with_file(path);
            if let Some(place) = place {
                e = e.with_place(place.to_string());
            }
            return Err(with_role(e));
        }
    }
    let target = match (mesh, options.convert_to) {
        (Some(mesh), fill) => Some(ConversionTarget::new(
            mesh.frame().or(fill.map(|f| f.0)),
            mesh.units().or(fill.map(|f| f.1)),
        )),
        (None, Some((frame, units))) => Some(ConversionTarget::new(Some(frame), Some(units))),
        (None, None) => None,
    };
    let (set, conversion) = match target {
        Some(target) => {
            let (converted, conversion) = convert_landmarks(&set, target);
            if !conversion.is_identity() {
                notes.push(format!(
                    "note: {shown_path}: converted: {}",
                    conversion.note()
                ));
            }
            (converted, Some(conversion))
        }
        None => (set, None),
    };
    let mut loaded = Loaded {
        set,
        name,
        notes,
        conversion,
        absent: Vec::new(),
        marked_missing: Vec::new(),
        mapped_in_order: false,
    };
    if let Some(scheme) = scheme {
        let checked = scheme
            .check_set(&loaded.set, &shown_path, &options.check)
            .map_err(|e| with_role(PipelineError::from(e).with_file(path)))?;
        if checked.mapped_in_order {
            loaded.notes.push(format!(
                "note: {shown_path}: the file stores no ids; its {} landmarks were named in scheme order ({})",
                checked.set.len(),
                scheme.name
            ));
        }
        if options.check.ids_in_scheme_order && !checked.mapped_in_order && !loaded.set.positional {
            loaded.notes.push(format!(
                "note: {shown_path}: the file stores landmark ids; --ids-in-scheme-order left them as they are"
            ));
        }
        if !checked.absent.is_empty() {
            loaded.notes.push(format!(
                "warning: {shown_path}: absent from the file (allowed by --allow-missing): {}",
                checked.absent.join(", ")
            ));
        }
        loaded.set = checked.set;
        loaded.absent = checked.absent;
        loaded.marked_missing = checked.marked_missing;
        loaded.mapped_in_order = checked.mapped_in_order;
    } else {
        if loaded.set.positional {
            match &options.positional {
                Positional::Keep => {}
                Positional::Refuse => {
                    let mut e = PipelineError::new(
                        crate::ErrorKind::Scheme,
                        format!(
                            "{shown_path}: the file stores no landmark ids, only their order ({} landmarks, numbered in file order): pass --ids-in-scheme-order to name them with the scheme's ids in order (paper31 unless --scheme), or use a format with ids (.mrk.json, .fcsv, .json, .csv)",
                            loaded.set.len()
                        ),
                    )
                    .with_file(path);
                    if let Some(name) = &loaded.name {
                        e = e.context(format!("specimen {name}"));
                    }
                    return Err(with_role(e));
                }
                Positional::NameFrom(order) => {
                    let ids = order.ids();
                    loaded.set = loaded.set.with_ids_in_order(&ids).map_err(|m| {
                        with_role(
                            PipelineError::new(
                                crate::ErrorKind::Scheme,
                                format!(
                                    "{shown_path}: --ids-in-scheme-order: {} landmarks in file order but the scheme {} has {} ids: they cannot be mapped in order",
                                    m.landmarks, order.name, m.ids
                                ),
                            )
                            .with_file(path),
                        )
                    })?;
                    loaded.mapped_in_order = true;
                    loaded.notes.push(format!(
                        "note: {shown_path}: the file stores no ids; its {} landmarks were named in scheme order ({})",
                        loaded.set.len(),
                        order.name
                    ));
                }
            }
        } else if matches!(options.positional, Positional::NameFrom(_)) {
            loaded.notes.push(format!(
                "note: {shown_path}: the file stores landmark ids; --ids-in-scheme-order left them as they are"
            ));
        }
        loaded.marked_missing = loaded
            .set
            .landmarks
            .iter()
            .filter(|l| l.position.is_none())
            .map(|l| (l.id.clone(), l.place.clone()))
            .collect();
    }
    Ok(loaded)
}

/// What `scale` and `register` read before computing, in this order: the source mesh, the
/// source landmarks (against that mesh), the target mesh when given.
pub(crate) struct SourceInputs {
    /// The source mesh.
    pub mesh: TriMesh,
    /// The source landmarks, converted to the source mesh's frame and units.
    pub source: Loaded,
    /// The target mesh.
    pub target_mesh: Option<TriMesh>,
}

/// Checks the outputs of `scale` / `register` (`--out`, `--transform`, `--out-landmarks`)
/// before anything is read, then reads [`SourceInputs`].
pub(crate) fn read_source_inputs(
    outputs: [(&str, Option<&Path>); 3],
    source_mesh: &Path,
    source_landmarks: &Path,
    source_choice: &FileChoice,
    target_mesh: Option<&Path>,
) -> Result<SourceInputs> {
    // Every output before the first input is read and anything computed.
    crate::outputs::check_output_files(&outputs)?;
    let mesh = load_mesh(source_mesh, "the source mesh")?;
    let source = load_chosen(
        source_landmarks,
        Some(&mesh),
        Some("--source-landmarks"),
        source_choice,
        None,
    )?;
    let target_mesh = match target_mesh {
        Some(p) => Some(load_mesh(p, "--target-mesh")?),
        None => None,
    };
    Ok(SourceInputs {
        mesh,
        source,
        target_mesh,
    })
}

/// Reads the landmark file of a command that matches landmarks by id but checks no scheme
/// (`register`, `scale`, `transfer-landmarks`, `geodesic FILE#ID`, truth files): the set
/// `choice.specimen` names (the only one when `None`), positional files refused unless
/// `choice.ids_in_scheme_order` names them with the scheme's ids; otherwise
/// [`load_landmarks`] with `mesh` (frame and units converted, duplicates refused).
pub fn load_chosen(
    path: &Path,
    mesh: Option<&TriMesh>,
    role: Option<&str>,
    choice: &FileChoice,
    convert_to: Option<(Frame, Units)>,
) -> Result<Loaded> {
    let positional = if choice.ids_in_scheme_order {
        Positional::NameFrom(Scheme::resolve(
            choice.scheme.as_deref().unwrap_or("paper31"),
            Path::new("."),
        )?)
    } else {
        Positional::Refuse
    };
    load_landmarks(
        path,
        mesh,
        None,
        &LoadOptions {
            role: role.map(str::to_string),
            set: SetChoice::Specimen(choice.specimen.clone()),
            convert_to,
            check: CheckOptions::default(),
            positional,
        },
    )
}

/// Landmarks snapped onto a mesh, with their surface points.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapped {
    /// The snapped set (positions on the surface).
    pub set: LandmarkSet,
    /// Surface point per snapped id.
    pub points: Vec<(String, SurfacePoint)>,
    /// Largest snapping offset, mm.
    pub max_offset: f64,
    /// Landmarks moved more than 1 mm, with the distance (mm).
    pub warnings: Vec<(String, f64)>,
}

impl Snapped {
    /// The surface point of `id`, if it was snapped.
    pub fn surface_point(&self, id: &str) -> Option<SurfacePoint> {
        self.points.iter().find(|(i, _)| i == id).map(|(_, sp)| *sp)
    }

    /// `warning: {context}: landmark {id} is {d} mm from the surface; snapped` lines.
    pub fn warning_notes(&self, context: &str) -> Vec<String> {
        self.warnings
            .iter()
            .map(|(id, d)| {
                format!("warning: {context}: landmark {id} is {d:.2} mm from the surface; snapped")
            })
            .collect()
    }
}

/// Snaps `set` onto `mesh` with the default thresholds (refused beyond 5 mm, warnings
/// beyond 1 mm listed in [`Snapped::warnings`]).
pub fn snap(mesh: &TriMesh, set: &LandmarkSet, context: &str) -> Result<Snapped> {
    let report = snap_to_surface(mesh, set, &SnapOptions::default(), context)?;
    Ok(Snapped {
        set: report.to_set(set.frame, set.units),
        points: report
            .landmarks
            .iter()
            .map(|l| (l.id.clone(), l.surface_point))
            .collect(),
        max_offset: report.max_offset_mm,
        warnings: report.warnings.clone(),
    })
}

/// Writes one landmark set; the format follows the extension (gnathos JSON when unknown);
/// `-` keeps it for standard output (see [`crate::stdio`]).
pub fn write_landmark_set(path: &Path, set: &LandmarkSet) -> Result<()> {
    let format = crate::stdio::output_landmark_format(
        path,
        LandmarkFormat::from_path(path).unwrap_or(LandmarkFormat::GnathosJson),
    )?;
    crate::stdio::write_landmarks(path, &[NamedLandmarkSet::new(None, set.clone())], format)
}

/// `path.display()` as an owned string (the form paths take in reports).
pub(crate) fn shown(path: &Path) -> String {
    path.display().to_string()
}

/// `shown` for optional paths.
pub(crate) fn shown_opt(path: Option<&PathBuf>) -> Option<String> {
    path.map(|p| shown(p))
}
