//! Fuzz the off reader: any bytes must give a mesh or a typed error, never a panic.
#![no_main]

use gnathos_io::{read_mesh_bytes, MeshFormat};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(file) = read_mesh_bytes(data, MeshFormat::Off, "fuzz.off".as_ref()) {
        // A successful read must give a valid mesh: touch every face.
        let n = file.mesh.vertex_count();
        assert!(file
            .mesh
            .faces()
            .iter()
            .flatten()
            .all(|&v| (v as usize) < n));
    }
});
