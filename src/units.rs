//! Unit conversions and the unit system used by reports.
//!
//! Everything inside lvwind is SI (m, kg, s, N, rad). Input files declare their units
//! in their column or key names; reports print either in SI or in the seed paper's
//! units (ft, slug, lb, ft/s, psf, ft-lb), chosen with [`UnitSystem`].

use serde::Serialize;

/// One international foot, m (exact).
pub const FT: f64 = 0.3048;
/// One pound-force, N (exact).
pub const LBF: f64 = 4.448_221_615_260_5;
/// One slug, kg.
pub const SLUG: f64 = 14.593_902_9;
/// One international knot, m/s (exact: 1852 m per hour).
pub const KNOT: f64 = 1852.0 / 3600.0;
/// One pound-force per square foot, Pa.
pub const PSF: f64 = LBF / (FT * FT);
/// One foot-pound-force (moment), N m.
pub const FT_LBF: f64 = FT * LBF;
/// Standard gravity g0, m/s^2 (exact).
pub const G0: f64 = 9.80665;

/// The unit system a report is printed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum UnitSystem {
    /// SI: m, kg, s, N, Pa, N m.
    #[default]
    Si,
    /// The seed paper's units: ft, slug, lb, ft/s, psf, ft-lb.
    Us,
}

/// A quantity kind, so reports convert and label consistently.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Length or altitude: m or ft.
    Length,
    /// Speed: m/s or ft/s.
    Speed,
    /// Acceleration: m/s^2 or ft/s^2.
    Acceleration,
    /// Mass: kg or slug.
    Mass,
    /// Force: N or lb.
    Force,
    /// Pressure (dynamic pressure, static pressure): Pa or psf.
    Pressure,
    /// Moment (bending moment): N m or ft-lb.
    Moment,
    /// Density: kg/m^3 or slug/ft^3.
    Density,
    /// Pitch inertia: kg m^2 or slug ft^2.
    Inertia,
    /// Temperature: K or degrees Rankine.
    Temperature,
    /// A small displacement (modal deflection, slosh displacement, ringing): mm or in.
    Displacement,
    /// A line load (force per length of circumference): N/m or lb/in.
    LineLoad,
}

impl UnitSystem {
    /// The factor that converts an SI value of `q` into this system: `value_here = si * factor`.
    pub fn factor(self, q: Quantity) -> f64 {
        match self {
            UnitSystem::Si if q == Quantity::Displacement => 1e3,
            UnitSystem::Si => 1.0,
            UnitSystem::Us => match q {
                Quantity::Displacement => 1.0 / 0.0254,
                Quantity::Length | Quantity::Speed | Quantity::Acceleration => 1.0 / FT,
                Quantity::Mass => 1.0 / SLUG,
                Quantity::Force => 1.0 / LBF,
                Quantity::Pressure => 1.0 / PSF,
                Quantity::Moment => 1.0 / FT_LBF,
                Quantity::Density => FT * FT * FT / SLUG,
                Quantity::Inertia => 1.0 / (SLUG * FT * FT),
                Quantity::Temperature => 1.8,
                Quantity::LineLoad => 0.0254 / LBF,
            },
        }
    }

    /// Converts an SI value of quantity `q` into this unit system.
    pub fn from_si(self, q: Quantity, si: f64) -> f64 {
        si * self.factor(q)
    }

    /// Converts a value of quantity `q` given in this unit system into SI.
    pub fn to_si(self, q: Quantity, value: f64) -> f64 {
        value / self.factor(q)
    }

    /// The unit label of quantity `q` in this system, as printed in table headers.
    pub fn label(self, q: Quantity) -> &'static str {
        match (self, q) {
            (UnitSystem::Si, Quantity::Length) => "m",
            (UnitSystem::Si, Quantity::Speed) => "m/s",
            (UnitSystem::Si, Quantity::Acceleration) => "m/s^2",
            (UnitSystem::Si, Quantity::Mass) => "kg",
            (UnitSystem::Si, Quantity::Force) => "N",
            (UnitSystem::Si, Quantity::Pressure) => "Pa",
            (UnitSystem::Si, Quantity::Moment) => "N m",
            (UnitSystem::Si, Quantity::Density) => "kg/m^3",
            (UnitSystem::Si, Quantity::Inertia) => "kg m^2",
            (UnitSystem::Si, Quantity::Temperature) => "K",
            (UnitSystem::Si, Quantity::Displacement) => "mm",
            (UnitSystem::Si, Quantity::LineLoad) => "N/m",
            (UnitSystem::Us, Quantity::LineLoad) => "lb/in",
            (UnitSystem::Us, Quantity::Displacement) => "in",
            (UnitSystem::Us, Quantity::Length) => "ft",
            (UnitSystem::Us, Quantity::Speed) => "ft/s",
            (UnitSystem::Us, Quantity::Acceleration) => "ft/s^2",
            (UnitSystem::Us, Quantity::Mass) => "slug",
            (UnitSystem::Us, Quantity::Force) => "lb",
            (UnitSystem::Us, Quantity::Pressure) => "psf",
            (UnitSystem::Us, Quantity::Moment) => "ft-lb",
            (UnitSystem::Us, Quantity::Density) => "slug/ft^3",
            (UnitSystem::Us, Quantity::Inertia) => "slug ft^2",
            (UnitSystem::Us, Quantity::Temperature) => "R",
        }
    }
}

/// Formats `x` with thousands separators and `decimals` decimals: 12,345.6.
pub fn grouped(x: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, x.abs());
    let (int, frac) = s.split_once('.').map_or((s.as_str(), ""), |(a, b)| (a, b));
    let mut out = String::new();
    for (i, c) in int.chars().enumerate() {
        if i > 0 && (int.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    if !frac.is_empty() {
        out.push('.');
        out.push_str(frac);
    }
    if x < 0.0 && out.chars().any(|c| c.is_ascii_digit() && c != '0') {
        out.insert(0, '-');
    }
    out
}

/// `x` for people: four significant digits, thousands grouped, no exponent (72.18, 2.364,
/// 263.3, 129,684, 22.40; 0 as "0"); the one number format of lvwind's figures.
pub fn for_people(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor() as i64;
    let decimals = (3 - magnitude).clamp(0, 9) as usize;
    grouped(x, decimals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_for_people_have_four_significant_digits() {
        assert_eq!(for_people(72.18), "72.18");
        assert_eq!(for_people(2.3638), "2.364");
        assert_eq!(for_people(263.3137), "263.3");
        assert_eq!(for_people(129_684.255), "129,684");
        assert_eq!(for_people(-5_789.915_8), "-5,790");
        assert_eq!(for_people(22.3983), "22.40");
        assert_eq!(for_people(0.0040), "0.004000");
        assert_eq!(for_people(0.0), "0");
    }

    #[test]
    fn psf_and_ft_lb_match_published_factors() {
        // NIST SP 811: 1 lbf/ft^2 = 47.880 26 Pa; 1 ft lbf = 1.355 818 N m.
        assert!((PSF - 47.880_26).abs() < 1e-5);
        assert!((FT_LBF - 1.355_818).abs() < 1e-6);
        // 1 slug = 1 lbf s^2 / ft.
        assert!((SLUG - LBF / FT).abs() / SLUG < 1e-8);
    }

    #[test]
    fn round_trip_every_quantity() {
        use Quantity::*;
        for q in [
            Length,
            Speed,
            Acceleration,
            Mass,
            Force,
            Pressure,
            Moment,
            Density,
            Inertia,
            Temperature,
        ] {
            for sys in [UnitSystem::Si, UnitSystem::Us] {
                let v = 1234.5;
                assert!((sys.to_si(q, sys.from_si(q, v)) - v).abs() < 1e-9);
            }
        }
        assert!((UnitSystem::Us.from_si(Quantity::Length, 0.3048) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn groups_thousands() {
        assert_eq!(grouped(1234567.891, 1), "1,234,567.9");
        assert_eq!(grouped(-999.0, 0), "-999");
        assert_eq!(grouped(-1000.0, 0), "-1,000");
        assert_eq!(grouped(0.0, 2), "0.00");
        assert_eq!(grouped(-0.001, 1), "0.0");
    }
}
