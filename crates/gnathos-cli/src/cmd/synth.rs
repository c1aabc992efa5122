//! `gnathos synth --out DIR`: a synthetic class of mandibles with truth and observer landmarks.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context;
use gnathos_io::landmarks::{write_landmarks, LandmarkFormat, NamedLandmarkSet};
use gnathos_synth::{
    generate, simulate_observers, ClassSpec, GenerateOptions, ObserverSpec, Specimen,
};
use serde::Serialize;

use crate::output::{print_json, progress};

/// Arguments of `gnathos synth`.
#[derive(clap::Args, Clone)]
#[command(
    after_help = "Writes DIR/study.toml (the study manifest `gnathos study` and `gnathos validate` read), \
DIR/meshes/S<i>.ply, DIR/landmarks/S<i>.truth.json and S<i>.O<k>.s<j>.json (gnathos landmark JSON, RAS, mm), \
DIR/params/S<i>.json (the generator parameters of each specimen).\n\nThe same seed gives the same bytes on any machine.\n\nExample:\n  gnathos synth --out class --specimens 5 --observers 3 --sessions 2 --seed 7"
)]
pub struct Args {
    /// Output folder (created if missing; files in it are replaced).
    #[arg(long)]
    pub out: PathBuf,
    /// Seed of the class sampler and the simulated observers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of specimens drawn from the class (adult male 16–24, the paper's group).
    #[arg(long, default_value_t = 3)]
    pub specimens: usize,
    /// Number of simulated observers.
    #[arg(long, default_value_t = 2)]
    pub observers: usize,
    /// Sessions per observer.
    #[arg(long, default_value_t = 2)]
    pub sessions: u32,
    /// Target vertex count of each mesh (the paper's digitizations have about 23.5k).
    #[arg(long, default_value_t = 23_500)]
    pub vertices: usize,
    /// Print a summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// What `synth` wrote.
#[derive(Serialize)]
pub struct SynthReport {
    /// The manifest path.
    pub manifest: String,
    /// Per specimen: id, mesh path, counts.
    pub specimens: Vec<SpecimenReport>,
}

/// One written specimen.
#[derive(Serialize)]
pub struct SpecimenReport {
    /// Specimen id.
    pub id: String,
    /// Mesh file.
    pub mesh: String,
    /// Vertex count.
    pub vertices: usize,
    /// Face count.
    pub faces: usize,
    /// Global size factor drawn.
    pub size: f64,
}

/// Runs `synth`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let report = write_class(&args)?;
    if args.json {
        return print_json(&report);
    }
    for s in &report.specimens {
        println!(
            "{}: {} ({} vertices, {} faces, size {:.3})",
            s.id, s.mesh, s.vertices, s.faces, s.size
        );
    }
    println!("study manifest: {}", report.manifest);
    Ok(())
}

/// Generates the class and writes every file; used by `demo` too.
pub fn write_class(args: &Args) -> anyhow::Result<SynthReport> {
    anyhow::ensure!(args.specimens >= 1, "--specimens must be at least 1");
    anyhow::ensure!(args.observers >= 1, "--observers must be at least 1");
    anyhow::ensure!(args.sessions >= 1, "--sessions must be at least 1");
    let out = &args.out;
    for sub in ["meshes", "landmarks", "params"] {
        std::fs::create_dir_all(out.join(sub))
            .with_context(|| format!("cannot create {}", out.join(sub).display()))?;
    }
    let class = ClassSpec::adult_male_16_24();
    let params = class.sample(args.specimens, args.seed);
    let opts = GenerateOptions {
        target_vertices: args.vertices,
        ..GenerateOptions::default()
    };
    let spec = ObserverSpec {
        observers: args.observers,
        sessions: args.sessions,
        ..ObserverSpec::default()
    };
    let bar = progress(args.quiet, args.specimens as u64, "synthesizing mandibles");
    let mut manifest = String::new();
    writeln!(
        manifest,
        "# Synthetic class written by `gnathos synth` (seed {}).",
        args.seed
    )?;
    writeln!(manifest, "name = \"{} (seed {})\"", class.name, args.seed)?;
    writeln!(
        manifest,
        "scheme = \"paper31\"\nunits = \"mm\"\nframe = \"RAS\""
    )?;
    let mut specimens = Vec::new();
    for (i, p) in params.iter().enumerate() {
        let id = format!("S{}", i + 1);
        let specimen: Specimen =
            generate(p, &opts).with_context(|| format!("generating specimen {id}"))?;
        let mesh_rel = format!("meshes/{id}.ply");
        gnathos_io::write_mesh(
            &out.join(&mesh_rel),
            &specimen.mesh,
            &gnathos_io::WriteOptions {
                comments: vec![format!(
                    "gnathos synthetic mandible {id}, seed {}",
                    args.seed
                )],
                ..Default::default()
            },
        )?;
        let truth_rel = format!("landmarks/{id}.truth.json");
        write_set(&out.join(&truth_rel), &id, &specimen.truth)?;
        let params_rel = format!("params/{id}.json");
        gnathos_io::write_atomic(
            &out.join(&params_rel),
            (serde_json::to_string_pretty(&specimen.params)? + "\n").as_bytes(),
        )?;
        writeln!(
            manifest,
            "\n[[specimens]]\nid = \"{id}\"\nmesh = \"{mesh_rel}\"\ntruth = \"{truth_rel}\"\nparameters = \"{params_rel}\""
        )?;
        let observer_seed = args
            .seed
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(i as u64 + 1);
        for obs in simulate_observers(&specimen, &spec, observer_seed) {
            let rel = format!("landmarks/{id}.{}.s{}.json", obs.observer, obs.session);
            write_set(&out.join(&rel), &id, &obs.landmarks)?;
            writeln!(
                manifest,
                "\n  [[specimens.observations]]\n  observer = \"{}\"\n  session = {}\n  landmarks = \"{rel}\"",
                obs.observer, obs.session
            )?;
        }
        specimens.push(SpecimenReport {
            id,
            mesh: out.join(&mesh_rel).display().to_string(),
            vertices: specimen.mesh.vertex_count(),
            faces: specimen.mesh.face_count(),
            size: p.size,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let manifest_path = out.join("study.toml");
    gnathos_io::write_atomic(&manifest_path, manifest.as_bytes())?;
    Ok(SynthReport {
        manifest: manifest_path.display().to_string(),
        specimens,
    })
}

fn write_set(path: &Path, id: &str, set: &gnathos_mesh::LandmarkSet) -> anyhow::Result<()> {
    write_landmarks(
        path,
        &[NamedLandmarkSet::new(Some(id.to_string()), set.clone())],
        LandmarkFormat::GnathosJson,
    )?;
    Ok(())
}
