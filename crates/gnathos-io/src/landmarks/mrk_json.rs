//! 3D Slicer Markups JSON (`.mrk.json`, Slicer 4.11+ / 5).
//!
//! Reads every markup of type `Fiducial` (Slicer's name for a point list; `PointList` is also
//! accepted) — other markup types (lines, curves, planes, ROIs) are skipped. Per markup:
//! `coordinateSystem` (`LPS` or `RAS`; Slicer writes `LPS` by default and assumes it when
//! absent), `coordinateUnits` (a string or an array whose first entry is the length unit;
//! absent means mm, Slicer's only unit), and `controlPoints` with `label` (the landmark id;
//! `id` if the label is empty), `position` and `positionStatus` — anything but `defined` is a
//! missing landmark (a point without `positionStatus` is defined if it has a position).
//!
//! Writing produces one `Fiducial` markup per set with the `@schema` of markups schema v1.0.3,
//! the set's frame (required), coordinates converted to mm (Slicer's unit); missing landmarks are written with
//! `positionStatus: "undefined"` and position `[0, 0, 0]`, as Slicer does for unplaced points.

use std::path::Path;

use gnathos_mesh::{Frame, LandmarkSet, Units};
use serde_json::{json, Value};

use super::json::{at, point, syntax_error};
use super::{LandmarkFormat, LandmarkReadError, NamedLandmarkSet, WriteProblem};

/// The schema URL written into `@schema`.
pub const SCHEMA: &str = "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#";

/// True when the text looks like Slicer markups (a top-level `markups` key or a markups `@schema`).
pub(crate) fn looks_like_markups(text: &str) -> bool {
    match serde_json::from_str::<Value>(text) {
        Ok(v) => v.get("markups").is_some(),
        Err(_) => text.contains("\"markups\"") || text.contains("markups-schema"),
    }
}

fn is_point_list(t: &str) -> bool {
    let t = t.to_ascii_lowercase().replace([' ', '_'], "");
    t == "fiducial" || t == "pointlist"
}

/// Parses a Markups JSON document.
pub fn parse(text: &str, path: &Path) -> Result<Vec<NamedLandmarkSet>, LandmarkReadError> {
    let root: Value = serde_json::from_str(text).map_err(|e| syntax_error(path, &e))?;
    let markups = root
        .get("markups")
        .ok_or_else(|| at(path, "$.markups", "a \"markups\" array", &Value::Null))?;
    let markups = markups
        .as_array()
        .ok_or_else(|| at(path, "$.markups", "an array", markups))?;
    let mut out = Vec::new();
    for (m, mk) in markups.iter().enumerate() {
        let mp = format!("$.markups[{m}]");
        let ty = mk.get("type").and_then(Value::as_str).ok_or_else(|| {
            at(
                path,
                &format!("{mp}.type"),
                "a markup type string",
                mk.get("type").unwrap_or(&Value::Null),
            )
        })?;
        if !is_point_list(ty) {
            continue;
        }
        let frame = match mk.get("coordinateSystem") {
            None | Some(Value::Null) => Frame::Lps,
            Some(v) => v
                .as_str()
                .and_then(|s| s.parse::<Frame>().ok())
                .ok_or_else(|| {
                    at(
                        path,
                        &format!("{mp}.coordinateSystem"),
                        "\"LPS\" or \"RAS\"",
                        v,
                    )
                })?,
        };
        let units = match mk.get("coordinateUnits") {
            None | Some(Value::Null) => Units::Mm,
            Some(v) => {
                let s = match v {
                    Value::String(s) => Some(s.as_str()),
                    Value::Array(a) => a.first().and_then(Value::as_str),
                    _ => None,
                };
                s.and_then(|s| s.parse::<Units>().ok()).ok_or_else(|| {
                    at(
                        path,
                        &format!("{mp}.coordinateUnits"),
                        "\"mm\", \"cm\" or \"m\" (or an array starting with one)",
                        v,
                    )
                })?
            }
        };
        let mut set = LandmarkSet::new();
        set.frame = Some(frame);
        set.units = Some(units);
        if let Some(cps) = mk.get("controlPoints") {
            let cps = cps
                .as_array()
                .ok_or_else(|| at(path, &format!("{mp}.controlPoints"), "an array", cps))?;
            for (i, cp) in cps.iter().enumerate() {
                let cpp = format!("{mp}.controlPoints[{i}]");
                if !cp.is_object() {
                    return Err(at(path, &cpp, "a control point object", cp));
                }
                let label = cp.get("label").and_then(Value::as_str).unwrap_or("").trim();
                let id = if label.is_empty() {
                    cp.get("id").and_then(Value::as_str).unwrap_or("").trim()
                } else {
                    label
                };
                if id.is_empty() {
                    return Err(at(
                        path,
                        &format!("{cpp}.label"),
                        "a non-empty label (the landmark id)",
                        cp.get("label").unwrap_or(&Value::Null),
                    ));
                }
                let status = match cp.get("positionStatus") {
                    None | Some(Value::Null) => None,
                    Some(Value::String(s)) => Some(s.as_str()),
                    Some(v) => {
                        return Err(at(
                            path,
                            &format!("{cpp}.positionStatus"),
                            "\"defined\", \"preview\" or \"undefined\"",
                            v,
                        ))
                    }
                };
                let pos = match cp.get("position") {
                    None | Some(Value::Null) => None,
                    Some(v) => Some(point(path, &format!("{cpp}.position"), v)?),
                };
                let defined = match status {
                    Some(s) => s == "defined",
                    None => pos.is_some(),
                };
                set.push(id, if defined { pos } else { None });
            }
        }
        let name = mk
            .get("name")
            .and_then(Value::as_str)
            .filter(|s| !s.is_empty())
            .map(String::from);
        out.push(NamedLandmarkSet { name, set });
    }
    if out.is_empty() {
        return Err(LandmarkReadError::Empty {
            path: path.to_path_buf(),
            hint: "no markup of type \"Fiducial\" (point list) in \"markups\"".into(),
        });
    }
    Ok(out)
}

/// Formats sets as one Markups JSON document, one point list per set.
pub fn format(sets: &[NamedLandmarkSet]) -> Result<String, WriteProblem> {
    let mut markups = Vec::new();
    for s in sets {
        let frame = s.set.frame.ok_or(WriteProblem::FrameRequired {
            format: LandmarkFormat::SlicerMarkupsJson,
        })?;
        // Slicer works in millimetres: convert declared cm / m.
        let scale = s.set.units.map_or(1.0, Units::to_mm);
        let cps: Vec<Value> = s
            .set
            .landmarks
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let (pos, status) = match l.position {
                    Some(p) => (vec![p.x * scale, p.y * scale, p.z * scale], "defined"),
                    None => (vec![0.0, 0.0, 0.0], "undefined"),
                };
                json!({
                    "id": (i + 1).to_string(),
                    "label": l.id,
                    "description": "",
                    "associatedNodeID": "",
                    "position": pos,
                    "orientation": [-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0],
                    "selected": true,
                    "locked": false,
                    "visibility": true,
                    "positionStatus": status,
                })
            })
            .collect();
        let mut mk = json!({
            "type": "Fiducial",
            "coordinateSystem": frame.as_str(),
            "coordinateUnits": "mm",
            "locked": false,
            "fixedNumberOfControlPoints": false,
            "labelFormat": "%N-%d",
            "lastUsedControlPointNumber": cps.len(),
            "controlPoints": cps,
            "measurements": [],
        });
        if let (Some(n), Some(o)) = (&s.name, mk.as_object_mut()) {
            o.insert("name".into(), json!(n));
        }
        markups.push(mk);
    }
    let root = json!({ "@schema": SCHEMA, "markups": markups });
    let mut out = serde_json::to_string_pretty(&root).map_err(|_| WriteProblem::NoSets)?;
    out.push('\n');
    Ok(out)
}
