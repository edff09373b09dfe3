//! Theodorsen's lift deficiency function C(k), exact (docs/MODEL.md §2; the reference of Figure 5).
//!
//! C(k) = H1(k) / (H1(k) + i·H0(k)), H_n = J_n - i·Y_n the Hankel functions of the second kind,
//! k = ωb/U. The Bessel functions come from `libm` (a port of FreeBSD's msun: J0, J1, Y0, Y1 to
//! about 1e-15 relative over the range used here), so no series of our own is needed.

use num_complex::Complex64;

/// J0(x), J1(x), Y0(x), Y1(x) for x > 0.
pub fn bessel_j0_j1_y0_y1(x: f64) -> (f64, f64, f64, f64) {
    (libm::j0(x), libm::j1(x), libm::y0(x), libm::y1(x))
}

/// Hankel functions of the second kind H0⁽²⁾(x), H1⁽²⁾(x) for x > 0.
pub fn hankel2_0_1(x: f64) -> (Complex64, Complex64) {
    let (j0, j1, y0, y1) = bessel_j0_j1_y0_y1(x);
    (Complex64::new(j0, -y0), Complex64::new(j1, -y1))
}

/// Theodorsen's function C(k) = F + iG. At k = 0 it is 1 (the steady limit).
pub fn theodorsen(k: f64) -> Complex64 {
    if k <= 0.0 {
        return Complex64::new(1.0, 0.0);
    }
    let (h0, h1) = hankel2_0_1(k);
    h1 / (h1 + Complex64::i() * h0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/MODEL.md §6 (and the tables in Bisplinghoff, Ashley & Halfman, Aeroelasticity, 1955).
    #[test]
    fn theodorsen_matches_tabulated_values_model_md_section_6() {
        for (k, f, g) in [
            (0.1, 0.83192, -0.17230),
            (0.5, 0.59794, -0.15071),
            (1.0, 0.53943, -0.10027),
        ] {
            let c = theodorsen(k);
            assert!((c.re - f).abs() < 1e-4, "F({k}) = {} vs {f}", c.re);
            assert!((c.im - g).abs() < 1e-4, "G({k}) = {} vs {g}", c.im);
        }
    }

    /// Limits: C → 1 as k → 0 and C → 1/2 as k → ∞ (Theodorsen 1935).
    #[test]
    fn theodorsen_limits() {
        assert!((theodorsen(1e-7) - Complex64::new(1.0, 0.0)).norm() < 1e-5);
        assert!((theodorsen(1e4) - Complex64::new(0.5, 0.0)).norm() < 1e-4);
    }

    /// Abramowitz & Stegun Table 9.1 at x = 1: J0 = 0.7651976866, J1 = 0.4400505857,
    /// Y0 = 0.0882569642, Y1 = -0.7812128213.
    #[test]
    fn bessel_functions_match_abramowitz_stegun_table_9_1() {
        let (j0, j1, y0, y1) = bessel_j0_j1_y0_y1(1.0);
        assert!((j0 - 0.7651976866).abs() < 1e-10);
        assert!((j1 - 0.4400505857).abs() < 1e-10);
        assert!((y0 - 0.0882569642).abs() < 1e-10);
        assert!((y1 + 0.7812128213).abs() < 1e-10);
    }
}
