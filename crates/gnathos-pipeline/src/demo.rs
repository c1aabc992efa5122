//! The whole paper on the built-in synthetic class, with a self-contained report
//! (`gnathos demo`): synth → study → scaling S1 to S2 → validation → pictures → report.html.
//!
//! Everything written is a function of the options alone (same seed, same bytes; the run time
//! is in [`DemoReport::seconds`], for the caller to print, never in a file).

use std::path::{Path, PathBuf};
use std::time::Instant;

use gnathos_mesh::TriMesh;
use gnathos_morpho::measure::DistanceMethod;
use gnathos_report::html::{FigureImage, Report};
use gnathos_report::plot::DistanceHistogram;
use gnathos_report::{
    colors_for, render, ColorBar, ColorMap, Marker, MeshLayer, RenderOptions, View,
};
use serde::Serialize;

use crate::error::{Context, OrInput, PipelineError, Result};
use crate::figures;
use crate::progress::{NoProgress, Progress};
use crate::scale::ScaleMethod;
use crate::synth::SynthOptions;
use crate::validate::{self, LandmarkSource, ValidateOptions};
use crate::{study, synth};

/// What the demo runs.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOptions {
    /// Folder for the report and everything it shows.
    pub out: PathBuf,
    /// Seed of the synthetic class.
    pub seed: u64,
    /// Target vertex count of each synthetic mandible.
    pub vertices: usize,
}

impl DemoOptions {
    /// The defaults of `gnathos demo` writing into `out`.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            seed: 1,
            vertices: 23_500,
        }
    }
}

/// What the demo found and where its report is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DemoReport {
    /// The best scaling method of S1 to S2 (lowest RMS).
    pub best_method: &'static str,
    /// Its mean distance, mm.
    pub mean: f64,
    /// Its RMS distance, mm.
    pub rms: f64,
    /// Its largest distance, mm.
    pub max: f64,
    /// Its percentage of vertices within 3 mm.
    pub within_tolerance: f64,
    /// The report written.
    pub report: PathBuf,
    /// Run time, s.
    pub seconds: f64,
    /// Lines for the user (figures not drawn).
    #[serde(skip)]
    pub notes: Vec<String>,
}

const METHODS: [ScaleMethod; 6] = ScaleMethod::ALL;

/// The paper's Table 2 (Hamza-Lup et al.): its scaled source against its target.
const PAPER_TABLE2: (f64, f64, f64) = (1.30, 0.99, 5.65); // mean, SD, max (mm)

/// Number of stages reported to [`Progress::stage`].
pub const STAGES: usize = 6;

fn png(
    layers: &[MeshLayer<'_>],
    markers: &[Marker],
    view: View,
    size: (u32, u32),
) -> Result<Vec<u8>> {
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

/// Runs the demo; stages are reported to `progress` (`stage(i, STAGES, ...)`).
pub fn run(options: &DemoOptions, progress: &dyn Progress) -> Result<DemoReport> {
    let start = Instant::now();
    let out = &options.out;
    crate::outputs::prepare_output_dir(out)?;
    let mut n = 0;
    let mut stage = |what: &str| {
        n += 1;
        progress.stage(n, STAGES, what);
    };

    // 1. The synthetic class.
    stage("synthesizing three mandibles, 2 observers x 2 sessions");
    let data = out.join("data");
    let synth_options = SynthOptions {
        out: data.clone(),
        seed: options.seed,
        specimens: 3,
        observers: 2,
        sessions: 2,
        vertices: options.vertices,
    };
    let class = synth::write_class(&synth_options, &NoProgress)?;
    let manifest = PathBuf::from(&class.manifest);

    // 2. Observers and the study.
    stage("study: observer precision, exact geodesic pair lengths, LR/GR, EDMA");
    let results = study::compute(&manifest, DistanceMethod::Exact, false, &NoProgress)?;
    let study_dir = out.join("study");
    let (_, notes) = study::write_outputs(&results, &study_dir)?;

    // 3. Scale specimen 1 to specimen 2 by every method, register, compare.
    stage("scaling S1 to S2 by every method, chin-axis registration, comparison");
    let vopts = ValidateOptions {
        study: manifest.clone(),
        methods: METHODS.to_vec(),
        tolerance: 3.0,
        icp: false,
        landmarks: LandmarkSource::Consensus,
        registration: validate::Registration::Paper,
        allow_missing: false,
    };
    let validation_dir = out.join("validation");
    let (specimens, pair) = validate::load_specimens(&vopts)?;
    let (s1, s2) = (&specimens[0], &specimens[1]);
    let scaling_dir = out.join("scaling");
    std::fs::create_dir_all(&scaling_dir)
        .map_err(|e| PipelineError::io("cannot create", &scaling_dir, &e))?;
    let mut table2 = Vec::new();
    let mut best: Option<(usize, f64)> = None;
    let mut moved_meshes: Vec<(ScaleMethod, TriMesh, Vec<f64>)> = Vec::new();
    for (k, &m) in METHODS.iter().enumerate() {
        let validate::PairOutcome {
            row,
            moved,
            comparison: cmp,
        } = validate::validate_pair_full(s1, s2, m, &pair, &vopts)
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
    let (best_k, _) = best.or_input(|| "no scaling method succeeded".into())?;
    let json = serde_json::to_string_pretty(&table2)?;
    gnathos_io::write_atomic(&scaling_dir.join("table2.json"), json.as_bytes())?;

    // 4. Validation over every ordered pair.
    stage("validation: every ordered pair x every method");
    let rows = validate::validate_specimens(&specimens, &pair, &vopts, &NoProgress);
    let summary = validate::summarise(&rows, &vopts.methods);
    std::fs::create_dir_all(&validation_dir)
        .map_err(|e| PipelineError::io("cannot create", &validation_dir, &e))?;
    gnathos_io::write_atomic(
        &validation_dir.join("validation.json"),
        serde_json::to_string_pretty(&rows)?.as_bytes(),
    )?;
    gnathos_io::write_atomic(
        &validation_dir.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;

    // 5. Pictures.
    stage("rendering pictures and plots");
    let (best_method, best_mesh, best_values) = &moved_meshes[best_k];
    let best_max = table2[best_k].max;
    let img_dir = out.join("images");
    std::fs::create_dir_all(&img_dir)
        .map_err(|e| PipelineError::io("cannot create", &img_dir, &e))?;
    let save = |name: &str, bytes: &[u8]| -> Result<Vec<u8>> {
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
        .collect::<Result<_>>()?;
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
        .collect::<Result<_>>()?;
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
        .collect::<Result<_>>()?;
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
    // The interactive view of S1 → S2 (and its GLB, the AR scene): the distance map with S1's
    // consensus landmarks carried by the scaling (same faces, same barycentric coordinates)
    // and the exact geodesic paths of the measured pairs on the scaled surface; S2 as the
    // superimposition target.
    let scheme = gnathos_morpho::scheme::Scheme::paper31();
    let same_faces = best_mesh.faces() == s1.mesh.faces();
    let (moved_set, paths, path_notes) = if same_faces {
        let mut set = gnathos_mesh::LandmarkSet::new();
        for (id, sp) in &s1.landmarks.points {
            set.push(id.clone(), Some(sp.position(best_mesh)));
        }
        let (paths, path_notes) = crate::view::geodesic_paths_at(
            best_mesh,
            &s1.landmarks.points,
            &scheme,
            "S1 scaled",
            &NoProgress,
        );
        (Some(set), paths, path_notes)
    } else {
        (None, Vec::new(), Vec::new())
    };
    let mut notes = notes;
    notes.extend(path_notes);
    let map_name = format!("S1_scaled_{}", best_method.name());
    let spec = crate::view::SceneSpec {
        title: format!(
            "S1 scaled by {} and registered to S2: distance map, landmarks, geodesic paths",
            best_method.name()
        ),
        map: Some((
            crate::view::MapPart {
                name: map_name.clone(),
                mesh: best_mesh,
                values: best_values.clone(),
                signed: false,
                title: "distance to S2".into(),
            },
            moved_set,
            paths,
        )),
        target: Some(("target_S2".into(), &s2.mesh)),
        meshes: Vec::new(),
    };
    let (glb, mut view3d, _) = crate::view::scene(&spec)?;
    let glb_name = format!("S1_to_S2.{}.glb", best_method.name());
    gnathos_io::write_atomic(&scaling_dir.join(&glb_name), &glb)?;
    view3d.download_name(glb_name);
    view3d.subtitle(
        "Drag to turn, scroll to zoom, hover to read the distance; 'Superimposition' shows the paper's \
         Figure 8; on a phone, 'View in AR' opens it at true size.",
    );
    gnathos_io::write_atomic(
        &out.join("view_S1_to_S2.html"),
        view3d.to_html()?.as_bytes(),
    )?;

    // 6. The report.
    stage("writing report.html");
    let mut r = Report::new("gnathos demo: generating classes of 3D virtual mandibles");
    r.subtitle(format!(
        "The method of Hamza-Lup et al. on a synthetic class of three adult male mandibles (seed {}), \
         two observers x two sessions. Everything below was computed by gnathos {} in one run.",
        options.seed,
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
    r.view(
        format!(
            "Interactive 3D: S1 scaled by {} over S2 — drag to turn, scroll to zoom, hover to read the distance; \
             'Superimposition' toggles the Figure 8 view; landmarks and the exact geodesic paths of the measured \
             pairs ride on the scaled surface; on a phone, 'View in AR' shows it at true size (also view_S1_to_S2.html)",
            best_method.name()
        ),
        "view-s1-s2",
        &view3d,
    )?;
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
    r.files(
        "Every file this run wrote (links relative to this report)",
        file_links(out),
    );
    r.footer(format!(
        "gnathos {} - tables: study/, scaling/, validation/; meshes: data/, scaling/; pictures: images/",
        env!("CARGO_PKG_VERSION")
    ));
    let html = r.render()?;
    let report_path = out.join("report.html");
    gnathos_io::write_atomic(&report_path, html.as_bytes())?;
    crate::outputs::write_manifest(out, "demo")?;

    let b = &table2[best_k];
    Ok(DemoReport {
        best_method: b.method,
        mean: b.mean,
        rms: b.rms,
        max: b.max,
        within_tolerance: b.within_tolerance,
        report: report_path,
        seconds: start.elapsed().as_secs_f64(),
        notes,
    })
}

/// Every file under `out` (except the report itself), sorted, with what it holds.
fn file_links(out: &Path) -> Vec<gnathos_report::html::FileLink> {
    let mut files = Vec::new();
    let mut stack = vec![out.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in rd.filter_map(|e| e.ok()) {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if let Ok(rel) = p.strip_prefix(out) {
                let rel: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                let rel = rel.join("/");
                if rel != "report.html" && !rel.contains("/.") && !rel.starts_with('.') {
                    files.push(rel);
                }
            }
        }
    }
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let ext = path.rsplit('.').next().unwrap_or("");
            let description = match ext {
                "html" => "interactive 3D view (self-contained)",
                "glb" => "glTF scene in metres (AR)",
                "ply" | "stl" | "obj" | "off" => "mesh",
                "png" | "svg" => "picture",
                "csv" => "table",
                "json" | "mrk" => "data",
                "toml" => "study manifest",
                _ => "",
            };
            gnathos_report::html::FileLink {
                path,
                description: description.to_string(),
            }
        })
        .collect()
}
