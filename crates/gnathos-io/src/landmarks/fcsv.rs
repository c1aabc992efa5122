//! 3D Slicer fiducial list (`.fcsv`), as Slicer 4.x and 5.x write it.
//!
//! Verified against Slicer's `vtkMRMLMarkupsFiducialStorageNode.cxx` (header lines, the
//! 14 named columns, its `CsvCodec` quoting), the Slicer developer guide's fcsv section, a
//! file written by Slicer 5.11 (`slicerio/data/F_1.fcsv`) and the Slicer forum thread on the
//! two extra fields Slicer ≥ 5.2 writes:
//!
//! ```text
//! # Markups fiducial file version = 5.11
//! # CoordinateSystem = LPS
//! # columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID
//! 1,-6.28,-51.06,-10.21,0,0,0,1,1,1,0,F_1-1,,vtkMRMLScalarVolumeNode1,2,0
//! ```
//!
//! **Reading.** Columns are mapped by the `# columns =` line (the 14 above when absent); the
//! landmark id is the `label` column (the `id` column when the label is empty). Fields are
//! split like Slicer's `CsvCodec`: a field starting with `"` is quoted, `""` inside it is a
//! quote. Slicer ≥ 5.2 writes two fields after the named ones although the header does not
//! name them: the first is the control point's position status as Slicer's enum number
//! (0 undefined, 1 preview, 2 defined, 3 missing); only 2 is a placed landmark. The
//! second (Slicer writes 0) is read and ignored. A `positionStatus` column named in the
//! header is used instead. `# CoordinateSystem` is `RAS`, `LPS`, or the old numeric codes
//! `0` (RAS) and `1` (LPS); absent means RAS (Slicer before 4.11 wrote RAS). Units are
//! always mm. Coordinates `nan`/empty/`NA` on all three axes are a missing landmark, whatever
//! the status. Each landmark keeps its line number as its place.
//!
//! **Writing** produces the Slicer 5 layout above: version `5.11`, the set's frame
//! (required), coordinates in mm, control point id `1..n`, the default orientation
//! `0,0,0,1`, `vis,sel,lock` = `1,1,0`, the landmark id as the label (quoted when it holds a
//! comma or a quote), then the status (2, or 3 for a missing landmark, whose coordinates are
//! written `nan`, which Slicer's number parser and R's `as.numeric` both read as NaN, so no
//! reader takes it for a point at the origin) and 0.

use std::path::Path;

use gnathos_mesh::{Frame, LandmarkSet, Units};

use super::{
    coordinate, is_na, num, LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place,
    WriteProblem,
};

/// The columns Slicer names in its header (4.x and 5.x alike).
pub const DEFAULT_COLUMNS: &str = "id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID";

/// The version written in the first header line.
pub const WRITTEN_VERSION: &str = "5.11";

/// Slicer's position status numbers (`vtkMRMLMarkupsNode`: PositionUndefined, PositionPreview,
/// PositionDefined, PositionMissing).
pub const STATUS_DEFINED: u8 = 2;
/// Slicer's number for a skipped point ("placement should not be attempted").
pub const STATUS_MISSING: u8 = 3;

/// Splits one row the way Slicer's `CsvCodec::ReadFromString` does.
fn split(row: &str) -> Vec<String> {
    #[derive(PartialEq)]
    enum State {
        Unquoted,
        Quoted,
        QuotedQuote,
    }
    let mut state = State::Unquoted;
    let mut fields = Vec::new();
    let mut cur = String::new();
    for c in row.chars() {
        match state {
            State::Unquoted => {
                if c == ',' {
                    fields.push(std::mem::take(&mut cur));
                } else if c == '"' && cur.is_empty() {
                    state = State::Quoted;
                } else {
                    cur.push(c);
                }
            }
            State::Quoted => {
                if c == '"' {
                    state = State::QuotedQuote;
                } else {
                    cur.push(c);
                }
            }
            State::QuotedQuote => {
                if c == ',' {
                    fields.push(std::mem::take(&mut cur));
                    state = State::Unquoted;
                } else if c == '"' {
                    cur.push('"');
                    state = State::Quoted;
                } else {
                    cur.push(c);
                    state = State::Unquoted;
                }
            }
        }
    }
    fields.push(cur);
    fields
}

/// Quotes a label for writing when Slicer's reader would otherwise split or unquote it.
fn quote(s: &str) -> String {
    if s.contains([',', '"']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

struct Columns {
    x: usize,
    y: usize,
    z: usize,
    label: Option<usize>,
    id: Option<usize>,
    status: Option<usize>,
    /// Where Slicer >= 5.2 puts the unnamed status field: after the 14 standard columns
    /// (only when the header is Slicer's own).
    unnamed_status: Option<usize>,
}

fn columns(names: &[String]) -> Option<Columns> {
    let col = |name: &str| {
        names
            .iter()
            .position(|c| c.trim().eq_ignore_ascii_case(name))
    };
    Some(Columns {
        x: col("x")?,
        y: col("y")?,
        z: col("z")?,
        label: col("label"),
        id: col("id"),
        status: col("positionStatus"),
        unnamed_status: (names.join(",") == DEFAULT_COLUMNS).then_some(names.len()),
    })
}

/// Parses an `.fcsv` file.
pub fn parse(text: &str, path: &Path) -> Result<NamedLandmarkSet, LandmarkReadError> {
    let mut frame = Frame::Ras;
    let mut names: Vec<String> = DEFAULT_COLUMNS.split(',').map(String::from).collect();
    let mut set = LandmarkSet::new();
    let mut saw_header = false;
    let mut cols: Option<Columns> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        let place = Place::Line(i + 1);
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            let c = c.trim();
            if c.to_ascii_lowercase()
                .starts_with("markups fiducial file version")
            {
                saw_header = true;
            } else if let Some((k, v)) = c.split_once('=') {
                match k.trim().to_ascii_lowercase().as_str() {
                    "coordinatesystem" => {
                        frame = match v.trim() {
                            "0" => Frame::Ras,
                            "1" => Frame::Lps,
                            other => other.parse().map_err(|_| {
                                LandmarkReadError::syntax(
                                    path,
                                    place.clone(),
                                    "CoordinateSystem RAS, LPS, 0 (RAS) or 1 (LPS)",
                                    v,
                                )
                            })?,
                        }
                    }
                    "columns" => {
                        names = v.split(',').map(|s| s.trim().to_string()).collect();
                        cols = None;
                    }
                    _ => {}
                }
            }
            continue;
        }
        if !saw_header {
            return Err(LandmarkReadError::syntax(
                path,
                place,
                "the header '# Markups fiducial file version = …' before any point (files without it are Slicer 3 lists, not read)",
                line,
            ));
        }
        if cols.is_none() {
            cols = Some(columns(&names).ok_or_else(|| {
                LandmarkReadError::syntax(
                    path,
                    place.clone(),
                    "a '# columns =' line naming x, y and z",
                    names.join(","),
                )
            })?);
        }
        let Some(c) = cols.as_ref() else { continue };
        let fields = split(line);
        let need = [c.x, c.y, c.z]
            .into_iter()
            .chain(c.label)
            .chain(c.id)
            .max()
            .unwrap_or(0)
            + 1;
        if fields.len() < need {
            return Err(LandmarkReadError::CountMismatch {
                path: path.to_path_buf(),
                place,
                what: "fields (from '# columns =')",
                declared: need,
                found: fields.len(),
            });
        }
        let field = |k: usize| fields[k].trim();
        let label = c.label.map(field).filter(|s| !s.is_empty());
        let id = label
            .or(c.id.map(field).filter(|s| !s.is_empty()))
            .ok_or_else(|| {
                LandmarkReadError::syntax(path, place.clone(), "a non-empty label or id", line)
            })?
            .to_string();
        // The status: a named column, else the unnamed field Slicer >= 5.2 writes right
        // after its 14 named ones.
        let status_col = c.status.or(c.unnamed_status);
        let defined = match status_col.and_then(|k| fields.get(k)).map(|s| s.trim()) {
            None | Some("") => true,
            Some(s) => match s.parse::<u8>() {
                Ok(STATUS_DEFINED) => true,
                Ok(0 | 1 | STATUS_MISSING) => false,
                _ => {
                    return Err(LandmarkReadError::syntax(
                        path,
                        place,
                        "a position status after the named columns: 0 (undefined), 1 (preview), 2 (defined) or 3 (missing), as Slicer 5 writes",
                        s,
                    ))
                }
            },
        };
        let cells = [field(c.x), field(c.y), field(c.z)];
        let na = cells.iter().filter(|t| is_na(t)).count();
        let pos = if na == 3 || !defined {
            None
        } else if na > 0 {
            return Err(LandmarkReadError::syntax(
                path,
                place,
                format!("all three coordinates of '{id}' present, or all missing"),
                cells.join(","),
            ));
        } else {
            let mut xyz = [0.0; 3];
            for k in 0..3 {
                xyz[k] = coordinate(path, &place, cells[k], || {
                    format!("{} of '{id}'", ["x", "y", "z"][k])
                })?;
            }
            Some(gnathos_mesh::nalgebra::Point3::new(xyz[0], xyz[1], xyz[2]))
        };
        set.push_at(id, pos, place);
    }
    if !saw_header {
        return Err(LandmarkReadError::syntax(
            path,
            Place::Line(1),
            "'# Markups fiducial file version = …'",
            text.lines().next().unwrap_or(""),
        ));
    }
    set.frame = Some(frame);
    set.units = Some(Units::Mm);
    Ok(NamedLandmarkSet { name: None, set })
}

/// Formats one set as `.fcsv` in the Slicer 5 layout (coordinates converted to mm).
pub fn format(s: &NamedLandmarkSet) -> Result<String, WriteProblem> {
    let frame = s.set.frame.ok_or(WriteProblem::FrameRequired {
        format: LandmarkFormat::Fcsv,
    })?;
    let scale = s.set.units.map_or(1.0, Units::to_mm);
    let mut out = format!(
        "# Markups fiducial file version = {WRITTEN_VERSION}\n# CoordinateSystem = {frame}\n# columns = {DEFAULT_COLUMNS}\n"
    );
    for (i, l) in s.set.landmarks.iter().enumerate() {
        if l.id.contains(['\n', '\r']) {
            return Err(WriteProblem::BadName {
                format: LandmarkFormat::Fcsv,
                name: l.id.clone(),
                reason: "labels cannot contain line breaks",
            });
        }
        let (x, y, z, status) = match l.position {
            Some(p) => (
                num(p.x * scale),
                num(p.y * scale),
                num(p.z * scale),
                STATUS_DEFINED,
            ),
            None => ("nan".into(), "nan".into(), "nan".into(), STATUS_MISSING),
        };
        out += &format!(
            "{},{x},{y},{z},0,0,0,1,1,1,0,{},,,{status},0\n",
            i + 1,
            quote(&l.id)
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::split;

    #[test]
    fn csvcodec_quoting() {
        assert_eq!(split("a,\"b,c\",d"), ["a", "b,c", "d"]);
        assert_eq!(split("\"say \"\"hi\"\"\",x"), ["say \"hi\"", "x"]);
        // A quote inside an unquoted field is a character (CsvCodec).
        assert_eq!(split("a\"b,c"), ["a\"b", "c"]);
        assert_eq!(split("1,2,,"), ["1", "2", "", ""]);
    }
}
