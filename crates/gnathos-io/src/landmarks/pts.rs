//! IDAV Landmark Editor `.pts`, also written by R `Morpho::write.pts`.
//!
//! ```text
//! Version 1.0
//! 3
//! S0000 1.5 2.0 3.0
//! S0001 0 -4.0 5.0 6.0
//! S0002 9999 9999 9999
//! ```
//! Line 1 `Version 1.0`, line 2 the landmark count, then one landmark per line: a name without
//! spaces and `x y z` (a line with four numbers after the name has a leading flag column, which
//! is skipped). A coordinate equal to `9999` (Landmark Editor's code, `Morpho::read.pts`'s
//! default `na`) marks a missing landmark, and so do three `NA` (what `Morpho::write.pts`,
//! through R's `write.table`, writes for a missing row). The format declares no frame or units
//! (Landmark Editor exports are usually RAS millimetres: say so in the manifest).
//!
//! `Morpho::write.pts` names landmarks `S0000, S0001, …` unless given row names
//! (`paste0("S", sprintf("%04d", 0:(k-1)))`): such names carry no anatomy, so a file whose
//! names are exactly that sequence is read as **positional** ([`LandmarkSet::positional`]).

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::LandmarkSet;

use super::{
    coordinate, is_na, num, LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place,
    WriteProblem,
};

/// The missing-value code.
pub const MISSING: f64 = 9999.0;

/// Parses a `.pts` file.
pub fn parse(text: &str, path: &Path) -> Result<NamedLandmarkSet, LandmarkReadError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((i0, first)) = lines.next() else {
        return Err(LandmarkReadError::Empty {
            path: path.to_path_buf(),
            hint: "expected 'Version 1.0' on the first line".into(),
        });
    };
    if !first.trim().to_ascii_lowercase().starts_with("version") {
        return Err(LandmarkReadError::syntax(
            path,
            Place::Line(i0 + 1),
            "'Version 1.0'",
            first,
        ));
    }
    let (i1, count_line) = lines.next().ok_or_else(|| {
        LandmarkReadError::syntax(
            path,
            Place::EndOfFile,
            "the landmark count on the line after 'Version'",
            "",
        )
    })?;
    let declared: usize = count_line.trim().parse().map_err(|_| {
        LandmarkReadError::syntax(
            path,
            Place::Line(i1 + 1),
            "the landmark count (a whole number)",
            count_line,
        )
    })?;
    let mut set = LandmarkSet::new();
    for (i, line) in lines {
        let toks: Vec<&str> = line.split_whitespace().collect();
        let place = Place::Line(i + 1);
        let nums: &[&str] = match toks.len() {
            4 => &toks[1..4],
            5 => &toks[2..5],
            _ => {
                return Err(LandmarkReadError::syntax(
                    path,
                    place,
                    "'<name> x y z' (or '<name> <flag> x y z')",
                    line,
                ))
            }
        };
        let na = nums.iter().filter(|t| is_na(t)).count();
        if na == 3 {
            set.push_at(toks[0], None, place);
            continue;
        }
        if na > 0 {
            return Err(LandmarkReadError::syntax(
                path,
                place,
                format!(
                    "all three coordinates of '{}' present, or all NA (or 9999)",
                    toks[0]
                ),
                line,
            ));
        }
        let mut c = [0.0; 3];
        for k in 0..3 {
            c[k] = coordinate(path, &place, nums[k], || {
                format!("{} of '{}'", ["x", "y", "z"][k], toks[0])
            })?;
        }
        let missing = c.contains(&MISSING);
        set.push_at(
            toks[0],
            if missing {
                None
            } else {
                Some(Point3::new(c[0], c[1], c[2]))
            },
            place,
        );
    }
    if set.len() != declared {
        return Err(LandmarkReadError::CountMismatch {
            path: path.to_path_buf(),
            place: Place::Line(i1 + 1),
            what: "landmarks",
            declared,
            found: set.len(),
        });
    }
    set.positional = is_morpho_placeholder(&set);
    Ok(NamedLandmarkSet { name: None, set })
}

/// True when the names are exactly `Morpho::write.pts`'s `S0000, S0001, …`.
fn is_morpho_placeholder(set: &LandmarkSet) -> bool {
    !set.is_empty()
        && set
            .landmarks
            .iter()
            .enumerate()
            .all(|(k, l)| l.id == format!("S{k:04}"))
}

/// Formats one set as `.pts` (ids as names; missing as `9999 9999 9999`).
pub fn format(s: &NamedLandmarkSet) -> Result<String, WriteProblem> {
    let mut out = format!("Version 1.0\n{}\n", s.set.len());
    for l in &s.set.landmarks {
        if l.id.is_empty() || l.id.contains(char::is_whitespace) {
            return Err(WriteProblem::BadName {
                format: LandmarkFormat::Pts,
                name: l.id.clone(),
                reason: "names must be non-empty and without spaces",
            });
        }
        match l.position {
            Some(p) => {
                if [p.x, p.y, p.z].contains(&MISSING) {
                    return Err(WriteProblem::BadName {
                        format: LandmarkFormat::Pts,
                        name: l.id.clone(),
                        reason: "a coordinate equal to 9999 would read back as missing",
                    });
                }
                out += &format!("{} {} {} {}\n", l.id, num(p.x), num(p.y), num(p.z));
            }
            None => out += &format!("{} 9999 9999 9999\n", l.id),
        }
    }
    Ok(out)
}
