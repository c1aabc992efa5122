//! Sharding a study or a validation over many processes (cluster jobs) and merging the parts
//! (`gnathos study|validate STUDY.toml --shard K/N`, `gnathos merge PARTS… -o DIR`).
//!
//! A run's work is a deterministic list: the manifest's specimens for a study, the ordered
//! pairs (source-major, [`crate::validate::ordered_pair`]) for a validation. Shard `K/N` takes
//! the contiguous slice [`Shard::range`] of it and writes one **part file**
//! `DIR/<kind>.part-K-of-N.cbor` ([`part_file_name`]; K zero-padded to N's width):
//!
//! ```text
//! header    format "gnathos-part", version 1, kind (study | validate), gnathos version,
//!           shard [K, N], total items, range [start, end), manifest path and hash, options
//! study     plan (precision, reference pair, EDMA landmarks — the same in every shard)
//!           + one SpecimenStudy per specimen of the slice (checks, local ratios, forms)
//! validate  methods, tolerance, icp, landmarks, reference pair
//!           + one Row per pair × method of the slice, in work-list order
//! ```
//!
//! Parts are CBOR (RFC 8949): every `f64` is stored bit for bit (NaN of a failed pair,
//! infinities, `-0.0`; `Some(NaN)` stays distinct from `None`), so [`merge`] runs the
//! study-wide statistics (global ratios over every specimen pair, summaries, EDMA mean
//! forms, the per-method means) on exactly the numbers an unsharded run has, in the same
//! order, and writes byte-identical files through the same functions
//! ([`crate::study::finish`], [`crate::validate::finish`]).
//!
//! [`merge`] refuses a set of parts that is not exactly shards `1..=N` of one run: a missing
//! shard, a shard given twice, parts of another kind, another shard count, another manifest
//! or other options are errors naming the files.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use gnathos_morpho::study::{SpecimenStudy, StudyPlan};
use serde::{Deserialize, Serialize};

use crate::error::{ErrorKind, PipelineError, Result};
use crate::progress::Progress;
use crate::scale::ScaleMethod;
use crate::study::StudyReport;
use crate::validate::{LandmarkSource, Row, ValidateOptions, ValidationReport};

/// The `format` of every part file's header.
pub const PART_FORMAT: &str = "gnathos-part";
/// The `version` of the part format this build writes and reads.
pub const PART_VERSION: u32 = 1;

/// Shard `index` of `count` (1-based; written `K/N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Shard `index` of `count`; an error unless `1 <= index <= count`.
    pub fn new(index: usize, count: usize) -> Result<Self> {
        if count == 0 || index == 0 || index > count {
            return Err(PipelineError::input(format!(
                "--shard {index}/{count}: expected K/N with 1 <= K <= N (e.g. 3/40)"
            )));
        }
        Ok(Self { index, count })
    }

    /// The slice of `total` items this shard takes: `[⌊(K−1)·total/N⌋, ⌊K·total/N⌋)`.
    /// The N slices are contiguous, cover `0..total` in order, and differ in length by at
    /// most one (empty when N > total).
    pub fn range(&self, total: usize) -> Range<usize> {
        let at = |k: usize| ((k as u128 * total as u128) / self.count as u128) as usize;
        at(self.index - 1)..at(self.index)
    }

    /// Every shard of `count`, in order.
    pub fn all(count: usize) -> impl Iterator<Item = Shard> {
        (1..=count).map(move |index| Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = PipelineError;

    /// Parses `K/N` (`3/40`; leading zeros allowed: `003/040`).
    fn from_str(text: &str) -> Result<Self> {
        let bad = || {
            PipelineError::input(format!(
                "--shard '{text}': expected K/N, shard K of N with 1 <= K <= N (e.g. 3/40)"
            ))
        };
        let (k, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n).map_err(|_| bad())
    }
}

/// What a part holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PartKind {
    /// A slice of a study's specimens.
    Study,
    /// A slice of a validation's ordered pairs.
    Validate,
}

impl PartKind {
    /// `study` or `validate` (the command, and the part file name's prefix).
    pub fn name(self) -> &'static str {
        match self {
            PartKind::Study => "study",
            PartKind::Validate => "validate",
        }
    }
}

/// The file name of a part: `<kind>.part-K-of-N.cbor`, K zero-padded to the width of N
/// (`validate.part-007-of-120.cbor`), so names sort in shard order.
pub fn part_file_name(kind: PartKind, shard: Shard) -> String {
    let width = shard.count.to_string().len();
    format!(
        "{}.part-{:0width$}-of-{}.cbor",
        kind.name(),
        shard.index,
        shard.count
    )
}

/// Whether `name` looks like a part file name ([`part_file_name`]).
fn is_part_name(name: &str) -> bool {
    let Some(rest) = name
        .strip_prefix("study.part-")
        .or_else(|| name.strip_prefix("validate.part-"))
    else {
        return false;
    };
    let Some(rest) = rest.strip_suffix(".cbor") else {
        return false;
    };
    rest.split_once("-of-").is_some_and(|(k, n)| {
        !k.is_empty()
            && !n.is_empty()
            && k.bytes().all(|b| b.is_ascii_digit())
            && n.bytes().all(|b| b.is_ascii_digit())
    })
}

/// A part file's header: which run, which slice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartHeader {
    /// Always [`PART_FORMAT`].
    pub format: String,
    /// [`PART_VERSION`].
    pub version: u32,
    /// Study or validation.
    pub kind: PartKind,
    /// Version of gnathos that wrote the part (parts of different versions are not merged).
    pub gnathos: String,
    /// This shard.
    pub shard: Shard,
    /// Items of the whole run (specimens, or ordered pairs).
    pub total: usize,
    /// The slice `[start, end)` of those items in this part.
    pub range: [usize; 2],
    /// The manifest path as given to the command.
    pub manifest: String,
    /// FNV-1a 64-bit hash (hex) of the manifest's bytes: parts of one run agree.
    pub manifest_hash: String,
    /// The options the results depend on, as text: parts of one run agree.
    pub options: String,
}

impl PartHeader {
    /// The header of shard `shard` over `total` items, slice `range`.
    pub fn new(
        kind: PartKind,
        shard: Shard,
        total: usize,
        range: Range<usize>,
        manifest: &Path,
        manifest_bytes: &[u8],
        options: String,
    ) -> Self {
        Self {
            format: PART_FORMAT.into(),
            version: PART_VERSION,
            kind,
            gnathos: env!("CARGO_PKG_VERSION").into(),
            shard,
            total,
            range: [range.start, range.end],
            manifest: manifest.display().to_string(),
            manifest_hash: format!("{:016x}", fnv1a64(manifest_bytes)),
            options,
        }
    }
}

/// The study share of a part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyBody {
    /// The study-wide plan (identical in every shard of a run).
    pub plan: StudyPlan,
    /// The specimens of the slice, in manifest order.
    pub specimens: Vec<SpecimenStudy>,
}

/// The validation share of a part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidateBody {
    /// Scaling methods, in output order.
    pub methods: Vec<String>,
    /// Tolerance, mm.
    pub tolerance: f64,
    /// ICP refinement used.
    pub icp: bool,
    /// `consensus` or `truth`.
    pub landmarks: String,
    /// Registration: `paper`, `fit` or `icp`.
    pub registration: String,
    /// Partial landmark sets allowed (`--allow-missing`; absent from older part files: false).
    #[serde(default)]
    pub allow_missing: bool,
    /// The reference pair of uniform scaling.
    pub reference_pair: [String; 2],
    /// Every pair × method of the slice, in work-list order.
    pub rows: Vec<Row>,
}

/// A whole part file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// Which run, which slice.
    pub header: PartHeader,
    /// Present in study parts.
    pub study: Option<StudyBody>,
    /// Present in validation parts.
    pub validate: Option<ValidateBody>,
}

/// What a shard run wrote (`gnathos study|validate --shard K/N --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShardReport {
    /// `study` or `validate`.
    pub kind: &'static str,
    /// `K/N`.
    pub shard: String,
    /// Items of the whole run (specimens, or ordered pairs).
    pub total: usize,
    /// The slice `[start, end)` computed.
    pub range: [usize; 2],
    /// Results in the part (specimens, or pair × method rows).
    pub results: usize,
    /// The part file written.
    pub file: String,
}

/// 64-bit FNV-1a (a fingerprint against mixing runs, not a cryptographic hash).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The manifest's bytes (for the fingerprint).
pub(crate) fn read_manifest_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| {
        PipelineError::io("cannot read study manifest", path, &e).with_kind(ErrorKind::Manifest)
    })
}

/// Writes `part` atomically (temp file + rename: a killed job leaves no part behind) as
/// `dir/`[`part_file_name`] (`dir` created if missing).
pub fn write_part(dir: &Path, part: &Part) -> Result<ShardReport> {
    std::fs::create_dir_all(dir).map_err(|e| PipelineError::io("cannot create", dir, &e))?;
    let h = &part.header;
    let path = dir.join(part_file_name(h.kind, h.shard));
    let mut bytes = Vec::new();
    ciborium::into_writer(part, &mut bytes).map_err(|e| {
        PipelineError::new(ErrorKind::Part, format!("encoding {}: {e}", path.display()))
    })?;
    gnathos_io::write_atomic(&path, &bytes)?;
    let results = match (&part.study, &part.validate) {
        (Some(s), _) => s.specimens.len(),
        (_, Some(v)) => v.rows.len(),
        _ => 0,
    };
    Ok(ShardReport {
        kind: h.kind.name(),
        shard: h.shard.to_string(),
        total: h.total,
        range: h.range,
        results,
        file: path.display().to_string(),
    })
}

fn part_error(path: &Path, message: impl std::fmt::Display) -> PipelineError {
    PipelineError::new(ErrorKind::Part, format!("{}: {message}", path.display())).with_file(path)
}

/// Decodes a part file's bytes (`path` names errors), checking the header's format, version
/// and internal consistency (shard, range, body of the right kind and size).
pub fn decode_part(bytes: &[u8], path: &Path) -> Result<Part> {
    let part: Part = ciborium::from_reader(bytes).map_err(|e| {
        let e = match e {
            ciborium::de::Error::Io(e) => format!("truncated or unreadable: {e}"),
            ciborium::de::Error::Syntax(at) => format!("not CBOR at byte {at}"),
            ciborium::de::Error::Semantic(at, m) => match at {
                Some(at) => format!("byte {at}: {m}"),
                None => m,
            },
            ciborium::de::Error::RecursionLimitExceeded => "nested too deeply".into(),
        };
        part_error(
            path,
            format!("{e}; expected a part file written by `gnathos study|validate --shard K/N`"),
        )
    })?;
    let h = &part.header;
    if h.format != PART_FORMAT {
        return Err(part_error(
            path,
            format!("format is '{}', expected '{PART_FORMAT}'", h.format),
        ));
    }
    if h.version != PART_VERSION {
        return Err(part_error(
            path,
            format!(
                "part format version {} (this gnathos reads version {PART_VERSION}); rerun the shard with this gnathos",
                h.version
            ),
        ));
    }
    let shard = Shard::new(h.shard.index, h.shard.count).map_err(|e| part_error(path, e))?;
    let expected = shard.range(h.total);
    if h.range != [expected.start, expected.end] {
        return Err(part_error(
            path,
            format!(
                "shard {shard} of {} items should hold [{}, {}) but holds [{}, {})",
                h.total, expected.start, expected.end, h.range[0], h.range[1]
            ),
        ));
    }
    let len = expected.len();
    match (h.kind, &part.study, &part.validate) {
        (PartKind::Study, Some(s), None) => {
            if s.specimens.len() != len {
                return Err(part_error(
                    path,
                    format!(
                        "holds {} specimen(s), its slice has {len}",
                        s.specimens.len()
                    ),
                ));
            }
            if s.plan.specimens != h.total {
                return Err(part_error(
                    path,
                    format!(
                        "the plan counts {} specimens, the header {}",
                        s.plan.specimens, h.total
                    ),
                ));
            }
        }
        (PartKind::Validate, None, Some(v)) => {
            if v.rows.len() != len * v.methods.len() {
                return Err(part_error(
                    path,
                    format!(
                        "holds {} row(s), expected {len} pair(s) x {} method(s)",
                        v.rows.len(),
                        v.methods.len()
                    ),
                ));
            }
        }
        (kind, _, _) => {
            return Err(part_error(
                path,
                format!("a {} part without its {0} results", kind.name()),
            ))
        }
    }
    Ok(part)
}

/// Reads and checks one part file ([`decode_part`]).
pub fn read_part(path: &Path) -> Result<Part> {
    let bytes = std::fs::read(path).map_err(|e| {
        PipelineError::io("cannot read part file", path, &e).with_kind(ErrorKind::Part)
    })?;
    decode_part(&bytes, path)
}

/// The part files named by `inputs`: files as given; a folder stands for every part file in
/// it (`*.part-K-of-N.cbor`, sorted by name). A folder without parts is an error.
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input)
                .map_err(|e| PipelineError::io("cannot list", input, &e))?;
            let mut found: Vec<PathBuf> = Vec::new();
            for entry in entries {
                let entry = entry.map_err(|e| PipelineError::io("cannot list", input, &e))?;
                let name = entry.file_name();
                if is_part_name(&name.to_string_lossy()) {
                    found.push(entry.path());
                }
            }
            if found.is_empty() {
                return Err(PipelineError::new(
                    ErrorKind::Part,
                    format!(
                        "{}: no part files (study.part-K-of-N.cbor or validate.part-K-of-N.cbor) in this folder",
                        input.display()
                    ),
                )
                .with_file(input));
            }
            found.sort();
            out.extend(found);
        } else {
            out.push(input.clone());
        }
    }
    if out.is_empty() {
        return Err(PipelineError::input(
            "no part files given; name the parts (or their folder) written by `gnathos study|validate --shard K/N`",
        ));
    }
    Ok(out)
}

/// What [`merge`] wrote: the report of the unsharded command, the same keys.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MergeReport {
    /// Merged study parts: what `gnathos study --json` prints.
    Study(StudyReport),
    /// Merged validation parts: what `gnathos validate --json` prints.
    Validate(ValidationReport),
}

/// Orders `parts` by shard and checks they are exactly shards `1..=N` of one run (same kind,
/// count, manifest hash, options, gnathos version): every missing shard, a shard given twice,
/// and the first part that disagrees are errors naming the files.
fn check_set(mut parts: Vec<(PathBuf, Part)>) -> Result<Vec<(PathBuf, Part)>> {
    let Some((first_path, first)) = parts.first().map(|(p, h)| (p.clone(), h.header.clone()))
    else {
        return Err(PipelineError::input("no part files given"));
    };
    for (path, part) in &parts {
        let h = &part.header;
        let differs = if h.kind != first.kind {
            Some(format!(
                "is a {} part but {} is a {} part; merge the parts of one command at a time",
                h.kind.name(),
                first_path.display(),
                first.kind.name()
            ))
        } else if h.shard.count != first.shard.count || h.total != first.total {
            Some(format!(
                "is shard {} over {} items but {} is shard {} over {}: parts of different runs",
                h.shard,
                h.total,
                first_path.display(),
                first.shard,
                first.total
            ))
        } else if h.manifest_hash != first.manifest_hash {
            Some(format!(
                "was computed from a different manifest than {} ({} hash {} vs {} hash {}): parts of different runs",
                first_path.display(),
                h.manifest,
                h.manifest_hash,
                first.manifest,
                first.manifest_hash
            ))
        } else if h.options != first.options {
            Some(format!(
                "was computed with other options than {} ('{}' vs '{}')",
                first_path.display(),
                h.options,
                first.options
            ))
        } else if h.gnathos != first.gnathos {
            Some(format!(
                "was written by gnathos {} but {} by gnathos {}; rerun the shards with one version",
                h.gnathos,
                first_path.display(),
                first.gnathos
            ))
        } else {
            None
        };
        if let Some(message) = differs {
            return Err(part_error(path, message));
        }
    }
    parts.sort_by_key(|(p, part)| (part.header.shard.index, p.clone()));
    for w in parts.windows(2) {
        if w[0].1.header.shard.index == w[1].1.header.shard.index {
            return Err(PipelineError::new(
                ErrorKind::Part,
                format!(
                    "shard {} is given twice: {} and {}; give each shard once",
                    w[0].1.header.shard,
                    w[0].0.display(),
                    w[1].0.display()
                ),
            )
            .with_file(&w[1].0));
        }
    }
    let count = first.shard.count;
    let have: Vec<usize> = parts.iter().map(|(_, p)| p.header.shard.index).collect();
    let missing: Vec<Shard> = Shard::all(count)
        .filter(|s| have.binary_search(&s.index).is_err())
        .collect();
    if !missing.is_empty() {
        let dir = first_path.parent().unwrap_or(Path::new(""));
        let names: Vec<String> = missing
            .iter()
            .take(10)
            .map(|&s| {
                dir.join(part_file_name(first.kind, s))
                    .display()
                    .to_string()
            })
            .collect();
        let list: Vec<String> = missing.iter().take(10).map(|s| s.to_string()).collect();
        let more = if missing.len() > 10 { ", ..." } else { "" };
        let kind = first.kind.name();
        return Err(PipelineError::new(
            ErrorKind::Part,
            format!(
                "{} of {count} {kind} shard(s) missing: {}{more} (expected {}{more}); run them (`gnathos {kind} ... --shard K/{count}`) and merge again",
                missing.len(),
                list.join(", "),
                names.join(", "),
            ),
        ));
    }
    Ok(parts)
}

/// Merges the part files `inputs` (files, or folders of parts; [`expand_inputs`]) of one
/// sharded run into `out`: the files the unsharded command writes, byte for byte.
pub fn merge(inputs: &[PathBuf], out: &Path, progress: &dyn Progress) -> Result<MergeReport> {
    let paths = expand_inputs(inputs)?;
    progress.stage(1, 2, "reading parts");
    progress.set_len(paths.len() as u64);
    let mut parts = Vec::with_capacity(paths.len());
    for p in paths {
        let part = read_part(&p)?;
        parts.push((p, part));
        progress.inc(1);
    }
    progress.finish();
    let parts = check_set(parts)?;
    // The output folder is checked (and prepared) as the unsharded commands do.
    crate::outputs::prepare_output_dir(out)?;
    progress.stage(2, 2, "combining and writing");
    let first_path = parts[0].0.clone();
    match parts[0].1.header.kind {
        PartKind::Study => merge_study(parts, &first_path, out).map(MergeReport::Study),
        PartKind::Validate => merge_validate(parts, out).map(MergeReport::Validate),
    }
}

fn merge_study(parts: Vec<(PathBuf, Part)>, first_path: &Path, out: &Path) -> Result<StudyReport> {
    let mut plan: Option<StudyPlan> = None;
    let mut specimens = Vec::new();
    for (path, part) in parts {
        let Some(body) = part.study else {
            return Err(part_error(&path, "a study part without study results"));
        };
        match &plan {
            None => plan = Some(body.plan),
            Some(p) if *p != body.plan => {
                return Err(part_error(
                    &path,
                    format!(
                        "its study plan (precision, reference pair, EDMA landmarks) differs from {}'s: the landmark files changed between shards; rerun every shard",
                        first_path.display()
                    ),
                ))
            }
            Some(_) => {}
        }
        specimens.extend(body.specimens);
    }
    let plan = plan.ok_or_else(|| PipelineError::input("no part files given"))?;
    let results = gnathos_morpho::study::combine_study(&plan, specimens)?;
    crate::study::finish(&results, out)
}

fn merge_validate(parts: Vec<(PathBuf, Part)>, out: &Path) -> Result<ValidationReport> {
    let mut rows = Vec::new();
    let mut options: Option<(ValidateOptions, [String; 2])> = None;
    for (path, part) in parts {
        let Some(body) = part.validate else {
            return Err(part_error(&path, "a validation part without rows"));
        };
        if options.is_none() {
            let mut methods = Vec::new();
            for name in &body.methods {
                let m = ScaleMethod::from_name(name)
                    .ok_or_else(|| part_error(&path, format!("unknown method '{name}'")))?;
                methods.push(m);
            }
            let landmarks = match body.landmarks.as_str() {
                "consensus" => LandmarkSource::Consensus,
                "truth" => LandmarkSource::Truth,
                other => return Err(part_error(&path, format!("unknown landmarks '{other}'"))),
            };
            let o = ValidateOptions {
                study: PathBuf::from(&part.header.manifest),
                methods,
                tolerance: body.tolerance,
                icp: body.icp,
                landmarks,
                registration: crate::validate::Registration::from_name(&body.registration)
                    .ok_or_else(|| {
                        part_error(
                            &path,
                            format!("unknown registration '{}'", body.registration),
                        )
                    })?,
                allow_missing: body.allow_missing,
            };
            options = Some((o, body.reference_pair.clone()));
        }
        rows.extend(body.rows);
    }
    let (options, reference_pair) =
        options.ok_or_else(|| PipelineError::input("no part files given"))?;
    crate::validate::finish(&options, rows, reference_pair, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_ranges_tile_the_work_in_order() {
        for total in [0usize, 1, 2, 7, 56, 57, 1000] {
            for count in [1usize, 2, 3, 8, 9, 100] {
                let mut next = 0;
                let mut lens = Vec::new();
                for s in Shard::all(count) {
                    let r = s.range(total);
                    assert_eq!(r.start, next, "total {total} shard {s}");
                    next = r.end;
                    lens.push(r.len());
                }
                assert_eq!(next, total);
                let (lo, hi) = (lens.iter().min().unwrap(), lens.iter().max().unwrap());
                assert!(hi - lo <= 1, "balanced: {lens:?}");
            }
        }
    }

    #[test]
    fn shard_parses_k_of_n_and_refuses_the_rest() {
        assert_eq!(
            "3/40".parse::<Shard>().unwrap(),
            Shard {
                index: 3,
                count: 40
            }
        );
        assert_eq!("007/120".parse::<Shard>().unwrap().index, 7);
        for bad in ["0/4", "5/4", "4", "a/b", "1/0", "", "-1/3", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn part_names_sort_in_shard_order_and_are_recognised() {
        let names: Vec<String> = Shard::all(12)
            .map(|s| part_file_name(PartKind::Validate, s))
            .collect();
        assert_eq!(names[0], "validate.part-01-of-12.cbor");
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(sorted, names);
        assert!(names.iter().all(|n| is_part_name(n)));
        assert!(!is_part_name("validate.part-1-of-.cbor"));
        assert!(!is_part_name("results.json"));
    }

    #[test]
    fn fnv_matches_the_published_test_vectors() {
        // FNV-1a 64 reference values (Fowler/Noll/Vo test suite).
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
