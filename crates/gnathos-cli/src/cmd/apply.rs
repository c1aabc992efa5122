//! `gnathos apply TRANSFORM MESH… -o DIR [--glb-scene OUT.glb]`: carry a mandible's scaling or
//! registration over to companion anatomy (airway, trachea, larynx) and export them together
//! (paper §6, augmented reality).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use gnathos_fit::{Tps, Transform, Warp};
use serde::Serialize;

use crate::cmd::compare::read;
use crate::output::print_json;

/// Arguments of `gnathos apply`.
#[derive(clap::Args)]
#[command(
    after_help = "TRANSFORM is a file written by `gnathos scale --transform` or `gnathos register --transform`:\n\
a 4x4 target_from_source matrix (JSON, mm) or thin-plate spline coefficients. Each MESH is\n\
transformed and written to DIR under its own file name (format kept). A mirroring transform\n\
reverses the triangle winding so normals stay outward.\n\n\
--glb-scene writes every transformed mesh into one glTF binary scene, one named node per mesh\n\
(node name = file stem, e.g. airway). glTF is in metres: the GLB is scaled from mm by 0.001,\n\
so it opens at true size in AR viewers. Put the mandible first to have it in the scene too.\n\n\
Examples:\n  gnathos apply t.json airway.ply trachea.stl -o moved/\n  gnathos apply t.json mandible.ply airway.ply larynx.ply -o moved/ --glb-scene patient.glb"
)]
pub struct Args {
    /// Transform file (4x4 JSON or TPS coefficients JSON).
    pub transform: PathBuf,
    /// Meshes to transform.
    #[arg(required = true, value_name = "MESH")]
    pub meshes: Vec<PathBuf>,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: PathBuf,
    /// Also write all transformed meshes as one GLB scene (metres), nodes named by file stem.
    #[arg(long, value_name = "OUT.glb")]
    pub glb_scene: Option<PathBuf>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Reads a transform file: a 4×4 transform, or TPS coefficients.
pub(crate) fn read_warp(path: &Path) -> anyhow::Result<Warp> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading transform {}", path.display()))?;
    let origin = path.display().to_string();
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "{origin}: line {} column {}: not JSON ({e}); expected a transform written by gnathos scale/register",
            e.line(),
            e.column()
        )
    })?;
    if value.get("matrix").is_some() {
        Ok(Warp::Linear(Transform::from_json_str(&text, &origin)?))
    } else {
        Ok(Warp::Tps(Tps::from_json_str(&text, &origin)?))
    }
}

#[derive(Serialize)]
struct Written {
    input: String,
    output: String,
    node: String,
    vertices: usize,
    faces: usize,
}

#[derive(Serialize)]
struct Report {
    transform: String,
    kind: String,
    meshes: Vec<Written>,
    glb_scene: Option<String>,
    glb_scale_to_metres: Option<f64>,
}

/// Runs `apply`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let warp = read_warp(&args.transform)?;
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    let mut names = std::collections::HashSet::new();
    let mut moved = Vec::new();
    let mut written = Vec::new();
    for path in &args.meshes {
        let Some(file_name) = path.file_name() else {
            bail!("{}: not a file name", path.display());
        };
        if !names.insert(file_name.to_os_string()) {
            bail!(
                "{}: two meshes share the file name {}; they would overwrite each other in {}",
                path.display(),
                file_name.to_string_lossy(),
                args.output.display()
            );
        }
        let mesh = read(path, "a mesh")?;
        let out_mesh = warp
            .apply_to_mesh(&mesh)
            .with_context(|| format!("transforming {}", path.display()))?;
        let out = args.output.join(file_name);
        if std::fs::canonicalize(&out).ok() == std::fs::canonicalize(path).ok() && out.exists() {
            bail!(
                "{}: the output would overwrite the input; choose another -o DIR",
                path.display()
            );
        }
        gnathos_io::write_mesh(&out, &out_mesh, &gnathos_io::WriteOptions::default())?;
        let node = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "mesh".into());
        written.push(Written {
            input: path.display().to_string(),
            output: out.display().to_string(),
            node: node.clone(),
            vertices: out_mesh.vertex_count(),
            faces: out_mesh.face_count(),
        });
        moved.push((node, out_mesh));
    }
    if let Some(glb) = &args.glb_scene {
        let mut metres: Vec<(String, gnathos_mesh::TriMesh)> = Vec::with_capacity(moved.len());
        for (n, m) in &moved {
            let mut m = m.clone();
            m.clear_scalars();
            m.map_positions(|p| p * 0.001)
                .with_context(|| format!("scaling {n} to metres"))?;
            m.set_units(Some(gnathos_mesh::Units::M));
            metres.push((n.clone(), m));
        }
        let parts: Vec<(&str, &gnathos_mesh::TriMesh)> =
            metres.iter().map(|(n, m)| (n.as_str(), m)).collect();
        let bytes = gnathos_io::encode_glb_scene(&parts)?;
        gnathos_io::write_atomic(glb, &bytes)?;
    }
    let report = Report {
        transform: args.transform.display().to_string(),
        kind: match &warp {
            Warp::Linear(t) => t.kind.as_str().to_string(),
            Warp::Tps(_) => "tps".into(),
        },
        meshes: written,
        glb_scene: args.glb_scene.as_ref().map(|p| p.display().to_string()),
        glb_scale_to_metres: args.glb_scene.as_ref().map(|_| 0.001),
    };
    if args.json {
        print_json(&report)?;
    } else {
        for w in &report.meshes {
            println!("{} -> {}", w.input, w.output);
        }
        if let Some(g) = &report.glb_scene {
            println!(
                "GLB scene {g}: {} nodes ({}), scaled mm -> m by 0.001",
                report.meshes.len(),
                report
                    .meshes
                    .iter()
                    .map(|w| w.node.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    Ok(())
}
