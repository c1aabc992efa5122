//! `gnathos convert IN OUT`: change format, weld, clean.

use std::path::PathBuf;

use anyhow::Context;
use gnathos_io::{MeshFormat, WriteOptions};
use gnathos_mesh::summary::DEGENERATE_REL_AREA;
use serde::Serialize;

use crate::output::print_json;

/// Arguments of `gnathos convert`.
#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  gnathos convert scan.stl scan.ply --weld-tol 0.001\n  gnathos convert jaw.obj jaw.glb --largest-component --drop-degenerate\n\nThe output is written atomically: an existing OUT is replaced only once the new file is complete."
)]
pub struct Args {
    /// Input mesh (STL, PLY, OBJ, OFF, GLB).
    pub input: PathBuf,
    /// Output mesh; the format follows the extension unless --format is given.
    pub output: PathBuf,
    /// Output format, overriding the extension: stl, ply, obj, off, glb.
    #[arg(long)]
    pub format: Option<MeshFormat>,
    /// Merge vertices closer than this distance (mm); 0 merges exactly coincident ones.
    #[arg(long, value_name = "MM")]
    pub weld_tol: Option<f64>,
    /// Remove zero-area faces and faces with a repeated vertex.
    #[arg(long)]
    pub drop_degenerate: bool,
    /// Keep only the connected component with the most faces.
    #[arg(long)]
    pub largest_component: bool,
    /// Write text instead of binary where the format has both (PLY, STL).
    #[arg(long)]
    pub ascii: bool,
    /// Print what was done as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Report {
    input: String,
    output: String,
    format: String,
    vertices_in: usize,
    faces_in: usize,
    welded_vertices: usize,
    degenerate_faces_removed: usize,
    component_faces_removed: usize,
    vertices_out: usize,
    faces_out: usize,
}

/// Runs `convert`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(t) = args.weld_tol {
        anyhow::ensure!(
            t.is_finite() && t >= 0.0,
            "--weld-tol must be a non-negative number of millimetres, got {t}"
        );
    }
    let format = match args.format {
        Some(f) => f,
        None => MeshFormat::from_path(&args.output).with_context(|| {
            format!(
                "cannot tell the output format from '{}': use an extension .stl .ply .obj .off .glb, or --format",
                args.output.display()
            )
        })?,
    };
    let file = gnathos_io::read_mesh(&args.input)
        .with_context(|| format!("cannot convert {}", args.input.display()))?;
    let mut mesh = file.mesh;
    let (vertices_in, faces_in) = (mesh.vertex_count(), mesh.face_count());
    let mut report = Report {
        input: args.input.display().to_string(),
        output: args.output.display().to_string(),
        format: format.to_string(),
        vertices_in,
        faces_in,
        welded_vertices: 0,
        degenerate_faces_removed: 0,
        component_faces_removed: 0,
        vertices_out: 0,
        faces_out: 0,
    };
    if let Some(t) = args.weld_tol {
        let (m, r) = mesh.weld_vertices(t);
        report.welded_vertices = r.vertices_removed;
        mesh = m;
    }
    if args.drop_degenerate {
        let (m, r) = mesh.drop_degenerate_faces(DEGENERATE_REL_AREA);
        report.degenerate_faces_removed = r.faces_removed;
        mesh = m;
    }
    if args.largest_component {
        let (m, r) = mesh.largest_component();
        report.component_faces_removed = r.faces_removed;
        mesh = m;
    }
    report.vertices_out = mesh.vertex_count();
    report.faces_out = mesh.face_count();
    let opts = WriteOptions {
        format: Some(format),
        ascii: args.ascii,
        ..WriteOptions::default()
    };
    gnathos_io::write_mesh(&args.output, &mesh, &opts)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    if args.json {
        return print_json(&report);
    }
    println!(
        "{} ({} vertices, {} faces) -> {} ({} vertices, {} faces, {})",
        report.input,
        report.vertices_in,
        report.faces_in,
        report.output,
        report.vertices_out,
        report.faces_out,
        report.format
    );
    if report.welded_vertices > 0 {
        println!("  welded {} vertices", report.welded_vertices);
    }
    if report.degenerate_faces_removed > 0 {
        println!(
            "  removed {} degenerate faces",
            report.degenerate_faces_removed
        );
    }
    if report.component_faces_removed > 0 {
        println!(
            "  removed {} faces outside the largest component",
            report.component_faces_removed
        );
    }
    Ok(())
}
