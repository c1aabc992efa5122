//! Stanford PLY: ASCII, binary little- and big-endian.
//!
//! Read: `vertex` positions `x y z` of any scalar type; `red green blue` (integers 0–255
//! or floats 0–1) become vertex colours (`alpha` is dropped); every other scalar vertex
//! property becomes a named scalar field. The `face` element's `vertex_indices` (or
//! `vertex_index`) list of any integer count/index types is fan-triangulated. Unknown
//! elements and properties are skipped (listed in [`crate::ReadInfo::skipped`]).
//! `comment SPACE=RAS` / `comment UNITS=mm` are read. Counts are checked against the bytes
//! left before anything is reserved.
//!
//! Write: binary little-endian (or ASCII with `opts.ascii`), `double` positions, `uchar`
//! colours, one `double` property per scalar field, `list uchar int vertex_indices`.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;

use crate::error::{snippet, Location, ReadError, ReadErrorKind, WriteError};
use crate::text::{parse_count, parse_f64, parse_i64, Fan, Lines, Tokens};
use crate::{
    finish, meta_tokens, one_line, Encoding, MeshFile, MeshFormat, ReadInfo, WriteOptions,
};

/// A PLY scalar type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }
}

const TYPES: &str = "one of char uchar short ushort int uint float double (or int8 … float64)";

#[derive(Debug, Clone)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug, Clone)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    line: usize,
}

impl Element {
    /// Fewest bytes one item can take (binary) — lists may be empty.
    fn min_binary_size(&self) -> u64 {
        self.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => s.size() as u64,
                Kind::List { count, .. } => count.size() as u64,
            })
            .sum()
    }
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    body_start: usize,
    body_line: usize,
}

fn parse_header(bytes: &[u8], source: &Path, info: &mut ReadInfo) -> Result<Header, ReadError> {
    let mut lines = Lines::new(bytes);
    let err = |line: usize, kind| ReadError::new(source, Location::Line(line.max(1)), kind);
    let first = lines.next_line().unwrap_or(b"");
    if first.trim_ascii() != b"ply" {
        return Err(err(
            1,
            ReadErrorKind::BadHeader {
                found: snippet(&String::from_utf8_lossy(first)),
                expected: "the magic line 'ply'".into(),
            },
        ));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(line) = lines.next_str(source)? else {
            return Err(err(
                lines.line() + 1,
                ReadErrorKind::UnexpectedEof {
                    expected: "'end_header'".into(),
                },
            ));
        };
        let n = lines.line();
        let mut words = line.split_ascii_whitespace();
        let Some(key) = words.next() else { continue };
        let bad = |expected: &str| {
            err(
                n,
                ReadErrorKind::BadHeader {
                    found: snippet(line),
                    expected: expected.into(),
                },
            )
        };
        match key {
            "comment" | "obj_info" => {
                let rest = line.trim_start()[key.len()..].trim();
                info.comment(rest);
            }
            "format" => {
                encoding = Some(match words.next() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::BinaryLittleEndian,
                    Some("binary_big_endian") => Encoding::BinaryBigEndian,
                    _ => {
                        return Err(bad(
                            "'format ascii|binary_little_endian|binary_big_endian 1.0'",
                        ))
                    }
                });
            }
            "element" => {
                let (Some(name), Some(count)) = (words.next(), words.next()) else {
                    return Err(bad("'element <name> <count>'"));
                };
                let count =
                    parse_count(count, "a non-negative element count").map_err(|k| err(n, k))?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                    line: n,
                });
            }
            "property" => {
                let Some(el) = elements.last_mut() else {
                    return Err(bad("'element' before its properties"));
                };
                let ty = words.next().unwrap_or("");
                let unsupported = |ty: &str, name: &str| {
                    err(
                        n,
                        ReadErrorKind::UnsupportedPropertyType {
                            property: name.to_string(),
                            ty: ty.to_string(),
                            expected: TYPES.into(),
                        },
                    )
                };
                if ty == "list" {
                    let (Some(ct), Some(it), Some(name)) =
                        (words.next(), words.next(), words.next())
                    else {
                        return Err(bad("'property list <count type> <item type> <name>'"));
                    };
                    let count = Scalar::parse(ct).ok_or_else(|| unsupported(ct, name))?;
                    let item = Scalar::parse(it).ok_or_else(|| unsupported(it, name))?;
                    if count.is_float() {
                        return Err(err(
                            n,
                            ReadErrorKind::UnsupportedPropertyType {
                                property: name.to_string(),
                                ty: ct.to_string(),
                                expected: "an integer list count type".into(),
                            },
                        ));
                    }
                    el.props.push(Property {
                        name: name.to_string(),
                        kind: Kind::List { count, item },
                    });
                } else {
                    let Some(name) = words.next() else {
                        return Err(bad("'property <type> <name>'"));
                    };
                    let s = Scalar::parse(ty).ok_or_else(|| unsupported(ty, name))?;
                    el.props.push(Property {
                        name: name.to_string(),
                        kind: Kind::Scalar(s),
                    });
                }
            }
            "end_header" => break,
            _ => return Err(bad("comment, format, element, property or end_header")),
        }
    }
    let Some(encoding) = encoding else {
        return Err(err(
            lines.line(),
            ReadErrorKind::BadHeader {
                found: "end_header".into(),
                expected: "a 'format' line before end_header".into(),
            },
        ));
    };
    Ok(Header {
        encoding,
        elements,
        body_start: lines.offset(),
        body_line: lines.line(),
    })
}

/// A stream of PLY values, binary or ASCII.
trait Source {
    /// Reads one value of type `t` as f64 (integers exactly).
    fn value(&mut self, t: Scalar, what: &str) -> Result<f64, ReadError>;
    /// Reads an integer value (list counts, indices).
    fn int(&mut self, t: Scalar, what: &str) -> Result<i64, ReadError>;
    fn loc(&self) -> Location;
    fn err(&self, kind: ReadErrorKind) -> ReadError;
    fn remaining(&self) -> u64;
    /// Fewest bytes one item of `el` can take.
    fn min_size(&self, el: &Element) -> u64;
    /// Skips `count` items of an element with only scalar properties, if it can do it fast.
    fn skip_fixed(&mut self, _el: &Element) -> Result<bool, ReadError> {
        Ok(false)
    }
}

struct Binary<'a> {
    bytes: &'a [u8],
    pos: usize,
    big: bool,
    path: &'a Path,
}

impl Binary<'_> {
    #[inline]
    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], ReadError> {
        match self.bytes.get(self.pos..self.pos + N) {
            Some(s) => {
                let mut a = [0u8; N];
                a.copy_from_slice(s);
                if self.big {
                    a.reverse();
                }
                self.pos += N;
                Ok(a)
            }
            None => Err(self.err(ReadErrorKind::UnexpectedEof {
                expected: what.to_string(),
            })),
        }
    }
}

impl Source for Binary<'_> {
    #[inline]
    fn value(&mut self, t: Scalar, what: &str) -> Result<f64, ReadError> {
        Ok(match t {
            Scalar::F32 => f32::from_le_bytes(self.take::<4>(what)?) as f64,
            Scalar::F64 => f64::from_le_bytes(self.take::<8>(what)?),
            _ => self.int(t, what)? as f64,
        })
    }

    #[inline]
    fn int(&mut self, t: Scalar, what: &str) -> Result<i64, ReadError> {
        Ok(match t {
            Scalar::I8 => i8::from_le_bytes(self.take::<1>(what)?) as i64,
            Scalar::U8 => u8::from_le_bytes(self.take::<1>(what)?) as i64,
            Scalar::I16 => i16::from_le_bytes(self.take::<2>(what)?) as i64,
            Scalar::U16 => u16::from_le_bytes(self.take::<2>(what)?) as i64,
            Scalar::I32 => i32::from_le_bytes(self.take::<4>(what)?) as i64,
            Scalar::U32 => u32::from_le_bytes(self.take::<4>(what)?) as i64,
            Scalar::F32 | Scalar::F64 => {
                return Err(self.err(ReadErrorKind::UnsupportedPropertyType {
                    property: what.to_string(),
                    ty: if t == Scalar::F32 { "float" } else { "double" }.into(),
                    expected: "an integer type".into(),
                }))
            }
        })
    }

    fn loc(&self) -> Location {
        Location::Byte(self.pos as u64)
    }

    fn err(&self, kind: ReadErrorKind) -> ReadError {
        ReadError::new(self.path, self.loc(), kind)
    }

    fn remaining(&self) -> u64 {
        (self.bytes.len() - self.pos.min(self.bytes.len())) as u64
    }

    fn min_size(&self, el: &Element) -> u64 {
        el.min_binary_size()
    }

    fn skip_fixed(&mut self, el: &Element) -> Result<bool, ReadError> {
        if el.props.iter().any(|p| matches!(p.kind, Kind::List { .. })) {
            return Ok(false);
        }
        let total = el.count.saturating_mul(el.min_binary_size());
        if total > self.remaining() {
            return Err(self.err(ReadErrorKind::UnexpectedEof {
                expected: format!("{} '{}' elements", el.count, el.name),
            }));
        }
        self.pos += total as usize;
        Ok(true)
    }
}

struct Ascii<'a> {
    tokens: Tokens<'a>,
}

impl Source for Ascii<'_> {
    fn value(&mut self, t: Scalar, what: &str) -> Result<f64, ReadError> {
        let tok = self.tokens.expect_any(what)?;
        if t.is_float() {
            parse_f64(tok, what).map_err(|k| self.tokens.err(k))
        } else {
            parse_i64(tok, what)
                .map(|v| v as f64)
                .map_err(|k| self.tokens.err(k))
        }
    }

    fn int(&mut self, t: Scalar, what: &str) -> Result<i64, ReadError> {
        let tok = self.tokens.expect_any(what)?;
        if t.is_float() {
            return Err(self.tokens.err(ReadErrorKind::UnsupportedPropertyType {
                property: what.to_string(),
                ty: if t == Scalar::F32 { "float" } else { "double" }.into(),
                expected: "an integer type".into(),
            }));
        }
        parse_i64(tok, what).map_err(|k| self.tokens.err(k))
    }

    fn loc(&self) -> Location {
        self.tokens.loc()
    }

    fn err(&self, kind: ReadErrorKind) -> ReadError {
        self.tokens.err(kind)
    }

    fn remaining(&self) -> u64 {
        self.tokens.remaining() as u64
    }

    fn min_size(&self, el: &Element) -> u64 {
        // Each value is at least one character and one separator.
        2 * el.props.len() as u64
    }
}

/// Reads a PLY file.
pub fn read(bytes: &[u8], source: &Path) -> Result<MeshFile, ReadError> {
    let mut info = ReadInfo::new(Encoding::Ascii);
    let header = parse_header(bytes, source, &mut info)?;
    info.encoding = header.encoding;
    let body = &bytes[header.body_start..];
    match header.encoding {
        Encoding::Ascii => {
            let mut src = Ascii {
                tokens: Tokens::new_at(body, source, None, header.body_line),
            };
            read_body(&mut src, &header, info, source)
        }
        enc => {
            let mut src = Binary {
                bytes,
                pos: header.body_start,
                big: enc == Encoding::BinaryBigEndian,
                path: source,
            };
            read_body(&mut src, &header, info, source)
        }
    }
}

#[derive(Clone, Copy)]
enum Slot {
    X,
    Y,
    Z,
    Color(usize),
    Scalar(usize),
    Skip,
}

fn read_body<S: Source>(
    src: &mut S,
    header: &Header,
    mut info: ReadInfo,
    source: &Path,
) -> Result<MeshFile, ReadError> {
    let head_err = |line: usize, kind| ReadError::new(source, Location::Line(line), kind);
    let vertex_count = header
        .elements
        .iter()
        .find(|e| e.name == "vertex")
        .map(|e| e.count)
        .unwrap_or(0);
    if vertex_count > u32::MAX as u64 {
        let line = header
            .elements
            .iter()
            .find(|e| e.name == "vertex")
            .map_or(1, |e| e.line);
        return Err(head_err(
            line,
            ReadErrorKind::TooManyVertices {
                count: vertex_count,
            },
        ));
    }
    let vertex_count = vertex_count as usize;
    let mut positions: Vec<Point3<f64>> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut colors: Option<Vec<[u8; 3]>> = None;
    let mut scalars: Vec<(String, Vec<f64>)> = Vec::new();
    let mut seen_vertex = false;
    let mut seen_face = false;
    for el in &header.elements {
        // Refuse counts the remaining bytes cannot hold, before reserving anything.
        let min = src.min_size(el);
        if let Some(max_possible) = src.remaining().checked_div(min) {
            if el.count > max_possible {
                return Err(head_err(
                    el.line,
                    ReadErrorKind::CountExceedsFile {
                        what: format!("'{}' elements", el.name),
                        claimed: el.count,
                        max_possible,
                    },
                ));
            }
        }
        if el.name == "vertex" && !seen_vertex {
            seen_vertex = true;
            let mut slots = Vec::with_capacity(el.props.len());
            let mut color_float = [false; 3];
            let mut has = [false; 3];
            let mut rgb = [false; 3];
            for p in &el.props {
                let slot = match (&p.kind, p.name.as_str()) {
                    (Kind::Scalar(_), "x") => Slot::X,
                    (Kind::Scalar(_), "y") => Slot::Y,
                    (Kind::Scalar(_), "z") => Slot::Z,
                    (
                        Kind::Scalar(s),
                        "red" | "green" | "blue" | "r" | "g" | "b" | "diffuse_red"
                        | "diffuse_green" | "diffuse_blue",
                    ) => {
                        let c = match p.name.as_str() {
                            "red" | "r" | "diffuse_red" => 0,
                            "green" | "g" | "diffuse_green" => 1,
                            _ => 2,
                        };
                        if rgb[c] {
                            info.skipped.push(format!("vertex property {}", p.name));
                            Slot::Skip
                        } else {
                            rgb[c] = true;
                            color_float[c] = s.is_float();
                            Slot::Color(c)
                        }
                    }
                    (Kind::Scalar(_), "alpha" | "a" | "diffuse_alpha") => Slot::Skip,
                    (Kind::Scalar(_), name) => {
                        if scalars.iter().any(|(n, _)| n == name) {
                            info.skipped
                                .push(format!("duplicate vertex property {name}"));
                            Slot::Skip
                        } else {
                            scalars.push((name.to_string(), Vec::new()));
                            Slot::Scalar(scalars.len() - 1)
                        }
                    }
                    (Kind::List { .. }, name) => {
                        info.skipped.push(format!("vertex list property {name}"));
                        Slot::Skip
                    }
                };
                if let Slot::X | Slot::Y | Slot::Z = slot {
                    has[match slot {
                        Slot::X => 0,
                        Slot::Y => 1,
                        _ => 2,
                    }] = true;
                }
                slots.push(slot);
            }
            for (k, name) in ["x", "y", "z"].iter().enumerate() {
                if !has[k] {
                    return Err(head_err(
                        el.line,
                        ReadErrorKind::MissingProperty {
                            element: "vertex".into(),
                            property: (*name).into(),
                        },
                    ));
                }
            }
            let want_colors = rgb.iter().all(|&b| b);
            if !want_colors && rgb.iter().any(|&b| b) {
                info.skipped
                    .push("incomplete vertex colour (needs red, green and blue)".into());
            }
            positions.reserve_exact(vertex_count);
            let mut cols: Vec<[u8; 3]> = Vec::new();
            if want_colors {
                cols.reserve_exact(vertex_count);
            }
            for (_, v) in scalars.iter_mut() {
                v.reserve_exact(vertex_count);
            }
            for vi in 0..vertex_count {
                let start = src.loc();
                let mut p = [0.0f64; 3];
                let mut c = [0u8; 3];
                for (prop, slot) in el.props.iter().zip(&slots) {
                    match (&prop.kind, *slot) {
                        (Kind::Scalar(t), Slot::X) => p[0] = src.value(*t, "vertex x")?,
                        (Kind::Scalar(t), Slot::Y) => p[1] = src.value(*t, "vertex y")?,
                        (Kind::Scalar(t), Slot::Z) => p[2] = src.value(*t, "vertex z")?,
                        (Kind::Scalar(t), Slot::Color(k)) => {
                            let v = src.value(*t, "a colour component")?;
                            let v = if color_float[k] { v * 255.0 } else { v };
                            // NaN maps to 0 through the saturating cast.
                            c[k] = v.round().clamp(0.0, 255.0) as u8;
                        }
                        (Kind::Scalar(t), Slot::Scalar(k)) => {
                            let v = src.value(*t, &prop.name)?;
                            scalars[k].1.push(v);
                        }
                        (Kind::Scalar(t), _) => {
                            src.value(*t, &prop.name)?;
                        }
                        (Kind::List { count, item }, _) => {
                            skip_list(src, *count, *item, &prop.name)?
                        }
                    }
                }
                if !(p[0].is_finite() && p[1].is_finite() && p[2].is_finite()) {
                    return Err(ReadError::new(
                        source,
                        start_loc(start, src.loc()),
                        ReadErrorKind::NonFiniteCoordinate { vertex: vi },
                    ));
                }
                positions.push(Point3::new(p[0], p[1], p[2]));
                if want_colors {
                    cols.push(c);
                }
            }
            if want_colors {
                colors = Some(cols);
            }
        } else if el.name == "face" && !seen_face {
            seen_face = true;
            let list_at = el
                .props
                .iter()
                .position(|p| {
                    matches!(p.kind, Kind::List { .. })
                        && (p.name == "vertex_indices" || p.name == "vertex_index")
                })
                .or_else(|| {
                    el.props
                        .iter()
                        .position(|p| matches!(p.kind, Kind::List { .. }))
                });
            let Some(list_at) = list_at else {
                return Err(head_err(
                    el.line,
                    ReadErrorKind::MissingProperty {
                        element: "face".into(),
                        property: "vertex_indices".into(),
                    },
                ));
            };
            if let Kind::List { item, .. } = el.props[list_at].kind {
                if item.is_float() {
                    return Err(head_err(
                        el.line,
                        ReadErrorKind::UnsupportedPropertyType {
                            property: el.props[list_at].name.clone(),
                            ty: "float list".into(),
                            expected: "an integer index type".into(),
                        },
                    ));
                }
            }
            info.raw_face_count = el.count as usize;
            let reserve = (el.count as usize).min(src.remaining() as usize / 4 + 1);
            faces.reserve(reserve);
            let valid = || format!("0..{vertex_count}");
            for _ in 0..el.count {
                for (pi, prop) in el.props.iter().enumerate() {
                    match (&prop.kind, pi == list_at) {
                        (Kind::List { count, item }, true) => {
                            let start = src.loc();
                            let n = src.int(*count, "a face's vertex count")?;
                            if n < 3 {
                                return Err(ReadError::new(
                                    source,
                                    start_loc(start, src.loc()),
                                    ReadErrorKind::FaceTooSmall {
                                        vertices: n.max(0) as u64,
                                    },
                                ));
                            }
                            if n > 3 {
                                info.polygons_triangulated += 1;
                            }
                            let mut fan = Fan::new();
                            for _ in 0..n {
                                let at = src.loc();
                                let i = src.int(*item, "a face's vertex index")?;
                                if i < 0 || i as u64 >= vertex_count as u64 {
                                    return Err(ReadError::new(
                                        source,
                                        start_loc(at, src.loc()),
                                        ReadErrorKind::IndexOutOfRange {
                                            index: i,
                                            count: vertex_count,
                                            valid: valid(),
                                        },
                                    ));
                                }
                                fan.push(i as u32, &mut faces);
                            }
                        }
                        (Kind::List { count, item }, false) => {
                            skip_list(src, *count, *item, &prop.name)?
                        }
                        (Kind::Scalar(t), _) => {
                            src.value(*t, &prop.name)?;
                        }
                    }
                }
            }
            for (pi, p) in el.props.iter().enumerate() {
                if pi != list_at {
                    info.skipped.push(format!("face property {}", p.name));
                }
            }
        } else {
            if el.count > 0 {
                info.skipped.push(format!("element {}", el.name));
            }
            if el.props.is_empty() || src.skip_fixed(el)? {
                continue;
            }
            for _ in 0..el.count {
                for prop in &el.props {
                    match prop.kind {
                        Kind::Scalar(t) => {
                            src.value(t, &prop.name)?;
                        }
                        Kind::List { count, item } => skip_list(src, count, item, &prop.name)?,
                    }
                }
            }
        }
    }
    info.raw_vertex_count = positions.len();
    let end = src.loc();
    finish(
        positions,
        faces,
        colors,
        scalars,
        MeshFormat::Ply,
        info,
        source,
        end,
    )
}

/// For ASCII the vertex's line is the current one; for binary the start offset.
fn start_loc(start: Location, now: Location) -> Location {
    match (start, now) {
        (Location::Byte(_), _) => start,
        (_, now) => now,
    }
}

fn skip_list<S: Source>(
    src: &mut S,
    count: Scalar,
    item: Scalar,
    name: &str,
) -> Result<(), ReadError> {
    let n = src.int(count, name)?;
    if n < 0 {
        return Err(src.err(ReadErrorKind::BadNumber {
            token: n.to_string(),
            expected: format!("a non-negative count for list '{name}'"),
        }));
    }
    if (n as u64).saturating_mul(item.size() as u64) > src.remaining() {
        return Err(src.err(ReadErrorKind::UnexpectedEof {
            expected: format!("{n} items of list '{name}'"),
        }));
    }
    for _ in 0..n {
        src.value(item, name)?;
    }
    Ok(())
}

fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.bytes().all(|b| b.is_ascii_graphic())
        && !matches!(name, "x" | "y" | "z" | "red" | "green" | "blue" | "alpha")
}

/// Encodes PLY: binary little-endian, or ASCII when `opts.ascii`.
pub fn encode(mesh: &TriMesh, opts: &WriteOptions) -> Result<Vec<u8>, WriteError> {
    use std::fmt::Write as _;
    let colors = if opts.omit_colors {
        None
    } else {
        mesh.colors()
    };
    let scalars = if opts.omit_scalars {
        &[][..]
    } else {
        mesh.scalars()
    };
    for s in scalars {
        if !valid_name(&s.name) {
            return Err(WriteError::InvalidScalarName {
                name: s.name.clone(),
            });
        }
    }
    let index_type = if mesh.vertex_count() > i32::MAX as usize {
        "uint"
    } else {
        "int"
    };
    let mut h = String::new();
    h.push_str("ply\n");
    h.push_str(if opts.ascii {
        "format ascii 1.0\n"
    } else {
        "format binary_little_endian 1.0\n"
    });
    h.push_str("comment generated by gnathos\n");
    for t in meta_tokens(mesh) {
        let _ = writeln!(h, "comment {t}");
    }
    for c in &opts.comments {
        let _ = writeln!(h, "comment {}", one_line(c));
    }
    let _ = writeln!(h, "element vertex {}", mesh.vertex_count());
    h.push_str("property double x\nproperty double y\nproperty double z\n");
    if colors.is_some() {
        h.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    }
    for s in scalars {
        let _ = writeln!(h, "property double {}", s.name);
    }
    let _ = writeln!(h, "element face {}", mesh.face_count());
    let _ = writeln!(h, "property list uchar {index_type} vertex_indices");
    h.push_str("end_header\n");
    if opts.ascii {
        for (i, p) in mesh.positions().iter().enumerate() {
            let _ = write!(h, "{} {} {}", p.x, p.y, p.z);
            if let Some(c) = colors {
                let _ = write!(h, " {} {} {}", c[i][0], c[i][1], c[i][2]);
            }
            for s in scalars {
                let _ = write!(h, " {}", s.values[i]);
            }
            h.push('\n');
        }
        for f in mesh.faces() {
            let _ = writeln!(h, "3 {} {} {}", f[0], f[1], f[2]);
        }
        return Ok(h.into_bytes());
    }
    let per_vertex = 24 + if colors.is_some() { 3 } else { 0 } + 8 * scalars.len();
    let mut out =
        Vec::with_capacity(h.len() + per_vertex * mesh.vertex_count() + 13 * mesh.face_count());
    out.extend_from_slice(h.as_bytes());
    for (i, p) in mesh.positions().iter().enumerate() {
        for c in [p.x, p.y, p.z] {
            out.extend_from_slice(&c.to_le_bytes());
        }
        if let Some(c) = colors {
            out.extend_from_slice(&c[i]);
        }
        for s in scalars {
            out.extend_from_slice(&s.values[i].to_le_bytes());
        }
    }
    for f in mesh.faces() {
        out.push(3);
        for &v in f {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    Ok(out)
}
