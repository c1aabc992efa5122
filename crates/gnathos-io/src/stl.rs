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
    // Binary corners are welded straight from the file's bytes (no copy of 12 bytes per
    // corner); ASCII corners are parsed into a list first.
    let mut ascii = Vec::new();
    let (corner_count, mut info, end, binary) = if looks_binary(bytes) {
        let (triangles, info, end) = read_binary(bytes, source)?;
        (
            3 * triangles,
            info,
            end,
            Some(bytes[84..84 + 50 * triangles].as_chunks::<50>().0),
        )
    } else {
        let (corners, info, end) = read_ascii(bytes, source)?;
        ascii = corners;
        (ascii.len(), info, end, None)
    };
    info.raw_vertex_count = corner_count;
    info.raw_face_count = corner_count / 3;
    if corner_count > u32::MAX as usize {
        return Err(ReadError::new(
            source,
            end,
            ReadErrorKind::TooManyVertices {
                count: corner_count as u64,
            },
        ));
    }
    let (positions, faces) = match binary {
        Some(records) => weld_exact(records.len(), |t| binary_triangle(&records[t])),
        None => weld_exact(corner_count / 3, |t| {
            [ascii[3 * t], ascii[3 * t + 1], ascii[3 * t + 2]]
        }),
    };
    info.welded_vertices = corner_count - positions.len();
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

/// The three corners of a 50-byte binary triangle record (normal at 0, corners at 12, 24,
/// 36, attribute at 48).
#[inline]
fn binary_triangle(record: &[u8; 50]) -> [[f32; 3]; 3] {
    let f = |i: usize| f32::from_le_bytes([record[i], record[i + 1], record[i + 2], record[i + 3]]);
    [
        [f(12), f(16), f(20)],
        [f(24), f(28), f(32)],
        [f(36), f(40), f(44)],
    ]
}

type Corners = Vec<[f32; 3]>;

/// Checks a binary STL (header, count, finite corners); returns its triangle count.
fn read_binary(bytes: &[u8], source: &Path) -> Result<(usize, ReadInfo, Location), ReadError> {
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
    let records = bytes[84..84 + 50 * n].as_chunks::<50>().0;
    for (t, record) in records.iter().enumerate() {
        for (k, p) in binary_triangle(record).iter().enumerate() {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(err(
                    84 + 50 * t + 12 + 12 * k,
                    ReadErrorKind::NonFiniteCoordinate { vertex: 3 * t + k },
                ));
            }
        }
    }
    Ok((n, info, Location::Byte(bytes.len() as u64)))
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
            let mut poly: Vec<[f32; 3]> = Vec::with_capacity(3);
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
                // parse_f32 returns f32 values (widened), so narrowing back is exact.
                poly.push([xyz[0] as f32, xyz[1] as f32, xyz[2] as f32]);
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

/// The weld key of one f32 coordinate: its bit pattern, with −0.0 mapped to +0.0's (so the
/// two zeros weld). Equal keys are equal bit patterns, so NaNs weld only with identical NaNs
/// (the readers reject non-finite corners before welding anyway).
#[inline]
fn coordinate_key(x: f32) -> u32 {
    if x == 0.0 {
        0
    } else {
        x.to_bits()
    }
}

/// The 96-bit weld key of a corner above its 32-bit corner index: sorting these groups equal
/// positions together, first occurrence first.
#[inline]
fn keyed_corner(p: &[f32; 3], corner: u32) -> u128 {
    (u128::from(coordinate_key(p[0])) << 96)
        | (u128::from(coordinate_key(p[1])) << 64)
        | (u128::from(coordinate_key(p[2])) << 32)
        | u128::from(corner)
}

/// Which bucket (of `1 << bits`) a keyed corner goes to: a murmur3 `fmix64` of the key, so
/// the buckets fill evenly even though f32-valued coordinates share their high bits.
#[inline]
fn bucket_of(keyed: u128, bits: u32) -> usize {
    let key = keyed >> 32;
    let mut h = (key as u64) ^ ((key >> 64) as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    h ^= h >> 33;
    h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
    h ^= h >> 33;
    h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^= h >> 33;
    if bits == 0 {
        0
    } else {
        (h >> (64 - bits)) as usize
    }
}

/// The keyed corners of the triangles in `range` in bucket order, and where each of the
/// `1 << bits` buckets starts (a counting sort: count, then place; the keys are recomputed
/// rather than stored).
#[inline(never)]
fn bucket_chunk(
    range: std::ops::Range<usize>,
    triangle: &(impl Fn(usize) -> Triangle + Sync),
    bits: u32,
) -> (Vec<u128>, Vec<u32>) {
    let buckets = 1usize << bits;
    let keyed = |t: usize| {
        let tri = triangle(t);
        let c = 3 * t as u32;
        [
            keyed_corner(&tri[0], c),
            keyed_corner(&tri[1], c + 1),
            keyed_corner(&tri[2], c + 2),
        ]
    };
    let mut start = vec![0u32; buckets + 1];
    for t in range.clone() {
        for k in keyed(t) {
            start[bucket_of(k, bits) + 1] += 1;
        }
    }
    for b in 0..buckets {
        start[b + 1] += start[b];
    }
    let mut fill = start.clone();
    let mut sorted = vec![0u128; 3 * range.len()];
    for t in range {
        for k in keyed(t) {
            let slot = &mut fill[bucket_of(k, bits)];
            sorted[*slot as usize] = k;
            *slot += 1;
        }
    }
    (sorted, start)
}

/// For the buckets in `range`: gathers each bucket from every chunk, sorts it by (key,
/// corner) and stores each corner's first corner with the same key in `first`.
#[inline(never)]
fn first_corners(
    chunks: &[(Vec<u128>, Vec<u32>)],
    range: std::ops::Range<usize>,
    first: &[std::sync::atomic::AtomicU32],
) {
    let mut group: Vec<u128> = Vec::with_capacity(4096);
    for b in range {
        group.clear();
        for (sorted, start) in chunks {
            group.extend_from_slice(&sorted[start[b] as usize..start[b + 1] as usize]);
        }
        group.sort_unstable();
        let mut lead = 0u32;
        let mut lead_key = None;
        for &k in &group {
            let (key, corner) = (k >> 32, k as u32);
            if lead_key != Some(key) {
                lead_key = Some(key);
                lead = corner;
            }
            first[corner as usize].store(lead, std::sync::atomic::Ordering::Relaxed);
        }
    }
}

/// A triangle's three corners.
type Triangle = [[f32; 3]; 3];

/// Welds exactly equal corners (−0.0 = +0.0), first occurrence first, of `triangles`
/// triangles given by `triangle(t)` (corner `3t + k` is its `k`-th corner). Same result as
/// `TriMesh::weld_vertices(0.0)` on the unwelded mesh: vertex `i` is the `i`-th distinct
/// position in corner order, keeping the coordinates (and the sign of zeros) of its first
/// corner. Needs fewer than 2³² corners.
///
/// Sort-based, in parallel, instead of a hash table (whose random probes of a table larger
/// than the caches cost ~100 ns a corner on 24 M corners): each chunk of triangles buckets
/// its corners by a hash of their key (a counting sort into a few thousand buckets, so the
/// scatter stays cache-friendly), each bucket — about two thousand corners gathered from all
/// chunks — is sorted by (key, corner index) inside the cache, and every corner learns the
/// first corner of its group; one ordered pass then numbers the groups by first occurrence.
pub(crate) fn weld_exact(
    triangles: usize,
    triangle: impl Fn(usize) -> Triangle + Sync,
) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    use rayon::prelude::*;
    use std::sync::atomic::AtomicU32;
    let n = 3 * triangles;
    assert!(
        n <= u32::MAX as usize,
        "weld_exact: more than 2^32 - 1 corners"
    );
    let bits = (n / 2048).max(1).ilog2().min(16);
    let buckets = 1usize << bits;
    let chunk_len = triangles
        .div_ceil(rayon::current_num_threads().max(1) * 2)
        .max(1 << 14);
    // Per chunk: its keyed corners ordered by bucket, and where each bucket starts.
    let chunks: Vec<(Vec<u128>, Vec<u32>)> = (0..triangles.div_ceil(chunk_len))
        .into_par_iter()
        .map(|ci| {
            let range = ci * chunk_len..(ci * chunk_len + chunk_len).min(triangles);
            bucket_chunk(range, &triangle, bits)
        })
        .collect();
    // first[c]: the first corner with c's position. Each corner is written by exactly one
    // bucket; relaxed atomics make the parallel scatter safe at the cost of plain stores.
    let first: Vec<AtomicU32> = (0..n).map(|_| AtomicU32::new(0)).collect();
    let per_task = (buckets / (rayon::current_num_threads().max(1) * 8)).max(1);
    (0..buckets.div_ceil(per_task))
        .into_par_iter()
        .for_each(|task| {
            let range = task * per_task..((task + 1) * per_task).min(buckets);
            first_corners(&chunks, range, &first);
        });
    drop(chunks);
    number_vertices(
        &triangle,
        first.into_iter().map(AtomicU32::into_inner).collect(),
    )
}

/// In corner order, the first corner of a position numbers a new vertex; a later corner
/// takes its first corner's number (already assigned, as `first[c] <= c`).
#[inline(never)]
fn number_vertices(
    triangle: &impl Fn(usize) -> Triangle,
    mut id: Vec<u32>,
) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    let mut faces = Vec::with_capacity(id.len() / 3);
    for t in 0..id.len() / 3 {
        let mut face = [0u32; 3];
        for (k, slot) in face.iter_mut().enumerate() {
            let c = 3 * t + k;
            let f = id[c] as usize;
            *slot = if f == c {
                let p = triangle(t)[k];
                positions.push(Point3::new(
                    f64::from(p[0]),
                    f64::from(p[1]),
                    f64::from(p[2]),
                ));
                (positions.len() - 1) as u32
            } else {
                id[f]
            };
            id[c] = *slot;
        }
        faces.push(face);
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// The welding rule written the slow, obvious way: an ordered map from the three
    /// coordinates' bit patterns (zeros of either sign as one) to the first vertex number.
    fn weld_reference(corners: &[[f32; 3]]) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let bits = |x: f32| if x == 0.0 { 0 } else { x.to_bits() };
        let mut seen: BTreeMap<[u32; 3], u32> = BTreeMap::new();
        let mut positions = Vec::new();
        let mut ids = Vec::new();
        for p in corners {
            let id = *seen
                .entry([bits(p[0]), bits(p[1]), bits(p[2])])
                .or_insert_with(|| {
                    positions.push(Point3::new(p[0] as f64, p[1] as f64, p[2] as f64));
                    positions.len() as u32 - 1
                });
            ids.push(id);
        }
        let faces = ids.chunks_exact(3).map(|f| [f[0], f[1], f[2]]).collect();
        (positions, faces)
    }

    /// Corner soups with many repeats, both zeros, NaNs of two payloads and infinities.
    fn soup(corners: usize, distinct: u64, seed: u64) -> Vec<[f32; 3]> {
        let mut state = seed;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            state >> 33
        };
        let special = [
            0.0f32,
            -0.0,
            f32::NAN,
            f32::from_bits(0x7fc0_0001),
            f32::INFINITY,
            1.0,
        ];
        (0..corners)
            .map(|_| {
                let mut c = [0f32; 3];
                for x in &mut c {
                    let r = next();
                    *x = if r % 7 == 0 {
                        special[(r / 7 % special.len() as u64) as usize]
                    } else {
                        (next() % distinct) as f32 * 0.25 - 3.0
                    };
                }
                c
            })
            .collect()
    }

    fn same_bits(a: &[Point3<f64>], b: &[Point3<f64>]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(p, q)| (0..3).all(|k| p[k].to_bits() == q[k].to_bits()))
    }

    #[test]
    fn sort_weld_equals_the_ordered_map_weld() {
        for (corners, distinct, seed) in [
            (3, 2, 1),
            (30, 2, 2),
            (3 * 1000, 5, 3),
            (3 * 20_000, 40, 4),
            (3 * 200_000, 60, 5),
            (3 * 200_000, 1 << 20, 6),
        ] {
            let s = soup(corners, distinct, seed);
            let (p, f) = weld_exact(s.len() / 3, |t| [s[3 * t], s[3 * t + 1], s[3 * t + 2]]);
            let (rp, rf) = weld_reference(&s);
            assert!(same_bits(&p, &rp), "positions differ for {corners} corners");
            assert_eq!(f, rf, "faces differ for {corners} corners");
        }
    }

    #[test]
    fn first_zero_sign_is_kept_and_zeros_weld() {
        let s = [[-0.0, 0.0, 1.0], [0.0, -0.0, 1.0], [2.0, 0.0, 0.0]];
        let (p, f) = weld_exact(s.len() / 3, |t| [s[3 * t], s[3 * t + 1], s[3 * t + 2]]);
        assert_eq!(f, vec![[0, 0, 1]]);
        assert_eq!(p[0].x.to_bits(), (-0.0f64).to_bits());
        assert_eq!(p[0].y.to_bits(), 0.0f64.to_bits());
    }
}
