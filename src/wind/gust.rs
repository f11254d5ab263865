//! The 1-cosine gust: a discrete gust of given amplitude and thickness superposed on a
//! profile, the classic design-gust shape (NASA SP-8035).
//!
//! dV(h) = (A / 2) (1 - cos(2 pi (h - h_c + T/2) / T)) for |h - h_c| <= T/2, zero outside,
//! with A the amplitude (m/s), T the thickness (m) and h_c the centre altitude (m). The
//! gust adds to the wind speed along the local wind direction.

use super::{ProfileMetadata, WindProfile};
use std::f64::consts::PI;

/// A 1-cosine gust.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneMinusCosineGust {
    /// Peak speed increment A (m/s); negative for a lull.
    pub amplitude_m_s: f64,
    /// Thickness T (m): the altitude span of the whole gust.
    pub thickness_m: f64,
    /// Centre altitude h_c (m), where the increment is A.
    pub centre_m: f64,
}

impl OneMinusCosineGust {
    /// The speed increment dV (m/s) at altitude `h` (m).
    pub fn increment(&self, h: f64) -> f64 {
        let x = h - self.centre_m + 0.5 * self.thickness_m;
        if x < 0.0 || x > self.thickness_m {
            0.0
        } else {
            0.5 * self.amplitude_m_s * (1.0 - (2.0 * PI * x / self.thickness_m).cos())
        }
    }
}

/// Why a gust cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GustError {
    /// Thickness not positive or a value not finite.
    #[error("gust {0}")]
    Invalid(String),
    /// The gust would make the wind speed negative.
    #[error("the gust makes the wind speed negative at {altitude_m:.1} m ({speed_m_s:.2} m/s); use a smaller lull")]
    NegativeSpeed {
        /// Where (m).
        altitude_m: f64,
        /// The resulting speed (m/s).
        speed_m_s: f64,
    },
}

/// `profile` with `gust` superposed, resampled so that the gust is resolved with at least
/// 40 points over its thickness; the original points are kept.
pub fn superpose(
    profile: &WindProfile,
    gust: &OneMinusCosineGust,
) -> Result<WindProfile, GustError> {
    let g = gust;
    if !(g.thickness_m > 0.0 && g.thickness_m.is_finite()) {
        return Err(GustError::Invalid(format!(
            "thickness must be positive, got {} m",
            g.thickness_m
        )));
    }
    if !(g.amplitude_m_s.is_finite() && g.centre_m.is_finite()) {
        return Err(GustError::Invalid(
            "amplitude and centre must be finite".into(),
        ));
    }
    let mut hs: Vec<f64> = profile.altitudes_m().to_vec();
    let n = 40;
    for i in 0..=n {
        let h = g.centre_m - 0.5 * g.thickness_m + g.thickness_m * i as f64 / n as f64;
        if h >= 0.0 {
            hs.push(h);
        }
    }
    hs.sort_by(f64::total_cmp);
    // merge points closer than 1 cm, so that written files (0.1 mm resolution) stay increasing
    hs.dedup_by(|a, b| (*a - *b).abs() < 0.01);
    let (mut e, mut no, mut s) = (vec![], vec![], vec![]);
    for &h in &hs {
        let w = profile.sample(h);
        let dv = g.increment(h);
        let speed = w.speed_m_s + dv;
        if speed < 0.0 {
            return Err(GustError::NegativeSpeed {
                altitude_m: h,
                speed_m_s: speed,
            });
        }
        // direction of the local wind; a calm point takes the direction of the nearest point
        let (ue, un) = if w.speed_m_s > 1e-9 {
            (w.east_m_s / w.speed_m_s, w.north_m_s / w.speed_m_s)
        } else {
            let w0 = profile.sample(profile.bottom_m());
            if w0.speed_m_s > 1e-9 {
                (w0.east_m_s / w0.speed_m_s, w0.north_m_s / w0.speed_m_s)
            } else {
                (1.0, 0.0)
            }
        };
        e.push(ue * speed);
        no.push(un * speed);
        s.push(speed);
    }
    let m = &profile.metadata;
    let metadata = ProfileMetadata {
        name: format!("{}+gust", m.name),
        method: Some(format!(
            "{} + a 1-cosine gust of {:.3} m/s over {:.1} m centred at {:.1} m (lvwind gust)",
            m.method.as_deref().unwrap_or(&m.name),
            g.amplitude_m_s,
            g.thickness_m,
            g.centre_m
        )),
        ..m.clone()
    };
    WindProfile::from_parts(metadata, hs, e, no, s).map_err(|e| GustError::Invalid(e.to_string()))
}

/// Checks a gust amplitude (m/s): finite, |A| at most
/// [`MAX_GUST_AMPLITUDE_M_S`](crate::io::MAX_GUST_AMPLITUDE_M_S).
pub fn check_gust_amplitude(amplitude_m_s: f64) -> crate::Result<()> {
    use crate::io::MAX_GUST_AMPLITUDE_M_S;
    if !(amplitude_m_s.is_finite() && amplitude_m_s.abs() <= MAX_GUST_AMPLITUDE_M_S) {
        return Err(crate::Error::Input(format!(
            "--amplitude: {amplitude_m_s} m/s is outside -{MAX_GUST_AMPLITUDE_M_S} to {MAX_GUST_AMPLITUDE_M_S} m/s"
        )));
    }
    Ok(())
}

/// Checks a gust against `profile`: |A| at most [`MAX_GUST_AMPLITUDE_M_S`](crate::io::MAX_GUST_AMPLITUDE_M_S), a thickness of
/// at least [`MIN_GUST_THICKNESS_M`](crate::io::MIN_GUST_THICKNESS_M), and the whole gust between the surface and the top of
/// the profile (a gust does not extend a profile).
pub fn check_gust(profile: &WindProfile, g: &OneMinusCosineGust) -> crate::Result<()> {
    use crate::io::MIN_GUST_THICKNESS_M;
    let bad = crate::Error::Input;
    check_gust_amplitude(g.amplitude_m_s)?;
    if !(g.thickness_m.is_finite() && g.thickness_m >= MIN_GUST_THICKNESS_M) {
        return Err(bad(format!(
            "--thickness: {} m is not a thickness of at least {MIN_GUST_THICKNESS_M} m",
            g.thickness_m
        )));
    }
    let (lo, hi) = (
        g.centre_m - 0.5 * g.thickness_m,
        g.centre_m + 0.5 * g.thickness_m,
    );
    if !(lo >= 0.0 && hi <= profile.top_m()) {
        return Err(bad(format!(
            "--centre/--thickness: the gust spans {lo:.1} to {hi:.1} m, outside the profile's 0 to {:.1} m",
            profile.top_m()
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::components_from_direction;

    #[test]
    fn one_minus_cosine_shape() {
        let g = OneMinusCosineGust {
            amplitude_m_s: 10.0,
            thickness_m: 200.0,
            centre_m: 1000.0,
        };
        assert_eq!(g.increment(899.0), 0.0);
        assert!((g.increment(1000.0) - 10.0).abs() < 1e-12);
        assert!((g.increment(950.0) - 5.0).abs() < 1e-12);
        assert!(g.increment(900.0).abs() < 1e-12 && g.increment(1100.0).abs() < 1e-12);
    }

    #[test]
    fn superposes_on_a_profile() {
        let (e, n) = components_from_direction(20.0, 270.0);
        let p = WindProfile::from_components(
            ProfileMetadata::default(),
            vec![0.0, 5000.0],
            vec![e, e],
            vec![n, n],
        )
        .unwrap();
        let g = OneMinusCosineGust {
            amplitude_m_s: 10.0,
            thickness_m: 300.0,
            centre_m: 2000.0,
        };
        let q = superpose(&p, &g).unwrap();
        assert!((q.sample(2000.0).speed_m_s - 30.0).abs() < 1e-9);
        assert!((q.sample(2000.0).east_m_s - 30.0).abs() < 1e-9);
        assert!((q.sample(1000.0).speed_m_s - 20.0).abs() < 1e-9);
        let lull = OneMinusCosineGust {
            amplitude_m_s: -30.0,
            ..g
        };
        assert!(matches!(
            superpose(&p, &lull),
            Err(GustError::NegativeSpeed { .. })
        ));
        let bad = OneMinusCosineGust {
            thickness_m: 0.0,
            ..g
        };
        assert!(superpose(&p, &bad).is_err());
    }
}
