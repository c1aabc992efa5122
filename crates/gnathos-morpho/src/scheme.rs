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
use std::path::Path;

use gnathos_mesh::LandmarkSet;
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
}
