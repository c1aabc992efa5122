//! Colour ramps against their stated stops, symmetry and clamping; colour bars decoded back.

use gnathos_report::colormap::{auto_range, colors_for, nice_ticks, ColorBar, ColorMap, NO_DATA};

#[test]
fn sequential_is_green_at_zero_yellow_halfway_red_at_the_max() {
    let c = colors_for(&[0.0, 2.5, 5.0], ColorMap::Sequential, (0.0, 5.0));
    let (g, y, r) = (c[0], c[1], c[2]);
    assert!(g[1] > 150 && g[0] < 30 && g[2] < 90, "green {g:?}");
    assert!(y[0] > 230 && y[1] > 200 && y[2] < 30, "yellow {y:?}");
    assert!(r[0] > 200 && r[1] < 40 && r[2] < 40, "red {r:?}");
    // Monotone: redness (R − G) increases along the ramp.
    let ramp = colors_for(
        &(0..=100).map(|i| i as f64 / 20.0).collect::<Vec<_>>(),
        ColorMap::Sequential,
        (0.0, 5.0),
    );
    for w in ramp.windows(2) {
        let a = w[0][0] as i32 - w[0][1] as i32;
        let b = w[1][0] as i32 - w[1][1] as i32;
        assert!(b >= a, "{:?} then {:?}", w[0], w[1]);
    }
}

#[test]
fn diverging_is_white_at_zero_and_symmetric() {
    let m = ColorMap::Diverging;
    let white = m.color(0.0, (-3.0, 1.0));
    assert!(white.iter().all(|&c| c > 240), "{white:?}");
    // Symmetric about 0 with m = max(|lo|, |hi|) = 3: ±v mirror blue ↔ red.
    for v in [0.5, 1.0, 2.0, 3.0] {
        let p = m.color(v, (-3.0, 1.0));
        let n = m.color(-v, (-3.0, 1.0));
        assert!(p[0] > p[2] && n[2] > n[0], "v {v}: {p:?} / {n:?}");
        let (pp, pn) = (m.position(v, (-3.0, 1.0)), m.position(-v, (-3.0, 1.0)));
        assert!((pp - 0.5 - (0.5 - pn)).abs() < 1e-12);
    }
    assert_eq!(m.color(3.0, (-3.0, 1.0)), m.stops()[m.stops().len() - 1].1);
    assert_eq!(m.color(-3.0, (-3.0, 1.0)), m.stops()[0].1);
}

#[test]
fn stops_are_hit_exactly_and_values_clamp() {
    for map in [ColorMap::Sequential, ColorMap::Diverging] {
        for &(t, c) in map.stops() {
            assert_eq!(map.at(t), c);
        }
        assert_eq!(map.at(-1.0), map.stops()[0].1);
        assert_eq!(map.at(7.0), map.stops()[map.stops().len() - 1].1);
    }
    let s = ColorMap::Sequential;
    assert_eq!(s.color(-1.0, (0.0, 4.0)), s.at(0.0));
    assert_eq!(s.color(99.0, (0.0, 4.0)), s.at(1.0));
    // Linear between stops: a quarter of the way is the mean of stop 0 and stop 1 (±1 rounding).
    let mid = s.color(1.0, (0.0, 4.0));
    let (a, b) = (s.stops()[0].1, s.stops()[1].1);
    for k in 0..3 {
        let want = (a[k] as f64 + b[k] as f64) / 2.0;
        assert!((mid[k] as f64 - want).abs() <= 1.0);
    }
}

#[test]
fn non_finite_values_and_degenerate_ranges_are_defined() {
    let c = colors_for(
        &[f64::NAN, f64::INFINITY, 1.0],
        ColorMap::Sequential,
        (0.0, 2.0),
    );
    assert_eq!(c[0], NO_DATA);
    assert_eq!(c[1], NO_DATA);
    let s = ColorMap::Sequential;
    assert_eq!(s.color(0.0, (0.0, 0.0)), s.at(0.0));
    assert_eq!(s.color(1.0, (0.0, 0.0)), s.at(1.0));
    // A non-finite range still gives one of the ramp's ends, never a panic or NO_DATA.
    let c = s.color(1.0, (f64::NAN, 2.0));
    assert!(c == s.at(0.0) || c == s.at(1.0));
    let d = ColorMap::Diverging;
    assert_eq!(d.color(0.0, (0.0, 0.0)), d.at(0.5));
    assert_eq!(
        auto_range(&[1.0, -4.0, f64::NAN], ColorMap::Sequential),
        (0.0, 4.0)
    );
    assert_eq!(
        auto_range(&[1.0, -4.0, f64::NAN], ColorMap::Diverging),
        (-4.0, 1.0)
    );
    assert_eq!(auto_range(&[], ColorMap::Sequential), (0.0, 0.0));
}

#[test]
fn nice_ticks_are_inside_evenly_spaced_and_few() {
    for &(lo, hi, n) in &[
        (0.0, 4.37, 6),
        (0.0, 1.0, 5),
        (-2.5, 2.5, 7),
        (0.0, 0.013, 6),
        (3.0, 1234.0, 8),
    ] {
        let t = nice_ticks(lo, hi, n);
        assert!(!t.is_empty() && t.len() <= n, "{lo}..{hi}: {t:?}");
        assert!(t.iter().all(|&v| v >= lo - 1e-9 && v <= hi + 1e-9), "{t:?}");
        if t.len() > 2 {
            let step = t[1] - t[0];
            for w in t.windows(2) {
                assert!(((w[1] - w[0]) - step).abs() < 1e-9 * step.max(1.0));
            }
            // Steps are 1, 2, 2.5 or 5 × 10^k.
            let m = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 2.5, 5.0, 10.0]
                    .iter()
                    .any(|x| (x - m).abs() < 1e-6),
                "{step}"
            );
        }
    }
    assert!(nice_ticks(1.0, 0.0, 5).is_empty());
    assert!(nice_ticks(f64::NAN, 1.0, 5).is_empty());
}

#[test]
fn colour_bar_svg_has_the_ramp_and_mm_labels() {
    let bar = ColorBar::new(ColorMap::Sequential, (0.0, 6.0), "Distance <mm>");
    let svg = bar.to_svg().unwrap();
    assert!(svg.starts_with("<svg"));
    assert_eq!(
        svg.matches("<stop ").count(),
        ColorMap::Sequential.stops().len()
    );
    for label in ["0 mm", "2 mm", "4 mm", "6 mm"] {
        assert!(svg.contains(&format!(">{label}</text>")), "missing {label}");
    }
    assert!(svg.contains("Distance &lt;mm&gt;"));
    let d = ColorBar::new(ColorMap::Diverging, (-1.0, 0.5), "Signed");
    let svg = d.to_svg().unwrap();
    let labels: Vec<f64> = svg
        .split("dominant-baseline=\"middle\">")
        .skip(1)
        .map(|t| t.split(" mm<").next().unwrap().parse::<f64>().unwrap())
        .collect();
    assert!(
        labels.contains(&-1.0) && labels.contains(&1.0),
        "{labels:?}"
    );
}

#[test]
fn colour_bar_png_decodes_red_at_the_top_and_green_at_the_bottom() {
    let bar = ColorBar::new(ColorMap::Sequential, (0.0, 6.0), "Distance");
    let bytes = bar.to_png().unwrap();
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; dec.output_buffer_size().unwrap()];
    let info = dec.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), bar.size);
    let ch = info.color_type.samples();
    let img = bar.to_image().unwrap();
    // Find the bar's middle column: the column with the most red-ish pixels near the top.
    let px = |x: u32, y: u32| {
        let i = (y * info.width + x) as usize * ch;
        [buf[i], buf[i + 1], buf[i + 2]]
    };
    let x = (0..info.width)
        .find(|&x| {
            let p = px(x, info.height / 2);
            p[0] > 200 && p[1] > 180 && p[2] < 60
        })
        .expect("a yellow column at mid-height")
        + 3;
    let top = (0..info.height)
        .map(|y| px(x, y))
        .find(|p| p[0] > 180 && p[1] < 60)
        .unwrap();
    let bottom = (0..info.height)
        .rev()
        .map(|y| px(x, y))
        .find(|p| p[1] > 140 && p[0] < 40);
    assert!(top[0] > 180 && bottom.is_some());
    assert_eq!(img.rgba.len(), (info.width * info.height * 4) as usize);
    // Text was drawn: dark pixels right of the bar.
    let dark = (x + 20..info.width)
        .flat_map(|x| (0..info.height).map(move |y| (x, y)))
        .filter(|&(x, y)| px(x, y)[0] < 100)
        .count();
    assert!(dark > 50, "tick label pixels: {dark}");
    assert!(ColorBar {
        size: (10, 10),
        ..bar.clone()
    }
    .to_png()
    .is_err());
    assert!(ColorBar::new(ColorMap::Sequential, (1.0, f64::NAN), "x")
        .to_svg()
        .is_err());
}

#[test]
fn tick_labels_keep_the_decimals_their_step_needs() {
    use gnathos_report::colormap::format_tick;
    assert_eq!(format_tick(2.5, 2.5), "2.5");
    assert_eq!(format_tick(7.5, 2.5), "7.5");
    assert_eq!(format_tick(10.0, 2.5), "10.0");
    assert_eq!(format_tick(0.25, 0.25), "0.25");
    assert_eq!(format_tick(4.0, 1.0), "4");
    assert_eq!(format_tick(-0.0, 0.5), "0.0");
    assert_eq!(format_tick(-5.0, 5.0), "-5");
    // Every label of a bar reads back as its tick value.
    let bar = ColorBar::new(ColorMap::Diverging, (-10.0, 3.0), "Signed distance");
    let svg = bar.to_svg().unwrap();
    let ticks = nice_ticks(-10.0, 10.0, 100);
    assert!(!ticks.is_empty());
    let labels: Vec<f64> = svg
        .split("dominant-baseline=\"middle\">")
        .skip(1)
        .map(|t| t.split(" mm<").next().unwrap().parse::<f64>().unwrap())
        .collect();
    assert!(labels.len() >= 3);
    let step = labels[1] - labels[0];
    for w in labels.windows(2) {
        assert!((w[1] - w[0] - step).abs() < 1e-9, "{labels:?}");
    }
    assert!(labels.contains(&0.0) && labels.contains(&10.0) && labels.contains(&-10.0));
}
