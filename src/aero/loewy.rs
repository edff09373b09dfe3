//! Loewy's lift deficiency function for a hovering rotor with a returning wake, and Miller's
//! low-frequency limit (paper Eq. 22, corrected as in docs/MODEL.md §3).
//!
//! Loewy (1957): C'(k, h, m) = [H1 + 2·J1·W] / [H1 + i·H0 + 2·(J1 + i·J0)·W],
//! W = 1 / (e^(k·h)·e^(i·2π·m) - 1), Bessel and Hankel functions (second kind) at k.
//! - k = ωb/U, the reduced frequency;
//! - h = 2π·λ·R / (N_b·b), the vertical spacing of the wake layers in semichords (the wake
//!   convects down at v_i = λΩR and N_b blades lay a layer every 2π/(N_bΩ));
//! - m = ω / (N_b·Ω), the frequency ratio to blade passage (collective mode: all blades in
//!   phase). The phase factor e^(i2πm) is Eq. 11.
//!
//! As h → ∞ (no returning wake) W → 0 and C' is Theodorsen's C(k). As k → 0 at integer m,
//! C' → 1/(1 + π/h) = 1/(1 + N_b·b/(2λR)), which with λ = √(C_T/2) is Miller's
//! C = 1/(1 + N_b·b/(R·√(2·C_T,0))).

use std::f64::consts::PI;

use num_complex::Complex64;

use super::theodorsen::{bessel_j0_j1_y0_y1, hankel2_0_1};

/// Wake layer spacing h in semichords, h = 2π|λ|R/(N_b·b), λ the ratio at which the wake
/// convects (λ + λ_c in climb). A strip trimmed to negative thrust (docs/MODEL.md §3.2) sheds
/// its wake upward: the mirror image of the positive case, with the same spacing, so h ≥ 0.
pub fn wake_spacing(
    inflow_ratio: f64,
    rotor_radius_m: f64,
    blade_count: u32,
    semichord_m: f64,
) -> f64 {
    2.0 * PI * inflow_ratio.abs() * rotor_radius_m / (blade_count as f64 * semichord_m)
}

/// Loewy's C'(k, h, m); `k` > 0.
pub fn loewy(k: f64, wake_spacing_semichords: f64, frequency_ratio_m: f64) -> Complex64 {
    let (j0, j1, _, _) = bessel_j0_j1_y0_y1(k);
    let (h0, h1) = hankel2_0_1(k);
    let i = Complex64::i();
    // W = 1/(e^(kh)·e^(i2πm) - 1) written with z = e^(-kh)·e^(-i2πm), |z| < 1, so that a
    // distant wake (large kh) gives W → 0 instead of overflowing.
    let z = Complex64::from_polar(
        (-k * wake_spacing_semichords).exp(),
        -2.0 * PI * frequency_ratio_m,
    );
    let w = z / (1.0 - z);
    (h1 + 2.0 * j1 * w) / (h1 + i * h0 + 2.0 * (j1 + i * j0) * w)
}

/// Miller's lift deficiency C = 1/(1 + N_b·b/(R·√(2·|C_T,0|))) (paper Eq. 22, fraction
/// restored). A negative mean thrust is the mirror image of the positive one (hover momentum of
/// either sign, docs/MODEL.md §3.2), with the same deficiency; at zero thrust C = 0.
pub fn miller(
    blade_count: u32,
    semichord_m: f64,
    rotor_radius_m: f64,
    thrust_coefficient: f64,
) -> f64 {
    let root = (2.0 * thrust_coefficient.abs()).sqrt();
    if root == 0.0 {
        return 0.0;
    }
    1.0 / (1.0 + blade_count as f64 * semichord_m / (rotor_radius_m * root))
}

#[cfg(test)]
mod tests {
    use super::super::theodorsen::theodorsen;
    use super::*;

    /// Loewy (1957): with the wake layers infinitely far apart the function is Theodorsen's.
    #[test]
    fn loewy_with_infinite_wake_spacing_equals_theodorsen() {
        for k in [0.05, 0.1, 0.3, 0.5, 1.0, 2.0] {
            for m in [0.0, 0.25, 0.5, 1.3] {
                let d = (loewy(k, 1e4, m) - theodorsen(k)).norm();
                assert!(d < 1e-12, "k = {k}, m = {m}: |C' - C| = {d}");
            }
        }
    }

    /// Miller (1964) is the low-frequency limit of Loewy at integer m (docs/MODEL.md §3).
    #[test]
    fn loewy_at_low_frequency_equals_miller() {
        let (nb, b, r, ct): (u32, f64, f64, f64) = (4, 0.05, 1.0, 0.008263);
        let lambda = (ct / 2.0).sqrt();
        let h = wake_spacing(lambda, r, nb, b);
        let c_miller = miller(nb, b, r, ct);
        for m in [0.0, 1.0, 2.0] {
            let c = loewy(1e-6, h, m);
            assert!(
                (c.re - c_miller).abs() < 1e-4,
                "m = {m}: {c} vs Miller {c_miller}"
            );
            assert!(c.im.abs() < 1e-3, "m = {m}: {c}");
        }
        assert!((c_miller - 0.391).abs() < 5e-4, "Table 3, N_b = 4");
    }

    /// The paper's Table 3 Miller column from its C_T,0 column (R = 1 m, b = 0.05 m).
    #[test]
    fn miller_reproduces_paper_table3_column() {
        for (nb, ct, c) in [
            (1, 0.003255, 0.617),
            (2, 0.005248, 0.506),
            (3, 0.006967, 0.440),
            (4, 0.008263, 0.391),
        ] {
            let got = miller(nb, 0.05, 1.0, ct);
            assert!((got - c).abs() < 6e-4, "N_b = {nb}: {got} vs {c}");
        }
    }

    /// A negative-thrust trim has the wake spacing of its mirror image: Loewy's C' at ±λ agree.
    #[test]
    fn wake_spacing_of_negative_inflow_is_that_of_its_mirror_image() {
        let up = wake_spacing(0.0643, 1.0, 4, 0.05);
        assert!((up - 2.0 * PI * 0.0643 / 0.2).abs() < 1e-12);
        assert_eq!(wake_spacing(-0.0643, 1.0, 4, 0.05), up);
    }
}
