//! Writes the default specimen as ASCII PLY to /tmp/synth_default.ply and three
//! orthographic shaded views as PPM (/tmp/synth_{front,side,top}.png); convert with
//! ImageMagick to look at them.

use std::io::Write;

use gnathos_synth::{generate, GenerateOptions, MandibleParams};
use nalgebra::{Point3, Vector3};

fn render(
    mesh: &gnathos_mesh::TriMesh,
    marks: &[Point3<f64>],
    right: Vector3<f64>,
    up: Vector3<f64>,
    path: &str,
) -> std::io::Result<()> {
    let (w, h) = (800usize, 640usize);
    let view = right.cross(&up); // towards the viewer
    let bb = mesh.bounding_box().expect("mesh");
    let c = Point3::new(
        (bb.min[0] + bb.max[0]) / 2.0,
        (bb.min[1] + bb.max[1]) / 2.0,
        (bb.min[2] + bb.max[2]) / 2.0,
    );
    let scale = 4.6;
    let proj = |p: &Point3<f64>| {
        let d = p - c;
        (
            w as f64 / 2.0 + d.dot(&right) * scale,
            h as f64 / 2.0 - d.dot(&up) * scale,
            d.dot(&view),
        )
    };
    let mut zb = vec![f64::NEG_INFINITY; w * h];
    let mut img = vec![[30u8, 30, 40]; w * h];
    let light = (view * 0.8 + up * 0.4 + right * 0.3).normalize();
    for f in 0..mesh.face_count() {
        let t = mesh.triangle(f);
        let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
        if n.norm() == 0.0 {
            continue;
        }
        let n = n.normalize();
        let shade = n.dot(&light).abs() * 0.8 + 0.15;
        let front = n.dot(&view) > 0.0;
        let col = if front {
            [
                (235.0 * shade) as u8,
                (220.0 * shade) as u8,
                (190.0 * shade) as u8,
            ]
        } else {
            [
                (120.0 * shade) as u8,
                (60.0 * shade) as u8,
                (60.0 * shade) as u8,
            ]
        };
        let p: Vec<(f64, f64, f64)> = t.iter().map(proj).collect();
        let minx = p
            .iter()
            .map(|q| q.0)
            .fold(f64::INFINITY, f64::min)
            .floor()
            .max(0.0) as usize;
        let maxx = p
            .iter()
            .map(|q| q.0)
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil()
            .min(w as f64 - 1.0) as usize;
        let miny = p
            .iter()
            .map(|q| q.1)
            .fold(f64::INFINITY, f64::min)
            .floor()
            .max(0.0) as usize;
        let maxy = p
            .iter()
            .map(|q| q.1)
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil()
            .min(h as f64 - 1.0) as usize;
        let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
        if area.abs() < 1e-12 {
            continue;
        }
        for y in miny..=maxy {
            for x in minx..=maxx {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let w0 = ((p[1].0 - px) * (p[2].1 - py) - (p[2].0 - px) * (p[1].1 - py)) / area;
                let w1 = ((p[2].0 - px) * (p[0].1 - py) - (p[0].0 - px) * (p[2].1 - py)) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * p[0].2 + w1 * p[1].2 + w2 * p[2].2;
                if z > zb[y * w + x] {
                    zb[y * w + x] = z;
                    img[y * w + x] = col;
                }
            }
        }
    }
    for m in marks {
        let (x, y, z) = proj(m);
        for dy in -3i64..=3 {
            for dx in -3i64..=3 {
                let (xx, yy) = (x as i64 + dx, y as i64 + dy);
                if xx >= 0
                    && yy >= 0
                    && (xx as usize) < w
                    && (yy as usize) < h
                    && z >= zb[yy as usize * w + xx as usize] - 2.0
                {
                    img[yy as usize * w + xx as usize] = [40, 200, 60];
                }
            }
        }
    }
    write_png(path, w, h, &img)
}

/// Minimal PNG writer: RGB8, stored (uncompressed) deflate blocks.
fn write_png(path: &str, w: usize, h: usize, img: &[[u8; 3]]) -> std::io::Result<()> {
    fn crc32(data: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in data {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut raw = Vec::with_capacity(h * (3 * w + 1));
    for y in 0..h {
        raw.push(0u8);
        for x in 0..w {
            raw.extend_from_slice(&img[y * w + x]);
        }
    }
    let mut z = vec![0x78u8, 0x01];
    let mut chunks = raw.chunks(65535).peekable();
    while let Some(c) = chunks.next() {
        z.push(if chunks.peek().is_none() { 1 } else { 0 });
        let l = c.len() as u16;
        z.extend_from_slice(&l.to_le_bytes());
        z.extend_from_slice(&(!l).to_le_bytes());
        z.extend_from_slice(c);
    }
    let (mut a, mut b) = (1u32, 0u32);
    for &x in &raw {
        a = (a + x as u32) % 65521;
        b = (b + a) % 65521;
    }
    z.extend_from_slice(&((b << 16) | a).to_be_bytes());
    let mut out = vec![0x89u8, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut chunk = |ty: &[u8; 4], data: &[u8]| {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut td = ty.to_vec();
        td.extend_from_slice(data);
        out.extend_from_slice(&td);
        out.extend_from_slice(&crc32(&td).to_be_bytes());
    };
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&(w as u32).to_be_bytes());
    ihdr.extend_from_slice(&(h as u32).to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", &z);
    chunk(b"IEND", &[]);
    std::fs::write(path, out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let t = std::time::Instant::now();
    let sp = generate(&MandibleParams::default(), &GenerateOptions::default())?;
    eprintln!(
        "generated {} vertices, {} faces in {:.2?}",
        sp.mesh.vertex_count(),
        sp.mesh.face_count(),
        t.elapsed()
    );
    let mut f = std::io::BufWriter::new(std::fs::File::create("/tmp/synth_default.ply")?);
    writeln!(f, "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header", sp.mesh.vertex_count(), sp.mesh.face_count())?;
    for p in sp.mesh.positions() {
        writeln!(f, "{} {} {}", p.x, p.y, p.z)?;
    }
    for t in sp.mesh.faces() {
        writeln!(f, "3 {} {} {}", t[0], t[1], t[2])?;
    }
    let marks: Vec<Point3<f64>> = sp
        .truth
        .landmarks
        .iter()
        .filter_map(|l| l.position)
        .collect();
    let x = Vector3::x();
    let y = Vector3::y();
    let z = Vector3::z();
    // Front: looking from +y (anterior) towards -y; subject's right (+x) on the image left.
    render(&sp.mesh, &marks, -x, z, "/tmp/synth_front.png")?;
    // Right side: looking from +x; anterior (+y) to the image right.
    render(&sp.mesh, &marks, y, z, "/tmp/synth_side.png")?;
    // Top: looking down from +z; right (+x) to the image right, anterior up.
    render(&sp.mesh, &marks, x, y, "/tmp/synth_top.png")?;
    // Oblique.
    render(
        &sp.mesh,
        &marks,
        (y - x * 0.8).normalize(),
        (z * 0.9 + x * 0.2 + y * 0.2).normalize(),
        "/tmp/synth_oblique.png",
    )?;
    Ok(())
}
