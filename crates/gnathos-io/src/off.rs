//! Geomview OFF, with the `C` (colour), `N` (normal) and `ST` (texture) prefixes.
//!
//! Read: a keyword line (`OFF`, `COFF`, `NOFF`, `CNOFF`, `STOFF`, …; the counts may follow on
//! the same line, and a file without keyword whose first line is the counts is accepted),
//! `nv nf [ne]`, one vertex per line `x y z [nx ny nz] [r g b [a]] [s t]`, one face per
//! line `n i0 … i(n−1) [colour]`. `#` starts a comment anywhere (`# SPACE=RAS` is read).
//! Colours are integers 0–255, or floats 0–1 when written with a decimal point.
//! Polygons are fan-triangulated.
//!
//! Write: `OFF` (or `COFF` with `r g b 255` per vertex), shortest round-trip `f64` text.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;

use crate::error::{snippet, Location, ReadError, ReadErrorKind};
use crate::text::{check_index, parse_count, parse_f64, parse_i64, Fan, Lines};
use crate::{
    finish, meta_tokens, one_line, Encoding, MeshFile, MeshFormat, ReadInfo, WriteOptions,
};

struct OffLines<'a> {
    lines: Lines<'a>,
    source: &'a Path,
}

impl<'a> OffLines<'a> {
    /// The next line with data (comments stripped), split into words.
    fn next(&mut self, info: &mut ReadInfo) -> Result<Option<Vec<&'a str>>, ReadError> {
        while let Some(l) = self.lines.next_str(self.source)? {
            let (data, comment) = match l.split_once('#') {
                Some((d, c)) => (d, Some(c)),
                None => (l, None),
            };
            if let Some(c) = comment {
                info.comment(c);
            }
            let words: Vec<&str> = data.split_ascii_whitespace().collect();
            if !words.is_empty() {
                return Ok(Some(words));
            }
        }
        Ok(None)
    }

    fn err(&self, kind: ReadErrorKind) -> ReadError {
        ReadError::new(self.source, Location::Line(self.lines.line().max(1)), kind)
    }

    fn eof(&self, expected: String) -> ReadError {
        ReadError::new(
            self.source,
            Location::Line(self.lines.line() + 1),
            ReadErrorKind::UnexpectedEof { expected },
        )
    }
}

/// Reads an OFF file.
pub fn read(bytes: &[u8], source: &Path) -> Result<MeshFile, ReadError> {
    let mut info = ReadInfo::new(Encoding::Ascii);
    // A UTF-8 byte-order mark would hide the OFF keyword.
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut ls = OffLines {
        lines: Lines::new(bytes),
        source,
    };
    let Some(first) = ls.next(&mut info)? else {
        return Err(ReadError::new(
            source,
            Location::Line(1),
            ReadErrorKind::Empty,
        ));
    };
    let kw = first[0];
    let (flags, mut counts): (&str, Vec<&str>) = if let Some(prefix) = kw.strip_suffix("OFF") {
        (prefix, first[1..].to_vec())
    } else if kw.parse::<u64>().is_ok() {
        ("", first.clone())
    } else {
        return Err(ls.err(ReadErrorKind::BadHeader {
            found: snippet(kw),
            expected: "'OFF', 'COFF' or 'NOFF' (optionally with C, N, ST prefixes)".into(),
        }));
    };
    let (mut has_color, mut has_normal, mut has_tex) = (false, false, false);
    let mut rest = flags;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix("ST") {
            has_tex = true;
            rest = r;
        } else if let Some(r) = rest.strip_prefix('C') {
            has_color = true;
            rest = r;
        } else if let Some(r) = rest.strip_prefix('N') {
            has_normal = true;
            rest = r;
        } else {
            return Err(ls.err(ReadErrorKind::Unsupported {
                what: format!("OFF variant '{kw}'"),
                expected: "OFF with the C, N or ST prefixes (3D, no colour map, no 4OFF/nOFF)"
                    .into(),
            }));
        }
    }
    if counts.is_empty() {
        match ls.next(&mut info)? {
            Some(w) => counts = w,
            None => return Err(ls.eof("the counts line 'vertices faces edges'".into())),
        }
    }
    if counts.len() < 2 {
        return Err(ls.err(ReadErrorKind::Syntax {
            found: snippet(&counts.join(" ")),
            expected: "the counts line 'vertices faces [edges]'".into(),
        }));
    }
    let nv = parse_count(counts[0], "a vertex count").map_err(|k| ls.err(k))?;
    let nf = parse_count(counts[1], "a face count").map_err(|k| ls.err(k))?;
    // A vertex line is at least "0 0 0\n" (6 bytes), a face line "3 0 0 0\n" (8 bytes).
    let remaining = ls.lines.remaining() as u64;
    let need = nv.saturating_mul(6).saturating_add(nf.saturating_mul(8));
    if need > remaining {
        let (what, claimed, max_possible) = if nv.saturating_mul(6) > remaining {
            ("vertices", nv, remaining / 6)
        } else {
            ("faces", nf, (remaining - nv * 6) / 8)
        };
        return Err(ls.err(ReadErrorKind::CountExceedsFile {
            what: what.into(),
            claimed,
            max_possible,
        }));
    }
    if nv > u32::MAX as u64 {
        return Err(ls.err(ReadErrorKind::TooManyVertices { count: nv }));
    }
    let nv = nv as usize;
    let mut positions = Vec::with_capacity(nv);
    let mut colors: Vec<[u8; 3]> = Vec::new();
    let mut all_colored = has_color;
    for vi in 0..nv {
        let Some(w) = ls.next(&mut info)? else {
            return Err(ls.eof(format!("vertex {} of {nv}", vi + 1)));
        };
        if w.len() < 3 {
            return Err(ls.err(ReadErrorKind::Syntax {
                found: snippet(&w.join(" ")),
                expected: "a vertex line 'x y z'".into(),
            }));
        }
        let mut p = [0.0; 3];
        for (k, v) in p.iter_mut().enumerate() {
            *v = parse_f64(w[k], "a vertex coordinate").map_err(|e| ls.err(e))?;
        }
        if !p.iter().all(|v| v.is_finite()) {
            return Err(ls.err(ReadErrorKind::NonFiniteCoordinate { vertex: vi }));
        }
        positions.push(Point3::new(p[0], p[1], p[2]));
        if has_color {
            let mut c = &w[3..];
            if has_normal && c.len() >= 3 {
                c = &c[3..];
            }
            if has_tex && c.len() >= 2 {
                c = &c[..c.len() - 2];
            }
            if c.len() >= 3 && all_colored {
                let float = c[..3].iter().any(|t| t.contains(['.', 'e', 'E']));
                let mut rgb = [0u8; 3];
                for (k, slot) in rgb.iter_mut().enumerate() {
                    let v = parse_f64(c[k], "a colour component").map_err(|e| ls.err(e))?;
                    let v = if float { v * 255.0 } else { v };
                    *slot = v.round().clamp(0.0, 255.0) as u8;
                }
                colors.push(rgb);
            } else {
                all_colored = false;
            }
        }
    }
    let mut faces = Vec::with_capacity((nf as usize).min(ls.lines.remaining() / 8 + 1));
    for fi in 0..nf {
        let Some(w) = ls.next(&mut info)? else {
            return Err(ls.eof(format!("face {} of {nf}", fi + 1)));
        };
        let n = parse_count(w[0], "a face's vertex count").map_err(|k| ls.err(k))?;
        if n < 3 {
            return Err(ls.err(ReadErrorKind::FaceTooSmall { vertices: n }));
        }
        if (w.len() as u64 - 1) < n {
            return Err(ls.err(ReadErrorKind::Syntax {
                found: snippet(&w.join(" ")),
                expected: format!("{n} vertex indices after the count"),
            }));
        }
        let mut fan = Fan::new();
        for t in &w[1..=n as usize] {
            let i = parse_i64(t, "a vertex index").map_err(|k| ls.err(k))?;
            let v = check_index(i, i, nv, || format!("0..{nv}")).map_err(|k| ls.err(k))?;
            fan.push(v, &mut faces);
        }
        if n > 3 {
            info.polygons_triangulated += 1;
        }
    }
    info.raw_vertex_count = nv;
    info.raw_face_count = nf as usize;
    let colors = (has_color && all_colored).then_some(colors);
    let end = Location::Line(ls.lines.line().max(1));
    finish(
        positions,
        faces,
        colors,
        Vec::new(),
        MeshFormat::Off,
        info,
        source,
        end,
    )
}

/// Encodes OFF text (`COFF` when the mesh has colours and they are not omitted).
pub fn encode(mesh: &TriMesh, opts: &WriteOptions) -> Vec<u8> {
    use std::fmt::Write as _;
    let colors = if opts.omit_colors {
        None
    } else {
        mesh.colors()
    };
    let mut s = String::with_capacity(mesh.vertex_count() * 60 + mesh.face_count() * 24);
    s.push_str(if colors.is_some() { "COFF\n" } else { "OFF\n" });
    s.push_str("# generated by gnathos\n");
    for t in meta_tokens(mesh) {
        let _ = writeln!(s, "# {t}");
    }
    for c in &opts.comments {
        let _ = writeln!(s, "# {}", one_line(c));
    }
    let _ = writeln!(s, "{} {} 0", mesh.vertex_count(), mesh.face_count());
    for (i, p) in mesh.positions().iter().enumerate() {
        let _ = write!(s, "{} {} {}", p.x, p.y, p.z);
        if let Some(c) = colors {
            let _ = write!(s, " {} {} {} 255", c[i][0], c[i][1], c[i][2]);
        }
        s.push('\n');
    }
    for f in mesh.faces() {
        let _ = writeln!(s, "3 {} {} {}", f[0], f[1], f[2]);
    }
    s.into_bytes()
}
