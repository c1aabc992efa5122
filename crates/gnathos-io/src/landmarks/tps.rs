//! Rohlf's TPS format, 3D (`LM3=`), as tpsDig and R `geomorph::writeland.tps` write it.
//!
//! ```text
//! LM3=3
//! 1.0 2.0 3.0
//! 4.0 5.0 6.0
//! NA NA NA
//! ID=S1
//! SCALE=0.1
//! ```
//! Each specimen starts with `LM3=n` followed by `n` lines of `x y z`; `ID=` names it
//! (`IMAGE=` when there is no `ID=`, as `geomorph::readland.tps(specID = "imageID")` does) and
//! `SCALE=` multiplies its coordinates (applied on reading; the writer writes none).
//! `COMMENT=`, `VARIABLES=` and other `KEY=value` lines are ignored. `writeland.tps` writes
//! the coordinates with R's `write.table` (`NA` for a missing value) and a blank line between
//! specimens. Landmarks carry no ids in TPS: they are named `1`..`n` in file order and the
//! set is **positional** ([`LandmarkSet::positional`]). Missing coordinates are written `NA`
//! and read from `NA`/`NaN`; **negative coordinates are coordinates**, never read as missing
//! (geomorph's `negNA` option is not followed). `LM=` (2D) files are refused.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::LandmarkSet;

use super::{
    coordinates3, num, parse_f64, LandmarkReadError, NamedLandmarkSet, Place, WriteProblem,
};

struct Spec {
    line: usize,
    declared: usize,
    points: Vec<(Option<[f64; 3]>, usize)>,
    id: Option<String>,
    image: Option<String>,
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
                        image: None,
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
                        "IMAGE" => s.image = Some(v.trim().to_string()),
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
        let n = s.points.len() + 1;
        let p = coordinates3(path, &place, &n.to_string(), [toks[0], toks[1], toks[2]])?;
        s.points.push((p.map(|p| [p.x, p.y, p.z]), i + 1));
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
        set.positional = true;
        for (k, (p, line)) in s.points.iter().enumerate() {
            set.push_at(
                (k + 1).to_string(),
                p.map(|c| Point3::new(c[0] * f, c[1] * f, c[2] * f)),
                Place::Line(*line),
            );
        }
        let name =
            s.id.filter(|n| !n.is_empty())
                .or(s.image.filter(|n| !n.is_empty()));
        out.push(NamedLandmarkSet { name, set });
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
