//! Software rasterizer against analytic coverage, depth order, colours and determinism.
//! Tolerances: coverage within 2 % (relative) of the analytic projected area; colours within
//! 3/255 per channel in unlit pictures; positions within 1.5 output pixels.

mod common;

use std::f64::consts::PI;

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_report::colormap::{colors_for, ColorMap};
use gnathos_report::raster::{
    render, Coloring, Framing, Lighting, Marker, MeshLayer, RenderError, RenderOptions, View,
};
use gnathos_report::Image;

const BG: [u8; 4] = [255, 255, 255, 255];

fn fixed(view: View, w: u32, h: u32, ppm: f64, ss: u32) -> RenderOptions {
    RenderOptions {
        width: w,
        height: h,
        view,
        supersample: ss,
        framing: Framing::Fixed {
            center: Point3::origin(),
            pixels_per_mm: ppm,
        },
        background: BG,
        lighting: Lighting::UNLIT,
        ..RenderOptions::default()
    }
}

/// Coverage in pixel units: 1 for a fully covered pixel, fractional at anti-aliased edges
/// (estimated from the distance to the background colour against a known interior colour).
fn coverage(img: &Image, fg: [u8; 3]) -> f64 {
    img.pixels()
        .map(|p| {
            let mut t = 0.0;
            let mut n = 0.0;
            for k in 0..3 {
                let d = BG[k] as f64 - fg[k] as f64;
                if d.abs() > 20.0 {
                    t += (BG[k] as f64 - p[k] as f64) / d;
                    n += 1.0;
                }
            }
            (t / n).clamp(0.0, 1.0)
        })
        .sum()
}

fn close(a: [u8; 4], b: [u8; 3], tol: i32) -> bool {
    (0..3).all(|k| (a[k] as i32 - b[k] as i32).abs() <= tol)
}

#[test]
fn sphere_frontal_covers_pi_r_squared() {
    // r = 1 mm at 100 px/mm → radius 100 px in a 300×300 frame: π·100²/300² = 34.9 %.
    let sphere = common::icosphere([0.0, 0.0, 0.0], 1.0, 5);
    let red = [200, 20, 20];
    for ss in [1, 2, 3] {
        let r = render(
            &[MeshLayer::flat(&sphere, red)],
            &[],
            &fixed(View::Frontal, 300, 300, 100.0, ss),
        )
        .unwrap();
        let frac = coverage(&r.image, red) / (300.0 * 300.0);
        let expected = PI * 100.0 * 100.0 / (300.0 * 300.0);
        assert!(
            (frac / expected - 1.0).abs() < 0.02,
            "ss {ss}: covered {frac:.4}, expected {expected:.4}"
        );
    }
}

#[test]
fn background_stays_background_outside_the_silhouette() {
    let sphere = common::icosphere([0.0, 0.0, 0.0], 1.0, 4);
    let r = render(
        &[MeshLayer::flat(&sphere, [10, 120, 10])],
        &[],
        &RenderOptions {
            lighting: Lighting::HEADLIGHT,
            ..fixed(View::Lateral, 200, 160, 50.0, 2)
        },
    )
    .unwrap();
    // Every pixel whose square lies entirely outside the disc of radius 50 px is background.
    let (cx, cy) = (100.0, 80.0);
    for y in 0..160u32 {
        for x in 0..200u32 {
            let near = ((x as f64 + 0.5 - cx).powi(2) + (y as f64 + 0.5 - cy).powi(2)).sqrt();
            let p = r.image.pixel(x, y).unwrap();
            if near > 50.0 + 1.0 {
                assert_eq!(p, BG, "pixel ({x},{y}) at {near:.1} px from the centre");
            }
            if near < 50.0 - 1.5 {
                assert_ne!(p, BG, "pixel ({x},{y}) inside the disc is background");
            }
        }
    }
}

#[test]
fn cube_frontal_covers_its_square_face() {
    // Half side 1 mm at 40 px/mm: a 80×80 px square in 200×200 → 16 %.
    let cube = common::cube(1.0);
    let c = [30, 30, 200];
    let r = render(
        &[MeshLayer::flat(&cube, c)],
        &[],
        &fixed(View::Frontal, 200, 200, 40.0, 2),
    )
    .unwrap();
    let frac = coverage(&r.image, c) / 40_000.0;
    assert!((frac / 0.16 - 1.0).abs() < 0.02, "covered {frac}");
    // Pixel-exact edges: the square spans pixels 60..140.
    assert!(close(r.image.pixel(60, 60).unwrap(), c, 3));
    assert_eq!(r.image.pixel(59, 100).unwrap(), BG);
    assert!(close(r.image.pixel(139, 139).unwrap(), c, 3));
    assert_eq!(r.image.pixel(140, 100).unwrap(), BG);
}

#[test]
fn z_buffer_keeps_the_nearer_of_two_overlapping_quads() {
    // Frontal camera looks along −y: the quad at y = +1 is nearer than the one at y = −1.
    let near = common::quad_y(1.0, -1.0, 0.5, -1.0, 0.5);
    let far = common::quad_y(-1.0, -0.5, 1.0, -0.5, 1.0);
    let (red, blue) = ([220, 0, 0], [0, 0, 220]);
    for order in [0, 1] {
        let layers = if order == 0 {
            vec![MeshLayer::flat(&near, red), MeshLayer::flat(&far, blue)]
        } else {
            vec![MeshLayer::flat(&far, blue), MeshLayer::flat(&near, red)]
        };
        let r = render(&layers, &[], &fixed(View::Frontal, 100, 100, 20.0, 1)).unwrap();
        // Image right = −x, up = +z. Overlap x ∈ [−0.5, 0.5], z ∈ [−0.5, 0.5] → centre.
        let at = |x: f64, z: f64| {
            let (px, py) = r.project(&Point3::new(x, 0.0, z));
            r.image.pixel(px as u32, py as u32).unwrap()
        };
        assert!(
            close(at(0.0, 0.0), red, 0),
            "order {order}: overlap not red"
        );
        assert!(
            close(at(-0.8, -0.8), red, 0),
            "order {order}: near-only part"
        );
        assert!(close(at(0.8, 0.8), blue, 0), "order {order}: far-only part");
        assert_eq!(at(0.8, -0.8), BG);
    }
}

#[test]
fn colour_mapped_sphere_shows_its_map_colours() {
    let sphere = common::icosphere([0.0, 0.0, 0.0], 10.0, 4);
    let values: Vec<f64> = sphere.positions().iter().map(|p| p.z + 10.0).collect();
    let colors = colors_for(&values, ColorMap::Sequential, (0.0, 20.0));
    let r = render(
        &[MeshLayer::per_vertex(&sphere, &colors)],
        &[],
        &fixed(View::Frontal, 240, 240, 10.0, 2),
    )
    .unwrap();
    // On the front meridian (x = 0, y > 0) the colour is the map's colour of the height.
    for z in [-8.0f64, -4.0, 0.0, 4.0, 8.0] {
        let y = (100.0 - z * z).sqrt();
        let (px, py) = r.project(&Point3::new(0.0, y, z));
        let got = r.image.pixel(px as u32, py as u32).unwrap();
        let want = ColorMap::Sequential.color(z + 10.0, (0.0, 20.0));
        // Interpolation across a triangle of ~1 mm and a 0.05-pixel offset: 6/255.
        assert!(close(got, want, 6), "z {z}: got {got:?}, want {want:?}");
    }
    // Shaded, the ramp's ends are still there: greenish at the bottom, reddish at the top.
    let lit = render(
        &[MeshLayer::per_vertex(&sphere, &colors)],
        &[],
        &RenderOptions::new(View::Frontal),
    )
    .unwrap();
    let greens = lit
        .image
        .pixels()
        .filter(|p| p[1] > 100 && p[0] < 60 && p[2] < 100)
        .count();
    let reds = lit
        .image
        .pixels()
        .filter(|p| p[0] > 120 && p[1] < 60 && p[2] < 60)
        .count();
    assert!(greens > 1000 && reds > 1000, "greens {greens}, reds {reds}");
}

#[test]
fn same_input_gives_the_same_bytes() {
    let torus = common::torus(3.0, 1.0, 48, 24);
    let v: Vec<f64> = torus.positions().iter().map(|p| p.x).collect();
    let c = colors_for(&v, ColorMap::Diverging, (-4.0, 4.0));
    let markers = [Marker::new(Point3::new(4.0, 0.0, 0.0), "4R")];
    let opts = RenderOptions::new(View::Superior);
    let a = render(&[MeshLayer::per_vertex(&torus, &c)], &markers, &opts).unwrap();
    let b = render(&[MeshLayer::per_vertex(&torus, &c)], &markers, &opts).unwrap();
    assert_eq!(a.to_png().unwrap(), b.to_png().unwrap());
}

#[test]
fn png_round_trips_through_a_decoder() {
    let sphere = common::icosphere([0.0, 0.0, 0.0], 5.0, 3);
    let r = render(
        &[MeshLayer::flat(&sphere, [100, 150, 200])],
        &[],
        &RenderOptions {
            width: 123,
            height: 77,
            ..RenderOptions::new(View::Inferior)
        },
    )
    .unwrap();
    let bytes = r.to_png().unwrap();
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; dec.output_buffer_size().unwrap()];
    let info = dec.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (123, 77));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let rgb: Vec<u8> = r
        .image
        .rgba
        .chunks(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    assert_eq!(&buf[..info.buffer_size()], &rgb[..]);
}

#[test]
fn translucent_layer_blends_over_the_opaque_one_and_hides_behind_it() {
    let back = common::quad_y(-1.0, -1.0, 1.0, -1.0, 1.0); // grey, far
    let front = common::quad_y(1.0, -1.0, 0.0, -1.0, 1.0); // blue, near, covers x ≤ 0
    let hidden = common::quad_y(-2.0, 0.0, 1.0, -1.0, 1.0); // blue, behind the grey
    let (grey, blue) = ([200u8, 200, 200], [0u8, 0, 255]);
    let r = render(
        &[
            MeshLayer::flat(&back, grey),
            MeshLayer::flat(&front, blue).with_opacity(0.5),
            MeshLayer::flat(&hidden, blue).with_opacity(0.5),
        ],
        &[],
        &fixed(View::Frontal, 100, 100, 20.0, 1),
    )
    .unwrap();
    let at = |x: f64, z: f64| {
        let (px, py) = r.project(&Point3::new(x, 0.0, z));
        r.image.pixel(px as u32, py as u32).unwrap()
    };
    assert!(
        close(at(-0.5, 0.0), [100, 100, 228], 1),
        "{:?}",
        at(-0.5, 0.0)
    );
    assert!(close(at(0.5, 0.0), grey, 0), "{:?}", at(0.5, 0.0));
    // Outside the grey quad the blue one in front shows over the white background.
    let r2 = render(
        &[MeshLayer::flat(&front, blue).with_opacity(0.25)],
        &[],
        &fixed(View::Frontal, 100, 100, 20.0, 1),
    )
    .unwrap();
    let (px, py) = r2.project(&Point3::new(-0.5, 0.0, 0.0));
    assert!(close(
        r2.image.pixel(px as u32, py as u32).unwrap(),
        [191, 191, 255],
        1
    ));
}

#[test]
fn supersampling_anti_aliases_edges() {
    let sphere = common::icosphere([0.0, 0.0, 0.0], 1.0, 4);
    let c = [0, 0, 0];
    let count_partial = |ss| {
        let r = render(
            &[MeshLayer::flat(&sphere, c)],
            &[],
            &fixed(View::Frontal, 100, 100, 40.0, ss),
        )
        .unwrap();
        r.image.pixels().filter(|p| p[0] > 10 && p[0] < 245).count()
    };
    assert_eq!(
        count_partial(1),
        0,
        "no intermediate shades without supersampling"
    );
    // The circle's rim (circumference ~251 px) gets intermediate shades.
    assert!(count_partial(3) > 150);
}

#[test]
fn views_follow_the_ras_conventions() {
    // A marker anterior (+y), one on the subject's right (+x), one superior (+z).
    let (ant, right, sup) = (
        Point3::new(0.0, 10.0, 0.0),
        Point3::new(10.0, 0.0, 0.0),
        Point3::new(0.0, 0.0, 10.0),
    );
    let markers = [
        Marker::new(ant, ""),
        Marker::new(right, ""),
        Marker::new(sup, ""),
    ];
    let project = |view| {
        let r = render(&[], &markers, &RenderOptions::new(view)).unwrap();
        (r.project(&ant), r.project(&right), r.project(&sup), r)
    };
    let (_, r, s, img) = project(View::Frontal);
    let c = (img.image.width as f64 / 2.0, img.image.height as f64 / 2.0);
    assert!(
        r.0 < s.0 - 1.0,
        "frontal: the subject's right is on the image's left"
    );
    assert!(s.1 < c.1, "frontal: superior is up");
    let (a, _, s, _) = project(View::Lateral);
    assert!(
        a.0 > s.0 + 1.0,
        "lateral from the right: anterior on the image's right"
    );
    let (a, r, _, _) = project(View::Inferior);
    assert!(a.1 < r.1, "inferior: anterior is up");
    assert!(
        r.0 < a.0,
        "inferior: the subject's right is on the image's left"
    );
    let (a, r, _, _) = project(View::Superior);
    assert!(
        a.1 < r.1 && r.0 > a.0,
        "superior: anterior up, right on the right"
    );
    // Every basis is a proper rotation: right × up = −forward… i.e. forward × up = right.
    for v in [View::Frontal, View::Lateral, View::Inferior, View::Superior] {
        let b = v.basis().unwrap();
        assert!((b.forward.cross(&b.up) - b.right).norm() < 1e-12);
    }
}

#[test]
fn markers_are_drawn_at_their_projection_and_hidden_behind_surfaces() {
    let sphere = common::icosphere([0.0, 0.0, 0.0], 10.0, 4);
    let front = Point3::new(3.0, 9.5, 0.0); // just inside the front surface
    let back = Point3::new(-3.0, -9.9, 0.0); // behind the sphere seen from the front
    let mut m1 = Marker::new(front, "");
    m1.color = [0, 0, 255];
    let mut m2 = Marker::new(back, "");
    m2.color = [255, 0, 255];
    let r = render(
        &[MeshLayer::flat(&sphere, [200, 200, 200])],
        &[m1, m2],
        &RenderOptions {
            lighting: Lighting::UNLIT,
            ..RenderOptions::new(View::Frontal)
        },
    )
    .unwrap();
    let (x, y) = r.project(&front);
    assert!(close(
        r.image.pixel(x as u32, y as u32).unwrap(),
        [0, 0, 255],
        2
    ));
    let (x, y) = r.project(&back);
    assert!(close(
        r.image.pixel(x as u32, y as u32).unwrap(),
        [200, 200, 200],
        2
    ));
    // Labels are rasterised: a labelled marker on an empty scene leaves dark text pixels to
    // the right of its disc; without the label there are none.
    let dark_right_of_marker = |label: &str| {
        let r = render(
            &[],
            &[Marker::new(Point3::origin(), label)],
            &RenderOptions {
                framing: Framing::Fixed {
                    center: Point3::new(3.0, 0.0, 0.0),
                    pixels_per_mm: 10.0,
                },
                ..RenderOptions::new(View::Frontal)
            },
        )
        .unwrap();
        let (mx, my) = r.project(&Point3::origin());
        r.image
            .pixels()
            .enumerate()
            .filter(|(i, p)| {
                let (x, y) = ((i % 800) as f64, (i / 800) as f64);
                p[0] < 128 && x > mx + 8.0 && (y - my).abs() < 12.0
            })
            .count()
    };
    assert_eq!(dark_right_of_marker(""), 0);
    let n = dark_right_of_marker("Gonion 7L");
    assert!(n > 100, "label pixels: {n}");
}

#[test]
fn auto_framing_fits_the_mesh_with_its_margin() {
    let sphere = common::icosphere([50.0, -20.0, 7.0], 20.0, 4);
    let r = render(
        &[MeshLayer::flat(&sphere, [0, 0, 0])],
        &[],
        &RenderOptions {
            width: 400,
            height: 200,
            framing: Framing::Auto { margin: 0.1 },
            lighting: Lighting::UNLIT,
            ..RenderOptions::new(View::Frontal)
        },
    )
    .unwrap();
    // Height is the limit: 40 mm → 200·0.8 = 160 px → 4 px/mm.
    assert!((r.pixels_per_mm - 4.0).abs() < 0.01, "{}", r.pixels_per_mm);
    let (x, y) = r.project(&Point3::new(50.0, -20.0, 7.0));
    assert!(
        (x - 200.0).abs() < 1.5 && (y - 100.0).abs() < 1.5,
        "centre at ({x}, {y})"
    );
    // Rows 0..19 (the margin) are background, row 100 is covered at the centre.
    assert!((0..400).all(|x| r.image.pixel(x, 15).unwrap() == BG));
    assert!(close(r.image.pixel(200, 100).unwrap(), [0, 0, 0], 0));
}

#[test]
fn bad_inputs_are_typed_errors() {
    let sphere = common::icosphere([0.0, 0.0, 0.0], 1.0, 1);
    let flat = [MeshLayer::flat(&sphere, [1, 2, 3])];
    let mut o = RenderOptions::new(View::Frontal);
    o.width = 0;
    assert!(matches!(
        render(&flat, &[], &o),
        Err(RenderError::InvalidSize { .. })
    ));
    let mut o = RenderOptions::new(View::Frontal);
    o.supersample = 9;
    assert!(matches!(
        render(&flat, &[], &o),
        Err(RenderError::InvalidSupersample(9))
    ));
    let few = [[0u8; 3]; 3];
    let bad = [MeshLayer::per_vertex(&sphere, &few)];
    assert!(matches!(
        render(&bad, &[], &RenderOptions::default()),
        Err(RenderError::ColorCount {
            layer: 0,
            found: 3,
            ..
        })
    ));
    let mc = [MeshLayer {
        mesh: &sphere,
        coloring: Coloring::MeshColors,
        opacity: 1.0,
    }];
    assert!(matches!(
        render(&mc, &[], &RenderOptions::default()),
        Err(RenderError::NoMeshColors { layer: 0 })
    ));
    let op = [MeshLayer::flat(&sphere, [1, 2, 3]).with_opacity(f32::NAN)];
    assert!(matches!(
        render(&op, &[], &RenderOptions::default()),
        Err(RenderError::InvalidOpacity { .. })
    ));
    assert!(matches!(
        render(&[], &[], &RenderOptions::default()),
        Err(RenderError::EmptyScene)
    ));
    let view = View::Custom {
        forward: Vector3::z(),
        up: Vector3::z() * 2.0,
    };
    assert!(matches!(
        render(&flat, &[], &RenderOptions::new(view)),
        Err(RenderError::InvalidView { .. })
    ));
    let nan = [Marker::new(Point3::new(f64::NAN, 0.0, 0.0), "x")];
    assert!(matches!(
        render(&flat, &nan, &RenderOptions::default()),
        Err(RenderError::NonFiniteMarker { index: 0, .. })
    ));
}
