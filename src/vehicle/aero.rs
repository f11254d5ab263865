//! Aerodynamics: quasi-steady normal force distributed along the body, linear in the local
//! angle of attack, and the axial force; coefficients against Mach number.
//!
//! Normal force per unit length n(s) = q S dC_N_alpha/ds(s, M) alpha_loc(s). The cone's
//! share C_N_alpha,cone(M) is distributed as its cross-section grows (slender-body theory:
//! dC_N/ds proportional to dA/ds, linear in the distance from the tip); the cylinder's share
//! C_N_alpha,cyl(M) is spread uniformly over the cylinder. Axial force D = q S C_A(M).
//! Validity: small angles of attack (linear normal force), attached flow, Mach 0 to the
//! table's end (held beyond).

use super::definition::AerodynamicsDef;
use super::definition::Range;
use super::parts::{table, verr, VehicleError};
use crate::numerics::Table;

/// The aerodynamic tables, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Aerodynamics {
    /// C_N_alpha of the cone against Mach (1/rad).
    pub cone_normal_force_slope: Table,
    /// C_N_alpha of the cylinder against Mach (1/rad).
    pub cylinder_normal_force_slope: Table,
    /// C_A against Mach.
    pub axial_force_coefficient: Table,
    /// Station where the cone starts (m): L - cone length.
    pub cone_base_station_m: f64,
    /// Length L (m).
    pub length_m: f64,
}

impl Aerodynamics {
    /// Validates the `[aerodynamics]` tables.
    pub fn new(
        path: &str,
        a: &AerodynamicsDef,
        length: f64,
        _diameter: f64,
        cone: f64,
    ) -> Result<Aerodynamics, VehicleError> {
        let k = |f: &str| format!("aerodynamics.{f}");
        let mk = |ykey: &str, y: &[f64]| table(path, &k("mach"), &a.mach, &k(ykey), y);
        let cone_t = mk(
            "cone_normal_force_slope_per_rad",
            &a.cone_normal_force_slope_per_rad,
        )?;
        let cyl_t = mk(
            "cylinder_normal_force_slope_per_rad",
            &a.cylinder_normal_force_slope_per_rad,
        )?;
        let ca_t = mk("axial_force_coefficient", &a.axial_force_coefficient)?;
        if a.mach[0] != 0.0 {
            return Err(verr(
                path,
                "aerodynamics.mach[0]",
                format!("{} must be 0", a.mach[0]),
            ));
        }
        for (key, vals, hi) in [
            (
                "cone_normal_force_slope_per_rad",
                &a.cone_normal_force_slope_per_rad,
                10.0,
            ),
            (
                "cylinder_normal_force_slope_per_rad",
                &a.cylinder_normal_force_slope_per_rad,
                10.0,
            ),
            ("axial_force_coefficient", &a.axial_force_coefficient, 5.0),
        ] {
            for (i, &v) in vals.iter().enumerate() {
                let k = format!("aerodynamics.{key}[{i}]");
                Range::within(&k, 0.0, hi, "").check(path, v)?;
            }
        }
        if cone <= 0.0 && a.cone_normal_force_slope_per_rad.iter().any(|&c| c > 0.0) {
            return Err(verr(path, "aerodynamics.cone_normal_force_slope_per_rad", "a vehicle without a nose cone (geometry.nose_cone_length_m = 0) cannot carry cone normal force"));
        }
        Ok(Aerodynamics {
            cone_normal_force_slope: cone_t,
            cylinder_normal_force_slope: cyl_t,
            axial_force_coefficient: ca_t,
            cone_base_station_m: length - cone,
            length_m: length,
        })
    }

    /// (C_N_alpha,cone, C_N_alpha,cyl, C_A) at Mach `mach`. The three tables share the
    /// definition's one Mach grid, so the place on it is found once (each table looks
    /// itself up if they were given different grids).
    pub fn coefficients(&self, mach: f64) -> (f64, f64, f64) {
        let (cone, cyl, ca) = (
            &self.cone_normal_force_slope,
            &self.cylinder_normal_force_slope,
            &self.axial_force_coefficient,
        );
        if cone.xs() == cyl.xs() && cone.xs() == ca.xs() {
            let at = cone.locate(mach);
            (cone.at(at), cyl.at(at), ca.at(at))
        } else {
            (cone.eval(mach), cyl.eval(mach), ca.eval(mach))
        }
    }

    /// Share of the cone's C_N_alpha carried between stations a <= b (fraction of 1).
    pub fn cone_share(&self, a: f64, b: f64) -> f64 {
        let (c0, l) = (self.cone_base_station_m, self.length_m);
        let lc = l - c0;
        if lc <= 0.0 {
            return 0.0;
        }
        // density 2 (L - s) / lc^2 on [c0, L]; its integral from c0 to x is 1 - ((L - x)/lc)^2
        let cum = |x: f64| {
            let x = x.clamp(c0, l);
            1.0 - ((l - x) / lc).powi(2)
        };
        cum(b) - cum(a)
    }

    /// Share of the cylinder's C_N_alpha carried between stations a <= b.
    pub fn cylinder_share(&self, a: f64, b: f64) -> f64 {
        let c0 = self.cone_base_station_m;
        if c0 <= 0.0 {
            return 0.0;
        }
        (b.min(c0) - a.max(0.0)).max(0.0) / c0
    }

    /// Station of the centre of pressure at Mach `mach` (m from the gimbal).
    pub fn centre_of_pressure(&self, mach: f64) -> f64 {
        let (cn, cy, _) = self.coefficients(mach);
        let lc = self.length_m - self.cone_base_station_m;
        // cone centroid of a density linear in the distance from the tip: 2/3 lc from the tip
        let s_cone = self.length_m - 2.0 / 3.0 * lc;
        let s_cyl = 0.5 * self.cone_base_station_m;
        if cn + cy == 0.0 {
            return s_cone;
        }
        (cn * s_cone + cy * s_cyl) / (cn + cy)
    }
}
