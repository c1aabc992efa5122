//! Morphologika text files (O'Higgins & Jones).
//!
//! ```text
//! 'gnathos-ids = 1 2 4L
//! 'frame = RAS
//! 'units = mm
//! [individuals]
//! 2
//! [landmarks]
//! 3
//! [dimensions]
//! 3
//! [names]
//! S1
//! S2
//! [rawpoints]
//! '#1
//! 1.0 2.0 3.0
//! …
//! ```
//! Sections are `[name]` lines (case-insensitive); lines starting with `'` are comments (the
//! `'#1` specimen labels of `[rawpoints]` included). `[rawpoints]` holds individuals × landmarks
//! rows of `dimensions` numbers (3 required). Other sections (`[groups]`, `[labels]`,
//! `[wireframe]`, …) are ignored. Morphologika has no landmark ids, frame, units or missing
//! marker; gnathos writes them as comments that other programs ignore — `'gnathos-ids = …`,
//! `'frame = …`, `'units = …` — and `NA NA NA` for a missing landmark. Without the ids comment,
//! landmarks are named `1`..`n`.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, Units};

use super::{
    is_na, num, parse_f64, LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place, WriteProblem,
};

/// A `[section]`: lower-case name, 1-based header line, body lines (line, text).
type Section<'a> = (String, usize, Vec<(usize, &'a str)>);

fn count(
    path: &Path,
    sec: &str,
    body: &[(usize, &str)],
    line: usize,
) -> Result<usize, LandmarkReadError> {
    let Some((l, t)) = body.first() else {
        return Err(LandmarkReadError::syntax(
            path,
            Place::Line(line),
            format!("a number after [{sec}]"),
            "",
        ));
    };
    t.trim().parse().map_err(|_| {
        LandmarkReadError::syntax(
            path,
            Place::Line(*l),
            format!("the number of {sec} (a whole number)"),
            t,
        )
    })
}

/// Parses a Morphologika file.
pub fn parse(text: &str, path: &Path) -> Result<Vec<NamedLandmarkSet>, LandmarkReadError> {
    let mut ids: Option<Vec<String>> = None;
    let mut frame: Option<Frame> = None;
    let mut units: Option<Units> = None;
    let mut sections: Vec<Section> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('\'') {
            if let Some((k, v)) = c.split_once('=') {
                let place = Place::Line(i + 1);
                match k.trim().to_ascii_lowercase().as_str() {
                    "gnathos-ids" => ids = Some(v.split_whitespace().map(String::from).collect()),
                    "frame" => {
                        frame = Some(v.trim().parse().map_err(|_| {
                            LandmarkReadError::syntax(path, place, "frame LPS or RAS", v)
                        })?)
                    }
                    "units" => {
                        units = Some(v.trim().parse().map_err(|_| {
                            LandmarkReadError::syntax(path, place, "units mm, cm or m", v)
                        })?)
                    }
                    _ => {}
                }
            }
            continue;
        }
        if line.starts_with('[') && line.ends_with(']') {
            sections.push((
                line[1..line.len() - 1].trim().to_ascii_lowercase(),
                i + 1,
                Vec::new(),
            ));
            continue;
        }
        match sections.last_mut() {
            Some(s) => s.2.push((i + 1, line)),
            None => {
                return Err(LandmarkReadError::syntax(
                    path,
                    Place::Line(i + 1),
                    "a section header such as [individuals]",
                    line,
                ))
            }
        }
    }
    let get = |name: &str| sections.iter().find(|s| s.0 == name);
    let need = |name: &str| {
        get(name).ok_or_else(|| {
            LandmarkReadError::syntax(
                path,
                Place::EndOfFile,
                format!("a [{name}] section"),
                "none",
            )
        })
    };
    let (_, li, bi) = need("individuals")?;
    let n_ind = count(path, "individuals", bi, *li)?;
    let (_, ll, bl) = need("landmarks")?;
    let n_lm = count(path, "landmarks", bl, *ll)?;
    if let Some((_, ld, bd)) = get("dimensions") {
        let d = count(path, "dimensions", bd, *ld)?;
        if d != 3 {
            return Err(LandmarkReadError::syntax(
                path,
                Place::Line(bd.first().map_or(*ld, |b| b.0)),
                "[dimensions] 3",
                d.to_string(),
            ));
        }
    }
    let names: Vec<String> = get("names")
        .map(|s| s.2.iter().map(|(_, t)| t.to_string()).collect())
        .unwrap_or_default();
    let (_, lr, rows) = need("rawpoints")?;
    if rows.len() != n_ind * n_lm {
        return Err(LandmarkReadError::CountMismatch {
            path: path.to_path_buf(),
            place: Place::Line(*lr),
            what: "coordinate rows (individuals × landmarks)",
            declared: n_ind * n_lm,
            found: rows.len(),
        });
    }
    let ids = match ids {
        Some(v) if v.len() == n_lm => v,
        Some(v) => {
            return Err(LandmarkReadError::CountMismatch {
                path: path.to_path_buf(),
                place: Place::Line(1),
                what: "ids in 'gnathos-ids (from [landmarks])",
                declared: n_lm,
                found: v.len(),
            })
        }
        None => (1..=n_lm).map(|k| k.to_string()).collect(),
    };
    let mut out = Vec::new();
    for ind in 0..n_ind {
        let mut set = LandmarkSet::new();
        set.frame = frame;
        set.units = units;
        for (k, id) in ids.iter().enumerate() {
            let (l, row) = rows[ind * n_lm + k];
            let toks: Vec<&str> = row.split_whitespace().collect();
            if toks.len() != 3 {
                return Err(LandmarkReadError::syntax(
                    path,
                    Place::Line(l),
                    "three coordinates 'x y z'",
                    row,
                ));
            }
            if toks.iter().all(|t| is_na(t)) {
                set.push(id.clone(), None);
                continue;
            }
            let mut c = [0.0; 3];
            for a in 0..3 {
                c[a] = parse_f64(toks[a]).ok_or_else(|| {
                    LandmarkReadError::syntax(path, Place::Line(l), "a number", toks[a])
                })?;
            }
            set.push(id.clone(), Some(Point3::new(c[0], c[1], c[2])));
        }
        out.push(NamedLandmarkSet {
            name: names.get(ind).cloned(),
            set,
        });
    }
    Ok(out)
}

/// Formats sets as Morphologika; every set must have the same ids in the same order.
pub fn format(sets: &[NamedLandmarkSet]) -> Result<String, WriteProblem> {
    let f = LandmarkFormat::Morphologika;
    let first = &sets[0].set;
    for (k, s) in sets.iter().enumerate() {
        if s.set.landmarks.len() != first.landmarks.len()
            || s.set
                .landmarks
                .iter()
                .zip(&first.landmarks)
                .any(|(a, b)| a.id != b.id)
        {
            return Err(WriteProblem::DifferentIds { format: f, set: k });
        }
        if s.set.frame != first.frame || s.set.units != first.units {
            return Err(WriteProblem::MixedFrameOrUnits { format: f });
        }
    }
    let mut out = String::from("'gnathos-ids =");
    for l in &first.landmarks {
        if l.id.is_empty() || l.id.contains(char::is_whitespace) {
            return Err(WriteProblem::BadName {
                format: f,
                name: l.id.clone(),
                reason: "ids must be non-empty and without spaces",
            });
        }
        out += &format!(" {}", l.id);
    }
    out.push('\n');
    if let Some(fr) = first.frame {
        out += &format!("'frame = {fr}\n");
    }
    if let Some(u) = first.units {
        out += &format!("'units = {u}\n");
    }
    out += &format!(
        "[individuals]\n{}\n[landmarks]\n{}\n[dimensions]\n3\n[names]\n",
        sets.len(),
        first.len()
    );
    for (k, s) in sets.iter().enumerate() {
        let n = s
            .name
            .clone()
            .unwrap_or_else(|| format!("specimen{}", k + 1));
        out += &format!("{}\n", n.replace('\n', " "));
    }
    out += "[rawpoints]\n";
    for (k, s) in sets.iter().enumerate() {
        out += &format!("'#{}\n", k + 1);
        for l in &s.set.landmarks {
            match l.position {
                Some(p) => out += &format!("{} {} {}\n", num(p.x), num(p.y), num(p.z)),
                None => out += "NA NA NA\n",
            }
        }
    }
    Ok(out)
}
