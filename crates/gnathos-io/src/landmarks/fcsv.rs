//! 3D Slicer legacy fiducial list (`.fcsv`).
//!
//! ```text
//! # Markups fiducial file version = 4.11
//! # CoordinateSystem = LPS
//! # columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID
//! vtkMRMLMarkupsFiducialNode_1,-1.5,2,3,0,0,0,1,1,1,0,1,,
//! ```
//! Columns are mapped by the `# columns =` line (the 4.x default above when absent); the
//! landmark id is the `label` column (the `id` column when the label is empty).
//! `# CoordinateSystem` is `RAS`, `LPS`, or the old numeric codes `0` (RAS) and `1` (LPS);
//! absent means RAS (Slicer before 4.11 wrote RAS without saying so). Units are always mm.
//! Coordinates `nan` or empty mark a missing landmark (the writer writes `nan`).

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, Units};

use super::{
    abbreviate, is_na, num, parse_f64, LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place,
    WriteProblem,
};

const DEFAULT_COLUMNS: &str = "id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID";

/// Parses an `.fcsv` file.
pub fn parse(text: &str, path: &Path) -> Result<NamedLandmarkSet, LandmarkReadError> {
    let mut frame = Frame::Ras;
    let mut columns: Vec<String> = DEFAULT_COLUMNS.split(',').map(String::from).collect();
    let mut set = LandmarkSet::new();
    let mut saw_header = false;
    let col = |cols: &[String], name: &str| {
        cols.iter()
            .position(|c| c.trim().eq_ignore_ascii_case(name))
    };
    let mut idx = None;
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
                        columns = v.split(',').map(|s| s.trim().to_string()).collect();
                        idx = None;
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
                "the header '# Markups fiducial file version = …' before any point",
                line,
            ));
        }
        if idx.is_none() {
            let (Some(x), Some(y), Some(z)) =
                (col(&columns, "x"), col(&columns, "y"), col(&columns, "z"))
            else {
                return Err(LandmarkReadError::syntax(
                    path,
                    place,
                    "a '# columns =' line naming x, y and z",
                    columns.join(","),
                ));
            };
            idx = Some((x, y, z, col(&columns, "label"), col(&columns, "id")));
        }
        let Some((cx, cy, cz, cl, ci)) = idx else {
            continue;
        };
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let need = [cx, cy, cz]
            .into_iter()
            .chain(cl)
            .chain(ci)
            .max()
            .unwrap_or(0)
            + 1;
        if fields.len() < need {
            return Err(LandmarkReadError::CountMismatch {
                path: path.to_path_buf(),
                place,
                what: "columns (from '# columns =')",
                declared: need,
                found: fields.len(),
            });
        }
        let label = cl.map(|c| fields[c]).filter(|s| !s.is_empty());
        let id = label
            .or(ci.map(|c| fields[c]).filter(|s| !s.is_empty()))
            .ok_or_else(|| {
                LandmarkReadError::syntax(path, Place::Line(i + 1), "a non-empty label or id", line)
            })?;
        let cells = [fields[cx], fields[cy], fields[cz]];
        let pos = if cells.iter().all(|c| is_na(c)) {
            None
        } else {
            let mut c = [0.0; 3];
            for k in 0..3 {
                c[k] = parse_f64(cells[k]).ok_or_else(|| {
                    LandmarkReadError::syntax(
                        path,
                        Place::Line(i + 1),
                        format!("a number for {} of '{id}'", ["x", "y", "z"][k]),
                        abbreviate(cells[k]),
                    )
                })?;
            }
            Some(Point3::new(c[0], c[1], c[2]))
        };
        set.push(id, pos);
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

/// Formats one set as `.fcsv` (version 4.11 layout; coordinates converted to mm).
pub fn format(s: &NamedLandmarkSet) -> Result<String, WriteProblem> {
    let frame = s.set.frame.ok_or(WriteProblem::FrameRequired {
        format: LandmarkFormat::Fcsv,
    })?;
    let scale = s.set.units.map_or(1.0, Units::to_mm);
    let mut out = format!("# Markups fiducial file version = 4.11\n# CoordinateSystem = {frame}\n# columns = {DEFAULT_COLUMNS}\n");
    for (i, l) in s.set.landmarks.iter().enumerate() {
        if l.id.contains([',', '\n']) {
            return Err(WriteProblem::BadName {
                format: LandmarkFormat::Fcsv,
                name: l.id.clone(),
                reason: "labels cannot contain commas or newlines",
            });
        }
        let (x, y, z) = match l.position {
            Some(p) => (num(p.x * scale), num(p.y * scale), num(p.z * scale)),
            None => ("nan".into(), "nan".into(), "nan".into()),
        };
        out += &format!(
            "vtkMRMLMarkupsFiducialNode_{i},{x},{y},{z},0,0,0,1,1,1,0,{},,\n",
            l.id
        );
    }
    Ok(out)
}
