//! `gnathos landmark MESH --templates DIR|MANIFEST -o OUT [--scheme paper31] [--json]`: place a
//! scheme's landmarks on a mesh automatically from several templates (meshes with landmarks):
//! feature-based global alignment (no initial pose), scaled ICP, non-rigid CPD, normal-matching
//! refinement, geometric median per landmark with its spread as the confidence.

use std::path::PathBuf;

use gnathos_pipeline::landmark::{landmark, LandmarkJobOptions, LandmarkOutput};

use crate::output::{print_json, print_notes, CliProgress};

/// Output arguments shared by `gnathos landmark` and `gnathos transfer-landmarks`.
#[derive(clap::Args)]
pub struct OutputArgs {
    /// Output landmark file; the format follows the extension unless --format is given.
    /// OUT.provenance.json (method, templates, options, registration) is written beside it
    /// (`-`: standard output, with --format; no provenance sidecar then, the results go to
    /// stderr).
    #[arg(
        short = 'o',
        long = "output",
        visible_alias = "out",
        value_name = "OUT"
    )]
    pub output: PathBuf,
    /// Output format name (json, csv-long, csv-wide, mrk-json, fcsv, pts, morphologika, tps).
    #[arg(long, value_name = "FMT")]
    pub format: Option<String>,
    /// Name of the landmark set in the output (default: the mesh's file stem).
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// Label the output with this frame (RAS or LPS) without changing coordinates: needed by
    /// formats that must declare one (mrk-json) and by study manifests; the mesh's own frame
    /// is used as is, so only declare it when you accept that.
    #[arg(long, value_name = "FRAME")]
    pub declare_frame: Option<String>,
}

impl From<OutputArgs> for LandmarkOutput {
    fn from(a: OutputArgs) -> Self {
        LandmarkOutput {
            output: a.output,
            format: a.format,
            name: a.name,
            declare_frame: a.declare_frame,
        }
    }
}

/// Arguments of `gnathos landmark`.
#[derive(clap::Args)]
#[command(after_help = "Templates (--templates):\n  \
a study manifest (study.toml) or a folder holding one (what `gnathos synth` writes): every\n  \
specimen is a template, with its truth landmarks, else its first observation;\n  \
any other folder: each mesh X.ply|stl|obj|off|glb with one landmark file X.* beside it.\n\n\
Writes OUT in the format of its extension and OUT.provenance.json beside it (method,\n\
templates, per-landmark spread and warnings). The mesh may be in any pose and frame; the output\n\
is in the mesh's own frame (label it with --declare-frame when you know it).\n\
A landmark whose templates disagree by more than --spread-warning mm is flagged: check it.\n\n\
Example:\n  gnathos synth --out tpl --specimens 4 --seed 1\n  \
gnathos landmark jaw.ply --templates tpl -o jaw.mrk.json --declare-frame RAS")]
pub struct Args {
    /// The mesh that receives the landmarks (`-`: standard input, with --input-format).
    #[arg(value_name = "MESH")]
    pub mesh: PathBuf,
    /// Folder of templates or a study manifest (see below).
    #[arg(long, value_name = "DIR|MANIFEST")]
    pub templates: PathBuf,
    #[command(flatten)]
    pub out: OutputArgs,
    /// Landmark scheme: `paper31` or a scheme TOML file; the output holds its ids in order.
    #[arg(long, value_name = "SCHEME", default_value = "paper31")]
    pub scheme: String,
    /// Format of MESH given as `-` (standard input): stl, ply, obj, off or glb.
    #[arg(long, value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Flag landmarks whose spread between templates exceeds this, mm.
    #[arg(long, value_name = "MM", default_value_t = 3.0)]
    pub spread_warning: f64,
    /// Seed of the random alignment draws (same seed, same output).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Register each template onto the mesh only, not also the mesh onto each template (about a
    /// third faster; the two-way registration is more accurate, see docs/landmarks.md).
    #[arg(long)]
    pub no_backward: bool,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `landmark`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::output::streams(
        &[("MESH", Some(&args.mesh))],
        &[("--output", Some(&args.out.output))],
        args.input_format.as_deref(),
        args.out.format.as_deref(),
    )?;
    let report = landmark(
        &LandmarkJobOptions {
            mesh: args.mesh,
            templates: args.templates,
            out: args.out.into(),
            scheme: args.scheme,
            spread_warning: args.spread_warning,
            seed: args.seed,
            no_backward: args.no_backward,
        },
        &CliProgress::new(args.json),
    )?;
    print_notes(&report.notes);
    if args.json {
        return print_json(&report);
    }
    for t in &report.templates {
        println!(
            "template {}: scale {:.3}, surface RMS {:.2} mm (similarity) / {:.2} mm (deformed){}",
            t.template,
            t.scale,
            t.similarity_rms,
            t.deformed_rms,
            if t.rejected { ", left out" } else { "" }
        );
    }
    let placed = report
        .landmarks
        .iter()
        .filter(|l| l.position.is_some())
        .count();
    let flagged: Vec<&str> = report
        .landmarks
        .iter()
        .filter(|l| l.warning)
        .map(|l| l.id.as_str())
        .collect();
    println!(
        "{placed} of {} {} landmarks placed, mean spread {:.2} mm -> {} (provenance {})",
        report.landmarks.len(),
        report.scheme,
        report.mean_spread,
        report.output,
        report.provenance
    );
    if !flagged.is_empty() {
        println!("high spread (check these): {}", flagged.join(", "));
    }
    if let Some(s) = &report.side_check {
        println!("side check: {}", s.message);
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
