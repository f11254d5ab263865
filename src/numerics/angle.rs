//! The sine and cosine of an angle in degrees, exact at the compass points.

/// (sin d, cos d) of an angle `d` in degrees, exact at every multiple of 90 degrees (0, 1
/// or -1, never -0), so that a wind from due west resolved about an east azimuth has no
/// crosswind at all, where `d.to_radians().sin_cos()` leaves cos(270 deg) = -1.8e-16.
/// Between them the angle is reduced to within 45 degrees of a compass point in degrees,
/// exactly, before the conversion to radians, so that the conversion rounds an angle of at
/// most 0.79 rad.
pub fn sin_cos_deg(d: f64) -> (f64, f64) {
    let r = d.rem_euclid(360.0);
    let q = (r / 90.0).round();
    let x = r - 90.0 * q; // within [-45, 45] degrees, exact (Sterbenz)
    let (s, c) = if x == 0.0 {
        (0.0, 1.0)
    } else {
        x.to_radians().sin_cos()
    };
    // -0.0 is written 0.0: a component along one axis is zero, not a signed zero
    let neg = |v: f64| if v == 0.0 { 0.0 } else { -v };
    match q as i64 % 4 {
        0 => (s, c),
        1 => (c, neg(s)),
        2 => (neg(s), neg(c)),
        _ => (neg(c), s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compass_points_are_exact_and_the_rest_agrees_with_radians() {
        for (d, want) in [
            (0.0, (0.0, 1.0)),
            (90.0, (1.0, 0.0)),
            (180.0, (0.0, -1.0)),
            (270.0, (-1.0, 0.0)),
            (360.0, (0.0, 1.0)),
            (-90.0, (-1.0, 0.0)),
            (450.0, (1.0, 0.0)),
        ] {
            let got = sin_cos_deg(d);
            assert_eq!(got, want, "{d} deg");
            assert!(got.0.is_sign_positive() || got.0 < 0.0, "{d}: no -0");
            assert!(got.1.is_sign_positive() || got.1 < 0.0, "{d}: no -0");
        }
        // against the radian functions everywhere else: to_radians of an angle up to 721 deg
        // (12.6 rad) rounds by up to 1.4e-15 rad, which the radians' sine and cosine carry
        let mut d = -721.3;
        while d < 721.0 {
            let (s, c) = sin_cos_deg(d);
            let (s0, c0) = d.to_radians().sin_cos();
            assert!((s - s0).abs() < 3e-15 && (c - c0).abs() < 3e-15, "{d}");
            d += 0.37;
        }
        // and closer on one turn, where the radians round least (by up to 7e-16 at 6.3 rad)
        let mut d = 0.0;
        while d < 360.0 {
            let (s, c) = sin_cos_deg(d);
            let (s0, c0) = d.to_radians().sin_cos();
            assert!((s - s0).abs() < 1e-15 && (c - c0).abs() < 1e-15, "{d}");
            d += 0.37;
        }
        assert!(sin_cos_deg(f64::NAN).0.is_nan());
    }
}
