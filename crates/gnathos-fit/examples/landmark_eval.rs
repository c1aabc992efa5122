//! Evaluates automatic landmarks (`gnathos_fit::landmark`) against independent truth:
//!
//! * **real, leave-one-jaw-out**: the three PROJ2020 jaws with the authors' 22 hand-placed points
//!   (`corres/*.vts`, 1-based vertex ids). Each jaw in turn is the target; the other two (their
//!   hand points as ids `vts1`…`vts22`, plus the paper31 ids whose anatomy matches, see
//!   [`PAPER31_FROM_VTS`]) and the synthetic templates are the templates;
//! * **synthetic**: targets of one class seed scored against their exact truth landmarks, with
//!   templates drawn from another seed.
//!
//! ```text
//! cargo run --release -p gnathos-fit --example landmark_eval -- [--real DIR] [--templates K]
//!     [--targets T] [--vertices V] [--target-vertices V] [--json OUT] [--no-real] [--no-synthetic]
//!     [--no-cpd] [--beta B] [--lambda L] [--real-only] [--no-backward] [--no-refine] [--mirror]
//!     [--symmetrize] [--detail-real]
//! ```
//! Prints markdown tables (per landmark: mean and max error, mean spread) and the timing of each
//! target (wall and process CPU seconds).

use std::path::{Path, PathBuf};
use std::time::Instant;

use gnathos_fit::landmark::evaluate::{leave_one_out, Evaluation};
use gnathos_fit::landmark::{
    place_landmarks_on, LandmarkOptions, PreparedSurface, Template, TemplateFit,
};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{LandmarkSet, TriMesh, Units};
use gnathos_synth::{generate, ClassSpec, GenerateOptions};

/// paper31 ids scored against PROJ2020 hand points where the anatomy matches (1-based vts index):
/// coronoid tip = coronion (9), sigmoid notch (10), lower border at the gonial angle = gonion (7),
/// lateral part of the condyle top ≈ condylion laterale (16). vts 1–6 are the subject's right.
pub const PAPER31_FROM_VTS: [(&str, usize); 8] = [
    ("16R", 1),
    ("10R", 3),
    ("9R", 4),
    ("7R", 5),
    ("16L", 7),
    ("10L", 9),
    ("9L", 10),
    ("7L", 11),
];

/// The left/right counterpart of a hand point or paper31 id (for mirrored templates): vts 1–6 ↔
/// 7–12, 14 ↔ 16, 15 ↔ 17, 19 ↔ 21, 20 ↔ 22; 13 and 18 are midline.
fn swap_vts(id: &str) -> String {
    if let Some(k) = id.strip_prefix("vts").and_then(|k| k.parse::<usize>().ok()) {
        let other = match k {
            1..=6 => k + 6,
            7..=12 => k - 6,
            14 | 15 | 19 | 20 => k + 2,
            16 | 17 | 21 | 22 => k - 2,
            _ => k,
        };
        return format!("vts{other}");
    }
    gnathos_fit::landmark::swap_side_suffix(id)
}

fn cpu_seconds() -> f64 {
    // utime + stime of this process (fields 14, 15 of /proc/self/stat), in clock ticks of 1/100 s.
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = s.rsplit_once(')')?.1;
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
        })
        .unwrap_or(f64::NAN)
}

fn read_jaw(dir: &Path, name: &str) -> (TriMesh, LandmarkSet) {
    let mesh = gnathos_io::read_mesh(&dir.join(format!("{name}.off")))
        .unwrap_or_else(|e| panic!("{e}"))
        .mesh;
    let text = std::fs::read_to_string(dir.join(format!("corres/{name}.vts"))).expect("vts");
    let ids: Vec<usize> = text
        .split_whitespace()
        .map(|t| t.parse().expect("vertex id"))
        .collect();
    let mut set = LandmarkSet::new();
    set.units = Some(Units::Mm);
    for (k, v) in ids.iter().enumerate() {
        set.push(
            format!("vts{}", k + 1),
            Some(mesh.position((*v - 1) as u32)),
        );
    }
    for (id, k) in PAPER31_FROM_VTS {
        set.push(id, Some(mesh.position((ids[k - 1] - 1) as u32)));
    }
    (mesh, set)
}

fn table(title: &str, e: &Evaluation) {
    println!("\n#### {title}\n");
    println!("| landmark | n | mean mm | max mm | mean spread mm |");
    println!("|---|---|---|---|---|");
    for s in e.per_landmark() {
        println!(
            "| {} | {} | {:.2} | {:.2} | {:.2} |",
            s.id, s.count, s.mean, s.max, s.mean_spread
        );
    }
    println!(
        "| **all** | {} | **{:.2}** | **{:.2}** | |",
        e.scored.len(),
        e.mean(),
        e.max()
    );
}

fn synthetic(
    count: usize,
    seed: u64,
    vertices: usize,
    prefix: &str,
) -> Vec<(String, TriMesh, LandmarkSet)> {
    let class = ClassSpec::adult_male_16_24();
    class
        .sample(count, seed)
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let s = generate(
                p,
                &GenerateOptions {
                    target_vertices: vertices,
                    ..GenerateOptions::default()
                },
            )
            .expect("synthetic specimen");
            (format!("{prefix}{}", i + 1), s.mesh, s.truth)
        })
        .collect()
}

/// Ends a detail line: each template's error at landmark `id` against the truth `t` after
/// the rigid fit, the deformation and the refinement.
fn print_template_errors(fits: &[TemplateFit], id: &str, t: Point3<f64>) {
    let e = |q: [f64; 3]| (Point3::from(q) - t).norm();
    for f in fits {
        if let Some(p) = f.predictions.iter().find(|p| p.id == id) {
            print!(
                " | {} rigid {:.1} def {:.1} ref {:.1}",
                f.template,
                e(p.rigid),
                e(p.deformed),
                e(p.position)
            );
        }
    }
    println!();
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| args.iter().any(|a| a == name);
    let value = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let real_dir = value("--real").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/real"
        ))
    });
    let k: usize = value("--templates").map_or(4, |v| v.parse().expect("--templates"));
    let targets: usize = value("--targets").map_or(3, |v| v.parse().expect("--targets"));
    let vertices: usize = value("--vertices").map_or(10_000, |v| v.parse().expect("--vertices"));
    let target_vertices: usize =
        value("--target-vertices").map_or(20_000, |v| v.parse().expect("--target-vertices"));
    let mut options = LandmarkOptions::default();
    if flag("--no-cpd") {
        options.cpd = None;
    }
    if flag("--no-refine") {
        options.refine = None;
    }
    if let Some(r) = options.refine.as_mut() {
        for (name, field) in [
            ("--search", &mut r.search_radius),
            ("--rho", &mut r.distance_scale),
            ("--tau", &mut r.angle_tolerance_deg),
            ("--normal-radius", &mut r.normal_radius),
            ("--frame-radius", &mut r.frame_radius),
        ] {
            if let Some(v) = value(name) {
                *field = v.parse().expect(name);
            }
        }
    }
    if flag("--no-backward") {
        options.backward = false;
    }
    if flag("--one-stage") {
        options.cpd_refine = None;
    }
    if let Some(c) = options.cpd_refine.as_mut() {
        if let Some(b) = value("--beta2") {
            c.beta = b.parse().expect("--beta2");
        }
        if let Some(v) = value("--sigma2") {
            c.initial_sigma = Some(v.parse().expect("--sigma2"));
        }
        if let Some(l) = value("--lambda2") {
            c.lambda = l.parse().expect("--lambda2");
        }
    }
    if let Some(c) = options.cpd.as_mut() {
        if let Some(b) = value("--beta") {
            c.beta = b.parse().expect("--beta");
        }
        if let Some(v) = value("--sigma") {
            c.initial_sigma = Some(v.parse().expect("--sigma"));
        }
        if let Some(v) = value("--outlier") {
            c.outlier_weight = v.parse().expect("--outlier");
        }
        if let Some(l) = value("--lambda") {
            c.lambda = l.parse().expect("--lambda");
        }
    }
    println!("options: {options:?}");
    let t0 = Instant::now();
    let synth_templates: Vec<Template> = if k > 0 {
        synthetic(k, 1, vertices, "T")
            .into_iter()
            .map(|(n, m, l)| Template::new(n, m, l, &options).expect("template"))
            .collect()
    } else {
        Vec::new()
    };
    println!(
        "{} synthetic templates (seed 1, {} vertices) prepared in {:.1} s",
        synth_templates.len(),
        vertices,
        t0.elapsed().as_secs_f64()
    );
    let mut json = serde_json::Map::new();
    let jaws = real_dir.join("PROJ2020_jaws");
    if !flag("--no-real") && jaws.is_dir() {
        let specimens: Vec<Template> = ["Sapien", "Arago13", "Mauer"]
            .iter()
            .map(|n| {
                let (m, l) = read_jaw(&jaws, n);
                Template::new(*n, m, l, &options).expect("real template")
            })
            .collect();
        let extra: &[Template] = if flag("--real-only") {
            &[]
        } else {
            &synth_templates
        };
        let (c0, w0) = (cpu_seconds(), Instant::now());
        let (results, e) = if flag("--mirror") {
            // Mirror images of the other jaws join the templates (never the target's own).
            let mut results = Vec::new();
            let mut e = Evaluation::default();
            for (i, target) in specimens.iter().enumerate() {
                let mirrors: Vec<Template> = specimens
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != i)
                    .map(|(_, t)| {
                        t.mirrored(format!("{}-mirror", t.name), swap_vts, &options)
                            .expect("mirror")
                    })
                    .collect();
                let templates: Vec<&Template> = specimens
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != i)
                    .map(|(_, t)| t)
                    .chain(&mirrors)
                    .chain(extra)
                    .collect();
                let r = place_landmarks_on(&templates, &target.mesh, &target.surface, &options)
                    .expect("landmarks");
                e.scored.extend(
                    gnathos_fit::landmark::evaluate::score(&target.name, &r, &target.landmarks)
                        .scored,
                );
                results.push(r);
            }
            (results, e)
        } else {
            leave_one_out(&specimens, extra, &options).expect("leave-one-out")
        };
        println!(
            "\nleave-one-jaw-out: {:.1} s wall, {:.1} s CPU for 3 targets",
            w0.elapsed().as_secs_f64(),
            cpu_seconds() - c0
        );
        for (s, r) in specimens.iter().zip(&results) {
            for f in &r.fits {
                println!(
                    "  {} <- {}: scale {:.3}, fitness {:.2}, similarity RMS {:.2}, deformed RMS {:.2}, runner-up x{:.2}, cpd sigma {:.2} ({} it, moved {:.2}){}",
                    s.name, f.template, f.scale, f.ransac_fitness, f.similarity_rms, f.deformed_rms,
                    f.runner_up_ratio, f.cpd_sigma, f.cpd_iterations, f.cpd_rms_displacement,
                    if f.rejected { " REJECTED" } else { "" }
                );
            }
        }
        if flag("--symmetrize") {
            let mut e = Evaluation::default();
            for (s, r) in specimens.iter().zip(&results) {
                let mesh = &s.mesh;
                let at = |id: &str| {
                    r.combined
                        .iter()
                        .find(|c| c.id == id)
                        .map(|c| Point3::from(c.position))
                };
                let mut normal = gnathos_mesh::nalgebra::Vector3::zeros();
                let mut mids = Vec::new();
                for c in &r.combined {
                    let other = swap_vts(&c.id);
                    if other == c.id || !c.id.starts_with("vts") {
                        continue;
                    }
                    let k: usize = c.id[3..].parse().unwrap_or(0);
                    let o: usize = other[3..].parse().unwrap_or(0);
                    if k > o {
                        continue;
                    }
                    if let (Some(a), Some(b)) = (at(&c.id), at(&other)) {
                        normal += (a - b).normalize();
                        mids.push(Point3::from((a.coords + b.coords) * 0.5));
                    }
                }
                let normal = normal.normalize();
                let offset =
                    mids.iter().map(|m| normal.dot(&m.coords)).sum::<f64>() / mids.len() as f64;
                let reflect =
                    |p: &Point3<f64>| p - normal * (2.0 * (normal.dot(&p.coords) - offset));
                for c in &r.combined {
                    let Some(t) = s.landmarks.position(&c.id) else {
                        continue;
                    };
                    let other = swap_vts(&c.id);
                    let mut points: Vec<Point3<f64>> = Vec::new();
                    for f in r.fits.iter().filter(|f| !f.rejected) {
                        if let Some(p) = f.predictions.iter().find(|p| p.id == c.id) {
                            points.push(Point3::from(p.position));
                        }
                        if other != c.id {
                            if let Some(p) = f.predictions.iter().find(|p| p.id == other) {
                                let q = reflect(&Point3::from(p.position));
                                if let Some(cp) = mesh.bvh().closest_point(&q) {
                                    points.push(cp.position);
                                }
                            }
                        }
                    }
                    let m =
                        gnathos_fit::landmark::multi::geometric_median(&points).expect("median");
                    let m = mesh.bvh().closest_point(&m).expect("surface").position;
                    e.scored
                        .push(gnathos_fit::landmark::evaluate::ScoredLandmark {
                            target: s.name.clone(),
                            id: c.id.clone(),
                            error: (m - t).norm(),
                            spread: 0.0,
                            templates: points.len(),
                            warning: false,
                        });
                }
            }
            let v = e.filter(|id| id.starts_with("vts"));
            table(
                "symmetrized (target's own plane), correspondence points",
                &v,
            );
            table(
                "symmetrized, mapped",
                &e.filter(|id| !id.starts_with("vts")),
            );
        }
        if flag("--detail-real") {
            for (s, r) in specimens.iter().zip(&results) {
                for c in &r.combined {
                    let Some(t) = s.landmarks.position(&c.id) else {
                        continue;
                    };
                    if !c.id.starts_with("vts") {
                        continue;
                    }
                    let e = (Point3::from(c.position) - t).norm();
                    print!("  {} {}: combined {e:.2}", s.name, c.id);
                    print_template_errors(&r.fits, &c.id, t);
                }
            }
        }
        if flag("--nearest") {
            for (s, r) in specimens.iter().zip(&results) {
                for c in &r.combined {
                    if c.id.starts_with("vts") {
                        continue;
                    }
                    let p = Point3::from(c.position);
                    let mut d: Vec<(f64, usize)> = (1..=22)
                        .map(|k| {
                            let h = s.landmarks.position(&format!("vts{k}")).expect("vts");
                            ((p - h).norm(), k)
                        })
                        .collect();
                    d.sort_by(|a, b| a.0.total_cmp(&b.0));
                    println!("  {} {}: nearest hand points {:?}", s.name, c.id, &d[..3]);
                }
            }
        }
        let vts = e.filter(|id| id.starts_with("vts"));
        let mapped = e.filter(|id| !id.starts_with("vts"));
        table(
            "PROJ2020 leave-one-out: 22 hand points as correspondence points (real templates only)",
            &vts,
        );
        table(
            "PROJ2020 leave-one-out: paper31 ids mapped to hand points",
            &mapped,
        );
        json.insert("real_vts".into(), serde_json::to_value(&vts).expect("json"));
        json.insert(
            "real_paper31".into(),
            serde_json::to_value(&mapped).expect("json"),
        );
    } else if !flag("--no-real") {
        println!("SKIP: {} not found", jaws.display());
    }
    if !flag("--no-synthetic") && !synth_templates.is_empty() {
        let mut all = Evaluation::default();
        let refs: Vec<&Template> = synth_templates.iter().collect();
        for (name, mesh, truth) in synthetic(targets, 2, target_vertices, "S") {
            let (c0, w0) = (cpu_seconds(), Instant::now());
            let prepared = PreparedSurface::new(&mesh, &options, &name).expect("target");
            let r = place_landmarks_on(&refs, &mesh, &prepared, &options).expect("landmarks");
            println!(
                "synthetic target {name} ({} vertices): {:.2} s wall, {:.2} s CPU",
                mesh.vertex_count(),
                w0.elapsed().as_secs_f64(),
                cpu_seconds() - c0
            );
            for f in &r.fits {
                println!(
                    "  <- {}: scale {:.3}, similarity RMS {:.2}, deformed RMS {:.2}, cpd sigma {:.2}{}",
                    f.template, f.scale, f.similarity_rms, f.deformed_rms, f.cpd_sigma,
                    if f.rejected { " REJECTED" } else { "" }
                );
            }
            if let Some(ids) = value("--detail") {
                for id in ids.split(',') {
                    let Some(t) = truth.position(id) else {
                        continue;
                    };
                    let c = r.combined.iter().find(|c| c.id == id).expect("combined");
                    print!(
                        "  {name} {id}: combined {:.2}",
                        (Point3::from(c.position) - t).norm()
                    );
                    print_template_errors(&r.fits, id, t);
                }
            }
            let e = gnathos_fit::landmark::evaluate::score(&name, &r, &truth);
            println!("  mean {:.2} mm, max {:.2} mm", e.mean(), e.max());
            all.scored.extend(e.scored);
        }
        table(
            "synthetic class: targets of seed 2 vs truth, templates of seed 1",
            &all,
        );
        json.insert(
            "synthetic".into(),
            serde_json::to_value(&all).expect("json"),
        );
    }
    if let Some(out) = value("--json") {
        std::fs::write(&out, serde_json::to_string_pretty(&json).expect("json"))
            .expect("write json");
    }
}
