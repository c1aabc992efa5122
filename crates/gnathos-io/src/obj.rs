//! Wavefront OBJ (geometry only).
//!
//! Read: `v x y z [w]` or `v x y z r g b` (colours 0–1, kept when every vertex has them),
//! `f` with corners `i`, `i/t`, `i//n` or `i/t/n`, 1-based or negative (relative to the
//! vertices read so far), polygons fan-triangulated. `vn vt vp g o s usemtl mtllib l p`
//! and unknown keywords are ignored; `#` lines are comments (`# SPACE=RAS` is read).
//! A face may only refer to vertices defined before it. A UTF-8 byte-order mark at the start
//! is skipped (it would otherwise hide the first `v`); a line ending in `\\` continues on the
//! next line (the OBJ specification's line continuation), and errors name its first line.
//!
//! Write: `v` with shortest round-trip `f64` text (`{}`), colours as `r g b` in 0–1 when
//! present, `f a b c` 1-based.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;

use crate::error::{snippet, Location, ReadError, ReadErrorKind};
use crate::text::{check_index, parse_f64, parse_i64, Fan, Lines};
use crate::{
    finish, meta_tokens, one_line, Encoding, MeshFile, MeshFormat, ReadInfo, WriteOptions,
};

/// Reads an OBJ file.
pub fn read(bytes: &[u8], source: &Path) -> Result<MeshFile, ReadError> {
    let mut info = ReadInfo::new(Encoding::Ascii);
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut lines = Lines::new(bytes);
    let mut joined = String::new();
    let mut positions: Vec<Point3<f64>> = Vec::with_capacity((bytes.len() / 40).min(1 << 22));
    let mut colors: Vec<[u8; 3]> = Vec::new();
    let mut all_colored = true;
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut ignored: Vec<String> = Vec::new();
    while let Some(raw) = lines.next_str(source)? {
        let n = lines.line();
        let line: &str = match raw.trim_end().strip_suffix('\\') {
            Some(first) if !raw.trim_start().starts_with('#') => {
                joined.clear();
                joined.push_str(first);
                while let Some(next) = lines.next_str(source)? {
                    joined.push(' ');
                    match next.trim_end().strip_suffix('\\') {
                        Some(part) => joined.push_str(part),
                        None => {
                            joined.push_str(next);
                            break;
                        }
                    }
                }
                &joined
            }
            _ => raw,
        };
        let err = |kind| ReadError::new(source, Location::Line(n), kind);
        let t = line.trim_start();
        if let Some(c) = t.strip_prefix('#') {
            info.comment(c);
            continue;
        }
        let data = t.split('#').next().unwrap_or("");
        let mut words = data.split_ascii_whitespace();
        let Some(key) = words.next() else { continue };
        match key {
            "v" => {
                let mut vals = [0.0f64; 7];
                let mut k = 0;
                for w in words {
                    if k == 7 {
                        return Err(err(ReadErrorKind::Syntax {
                            found: snippet(w),
                            expected: "3, 4 or 6 numbers after 'v'".into(),
                        }));
                    }
                    vals[k] = parse_f64(w, "a vertex coordinate").map_err(err)?;
                    k += 1;
                }
                if !matches!(k, 3 | 4 | 6 | 7) {
                    return Err(err(ReadErrorKind::Syntax {
                        found: snippet(data.trim()),
                        expected: "'v x y z', 'v x y z w' or 'v x y z r g b'".into(),
                    }));
                }
                if !vals[..3].iter().all(|v| v.is_finite()) {
                    return Err(err(ReadErrorKind::NonFiniteCoordinate {
                        vertex: positions.len(),
                    }));
                }
                if positions.len() >= u32::MAX as usize {
                    return Err(err(ReadErrorKind::TooManyVertices {
                        count: positions.len() as u64 + 1,
                    }));
                }
                positions.push(Point3::new(vals[0], vals[1], vals[2]));
                if k >= 6 && all_colored {
                    let c = |v: f64| (v * 255.0).round().clamp(0.0, 255.0) as u8;
                    colors.push([c(vals[3]), c(vals[4]), c(vals[5])]);
                } else {
                    all_colored = false;
                }
            }
            "f" => {
                let count = positions.len();
                let mut fan = Fan::new();
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let i =
                        parse_i64(first, "a vertex index (1-based or negative)").map_err(err)?;
                    let zero_based = if i < 0 { count as i64 + i } else { i - 1 };
                    let valid = || {
                        if count == 0 {
                            "a vertex defined before the face".to_string()
                        } else {
                            format!("1..={count} or -{count}..=-1")
                        }
                    };
                    let v = check_index(zero_based, i, count, valid).map_err(err)?;
                    fan.push(v, &mut faces);
                }
                if fan.corners() < 3 {
                    return Err(err(ReadErrorKind::FaceTooSmall {
                        vertices: fan.corners(),
                    }));
                }
                if fan.corners() > 3 {
                    info.polygons_triangulated += 1;
                }
                info.raw_face_count += 1;
            }
            _ => {
                const KNOWN: [&str; 10] = [
                    "vn", "vt", "vp", "g", "o", "s", "usemtl", "mtllib", "l", "p",
                ];
                let k = if KNOWN.contains(&key) { key } else { "other" };
                if !ignored.iter().any(|x| x == k) {
                    ignored.push(k.to_string());
                }
            }
        }
    }
    info.skipped = ignored.iter().map(|k| format!("OBJ {k} lines")).collect();
    info.raw_vertex_count = positions.len();
    let colors = (all_colored && !positions.is_empty()).then_some(colors);
    let end = Location::Line(lines.line().max(1));
    finish(
        positions,
        faces,
        colors,
        Vec::new(),
        MeshFormat::Obj,
        info,
        source,
        end,
    )
}

/// Encodes OBJ text.
pub fn encode(mesh: &TriMesh, opts: &WriteOptions) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(mesh.vertex_count() * 60 + mesh.face_count() * 24);
    s.push_str("# generated by gnathos\n");
    for t in meta_tokens(mesh) {
        let _ = writeln!(s, "# {t}");
    }
    for c in &opts.comments {
        let _ = writeln!(s, "# {}", one_line(c));
    }
    let colors = if opts.omit_colors {
        None
    } else {
        mesh.colors()
    };
    for (i, p) in mesh.positions().iter().enumerate() {
        let _ = write!(s, "v {} {} {}", p.x, p.y, p.z);
        if let Some(c) = colors {
            let f = |b: u8| b as f64 / 255.0;
            let _ = write!(s, " {} {} {}", f(c[i][0]), f(c[i][1]), f(c[i][2]));
        }
        s.push('\n');
    }
    for f in mesh.faces() {
        let _ = writeln!(s, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s.into_bytes()
}
