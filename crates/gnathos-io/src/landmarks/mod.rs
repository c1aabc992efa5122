//! Landmark file formats, each read and written with its coordinate frame and units explicit.
//!
//! | format | module | extension | frame / units in the file | missing marker |
//! |---|---|---|---|---|
//! | gnathos JSON | [`json`] | `.json` | `frame`, `units` | `"position": null` |
//! | CSV long (`id,x,y,z`) / wide (`specimen,<id>_X,<id>_Y,<id>_Z`) | [`csv`] | `.csv` | `# frame = RAS` / `# units = mm` comment lines | empty cells or `NA` |
//! | 3D Slicer Markups JSON | [`mrk_json`] | `.mrk.json` | `coordinateSystem`, `coordinateUnits` | `positionStatus` other than `defined` |
//! | 3D Slicer legacy fiducials | [`fcsv`] | `.fcsv` | `# CoordinateSystem =` (units always mm) | `nan` / empty coordinates |
//! | IDAV Landmark Editor | [`pts`] | `.pts` | none | any coordinate `9999` |
//! | Morphologika | [`morphologika`] | `.txt` | `'frame = RAS`, `'units = mm` comments (gnathos) | `NA` |
//! | TPS (Rohlf) | [`tps`] | `.tps` | none (`SCALE=` is applied) | `NA` (negative values are coordinates) |
//!
//! [`read_landmarks`] picks the format by extension (and tells `.mrk.json` from gnathos
//! `.json` by content); [`write_landmarks`] writes atomically with [`crate::write_atomic`]
//! (temporary file in the same folder, then rename). See `docs/formats.md`.

pub mod csv;
pub mod fcsv;
pub mod json;
pub mod morphologika;
pub mod mrk_json;
pub mod pts;
pub mod tps;

use std::fmt;
use std::path::{Path, PathBuf};

use gnathos_mesh::LandmarkSet;

/// A landmark set with the name of the specimen (or markup list) it belongs to, if the file says.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NamedLandmarkSet {
    /// Specimen or list name (`ID=` in TPS, the row's specimen in wide CSV, the markup `name`).
    pub name: Option<String>,
    /// The landmarks with their frame and units.
    pub set: LandmarkSet,
}

impl NamedLandmarkSet {
    /// A named set.
    pub fn new(name: Option<String>, set: LandmarkSet) -> Self {
        Self { name, set }
    }
}

/// One specimen chosen from a file (see [`select_specimen`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SelectedSpecimen {
    /// The chosen set.
    pub specimen: NamedLandmarkSet,
    /// Its 0-based index in the file.
    pub index: usize,
    /// How many specimens the file holds.
    pub count: usize,
}

impl SelectedSpecimen {
    /// A note when the file holds more than the one specimen used, e.g.
    /// `obs.tps holds 3 specimens: using 2 ('S2')`; `None` for single-specimen files.
    pub fn note(&self, path: &Path) -> Option<String> {
        (self.count > 1).then(|| {
            format!(
                "{} holds {} specimens: using {} ({})",
                path.display(),
                self.count,
                self.index + 1,
                label(self.specimen.name.as_deref())
            )
        })
    }
}

fn label(name: Option<&str>) -> String {
    match name {
        Some(n) => format!("'{n}'"),
        None => "unnamed".into(),
    }
}

fn listing(sets: &[NamedLandmarkSet]) -> String {
    let mut items: Vec<String> = sets
        .iter()
        .take(12)
        .enumerate()
        .map(|(k, s)| format!("{} {}", k + 1, label(s.name.as_deref())))
        .collect();
    if sets.len() > 12 {
        items.push(format!("… {} more", sets.len() - 12));
    }
    items.join(", ")
}

/// Why no specimen could be chosen.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecimenError {
    /// The file holds several specimens and none was chosen.
    #[error("{}: holds {count} specimens ({listing}): choose one by name or 1-based index (--specimen NAME|INDEX)", path.display())]
    Ambiguous {
        /// The file.
        path: PathBuf,
        /// How many.
        count: usize,
        /// `1 'S1', 2 'S2', …`.
        listing: String,
    },
    /// No specimen has that name, and it is not a valid index.
    #[error("{}: no specimen '{choice}': the file holds {count} ({listing}); give a name or a 1-based index", path.display())]
    NotFound {
        /// The file.
        path: PathBuf,
        /// What was asked for.
        choice: String,
        /// How many.
        count: usize,
        /// `1 'S1', 2 'S2', …`.
        listing: String,
    },
}

/// Chooses one specimen of a file's sets: by exact name first, else by 1-based index.
/// With no choice, a single-specimen file gives its one set and a multi-specimen file is an
/// error that lists the specimens (nothing is picked silently).
pub fn select_specimen(
    sets: Vec<NamedLandmarkSet>,
    choice: Option<&str>,
    path: &Path,
) -> Result<SelectedSpecimen, SpecimenError> {
    let count = sets.len();
    let index = match choice.map(str::trim) {
        None if count == 1 => 0,
        None => {
            return Err(SpecimenError::Ambiguous {
                path: path.to_path_buf(),
                count,
                listing: listing(&sets),
            })
        }
        Some(c) => match sets.iter().position(|s| s.name.as_deref() == Some(c)) {
            Some(k) => k,
            None => match c.parse::<usize>() {
                Ok(k) if (1..=count).contains(&k) => k - 1,
                _ => {
                    return Err(SpecimenError::NotFound {
                        path: path.to_path_buf(),
                        choice: c.to_string(),
                        count,
                        listing: listing(&sets),
                    })
                }
            },
        },
    };
    let specimen = sets
        .into_iter()
        .nth(index)
        .ok_or_else(|| SpecimenError::NotFound {
            path: path.to_path_buf(),
            choice: choice.unwrap_or("").to_string(),
            count,
            listing: String::new(),
        })?;
    Ok(SelectedSpecimen {
        specimen,
        index,
        count,
    })
}

/// A landmark file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LandmarkFormat {
    /// gnathos landmark JSON (`docs/study-manifest.md`).
    GnathosJson,
    /// CSV, one landmark per row: `id,x,y,z` (optionally a `specimen` column).
    CsvLong,
    /// CSV, one specimen per row: `specimen,<id>_X,<id>_Y,<id>_Z,…`.
    CsvWide,
    /// 3D Slicer Markups JSON (`.mrk.json`).
    SlicerMarkupsJson,
    /// 3D Slicer legacy fiducial CSV (`.fcsv`).
    Fcsv,
    /// IDAV Landmark Editor `.pts`.
    Pts,
    /// Morphologika text file.
    Morphologika,
    /// Rohlf's TPS.
    Tps,
}

impl LandmarkFormat {
    /// Short lower-case name (`json`, `csv-long`, `csv-wide`, `mrk-json`, `fcsv`, `pts`, `morphologika`, `tps`).
    pub fn as_str(self) -> &'static str {
        match self {
            LandmarkFormat::GnathosJson => "json",
            LandmarkFormat::CsvLong => "csv-long",
            LandmarkFormat::CsvWide => "csv-wide",
            LandmarkFormat::SlicerMarkupsJson => "mrk-json",
            LandmarkFormat::Fcsv => "fcsv",
            LandmarkFormat::Pts => "pts",
            LandmarkFormat::Morphologika => "morphologika",
            LandmarkFormat::Tps => "tps",
        }
    }

    /// Parses a name as printed by [`LandmarkFormat::as_str`].
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name.trim().to_ascii_lowercase().as_str() {
            "json" | "gnathos" | "gnathos-json" => LandmarkFormat::GnathosJson,
            "csv" | "csv-long" => LandmarkFormat::CsvLong,
            "csv-wide" => LandmarkFormat::CsvWide,
            "mrk-json" | "mrk.json" | "slicer" => LandmarkFormat::SlicerMarkupsJson,
            "fcsv" => LandmarkFormat::Fcsv,
            "pts" | "idav" => LandmarkFormat::Pts,
            "morphologika" | "morpho" => LandmarkFormat::Morphologika,
            "tps" => LandmarkFormat::Tps,
            _ => return None,
        })
    }

    /// The format a path's extension suggests when writing (`.csv` → long CSV, `.txt` → Morphologika).
    pub fn from_path(path: &Path) -> Option<Self> {
        let name = path.file_name()?.to_str()?.to_ascii_lowercase();
        if name.ends_with(".mrk.json") {
            return Some(LandmarkFormat::SlicerMarkupsJson);
        }
        let ext = name.rsplit_once('.')?.1;
        Some(match ext {
            "json" => LandmarkFormat::GnathosJson,
            "csv" => LandmarkFormat::CsvLong,
            "fcsv" => LandmarkFormat::Fcsv,
            "pts" => LandmarkFormat::Pts,
            "txt" | "morphologika" => LandmarkFormat::Morphologika,
            "tps" => LandmarkFormat::Tps,
            _ => return None,
        })
    }
}

impl fmt::Display for LandmarkFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Where in a file a problem is (the same type as a landmark's [`gnathos_mesh::Landmark::place`]).
pub use gnathos_mesh::SourcePlace as Place;

/// Why a landmark file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum LandmarkReadError {
    /// The file could not be opened or read.
    #[error("cannot read landmark file {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The extension names no landmark format.
    #[error("{}: unknown landmark file type: expected .json, .mrk.json, .csv, .fcsv, .pts, .txt (Morphologika) or .tps", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// Something other than what the format requires was found.
    #[error("{}: {place}: expected {expected}, found {found}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// Where.
        place: Place,
        /// What the format requires there.
        expected: String,
        /// What the file has (abbreviated).
        found: String,
    },
    /// A declared count does not match the data.
    #[error("{}: {place}: the file declares {declared} {what} but contains {found}", path.display())]
    CountMismatch {
        /// The file.
        path: PathBuf,
        /// Where the count is declared.
        place: Place,
        /// What is counted (`landmarks`, `individuals`, …).
        what: &'static str,
        /// Declared number.
        declared: usize,
        /// Number found.
        found: usize,
    },
    /// A declared count is larger than the file could hold (refused before allocating).
    #[error("{}: {place}: the file declares {declared} {what}, more than its {bytes} bytes can hold (at most {most}): the count is corrupt", path.display())]
    CountTooLarge {
        /// The file.
        path: PathBuf,
        /// Where the count is declared.
        place: Place,
        /// What is counted.
        what: &'static str,
        /// Declared number (products of counts included, computed without overflow).
        declared: u128,
        /// The file's size.
        bytes: usize,
        /// The most the file could hold.
        most: usize,
    },
    /// The file holds no landmark set.
    #[error("{}: no landmarks found: {hint}", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
        /// What was looked for.
        hint: String,
    },
}

impl LandmarkReadError {
    pub(crate) fn syntax(
        path: &Path,
        place: Place,
        expected: impl Into<String>,
        found: impl AsRef<str>,
    ) -> Self {
        LandmarkReadError::Syntax {
            path: path.to_path_buf(),
            place,
            expected: expected.into(),
            found: abbreviate(found.as_ref()),
        }
    }
}

/// Why a set cannot be expressed in a format.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WriteProblem {
    /// The format holds one set per file.
    #[error("the {format} format holds one landmark set per file, but {count} were given")]
    SingleSetOnly {
        /// Format.
        format: LandmarkFormat,
        /// Number of sets given.
        count: usize,
    },
    /// No set was given.
    #[error("no landmark set to write")]
    NoSets,
    /// The format must declare a frame and the set has none.
    #[error("the {format} format must declare a coordinate frame, but the set has none: set its frame (LPS or RAS) first")]
    FrameRequired {
        /// Format.
        format: LandmarkFormat,
    },
    /// All sets must have the same ids in the same order.
    #[error("the {format} format needs every set to have the same landmark ids in the same order; set {set} differs")]
    DifferentIds {
        /// Format.
        format: LandmarkFormat,
        /// Index of the first differing set.
        set: usize,
    },
    /// A landmark id or name cannot be written in this format.
    #[error("the {format} format cannot hold the name '{name}': {reason}")]
    BadName {
        /// Format.
        format: LandmarkFormat,
        /// The id or name.
        name: String,
        /// Why.
        reason: &'static str,
    },
    /// The format declares one frame and one unit per file, and the sets differ.
    #[error("the {format} format declares one frame and one unit per file, but the sets differ: convert them to one frame and unit first")]
    MixedFrameOrUnits {
        /// Format.
        format: LandmarkFormat,
    },
    /// Coordinates that are not finite numbers.
    #[error("landmark '{id}' has non-finite coordinates")]
    NonFinite {
        /// The id.
        id: String,
    },
}

/// Why a landmark file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum LandmarkWriteError {
    /// The sets cannot be written in the requested format.
    #[error("cannot write {}: {problem}", path.display())]
    Unrepresentable {
        /// The file.
        path: PathBuf,
        /// Why.
        problem: WriteProblem,
    },
    /// The operating system refused (see [`crate::write_atomic`]).
    #[error(transparent)]
    Write(#[from] crate::WriteError),
}

/// Guesses the format of a file from its name and content (`.json` files are Slicer markups
/// when they have a `markups` array; `.csv` files are wide when a header column ends in `_X`).
pub fn detect_format(path: &Path, text: &str) -> Option<LandmarkFormat> {
    let by_name = LandmarkFormat::from_path(path)?;
    Some(match by_name {
        LandmarkFormat::GnathosJson | LandmarkFormat::SlicerMarkupsJson => {
            if mrk_json::looks_like_markups(text) {
                LandmarkFormat::SlicerMarkupsJson
            } else {
                LandmarkFormat::GnathosJson
            }
        }
        LandmarkFormat::CsvLong | LandmarkFormat::CsvWide => {
            if csv::looks_wide(text) {
                LandmarkFormat::CsvWide
            } else {
                LandmarkFormat::CsvLong
            }
        }
        other => other,
    })
}

/// Reads every landmark set in a file, the format chosen by [`detect_format`].
pub fn read_landmarks(path: &Path) -> Result<Vec<NamedLandmarkSet>, LandmarkReadError> {
    let bytes = std::fs::read(path).map_err(|source| LandmarkReadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            let offset = e.utf8_error().valid_up_to();
            let valid = &e.as_bytes()[..offset];
            let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
            return Err(LandmarkReadError::syntax(
                path,
                Place::Line(line),
                "UTF-8 text",
                format!("invalid byte at offset {offset}"),
            ));
        }
    };
    let format = detect_format(path, &text).ok_or_else(|| LandmarkReadError::UnknownFormat {
        path: path.to_path_buf(),
    })?;
    parse_landmarks(&text, format, path)
}

/// Parses landmark text in a known format; `path` is only used in error messages.
pub fn parse_landmarks(
    text: &str,
    format: LandmarkFormat,
    path: &Path,
) -> Result<Vec<NamedLandmarkSet>, LandmarkReadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match format {
        LandmarkFormat::GnathosJson => json::parse(text, path).map(|s| vec![s]),
        LandmarkFormat::CsvLong | LandmarkFormat::CsvWide => csv::parse(text, path),
        LandmarkFormat::SlicerMarkupsJson => mrk_json::parse(text, path),
        LandmarkFormat::Fcsv => fcsv::parse(text, path).map(|s| vec![s]),
        LandmarkFormat::Pts => pts::parse(text, path).map(|s| vec![s]),
        LandmarkFormat::Morphologika => morphologika::parse(text, path),
        LandmarkFormat::Tps => tps::parse(text, path),
    }
}

/// Formats landmark sets as the text of a file in `format`.
pub fn format_landmarks(
    sets: &[NamedLandmarkSet],
    format: LandmarkFormat,
) -> Result<String, WriteProblem> {
    if sets.is_empty() {
        return Err(WriteProblem::NoSets);
    }
    for s in sets {
        for l in &s.set.landmarks {
            if let Some(p) = l.position {
                if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                    return Err(WriteProblem::NonFinite { id: l.id.clone() });
                }
            }
        }
    }
    let single = |f: fn(&NamedLandmarkSet) -> Result<String, WriteProblem>| {
        if sets.len() == 1 {
            f(&sets[0])
        } else {
            Err(WriteProblem::SingleSetOnly {
                format,
                count: sets.len(),
            })
        }
    };
    match format {
        LandmarkFormat::GnathosJson => single(json::format),
        LandmarkFormat::CsvLong => csv::format_long(sets),
        LandmarkFormat::CsvWide => csv::format_wide(sets),
        LandmarkFormat::SlicerMarkupsJson => mrk_json::format(sets),
        LandmarkFormat::Fcsv => single(fcsv::format),
        LandmarkFormat::Pts => single(pts::format),
        LandmarkFormat::Morphologika => morphologika::format(sets),
        LandmarkFormat::Tps => tps::format(sets),
    }
}

/// Writes landmark sets to `path` in `format`, atomically: the text goes to a temporary file in
/// the same folder, which is then renamed over `path`.
pub fn write_landmarks(
    path: &Path,
    sets: &[NamedLandmarkSet],
    format: LandmarkFormat,
) -> Result<(), LandmarkWriteError> {
    let text =
        format_landmarks(sets, format).map_err(|problem| LandmarkWriteError::Unrepresentable {
            path: path.to_path_buf(),
            problem,
        })?;
    crate::write_atomic(path, text.as_bytes()).map_err(LandmarkWriteError::Write)
}

/// Shortens text quoted in error messages.
pub(crate) fn abbreviate(s: &str) -> String {
    let t = s.trim();
    if t.is_empty() {
        return "nothing".into();
    }
    let mut out: String = t.chars().take(60).collect();
    if t.chars().count() > 60 {
        out.push('…');
    }
    format!("'{out}'")
}

/// Formats a coordinate so that it reads back to the same `f64` (shortest round-trip form).
pub(crate) fn num(x: f64) -> String {
    let s = format!("{x}");
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Parses a number token, accepting only finite values.
pub(crate) fn parse_f64(tok: &str) -> Option<f64> {
    tok.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// The largest coordinate magnitude a landmark file may hold: 10⁹ (1000 km in millimetres,
/// 1 km in micrometres) — no position on a mandible in any unit. Larger values (`1e300`)
/// are refused at their line instead of surfacing later as an unexplained units problem or
/// overflowing squared distances.
pub const MAX_COORDINATE: f64 = 1e9;

/// Parses one coordinate token: a finite number within ±[`MAX_COORDINATE`].
/// `what` names the coordinate for the message (`x of landmark '4L'`).
pub(crate) fn coordinate(
    path: &Path,
    place: &Place,
    tok: &str,
    what: impl FnOnce() -> String,
) -> Result<f64, LandmarkReadError> {
    match tok.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= MAX_COORDINATE => Ok(v),
        Ok(v) if v.is_finite() => Err(LandmarkReadError::syntax(
            path,
            place.clone(),
            format!(
                "{} within ±1e9 ({} is no position on a mandible in any unit: a corrupt or mis-scaled value)",
                what(),
                tok.trim()
            ),
            tok,
        )),
        _ => Err(LandmarkReadError::syntax(
            path,
            place.clone(),
            format!("a finite number for {}", what()),
            tok,
        )),
    }
}

/// Three coordinate tokens: all "not available" (→ `None`), or three numbers. A partial
/// landmark (one coordinate missing) is refused: gnathos has no half-placed landmarks.
pub(crate) fn coordinates3(
    path: &Path,
    place: &Place,
    id: &str,
    toks: [&str; 3],
) -> Result<Option<gnathos_mesh::nalgebra::Point3<f64>>, LandmarkReadError> {
    let na = toks.iter().filter(|t| is_na(t)).count();
    if na == 3 {
        return Ok(None);
    }
    if na > 0 {
        return Err(LandmarkReadError::syntax(
            path,
            place.clone(),
            format!("all three coordinates of landmark '{id}' present, or all missing (NA)"),
            toks.join(" "),
        ));
    }
    let mut c = [0.0; 3];
    for (k, t) in toks.iter().enumerate() {
        c[k] = coordinate(path, place, t, || {
            format!("{} of landmark '{id}'", ["x", "y", "z"][k])
        })?;
    }
    Ok(Some(gnathos_mesh::nalgebra::Point3::new(c[0], c[1], c[2])))
}

/// True for tokens meaning "not available".
pub(crate) fn is_na(tok: &str) -> bool {
    matches!(
        tok.trim().to_ascii_lowercase().as_str(),
        "" | "na" | "nan" | "null" | "missing"
    )
}

/// A count declared by a file, checked against what the file could possibly hold: each
/// counted item needs at least `min_bytes_each` bytes, so a count above
/// `file_bytes / min_bytes_each` is refused before anything is allocated for it.
pub(crate) fn bounded_count(
    path: &Path,
    place: Place,
    what: &'static str,
    declared: usize,
    file_bytes: usize,
    min_bytes_each: usize,
) -> Result<usize, LandmarkReadError> {
    let most = file_bytes / min_bytes_each.max(1);
    if declared > most {
        return Err(LandmarkReadError::CountTooLarge {
            path: path.to_path_buf(),
            place,
            what,
            declared: declared as u128,
            bytes: file_bytes,
            most,
        });
    }
    Ok(declared)
}
