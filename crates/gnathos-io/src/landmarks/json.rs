//! The gnathos landmark JSON (`docs/study-manifest.md`):
//!
//! ```json
//! { "format": "gnathos-landmarks", "version": 1, "frame": "RAS", "units": "mm",
//!   "name": "S1",
//!   "landmarks": [ { "id": "1", "position": [1.5, 60.2, -20.0] }, { "id": "4L", "position": null } ] }
//! ```
//! `frame`, `units` and `name` are optional; `position: null` is a missing landmark.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, Units};
use serde_json::{json, Map, Value};

use super::{LandmarkReadError, NamedLandmarkSet, Place, WriteProblem};

/// The value of the `format` key.
pub const FORMAT_TAG: &str = "gnathos-landmarks";

pub(crate) fn syntax_error(path: &Path, e: &serde_json::Error) -> LandmarkReadError {
    LandmarkReadError::syntax(
        path,
        Place::LineColumn(e.line(), e.column()),
        "valid JSON",
        e.to_string(),
    )
}

pub(crate) fn at(path: &Path, json_path: &str, expected: &str, found: &Value) -> LandmarkReadError {
    LandmarkReadError::syntax(
        path,
        Place::JsonPath(json_path.to_string()),
        expected,
        found.to_string(),
    )
}

/// Reads `[x, y, z]` of finite numbers within ±[`super::MAX_COORDINATE`]. Three
/// "not available" strings (`["NA", "NA", "NA"]`, as R's jsonlite writes a missing row) give
/// `None`; a partly missing point is refused.
pub(crate) fn point(
    path: &Path,
    json_path: &str,
    v: &Value,
) -> Result<Option<Point3<f64>>, LandmarkReadError> {
    let arr = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| at(path, json_path, "an array of 3 numbers [x, y, z]", v))?;
    let na = |x: &Value| match x {
        Value::Null => true,
        Value::String(s) => super::is_na(s),
        _ => false,
    };
    let missing = arr.iter().filter(|x| na(x)).count();
    if missing == 3 {
        return Ok(None);
    }
    let mut c = [0.0; 3];
    for (i, x) in arr.iter().enumerate() {
        let p = format!("{json_path}[{i}]");
        c[i] =
            match x.as_f64() {
                Some(f) if f.is_finite() && f.abs() <= super::MAX_COORDINATE => f,
                Some(f) if f.is_finite() => return Err(at(
                    path,
                    &p,
                    "a coordinate within ±1e9 (larger is no position on a mandible in any unit)",
                    x,
                )),
                _ if missing > 0 => return Err(at(
                    path,
                    json_path,
                    "three coordinates, or all three missing (a point cannot be partly missing)",
                    v,
                )),
                _ => return Err(at(path, &p, "a finite number", x)),
            };
    }
    Ok(Some(Point3::new(c[0], c[1], c[2])))
}

/// Parses a gnathos landmark JSON document.
pub fn parse(text: &str, path: &Path) -> Result<NamedLandmarkSet, LandmarkReadError> {
    let root: Value = serde_json::from_str(text).map_err(|e| syntax_error(path, &e))?;
    let obj = root
        .as_object()
        .ok_or_else(|| at(path, "$", "a JSON object", &root))?;
    match obj.get("format") {
        Some(Value::String(s)) if s == FORMAT_TAG => {}
        Some(v) => return Err(at(path, "$.format", "\"gnathos-landmarks\"", v)),
        None => {
            return Err(at(
                path,
                "$.format",
                "\"format\": \"gnathos-landmarks\"",
                &Value::Null,
            ))
        }
    }
    match obj.get("version") {
        Some(v) if v.as_u64() == Some(1) => {}
        Some(v) => return Err(at(path, "$.version", "version 1", v)),
        None => {}
    }
    let mut set = LandmarkSet::new();
    match obj.get("frame") {
        None | Some(Value::Null) => {}
        Some(v) => {
            let f = v
                .as_str()
                .and_then(|s| s.parse::<Frame>().ok())
                .ok_or_else(|| at(path, "$.frame", "\"LPS\" or \"RAS\"", v))?;
            set.frame = Some(f);
        }
    }
    match obj.get("units") {
        None | Some(Value::Null) => {}
        Some(v) => {
            let u = v
                .as_str()
                .and_then(|s| s.parse::<Units>().ok())
                .ok_or_else(|| at(path, "$.units", "\"mm\", \"cm\" or \"m\"", v))?;
            set.units = Some(u);
        }
    }
    let name = match obj.get("name") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(v) => return Err(at(path, "$.name", "a string", v)),
    };
    let lms = obj
        .get("landmarks")
        .ok_or_else(|| at(path, "$.landmarks", "a \"landmarks\" array", &Value::Null))?;
    let arr = lms
        .as_array()
        .ok_or_else(|| at(path, "$.landmarks", "an array", lms))?;
    for (i, l) in arr.iter().enumerate() {
        let p = format!("$.landmarks[{i}]");
        let o = l
            .as_object()
            .ok_or_else(|| at(path, &p, "an object {\"id\", \"position\"}", l))?;
        let id = match o.get("id") {
            Some(Value::String(s)) if !s.trim().is_empty() => s.clone(),
            Some(Value::Number(n)) => n.to_string(),
            Some(v) => return Err(at(path, &format!("{p}.id"), "a non-empty string", v)),
            None => return Err(at(path, &format!("{p}.id"), "an \"id\"", &Value::Null)),
        };
        let position = match o.get("position") {
            None => {
                return Err(at(
                    path,
                    &format!("{p}.position"),
                    "a \"position\" ([x, y, z] or null)",
                    &Value::Null,
                ))
            }
            Some(Value::Null) => None,
            Some(v) => point(path, &format!("{p}.position"), v)?,
        };
        set.push_at(id, position, Place::JsonPath(p));
    }
    Ok(NamedLandmarkSet { name, set })
}

/// Formats one set as gnathos landmark JSON.
pub fn format(s: &NamedLandmarkSet) -> Result<String, WriteProblem> {
    let mut root = Map::new();
    root.insert("format".into(), json!(FORMAT_TAG));
    root.insert("version".into(), json!(1));
    if let Some(n) = &s.name {
        root.insert("name".into(), json!(n));
    }
    if let Some(f) = s.set.frame {
        root.insert("frame".into(), json!(f.as_str()));
    }
    if let Some(u) = s.set.units {
        root.insert("units".into(), json!(u.as_str()));
    }
    let lms: Vec<Value> = s
        .set
        .landmarks
        .iter()
        .map(|l| {
            json!({
                "id": l.id,
                "position": l.position.map(|p| vec![p.x, p.y, p.z]),
            })
        })
        .collect();
    root.insert("landmarks".into(), Value::Array(lms));
    let mut out = serde_json::to_string_pretty(&Value::Object(root)).map_err(|_| {
        WriteProblem::NonFinite {
            id: String::from("?"),
        }
    })?;
    out.push('\n');
    Ok(out)
}
