//! Landmark schemes: which landmarks exist, which side they are on, which pairs are measured.
//!
//! A scheme lists *base* landmarks, each either on the midline (one id, e.g. `1`) or bilateral
//! (two ids, the base with the side suffix: `4L`, `4R`). Pairs are written with base ids and
//! measured once per side: on the left, pair (3, 7) joins `3` and `7L`; on the right `3` and
//! `7R` — midline ids are shared by both sides.
//!
//! The built-in [`Scheme::paper31`] is the paper's: midline `1`, `2`, `3`; bilateral `4`..`17`
//! (31 landmarks); the 11 pairs of its Figure 4; reference pair (1, 7). The paper publishes no
//! definitions: names, definitions and `palpable` flags are gnathos's own, the table of
//! `docs/landmarks.md` (1 menton, 7 gonion, …; palpable: 1, 2, 5, 7, 8, 12, 13, 16).
//!
//! User schemes are TOML:
//! ```toml
//! name = "my scheme"
//! reference_pair = ["1", "7"]
//! pairs = [["1", "9"], ["3", "7"]]
//! [[landmarks]]
//! id = "1"
//! bilateral = false        # default false: a midline landmark
//! name = "gnathion"        # optional
//! definition = "…"         # optional
//! palpable = true          # default false
//! ```

use std::collections::{BTreeSet, HashMap};
use std::fmt;
use std::path::Path;

use gnathos_mesh::{LandmarkSet, SourcePlace};
use serde::{Deserialize, Serialize};

/// Which side of the mandible a landmark or a measurement belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// On the midline (shared by both sides).
    Midline,
    /// Patient's left (`L` suffix).
    Left,
    /// Patient's right (`R` suffix).
    Right,
}

impl Side {
    /// The two measured sides.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// The id suffix (`L`, `R`, or nothing).
    pub fn suffix(self) -> &'static str {
        match self {
            Side::Midline => "",
            Side::Left => "L",
            Side::Right => "R",
        }
    }

    /// Lower-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Midline => "midline",
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// One base landmark of a scheme.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LandmarkDef {
    /// Base id (`1`, `7`); bilateral landmarks get `L`/`R` appended.
    pub id: String,
    /// True for a bilateral landmark (ids `<id>L`, `<id>R`).
    #[serde(default)]
    pub bilateral: bool,
    /// Anatomical name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Operational definition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub definition: Option<String>,
    /// Palpable through the skin (candidate for a reference pair on a patient or simulator).
    #[serde(default)]
    pub palpable: bool,
}

/// A landmark scheme.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scheme {
    /// Scheme name.
    pub name: String,
    /// Base landmarks.
    pub landmarks: Vec<LandmarkDef>,
    /// Measured pairs of base ids, each measured per side.
    pub pairs: Vec<[String; 2]>,
    /// The pair whose length is the reference R of local ratios.
    pub reference_pair: [String; 2],
}

/// Problems with a scheme or with a landmark set checked against it.
#[derive(Debug, thiserror::Error)]
pub enum SchemeError {
    /// The scheme file could not be read.
    #[error("cannot read scheme {}: {source}", path.display())]
    Io {
        /// File.
        path: std::path::PathBuf,
        /// OS error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed or lacks fields.
    #[error("{}: {message}", path.display())]
    Toml {
        /// File.
        path: std::path::PathBuf,
        /// The parser's message (with line and column).
        message: String,
    },
    /// The scheme is inconsistent (every problem listed).
    #[error("scheme '{scheme}' is inconsistent: {}", problems.join("; "))]
    Invalid {
        /// Scheme name.
        scheme: String,
        /// Every problem.
        problems: Vec<String>,
    },
    /// No built-in scheme of that name.
    #[error("no built-in scheme '{0}': the built-in scheme is 'paper31'; otherwise give a path to a scheme TOML")]
    UnknownBuiltin(String),
    /// A landmark set does not match the scheme (every problem listed).
    #[error(
        "{context}: landmarks do not match scheme '{scheme}':{}{}{}",
        list(" missing ", missing),
        list(" duplicated ", duplicated),
        list(" unknown ", unknown)
    )]
    Mismatch {
        /// Which set (file name or specimen).
        context: String,
        /// Scheme name.
        scheme: String,
        /// Scheme ids absent from the set.
        missing: Vec<String>,
        /// Ids that occur more than once.
        duplicated: Vec<String>,
        /// Ids the scheme does not know.
        unknown: Vec<String>,
    },
    /// A landmark set read from a file does not fit the scheme: every problem, each naming
    /// the file, the id and its line or JSON path ([`Scheme::check_set`]).
    #[error("{source_name}: landmarks do not fit scheme '{scheme}' ({} problem{}):{}", problems.len(), if problems.len() == 1 { "" } else { "s" }, problems.iter().map(|p| format!("\n  {}", p.describe(source_name))).collect::<String>())]
    SetProblems {
        /// The file (or specimen) the set came from.
        source_name: String,
        /// Scheme name.
        scheme: String,
        /// Every problem, in file order where there is one.
        problems: Vec<SetProblem>,
    },
}

/// One way a landmark set fails its scheme (see [`Scheme::check_set`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "problem", rename_all = "snake_case")]
pub enum SetProblem {
    /// The same id occurs more than once: which one to measure is unknowable.
    Duplicate {
        /// The id.
        id: String,
        /// Where each occurrence is, in file order.
        places: Vec<Option<SourcePlace>>,
    },
    /// An id the scheme does not have (a typo, another scheme, a side suffix on a midline id).
    Unknown {
        /// The id.
        id: String,
        /// Where it is.
        place: Option<SourcePlace>,
        /// A scheme id it probably means (same letters ignoring case and spaces), if any.
        did_you_mean: Option<String>,
    },
    /// A scheme id the file does not have at all (not even marked missing).
    Absent {
        /// The id.
        id: String,
    },
    /// The file stores no landmark ids, only their order.
    Positional {
        /// Landmarks in the file.
        landmarks: usize,
        /// Ids in the scheme.
        scheme_ids: usize,
    },
    /// Mapping in scheme order was asked for, but the counts differ.
    OrderCount {
        /// Landmarks in the file.
        landmarks: usize,
        /// Ids in the scheme.
        scheme_ids: usize,
    },
}

fn at(place: &Option<SourcePlace>) -> String {
    match place {
        Some(p) => p.to_string(),
        None => "(no place)".into(),
    }
}

impl SetProblem {
    /// Where in the file the problem is (the last occurrence for a duplicate), and what it is.
    fn parts(&self) -> (Option<String>, String) {
        match self {
            SetProblem::Duplicate { id, places } => {
                let last = places.last().cloned().flatten();
                let first = places.first().cloned().flatten();
                let times = if places.len() > 2 {
                    format!("{} times; first {}", places.len(), at(&first))
                } else {
                    format!("first {}", at(&first))
                };
                (
                    last.map(|p| p.to_string()),
                    format!("duplicate id {id} ({times}): keep one (which point is the landmark cannot be guessed)"),
                )
            }
            SetProblem::Unknown {
                id,
                place,
                did_you_mean,
            } => (
                place.as_ref().map(|p| p.to_string()),
                match did_you_mean {
                    Some(m) => format!("unknown id {id} (did you mean {m}?)"),
                    None => format!(
                        "unknown id {id} (not in the scheme: rename it, or use the scheme it belongs to)"
                    ),
                },
            ),
            SetProblem::Absent { id } => (
                None,
                format!("id {id} is absent (mark it missing in the file, or allow missing landmarks with --allow-missing — measure, landmarks check, study, validate — to go on without it)"),
            ),
            SetProblem::Positional {
                landmarks,
                scheme_ids,
            } => (
                None,
                format!("the file stores no landmark ids, only their order ({landmarks} landmarks, numbered in file order): to map them onto the scheme's {scheme_ids} ids in order pass --ids-in-scheme-order (in a study manifest: `ids_in_scheme_order = true`, study-wide or per observation), or use a format with ids (.mrk.json, .fcsv, .json, .csv)"),
            ),
            SetProblem::OrderCount {
                landmarks,
                scheme_ids,
            } => (
                None,
                format!("{landmarks} landmarks in file order but the scheme has {scheme_ids} ids: they cannot be mapped in order"),
            ),
        }
    }

    /// The problem as one line naming the file: `obs.fcsv line 7: duplicate id 4L (first line 3) …`.
    pub fn describe(&self, source_name: &str) -> String {
        match self.parts() {
            (Some(place), text) => format!("{source_name} {place}: {text}"),
            (None, text) => format!("{source_name}: {text}"),
        }
    }
}

impl fmt::Display for SetProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.parts() {
            (Some(place), text) => write!(f, "{place}: {text}"),
            (None, text) => f.write_str(&text),
        }
    }
}

/// Options of [`Scheme::check_set`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct CheckOptions {
    /// Scheme ids absent from the file are listed in [`CheckedSet::absent`] instead of being
    /// an error (duplicates and unknown ids are always errors).
    pub allow_missing: bool,
    /// Rename the landmarks, in file order, with the scheme's ids (for positional files:
    /// TPS, Morphologika, Morpho's `S0000` names, numbered arrays).
    pub ids_in_scheme_order: bool,
}

/// A landmark set that fits its scheme, with what it lacks.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedSet {
    /// The set (renamed in scheme order when that was asked for).
    pub set: LandmarkSet,
    /// Scheme ids the file does not have (only with [`CheckOptions::allow_missing`]).
    pub absent: Vec<String>,
    /// Ids present but marked missing (no position), with where they were marked.
    pub marked_missing: Vec<(String, Option<SourcePlace>)>,
    /// True when the ids were assigned from the file order.
    pub mapped_in_order: bool,
}

impl CheckedSet {
    /// Why `id` has no position in this set, or `None` when it has one.
    pub fn why_missing(&self, id: &str) -> Option<String> {
        if self.absent.iter().any(|a| a == id) {
            return Some(format!("landmark {id} is absent from the file"));
        }
        self.marked_missing
            .iter()
            .find(|(m, _)| m == id)
            .map(|(_, place)| match place {
                Some(p) => format!("landmark {id} is marked missing ({p})"),
                None => format!("landmark {id} is marked missing"),
            })
    }
}

fn list(label: &str, ids: &[String]) -> String {
    if ids.is_empty() {
        String::new()
    } else {
        format!("{label}[{}]", ids.join(", "))
    }
}

impl Scheme {
    /// The paper's 31-landmark scheme.
    pub fn paper31() -> Self {
        let table: [(&str, &str, bool); 17] = [
            ("menton", "Lowest point of the symphysis in the midsagittal plane.", true),
            ("pogonion", "Most anterior point of the chin (mental protuberance) in the midsagittal plane.", true),
            ("infradentale", "Highest point of the alveolar crest between the lower central incisors, midsagittal.", false),
            ("mental foramen", "Centre of the mental foramen on the lateral body surface, below the second premolar.", false),
            ("mental tubercle", "Summit of the mental tubercle, lateral prominence of the chin's lower border.", true),
            ("canine alveolar point", "Alveolar crest at the canine.", false),
            ("gonion", "Where the bisector of the angle between the tangents to the lower border and to the posterior ramus border meets the contour of the angle.", true),
            ("condylion", "Most superior point of the condylar head.", true),
            ("coronion", "Tip (highest point) of the coronoid process.", false),
            ("sigmoid notch", "Lowest point of the mandibular notch between coronoid and condyle.", false),
            ("anterior ramus point", "Deepest (most posterior) point of the concavity of the anterior ramus border below the coronoid.", false),
            ("posterior ramus point", "Deepest (most anterior) point of the concavity of the posterior ramus border below the condylar neck.", true),
            ("antegonial notch", "Highest point of the concavity of the lower border in front of the angle.", true),
            ("molar alveolar point", "Alveolar crest at the distal end of the second molar.", false),
            ("lingula", "Tip of the lingula on the medial ramus surface.", false),
            ("condylion laterale", "Lateral pole of the condylar head.", true),
            ("mandibular foramen", "Centre of the mandibular foramen on the medial ramus surface, below and behind the lingula.", false),
        ];
        let landmarks = table
            .iter()
            .enumerate()
            .map(|(k, (name, definition, palpable))| LandmarkDef {
                id: (k + 1).to_string(),
                bilateral: k >= 3,
                name: Some(name.to_string()),
                definition: Some(definition.to_string()),
                palpable: *palpable,
            })
            .collect();
        let pairs = [
            (1, 9),
            (2, 8),
            (3, 7),
            (4, 17),
            (5, 16),
            (6, 14),
            (7, 13),
            (8, 12),
            (9, 11),
            (10, 15),
            (1, 7),
        ]
        .iter()
        .map(|(a, b)| [a.to_string(), b.to_string()])
        .collect();
        Scheme {
            name: "paper31".into(),
            landmarks,
            pairs,
            reference_pair: ["1".into(), "7".into()],
        }
    }

    /// A built-in scheme by name.
    pub fn builtin(name: &str) -> Result<Self, SchemeError> {
        match name {
            "paper31" => Ok(Self::paper31()),
            _ => Err(SchemeError::UnknownBuiltin(name.into())),
        }
    }

    /// A built-in name or a path to a scheme TOML (relative paths against `base_dir`).
    pub fn resolve(name_or_path: &str, base_dir: &Path) -> Result<Self, SchemeError> {
        if name_or_path == "paper31" {
            return Ok(Self::paper31());
        }
        Self::from_toml_file(&base_dir.join(name_or_path))
    }

    /// Reads and validates a scheme TOML file.
    pub fn from_toml_file(path: &Path) -> Result<Self, SchemeError> {
        let text = std::fs::read_to_string(path).map_err(|source| SchemeError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parses and validates scheme TOML (`path` names it in errors).
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, SchemeError> {
        let scheme: Scheme = toml::from_str(text).map_err(|e| SchemeError::Toml {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        scheme.check()?;
        Ok(scheme)
    }

    /// Checks ids are unique and pairs name known landmarks.
    pub fn check(&self) -> Result<(), SchemeError> {
        let mut problems = Vec::new();
        let mut seen = BTreeSet::new();
        for l in &self.landmarks {
            if l.id.trim().is_empty() || l.id.contains(char::is_whitespace) {
                problems.push(format!(
                    "landmark id '{}' must be non-empty without spaces",
                    l.id
                ));
            }
            if !seen.insert(l.id.as_str()) {
                problems.push(format!("landmark id '{}' is listed twice", l.id));
            }
        }
        for p in self
            .pairs
            .iter()
            .chain(std::iter::once(&self.reference_pair))
        {
            for id in p {
                if self.def(id).is_none() {
                    problems.push(format!(
                        "pair ({}, {}) names unknown landmark '{id}'",
                        p[0], p[1]
                    ));
                }
            }
            if p[0] == p[1] {
                problems.push(format!(
                    "pair ({}, {}) joins a landmark to itself",
                    p[0], p[1]
                ));
            }
        }
        let all = self.ids();
        let mut uniq = BTreeSet::new();
        for id in &all {
            if !uniq.insert(id) {
                problems.push(format!(
                    "expanded id '{id}' clashes (e.g. midline '4L' and bilateral '4')"
                ));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(SchemeError::Invalid {
                scheme: self.name.clone(),
                problems,
            })
        }
    }

    /// The definition of a base id.
    pub fn def(&self, base: &str) -> Option<&LandmarkDef> {
        self.landmarks.iter().find(|l| l.id == base)
    }

    /// Every landmark id of the scheme, midline and both sides (`1, 2, 3, 4L, 4R, …`).
    pub fn ids(&self) -> Vec<String> {
        let mut out = Vec::new();
        for l in &self.landmarks {
            if l.bilateral {
                out.push(format!("{}L", l.id));
                out.push(format!("{}R", l.id));
            } else {
                out.push(l.id.clone());
            }
        }
        out
    }

    /// The full id of base `base` on `side` (midline ids are shared; `None` if unknown).
    pub fn side_id(&self, base: &str, side: Side) -> Option<String> {
        let d = self.def(base)?;
        Some(if d.bilateral {
            format!("{}{}", d.id, side.suffix())
        } else {
            d.id.clone()
        })
    }

    /// The side of a full id, with its base definition.
    pub fn classify(&self, id: &str) -> Option<(&LandmarkDef, Side)> {
        if let Some(d) = self.def(id).filter(|d| !d.bilateral) {
            return Some((d, Side::Midline));
        }
        for side in Side::BOTH {
            if let Some(base) = id.strip_suffix(side.suffix()) {
                if let Some(d) = self.def(base).filter(|d| d.bilateral) {
                    return Some((d, side));
                }
            }
        }
        None
    }

    /// Full ids of a base pair on one side.
    pub fn pair_ids(&self, pair: &[String; 2], side: Side) -> Option<[String; 2]> {
        Some([self.side_id(&pair[0], side)?, self.side_id(&pair[1], side)?])
    }

    /// Checks a set has every scheme id exactly once and nothing else; every problem in one error.
    pub fn validate(&self, set: &LandmarkSet, context: &str) -> Result<(), SchemeError> {
        let ids = self.ids();
        let mut count: HashMap<&str, usize> = HashMap::new();
        for l in &set.landmarks {
            *count.entry(l.id.as_str()).or_default() += 1;
        }
        let missing: Vec<String> = ids
            .iter()
            .filter(|i| !count.contains_key(i.as_str()))
            .cloned()
            .collect();
        let duplicated = set.duplicate_ids();
        let mut unknown = Vec::new();
        for l in &set.landmarks {
            if !ids.contains(&l.id) && !unknown.contains(&l.id) {
                unknown.push(l.id.clone());
            }
        }
        if missing.is_empty() && duplicated.is_empty() && unknown.is_empty() {
            Ok(())
        } else {
            Err(SchemeError::Mismatch {
                context: context.into(),
                scheme: self.name.clone(),
                missing,
                duplicated,
                unknown,
            })
        }
    }

    /// Checks a set read from `source_name` against the scheme — the one check every command
    /// uses. Duplicated ids, unknown ids and (unless [`CheckOptions::allow_missing`]) absent
    /// ids are errors, all listed at once, each with its line or JSON path. A positional set
    /// (the file stores no ids) is an error unless its ids already equal the scheme's in
    /// order, or [`CheckOptions::ids_in_scheme_order`] maps it (a set with ids is never
    /// renamed).
    pub fn check_set(
        &self,
        set: &LandmarkSet,
        source_name: &str,
        options: &CheckOptions,
    ) -> Result<CheckedSet, SchemeError> {
        let ids = self.ids();
        let fail = |problems| SchemeError::SetProblems {
            source_name: source_name.to_string(),
            scheme: self.name.clone(),
            problems,
        };
        let already = set.landmarks.iter().map(|l| &l.id).eq(ids.iter());
        let mut mapped_in_order = false;
        // Only a positional set is renamed: a file that stores ids keeps them (renaming named
        // landmarks by their order would measure the wrong points).
        let set = if options.ids_in_scheme_order && set.positional && !already {
            mapped_in_order = true;
            set.with_ids_in_order(&ids).map_err(|e| {
                fail(vec![SetProblem::OrderCount {
                    landmarks: e.landmarks,
                    scheme_ids: e.ids,
                }])
            })?
        } else if set.positional && !already {
            return Err(fail(vec![SetProblem::Positional {
                landmarks: set.len(),
                scheme_ids: ids.len(),
            }]));
        } else {
            let mut s = set.clone();
            s.positional = false;
            s
        };
        let known: BTreeSet<&str> = ids.iter().map(String::as_str).collect();
        let mut problems = Vec::new();
        let mut reported = BTreeSet::new();
        for l in &set.landmarks {
            if !known.contains(l.id.as_str()) {
                let wanted = normalise(&l.id);
                problems.push(SetProblem::Unknown {
                    id: l.id.clone(),
                    place: l.place.clone(),
                    did_you_mean: ids.iter().find(|i| normalise(i) == wanted).cloned(),
                });
            } else if set.landmarks.iter().filter(|m| m.id == l.id).count() > 1
                && reported.insert(l.id.clone())
            {
                problems.push(SetProblem::Duplicate {
                    id: l.id.clone(),
                    places: set
                        .places_of(&l.id)
                        .into_iter()
                        .map(|p| p.cloned())
                        .collect(),
                });
            }
        }
        let present: BTreeSet<&str> = set.landmarks.iter().map(|l| l.id.as_str()).collect();
        let absent: Vec<String> = ids
            .iter()
            .filter(|i| !present.contains(i.as_str()))
            .cloned()
            .collect();
        if !options.allow_missing {
            problems.extend(
                absent
                    .iter()
                    .map(|id| SetProblem::Absent { id: id.clone() }),
            );
        }
        if !problems.is_empty() {
            return Err(fail(problems));
        }
        let marked_missing = set
            .landmarks
            .iter()
            .filter(|l| l.position.is_none())
            .map(|l| (l.id.clone(), l.place.clone()))
            .collect();
        Ok(CheckedSet {
            set,
            absent,
            marked_missing,
            mapped_in_order,
        })
    }
}

/// An id compared loosely: ASCII case and whitespace ignored.
fn normalise(id: &str) -> String {
    id.chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| c.to_ascii_uppercase())
        .collect()
}
