//! `gnathos`: the command-line front end. Thin: parsing, printing and exit codes here; every
//! command is one call into `gnathos-pipeline`, which holds the orchestration (and calls the
//! algorithm crates).
//!
//! Exit codes: 0 success; 1 the work failed (bad input file, impossible request — the
//! message says which file, where, and what was expected); 2 the command line itself was
//! wrong (unknown flag, missing argument). A closed stdout (`gnathos … | head -1`) ends the
//! command quietly with 0; a failed write (`> /dev/full`) is 1 naming standard output. With
//! `--json`, a failure is also printed on stdout as `{"schema": "gnathos/error/1", "error":
//! {"kind", "message", "file", "place"}}`.

mod cmd;
mod output;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// Landmark-based 3D morphometrics of mandibles: read and check meshes, measure
/// geodesic landmark distances, scale one mandible to another, compare surfaces.
///
/// Units are millimetres throughout; coordinate frames (RAS/LPS) are tracked and never
/// mixed silently. Every command that prints results accepts --json.
#[derive(Parser)]
#[command(name = "gnathos", version, about, long_about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Report what a mesh file holds: counts, size, topology, defects, a units guess.
    Inspect(cmd::inspect::Args),
    /// Convert a mesh between formats, optionally welding and cleaning it.
    Convert(cmd::convert::Args),
    /// Distance along the surface between two points, a path, or a distance field.
    Geodesic(cmd::geodesic::Args),
    /// Write a synthetic class of mandibles with truth and simulated observer landmarks.
    Synth(cmd::synth::Args),
    /// Pair lengths (geodesic and straight) and local ratios on one mandible.
    Measure(cmd::measure::Args),
    /// Mean marking of several observations of one specimen, snapped to its surface.
    Consensus(cmd::consensus::Args),
    /// The study: observer precision, local and global ratios, EDMA, figures.
    Study(cmd::study::Args),
    /// Predict every pair length from one measured reference length.
    Predict(cmd::predict::Args),
    /// Run the whole method on the built-in synthetic data set and write a report.
    Demo(cmd::demo::Args),
    /// Distances between two surfaces both ways: statistics, Hausdorff, colour map, CSV.
    Compare(cmd::compare::Args),
    /// Scale a mandible to another's size: uniform, growth, similarity, affine or TPS.
    Scale(cmd::scale::Args),
    /// Register a mandible onto another: Kabsch, the paper's chin-axis protocol, or ICP.
    Register(cmd::register::Args),
    /// Apply a saved transform to companion meshes (airway, trachea…); export a GLB scene.
    Apply(cmd::apply::Args),
    /// Scale, register and compare every ordered pair of a study with every method (Table 2).
    Validate(cmd::validate::Args),
    /// Place a template's landmarks on a mesh by registration and closest-point transfer.
    TransferLandmarks(cmd::transfer::Args),
    /// Place a scheme's landmarks automatically from several templates (FPFH, ICP, CPD, median).
    Landmark(cmd::landmark::Args),
    /// Interactive 3D view in one HTML file: distance map, landmarks, geodesic paths, AR.
    View(cmd::view::Args),
    /// Print a shell completion script: bash, zsh, fish, elvish or powershell.
    Completions(cmd::shell::CompletionsArgs),
    /// Print the man page (roff) of gnathos or of one subcommand.
    Manpage(cmd::shell::ManpageArgs),
    /// Landmark files on their own: convert (formats, RAS/LPS, units), check (scheme, mesh).
    Landmarks(cmd::landmarks::Args),
    /// Combine the part files of a sharded study or validation (`--shard K/N`) into its results.
    Merge(cmd::merge::Args),
    /// One HTML page from a study's and a validation's outputs (e.g. a merged cohort run).
    Report(cmd::report::Args),
}

/// Runs one subcommand.
fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Inspect(a) => cmd::inspect::run(a),
        Command::Convert(a) => cmd::convert::run(a),
        Command::Geodesic(a) => cmd::geodesic::run(a),
        Command::Synth(a) => cmd::synth::run(a),
        Command::Measure(a) => cmd::measure::run(a),
        Command::Consensus(a) => cmd::consensus::run(a),
        Command::Study(a) => cmd::study::run(a),
        Command::Predict(a) => cmd::predict::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Compare(a) => cmd::compare::run(a),
        Command::Scale(a) => cmd::scale::run(a),
        Command::Register(a) => cmd::register::run(a),
        Command::Apply(a) => cmd::apply::run(a),
        Command::Validate(a) => cmd::validate::run(a),
        Command::TransferLandmarks(a) => cmd::transfer::run(a),
        Command::Landmark(a) => cmd::landmark::run(a),
        Command::View(a) => cmd::view::run(a),
        Command::Completions(a) => cmd::shell::completions(a, Cli::command()),
        Command::Manpage(a) => cmd::shell::manpage(a, Cli::command()),
        Command::Landmarks(a) => cmd::landmarks::run(a),
        Command::Merge(a) => cmd::merge::run(a),
        Command::Report(a) => cmd::report::run(a),
    }
}

fn main() {
    let matches = Cli::command().get_matches();
    let (name, json) = match matches.subcommand() {
        // `--json` of the subcommand, or of its own subcommand (`landmarks check --json`).
        Some((name, sub)) => (
            name.to_string(),
            matches!(sub.try_get_one::<bool>("json"), Ok(Some(true)))
                || sub
                    .subcommand()
                    .is_some_and(|(_, s)| matches!(s.try_get_one::<bool>("json"), Ok(Some(true)))),
        ),
        None => ("gnathos".to_string(), false),
    };
    output::set_command(&name);
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    let result = run(cli.command)
        .and_then(|()| Ok(output::finish_streams()?))
        .and_then(|()| Ok(output::flush_stdout()?));
    let Err(e) = result else {
        return;
    };
    if let Some(out) = e.downcast_ref::<output::StdoutError>() {
        if out.is_broken_pipe() {
            // The reader of our output closed it (`| head -1`): not a failure (as ripgrep).
            std::process::exit(0);
        }
    }
    eprintln_quiet(&format!("error: {e:#}"));
    if json && e.downcast_ref::<output::Reported>().is_none() {
        print_json_error(&e);
    }
    std::process::exit(1);
}

/// Writes a line on stderr, ignoring a closed stderr (nothing left to tell).
fn eprintln_quiet(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// The `--json` form of an error, on stdout: `{"schema": "gnathos/error/1", "error": {"kind",
/// "message", "file", "place"}}` (`file` and `place` null when unknown).
fn print_json_error(e: &anyhow::Error) {
    use std::io::Write;
    let (kind, message, file, place) = match e.downcast_ref::<gnathos_pipeline::PipelineError>() {
        Some(p) => (
            p.kind().to_string(),
            p.message().to_string(),
            p.file().map(|f| f.display().to_string()),
            p.place(),
        ),
        None => match e.downcast_ref::<output::StdoutError>() {
            Some(_) => (
                "io".to_string(),
                format!("{e:#}"),
                Some("-".to_string()),
                None,
            ),
            None => ("input".to_string(), format!("{e:#}"), None, None),
        },
    };
    let doc = serde_json::json!({
        "schema": "gnathos/error/1",
        "error": { "kind": kind, "message": message, "file": file, "place": place },
    });
    let text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    if output::results_to_stderr() {
        // stdout carries an output file (`-o -`): the error document goes with the results.
        let _ = writeln!(std::io::stderr().lock(), "{text}");
        return;
    }
    // stdout may be the very thing that failed: then stderr already has the message.
    let _ = writeln!(std::io::stdout().lock(), "{text}");
}
