//! Landmark CSV, long and wide.
//!
//! **Long**: a header naming the columns `id`, `x`, `y`, `z` (any order, case-insensitive,
//! `label` accepted for `id`), optionally `specimen`: one landmark per row; rows are grouped into
//! one set per specimen (in order of first appearance).
//!
//! **Wide**: a header `specimen,<id>_X,<id>_Y,<id>_Z,…` (the first column not ending in
//! `_X/_Y/_Z` names the specimen): one specimen per row; reading returns one set per row.
//! `<id>.X` columns are accepted too: that is what R `geomorph::two.d.array` names the columns
//! of a p × k × n landmark array (`paste(landmark, c("X","Y","Z"), sep = ".")`), so
//! `write.csv(two.d.array(A))` reads as one set per specimen.
//!
//! Sets whose ids are exactly `1, 2, …, n` in order (a numbered array, a TPS file converted to
//! CSV) are **positional** ([`gnathos_mesh::LandmarkSet::positional`]). Each landmark keeps
//! its line (long) or line and column of its `X` cell (wide) as its place.
//!
//! Both: lines starting with `#` are comments; `# frame = RAS|LPS` and `# units = mm|cm|m`
//! declare frame and units for the whole file. Empty cells, `NA` and `NaN` are missing
//! coordinates (all three of a landmark must be missing, or none). Fields may be quoted with `"`.

use std::collections::BTreeMap;
use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, Units};

use super::{
    coordinates3, num, LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place, WriteProblem,
};

/// Splits one CSV record (RFC 4180 quoting, no embedded newlines).
fn split(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out.into_iter().map(|s| s.trim().to_string()).collect()
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) || s.trim() != s {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

struct Meta {
    frame: Option<Frame>,
    units: Option<Units>,
}

/// A data row: 1-based line and fields.
type Row = (usize, Vec<String>);

/// Data rows; metadata from comments.
fn records(text: &str, path: &Path) -> Result<(Meta, Vec<Row>), LandmarkReadError> {
    let mut meta = Meta {
        frame: None,
        units: None,
    };
    let mut rows = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            if let Some((k, v)) = c.split_once(['=', ':']) {
                match k.trim().to_ascii_lowercase().as_str() {
                    "frame" | "coordinatesystem" => {
                        meta.frame = Some(v.trim().parse().map_err(|_| {
                            LandmarkReadError::syntax(
                                path,
                                Place::Line(i + 1),
                                "frame LPS or RAS",
                                v,
                            )
                        })?)
                    }
                    "units" => {
                        meta.units = Some(v.trim().parse().map_err(|_| {
                            LandmarkReadError::syntax(
                                path,
                                Place::Line(i + 1),
                                "units mm, cm or m",
                                v,
                            )
                        })?)
                    }
                    _ => {}
                }
            }
            continue;
        }
        rows.push((i + 1, split(line)));
    }
    Ok((meta, rows))
}

fn axis_suffix(col: &str) -> Option<(String, usize)> {
    let (base, axis) = col.rsplit_once(['_', '.'])?;
    let a = match axis {
        "X" | "x" => 0,
        "Y" | "y" => 1,
        "Z" | "z" => 2,
        _ => return None,
    };
    if base.is_empty() {
        None
    } else {
        Some((base.to_string(), a))
    }
}

/// True when the first non-comment line is a wide header (some column ends in `_X`).
pub(crate) fn looks_wide(text: &str) -> bool {
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|h| {
            split(h)
                .iter()
                .any(|c| matches!(axis_suffix(c), Some((_, 0))))
        })
        .unwrap_or(false)
}

fn coords(
    path: &Path,
    place: &Place,
    id: &str,
    cells: [&str; 3],
) -> Result<Option<Point3<f64>>, LandmarkReadError> {
    coordinates3(path, place, id, cells)
}

/// True when the ids are exactly `1..n` in order.
fn numbered(set: &LandmarkSet) -> bool {
    !set.is_empty()
        && set
            .landmarks
            .iter()
            .enumerate()
            .all(|(k, l)| l.id == (k + 1).to_string())
}

/// Parses long or wide CSV (wide when the header has `_X` columns).
pub fn parse(text: &str, path: &Path) -> Result<Vec<NamedLandmarkSet>, LandmarkReadError> {
    let (meta, rows) = records(text, path)?;
    let Some((hline, header)) = rows.first() else {
        return Err(LandmarkReadError::Empty {
            path: path.to_path_buf(),
            hint: "expected a header line such as 'id,x,y,z'".into(),
        });
    };
    let new_set = || {
        let mut s = LandmarkSet::new();
        s.frame = meta.frame;
        s.units = meta.units;
        s
    };
    let mut out = Vec::new();
    if header
        .iter()
        .any(|c| matches!(axis_suffix(c), Some((_, 0))))
    {
        // Wide.
        let mut ids: Vec<String> = Vec::new();
        let mut cols: BTreeMap<String, [Option<usize>; 3]> = BTreeMap::new();
        let mut name_col = None;
        for (j, c) in header.iter().enumerate() {
            match axis_suffix(c) {
                Some((base, a)) => {
                    if !cols.contains_key(&base) {
                        ids.push(base.clone());
                    }
                    let e = cols.entry(base.clone()).or_insert([None; 3]);
                    if e[a].is_some() {
                        return Err(LandmarkReadError::syntax(
                            path,
                            Place::Line(*hline),
                            format!("each of {base}_X, {base}_Y, {base}_Z once"),
                            c,
                        ));
                    }
                    e[a] = Some(j);
                }
                None if name_col.is_none() => name_col = Some(j),
                None => {}
            }
        }
        let mut idx = Vec::new();
        for id in &ids {
            let e = cols[id];
            match e {
                [Some(x), Some(y), Some(z)] => idx.push((id.clone(), [x, y, z])),
                _ => {
                    return Err(LandmarkReadError::syntax(
                        path,
                        Place::Line(*hline),
                        format!("columns {id}_X, {id}_Y and {id}_Z"),
                        header.join(","),
                    ))
                }
            }
        }
        for (line, row) in &rows[1..] {
            if row.len() != header.len() {
                return Err(LandmarkReadError::CountMismatch {
                    path: path.to_path_buf(),
                    place: Place::Line(*line),
                    what: "columns (from the header)",
                    declared: header.len(),
                    found: row.len(),
                });
            }
            let mut set = new_set();
            for (id, [x, y, z]) in &idx {
                let place = Place::LineColumn(*line, x + 1);
                let p = coords(path, &place, id, [&row[*x], &row[*y], &row[*z]])?;
                set.push_at(id.clone(), p, place);
            }
            set.positional = numbered(&set);
            let name = name_col.map(|j| row[j].clone()).filter(|s| !s.is_empty());
            out.push(NamedLandmarkSet { name, set });
        }
    } else {
        let find = |names: &[&str]| {
            header
                .iter()
                .position(|c| names.contains(&c.to_ascii_lowercase().as_str()))
        };
        let (Some(ci), Some(cx), Some(cy), Some(cz)) = (
            find(&["id", "label", "landmark"]),
            find(&["x"]),
            find(&["y"]),
            find(&["z"]),
        ) else {
            return Err(LandmarkReadError::syntax(
                path,
                Place::Line(*hline),
                "a header with columns id,x,y,z (long) or specimen,<id>_X,<id>_Y,<id>_Z (wide)",
                header.join(","),
            ));
        };
        let cs = find(&["specimen", "individual"]);
        let mut order: Vec<Option<String>> = Vec::new();
        let mut sets: Vec<LandmarkSet> = Vec::new();
        for (line, row) in &rows[1..] {
            if row.len() != header.len() {
                return Err(LandmarkReadError::CountMismatch {
                    path: path.to_path_buf(),
                    place: Place::Line(*line),
                    what: "columns (from the header)",
                    declared: header.len(),
                    found: row.len(),
                });
            }
            let id = &row[ci];
            if id.is_empty() {
                return Err(LandmarkReadError::syntax(
                    path,
                    Place::Line(*line),
                    "a landmark id",
                    "",
                ));
            }
            let place = Place::Line(*line);
            let p = coords(path, &place, id, [&row[cx], &row[cy], &row[cz]])?;
            let spec = cs.map(|j| row[j].clone()).filter(|s| !s.is_empty());
            let k = match order.iter().position(|o| *o == spec) {
                Some(k) => k,
                None => {
                    order.push(spec);
                    sets.push(new_set());
                    sets.len() - 1
                }
            };
            sets[k].push_at(id.clone(), p, place);
        }
        for s in &mut sets {
            s.positional = numbered(s);
        }
        if sets.is_empty() {
            return Err(LandmarkReadError::Empty {
                path: path.to_path_buf(),
                hint: "the header is not followed by any landmark row".into(),
            });
        }
        out = order
            .into_iter()
            .zip(sets)
            .map(|(name, set)| NamedLandmarkSet { name, set })
            .collect();
    }
    Ok(out)
}

fn meta_lines(sets: &[NamedLandmarkSet], format: LandmarkFormat) -> Result<String, WriteProblem> {
    let first = &sets[0].set;
    if sets
        .iter()
        .any(|s| s.set.frame != first.frame || s.set.units != first.units)
    {
        return Err(WriteProblem::MixedFrameOrUnits { format });
    }
    let mut s = String::new();
    if let Some(f) = first.frame {
        s += &format!("# frame = {f}\n");
    }
    if let Some(u) = first.units {
        s += &format!("# units = {u}\n");
    }
    Ok(s)
}

fn cell(p: Option<f64>) -> String {
    p.map(num).unwrap_or_default()
}

/// Formats sets as long CSV (`specimen,id,x,y,z` when there are several sets or a named set).
pub fn format_long(sets: &[NamedLandmarkSet]) -> Result<String, WriteProblem> {
    let mut s = meta_lines(sets, LandmarkFormat::CsvLong)?;
    let with_spec = sets.len() > 1 || sets[0].name.is_some();
    if sets.len() > 1 && sets.iter().any(|s| s.name.is_none()) {
        return Err(WriteProblem::BadName {
            format: LandmarkFormat::CsvLong,
            name: String::new(),
            reason: "several sets in one long CSV need a name each (the specimen column)",
        });
    }
    s += if with_spec {
        "specimen,id,x,y,z\n"
    } else {
        "id,x,y,z\n"
    };
    for set in sets {
        for l in &set.set.landmarks {
            if with_spec {
                s += &quote(set.name.as_deref().unwrap_or(""));
                s.push(',');
            }
            s += &format!(
                "{},{},{},{}\n",
                quote(&l.id),
                cell(l.position.map(|p| p.x)),
                cell(l.position.map(|p| p.y)),
                cell(l.position.map(|p| p.z))
            );
        }
    }
    Ok(s)
}

/// Formats sets as wide CSV: the union of ids (in first-seen order) as columns, one row per set.
pub fn format_wide(sets: &[NamedLandmarkSet]) -> Result<String, WriteProblem> {
    let mut s = meta_lines(sets, LandmarkFormat::CsvWide)?;
    let mut ids: Vec<&str> = Vec::new();
    for set in sets {
        for l in &set.set.landmarks {
            if !ids.contains(&l.id.as_str()) {
                ids.push(&l.id);
            }
        }
    }
    if let Some(d) = sets
        .iter()
        .find_map(|s| s.set.duplicate_ids().into_iter().next())
    {
        return Err(WriteProblem::BadName {
            format: LandmarkFormat::CsvWide,
            name: d,
            reason: "a wide CSV row cannot hold the same id twice",
        });
    }
    s += "specimen";
    for id in &ids {
        s += &format!(",{0}_X,{0}_Y,{0}_Z", quote(id));
    }
    s.push('\n');
    for (k, set) in sets.iter().enumerate() {
        s += &quote(&set.name.clone().unwrap_or_else(|| format!("{}", k + 1)));
        for id in &ids {
            let p = set.set.position(id);
            s += &format!(
                ",{},{},{}",
                cell(p.map(|p| p.x)),
                cell(p.map(|p| p.y)),
                cell(p.map(|p| p.z))
            );
        }
        s.push('\n');
    }
    Ok(s)
}
