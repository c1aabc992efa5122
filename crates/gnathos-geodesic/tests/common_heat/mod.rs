//! Shared helpers for the heat-method tests and benches: analytic test meshes and a tiny
//! reader for the real meshes in `shared/data/real` (binary PLY, binary STL, ASCII OFF).
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use gnathos_mesh::TriMesh;

/// Folder of the real meshes, or `None` (after printing a `SKIP:` line) when absent.
pub fn real_dir(test: &str) -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("SKIP: {test}: {} does not exist", dir.display());
        None
    }
}

/// Geodesic (subdivided icosahedron) sphere of radius `r`: each icosahedron face split into
/// `n²` triangles, vertices projected to the sphere. `10 n² + 2` vertices.
pub fn icosphere(n: usize, r: f64) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let base = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let base_faces: [[usize; 3]; 20] = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let mut vertex = |p: [f64; 3]| -> u32 {
        let len = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let q = [p[0] / len * r, p[1] / len * r, p[2] / len * r];
        let key = q.map(|x| (x * 1e6).round() as i64);
        *index.entry(key).or_insert_with(|| {
            positions.push(q);
            (positions.len() - 1) as u32
        })
    };
    let mut faces = Vec::new();
    for f in base_faces {
        let (a, b, c) = (base[f[0]], base[f[1]], base[f[2]]);
        let at = |i: usize, j: usize| -> [f64; 3] {
            // point a + (b-a) i/n + (c-a) j/n
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * u + (c[k] - a[k]) * v)
        };
        let mut ids = vec![vec![0u32; n + 1]; n + 1];
        for i in 0..=n {
            for j in 0..=(n - i) {
                ids[i][j] = vertex(at(i, j));
            }
        }
        for i in 0..n {
            for j in 0..(n - i) {
                faces.push([ids[i][j], ids[i + 1][j], ids[i][j + 1]]);
                if i + j + 1 < n {
                    faces.push([ids[i + 1][j], ids[i + 1][j + 1], ids[i][j + 1]]);
                }
            }
        }
    }
    TriMesh::from_arrays(&positions, &faces).expect("valid sphere")
}

/// Great-circle distance between two points of the sphere of radius `r` centred at 0.
pub fn great_circle(p: [f64; 3], q: [f64; 3], r: f64) -> f64 {
    let dot = (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) / (r * r);
    r * dot.clamp(-1.0, 1.0).acos()
}

/// Small deterministic pseudo-random numbers in [0, 1) (xorshift).
pub struct Rng(u64);
impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Flat `side × side` square in z = 0 on an `n × n` grid, interior vertices jittered by up to
/// `jitter` cell widths, each cell split along a random diagonal (irregular triangles).
pub fn flat_square(n: usize, side: f64, jitter: f64, seed: u64) -> TriMesh {
    let mut rng = Rng::new(seed);
    let h = side / n as f64;
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let interior = i > 0 && i < n && j > 0 && j < n;
            let (dx, dy) = if interior {
                (
                    (rng.next() - 0.5) * jitter * h,
                    (rng.next() - 0.5) * jitter * h,
                )
            } else {
                (0.0, 0.0)
            };
            p.push([i as f64 * h + dx, j as f64 * h + dy, 0.0]);
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut f = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if rng.next() < 0.5 {
                f.push([a, b, c]);
                f.push([a, c, d]);
            } else {
                f.push([a, b, d]);
                f.push([b, c, d]);
            }
        }
    }
    TriMesh::from_arrays(&p, &f).expect("valid square")
}

/// Flat strip of slivers: `n × n` grid cells whose every cell is cut by many nearly
/// collinear points along its horizontal mid-line (`splits` extra vertices per cell at height
/// `eps` cell widths off the line), fanned into needle and cap triangles — aspect ratios
/// of order `1 / eps`.
pub fn sliver_square(n: usize, side: f64, eps: f64) -> TriMesh {
    let h = side / n as f64;
    let mut p: Vec<[f64; 3]> = Vec::new();
    let mut f: Vec<[u32; 3]> = Vec::new();
    // rows of grid vertices, and between each pair of rows a row of "mid" vertices that are
    // almost on the segment between the grid vertices below-left and above-right (caps).
    for j in 0..=n {
        for i in 0..=n {
            p.push([i as f64 * h, j as f64 * h, 0.0]);
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            // a point almost on the diagonal a-c: triangles (a,b,m),(b,c,m) are fine,
            // (c,d,m),(d,a,m) fine, but we split so that (a, m, c)-type caps appear:
            let t = 0.5;
            let m = p.len() as u32;
            let (pa, pc) = (p[a as usize], p[c as usize]);
            p.push([
                pa[0] + (pc[0] - pa[0]) * t + eps * h,
                pa[1] + (pc[1] - pa[1]) * t - eps * h,
                0.0,
            ]);
            // m lies just below-right of the diagonal, inside triangle (a, b, c)
            f.push([a, b, m]);
            f.push([b, c, m]);
            f.push([a, m, c]); // the cap: angle at m close to π
            f.push([a, c, d]);
        }
    }
    TriMesh::from_arrays(&p, &f).expect("valid sliver square")
}

/// Reads a mesh with gnathos-io (binary PLY, binary STL with corners welded exactly, OFF).
pub fn read_mesh(path: &Path) -> TriMesh {
    gnathos_io::read_mesh(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .mesh
}
