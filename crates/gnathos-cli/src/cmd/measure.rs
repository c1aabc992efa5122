//! `gnathos measure --mesh M --landmarks L`: pair lengths and local ratios on one mandible.

use std::path::PathBuf;

use gnathos_pipeline::figures::pair_label;
use gnathos_pipeline::measure::{measure, CheckOptions, MeasureOptions};

use crate::cmd::study::LengthMethod;
use crate::output::outln;
use crate::output::{print_json, print_notes};

/// Arguments of `gnathos measure`.
#[derive(clap::Args)]
#[command(
    after_help = "Landmarks are snapped to the closest surface point first (a warning above 1 mm,\n\
refused above 5 mm). Lengths are along the surface unless --method euclidean.\n\
Duplicated, unknown and absent ids are errors naming their line or JSON path; --allow-missing\n\
measures around absent landmarks. Files without ids (TPS, Morphologika) need\n\
--ids-in-scheme-order; multi-specimen files need --specimen.\n\n\
Examples:\n  gnathos measure --mesh jaw.ply --landmarks jaw.mrk.json\n  gnathos measure --mesh jaw.ply --landmarks marks.fcsv --method heat --csv > pairs.csv\n  gnathos measure --mesh jaw.ply --landmarks class.tps --specimen S2 --ids-in-scheme-order --json\n  cat jaw.ply | gnathos measure --mesh - --format ply --landmarks jaw.mrk.json"
)]
pub struct Args {
    /// Mandible mesh (`-`: standard input, with --format).
    #[arg(long)]
    pub mesh: PathBuf,
    /// Landmark file (any format gnathos reads; `-`: standard input, with --format). Its frame and units are converted to the
    /// mesh's (a note says what was converted); its ids are checked against the scheme.
    #[arg(long)]
    pub landmarks: PathBuf,
    /// Which specimen of a multi-specimen file (TPS, Morphologika, wide CSV): its name or
    /// 1-based index. Required when the file holds several.
    #[arg(long, value_name = "NAME|INDEX")]
    pub specimen: Option<String>,
    /// Measure what can be measured when scheme landmarks are absent from the file; every
    /// pair that could not be measured is listed with the reason.
    #[arg(long)]
    pub allow_missing: bool,
    /// Name the landmarks of a file that stores no ids (TPS, Morphologika, Morpho's `S0000`
    /// names) with the scheme's ids, in order.
    #[arg(long)]
    pub ids_in_scheme_order: bool,
    /// Landmark scheme: `paper31` or a scheme TOML file.
    #[arg(long, default_value = "paper31")]
    pub scheme: String,
    /// How lengths are measured.
    #[arg(long, value_enum, default_value_t = LengthMethod::Exact)]
    pub method: LengthMethod,
    /// Warn when a landmark is farther than this from the surface (mm).
    #[arg(long, default_value_t = 1.0)]
    pub warn_offset: f64,
    /// Refuse landmarks farther than this from the surface (mm).
    #[arg(long, default_value_t = 5.0)]
    pub max_offset: f64,
    /// Format of the input given as `-` (standard input): a mesh format (stl, ply, obj, off,
    /// glb) or a landmark format (json, mrk-json, fcsv, csv, csv-wide, pts, morphologika, tps).
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Print JSON.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV.
    #[arg(long)]
    pub csv: bool,
}

/// Runs `measure`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::output::streams(
        &[
            ("--mesh", Some(&args.mesh)),
            ("--landmarks", Some(&args.landmarks)),
        ],
        &[],
        args.format.as_deref(),
        None,
    )?;
    let measured = measure(&MeasureOptions {
        mesh: args.mesh,
        landmarks: args.landmarks,
        specimen: args.specimen,
        check: CheckOptions {
            allow_missing: args.allow_missing,
            ids_in_scheme_order: args.ids_in_scheme_order,
        },
        scheme: args.scheme,
        method: args.method.to_morpho(),
        warn_offset: args.warn_offset,
        max_offset: args.max_offset,
    })?;
    print_notes(&measured.notes);
    let m = &measured.measurements;
    if args.json {
        return print_json(m);
    }
    if args.csv {
        outln!("pair,side,id_a,id_b,length,geodesic,euclidean,local_ratio");
        for p in &m.pairs {
            let f = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
            outln!(
                "{},{},{},{},{},{},{},{}",
                pair_label(&p.pair),
                format!("{:?}", p.side).to_lowercase(),
                p.ids[0],
                p.ids[1],
                f(p.length),
                f(p.geodesic),
                f(p.euclidean),
                f(p.local_ratio)
            );
        }
        return Ok(());
    }
    outln!(
        "{} pairs, {} lengths, reference ({}, {})",
        m.pairs.len(),
        m.method.as_str(),
        m.reference_pair[0],
        m.reference_pair[1]
    );
    outln!(
        "{:<8} {:<6} {:>11} {:>11} {:>8}",
        "pair",
        "side",
        "length mm",
        "straight",
        "LR"
    );
    for p in &m.pairs {
        let f = |v: Option<f64>, d: usize| {
            v.map(|x| format!("{x:.d$}"))
                .unwrap_or_else(|| "missing".into())
        };
        outln!(
            "{:<8} {:<6} {:>11} {:>11} {:>8}",
            pair_label(&p.pair),
            format!("{:?}", p.side).to_lowercase(),
            f(p.length, 3),
            f(p.euclidean, 3),
            f(p.local_ratio, 4)
        );
    }
    Ok(())
}
