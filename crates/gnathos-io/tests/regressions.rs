//! Regression and feature tests, each named after what it guards. Inputs are hand-written
//! files whose meaning is read off the text (independent of our writers).

use gnathos_io::{read_mesh_bytes, Encoding, MeshFormat, ReadErrorKind};
use gnathos_mesh::{Frame, Units};

fn read(bytes: &[u8], format: MeshFormat) -> gnathos_io::MeshFile {
    read_mesh_bytes(bytes, format, "test".as_ref()).unwrap_or_else(|e| panic!("{e}"))
}

fn binary_stl(header: &[u8], tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut h = header.to_vec();
    h.resize(80, 0);
    h.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        h.extend_from_slice(&[0u8; 12]);
        for c in t {
            for x in c {
                h.extend_from_slice(&x.to_le_bytes());
            }
        }
        h.extend_from_slice(&[0, 0]);
    }
    h
}

const TET: [[[f32; 3]; 3]; 4] = [
    [[0., 0., 0.], [0., 1., 0.], [1., 0., 0.]],
    [[0., 0., 0.], [1., 0., 0.], [0., 0., 1.]],
    [[0., 0., 0.], [0., 0., 1.], [0., 1., 0.]],
    [[1., 0., 0.], [0., 1., 0.], [0., 0., 1.]],
];

#[test]
fn stl_binary_header_starting_with_solid() {
    let bytes = binary_stl(b"solid exported by a CAD tool SPACE=LPS UNITS=MM", &TET);
    let f = read(&bytes, MeshFormat::Stl);
    assert_eq!(f.info.encoding, Encoding::BinaryLittleEndian);
    assert_eq!(f.mesh.face_count(), 4);
    // A tetrahedron has 4 distinct corners: 12 corners weld to 4, closed.
    assert_eq!(f.mesh.vertex_count(), 4);
    assert_eq!(f.info.welded_vertices, 8);
    assert!(f.mesh.topology().boundary_loops().is_empty());
    assert_eq!(f.info.space, Some(Frame::Lps));
    assert_eq!(f.info.units, Some(Units::Mm));
}

#[test]
fn stl_binary_welds_negative_zero_with_zero() {
    let mut t = TET;
    t[1][0] = [-0.0, 0.0, -0.0];
    let f = read(&binary_stl(b"x", &t), MeshFormat::Stl);
    assert_eq!(f.mesh.vertex_count(), 4);
}

#[test]
fn stl_ascii_with_mixed_line_endings_and_quad() {
    let text = "solid t SPACE=RAS\r\nfacet normal 0 0 1\router loop\n vertex 0 0 0\r\n vertex 1 0 0\r vertex 1 1 0\n vertex 0 1 0\nendloop\nendfacet\r\nendsolid t\n";
    let f = read(text.as_bytes(), MeshFormat::Stl);
    assert_eq!(f.info.encoding, Encoding::Ascii);
    assert_eq!(f.mesh.face_count(), 2);
    assert_eq!(f.mesh.vertex_count(), 4);
    assert_eq!(f.info.polygons_triangulated, 1);
    assert_eq!(f.info.space, Some(Frame::Ras));
}

#[test]
fn stl_binary_count_lying_below_file_size_is_read() {
    // Count 1 but two records: trailing bytes tolerated, one triangle read.
    let mut bytes = binary_stl(b"x", &TET[..2]);
    bytes[80..84].copy_from_slice(&1u32.to_le_bytes());
    let f = read(&bytes, MeshFormat::Stl);
    assert_eq!(f.mesh.face_count(), 1);
}

#[test]
fn ply_binary_big_endian_uint_lists_and_float_colors() {
    let mut b = b"ply\nformat binary_big_endian 1.0\ncomment SPACE=RAS\ncomment UNITS=mm\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty float red\nproperty float green\nproperty float blue\nproperty ushort quality\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n".to_vec();
    let verts = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    for (i, v) in verts.iter().enumerate() {
        for x in v {
            b.extend_from_slice(&f64::to_be_bytes(*x));
        }
        for c in [1.0f32, 0.5, 0.0] {
            b.extend_from_slice(&c.to_be_bytes());
        }
        b.extend_from_slice(&(i as u16 * 10).to_be_bytes());
    }
    b.extend_from_slice(&4u32.to_be_bytes());
    for i in [0u32, 1, 2, 3] {
        b.extend_from_slice(&i.to_be_bytes());
    }
    let f = read(&b, MeshFormat::Ply);
    assert_eq!(f.info.encoding, Encoding::BinaryBigEndian);
    assert_eq!(f.mesh.faces(), &[[0, 1, 2], [0, 2, 3]]);
    assert_eq!(f.info.polygons_triangulated, 1);
    assert_eq!(f.mesh.position(2).coords.as_slice(), &[1.0, 1.0, 0.0]);
    // 0.5 · 255 = 127.5 rounds to 128.
    assert_eq!(f.mesh.colors().unwrap()[0], [255, 128, 0]);
    assert_eq!(f.mesh.scalar("quality").unwrap(), &[0.0, 10.0, 20.0, 30.0]);
    assert_eq!(f.mesh.frame(), Some(Frame::Ras));
    assert_eq!(f.mesh.units(), Some(Units::Mm));
}

#[test]
fn ply_unknown_elements_and_properties_are_skipped() {
    let text = "ply\r\nformat ascii 1.0\r\nelement material 2\r\nproperty list uchar uchar name\r\nproperty float shine\r\nelement vertex 3\r\nproperty float x\r\nproperty list uchar float junk\r\nproperty float y\r\nproperty float z\r\nproperty uchar red\r\nproperty uchar green\r\nproperty uchar blue\r\nproperty uchar alpha\r\nelement face 1\r\nproperty uchar flags\r\nproperty list uchar int vertex_indices\r\nelement edge 1\r\nproperty int v1\r\nproperty int v2\r\nend_header\r\n2 65 66 0.5\r\n1 67 1.0\r\n0 2 1.5 2.5 0 0 10 20 30 255\r\n1 0 0 0 10 20 30 255\r\n0 0 1 0 10 20 30 255\r\n7 3 2 1 0\r\n0 1\r\n";
    let f = read(text.as_bytes(), MeshFormat::Ply);
    assert_eq!(f.mesh.faces(), &[[2, 1, 0]]);
    assert_eq!(f.mesh.vertex_count(), 3);
    assert_eq!(f.mesh.colors().unwrap()[2], [10, 20, 30]);
    assert!(f.mesh.scalars().is_empty());
    assert!(f.info.skipped.iter().any(|s| s.contains("material")));
    assert!(f.info.skipped.iter().any(|s| s.contains("edge")));
}

#[test]
fn ply_claiming_four_billion_vertices_errors_before_allocating() {
    let text = "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n";
    let e = read_mesh_bytes(text.as_bytes(), MeshFormat::Ply, "big.ply".as_ref()).unwrap_err();
    assert!(
        matches!(
            e.kind,
            ReadErrorKind::CountExceedsFile {
                claimed: 4_000_000_000,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn ply_face_with_huge_list_count_is_refused() {
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n".to_vec();
    b.extend_from_slice(&[0u8; 36]);
    b.extend_from_slice(&u32::MAX.to_le_bytes());
    b.extend_from_slice(&[0u8; 12]);
    let e = read_mesh_bytes(&b, MeshFormat::Ply, "list.ply".as_ref()).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::UnexpectedEof { .. }), "{e}");
}

#[test]
fn obj_all_index_forms_negative_indices_and_polygons() {
    let text = "# SPACE=LPS\nmtllib a.mtl\no jaw\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\ng part\ns off\nusemtl bone\nf 1 2/1 3//1\nf 1/1/1 3/1/1 4/1/1 # trailing comment\nf -4 -2 -1\nv 5 5 5 1.0\nf 5 1 2 3\n";
    let f = read(text.as_bytes(), MeshFormat::Obj);
    assert_eq!(
        f.mesh.faces(),
        &[[0, 1, 2], [0, 2, 3], [0, 2, 3], [4, 0, 1], [4, 1, 2]]
    );
    assert_eq!(f.info.polygons_triangulated, 1);
    assert_eq!(f.info.raw_face_count, 4);
    assert_eq!(f.mesh.frame(), Some(Frame::Lps));
    assert!(f.mesh.colors().is_none());
}

#[test]
fn obj_vertex_colours_kept_when_every_vertex_has_them() {
    let text = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n";
    let f = read(text.as_bytes(), MeshFormat::Obj);
    assert_eq!(
        f.mesh.colors().unwrap(),
        &[[255, 0, 0], [0, 255, 0], [0, 0, 255]]
    );
    let partial = "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n";
    assert!(read(partial.as_bytes(), MeshFormat::Obj)
        .mesh
        .colors()
        .is_none());
}

#[test]
fn off_comments_anywhere_counts_on_keyword_line_and_polygons() {
    let text = "# leading comment UNITS=cm\nOFF 5 2 0 # counts here\n\n0 0 0\n1 0 0 # a vertex\n# between\n1 1 0\n0 1 0\n2 2 2\n4 0 1 2 3\n3 4 0 1 255 0 0\n";
    let f = read(text.as_bytes(), MeshFormat::Off);
    assert_eq!(f.mesh.faces(), &[[0, 1, 2], [0, 2, 3], [4, 0, 1]]);
    assert_eq!(f.info.polygons_triangulated, 1);
    assert_eq!(f.mesh.units(), Some(Units::Cm));
}

#[test]
fn coff_integer_and_float_colours_and_noff_normals() {
    let ints = "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n";
    let f = read(ints.as_bytes(), MeshFormat::Off);
    assert_eq!(
        f.mesh.colors().unwrap(),
        &[[255, 0, 0], [0, 255, 0], [0, 0, 255]]
    );
    let floats = "COFF\n3 1 0\n0 0 0 1.0 0.0 0.0 1.0\n1 0 0 0.0 1.0 0.0 1.0\n0 1 0 0.0 0.0 1.0 1.0\n3 0 1 2\n";
    let g = read(floats.as_bytes(), MeshFormat::Off);
    assert_eq!(g.mesh.colors(), f.mesh.colors());
    let noff = "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
    let n = read(noff.as_bytes(), MeshFormat::Off);
    assert_eq!(n.mesh.face_count(), 1);
    assert!(n.mesh.colors().is_none());
}

#[test]
fn text_formats_reject_non_utf8_without_panicking() {
    for format in [
        MeshFormat::Obj,
        MeshFormat::Off,
        MeshFormat::Ply,
        MeshFormat::Stl,
    ] {
        let bytes = b"solid \xff\xfe\n\x80\x81\x82 v 0 0 0\n";
        let e = read_mesh_bytes(bytes, format, "bad".as_ref()).unwrap_err();
        assert!(
            matches!(
                e.kind,
                ReadErrorKind::NotUtf8
                    | ReadErrorKind::BadHeader { .. }
                    | ReadErrorKind::UnexpectedEof { .. }
                    | ReadErrorKind::CountExceedsFile { .. }
            ),
            "{format}: {e}"
        );
    }
}

#[test]
fn unknown_extension_is_a_typed_error() {
    let e = gnathos_io::read_mesh("mesh.xyz".as_ref()).unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::UnknownFormat { ref extension } if extension == "xyz"));
    assert_eq!("PLY".parse::<MeshFormat>().unwrap(), MeshFormat::Ply);
    assert_eq!(
        MeshFormat::from_path("a/b.GLB".as_ref()),
        Some(MeshFormat::Glb)
    );
}

/// Issue 11: an OBJ saved with a UTF-8 byte-order mark lost its first vertex (the BOM glued
/// to `v` made an unknown keyword), so face 1 then pointed at the wrong vertices.
#[test]
fn obj_with_utf8_bom_loses_no_vertex() {
    let text = "\u{feff}v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let m = gnathos_io::read_mesh_bytes(
        text.as_bytes(),
        gnathos_io::MeshFormat::Obj,
        "bom.obj".as_ref(),
    )
    .unwrap()
    .mesh;
    assert_eq!(m.vertex_count(), 3);
    assert_eq!(
        m.position(0),
        gnathos_mesh::nalgebra::Point3::new(0.0, 0.0, 0.0)
    );
    assert_eq!(m.face_count(), 1);
}

/// Issue 11: `\` at the end of an OBJ line continues it (OBJ specification); the reader
/// treated the rest as a new line and failed or dropped data.
#[test]
fn obj_backslash_line_continuation() {
    let text = "v 0 0 \\\n 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\\n3 \\\n  4\n# a comment ending in \\\nv 5 5 5\n";
    let m = gnathos_io::read_mesh_bytes(
        text.as_bytes(),
        gnathos_io::MeshFormat::Obj,
        "cont.obj".as_ref(),
    )
    .unwrap()
    .mesh;
    // 5 vertices (the comment's backslash continues nothing), one quad = 2 triangles.
    assert_eq!(m.vertex_count(), 5);
    assert_eq!(m.face_count(), 2);
    // An error inside a continued line names its first line.
    let bad = "v 0 0 0\nv 1 \\\n x 0\n";
    let e = gnathos_io::read_mesh_bytes(
        bad.as_bytes(),
        gnathos_io::MeshFormat::Obj,
        "b.obj".as_ref(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("line 2"), "{e}");
}

/// A byte-order mark before `OFF` is skipped too.
#[test]
fn off_with_utf8_bom() {
    let text = "\u{feff}OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let m = gnathos_io::read_mesh_bytes(
        text.as_bytes(),
        gnathos_io::MeshFormat::Off,
        "bom.off".as_ref(),
    )
    .unwrap()
    .mesh;
    assert_eq!((m.vertex_count(), m.face_count()), (3, 1));
}
