use proptest::prelude::*;

use super::*;

fn pt(soc_pct: f64, kw: f64) -> CurvePoint {
    CurvePoint { soc_pct, kw }
}

/// A fine numeric reference: RK4 on dk/dt = rate(k) in steps of 0.05 s
/// (the rate is continuous and piecewise linear, so this is close to exact;
/// its error is largest where a step straddles a knot, below 1e-3 km here).
fn reference(p: &Profile, k: f64, secs: f64) -> f64 {
    let kmax = p.knots().last().map_or(0.0, |k| k.0);
    let mut x = k;
    let mut left = secs;
    let h = 0.05;
    while left > 0.0 && x < kmax {
        let dt = left.min(h);
        let f = |y: f64| p.rate_at(y.min(kmax));
        let a = f(x);
        let b = f(x + dt / 2.0 * a);
        let c = f(x + dt / 2.0 * b);
        let d = f(x + dt * c);
        x = (x + dt / 6.0 * (a + 2.0 * b + 2.0 * c + d)).min(kmax);
        left -= dt;
    }
    x - k
}

#[test]
fn flat_curve_is_power_times_time() {
    let p = Profile::new(&[pt(0.0, 200.0), pt(100.0, 200.0)], 50.0, 400.0, 20.0);
    assert!(p.is_flat());
    // 50 kW at 20 kWh/100 km: 250 km per hour.
    assert!((p.gain(100.0, 1800.0) - 125.0).abs() < 1e-9);
    assert!((p.gain(350.0, 3600.0) - 50.0).abs() < 1e-12);
    assert_eq!(p.gain(400.0, 3600.0), 0.0);
}

#[test]
fn taper_gains_less_and_the_cap_splits_the_curve() {
    // 100 kW to 50 %, falling to 20 kW at 100 %, station 60 kW.
    let curve = [pt(0.0, 100.0), pt(50.0, 100.0), pt(100.0, 20.0)];
    let p = Profile::new(&curve, 60.0, 400.0, 20.0);
    // The curve meets 60 kW at 75 %: knots 0, 50, 75, 100 %.
    let ks: Vec<f64> = p.knots().iter().map(|k| k.0).collect();
    assert_eq!(ks, vec![0.0, 200.0, 300.0, 400.0]);
    let flat = 60.0 / 20.0 * 100.0 / 3600.0;
    assert!((p.rate_at(100.0) - flat).abs() < 1e-15);
    assert!(
        (p.gain(0.0, 3600.0) - 300.0).abs() < 1e-9,
        "{}",
        p.gain(0.0, 3600.0)
    );
    // Above 75 % it slows: 20 min from 75 % gain less than 20 min at 60 kW.
    let g = p.gain(300.0, 1200.0);
    assert!(g < flat * 1200.0);
    assert!(g < 100.0 && g > 0.0);
    assert!((g - reference(&p, 300.0, 1200.0)).abs() < 1e-6);
}

#[test]
fn zero_power_at_full_never_quite_fills() {
    let p = Profile::new(&[pt(0.0, 50.0), pt(100.0, 0.0)], 150.0, 300.0, 18.0);
    // 50 kW · (1 − s) on 54 kWh: 1 − s = e^(−50 t / 54); 3 h give 281.4 km.
    let g = p.gain(0.0, 3.0 * 3600.0);
    let want = 300.0 * (1.0 - (-50.0 * 3.0 / 54.0f64).exp());
    assert!((g - want).abs() < 1e-9, "{g} {want}");
    assert!(p.time_between(0.0, 300.0).is_infinite());
}

#[test]
fn time_between_inverts_gain() {
    let curve = [
        pt(0.0, 80.0),
        pt(10.0, 150.0),
        pt(60.0, 120.0),
        pt(100.0, 10.0),
    ];
    let p = Profile::new(&curve, 100.0, 450.0, 17.0);
    for &(k, t) in &[(20.0, 600.0), (200.0, 1800.0), (400.0, 3600.0), (0.0, 60.0)] {
        let g = p.gain(k, t);
        let back = p.time_between(k, k + g);
        assert!(
            (back - t).abs() < 1e-6 || k + g >= 450.0 - 1e-9,
            "{k} {t}: {back}"
        );
    }
}

fn curve() -> impl Strategy<Value = Vec<CurvePoint>> {
    (
        prop::collection::vec((1.0f64..99.0, 0.0f64..300.0), 0..6),
        0.0f64..300.0,
        0.0f64..300.0,
    )
        .prop_map(|(mid, first, last)| {
            let mut socs: Vec<f64> = mid.iter().map(|m| m.0).collect();
            socs.sort_by(f64::total_cmp);
            socs.dedup_by(|a, b| (*a - *b).abs() < 2.0);
            let mut out = vec![pt(0.0, first)];
            for (s, (_, kw)) in socs.iter().zip(&mid) {
                out.push(pt(*s, *kw));
            }
            out.push(pt(100.0, last));
            out
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(16), ..ProptestConfig::default() })]

    /// The closed form agrees with a fine numeric integration on random curves.
    #[test]
    fn gain_matches_numeric_reference(
        c in curve(),
        cap in 5.0f64..350.0,
        kmax in 100.0f64..600.0,
        cons in 10.0f64..30.0,
        soc in 0.0f64..1.0,
        mins in 0.0f64..180.0,
    ) {
        let p = Profile::new(&c, cap, kmax, cons);
        let k = soc * kmax;
        let secs = (mins * 60.0).round();
        let got = p.gain(k, secs);
        let want = reference(&p, k, secs);
        prop_assert!((got - want).abs() <= 2e-3, "got {got}, want {want}");
        prop_assert!(got >= 0.0 && k + got <= kmax + 1e-9);
        // Never more than the station's power allows.
        prop_assert!(got <= cap * 100.0 / cons / 3600.0 * secs + 1e-9);
    }
}
