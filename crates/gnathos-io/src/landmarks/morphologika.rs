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
//! landmarks are named `1`..`n` and the sets are **positional**
//! ([`gnathos_mesh::LandmarkSet::positional`]). Specimen names come from `[names]`.
//!
//! The declared counts are checked before anything is allocated for them: individuals ×
//! landmarks is computed without overflow and must equal the number of coordinate rows
//! found, and the landmark count cannot exceed what the file's bytes can hold.

use std::path::Path;

use gnathos_mesh::{Frame, LandmarkSet, Units};

use super::{
    bounded_count, coordinates3, num, LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place,
    WriteProblem,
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
    let mut has_ids = false;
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
                    "gnathos-ids" => {
                        has_ids = true;
                        ids = Some(v.split_whitespace().map(String::from).collect())
                    }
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
    if n_ind == 0 || n_lm == 0 {
        return Err(LandmarkReadError::Empty {
            path: path.to_path_buf(),
            hint: format!("[individuals] is {n_ind} and [landmarks] is {n_lm}: nothing to read"),
        });
    }
    // Each landmark needs a row of at least "0 0 0" plus its line break: bound the count by
    // the file before allocating ids for it.
    let n_lm = bounded_count(
        path,
        Place::Line(bl.first().map_or(*ll, |b| b.0)),
        "landmarks",
        n_lm,
        text.len(),
        6,
    )?;
    let declared_rows = (n_ind as u128) * (n_lm as u128);
    if declared_rows != rows.len() as u128 {
        if declared_rows > usize::MAX as u128 || declared_rows > text.len() as u128 {
            return Err(LandmarkReadError::CountTooLarge {
                path: path.to_path_buf(),
                place: Place::Line(bi.first().map_or(*li, |b| b.0)),
                what: "coordinate rows (individuals × landmarks)",
                declared: declared_rows,
                bytes: text.len(),
                most: text.len() / 6,
            });
        }
        return Err(LandmarkReadError::CountMismatch {
            path: path.to_path_buf(),
            place: Place::Line(*lr),
            what: "coordinate rows (individuals × landmarks)",
            declared: declared_rows as usize,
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
    let positional = !has_ids;
    let mut out = Vec::new();
    for ind in 0..n_ind {
        let mut set = LandmarkSet::new();
        set.frame = frame;
        set.units = units;
        set.positional = positional;
        for (k, id) in ids.iter().enumerate() {
            let (l, row) = rows[ind * n_lm + k];
            let place = Place::Line(l);
            let toks: Vec<&str> = row.split_whitespace().collect();
            if toks.len() != 3 {
                return Err(LandmarkReadError::syntax(
                    path,
                    place,
                    "three coordinates 'x y z'",
                    row,
                ));
            }
            let p = coordinates3(path, &place, id, [toks[0], toks[1], toks[2]])?;
            set.push_at(id.clone(), p, place);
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
