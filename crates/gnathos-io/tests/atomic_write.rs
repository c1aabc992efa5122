//! `write_atomic` / `write_mesh`: a failing write never leaves an existing file
//! half-overwritten, and leaves no temporary file behind.

use gnathos_io::{read_mesh, write_atomic, write_mesh, MeshFormat, WriteError, WriteOptions};
use gnathos_mesh::TriMesh;

fn tri() -> TriMesh {
    TriMesh::from_arrays(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2]],
    )
    .unwrap()
}

fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn successful_write_replaces_the_file_whole() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.ply");
    std::fs::write(&path, b"old contents").unwrap();
    write_mesh(&path, &tri(), &WriteOptions::default()).unwrap();
    assert_eq!(
        read_mesh(&path).unwrap().mesh.positions(),
        tri().positions()
    );
    assert_eq!(entries(dir.path()), vec!["m.ply".to_string()]);
}

#[test]
fn failing_encode_leaves_old_file_intact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.ply");
    std::fs::write(&path, b"old contents").unwrap();
    let mut bad = tri();
    bad.set_scalar("has space", vec![0.0; 3]).unwrap();
    let e = write_mesh(&path, &bad, &WriteOptions::default()).unwrap_err();
    assert!(matches!(e, WriteError::InvalidScalarName { .. }));
    let empty = TriMesh::from_arrays(&[[0.0; 3]], &[]).unwrap();
    assert!(matches!(
        write_mesh(&path, &empty, &WriteOptions::default()),
        Err(WriteError::EmptyMesh { .. })
    ));
    assert_eq!(std::fs::read(&path).unwrap(), b"old contents");
    assert_eq!(entries(dir.path()), vec!["m.ply".to_string()]);
}

#[test]
fn failing_rename_leaves_target_intact_and_no_temp_file() {
    // The target is a non-empty directory: the temp file is written and fsynced, then the
    // rename fails; the directory and its content must be untouched and the temp removed.
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.stl");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("keep.txt"), b"keep").unwrap();
    let e = write_atomic(&target, b"new bytes").unwrap_err();
    assert!(matches!(e, WriteError::Io { .. }), "{e}");
    assert!(e.to_string().contains("out.stl"));
    assert_eq!(std::fs::read(target.join("keep.txt")).unwrap(), b"keep");
    assert_eq!(entries(dir.path()), vec!["out.stl".to_string()]);
}

#[test]
fn missing_folder_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no/such/dir/m.obj");
    assert!(matches!(
        write_mesh(&path, &tri(), &WriteOptions::default()),
        Err(WriteError::Io { .. })
    ));
}

#[test]
fn format_override_and_unknown_extension() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.dat");
    assert!(matches!(
        write_mesh(&path, &tri(), &WriteOptions::default()),
        Err(WriteError::UnknownFormat { .. })
    ));
    let opts = WriteOptions {
        format: Some(MeshFormat::Off),
        ..WriteOptions::default()
    };
    write_mesh(&path, &tri(), &opts).unwrap();
    assert!(std::fs::read_to_string(&path).unwrap().starts_with("OFF\n"));
}
