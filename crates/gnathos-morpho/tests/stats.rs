//! TEM, ICC and t quantiles against hand computations and published values.

use gnathos_morpho::stats::{icc_2_1, sample_sd, t_quantile, tem, SplitMix64};

#[test]
fn dahlberg_tem_two_sessions_by_hand() {
    // d = [-1, 0, 2], Σd² = 5, N = 3: TEM = sqrt(5 / 6).
    let g = vec![
        vec![[10.0], [11.0]],
        vec![[12.0], [12.0]],
        vec![[15.0], [13.0]],
    ];
    assert!((tem(&g).unwrap() - (5.0f64 / 6.0).sqrt()).abs() < 1e-12);
}

#[test]
fn generalised_tem_three_sessions_by_hand() {
    // Subject 1: 1,2,3 (SS 2, dof 2); subject 2: 4,4,4 (SS 0, dof 2): sqrt(2/4).
    let g = vec![vec![[1.0], [2.0], [3.0]], vec![[4.0], [4.0], [4.0]]];
    assert!((tem(&g).unwrap() - 0.5f64.sqrt()).abs() < 1e-12);
    // 3D: deviations sum over axes. Two markings 3-4-0 apart (5 mm): TEM = 5/sqrt(2).
    let g3 = vec![vec![[0.0, 0.0, 0.0], [3.0, 4.0, 0.0]]];
    assert!((tem(&g3).unwrap() - 5.0 / 2f64.sqrt()).abs() < 1e-12);
    assert_eq!(tem::<1>(&[vec![[1.0]]]), None);
}

#[test]
fn icc_2_1_matches_shrout_fleiss_1979() {
    // Table 2 of Shrout & Fleiss (1979): 6 targets × 4 judges; ICC(2,1) = 0.29.
    let data = vec![
        vec![9.0, 2.0, 5.0, 8.0],
        vec![6.0, 1.0, 3.0, 2.0],
        vec![8.0, 4.0, 6.0, 8.0],
        vec![7.0, 1.0, 2.0, 6.0],
        vec![10.0, 5.0, 6.0, 9.0],
        vec![6.0, 2.0, 4.0, 7.0],
    ];
    let icc = icc_2_1(&data).unwrap();
    assert!((icc - 0.29).abs() < 0.005, "{icc}");
    // By hand from their ANOVA table: BMS 11.24, JMS 32.49, EMS 1.02 → 0.2898.
    assert!(
        (icc - (11.2417 - 1.0194) / (11.2417 + 3.0 * 1.0194 + 4.0 * (32.4861 - 1.0194) / 6.0))
            .abs()
            < 1e-3
    );
    // Perfect agreement → 1.
    let perfect = vec![vec![1.0, 1.0], vec![2.0, 2.0], vec![5.0, 5.0]];
    assert!((icc_2_1(&perfect).unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(icc_2_1(&[vec![1.0, 2.0]]), None);
}

#[test]
fn t_quantiles_match_tables() {
    for (p, df, t) in [
        (0.975, 10.0, 2.228_138_851_986),
        (0.975, 1.0, 12.706_204_736_2),
        (0.95, 5.0, 2.015_048_372_67),
        (0.975, 2.0, 4.302_652_729_75),
    ] {
        assert!(
            (t_quantile(p, df) - t).abs() < 1e-6,
            "p {p} df {df}: {}",
            t_quantile(p, df)
        );
    }
    assert!(
        t_quantile(0.5, 3.0).abs() < 1e-9,
        "{}",
        t_quantile(0.5, 3.0)
    );
}

#[test]
fn sd_and_rng_are_sane() {
    assert!(
        (sample_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap() - (32.0f64 / 7.0).sqrt())
            .abs()
            < 1e-12
    );
    let mut a = SplitMix64::new(7);
    let mut b = SplitMix64::new(7);
    let va: Vec<usize> = (0..100).map(|_| a.below(10)).collect();
    let vb: Vec<usize> = (0..100).map(|_| b.below(10)).collect();
    assert_eq!(va, vb);
    assert!(va.iter().all(|&x| x < 10));
    let mut counts = [0usize; 10];
    let mut r = SplitMix64::new(1);
    for _ in 0..100_000 {
        counts[r.below(10)] += 1;
    }
    assert!(
        counts.iter().all(|&c| (9_500..10_500).contains(&c)),
        "{counts:?}"
    );
}
