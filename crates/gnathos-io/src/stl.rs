//! STL, ASCII and binary.
//!
//! Binary: an 80-byte header, a little-endian `u32` triangle count, then 50 bytes per
//! triangle (normal, three corners as `f32`, a `u16` attribute). ASCII: `solid name`,
//! `facet normal … outer loop vertex x y z ×3 endloop endfacet`, `endsolid`.
//!
//! Detection: a file whose length is exactly `84 + 50·n` for the count `n` at byte 80 is
//! binary even when its header begins with `solid` (many exporters do that); otherwise a
//! file beginning with `solid` whose first bytes are all text and mention `facet` or
//! `endsolid` is ASCII, and anything else is binary (and then usually fails with a precise
//! count error). Normals are ignored (recomputed from the winding).
//!
//! STL stores every corner separately; exactly coincident corners are welded (same result
//! as `TriMesh::weld_vertices(0.0)`: first occurrence wins, −0.0 equals +0.0) so topology
//! is right. ASCII coordinates are parsed as `f32`, STL's number type, so ASCII and binary
//! copies of one model read identically. `SPACE=` and `UNITS=` tokens in the binary header
//! or the `solid` line are read.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;

use crate::error::{Location, ReadError, ReadErrorKind, WriteError};
use crate::text::{parse_f32, Tokens};
use crate::{
    finish, meta_tokens, one_line, Encoding, MeshFile, MeshFormat, ReadInfo, WriteOptions,
};

/// True when the bytes should be parsed as binary STL.
pub fn looks_binary(bytes: &[u8]) -> bool {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        if 84 + 50 * n == bytes.len() as u64 {
            return true;
        }
    }
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    let body = &bytes[start..];
    if body.len() < 5 || !body[..5].eq_ignore_ascii_case(b"solid") {
        return true;
    }
    let head = &bytes[..bytes.len().min(1024)];
    let textual = head
        .iter()
        .all(|&b| b.is_ascii_graphic() || b.is_ascii_whitespace() || b >= 0x80);
    let has_word = |w: &[u8]| head.windows(w.len()).any(|x| x.eq_ignore_ascii_case(w));
    !(textual && (has_word(b"facet") || has_word(b"endsolid") || bytes.len() < 84))
}

/// Reads an STL file (ASCII or binary, auto-detected).
pub fn read(bytes: &[u8], source: &Path) -> Result<MeshFile, ReadError> {
    if bytes.is_empty() {
        return Err(ReadError::new(
            source,
            Location::Byte(0),
            ReadErrorKind::Empty,
        ));
    }
    let (corners, mut info, end) = if looks_binary(bytes) {
        read_binary(bytes, source)?
    } else {
        read_ascii(bytes, source)?
    };
    let faces_n = corners.len() / 3;
    info.raw_vertex_count = corners.len();
    info.raw_face_count = faces_n;
    let (positions, faces) = weld_exact(&corners);
    info.welded_vertices = corners.len() - positions.len();
    finish(
        positions,
        faces,
        None,
        Vec::new(),
        MeshFormat::Stl,
        info,
        source,
        end,
    )
}

type Corners = Vec<Point3<f64>>;

fn read_binary(bytes: &[u8], source: &Path) -> Result<(Corners, ReadInfo, Location), ReadError> {
    let err = |at: usize, kind| ReadError::new(source, Location::Byte(at as u64), kind);
    if bytes.len() < 84 {
        return Err(err(
            bytes.len(),
            ReadErrorKind::UnexpectedEof {
                expected: "an 80-byte header and a 4-byte triangle count (binary STL)".into(),
            },
        ));
    }
    let mut info = ReadInfo::new(Encoding::BinaryLittleEndian);
    let header = &bytes[..80];
    let text: String = header
        .iter()
        .take_while(|&&b| b != 0)
        .map(|&b| {
            if b.is_ascii_graphic() || b == b' ' {
                b as char
            } else {
                ' '
            }
        })
        .collect();
    if !text.trim().is_empty() {
        info.comment(&text);
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    let max = (bytes.len() - 84) / 50;
    if n > max {
        return Err(err(
            80,
            ReadErrorKind::CountExceedsFile {
                what: "triangles".into(),
                claimed: n as u64,
                max_possible: max as u64,
            },
        ));
    }
    let mut corners = Vec::with_capacity(3 * n);
    let data = &bytes[84..84 + 50 * n];
    for (t, rec) in data.chunks_exact(50).enumerate() {
        for c in 0..3 {
            let o = 12 + 12 * c;
            let f = |k: usize| {
                let i = o + 4 * k;
                f32::from_le_bytes([rec[i], rec[i + 1], rec[i + 2], rec[i + 3]])
            };
            let (x, y, z) = (f(0), f(1), f(2));
            if !(x.is_finite() && y.is_finite() && z.is_finite()) {
                return Err(err(
                    84 + 50 * t + o,
                    ReadErrorKind::NonFiniteCoordinate { vertex: 3 * t + c },
                ));
            }
            corners.push(Point3::new(x as f64, y as f64, z as f64));
        }
    }
    Ok((corners, info, Location::Byte(bytes.len() as u64)))
}

fn read_ascii(bytes: &[u8], source: &Path) -> Result<(Corners, ReadInfo, Location), ReadError> {
    let mut info = ReadInfo::new(Encoding::Ascii);
    let mut tk = Tokens::new(bytes, source, None);
    tk.expect_word("solid")?;
    let name = tk.rest_of_line();
    info.comment(name);
    let mut corners = Vec::new();
    let cap = tk.remaining() / 60;
    corners.reserve(cap.min(1 << 20));
    while let Some(t) = tk.next()? {
        if t.eq_ignore_ascii_case("facet") {
            tk.expect_word("normal")?;
            for _ in 0..3 {
                let n = tk.expect_any("a normal component")?;
                parse_f32(n, "a normal component").map_err(|k| tk.err(k))?;
            }
            tk.expect_word("outer")?;
            tk.expect_word("loop")?;
            let mut poly: Vec<Point3<f64>> = Vec::with_capacity(3);
            loop {
                let w = tk.expect_any("'vertex' or 'endloop'")?;
                if w.eq_ignore_ascii_case("endloop") {
                    break;
                }
                if !w.eq_ignore_ascii_case("vertex") {
                    return Err(tk.err(ReadErrorKind::Syntax {
                        found: crate::error::snippet(w),
                        expected: "'vertex' or 'endloop'".into(),
                    }));
                }
                let mut xyz = [0.0; 3];
                for v in &mut xyz {
                    let s = tk.expect_any("a vertex coordinate")?;
                    *v = parse_f32(s, "a vertex coordinate (f32)").map_err(|k| tk.err(k))?;
                }
                if !xyz.iter().all(|v| v.is_finite()) {
                    return Err(tk.err(ReadErrorKind::NonFiniteCoordinate {
                        vertex: corners.len() + poly.len(),
                    }));
                }
                poly.push(Point3::new(xyz[0], xyz[1], xyz[2]));
            }
            if poly.len() < 3 {
                return Err(tk.err(ReadErrorKind::FaceTooSmall {
                    vertices: poly.len() as u64,
                }));
            }
            if poly.len() > 3 {
                info.polygons_triangulated += 1;
            }
            for k in 1..poly.len() - 1 {
                corners.extend_from_slice(&[poly[0], poly[k], poly[k + 1]]);
            }
            tk.expect_word("endfacet")?;
        } else if t.eq_ignore_ascii_case("endsolid") {
            tk.rest_of_line();
        } else if t.eq_ignore_ascii_case("solid") {
            let name = tk.rest_of_line();
            info.comment(name);
        } else {
            return Err(tk.err(ReadErrorKind::Syntax {
                found: crate::error::snippet(t),
                expected: "'facet' or 'endsolid'".into(),
            }));
        }
    }
    let end = tk.loc();
    Ok((corners, info, end))
}

/// A fast hasher for bit-pattern keys: FxHash's multiply-rotate per 8-byte word and a
/// murmur3 `fmix64` finish, so that the zero low mantissa bits of f32-valued coordinates
/// still spread over the table.
#[derive(Default)]
struct FxHasher(u64);

impl FxHasher {
    #[inline]
    fn add(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn finish(&self) -> u64 {
        let mut h = self.0;
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
        h ^ (h >> 33)
    }
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes([
                c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7],
            ]));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w));
        }
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
}

/// Welds exactly equal corners (−0.0 = +0.0), first occurrence first; corners are taken
/// three at a time as triangles and must be f32 values (as STL stores them). Same result as `TriMesh::weld_vertices(0.0)` on the
/// unwelded mesh.
pub(crate) fn weld_exact(corners: &[Point3<f64>]) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    // Every STL coordinate came from an f32, so the f32 bit pattern is an exact key and
    // makes the table half the size of one keyed on f64 bits (fewer cache misses).
    let key = |x: f64| if x == 0.0 { 0u32 } else { (x as f32).to_bits() };
    let mut map: HashMap<[u32; 3], u32, BuildHasherDefault<FxHasher>> =
        HashMap::with_capacity_and_hasher(corners.len() / 5 + 16, Default::default());
    let mut positions = Vec::with_capacity(corners.len() / 5 + 16);
    let mut faces = Vec::with_capacity(corners.len() / 3);
    for tri in corners.chunks_exact(3) {
        let mut f = [0u32; 3];
        for (slot, p) in f.iter_mut().zip(tri) {
            let next = positions.len() as u32;
            *slot = *map
                .entry([key(p.x), key(p.y), key(p.z)])
                .or_insert_with(|| {
                    positions.push(*p);
                    next
                });
        }
        faces.push(f);
    }
    (positions, faces)
}

fn face_normal(mesh: &TriMesh, f: usize) -> [f32; 3] {
    let n = mesh.face_cross(f);
    let len = n.norm();
    if len > 0.0 && len.is_finite() {
        [(n.x / len) as f32, (n.y / len) as f32, (n.z / len) as f32]
    } else {
        [0.0; 3]
    }
}

fn to_f32(mesh: &TriMesh) -> Result<Vec<[f32; 3]>, WriteError> {
    mesh.positions()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let q = [p.x as f32, p.y as f32, p.z as f32];
            if q.iter().all(|v| v.is_finite()) {
                Ok(q)
            } else {
                Err(WriteError::NotRepresentable {
                    vertex: i,
                    format: "STL",
                })
            }
        })
        .collect()
}

/// Encodes binary STL (or ASCII when `opts.ascii`). The header carries `SPACE=`/`UNITS=`
/// when the mesh has them, then the first comment, cut to 80 bytes.
pub fn encode(mesh: &TriMesh, opts: &WriteOptions) -> Result<Vec<u8>, WriteError> {
    let pts = to_f32(mesh)?;
    let mut title = String::from("gnathos");
    for t in meta_tokens(mesh) {
        title.push(' ');
        title.push_str(&t.to_ascii_uppercase());
    }
    for c in &opts.comments {
        title.push(' ');
        title.push_str(&one_line(c));
    }
    if opts.ascii {
        use std::fmt::Write as _;
        let mut s = String::with_capacity(mesh.face_count() * 200);
        let _ = writeln!(s, "solid {title}");
        for (fi, f) in mesh.faces().iter().enumerate() {
            let n = face_normal(mesh, fi);
            let _ = writeln!(s, "  facet normal {} {} {}", n[0], n[1], n[2]);
            s.push_str("    outer loop\n");
            for &v in f {
                let p = pts[v as usize];
                let _ = writeln!(s, "      vertex {} {} {}", p[0], p[1], p[2]);
            }
            s.push_str("    endloop\n  endfacet\n");
        }
        let _ = writeln!(s, "endsolid gnathos");
        return Ok(s.into_bytes());
    }
    let n = u32::try_from(mesh.face_count()).map_err(|_| WriteError::TooLarge {
        format: "STL",
        what: "more than 4294967295 triangles".into(),
    })?;
    let mut out = Vec::with_capacity(84 + 50 * mesh.face_count());
    let mut header = [0u8; 80];
    let tb: Vec<u8> = title.bytes().filter(|b| b.is_ascii()).take(80).collect();
    header[..tb.len()].copy_from_slice(&tb);
    out.extend_from_slice(&header);
    out.extend_from_slice(&n.to_le_bytes());
    for (fi, f) in mesh.faces().iter().enumerate() {
        for c in face_normal(mesh, fi) {
            out.extend_from_slice(&c.to_le_bytes());
        }
        for &v in f {
            for c in pts[v as usize] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    Ok(out)
}
