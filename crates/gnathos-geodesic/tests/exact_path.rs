//! Geodesic paths: the polyline length equals the exact distance (1e-9 relative), the
//! polyline is straight on a flat mesh and bends at the hole's corner.

mod common;

use common::*;
use gnathos_geodesic::exact::ExactSolver;
use gnathos_geodesic::path::{path, PathLocation};
use gnathos_geodesic::SurfacePoint;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn check_on_surface(mesh: &gnathos_mesh::TriMesh, p: &gnathos_geodesic::path::GeodesicPath) {
    assert_eq!(p.points.len(), p.locations.len());
    for (x, l) in p.points.iter().zip(&p.locations) {
        let expect = match *l {
            PathLocation::Vertex(v) => mesh.position(v),
            PathLocation::Edge { vertices, t } => nalgebra::Point3::from(
                mesh.position(vertices[0]).coords * (1.0 - t)
                    + mesh.position(vertices[1]).coords * t,
            ),
            PathLocation::Face(sp) => sp.position(mesh),
        };
        assert!((x - expect).norm() < 1e-9);
        // Every point is on the surface (distance to the closest face ~ 0).
        let hit = mesh.bvh().closest_point(x).unwrap();
        assert!(
            hit.distance < 1e-9,
            "path point {x} off the surface by {}",
            hit.distance
        );
    }
}

#[test]
fn path_on_flat_square_is_the_straight_segment() {
    let dev = flat_square(12, 10.0, 0.6, 21, |_, _| false);
    let solver = ExactSolver::new(&dev.mesh);
    let mut rng = Rng(8);
    for _ in 0..10 {
        let a = random_point(&dev.mesh, &mut rng);
        let b = random_point(&dev.mesh, &mut rng);
        let p = path(&solver, &a, &b).unwrap();
        let (pa, pb) = (a.position(&dev.mesh), b.position(&dev.mesh));
        let truth = (pb - pa).norm();
        assert!(
            rel(p.length, truth) <= 1e-9,
            "length {} vs {truth}",
            p.length
        );
        assert!(
            (p.points[0] - pa).norm() < 1e-12 && (p.points.last().unwrap() - pb).norm() < 1e-12
        );
        for x in &p.points {
            // Distance of x from the line through pa, pb.
            let d = (x - pa).cross(&(pb - pa)).norm() / truth;
            assert!(d < 1e-9, "point {x} off the segment by {d}");
        }
        check_on_surface(&dev.mesh, &p);
    }
}

#[test]
fn path_around_a_hole_bends_at_its_corner() {
    let dev = flat_square(20, 10.0, 0.0, 1, |x, y| {
        (4.0..6.0).contains(&x) && (4.0..6.0).contains(&y)
    });
    let mesh = &dev.mesh;
    let solver = ExactSolver::new(mesh);
    let at = |x: f64, y: f64| {
        mesh.bvh()
            .closest_point(&nalgebra::Point3::new(x, y, 0.0))
            .unwrap()
            .surface_point
    };
    let p = path(&solver, &at(5.0, 1.0), &at(3.0, 8.0)).unwrap();
    let truth = 10f64.sqrt() + 17f64.sqrt();
    assert!(rel(p.length, truth) <= 1e-9, "{} vs {truth}", p.length);
    assert!(p
        .points
        .iter()
        .any(|x| (x - nalgebra::Point3::new(4.0, 4.0, 0.0)).norm() < 1e-12));
    check_on_surface(mesh, &p);
}

#[test]
fn path_length_equals_distance_on_curved_meshes() {
    let meshes = [
        icosphere(3, 40.0),
        torus(40, 20, 30.0, 10.0),
        prism(20, 8, 10.0, 12.0).0.mesh,
        cone(24, 8, 20.0, 0.4).0.mesh,
    ];
    for mesh in &meshes {
        let solver = ExactSolver::new(mesh);
        let mut rng = Rng(4);
        for k in 0..6 {
            let a = random_point(mesh, &mut rng);
            let b = if k % 2 == 0 {
                random_point(mesh, &mut rng)
            } else {
                SurfacePoint::at_vertex(mesh, 3).unwrap()
            };
            let d = solver.distance(&a, &b).unwrap();
            let p = path(&solver, &a, &b).unwrap();
            assert!(
                rel(p.length, d) <= 1e-9,
                "path {} vs distance {d}",
                p.length
            );
            check_on_surface(mesh, &p);
        }
        // From a vertex source too.
        let a = SurfacePoint::at_vertex(mesh, 0).unwrap();
        let field = solver.field(&[a]).unwrap();
        for v in (0..mesh.vertex_count() as u32).step_by(37) {
            let t = SurfacePoint::at_vertex(mesh, v).unwrap();
            let p = field.path_to(&t).unwrap();
            let d = field.vertex_distances()[v as usize];
            assert!(
                (p.length - d).abs() <= 1e-9 * d.max(1.0),
                "vertex {v}: path {} vs {d}",
                p.length
            );
        }
    }
}

#[test]
fn field_distance_at_interior_points_matches_early_exit_queries() {
    let mesh = torus(30, 16, 25.0, 9.0);
    let solver = ExactSolver::new(&mesh);
    let mut rng = Rng(17);
    let src = random_point(&mesh, &mut rng);
    let field = solver.field(&[src]).unwrap();
    let targets: Vec<SurfacePoint> = (0..40).map(|_| random_point(&mesh, &mut rng)).collect();
    let direct = solver.distances_to(&src, &targets).unwrap();
    for (t, d) in targets.iter().zip(direct) {
        let f = field.distance_at(t).unwrap();
        assert!(rel(f, d) <= 1e-12, "field {f} vs query {d}");
    }
}
