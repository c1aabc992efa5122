//! Plots: markers and labels counted in the SVG against the input data, PNGs decoded,
//! histogram bins against brute force, input errors.

use gnathos_report::plot::{
    histogram_bins, DistanceHistogram, GlobalRatioPlot, GrSeries, LandmarkPrecision, LrAveragePlot,
    LrSeries, PlotError, PrecisionPlot,
};

fn decode(bytes: &[u8]) -> (u32, u32, Vec<[u8; 3]>) {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes.to_vec()))
        .read_info()
        .unwrap();
    let mut buf = vec![0; dec.output_buffer_size().unwrap()];
    let info = dec.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, px)
}

/// The trimmed contents of every `<text>` element, in document order.
fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let Some(open_end) = rest.find('>') else {
            break;
        };
        let Some(close) = rest.find("</text>") else {
            break;
        };
        out.push(rest[open_end + 1..close].trim().to_string());
        rest = &rest[close + 7..];
    }
    out
}

fn count_text(svg: &str, t: &str) -> usize {
    texts(svg).iter().filter(|x| *x == t).count()
}

fn pairs(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("1-{}", i + 2)).collect()
}

fn gr(observer: &str, n: usize) -> GrSeries {
    GrSeries {
        observer: observer.into(),
        pairs: pairs(n),
        left: (0..n).map(|i| 0.9 + 0.02 * i as f64).collect(),
        right: (0..n).map(|i| 1.1 - 0.02 * i as f64).collect(),
    }
}

#[test]
fn global_ratios_draw_one_square_per_left_and_one_triangle_per_right_value() {
    let mut a = gr("A", 9);
    a.right[3] = f64::NAN; // a missing landmark: left out
    let b = gr("B", 9);
    let plot = GlobalRatioPlot::new(vec![a, b]);
    let svg = plot.to_svg().unwrap();
    // Triangles are polygons in the right-side colour; +1 legend entry per panel.
    let triangles = svg
        .matches(r##"<polygon opacity="1" fill="#D55E00""##)
        .count();
    assert_eq!(triangles, (8 + 9) + 2);
    let squares = svg.matches(r##"fill="#0072B2""##).count();
    assert_eq!(squares, (9 + 9) + 2);
    for p in pairs(9) {
        assert_eq!(count_text(&svg, &p), 2, "label {p}");
    }
    assert!(count_text(&svg, "Observer A") == 1 && count_text(&svg, "Observer B") == 1);
    let (w, h, px) = decode(&plot.to_png().unwrap());
    assert_eq!((w, h), plot.size());
    assert_eq!((w, h), (900, 640));
    assert!(
        px.iter().filter(|p| **p == [213, 94, 0]).count() > 100,
        "orange triangles"
    );
    assert!(
        px.iter().filter(|p| **p == [0, 114, 178]).count() > 100,
        "blue squares"
    );
    // Text was rasterised with the embedded font: dark pixels exist.
    assert!(
        px.iter()
            .filter(|p| p[0] < 60 && p[1] < 60 && p[2] < 60)
            .count()
            > 500
    );
}

#[test]
fn global_ratio_inputs_are_checked() {
    let mut bad = gr("A", 4);
    bad.left.pop();
    match GlobalRatioPlot::new(vec![bad]).to_svg() {
        Err(PlotError::LengthMismatch {
            field: "left",
            expected: 4,
            found: 3,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        GlobalRatioPlot::new(vec![]).to_png(),
        Err(PlotError::Empty { .. })
    ));
    let mut p = GlobalRatioPlot::new(vec![gr("A", 3)]);
    p.band = -1.0;
    assert!(matches!(
        p.to_svg(),
        Err(PlotError::InvalidParameter { .. })
    ));
    p.band = 0.2;
    p.width = 10;
    assert!(matches!(p.to_svg(), Err(PlotError::InvalidSize { .. })));
}

#[test]
fn lr_averages_have_one_legend_entry_per_series_and_check_pairs() {
    let s = |label: &str, k: f64| LrSeries {
        label: label.into(),
        pairs: pairs(6),
        values: (0..6).map(|i| 1.0 + 0.01 * (i as f64 - k)).collect(),
    };
    let plot = LrAveragePlot::new(vec![
        s("A, session 1", 0.0),
        s("A, session 2", 1.0),
        s("B, session 1", 2.0),
        s("B, session 2", 3.0),
    ]);
    let svg = plot.to_svg().unwrap();
    for l in [
        "A, session 1",
        "A, session 2",
        "B, session 1",
        "B, session 2",
    ] {
        assert_eq!(count_text(&svg, l), 1, "{l}");
    }
    // Series 0 uses circles: 6 points + 1 legend.
    assert_eq!(svg.matches("<circle").count(), 7);
    let (w, h, _) = decode(&plot.to_png().unwrap());
    assert_eq!((w, h), plot.size);

    let mut other = s("C", 0.0);
    other.pairs.swap(0, 1);
    let bad = LrAveragePlot::new(vec![s("A", 0.0), other]);
    assert!(matches!(bad.to_svg(), Err(PlotError::PairsMismatch { .. })));
    let mut short = s("C", 0.0);
    short.values.truncate(2);
    let bad = LrAveragePlot::new(vec![short]);
    assert!(matches!(
        bad.to_svg(),
        Err(PlotError::LengthMismatch { .. })
    ));
}

#[test]
fn histogram_bins_match_brute_force() {
    let values: Vec<f64> = (0..1000)
        .map(|i| ((i as f64 * 0.754_877_666).fract() * 7.3) - 1.1)
        .chain([f64::NAN, 2.0, 2.0])
        .collect();
    let w = 0.5;
    let bins = histogram_bins(&values, w);
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    assert_eq!(bins.iter().map(|b| b.count).sum::<usize>(), finite.len());
    for (k, b) in bins.iter().enumerate() {
        assert!((b.end - b.start - w).abs() < 1e-12);
        let last = k + 1 == bins.len();
        let brute = finite
            .iter()
            .filter(|&&v| v >= b.start && (v < b.end || (last && v <= b.end)))
            .count();
        assert_eq!(b.count, brute, "bin {k} [{}, {})", b.start, b.end);
    }
    // A maximum exactly on a bin edge does not open an empty bin.
    let b = histogram_bins(&[0.0, 1.0, 2.0], 1.0);
    assert_eq!(b.iter().map(|b| b.count).collect::<Vec<_>>(), vec![1, 2]);
    assert!(histogram_bins(&[1.0], 0.0).is_empty());
    assert!(histogram_bins(&[f64::NAN], 1.0).is_empty());
}

#[test]
fn histogram_shows_the_tolerance_and_share_within_it() {
    let values: Vec<f64> = (0..400).map(|i| i as f64 / 100.0).collect(); // 0 .. 3.99
    let h = DistanceHistogram {
        bin_width_mm: Some(0.25),
        ..DistanceHistogram::new(values.clone())
    };
    let within = values.iter().filter(|v| **v <= 3.0).count() as f64 / 400.0;
    assert!((h.within_tolerance().unwrap() - within).abs() < 1e-12);
    let svg = h.to_svg().unwrap();
    let label = format!("tolerance 3 mm ({:.1} % within)", within * 100.0);
    assert_eq!(count_text(&svg, &label), 1, "missing '{label}'");
    assert_eq!(h.bins().len(), 16);
    let (w, hh, px) = decode(&h.to_png().unwrap());
    assert_eq!((w, hh), (800, 400));
    assert!(px.contains(&[200, 30, 30]), "tolerance line colour");
    let empty = DistanceHistogram::new(vec![f64::NAN]);
    assert!(matches!(empty.to_svg(), Err(PlotError::Empty { .. })));
}

#[test]
fn precision_bars_are_sorted_largest_first() {
    let items = [
        ("3", 0.4),
        ("7L", 1.3),
        ("1", f64::NAN),
        ("5R", 0.9),
        ("2", 0.4),
    ];
    let plot = PrecisionPlot {
        threshold_mm: Some(1.0),
        ..PrecisionPlot::new(
            items
                .iter()
                .map(|(l, s)| LandmarkPrecision {
                    landmark: l.to_string(),
                    radial_sd_mm: *s,
                })
                .collect(),
        )
    };
    let order: Vec<String> = plot.sorted().into_iter().map(|l| l.landmark).collect();
    assert_eq!(order, ["7L", "5R", "2", "3"]);
    let svg = plot.to_svg().unwrap();
    let t = texts(&svg);
    let pos: Vec<usize> = order
        .iter()
        .map(|l| t.iter().position(|x| x == l).unwrap())
        .collect();
    assert!(
        pos.windows(2).all(|w| w[0] < w[1]),
        "labels drawn in sorted order"
    );
    assert!(!t.iter().any(|x| x == "1"), "the NaN landmark is left out");
    let (w, h, _) = decode(&plot.to_png().unwrap());
    assert_eq!((w, h), plot.size);
}
