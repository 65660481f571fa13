//! Wavelength sampler: χ² against its declared pdf, unbiasedness against independent quadrature,
//! lines, monochrome sensors, degenerate inputs.

use babinet::spectrum::cie::{self, CIE_Y_INTEGRAL};
use babinet::spectrum::{SensorResponse, SpectralMeasure, Spectrum, WavelengthSampler};

/// SplitMix64 (Steele et al. 2014): a small, well-mixed deterministic generator for tests.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Independent reference: film XYZ = (∫ L cmf dλ + Σ lines w cmf) / ∫ȳ, with the continuous part
/// by the trapezoid rule at 0.05 nm.
fn reference_xyz(spectra: &[Spectrum]) -> [f64; 3] {
    let step = 0.05;
    let n = ((830.0 - 360.0) / step) as usize;
    let mut xyz = [0.0; 3];
    for s in spectra {
        for i in 0..=n {
            let l = (360.0 + i as f64 * step) * 1e-9;
            let w = if i == 0 || i == n { 0.5 } else { 1.0 } * step;
            let c = cie::cmf(l);
            for k in 0..3 {
                xyz[k] += w * s.eval(l) * c[k];
            }
        }
        for (l, w) in s.line_list() {
            let c = cie::cmf(l);
            for k in 0..3 {
                xyz[k] += w * c[k];
            }
        }
    }
    xyz.map(|v| v / CIE_Y_INTEGRAL)
}

fn lines() -> Spectrum {
    // Hg 435.8 and 546.1 nm, the Na D doublet, a line duplicated within tolerance, and two lines
    // an RGB film cannot see (300 nm, 1064 nm).
    Spectrum::lines(vec![
        (435.8e-9, 2.0),
        (546.1e-9, 3.0),
        (588.995e-9, 1.5),
        (589.592e-9, 0.75),
        (546.1e-9 * (1.0 + 1e-12), 1.0),
        (300e-9, 5.0),
        (1064e-9, 5.0),
    ])
    .unwrap()
}

/// Mean and standard error of the estimator Σ_emitters weight × L(λ, measure).
fn estimate(
    sampler: &WavelengthSampler,
    spectra: &[Spectrum],
    n: usize,
    seed: u64,
) -> ([f64; 3], [f64; 3]) {
    let mut rng = Rng(seed);
    let (mut sum, mut sum2) = ([0.0; 3], [0.0; 3]);
    for _ in 0..n {
        let s = sampler.sample(rng.next());
        let l: f64 = spectra
            .iter()
            .map(|e| e.eval_emission(s.lambda, s.measure))
            .sum();
        for k in 0..3 {
            let v = s.weight[k] * l;
            assert!(v.is_finite());
            sum[k] += v;
            sum2[k] += v * v;
        }
    }
    let nf = n as f64;
    let mean = sum.map(|v| v / nf);
    let se = [0, 1, 2].map(|k| ((sum2[k] / nf - mean[k] * mean[k]).max(0.0) / nf).sqrt());
    (mean, se)
}

fn assert_unbiased(name: &str, sampler_spectra: &[Spectrum], evaluated: &[Spectrum]) {
    let refs: Vec<&Spectrum> = sampler_spectra.iter().collect();
    let sampler = WavelengthSampler::new(SensorResponse::Rgb, &refs).unwrap();
    let (mean, se) = estimate(&sampler, evaluated, 200_000, 7);
    let reference = reference_xyz(evaluated);
    for k in 0..3 {
        // 3σ of the Monte Carlo estimate plus 1e-4 relative for the quadratures' difference.
        let tol = 3.0 * se[k] + 1e-4 * reference[k].abs();
        assert!(
            (mean[k] - reference[k]).abs() <= tol,
            "{name}: channel {k}: MC {} ± {} vs quadrature {}",
            mean[k],
            se[k],
            reference[k]
        );
    }
}

#[test]
fn estimator_is_unbiased_for_several_spectra() {
    let uniform = Spectrum::uniform(1.0).unwrap();
    let bb = Spectrum::blackbody(5000.0).unwrap().scaled(1e-7);
    let rgb = Spectrum::rgb_illuminant([0.8, 0.3, 0.1]).unwrap();
    let warm = Spectrum::blackbody(2700.0).unwrap().scaled(1e-6);
    assert_unbiased(
        "uniform",
        std::slice::from_ref(&uniform),
        std::slice::from_ref(&uniform),
    );
    assert_unbiased(
        "blackbody",
        std::slice::from_ref(&bb),
        std::slice::from_ref(&bb),
    );
    assert_unbiased(
        "rgb illuminant",
        std::slice::from_ref(&rgb),
        std::slice::from_ref(&rgb),
    );
    let mix = [warm.clone(), lines(), rgb.clone()];
    assert_unbiased("blackbody + lines + rgb", &mix, &mix);
    // Lines alone, and light seen after a coloured reflection (L = emission × reflectance, a
    // spectrum the sampler was not built from).
    assert_unbiased("lines", &[lines()], &[lines()]);
    let red = Spectrum::rgb_reflectance([0.9, 0.1, 0.05]).unwrap();
    let reflected = Spectrum::piecewise_linear(
        (360..=830).map(|l| l as f64 * 1e-9).collect(),
        (360..=830)
            .map(|l| warm.eval(l as f64 * 1e-9) * red.eval(l as f64 * 1e-9))
            .collect(),
    )
    .unwrap();
    assert_unbiased(
        "reflected",
        std::slice::from_ref(&warm),
        std::slice::from_ref(&reflected),
    );
    // A feature narrower than the 1 nm grid, between two nodes: only the defensive fraction sees it.
    let spike =
        Spectrum::piecewise_linear(vec![500.3e-9, 500.5e-9, 500.7e-9], vec![0.0, 10.0, 0.0])
            .unwrap();
    assert_unbiased(
        "sub-nm spike",
        std::slice::from_ref(&spike),
        std::slice::from_ref(&spike),
    );
    // … and beside an emitter that is zero around it (a red band).
    let band = Spectrum::piecewise_linear(
        vec![600e-9, 610e-9, 690e-9, 700e-9],
        vec![0.0, 1.0, 1.0, 0.0],
    )
    .unwrap();
    let with_spike = [band, spike.clone()];
    assert_unbiased("sub-nm spike beside a red band", &with_spike, &with_spike);
    // No emission at all: sensor-only density, still unbiased for whatever is measured.
    assert_unbiased("no emitters", &[], std::slice::from_ref(&bb));
}

/// Upper-tail z-score of a χ² statistic with `dof` degrees of freedom (Wilson–Hilferty 1931).
fn chi2_z(chi2: f64, dof: f64) -> f64 {
    let a = 2.0 / (9.0 * dof);
    ((chi2 / dof).cbrt() - (1.0 - a)) / a.sqrt()
}

#[test]
fn histogram_matches_declared_pdf_chi2() {
    let spectra = [
        Spectrum::blackbody(3000.0).unwrap(),
        lines(),
        Spectrum::rgb_illuminant([0.1, 0.2, 0.9]).unwrap(),
    ];
    let refs: Vec<&Spectrum> = spectra.iter().collect();
    let sampler = WavelengthSampler::new(SensorResponse::Rgb, &refs).unwrap();
    let n = 400_000;
    let bins = 94; // 5 nm
    let width = 470.0 / bins as f64;
    let lines = sampler.lines().to_vec();
    let mut observed = vec![0.0; bins + lines.len()];
    let mut rng = Rng(11);
    for _ in 0..n {
        let s = sampler.sample(rng.next());
        match s.measure {
            SpectralMeasure::Continuous => {
                let b = (((s.lambda * 1e9 - 360.0) / width) as usize).min(bins - 1);
                observed[b] += 1.0;
            }
            SpectralMeasure::Line => {
                let j = lines
                    .iter()
                    .position(|l| l.0 == s.lambda)
                    .expect("line not declared");
                observed[bins + j] += 1.0;
            }
            SpectralMeasure::Monochromatic => panic!("RGB sensor"),
        }
    }
    // Expected counts: the declared continuous pdf integrated per bin (Simpson, 40 panels), the
    // declared line probabilities.
    let mut expected = Vec::with_capacity(observed.len());
    for b in 0..bins {
        let (a, h) = (360.0 + b as f64 * width, width / 40.0);
        let mut acc = 0.0;
        for i in 0..=40 {
            let w = if i == 0 || i == 40 {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            acc += w * sampler.continuous_pdf((a + i as f64 * h) * 1e-9);
        }
        expected.push(acc * h / 3.0 * n as f64);
    }
    expected.extend(lines.iter().map(|l| l.1 * n as f64));
    let total: f64 = expected.iter().sum();
    assert!(
        (total / n as f64 - 1.0).abs() < 1e-6,
        "declared probabilities sum to {}",
        total / n as f64
    );
    // Pool bins expected below 5 counts (standard χ² practice, as Mitsuba's chi2 tests do).
    let (mut chi2, mut dof, mut pool_o, mut pool_e) = (0.0, -1.0, 0.0, 0.0);
    for (o, e) in observed.iter().zip(&expected) {
        if *e < 5.0 {
            pool_o += o;
            pool_e += e;
            continue;
        }
        chi2 += (o - e) * (o - e) / e;
        dof += 1.0;
    }
    if pool_e > 0.0 {
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e.max(1e-300);
        dof += 1.0;
    }
    let z = chi2_z(chi2, dof);
    assert!(
        z < 3.7,
        "χ² = {chi2} with {dof} dof (z = {z}) rejects the declared pdf"
    );
}

#[test]
fn lines_and_continuous_emitters_mix() {
    let bb = Spectrum::blackbody(4000.0).unwrap();
    let l = lines();
    let sampler = WavelengthSampler::new(SensorResponse::Rgb, &[&bb, &l]).unwrap();
    // Four visible distinct lines (546.1 nm merged with its duplicate); 300 and 1064 nm dropped.
    let ls = sampler.lines();
    assert_eq!(ls.len(), 4, "{ls:?}");
    assert!(ls
        .iter()
        .all(|&(w, p)| (360e-9..=830e-9).contains(&w) && p > 0.0));
    // Each emitter gets half of the samples (equal shares by construction).
    assert!((sampler.continuous_probability() - 0.5).abs() < 1e-12);
    // A spectrum listed twice counts twice: 2 of 3 shares.
    let twice = WavelengthSampler::new(SensorResponse::Rgb, &[&bb, &l, &bb]).unwrap();
    assert!((twice.continuous_probability() - 2.0 / 3.0).abs() < 1e-12);
    let line_sum: f64 = ls.iter().map(|x| x.1).sum();
    assert!((line_sum - 0.5).abs() < 1e-12);
    // Line masses are weight × sensitivity: compare 546.1 nm (weight 3 + 1) with 435.8 nm (2).
    let s = |w: f64| {
        let c = cie::cmf(w);
        c[0] + c[1] + c[2]
    };
    let p = |w: f64| ls.iter().find(|x| (x.0 - w).abs() < 1e-15).unwrap().1;
    let expected_ratio = 4.0 * s(546.1e-9) / (2.0 * s(435.8e-9));
    assert!((p(546.1e-9) / p(435.8e-9) / expected_ratio - 1.0).abs() < 1e-9);
    // Measures: a sampled line sees only lines; a continuous draw sees only continuous parts.
    let mut saw = (false, false);
    for i in 0..1000 {
        let smp = sampler.sample((i as f64 + 0.5) / 1000.0);
        match smp.measure {
            SpectralMeasure::Line => {
                saw.0 = true;
                assert_eq!(bb.eval_emission(smp.lambda, smp.measure), 0.0);
                assert!(l.eval_emission(smp.lambda, smp.measure) > 0.0);
            }
            SpectralMeasure::Continuous => {
                saw.1 = true;
                assert_eq!(l.eval_emission(smp.lambda, smp.measure), 0.0);
            }
            SpectralMeasure::Monochromatic => panic!(),
        }
        assert!(smp.weight.iter().all(|w| w.is_finite() && *w >= 0.0));
    }
    assert!(saw.0 && saw.1);
}

#[test]
fn monochrome_sensor() {
    let bb = Spectrum::blackbody(3000.0).unwrap();
    let l = lines();
    let sampler = WavelengthSampler::new(
        SensorResponse::Monochrome {
            wavelength: 546.1e-9,
        },
        &[&bb, &l],
    )
    .unwrap();
    for u in [0.0, 0.3, 0.999_999] {
        let s = sampler.sample(u);
        assert_eq!(s.lambda, 546.1e-9);
        assert_eq!(s.measure, SpectralMeasure::Monochromatic);
        assert_eq!(s.weight, [1.0, 0.0, 0.0]);
    }
    // Continuous spectra give their value, lines at λ0 their weight (3 + 1, the duplicate is
    // within the relative tolerance), lines elsewhere nothing.
    assert_eq!(
        bb.eval_emission(546.1e-9, SpectralMeasure::Monochromatic),
        bb.eval(546.1e-9)
    );
    assert!((l.eval_emission(546.1e-9, SpectralMeasure::Monochromatic) - 4.0).abs() < 1e-12);
    assert_eq!(
        l.eval_emission(546.2e-9, SpectralMeasure::Monochromatic),
        0.0
    );
    // Radio: a 3.5 GHz sensor far outside the CIE range is fine.
    let radio =
        WavelengthSampler::new(SensorResponse::Monochrome { wavelength: 0.0857 }, &[]).unwrap();
    assert_eq!(radio.sample(0.5).lambda, 0.0857);
    assert!(WavelengthSampler::new(SensorResponse::Monochrome { wavelength: -1.0 }, &[]).is_err());
}

#[test]
fn degenerate_inputs_fall_back_to_the_sensor_and_never_nan() {
    let zero = Spectrum::uniform(0.0).unwrap();
    let negative = Spectrum::uniform(-3.0).unwrap();
    let invisible = Spectrum::lines(vec![(1.5e-6, 1.0)]).unwrap();
    let empty = WavelengthSampler::new(SensorResponse::Rgb, &[]).unwrap();
    for emitters in [vec![&zero], vec![&negative, &invisible], vec![]] {
        let s = WavelengthSampler::new(SensorResponse::Rgb, &emitters).unwrap();
        assert_eq!(s.continuous_probability(), 1.0);
        assert!(s.lines().is_empty());
        for i in 0..=470 {
            let l = (360.0 + i as f64) * 1e-9;
            assert_eq!(s.continuous_pdf(l), empty.continuous_pdf(l));
            // Sensor-only density ∝ x̄ + ȳ + z̄.
            let c = cie::cmf(l);
            let ratio = s.continuous_pdf(l) / (c[0] + c[1] + c[2]);
            let c0 = cie::cmf(555e-9);
            assert!(
                (ratio / (s.continuous_pdf(555e-9) / (c0[0] + c0[1] + c0[2])) - 1.0).abs() < 1e-9
            );
        }
    }
    let bb = Spectrum::blackbody(6500.0).unwrap();
    let l = lines();
    let s = WavelengthSampler::new(SensorResponse::Rgb, &[&bb, &l]).unwrap();
    for u in [
        0.0,
        1e-300,
        0.25,
        0.5,
        0.999_999_999_999,
        1.0 - f64::EPSILON / 2.0,
        1.0,
        7.0,
        -1.0,
        f64::NAN,
    ] {
        let a = s.sample(u);
        assert!(
            a.lambda.is_finite() && (360e-9..=830e-9).contains(&a.lambda),
            "u = {u}: {a:?}"
        );
        assert!(
            a.weight.iter().all(|w| w.is_finite() && *w >= 0.0),
            "u = {u}: {a:?}"
        );
        assert_eq!(a, s.sample(u), "deterministic");
    }
    // Sampled wavelengths increase with u within the continuous branch (inversion method).
    let mut prev = 0.0;
    for i in 0..1000 {
        let u = i as f64 / 1000.0 * s.continuous_probability();
        let a = s.sample(u);
        assert!(a.lambda >= prev);
        prev = a.lambda;
    }
}

#[test]
fn continuous_branch_inverts_its_declared_cdf() {
    // sample(u) must land where the declared CDF equals u: CDF(λ) = ∫ p from 360 nm to λ, by
    // Simpson's rule per 1 nm bin (exact for the quadratic integral of a linear density).
    let bb = Spectrum::blackbody(2200.0).unwrap();
    let rgb = Spectrum::rgb_illuminant([0.1, 0.9, 0.3]).unwrap();
    let l = lines();
    let sampler = WavelengthSampler::new(SensorResponse::Rgb, &[&bb, &rgb, &l]).unwrap();
    let pc = sampler.continuous_probability();
    let simpson = |a: f64, b: f64| {
        let m = 0.5 * (a + b);
        let p = |x: f64| sampler.continuous_pdf(x * 1e-9);
        (b - a) / 6.0 * (p(a) + 4.0 * p(m) + p(b))
    };
    let cdf = |lambda: f64| {
        let nm = lambda * 1e9;
        let whole = (nm - 360.0).floor().max(0.0) as usize;
        let full: f64 = (0..whole)
            .map(|i| simpson(360.0 + i as f64, 361.0 + i as f64))
            .sum();
        full + simpson(360.0 + whole as f64, nm)
    };
    for i in 0..2000 {
        let u = (i as f64 + 0.5) / 2000.0 * pc;
        let s = sampler.sample(u);
        assert_eq!(s.measure, SpectralMeasure::Continuous);
        let c = cdf(s.lambda);
        assert!((c - u).abs() < 1e-9, "u = {u}: CDF(λ = {}) = {c}", s.lambda);
    }
}
