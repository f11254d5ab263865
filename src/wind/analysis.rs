//! Profile analysis: peak wind, maximum shear at given layer thicknesses, and RMS vector
//! wind differences between profiles in altitude bands (the seed paper's table).
//!
//! Shear over a layer is |V(h + dh) - V(h)| / dh (1/s), with V the wind speed (the
//! magnitude of the vector, as in the paper's figures and Table I). The search covers the
//! measured altitudes only, not the extension to the surface.

use super::WindProfile;
use serde::Serialize;

/// The strongest wind of a profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeakWind {
    /// Peak wind speed (m/s).
    pub speed_m_s: f64,
    /// Altitude of the peak (m).
    pub altitude_m: f64,
}

/// The layer of given thickness with the largest shear.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShearLayer {
    /// Layer thickness dh (m).
    pub thickness_m: f64,
    /// Bottom of the layer h (m).
    pub bottom_m: f64,
    /// Top of the layer h + dh (m).
    pub top_m: f64,
    /// Speed change across the layer V(h + dh) - V(h) (m/s); its sign says whether the
    /// wind increases (positive) or decreases with height.
    pub speed_change_m_s: f64,
    /// Shear |dV| / dh (1/s).
    pub shear_per_s: f64,
}

/// The peak wind speed of `p` and its altitude (the lowest, if several points tie).
pub fn peak_wind(p: &WindProfile) -> PeakWind {
    let (i, s) = p
        .speeds_m_s()
        .iter()
        .copied()
        .enumerate()
        .fold(
            (0, f64::MIN),
            |best, (i, s)| if s > best.1 { (i, s) } else { best },
        );
    PeakWind {
        speed_m_s: s,
        altitude_m: p.altitudes_m()[i],
    }
}

/// The layer of thickness `thickness_m` (m) with the largest shear of `p`, or `None` if
/// the profile spans less than one layer thickness (or the thickness is not positive).
///
/// Exact for the piecewise-linear profile: |V(h + dh) - V(h)| is piecewise linear in h,
/// with corners where h or h + dh meets a point, so its maximum is at one of them.
pub fn max_shear(p: &WindProfile, thickness_m: f64) -> Option<ShearLayer> {
    let (lo, hi) = (p.bottom_m(), p.top_m());
    if !(thickness_m > 0.0) || hi - lo < thickness_m {
        return None;
    }
    let speed = |h: f64| p.sample(h).speed_m_s;
    let mut best: Option<ShearLayer> = None;
    let candidates = p
        .altitudes_m()
        .iter()
        .flat_map(|&h| [h, h - thickness_m])
        .filter(|&h| h >= lo && h + thickness_m <= hi + 1e-9 * hi.abs().max(1.0));
    for h in candidates {
        let top = (h + thickness_m).min(hi);
        let dv = speed(top) - speed(h);
        let shear = dv.abs() / thickness_m;
        if best.is_none_or(|b| shear > b.shear_per_s) {
            best = Some(ShearLayer {
                thickness_m,
                bottom_m: h,
                top_m: h + thickness_m,
                speed_change_m_s: dv,
                shear_per_s: shear,
            });
        }
    }
    best
}

/// RMS vector wind difference (m/s) of profiles `a` and `b` in the altitude band
/// [`lo_m`, `hi_m`]: sqrt(mean |W_a(h) - W_b(h)|^2) on a common grid every `step_m` metres.
///
/// Only altitudes measured by both profiles count. `None` when they share less than half
/// of the band (the paper's "--", as for trail B, which ends at 37,000 ft).
pub fn rms_vector_difference(
    a: &WindProfile,
    b: &WindProfile,
    lo_m: f64,
    hi_m: f64,
    step_m: f64,
) -> Option<f64> {
    let from = lo_m.max(a.bottom_m()).max(b.bottom_m());
    let to = hi_m.min(a.top_m()).min(b.top_m());
    if !(hi_m > lo_m) || !(step_m > 0.0) || to - from < 0.5 * (hi_m - lo_m) {
        return None;
    }
    let n = ((to - from) / step_m).floor() as usize;
    let mut sum = 0.0;
    for i in 0..=n {
        let h = from + i as f64 * step_m;
        let (wa, wb) = (a.sample(h), b.sample(h));
        let de = wa.east_m_s - wb.east_m_s;
        let dn = wa.north_m_s - wb.north_m_s;
        sum += de * de + dn * dn;
    }
    Some((sum / (n + 1) as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::{components_from_direction, ProfileMetadata};

    fn polar(h: &[f64], s: &[f64], dir: f64) -> WindProfile {
        let (e, n): (Vec<f64>, Vec<f64>) =
            s.iter().map(|&x| components_from_direction(x, dir)).unzip();
        WindProfile::from_components(ProfileMetadata::default(), h.to_vec(), e, n).unwrap()
    }

    #[test]
    fn shear_of_a_ramp_is_its_slope() {
        // 0 to 1000 m flat at 10, ramp to 40 at 1500 m, flat to 3000 m
        let p = polar(
            &[0.0, 1000.0, 1500.0, 3000.0],
            &[10.0, 10.0, 40.0, 40.0],
            270.0,
        );
        let l = max_shear(&p, 500.0).unwrap();
        assert!((l.shear_per_s - 30.0 / 500.0).abs() < 1e-12);
        assert!((l.bottom_m - 1000.0).abs() < 1e-9);
        // a layer thicker than the ramp sees the whole change spread over it
        let l = max_shear(&p, 1000.0).unwrap();
        assert!((l.shear_per_s - 30.0 / 1000.0).abs() < 1e-12);
        // thinner than the ramp: the ramp's slope
        let l = max_shear(&p, 100.0).unwrap();
        assert!((l.shear_per_s - 0.06).abs() < 1e-12);
        assert!(max_shear(&p, 5000.0).is_none());
        let pk = peak_wind(&p);
        assert_eq!(pk.speed_m_s, 40.0);
        assert_eq!(pk.altitude_m, 1500.0);
    }

    #[test]
    fn decreasing_layers_have_negative_change() {
        let p = polar(&[0.0, 1000.0, 1200.0], &[50.0, 50.0, 10.0], 270.0);
        let l = max_shear(&p, 200.0).unwrap();
        assert!((l.speed_change_m_s + 40.0).abs() < 1e-12);
        assert!((l.shear_per_s - 0.2).abs() < 1e-12);
    }

    #[test]
    fn rms_difference_of_a_constant_offset() {
        let h: Vec<f64> = (0..=100).map(|i| i as f64 * 100.0).collect();
        let a = polar(&h, &vec![20.0; h.len()], 270.0);
        let b = polar(&h, &vec![23.0; h.len()], 270.0);
        // a 90-degree turn of a 4 m/s wind against a 3 m/s one: |d| = 5
        let c = polar(&h, &vec![4.0; h.len()], 0.0);
        let d = polar(&h, &vec![3.0; h.len()], 90.0);
        let r = rms_vector_difference(&a, &b, 1000.0, 5000.0, 10.0).unwrap();
        assert!((r - 3.0).abs() < 1e-12);
        let r = rms_vector_difference(&c, &d, 1000.0, 5000.0, 10.0).unwrap();
        assert!((r - 5.0).abs() < 1e-12);
        // a band beyond the data
        assert!(rms_vector_difference(&a, &b, 9000.0, 20000.0, 10.0).is_none());
    }
}
