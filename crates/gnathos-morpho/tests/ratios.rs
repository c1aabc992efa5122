//! Global ratios, summaries, asymmetry and LR averages on hand-computed records.

use gnathos_morpho::ratios::{
    asymmetry, global_ratios, local_ratio_averages, summarize, LocalRatioRecord,
};
use gnathos_morpho::scheme::Side;

fn rec(
    specimen: &str,
    observer: &str,
    side: Side,
    pair: (&str, &str),
    length: f64,
    lr: f64,
) -> LocalRatioRecord {
    LocalRatioRecord {
        specimen: specimen.into(),
        observer: observer.into(),
        session: 1,
        side,
        pair: [pair.0.into(), pair.1.into()],
        length,
        euclidean: None,
        local_ratio: lr,
    }
}

#[test]
fn global_ratios_and_summaries_by_hand() {
    let p = ("3", "7");
    let r = ("1", "7");
    let recs = vec![
        rec("A", "O1", Side::Left, p, 40.0, 0.8),
        rec("A", "O1", Side::Right, p, 42.0, 0.84),
        rec("A", "O1", Side::Left, r, 50.0, 1.0),
        rec("B", "O1", Side::Left, p, 25.0, 0.5),
        rec("B", "O1", Side::Right, p, 30.0, 0.75),
        rec("B", "O1", Side::Left, r, 50.0, 1.0),
        rec("C", "O1", Side::Left, p, 36.0, 0.9),
        rec("B", "O2", Side::Left, p, 99.0, 0.1), // no partner for O2 on other specimens
    ];
    let gr = global_ratios(&recs);
    let find = |a: &str, b: &str, side: Side, pair: (&str, &str)| {
        gr.iter()
            .find(|g| {
                g.specimen_a == a && g.specimen_b == b && g.side == side && g.pair[0] == pair.0
            })
            .map(|g| g.global_ratio)
    };
    assert!((find("A", "B", Side::Left, p).unwrap() - 1.6).abs() < 1e-12);
    assert!((find("A", "B", Side::Right, p).unwrap() - 1.12).abs() < 1e-12);
    assert!((find("A", "C", Side::Left, p).unwrap() - 0.8 / 0.9).abs() < 1e-12);
    assert!((find("B", "C", Side::Left, p).unwrap() - 0.5 / 0.9).abs() < 1e-12);
    assert_eq!(find("A", "B", Side::Left, r), Some(1.0));
    assert_eq!(gr.len(), 5, "A-B ×3 (left p, right p, left r), A-C, B-C");
    let s = summarize(&gr, &["1".into(), "7".into()]);
    let left: Vec<f64> = vec![0.6, 0.8 / 0.9 - 1.0, 0.5 / 0.9 - 1.0];
    let rms_left = (left.iter().map(|x| x * x).sum::<f64>() / 3.0).sqrt();
    assert_eq!((s[0].scope.as_str(), s[0].count), ("left", 3));
    assert!((s[0].max_abs_deviation.unwrap() - 0.6).abs() < 1e-12);
    assert!((s[0].rms_deviation.unwrap() - rms_left).abs() < 1e-12);
    assert_eq!((s[1].scope.as_str(), s[1].count), ("right", 1));
    assert!((s[1].rms_deviation.unwrap() - 0.12).abs() < 1e-12);
    assert_eq!((s[2].scope.as_str(), s[2].count), ("overall", 4));
    let all = [left.clone(), vec![0.12]].concat();
    assert!(
        (s[2].rms_deviation.unwrap() - (all.iter().map(|x| x * x).sum::<f64>() / 4.0).sqrt()).abs()
            < 1e-12
    );

    let asy = asymmetry(&recs);
    assert_eq!(asy.len(), 2);
    assert!((asy[0].asymmetry - (40.0 / 42.0 - 1.0)).abs() < 1e-12);
    assert!((asy[1].asymmetry - (25.0 / 30.0 - 1.0)).abs() < 1e-12);

    let avg = local_ratio_averages(&recs);
    let a = avg
        .iter()
        .find(|a| a.observer == "O1" && a.side == Side::Left && a.pair[0] == "3")
        .unwrap();
    assert_eq!(a.count, 3);
    assert!((a.mean - (0.8 + 0.5 + 0.9) / 3.0).abs() < 1e-12);
    let m = (0.8 + 0.5 + 0.9) / 3.0;
    let sd = (((0.8f64 - m).powi(2) + (0.5 - m).powi(2) + (0.9 - m).powi(2)) / 2.0).sqrt();
    assert!((a.sd.unwrap() - sd).abs() < 1e-12);
}
