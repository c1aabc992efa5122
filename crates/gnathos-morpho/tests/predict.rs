//! Prediction of pair lengths from one measured length, by hand.

use gnathos_morpho::predict::{predict_lengths, PredictError};
use gnathos_morpho::ratios::LocalRatioRecord;
use gnathos_morpho::scheme::Side;

fn rec(specimen: &str, pair: (&str, &str), length: f64) -> LocalRatioRecord {
    LocalRatioRecord {
        specimen: specimen.into(),
        observer: "consensus".into(),
        session: 0,
        side: Side::Left,
        pair: [pair.0.into(), pair.1.into()],
        length,
        euclidean: None,
        local_ratio: length / 100.0,
    }
}

#[test]
fn prediction_and_interval_by_hand() {
    let r = ("1", "7");
    let p = ("3", "7");
    // q = L(p)/L(r) = 0.5, 0.6, 0.7: mean 0.6, SD 0.1, n 3.
    let recs = vec![
        rec("A", r, 100.0),
        rec("A", p, 50.0),
        rec("B", r, 80.0),
        rec("B", p, 48.0),
        rec("C", r, 60.0),
        rec("C", p, 42.0),
    ];
    let out = predict_lengths(&recs, &["1".into(), "7".into()], None, 50.0, 0.95).unwrap();
    let x = out.iter().find(|x| x.pair[0] == "3").unwrap();
    assert_eq!(x.n, 3);
    assert!((x.length - 30.0).abs() < 1e-9);
    let half = 4.302_652_729_75 * 0.1 * (4.0f64 / 3.0).sqrt() * 50.0;
    assert!((x.lower.unwrap() - (30.0 - half)).abs() < 1e-5);
    assert!((x.upper.unwrap() - (30.0 + half)).abs() < 1e-5);
    let refp = out.iter().find(|x| x.pair[0] == "1").unwrap();
    assert!((refp.length - 50.0).abs() < 1e-12 && refp.sd_ratio.unwrap().abs() < 1e-12);
    assert!(matches!(
        predict_lengths(&recs, &["2".into(), "8".into()], None, 50.0, 0.95),
        Err(PredictError::UnknownPair(_))
    ));
    assert!(matches!(
        predict_lengths(&recs, &["1".into(), "7".into()], None, -1.0, 0.95),
        Err(PredictError::BadLength(_))
    ));
}
