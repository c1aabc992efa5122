//! `gnathos landmarks convert|check`: landmark files on their own (no mesh needed to convert).

use std::path::PathBuf;

use gnathos_pipeline::landmarks::{
    check, convert, CheckFileOptions, CheckOptions, ConvertOptions, Frame, Units,
};

use crate::output::{outln, print_json, print_notes};

/// Arguments of `gnathos landmarks`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Sub,
}

#[derive(clap::Subcommand)]
enum Sub {
    /// Convert a landmark file between formats, frames (RAS/LPS) and units.
    Convert(ConvertArgs),
    /// Check a landmark file: ids against a scheme, frame and units, distances to a mesh.
    Check(CheckArgs),
}

/// Arguments of `gnathos landmarks convert`.
#[derive(clap::Args)]
#[command(
    after_help = "The output format follows OUT's extension: .json (gnathos), .mrk.json (3D Slicer markups),\n\
.fcsv (Slicer 5, 16 fields), .csv, .pts, .tps, .txt (Morphologika). Missing landmarks stay\n\
missing (Slicer: positionStatus \"missing\"; fcsv: status; TPS/.pts: as the format marks them).\n\
Converting to another frame negates x and y (RAS <-> LPS); units are scaled. Nothing is\n\
assumed: a file that declares no frame or units (TPS, .pts, Morphologika, CSV) needs\n\
--from-frame / --from-units before it can be converted. The output is written atomically.\n\n\
Examples:\n  gnathos landmarks convert jaw.mrk.json jaw.fcsv\n  gnathos landmarks convert jaw.fcsv jaw_lps.mrk.json --to-frame LPS\n  gnathos landmarks convert class.tps class_mm.tps --from-units cm --to-units mm\n  cat jaw.fcsv | gnathos landmarks convert - - --input-format fcsv --format mrk-json > jaw.mrk.json"
)]
pub struct ConvertArgs {
    /// Input landmark file (any format gnathos reads; `-`: standard input).
    pub input: PathBuf,
    /// Output landmark file (`-`: standard output).
    pub output: PathBuf,
    /// Frame to write: RAS or LPS (default: keep the file's).
    #[arg(long, value_name = "RAS|LPS")]
    pub to_frame: Option<Frame>,
    /// Units to write: mm, cm, m or um (default: keep the file's).
    #[arg(long, value_name = "UNITS")]
    pub to_units: Option<Units>,
    /// The input's frame, for files that declare none.
    #[arg(long, value_name = "RAS|LPS")]
    pub from_frame: Option<Frame>,
    /// The input's units, for files that declare none.
    #[arg(long, value_name = "UNITS")]
    pub from_units: Option<Units>,
    /// Convert only this specimen of a multi-specimen file (name or 1-based index).
    #[arg(long, value_name = "NAME|INDEX")]
    pub specimen: Option<String>,
    /// Format of OUTPUT given as `-` (standard output; the printed results then go to
    /// stderr): json, mrk-json, fcsv, csv, csv-wide, pts, morphologika or tps (default json).
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Format of INPUT given as `-` (standard input); JSON is recognised without it.
    #[arg(long, value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Print what was done as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `gnathos landmarks check`.
#[derive(clap::Args)]
#[command(
    after_help = "Checks every set of the file (or --specimen): the file parses; with --scheme, every scheme\n\
id is there once (duplicates, unknown and absent ids are named with their line or JSON path;\n\
files without ids — TPS, Morphologika, Morpho's S0000 names — need --ids-in-scheme-order);\n\
with --mesh, frame and units are converted to the mesh's and each landmark's distance to the\n\
surface is measured. Exit code 1 when any check fails.\n\n\
Examples:\n  gnathos landmarks check jaw.mrk.json\n  gnathos landmarks check class.tps --scheme paper31 --ids-in-scheme-order --json\n  gnathos landmarks check jaw.fcsv --mesh jaw.ply --allow-missing"
)]
pub struct CheckArgs {
    /// The landmark file.
    pub input: PathBuf,
    /// Landmark scheme: `paper31` or a scheme TOML file.
    #[arg(long, default_value = "paper31")]
    pub scheme: String,
    /// Do not check ids against a scheme.
    #[arg(long, conflicts_with_all = ["allow_missing", "ids_in_scheme_order"])]
    pub no_scheme: bool,
    /// The mesh the landmarks were placed on.
    #[arg(long)]
    pub mesh: Option<PathBuf>,
    /// Check only this specimen (name or 1-based index).
    #[arg(long, value_name = "NAME|INDEX")]
    pub specimen: Option<String>,
    /// Scheme ids absent from the file are listed, not problems.
    #[arg(long)]
    pub allow_missing: bool,
    /// Name the landmarks of a file without ids with the scheme's ids, in order.
    #[arg(long)]
    pub ids_in_scheme_order: bool,
    /// Landmarks farther than this from the mesh surface are problems (mm).
    #[arg(long, default_value_t = 5.0)]
    pub max_offset: f64,
    /// Format of the input given as `-` (standard input): a landmark format for the file
    /// (JSON is recognised without it) or a mesh format for --mesh.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `landmarks`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        Sub::Convert(a) => run_convert(a),
        Sub::Check(a) => run_check(a),
    }
}

fn run_convert(args: ConvertArgs) -> anyhow::Result<()> {
    crate::output::streams(
        &[("INPUT", Some(&args.input))],
        &[("OUTPUT", Some(&args.output))],
        args.input_format.as_deref(),
        args.format.as_deref(),
    )?;
    let report = convert(&ConvertOptions {
        input: args.input,
        output: args.output,
        to_frame: args.to_frame,
        to_units: args.to_units,
        from_frame: args.from_frame,
        from_units: args.from_units,
        specimen: args.specimen,
    })?;
    print_notes(&report.notes);
    if args.json {
        return print_json(&report);
    }
    for (k, s) in report.sets.iter().enumerate() {
        outln!(
            "set {}{}: {} landmarks ({} missing): {}",
            k + 1,
            s.name
                .as_deref()
                .map(|n| format!(" '{n}'"))
                .unwrap_or_default(),
            s.landmarks,
            s.missing,
            s.conversion.note()
        );
    }
    outln!("-> {} ({})", report.output, report.output_format);
    Ok(())
}

fn run_check(args: CheckArgs) -> anyhow::Result<()> {
    crate::output::streams(
        &[
            ("the landmark file", Some(&args.input)),
            ("--mesh", args.mesh.as_deref()),
        ],
        &[],
        args.format.as_deref(),
        None,
    )?;
    let report = check(&CheckFileOptions {
        input: args.input,
        scheme: (!args.no_scheme).then_some(args.scheme),
        mesh: args.mesh,
        specimen: args.specimen,
        check: CheckOptions {
            allow_missing: args.allow_missing,
            ids_in_scheme_order: args.ids_in_scheme_order,
        },
        max_offset: args.max_offset,
    })?;
    print_notes(&report.notes);
    if args.json {
        print_json(&report)?;
    } else {
        outln!(
            "{} ({}): {} set{}{}",
            report.file,
            report.format.as_deref().unwrap_or("unknown format"),
            report.sets_in_file,
            if report.sets_in_file == 1 { "" } else { "s" },
            report
                .scheme
                .as_deref()
                .map(|s| format!(", scheme {s}"))
                .unwrap_or_default()
        );
        for s in &report.sets {
            outln!(
                "  set {}{}: {} landmarks, {} placed, frame {}, units {}{}{}",
                s.index,
                s.name
                    .as_deref()
                    .map(|n| format!(" '{n}'"))
                    .unwrap_or_default(),
                s.landmarks,
                s.placed,
                s.frame
                    .map(|f| f.to_string())
                    .unwrap_or("not declared".into()),
                s.units
                    .map(|u| u.to_string())
                    .unwrap_or("not declared".into()),
                s.max_offset_mm
                    .map(|d| format!(", largest distance to the surface {d:.3} mm"))
                    .unwrap_or_default(),
                if s.ok { ": ok" } else { "" }
            );
            for m in &s.marked_missing {
                outln!(
                    "    marked missing: {}{}",
                    m.id,
                    m.place
                        .as_ref()
                        .map(|p| format!(" ({p})"))
                        .unwrap_or_default()
                );
            }
            if !s.absent.is_empty() {
                outln!("    absent: {}", s.absent.join(", "));
            }
            for p in &s.problems {
                outln!("    problem: {p}");
            }
        }
    }
    if !report.ok {
        let n: usize = report.sets.iter().map(|s| s.problems.len()).sum();
        let message = format!(
            "{}: {n} problem{} (listed above)",
            report.file,
            if n == 1 { "" } else { "s" }
        );
        // With --json the report on stdout already says what is wrong.
        return Err(crate::output::Reported(message).into());
    }
    Ok(())
}
