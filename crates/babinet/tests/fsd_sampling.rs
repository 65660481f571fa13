//! The FSD sampler (Alg. 3 with exact horizon truncation and defensive mixture): the pdf is a
//! true solid-angle density (∫p dω = 1), samples follow it (χ²), the reported pdf and weight are
//! consistent with `pdf`/`eval`, and E[f cosθ/p] is the diffracted albedo ∫ŵ d²ξ / P_Ā.

mod fsd_common;
use babinet::optics::fsd::FsdLobe;
use babinet::rng::SampleStream;
use fsd_common::*;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

fn double_slit() -> FsdLobe {
    let m = MESH_HALF;
    let mut tris = rect(-m, -12.0, -m, m);
    tris.extend(rect(-4.0, 4.0, -m, m));
    tris.extend(rect(12.0, m, -m, m));
    lobe(&sheet(&tris, flat), params())
}

/// The double slit's screen cut into 50 rows (a tessellated wall): each slit side is split at
/// every row, and all of them share one lobe shape (lobe.rs, shape slots).
fn tessellated_double_slit() -> FsdLobe {
    let m = MESH_HALF;
    let rows = 50;
    let y = |i: usize| -m + 2.0 * m * i as f64 / rows as f64;
    let mut tris = Vec::new();
    for i in 0..rows {
        for (x0, x1) in [(-m, -12.0), (-4.0, 4.0), (12.0, m)] {
            tris.extend(rect(x0, x1, y(i), y(i + 1)));
        }
    }
    lobe(&sheet(&tris, flat), params())
}

/// Short edges (1.5λ), where the edge lobes are far wider than the beam's pattern.
fn polygon_hole() -> FsdLobe {
    let c = v(20.0, 0.0);
    lobe(
        &sheet(&square_minus_hole(&ngon(c, 15.0, 64), c), flat),
        params(),
    )
}

fn tilted_slit() -> FsdLobe {
    let beta = 30f64.to_radians();
    let m = MESH_HALF / beta.cos();
    let mut tris = rect(-m, 15.0, -MESH_HALF, MESH_HALF);
    tris.extend(rect(25.0, m, -MESH_HALF, MESH_HALF));
    lobe(
        &sheet(&tris, |p| {
            DVec3::new(p.x * beta.cos(), p.y, p.x * beta.sin())
        }),
        params(),
    )
}

/// Polar midpoint quadrature of g over the unit ξ-disc: ln r uniform on [10⁻⁶, 1] × ϕ.
fn disc_integral(g: impl Fn(DVec2) -> f64, n_r: usize, n_phi: usize) -> f64 {
    let (l0, l1) = ((1e-6f64).ln(), 0.0);
    let mut acc = 0.0;
    for i in 0..n_r {
        let a = l0 + (l1 - l0) * i as f64 / n_r as f64;
        let b = l0 + (l1 - l0) * (i + 1) as f64 / n_r as f64;
        let (ra, rb) = (a.exp(), b.exp());
        let r = ((ra * ra + rb * rb) * 0.5).sqrt();
        let ring = 0.5 * (rb * rb - ra * ra) * 2.0 * PI / n_phi as f64;
        for j in 0..n_phi {
            let p = 2.0 * PI * (j as f64 + 0.5) / n_phi as f64;
            acc += g(r * DVec2::from_angle(p)) * ring;
        }
    }
    acc
}

#[test]
fn pdf_integrates_to_one_over_solid_angle() {
    for (name, l) in [
        ("double slit", double_slit()),
        ("tessellated double slit", tessellated_double_slit()),
        ("64-gon", polygon_hole()),
        ("tilted", tilted_slit()),
    ] {
        // ∫ p_ω dω = ∫ p_ξ d²ξ since p_ω = p_ξ cos θ and d²ξ = cos θ dω.
        let total = disc_integral(|x| l.pdf_sines(x), 240, 1024);
        println!("{name}: ∫pdf dω = {total:.5}");
        assert!((total - 1.0).abs() < 5e-3, "{name}: {total}");
        // Spot-check p_ω = p_ξ cos θ through the world-direction interface.
        let w = l.aperture().frame.from_sines(DVec2::new(0.3, -0.2));
        let c = w.dot(l.aperture().frame.z);
        assert!((l.pdf(w) - l.pdf_sines(DVec2::new(0.3, -0.2)) * c).abs() < 1e-12 * l.pdf(w));
    }
}

/// Samples' own pdf and weight equal `pdf` and `eval·cosθ/pdf` of their direction.
#[test]
fn sample_records_are_consistent() {
    let l = tilted_slit();
    let mut n = 0;
    for i in 0..2000 {
        let mut s = SampleStream::new(11, 0, i);
        let u = [s.next_f64(), s.next_f64(), s.next_f64()];
        let Some(x) = l.sample(u) else { continue };
        n += 1;
        let c = x.direction.dot(l.aperture().frame.z);
        let p = l.pdf(x.direction);
        assert!((x.pdf - p).abs() <= 1e-9 * p, "pdf {} vs {p}", x.pdf);
        let w = l.eval(x.direction) * c / p;
        assert!(
            (x.weight - w).abs() <= 1e-9 * w.max(1e-300),
            "weight {} vs {w}",
            x.weight
        );
        assert!((x.direction.length() - 1.0).abs() < 1e-12 && c > 0.0);
    }
    assert!(n > 1990);
}

/// Wilson–Hilferty upper quantile of χ²_ν at standard-normal z.
fn chi2_quantile(nu: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * nu);
    nu * (1.0 - a + z * a.sqrt()).powi(3)
}

/// χ² goodness of fit (Mitsuba-style): bins in (ln r, ϕ) over the ξ-disc, expected counts from
/// quadrature of the pdf, bins with expectation < 5 pooled, significance 10⁻³ per test.
#[test]
fn sampler_passes_chi2() {
    for (name, l) in [
        ("double slit", double_slit()),
        ("tessellated double slit", tessellated_double_slit()),
        ("64-gon", polygon_hole()),
        ("tilted", tilted_slit()),
    ] {
        let (n_r, n_p) = (14usize, 16usize);
        let (l0, l1) = ((1e-4f64).ln(), 0.0);
        let bin = |x: DVec2| -> Option<usize> {
            let r = x.length();
            let t = (r.ln() - l0) / (l1 - l0);
            if !(0.0..1.0).contains(&t) {
                return None;
            }
            let p = (x.y.atan2(x.x) + PI) / (2.0 * PI);
            Some(
                ((t * n_r as f64) as usize).min(n_r - 1) * n_p
                    + ((p * n_p as f64) as usize).min(n_p - 1),
            )
        };
        let samples = 40_000u64;
        let mut observed = vec![0f64; n_r * n_p + 1];
        for i in 0..samples {
            let mut s = SampleStream::new(5, 1, i);
            if let Some(x) = l.sample([s.next_f64(), s.next_f64(), s.next_f64()]) {
                observed[bin(x.xi).unwrap_or(n_r * n_p)] += 1.0;
            }
        }
        // Expected: 24×24 midpoint sub-cells per bin in (ln r, ϕ) with the exact area weights.
        let mut expected = vec![0f64; n_r * n_p + 1];
        let sub = 24;
        for ib in 0..n_r {
            for jb in 0..n_p {
                let mut acc = 0.0;
                for i in 0..sub {
                    let a = l0 + (l1 - l0) * (ib as f64 + i as f64 / sub as f64) / n_r as f64;
                    let b = l0 + (l1 - l0) * (ib as f64 + (i + 1) as f64 / sub as f64) / n_r as f64;
                    let (ra, rb) = (a.exp(), b.exp());
                    let r = ((ra * ra + rb * rb) * 0.5).sqrt();
                    for j in 0..sub {
                        let p = -PI
                            + 2.0 * PI * (jb as f64 + (j as f64 + 0.5) / sub as f64) / n_p as f64;
                        acc += l.pdf_sines(r * DVec2::from_angle(p))
                            * 0.5
                            * (rb * rb - ra * ra)
                            * 2.0
                            * PI
                            / (n_p * sub) as f64;
                    }
                }
                expected[ib * n_p + jb] = acc * samples as f64;
            }
        }
        // r < 10⁻⁴ (and the measure-zero rejected draws): integrate the pdf there too, rather
        // than taking the remainder, which would collect the ~0.3 % quadrature error of the
        // piecewise-constant density into one bin.
        let (s0, s1) = ((1e-9f64).ln(), l0);
        let mut small = 0.0;
        for i in 0..64 {
            let (ra, rb) = (
                (s0 + (s1 - s0) * i as f64 / 64.0).exp(),
                (s0 + (s1 - s0) * (i + 1) as f64 / 64.0).exp(),
            );
            let r = ((ra * ra + rb * rb) * 0.5).sqrt();
            for j in 0..64 {
                let p = 2.0 * PI * (j as f64 + 0.5) / 64.0;
                small +=
                    l.pdf_sines(r * DVec2::from_angle(p)) * 0.5 * (rb * rb - ra * ra) * 2.0 * PI
                        / 64.0;
            }
        }
        expected[n_r * n_p] = small * samples as f64;
        // Pool small bins into one.
        let (mut chi2, mut dof, mut pool_e, mut pool_o) = (0.0, 0usize, 0.0, 0.0);
        for (e, o) in expected.iter().zip(&observed) {
            if *e < 5.0 {
                pool_e += e;
                pool_o += o;
            } else {
                chi2 += (o - e).powi(2) / e;
                dof += 1;
            }
        }
        if pool_e >= 5.0 {
            chi2 += (pool_o - pool_e).powi(2) / pool_e;
            dof += 1;
        }
        let nu = (dof - 1) as f64;
        let limit = chi2_quantile(nu, 3.09); // upper 10⁻³
        println!("{name}: χ² = {chi2:.1} with {nu} dof (limit {limit:.1})");
        assert!(chi2 < limit, "{name}: χ² = {chi2} > {limit}");
    }
}

/// E[f cos θ/p] = ∫ŵ d²ξ / P_Ā = P_diffracted/P_obstacle, with ∫ŵ by deterministic quadrature,
/// and the deterministic `powers` estimate agreeing with both.
#[test]
fn weights_estimate_the_diffracted_albedo() {
    for (name, l) in [
        ("double slit", double_slit()),
        ("tessellated double slit", tessellated_double_slit()),
        ("64-gon", polygon_hole()),
        ("tilted", tilted_slit()),
    ] {
        let quad = disc_integral(|x| l.normalised_intensity(x), 400, 1024);
        let n = 20_000u64;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for i in 0..n {
            let mut s = SampleStream::new(9, 2, i);
            if let Some(x) = l.sample([s.next_f64(), s.next_f64(), s.next_f64()]) {
                sum += x.weight;
                sum2 += x.weight * x.weight;
            }
        }
        let mean = sum / n as f64;
        let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
        let powers = l.powers(4096);
        let albedo = powers.diffracted / powers.obstacle;
        println!(
            "{name}: quadrature {quad:.5}, MC {mean:.5} ± {se:.5}, powers(4096) {albedo:.5}; paper Eq. 35 central {:.4} of P_obstacle",
            l.paper_central_lobe_power() / powers.obstacle
        );
        assert!(
            (mean - quad).abs() < 4.0 * se + 2e-3 * quad,
            "{name}: MC {mean} vs {quad}"
        );
        assert!(
            (albedo - quad).abs() < 0.03 * quad,
            "{name}: powers {albedo} vs {quad}"
        );
        assert!(
            (powers.central + powers.diffracted - powers.obstacle).abs() < 1e-12 * powers.obstacle
        );
        assert!((0.0..=1.0).contains(&powers.surface_fraction));
    }
}
