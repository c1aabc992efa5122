//! 3D Slicer Markups JSON (`.mrk.json`, Slicer 4.11+ / 5).
//!
//! Verified against Slicer's own storage code (`vtkMRMLMarkupsJsonStorageNode.cxx`,
//! `ReadControlPoints` / `WriteControlPoints`), its schema
//! (`Resources/Schema/markups-schema-v1.0.3.json`) and `vtkMRMLMarkupsNode`'s position
//! statuses.
//!
//! **Reading.** Every markup of type `Fiducial` (Slicer's point list; `PointList` is also
//! accepted) — other markup types (lines, curves, planes, ROIs) are skipped. Per markup:
//! `coordinateSystem` (`LPS` or `RAS`; absent means LPS, as in Slicer), `coordinateUnits` (a
//! string, or a coded entry `["mm", "UCUM", "millimeter"]`; `mm` or `um`; absent means mm)
//! and `controlPoints` with `label` (the landmark id; `id` if the label is empty),
//! `position` and `positionStatus`:
//!
//! | `positionStatus` | meaning (Slicer) | gnathos |
//! |---|---|---|
//! | `defined` (or absent) | position is specified | the position |
//! | `preview` | being placed, tentative | missing |
//! | `undefined` | coordinate values must not be used | missing |
//! | `missing` | skipped: placement should not be attempted | missing |
//!
//! Slicer writes `"position": ""` for every point that is not `defined`; a `defined` point
//! with no position is read as missing (Slicer does the same, with a warning). Positions of
//! points that are not `defined` are never used, whatever they hold. R's jsonlite writes a
//! missing row of a matrix as `["NA", "NA", "NA"]`: that is missing too. Each landmark keeps
//! its JSON path (`$.markups[0].controlPoints[3]`) as its place.
//!
//! **Writing** follows `WriteControlPoints`: one `Fiducial` markup per set with the `@schema`
//! Slicer writes (markups schema v1.0.3), the set's frame (required), coordinates converted to
//! mm (the unit Slicer's scene uses; it refuses files in other units), control point `id`
//! 1..n, `label` = the landmark id, the default orientation as Slicer writes it — identity in
//! RAS, `[-1, 0, 0, 0, -1, 0, 0, 0, 1]` in LPS (the first two rows negated) — and, for a
//! missing landmark, `"position": ""` with `"positionStatus": "missing"`.

use std::path::Path;

use gnathos_mesh::{Frame, LandmarkSet, Units};
use serde_json::{json, Value};

use super::json::{at, point, syntax_error};
use super::{LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place, WriteProblem};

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

/// Reads `coordinateUnits`: a unit string or a coded entry `[code, scheme, meaning]`.
fn units(path: &Path, mp: &str, v: &Value) -> Result<Units, LandmarkReadError> {
    let code = match v {
        Value::String(s) => Some(s.as_str()),
        Value::Array(a) => a.first().and_then(Value::as_str),
        _ => None,
    };
    code.and_then(|s| s.parse::<Units>().ok()).ok_or_else(|| {
        at(
            path,
            &format!("{mp}.coordinateUnits"),
            "\"mm\" or \"um\" (Slicer's units; also \"cm\", \"m\"), or a coded entry [\"mm\", \"UCUM\", \"millimeter\"]",
            v,
        )
    })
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
            Some(v) => units(path, &mp, v)?,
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
                let defined = match cp.get("positionStatus") {
                    None | Some(Value::Null) => true,
                    Some(Value::String(s)) if STATUSES.contains(&s.as_str()) => s == "defined",
                    Some(v) => {
                        return Err(at(
                            path,
                            &format!("{cpp}.positionStatus"),
                            "\"defined\", \"preview\", \"undefined\" or \"missing\"",
                            v,
                        ))
                    }
                };
                let pos = match cp.get("position") {
                    None | Some(Value::Null) => None,
                    // Slicer writes an empty string for a point that is not defined.
                    Some(Value::String(s)) if s.trim().is_empty() => None,
                    Some(v) if defined => point(path, &format!("{cpp}.position"), v)?,
                    // Not defined: Slicer says the coordinates must not be used.
                    Some(_) => None,
                };
                set.push_at(id, if defined { pos } else { None }, Place::JsonPath(cpp));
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

/// The position statuses Slicer writes (`vtkMRMLMarkupsNode::GetPositionStatusAsString`).
pub const STATUSES: [&str; 4] = ["undefined", "preview", "defined", "missing"];

/// The default control point orientation as Slicer writes it in `frame`: identity in RAS;
/// in LPS the first two rows negated (`WriteControlPoints`).
pub fn default_orientation(frame: Frame) -> [f64; 9] {
    match frame {
        Frame::Ras => [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        Frame::Lps => [-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0],
    }
}

/// Formats sets as one Markups JSON document, one point list per set.
pub fn format(sets: &[NamedLandmarkSet]) -> Result<String, WriteProblem> {
    let mut markups = Vec::new();
    for s in sets {
        let frame = s.set.frame.ok_or(WriteProblem::FrameRequired {
            format: LandmarkFormat::SlicerMarkupsJson,
        })?;
        // Slicer's scene works in millimetres and refuses other units: convert.
        let scale = s.set.units.map_or(1.0, Units::to_mm);
        let orientation = default_orientation(frame);
        let cps: Vec<Value> = s
            .set
            .landmarks
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let (pos, status) = match l.position {
                    Some(p) => (json!([p.x * scale, p.y * scale, p.z * scale]), "defined"),
                    None => (json!(""), "missing"),
                };
                json!({
                    "id": (i + 1).to_string(),
                    "label": l.id,
                    "description": "",
                    "associatedNodeID": "",
                    "position": pos,
                    "orientation": orientation,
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
