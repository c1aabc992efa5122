//! Goal-directed pruning (issue 13, speed): a targeted propagation drops every window and
//! pseudo-source event that cannot lead to a pending target shorter than the target's
//! known upper bound. It must not change a single distance or path: each check here runs
//! the same query with the pruning on and off and asks for equal results to 1e-12
//! relative, on the real meshes (`../shared/data/real`, `SKIP:` when absent), on the
//! synthetic class, and on a plate with a wall where every shortest path goes around the
//! wall's end (Euclid 6 mm, geodesic 14 mm: analytic truth).

mod common;

use common::{random_point, Rng};
use gnathos_geodesic::exact::{pair_distances_with_stats, ExactSolver};
use gnathos_geodesic::path::paths_from;
use gnathos_mesh::{SurfacePoint, TriMesh};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// `n` random points: every third a vertex, the others inside faces.
fn points(mesh: &TriMesh, n: usize, seed: u64) -> Vec<SurfacePoint> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|k| {
            let p = random_point(mesh, &mut rng);
            if k % 3 == 0 {
                SurfacePoint::at_vertex(mesh, mesh.faces()[p.face as usize][k % 3]).unwrap()
            } else {
                p
            }
        })
        .collect()
}

/// Pair distances, one-source distances and paths with the pruning on and off.
fn check(mesh: &TriMesh, name: &str, n: usize, seed: u64) {
    let on = ExactSolver::new(mesh);
    let off = ExactSolver::new(mesh).with_goal_pruning(false);
    let pts = points(mesh, n, seed);
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            pairs.push((i, j));
        }
    }
    let (d_on, st_on) = pair_distances_with_stats(&on, &pts, &pairs).unwrap();
    let (d_off, st_off) = pair_distances_with_stats(&off, &pts, &pairs).unwrap();
    assert_eq!(st_off.windows_pruned, 0);
    // Pruning in the plain (distance) order.
    let plain = ExactSolver::new(mesh).with_goal_order(false);
    let (d_plain, st_plain) = pair_distances_with_stats(&plain, &pts, &pairs).unwrap();
    for (k, (&a, &b)) in d_plain.iter().zip(&d_off).enumerate() {
        assert!(
            rel(a, b) <= 1e-12,
            "{name} pair {:?}: pruned, plain order {a:.15} vs unpruned {b:.15}",
            pairs[k]
        );
    }
    let mut worst: f64 = 0.0;
    for (k, (&a, &b)) in d_on.iter().zip(&d_off).enumerate() {
        assert!(
            rel(a, b) <= 1e-12,
            "{name} pair {:?}: pruned {a:.15} vs unpruned {b:.15}",
            pairs[k]
        );
        worst = worst.max(rel(a, b));
    }
    // One source to all others (graph bounds computed inside), and the paths from it.
    let (src, rest) = pts.split_first().unwrap();
    let a = on.distances_to(src, rest).unwrap();
    let b = off.distances_to(src, rest).unwrap();
    for (i, (&x, &y)) in a.iter().zip(&b).enumerate() {
        assert!(rel(x, y) <= 1e-12, "{name} 0→{}: {x} vs {y}", i + 1);
        // The same pair from the pair planner (either end).
        assert!(
            rel(x, d_off[i]) <= 1e-9,
            "{name} 0→{}: {x} vs {}",
            i + 1,
            d_off[i]
        );
    }
    let pa = paths_from(&on, src, rest);
    let pb = paths_from(&off, src, rest);
    for (i, (p, q)) in pa.iter().zip(&pb).enumerate() {
        let (p, q) = (p.as_ref().unwrap(), q.as_ref().unwrap());
        assert!(
            rel(p.length, q.length) <= 1e-12,
            "{name} path 0→{}: {} vs {}",
            i + 1,
            p.length,
            q.length
        );
        assert!(
            rel(p.length, b[i]) <= 1e-9,
            "{name} path 0→{} length {} vs distance {}",
            i + 1,
            p.length,
            b[i]
        );
    }
    eprintln!(
        "{name}: {} pairs, worst relative difference {worst:.1e}; windows propagated {} \
         unpruned, {} pruned in distance order, {} pruned in goal order ({} dropped by the \
         goal test)",
        pairs.len(),
        st_off.windows_propagated,
        st_plain.windows_propagated,
        st_on.windows_propagated,
        st_on.windows_pruned
    );
}

fn real(name: &str, rel_path: &str, n: usize, seed: u64) {
    let Some(dir) = common::real_dir() else {
        return; // real_dir printed the SKIP line
    };
    check(&common::read_mesh(&dir.join(rel_path)), name, n, seed);
}

#[test]
fn pruned_equals_unpruned_on_bone_a() {
    real("Bone_A", "csg-mandible-test/Bone_A.stl", 10, 11);
}

#[test]
fn pruned_equals_unpruned_on_cortical_bone() {
    real(
        "CorticalBone",
        "OpenMandible/CorticalBone.1.boundary.ply",
        10,
        12,
    );
}

#[test]
fn pruned_equals_unpruned_on_proj2020_jaws() {
    real("Sapien", "PROJ2020_jaws/Sapien.off", 12, 13);
    real("Arago13", "PROJ2020_jaws/Arago13.off", 8, 14);
    real("Mauer", "PROJ2020_jaws/Mauer.off", 8, 15);
}

#[test]
fn pruned_equals_unpruned_on_the_synthetic_class() {
    use gnathos_synth::{generate, ClassSpec, GenerateOptions};
    let params = ClassSpec::adult_male_16_24().sample(2, 1);
    let opts = GenerateOptions {
        target_vertices: 8000,
        ..GenerateOptions::default()
    };
    for (i, p) in params.iter().enumerate() {
        let specimen = generate(p, &opts).unwrap();
        check(
            &specimen.mesh,
            &format!("synth_S{}", i + 1),
            10,
            20 + i as u64,
        );
    }
}

/// A 10 × 10 mm plate (0.5 mm cells) with a wall cut out of it: x ∈ [4.5, 5.5],
/// y ∈ [0, 8]. From (2, 2) to (8, 2) the straight line (6 mm) crosses the wall; the
/// shortest path runs to the wall's corner (4.5, 8), along its top to (5.5, 8) and down:
/// 6.5 + 1 + 6.5 = 14 mm. The goal test sees Euclid 6 — far below — and must still let
/// the path around the wall through.
#[test]
fn target_behind_a_wall_is_reached_around_it() {
    let plate = common::flat_square(20, 10.0, 0.0, 7, |x, y| x > 4.5 && x < 5.5 && y < 8.0);
    let mesh = &plate.mesh;
    let vertex_at = |x: f64, y: f64| {
        let v = mesh
            .positions()
            .iter()
            .position(|p| (p.x - x).abs() < 1e-12 && (p.y - y).abs() < 1e-12)
            .unwrap();
        SurfacePoint::at_vertex(mesh, v as u32).unwrap()
    };
    let (a, b) = (vertex_at(2.0, 2.0), vertex_at(8.0, 2.0));
    let on = ExactSolver::new(mesh);
    let off = ExactSolver::new(mesh).with_goal_pruning(false);
    let plain = ExactSolver::new(mesh).with_goal_order(false);
    for solver in [&on, &off, &plain] {
        let d = solver.distance(&a, &b).unwrap();
        assert!(
            (d - 14.0).abs() <= 1e-9,
            "around the wall: {d} mm, expected 14"
        );
        let p = gnathos_geodesic::path::path(solver, &a, &b).unwrap();
        assert!((p.length - 14.0).abs() <= 1e-9, "path {} mm", p.length);
        // The path really goes over the wall's top (y = 8).
        let top = p.points.iter().map(|q| q.y).fold(0.0f64, f64::max);
        assert!((top - 8.0).abs() <= 1e-9, "path's highest point y = {top}");
    }
    // Several targets behind the wall and one in front, with a point inside a face:
    // pruned and unpruned agree, and the in-front one is straight.
    let inside = SurfacePoint {
        face: mesh
            .faces()
            .iter()
            .position(|f| {
                let c = f
                    .iter()
                    .map(|&v| mesh.positions()[v as usize].coords)
                    .sum::<nalgebra::Vector3<f64>>()
                    / 3.0;
                (c.x - 7.2).abs() < 0.25 && (c.y - 1.2).abs() < 0.25
            })
            .unwrap() as u32,
        bary: [0.2, 0.3, 0.5],
    };
    let targets = [b, vertex_at(9.0, 0.5), inside, vertex_at(1.0, 6.0)];
    let x = on.distances_to(&a, &targets).unwrap();
    let y = off.distances_to(&a, &targets).unwrap();
    for (p, q) in x.iter().zip(&y) {
        assert!(rel(*p, *q) <= 1e-12, "{p} vs {q}");
    }
    assert!(
        (x[3] - (1.0f64 + 16.0).sqrt()).abs() <= 1e-9,
        "in front: {}",
        x[3]
    );
    let to9 = (2.5f64.powi(2) + 36.0).sqrt() + 1.0 + (3.5f64.powi(2) + 7.5f64.powi(2)).sqrt();
    assert!((x[1] - to9).abs() <= 1e-9, "(9, 0.5): {} vs {to9}", x[1]);
}
