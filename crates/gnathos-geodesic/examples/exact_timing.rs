//! One-run timings of the exact solver (release): `cargo run --release -p gnathos-geodesic
//! --example exact_timing -- MESH [SOURCE_VERTEX]` (MESH: .off, .ply or .stl). Set
//! `NOMAT=1` to skip the 31 × 31 landmark matrix.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use gnathos_geodesic::exact::ExactSolver;
use gnathos_mesh::SurfacePoint;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = std::path::Path::new(&args[1]);
    let src: u32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(0);
    let t0 = Instant::now();
    let mesh = match path.extension().and_then(|e| e.to_str()) {
        Some("off") => common::read_off(path),
        Some("stl") => common::read_stl(path),
        _ => common::read_ply(path),
    };
    let t_read = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let solver = ExactSolver::new(&mesh);
    let t_setup = t1.elapsed().as_secs_f64();
    let s = SurfacePoint::at_vertex(&mesh, src).unwrap();
    let mut best = f64::INFINITY;
    let mut stats = None;
    for _ in 0..3 {
        let t = Instant::now();
        let (d, st) = solver.distances_with_stats(&[s]).unwrap();
        best = best.min(t.elapsed().as_secs_f64());
        stats = Some((st, d.iter().filter(|x| x.is_finite()).count()));
    }
    println!(
        "V {} F {} read {:.3}s setup {:.4}s single-source {:.4}s pseudo {} stats {:?}",
        mesh.vertex_count(),
        mesh.face_count(),
        t_read,
        t_setup,
        best,
        solver.pseudo_source_count(),
        stats
    );
    if std::env::var("NOMAT").is_ok() {
        return;
    }
    // 31 farthest-point landmarks: the 31 × 31 matrix (rayon, early exit).
    let pos = mesh.positions();
    let mut idx = vec![src as usize];
    let mut d: Vec<f64> = pos.iter().map(|q| (q - pos[idx[0]]).norm()).collect();
    while idx.len() < 31 {
        let i = (0..d.len()).fold(0, |b, i| if d[i] > d[b] { i } else { b });
        idx.push(i);
        for (j, q) in pos.iter().enumerate() {
            d[j] = d[j].min((q - pos[i]).norm());
        }
    }
    let pts: Vec<SurfacePoint> = idx
        .iter()
        .map(|&i| SurfacePoint::at_vertex(&mesh, i as u32).unwrap())
        .collect();
    let mut pairs = Vec::new();
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            pairs.push((i, j));
        }
    }
    // Goal-directed pruning off, on (the default), on with the goal (A*) order; one after
    // the other, best of 3.
    let mut reference: Option<Vec<f64>> = None;
    for (goal, order) in [(false, false), (true, false), (true, true)] {
        let solver = ExactSolver::new(&mesh)
            .with_goal_pruning(goal)
            .with_goal_order(order);
        let mut best = f64::INFINITY;
        let mut cpu_best = f64::INFINITY;
        let mut out = None;
        for _ in 0..3 {
            let (t, c) = (Instant::now(), cpu_seconds());
            let r =
                gnathos_geodesic::exact::pair_distances_with_stats(&solver, &pts, &pairs).unwrap();
            best = best.min(t.elapsed().as_secs_f64());
            cpu_best = cpu_best.min(cpu_seconds() - c);
            out = Some(r);
        }
        let (d, st) = out.unwrap();
        let worst = reference.as_ref().map_or(0.0, |r| {
            r.iter()
                .zip(&d)
                .map(|(a, b)| (a - b).abs() / a.abs().max(1e-300))
                .fold(0.0f64, f64::max)
        });
        println!(
            "31x31 matrix goal_pruning={goal} goal_order={order} {best:.3}s wall, {cpu_best:.3}s CPU (max {:.2} mm) {st:?} worst rel diff vs off {worst:.2e}",
            d.iter().fold(0.0f64, |a, &b| a.max(b))
        );
        reference.get_or_insert(d);
    }
}

/// User + system CPU seconds of this process so far (Linux `/proc/self/stat`).
fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    let after = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| {
        f.get(i)
            .and_then(|x| x.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    // Fields 14 and 15 (utime, stime) are at 11 and 12 after the command name.
    (ticks(11) + ticks(12)) / 100.0
}
