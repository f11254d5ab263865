//! The structural capability of the vehicle (`[allowables]` of the vehicle file): the
//! allowable line loads and bending moment of each structural section, the factor of safety
//! and the q-alpha limit, against which [`crate::analysis::structural_margins`] judges a
//! flight's loads.
//!
//! The sections are bands of station between the boundaries `section_station_m` (from the
//! gimbal, 0, to the nose tip, L); each indicator has one allowable per section, constant
//! over the band, as a structure is designed section by section (a tank, a skirt, the
//! interstage). A station on a boundary takes the smaller of the two sections' allowables.
//! Every allowable is an ultimate one: the margin of safety is
//! MS = allowable / (factor of safety x limit load) - 1.

use super::parts::verr;
use super::VehicleError;
use serde::Deserialize;

/// The factors of safety a vehicle file may give (and `lvwind verdict --design-allowables`
/// designs with).
pub const FACTOR_OF_SAFETY_RANGE: std::ops::RangeInclusive<f64> = 1.0..=3.0;

/// `[allowables]` as written in the vehicle file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AllowablesDef {
    /// Ultimate factor of safety FS on the limit loads (1 to 3).
    pub factor_of_safety: f64,
    /// Boundaries of the structural sections (m), from 0 (the gimbal) to L (the nose tip),
    /// strictly increasing: n + 1 entries for n sections.
    pub section_station_m: Vec<f64>,
    /// Allowable compressive line load N_c of each section (N per metre of circumference).
    #[serde(default)]
    pub compression_line_load_n_m: Option<Vec<f64>>,
    /// Allowable tensile line load N_t of each section (N per metre of circumference).
    #[serde(default)]
    pub tension_line_load_n_m: Option<Vec<f64>>,
    /// Allowable bending moment |M| of each section (N m), the simpler form.
    #[serde(default)]
    pub bending_moment_n_m: Option<Vec<f64>>,
    /// Allowable q-alpha, q |alpha_total| (Pa rad), of the whole vehicle.
    #[serde(default)]
    pub q_alpha_pa_rad: Option<f64>,
}

/// The allowables, validated (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Allowables {
    /// Ultimate factor of safety FS.
    pub factor_of_safety: f64,
    /// Section boundaries (m), gimbal to nose.
    pub section_station_m: Vec<f64>,
    /// Allowable compressive line load of each section (N/m), if given.
    pub compression_line_load_n_m: Option<Vec<f64>>,
    /// Allowable tensile line load of each section (N/m), if given.
    pub tension_line_load_n_m: Option<Vec<f64>>,
    /// Allowable bending moment of each section (N m), if given.
    pub bending_moment_n_m: Option<Vec<f64>>,
    /// Allowable q-alpha (Pa rad), if given.
    pub q_alpha_pa_rad: Option<f64>,
}

impl Allowables {
    /// The allowable at station `s` (m) of the per-section values `per_section`: the
    /// section holding `s`, on a boundary the smaller of the two.
    pub fn at(&self, per_section: &[f64], s: f64) -> f64 {
        let b = &self.section_station_m;
        let n = per_section.len();
        let j = b[1..n].partition_point(|&x| x < s);
        let here = per_section[j.min(n - 1)];
        // exactly on the boundary above section j: the next section too
        match b.get(j + 1) {
            Some(&x) if x == s && j + 1 < n => here.min(per_section[j + 1]),
            _ => here,
        }
    }

    /// The index of the section holding `s` (on a boundary, the lower one).
    pub fn section_of(&self, s: f64) -> usize {
        let b = &self.section_station_m;
        b[1..b.len() - 1].partition_point(|&x| x < s)
    }
}

impl AllowablesDef {
    /// Validates the section against a vehicle of length `length_m` (file `path`).
    pub(super) fn convert(&self, path: &str, length_m: f64) -> Result<Allowables, VehicleError> {
        let k = |s: &str| format!("allowables.{s}");
        let fs = self.factor_of_safety;
        if !(fs.is_finite() && FACTOR_OF_SAFETY_RANGE.contains(&fs)) {
            return Err(verr(
                path,
                k("factor_of_safety"),
                format!("{fs} is outside the allowed range 1 to 3"),
            ));
        }
        let b = &self.section_station_m;
        let bkey = k("section_station_m");
        if b.len() < 2 {
            return Err(verr(
                path,
                &bkey,
                format!(
                    "needs at least 2 entries (the ends of one section), has {}",
                    b.len()
                ),
            ));
        }
        for (i, &x) in b.iter().enumerate() {
            if !x.is_finite() {
                return Err(verr(
                    path,
                    format!("{bkey}[{i}]"),
                    format!("{x} is not a number"),
                ));
            }
        }
        for (i, w) in b.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(verr(
                    path,
                    format!("{bkey}[{}]", i + 1),
                    format!(
                        "{} must be greater than the entry before it ({}): the boundaries must be strictly increasing",
                        w[1], w[0]
                    ),
                ));
            }
        }
        let tol = 1e-6 * length_m;
        if b[0].abs() > tol || (b[b.len() - 1] - length_m).abs() > tol {
            return Err(verr(
                path,
                &bkey,
                format!(
                    "must run from 0 (the gimbal) to {length_m} m (the nose tip, geometry.length_m), runs from {} to {}",
                    b[0],
                    b[b.len() - 1]
                ),
            ));
        }
        let sections = b.len() - 1;
        let per_section = |name: &str,
                           v: &Option<Vec<f64>>|
         -> Result<Option<Vec<f64>>, VehicleError> {
            let Some(v) = v else { return Ok(None) };
            if v.len() != sections {
                return Err(verr(
                    path,
                    k(name),
                    format!(
                        "has {} entries but there are {sections} sections ({} boundaries in allowables.section_station_m)",
                        v.len(),
                        b.len()
                    ),
                ));
            }
            for (i, &x) in v.iter().enumerate() {
                if !(x.is_finite() && x > 0.0) {
                    return Err(verr(
                        path,
                        format!("allowables.{name}[{i}]"),
                        format!("{x} must be a positive number"),
                    ));
                }
            }
            Ok(Some(v.clone()))
        };
        let a = Allowables {
            factor_of_safety: fs,
            section_station_m: b.clone(),
            compression_line_load_n_m: per_section(
                "compression_line_load_n_m",
                &self.compression_line_load_n_m,
            )?,
            tension_line_load_n_m: per_section(
                "tension_line_load_n_m",
                &self.tension_line_load_n_m,
            )?,
            bending_moment_n_m: per_section("bending_moment_n_m", &self.bending_moment_n_m)?,
            q_alpha_pa_rad: match self.q_alpha_pa_rad {
                Some(q) if !(q.is_finite() && q > 0.0) => {
                    return Err(verr(
                        path,
                        k("q_alpha_pa_rad"),
                        format!("{q} must be a positive number"),
                    ))
                }
                q => q,
            },
        };
        if a.compression_line_load_n_m.is_none()
            && a.tension_line_load_n_m.is_none()
            && a.bending_moment_n_m.is_none()
            && a.q_alpha_pa_rad.is_none()
        {
            return Err(verr(
                path,
                "allowables",
                "gives no allowable: set at least one of compression_line_load_n_m, tension_line_load_n_m, bending_moment_n_m, q_alpha_pa_rad",
            ));
        }
        Ok(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn three() -> Allowables {
        Allowables {
            factor_of_safety: 1.4,
            section_station_m: vec![0.0, 3.0, 9.0, 12.0],
            compression_line_load_n_m: Some(vec![10.0, 20.0, 5.0]),
            tension_line_load_n_m: None,
            bending_moment_n_m: None,
            q_alpha_pa_rad: None,
        }
    }

    #[test]
    fn the_allowable_is_the_sections_and_the_smaller_on_a_boundary() {
        let a = three();
        let v = [10.0, 20.0, 5.0];
        assert_eq!(a.at(&v, 0.0), 10.0);
        assert_eq!(a.at(&v, 1.5), 10.0);
        assert_eq!(a.at(&v, 3.0), 10.0);
        assert_eq!(a.at(&v, 3.1), 20.0);
        assert_eq!(a.at(&v, 9.0), 5.0);
        assert_eq!(a.at(&v, 11.0), 5.0);
        assert_eq!(a.at(&v, 12.0), 5.0);
        assert_eq!(a.section_of(3.0), 0);
        assert_eq!(a.section_of(3.1), 1);
        assert_eq!(a.section_of(12.0), 2);
    }

    #[test]
    fn bad_sections_are_named() {
        let d = |b: Vec<f64>, c: Vec<f64>| AllowablesDef {
            factor_of_safety: 1.4,
            section_station_m: b,
            compression_line_load_n_m: Some(c),
            tension_line_load_n_m: None,
            bending_moment_n_m: None,
            q_alpha_pa_rad: None,
        };
        let e = d(vec![0.0, 5.0, 10.0], vec![1.0]).convert("v.toml", 10.0);
        assert!(e
            .unwrap_err()
            .to_string()
            .contains("compression_line_load_n_m"));
        let e = d(vec![0.0, 5.0, 9.0], vec![1.0, 2.0]).convert("v.toml", 10.0);
        assert!(e.unwrap_err().to_string().contains("nose tip"));
        let e = d(vec![0.0, 5.0, 10.0], vec![1.0, -2.0]).convert("v.toml", 10.0);
        assert!(e.unwrap_err().to_string().contains("[1]"));
        let mut f = d(vec![0.0, 10.0], vec![1.0]);
        f.factor_of_safety = 0.9;
        assert!(f.convert("v.toml", 10.0).is_err());
        assert!(d(vec![0.0, 10.0], vec![1.0])
            .convert("v.toml", 10.0)
            .is_ok());
    }
}
