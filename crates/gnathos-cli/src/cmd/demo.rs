//! `gnathos demo`: the whole paper on the built-in synthetic class, with a report.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use gnathos_mesh::TriMesh;
use gnathos_report::html::{FigureImage, Report};
use gnathos_report::plot::DistanceHistogram;
use gnathos_report::{
    colors_for, render, ColorBar, ColorMap, Marker, MeshLayer, RenderOptions, View,
};

use crate::cmd::scale::MethodArg;
use crate::cmd::study::LengthMethod;
use crate::cmd::{study, synth, validate};
use crate::figures;

/// Arguments of `gnathos demo`.
#[derive(clap::Args)]
#[command(
    after_help = "Synthesizes the built-in class (three adult mandibles, two observers x two sessions, like\n\
the paper), screens the observers, runs the study (exact geodesic pair lengths, local and global\n\
ratios, EDMA), scales specimen 1 to specimen 2 by every method (uniform, growth, similarity,\n\
affine, thin-plate spline), registers it by the paper's chin-axis protocol, compares the surfaces,\n\
validates every ordered pair, and writes DIR/report.html with every table and picture (and the\n\
CSV/JSON/PLY/GLB/SVG/PNG files it shows).\n\nExample:\n  cargo run --release -- demo --out my-demo --seed 3"
)]
pub struct Args {
    /// Folder for the report and everything it shows.
    #[arg(long, default_value = "gnathos-demo")]
    pub out: PathBuf,
    /// Seed of the synthetic class (same seed, same bytes).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Target vertex count of each synthetic mandible.
    #[arg(long, default_value_t = 23_500)]
    pub vertices: usize,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
}

const METHODS: [MethodArg; 5] = [
    MethodArg::Uniform,
    MethodArg::Growth,
    MethodArg::Similarity,
    MethodArg::Affine,
    MethodArg::Tps,
];

/// The paper's Table 2 (Hamza-Lup et al.): its scaled source against its target.
const PAPER_TABLE2: (f64, f64, f64) = (1.30, 0.99, 5.65); // mean, SD, max (mm)

struct Stage {
    quiet: bool,
    n: usize,
    total: usize,
    start: Instant,
}

impl Stage {
    fn next(&mut self, what: &str) {
        self.n += 1;
        if !self.quiet {
            eprintln!(
                "[{}/{}] {what} ({:.1} s)",
                self.n,
                self.total,
                self.start.elapsed().as_secs_f64()
            );
        }
    }
}

fn png(
    layers: &[MeshLayer<'_>],
    markers: &[Marker],
    view: View,
    size: (u32, u32),
) -> anyhow::Result<Vec<u8>> {
    let opts = RenderOptions {
        width: size.0,
        height: size.1,
        ..RenderOptions::new(view)
    };
    Ok(render(layers, markers, &opts)?.to_png()?)
}

fn fmt(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else {
        "-".into()
    }
}

/// Runs the demo.
pub fn run(args: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let out = &args.out;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut stage = Stage {
        quiet: args.quiet,
        n: 0,
        total: 6,
        start,
    };

    // 1. The synthetic class.
    stage.next("synthesizing three mandibles, 2 observers x 2 sessions");
    let data = out.join("data");
    let synth_args = synth::Args {
        out: data.clone(),
        seed: args.seed,
        specimens: 3,
        observers: 2,
        sessions: 2,
        vertices: args.vertices,
        json: false,
        quiet: true,
    };
    let class = synth::write_class(&synth_args)?;
    let manifest = PathBuf::from(&class.manifest);

    // 2. Observers and the study.
    stage.next("study: observer precision, exact geodesic pair lengths, LR/GR, EDMA");
    let results = study::compute(&manifest, LengthMethod::Exact, false)?;
    let study_dir = out.join("study");
    study::write_outputs(&results, &study_dir)?;

    // 3. Scale specimen 1 to specimen 2 by every method, register, compare.
    stage.next("scaling S1 to S2 by every method, chin-axis registration, comparison");
    let vargs = validate::Args {
        study: manifest.clone(),
        out: out.join("validation"),
        methods: "uniform,growth,similarity,affine,tps".into(),
        tolerance: 3.0,
        icp: false,
        landmarks: validate::LandmarkSource::Consensus,
        quiet: true,
        json: false,
    };
    let (specimens, _pair) = validate::load_specimens(&vargs)?;
    let (s1, s2) = (&specimens[0], &specimens[1]);
    let scaling_dir = out.join("scaling");
    std::fs::create_dir_all(&scaling_dir)?;
    let mut table2 = Vec::new();
    let mut best: Option<(usize, f64)> = None;
    let mut moved_meshes: Vec<(MethodArg, TriMesh, Vec<f64>)> = Vec::new();
    for (k, &m) in METHODS.iter().enumerate() {
        let (row, moved, cmp) = validate::one_full(s1, s2, m, &vargs)
            .with_context(|| format!("scaling S1 to S2 by {}", m.name()))?;
        let values: Vec<f64> = cmp.a_to_b.values.iter().map(|v| v.abs()).collect();
        let max = cmp.a_to_b.stats.max;
        let mut colored = moved.clone();
        colored.set_colors(Some(colors_for(&values, ColorMap::Sequential, (0.0, max))))?;
        colored.set_scalar("distance", cmp.a_to_b.values.clone())?;
        gnathos_io::write_mesh(
            &scaling_dir.join(format!("S1_to_S2.{}.ply", m.name())),
            &colored,
            &gnathos_io::WriteOptions::default(),
        )?;
        if best.is_none_or(|(_, r)| row.rms < r) {
            best = Some((k, row.rms));
        }
        table2.push(row);
        moved_meshes.push((m, colored, values));
    }
    let (best_k, _) = best.context("no scaling method succeeded")?;
    let json = serde_json::to_string_pretty(&table2)?;
    gnathos_io::write_atomic(&scaling_dir.join("table2.json"), json.as_bytes())?;

    // 4. Validation over every ordered pair.
    stage.next("validation: every ordered pair x every method");
    let methods = METHODS.to_vec();
    let (rows, summary, _) = validate::compute(&vargs, &methods)?;
    std::fs::create_dir_all(&vargs.out)?;
    gnathos_io::write_atomic(
        &vargs.out.join("validation.json"),
        serde_json::to_string_pretty(&rows)?.as_bytes(),
    )?;
    gnathos_io::write_atomic(
        &vargs.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;

    // 5. Pictures.
    stage.next("rendering pictures and plots");
    let (best_method, best_mesh, best_values) = &moved_meshes[best_k];
    let best_max = table2[best_k].max;
    let img_dir = out.join("images");
    std::fs::create_dir_all(&img_dir)?;
    let save = |name: &str, bytes: &[u8]| -> anyhow::Result<Vec<u8>> {
        gnathos_io::write_atomic(&img_dir.join(name), bytes)?;
        Ok(bytes.to_vec())
    };
    let truth_markers: Vec<Marker> = s1
        .landmarks
        .set
        .landmarks
        .iter()
        .filter_map(|l| l.position.map(|p| Marker::new(p, l.id.clone())))
        .collect();
    let specimen_views: Vec<FigureImage> = [View::Frontal, View::Lateral, View::Inferior]
        .into_iter()
        .map(|v| {
            let b = png(
                &[MeshLayer::flat(&s1.mesh, [226, 214, 190])],
                &truth_markers,
                v,
                (640, 480),
            )?;
            let b = save(&format!("specimen_S1_{}.png", v.name()), &b)?;
            Ok(FigureImage::png(b, v.name()))
        })
        .collect::<anyhow::Result<_>>()?;
    let target_layer = MeshLayer::flat(&s2.mesh, [170, 170, 170]);
    let superimposed: Vec<FigureImage> = [View::Frontal, View::Lateral]
        .into_iter()
        .map(|v| {
            let b = png(
                &[
                    target_layer,
                    MeshLayer::flat(best_mesh, [40, 90, 220]).with_opacity(0.55),
                ],
                &[],
                v,
                (640, 480),
            )?;
            let b = save(&format!("superimposition_{}.png", v.name()), &b)?;
            Ok(FigureImage::png(b, v.name()))
        })
        .collect::<anyhow::Result<_>>()?;
    let map_views: Vec<FigureImage> = [View::Frontal, View::Lateral, View::Inferior]
        .into_iter()
        .map(|v| {
            let b = png(
                &[MeshLayer {
                    mesh: best_mesh,
                    coloring: gnathos_report::Coloring::MeshColors,
                    opacity: 1.0,
                }],
                &[],
                v,
                (640, 480),
            )?;
            let b = save(&format!("distance_map_{}.png", v.name()), &b)?;
            Ok(FigureImage::png(b, v.name()))
        })
        .collect::<anyhow::Result<_>>()?;
    let bar = ColorBar::new(ColorMap::Sequential, (0.0, best_max), "distance to S2");
    let bar_png = save("colorbar.png", &bar.to_png()?)?;
    let mut hist = DistanceHistogram::new(best_values.clone());
    hist.tolerance_mm = Some(3.0);
    hist.title = format!(
        "S1 scaled by {} vs S2: distance per vertex",
        best_method.name()
    );
    let hist_png = save("histogram.png", &hist.to_png()?)?;
    let gr_png = save(
        "global_ratios.png",
        &figures::global_ratio_plot(&results).to_png()?,
    )?;
    let lr_png = save(
        "lr_averages.png",
        &figures::lr_average_plot(&results).to_png()?,
    )?;
    let prec_png = save(
        "precision.png",
        &figures::precision_plot(&results).to_png()?,
    )?;
    gnathos_io::write_atomic(
        &scaling_dir.join(format!("S1_to_S2.{}.glb", best_method.name())),
        &gnathos_io::encode_glb_scene(&[
            ("target_S2", &s2.mesh),
            (&format!("S1_scaled_{}", best_method.name()), best_mesh),
        ])?,
    )?;

    // 6. The report.
    stage.next("writing report.html");
    let mut r = Report::new("gnathos demo: generating classes of 3D virtual mandibles");
    r.subtitle(format!(
        "The method of Hamza-Lup et al. on a synthetic class of three adult male mandibles (seed {}), \
         two observers x two sessions. Everything below was computed by gnathos {} in one run.",
        args.seed,
        env!("CARGO_PKG_VERSION")
    ));
    r.section("What was done");
    r.paragraph(format!(
        "1. gnathos synth drew three mandibles from the built-in class 'adult male 16-24' \
         (about {} vertices each) with ground-truth landmarks, and simulated two observers marking \
         the 31 landmarks of the paper's scheme in two sessions each. \
         2. The study measured the 11 landmark pairs per side along the surface (exact polyhedral \
         geodesics), local ratios LR = pair length / reference length ({}, {}), and global ratios \
         GR = LR(a) / LR(b) for every pair of specimens. \
         3. Specimen S1 was scaled to S2 by five methods, registered by the paper's protocol (chin \
         landmarks 1, 2, 3 in coincidence, then the rotation about the chin axis that brings 7L/7R \
         together) and compared vertex by vertex with S2's surface. \
         4. The same was done for every ordered pair of specimens.",
        s1.mesh.vertex_count(),
        results.reference_pair[0],
        results.reference_pair[1]
    ));
    r.figure(
        "Specimen S1 with its landmarks (consensus of the observers, snapped)",
        specimen_views,
    )?;

    r.section("Landmark reliability");
    let prec_rows: Vec<Vec<String>> = results
        .precision
        .landmarks
        .iter()
        .map(|l| {
            vec![
                l.id.clone(),
                l.rank.to_string(),
                l.radial_sd.map(|v| fmt(v, 2)).unwrap_or("-".into()),
                l.intra_tem_pooled.map(|v| fmt(v, 2)).unwrap_or("-".into()),
                l.inter_tem.map(|v| fmt(v, 2)).unwrap_or("-".into()),
                l.icc_inter.map(|v| fmt(v, 4)).unwrap_or("-".into()),
            ]
        })
        .collect();
    r.table(
        "Per landmark: radial SD of all markings, intra- and inter-observer TEM (mm), ICC(2,1); rank 1 = most precise",
        &["landmark", "rank", "radial SD", "intra TEM", "inter TEM", "ICC"],
        &prec_rows,
        None,
    )?;
    r.png("Radial SD per landmark (mm)", &prec_png)?;
    if let Some(choice) = &results.precision.reference {
        let cands: Vec<String> = choice
            .candidates
            .iter()
            .take(4)
            .map(|(p, sd)| format!("({}, {}) {:.2} mm", p[0], p[1], sd))
            .collect();
        r.paragraph(format!(
            "Reference pair by the paper's criterion (the most precise pair of palpable landmarks, \
             combined SD sqrt(sd_a² + sd_b²)): ({}, {}){}; the best candidates: {}. \
             The study uses the reference pair ({}, {}).",
            choice.pair[0],
            choice.pair[1],
            choice
                .combined_sd
                .map(|v| format!(" at {v:.2} mm"))
                .unwrap_or_default(),
            cands.join(", "),
            results.reference_pair[0],
            results.reference_pair[1]
        ));
    }

    r.section("Global ratios (the paper's Figure 6) and local-ratio averages (Figure 7)");
    let sum_rows: Vec<Vec<String>> = results
        .summaries
        .iter()
        .chain(&results.consensus_summaries)
        .map(|s| {
            vec![
                s.scope.clone(),
                s.count.to_string(),
                s.max_abs_deviation
                    .map(|v| fmt(100.0 * v, 1))
                    .unwrap_or("-".into()),
                s.rms_deviation
                    .map(|v| fmt(100.0 * v, 1))
                    .unwrap_or("-".into()),
            ]
        })
        .collect();
    r.table(
        "GR summaries: observers' markings, then consensus markings. The paper found GR = 1 within ±20 %, RMS 3 %.",
        &["scope", "n", "max |GR-1| %", "RMS(GR-1) %"],
        &sum_rows,
        None,
    )?;
    r.png(
        "Global ratios per landmark pair, averaged over specimen pairs: squares = left, triangles = right, one panel per observer (gnathos; compare the paper's Figure 6)",
        &gr_png,
    )?;
    r.png(
        "Local-ratio averages per observer and session (gnathos; compare the paper's Figure 7)",
        &lr_png,
    )?;

    r.section("Scaling S1 to S2 (the paper's Table 2)");
    let mut t2_rows: Vec<Vec<String>> = table2
        .iter()
        .map(|row| {
            vec![
                row.method.to_string(),
                row.polygons.to_string(),
                row.vertices.to_string(),
                fmt(row.max, 2),
                fmt(row.mean, 2),
                fmt(row.sd, 2),
                fmt(row.rms, 2),
                fmt(row.within_tolerance, 1),
                fmt(row.fre, 2),
                fmt(row.tre, 2),
            ]
        })
        .collect();
    t2_rows.push(vec![
        "paper, Table 2 (published)".into(),
        "-".into(),
        "-".into(),
        fmt(PAPER_TABLE2.2, 2),
        fmt(PAPER_TABLE2.0, 2),
        fmt(PAPER_TABLE2.1, 2),
        "-".into(),
        "-".into(),
        "-".into(),
        "-".into(),
    ]);
    r.table(
        "Every vertex of the scaled, registered S1 to S2's surface (mm); the best method (lowest RMS) is marked. The last row is the paper's published result on its own (real) mandibles, for comparison.",
        &["method", "polygons", "vertices", "max", "mean", "SD", "RMS", "% within 3 mm", "FRE", "TRE"],
        &t2_rows,
        Some(best_k),
    )?;
    r.figure(
        format!(
            "Superimposition (the paper's Figure 8): S1 scaled by {} and registered, in blue, over S2 in grey",
            best_method.name()
        ),
        superimposed,
    )?;
    r.figure(
        format!(
            "Distance map (the paper's Figure 9): distance of each vertex of S1 scaled by {} to S2, green = 0 to red = {:.2} mm",
            best_method.name(),
            best_max
        ),
        map_views,
    )?;
    r.png("Colour bar of the distance map (mm)", &bar_png)?;
    r.png(
        "Histogram of the vertex distances with the application's 3 mm tolerance",
        &hist_png,
    )?;

    r.section("Validation over every ordered pair");
    let best_row = summary.iter().position(|s| s.best);
    let val_rows: Vec<Vec<String>> = summary
        .iter()
        .map(|s| {
            vec![
                s.method.to_string(),
                s.pairs.to_string(),
                fmt(s.max, 2),
                fmt(s.mean, 2),
                fmt(s.sd, 2),
                fmt(s.rms, 2),
                fmt(s.within_tolerance, 1),
                fmt(s.fre, 2),
                fmt(s.tre, 2),
                s.mean_abs_scale_error_pct
                    .map(|v| fmt(v, 2))
                    .unwrap_or("-".into()),
            ]
        })
        .collect();
    r.table(
        "Mean over the six ordered pairs, per method (mm). Scale error: recovered uniform/similarity scale against the true size ratio of the synthetic specimens (%).",
        &["method", "pairs", "max", "mean", "SD", "RMS", "% within 3 mm", "FRE", "TRE", "|scale error| %"],
        &val_rows,
        best_row,
    )?;
    r.section("Files");
    r.preformatted(files_list(out));
    r.footer(format!(
        "gnathos {} - generated in {:.1} s - tables: study/, scaling/, validation/; meshes: data/, scaling/; pictures: images/",
        env!("CARGO_PKG_VERSION"),
        start.elapsed().as_secs_f64()
    ));
    let html = r.render()?;
    let report_path = out.join("report.html");
    gnathos_io::write_atomic(&report_path, html.as_bytes())?;

    let b = &table2[best_k];
    println!(
        "best method: {} (mean {:.2} mm, RMS {:.2} mm, max {:.2} mm, {:.1} % within 3 mm); report: {} ({:.1} s)",
        b.method,
        b.mean,
        b.rms,
        b.max,
        b.within_tolerance,
        report_path.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn files_list(out: &Path) -> String {
    let mut lines = Vec::new();
    for sub in ["data", "study", "scaling", "validation", "images"] {
        let dir = out.join(sub);
        if let Ok(rd) = std::fs::read_dir(&dir) {
            let mut names: Vec<String> = rd
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().to_string())
                .collect();
            names.sort();
            lines.push(format!("{sub}/: {}", names.join(", ")));
        }
    }
    lines.join("\n")
}
