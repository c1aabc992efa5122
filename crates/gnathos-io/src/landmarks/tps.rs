//! Rohlf's TPS format, 3D (`LM3=`).
//!
//! ```text
//! LM3=3
//! 1.0 2.0 3.0
//! 4.0 5.0 6.0
//! NA NA NA
//! ID=S1
//! SCALE=0.1
//! ```
//! Each specimen starts with `LM3=n` followed by `n` lines of `x y z`; `ID=` names it and
//! `SCALE=` multiplies its coordinates (applied on reading; the writer writes none). `IMAGE=`,
//! `COMMENT=`, `VARIABLES=` and other `KEY=value` lines are ignored. Landmarks carry no ids in
//! TPS: they are named `1`..`n` in file order. Missing coordinates are written `NA` and read
//! from `NA`/`NaN`; **negative coordinates are coordinates**, never read as missing.
//! `LM=` (2D) files are refused.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::LandmarkSet;

use super::{is_na, num, parse_f64, LandmarkReadError, NamedLandmarkSet, Place, WriteProblem};

struct Spec {
    line: usize,
    declared: usize,
    points: Vec<Option<[f64; 3]>>,
    id: Option<String>,
    scale: Option<f64>,
}

/// Parses a TPS file into one set per specimen.
pub fn parse(text: &str, path: &Path) -> Result<Vec<NamedLandmarkSet>, LandmarkReadError> {
    let mut specs: Vec<Spec> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        let place = Place::Line(i + 1);
        if line.is_empty() {
            continue;
        }
        if let Some((k, v)) = line.split_once('=') {
            let key = k.trim().to_ascii_uppercase();
            match key.as_str() {
                "LM3" => {
                    if let Some(s) = specs.last() {
                        if s.points.len() != s.declared {
                            return Err(LandmarkReadError::CountMismatch {
                                path: path.to_path_buf(),
                                place: Place::Line(s.line),
                                what: "landmarks",
                                declared: s.declared,
                                found: s.points.len(),
                            });
                        }
                    }
                    let n = v.trim().parse().map_err(|_| {
                        LandmarkReadError::syntax(path, place, "LM3=<number of landmarks>", line)
                    })?;
                    specs.push(Spec {
                        line: i + 1,
                        declared: n,
                        points: Vec::new(),
                        id: None,
                        scale: None,
                    });
                }
                "LM" => {
                    return Err(LandmarkReadError::syntax(
                        path,
                        place,
                        "LM3= (3D landmarks); LM= is 2D",
                        line,
                    ))
                }
                _ => {
                    let Some(s) = specs.last_mut() else {
                        return Err(LandmarkReadError::syntax(
                            path,
                            place,
                            "LM3=<n> before any other line",
                            line,
                        ));
                    };
                    match key.as_str() {
                        "ID" => s.id = Some(v.trim().to_string()),
                        "SCALE" => {
                            s.scale = Some(parse_f64(v).filter(|x| *x > 0.0).ok_or_else(|| {
                                LandmarkReadError::syntax(
                                    path,
                                    place,
                                    "SCALE=<positive number>",
                                    line,
                                )
                            })?)
                        }
                        _ => {}
                    }
                }
            }
            continue;
        }
        let Some(s) = specs.last_mut() else {
            return Err(LandmarkReadError::syntax(
                path,
                place,
                "LM3=<n> before the coordinates",
                line,
            ));
        };
        let toks: Vec<&str> = line.split_whitespace().collect();
        if toks.len() != 3 {
            return Err(LandmarkReadError::syntax(
                path,
                place,
                "three coordinates 'x y z'",
                line,
            ));
        }
        if s.points.len() >= s.declared {
            return Err(LandmarkReadError::CountMismatch {
                path: path.to_path_buf(),
                place: Place::Line(s.line),
                what: "landmarks",
                declared: s.declared,
                found: s.points.len() + 1,
            });
        }
        if toks.iter().all(|t| is_na(t)) {
            s.points.push(None);
            continue;
        }
        let mut c = [0.0; 3];
        for k in 0..3 {
            c[k] = parse_f64(toks[k]).ok_or_else(|| {
                LandmarkReadError::syntax(
                    path,
                    place.clone(),
                    format!(
                        "a number for {} (or NA NA NA for a missing landmark)",
                        ["x", "y", "z"][k]
                    ),
                    toks[k],
                )
            })?;
        }
        s.points.push(Some(c));
    }
    if specs.is_empty() {
        return Err(LandmarkReadError::Empty {
            path: path.to_path_buf(),
            hint: "no 'LM3=' line".into(),
        });
    }
    let mut out = Vec::new();
    for s in specs {
        if s.points.len() != s.declared {
            return Err(LandmarkReadError::CountMismatch {
                path: path.to_path_buf(),
                place: Place::Line(s.line),
                what: "landmarks",
                declared: s.declared,
                found: s.points.len(),
            });
        }
        let f = s.scale.unwrap_or(1.0);
        let mut set = LandmarkSet::new();
        for (k, p) in s.points.iter().enumerate() {
            set.push(
                (k + 1).to_string(),
                p.map(|c| Point3::new(c[0] * f, c[1] * f, c[2] * f)),
            );
        }
        out.push(NamedLandmarkSet { name: s.id, set });
    }
    Ok(out)
}

/// Formats sets as TPS (ids are not stored: order is what counts).
pub fn format(sets: &[NamedLandmarkSet]) -> Result<String, WriteProblem> {
    let mut out = String::new();
    for (k, s) in sets.iter().enumerate() {
        out += &format!("LM3={}\n", s.set.len());
        for l in &s.set.landmarks {
            match l.position {
                Some(p) => out += &format!("{} {} {}\n", num(p.x), num(p.y), num(p.z)),
                None => out += "NA NA NA\n",
            }
        }
        let id = s.name.clone().unwrap_or_else(|| (k + 1).to_string());
        out += &format!("ID={}\n", id.replace('\n', " "));
    }
    Ok(out)
}
