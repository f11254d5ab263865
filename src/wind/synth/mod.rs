//! Synthetic wind profiles: a documented stochastic model, deterministic for a seed.
//!
//! # The model
//!
//! A profile is sampled on a grid h_j = j dh_grid from the surface to the top (the model
//! file's `[grid]`; dh_grid <= 100 ft). The horizontal wind vector at h is
//!
//! ```text
//! W(h) = tau(h) [ (B(h) + P_a(h)) e_a(h) + P_c(h) e_c(h) ]
//! ```
//!
//! * **Base wind** B (m/s), a jet-stream shape: a power-law rise from the surface speed
//!   to the jet's peak and a Gaussian decay above it toward the speed of the top,
//!   `B(h) = B_surface + (B_peak - B_surface) (h / h_peak)^n` for h < h_peak and
//!   `B(h) = B_top + (B_peak - B_top) exp(-((h - h_peak) / w)^2 / 2)` above.
//!   B_surface, B_peak, h_peak, n, w, B_top, the direction at the peak and its turning with
//!   height are drawn per profile from truncated normal distributions (`[base]`).
//!   e_a is the unit vector the base wind
//!   blows toward (its meteorological direction turns linearly with height), e_c the unit
//!   vector 90 degrees to its left.
//! * **Perturbation** P_a (along the base wind) and P_c (across it, scaled by
//!   `crosswind_ratio`): the shear layers and the small-scale turbulence, one stationary
//!   random field each, with the one-sided power spectrum
//!   `S(k) = c k^-(1 + 2H)` for k >= k_0 = 2 pi / L_0 (and 0 below), k in rad/m.
//!   Its structure function is
//!   `D(r) = E[(P(h + r) - P(h))^2] = 2 c r^(2H) G(k_0 r)`,
//!   `G(x) = integral from x to infinity of u^-(1+2H) (1 - cos u) du`,
//!   so that for r << L_0 the RMS change across a layer of thickness r grows as r^H: the
//!   `dh^0.7` law of Fichtl (1972) with H = 0.7, and the RMS shear as r^(H - 1) (thin layers
//!   carry the largest shears). The finite outer scale L_0 keeps the variance finite,
//!   `Var P = c k_0^-2H / (2H)`; it bends D below the pure power law by the factor
//!   `G(k_0 r) / G(0)`: for the default L_0 = 150,000 ft by 2 % at 100 ft and 21 % at
//!   5,000 ft (the RMS by 1 % and 11 %), so that a log-log fit of the RMS change over 100
//!   to 5,000 ft finds 0.674 rather than 0.7, and the RMS perturbation is 27.5 ft/s for the
//!   default amplitude. The constant c is set so that
//!   the RMS change across the reference thickness is exactly the file's
//!   `rms_change_at_reference_ft_s`: `c = sigma_ref^2 / (2 r_ref^(2H) G(k_0 r_ref))`.
//! * **Surface taper** tau(h) = min(1, h / h_taper): calm at the pad, as the seed paper's
//!   profiles (which begin at 8,000 to 13,000 ft) are extended to the surface.
//!
//! The fields are made by the randomized spectral method (Kramer, Kurbanmuradov and
//! Sabelfeld 2007): the wavenumber axis from k_0 to 2 pi / dh_grid is cut into
//! `spectral_bins` logarithmic bins plus one bin to infinity; each bin b contributes
//! `sqrt(p_b) (N_1 cos k_b h + N_2 sin k_b h)` with p_b the spectrum's power in the bin
//! (exact, the integral of the power law), N_1 and N_2 standard normal, and k_b drawn from
//! the spectrum's own distribution inside the bin. The ensemble covariance is then exactly
//! `integral of S(k) cos(k r) dk` at every lag, so D(r) above holds at the grid points
//! exactly (the profile is linear between them, as every profile is).
//!
//! The speeds follow the dh^H law through P_a: to first order in P / B the speed change is
//! the along-wind change; the cross-wind part adds a little (a few per cent where B is
//! 100 ft/s). `tests/cli/ensemble.rs` fits the exponent and the amplitude on generated
//! profiles against this model.
//!
//! # Determinism
//!
//! Profile i of seed S draws from ChaCha8 (`rand_chacha::ChaCha8Rng`) with the 256-bit key
//! = S as 8 little-endian bytes followed by zeros, stream i: the same numbers on every
//! platform, whatever the thread count, and in every version of the crate (the ChaCha
//! stream is fixed by its definition; `rand`'s `StdRng` is not). Uniform and normal variates are made here from the raw 64-bit
//! words (53-bit uniforms, Box-Muller), not by a library whose algorithm could change. The
//! order of the draws: B_surface, B_peak, h_peak, n, w, B_top, direction, turning (each
//! truncated normal by rejection), then for P_a and for P_c each bin's wavenumber and its
//! two amplitudes. The waves are summed by exact rotation recurrences (no `sin`/`cos` per
//! point), so the only transcendental functions (the platform's `ln`, `cos`, `sin_cos`,
//! `powf`, `exp`) are per bin and per point of the base wind: platforms whose maths
//! libraries round them alike give identical files.

pub mod bounds;

use bounds::{MAX_POINTS_TIMES_BINS, MAX_RMS_PERTURBATION_FT_S, MAX_SPEED_FT_S, MAX_TOP_FT};

use crate::units::FT;
use crate::wind::{components_from_direction, ProfileMetadata, WindProfile};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::path::Path;

/// The default model, `assets/synth-winter.toml`, embedded.
pub const DEFAULT_MODEL_TOML: &str = include_str!("../../../assets/synth-winter.toml");

/// A normal distribution truncated to [min, max] (drawn by rejection).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TruncatedNormal {
    /// Mean of the untruncated normal.
    pub mean: f64,
    /// Standard deviation of the untruncated normal (0: always the mean).
    pub sd: f64,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// `[grid]`: where the profile is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GridParams {
    /// Top of the profile (ft).
    pub top_ft: f64,
    /// Spacing of the points (ft), at most 100.
    pub step_ft: f64,
    /// Below this altitude the wind is scaled by h / surface_taper_ft (ft; 0: no taper).
    pub surface_taper_ft: f64,
}

/// `[base]`: the distributions of the jet-stream base wind's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BaseParams {
    /// Speed at the surface B_surface (ft/s), before the surface taper.
    pub surface_speed_ft_s: TruncatedNormal,
    /// Peak speed B_peak (ft/s).
    pub peak_speed_ft_s: TruncatedNormal,
    /// Altitude of the peak h_peak (ft).
    pub peak_altitude_ft: TruncatedNormal,
    /// Exponent n of the rise to the peak.
    pub rise_exponent: TruncatedNormal,
    /// Gaussian width of the decay above the peak w (ft).
    pub width_above_ft: TruncatedNormal,
    /// Speed far above the peak B_top (ft/s).
    pub top_speed_ft_s: TruncatedNormal,
    /// Meteorological direction (from) at the peak (deg).
    pub direction_deg: TruncatedNormal,
    /// Turning of the direction with height (deg per 10,000 ft, clockwise positive).
    pub turning_deg_per_10000_ft: TruncatedNormal,
}

/// `[perturbation]`: the power-law shear layers and turbulence.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PerturbationParams {
    /// Hurst exponent H (0.5 < H < 1): D(dh) ~ dh^(2H); Fichtl's law is H = 0.7.
    pub hurst_exponent: f64,
    /// Reference layer thickness r_ref (ft).
    pub reference_thickness_ft: f64,
    /// RMS along-wind change across r_ref, sigma_ref (ft/s).
    pub rms_change_at_reference_ft_s: f64,
    /// Outer scale L_0, the longest wave (ft), at least 10 r_ref.
    pub outer_scale_ft: f64,
    /// RMS of the cross-wind field relative to the along-wind one.
    pub crosswind_ratio: f64,
    /// Number of logarithmic wavenumber bins (8 to 4,096).
    pub spectral_bins: usize,
}

/// A synthetic-wind model file (`assets/synth-winter.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SynthModel {
    /// Short name, written into each profile's metadata.
    pub name: String,
    /// One line of description.
    #[serde(default)]
    pub description: Option<String>,
    /// The sampling grid.
    pub grid: GridParams,
    /// The base wind's distributions.
    pub base: BaseParams,
    /// The perturbation.
    pub perturbation: PerturbationParams,
}

/// A model file that cannot be used, naming the file and the key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct SynthModelError {
    /// The file.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl SynthModel {
    /// The default model (`assets/synth-winter.toml`).
    pub fn default_winter() -> SynthModel {
        SynthModel::from_toml(DEFAULT_MODEL_TOML, "assets/synth-winter.toml")
            .expect("the embedded synthetic-wind model is valid")
    }

    /// Loads and validates a model file.
    pub fn load(path: &Path) -> Result<SynthModel, SynthModelError> {
        let shown = path.display().to_string();
        let text = crate::io::read_text(path).map_err(|e| SynthModelError {
            path: shown.clone(),
            message: format!("cannot read the file: {e}"),
        })?;
        SynthModel::from_toml(&text, &shown)
    }

    /// Parses and validates model TOML; `path` names it in errors.
    pub fn from_toml(text: &str, path: &str) -> Result<SynthModel, SynthModelError> {
        let err = |message: String| SynthModelError {
            path: path.to_string(),
            message,
        };
        let m: SynthModel = toml::from_str(text).map_err(|e| {
            // one line, as the vehicle file's errors: the line and the message, no drawing
            let line = crate::io::toml_error_line(text, &e);
            let m = crate::io::shorten(&crate::io::one_line(e.message()));
            err(match line {
                Some(l) => format!("line {l}: {m}"),
                None => m,
            })
        })?;
        m.validate().map_err(err)?;
        Ok(m)
    }

    /// Checks every value of the model: the grid, the base profile's distributions, the
    /// perturbation, then the bounds of [`bounds`].
    fn validate(&self) -> Result<(), String> {
        self.validate_grid()?;
        self.validate_base()?;
        self.validate_perturbation()?;
        check_bounds(self)
    }

    /// Checks the grid: positive step and top, fine enough, a sensible number of steps,
    /// the surface taper inside it.
    fn validate_grid(&self) -> Result<(), String> {
        let g = &self.grid;
        positive(g.step_ft, "grid.step_ft")?;
        positive(g.top_ft, "grid.top_ft")?;
        if g.step_ft > 100.0 {
            return Err(format!(
                "grid.step_ft = {}: the profiles must resolve 100 ft or finer",
                g.step_ft
            ));
        }
        if g.top_ft < 10.0 * g.step_ft || g.top_ft / g.step_ft > 1e6 {
            return Err(format!(
                "grid.top_ft = {}: between 10 and 1,000,000 steps of grid.step_ft",
                g.top_ft
            ));
        }
        if !(g.surface_taper_ft.is_finite()
            && g.surface_taper_ft >= 0.0
            && g.surface_taper_ft < g.top_ft)
        {
            return Err(format!(
                "grid.surface_taper_ft = {}: must be within 0 to grid.top_ft",
                g.surface_taper_ft
            ));
        }
        Ok(())
    }

    /// Checks the base profile's distributions: finite, ordered, within their ranges.
    fn validate_base(&self) -> Result<(), String> {
        let b = &self.base;
        for (key, d, lowest) in [
            ("base.surface_speed_ft_s", b.surface_speed_ft_s, 0.0),
            ("base.peak_speed_ft_s", b.peak_speed_ft_s, 0.0),
            (
                "base.peak_altitude_ft",
                b.peak_altitude_ft,
                f64::MIN_POSITIVE,
            ),
            ("base.rise_exponent", b.rise_exponent, f64::MIN_POSITIVE),
            ("base.width_above_ft", b.width_above_ft, f64::MIN_POSITIVE),
            ("base.top_speed_ft_s", b.top_speed_ft_s, 0.0),
            ("base.direction_deg", b.direction_deg, f64::NEG_INFINITY),
            (
                "base.turning_deg_per_10000_ft",
                b.turning_deg_per_10000_ft,
                f64::NEG_INFINITY,
            ),
        ] {
            let all = [d.mean, d.sd, d.min, d.max];
            if all.iter().any(|x| !x.is_finite()) {
                return Err(format!("{key}: every value must be finite"));
            }
            if d.sd < 0.0 || d.min > d.mean || d.mean > d.max {
                return Err(format!(
                    "{key}: need sd >= 0 and min <= mean <= max (got mean {}, sd {}, min {}, max {})",
                    d.mean, d.sd, d.min, d.max
                ));
            }
            if d.min < lowest {
                return Err(format!(
                    "{key}: min = {} is out of range (must be {})",
                    d.min,
                    if lowest > 0.0 { "positive" } else { ">= 0" }
                ));
            }
        }
        Ok(())
    }

    /// Checks the perturbation: Hurst exponent, scales, RMS change, crosswind ratio and
    /// spectral bins.
    fn validate_perturbation(&self) -> Result<(), String> {
        let p = &self.perturbation;
        if !(p.hurst_exponent > 0.5 && p.hurst_exponent < 1.0) {
            return Err(format!(
                "perturbation.hurst_exponent = {}: must be within 0.5 to 1 (exclusive; Fichtl: 0.7)",
                p.hurst_exponent
            ));
        }
        positive(
            p.reference_thickness_ft,
            "perturbation.reference_thickness_ft",
        )?;
        if !(p.rms_change_at_reference_ft_s.is_finite() && p.rms_change_at_reference_ft_s >= 0.0) {
            return Err(format!(
                "perturbation.rms_change_at_reference_ft_s = {}: must be >= 0",
                p.rms_change_at_reference_ft_s
            ));
        }
        if !(p.outer_scale_ft.is_finite()
            && p.outer_scale_ft >= 10.0 * p.reference_thickness_ft
            && p.outer_scale_ft >= 10.0 * self.grid.step_ft)
        {
            return Err(format!(
                "perturbation.outer_scale_ft = {}: must be at least 10 reference thicknesses and 10 grid steps",
                p.outer_scale_ft
            ));
        }
        if !(p.crosswind_ratio.is_finite() && p.crosswind_ratio >= 0.0) {
            return Err(format!(
                "perturbation.crosswind_ratio = {}: must be >= 0",
                p.crosswind_ratio
            ));
        }
        if !(8..=4096).contains(&p.spectral_bins) {
            return Err(format!(
                "perturbation.spectral_bins = {}: must be within 8 to 4,096",
                p.spectral_bins
            ));
        }
        Ok(())
    }

    /// The altitudes of the grid (m).
    pub fn altitudes_m(&self) -> Vec<f64> {
        let n = (self.grid.top_ft / self.grid.step_ft).round() as usize;
        (0..=n)
            .map(|j| (j as f64 * self.grid.step_ft).min(self.grid.top_ft) * FT)
            .collect()
    }

    /// The perturbation's spectrum.
    pub fn spectrum(&self) -> Spectrum {
        Spectrum::new(&self.perturbation, self.grid.step_ft * FT)
    }
}

/// The power-law spectrum of the perturbation, SI (k in rad/m, speeds in m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Hurst exponent H.
    pub hurst: f64,
    /// Lowest wavenumber k_0 = 2 pi / L_0 (rad/m).
    pub k0: f64,
    /// Spectral constant c (S = c k^-(1+2H)).
    pub c: f64,
    /// Bin edges (rad/m), k_0 first; the last bin runs from the last edge to infinity.
    pub edges: Vec<f64>,
}

/// The gamma function (Lanczos approximation, g = 7, relative error ~1e-15).
pub fn gamma(x: f64) -> f64 {
    if x < 0.5 {
        return PI / ((PI * x).sin() * gamma(1.0 - x));
    }
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    let x = x - 1.0;
    let t = x + 7.5;
    let mut a = C[0];
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

impl Spectrum {
    fn new(p: &PerturbationParams, step_m: f64) -> Spectrum {
        let h = p.hurst_exponent;
        let k0 = 2.0 * PI / (p.outer_scale_ft * FT);
        let r_ref = p.reference_thickness_ft * FT;
        let sigma = p.rms_change_at_reference_ft_s * FT;
        let mut s = Spectrum {
            hurst: h,
            k0,
            c: 1.0,
            edges: Vec::new(),
        };
        s.c = sigma * sigma / (2.0 * r_ref.powf(2.0 * h) * s.g(k0 * r_ref));
        let k_hi = (2.0 * PI / step_m).max(k0 * 2.0);
        let nb = p.spectral_bins;
        s.edges = (0..nb)
            .map(|i| k0 * (k_hi / k0).powf(i as f64 / nb as f64))
            .collect();
        s
    }

    /// G(0) = integral from 0 to infinity of u^-(1+a) (1 - cos u) du
    /// = Gamma(2 - a) cos(pi a / 2) / (a (1 - a)), a = 2H.
    fn g0(&self) -> f64 {
        let a = 2.0 * self.hurst;
        gamma(2.0 - a) * (PI * a / 2.0).cos() / (a * (1.0 - a))
    }

    /// G(x) = G(0) - integral from 0 to x of u^-(1+a) (1 - cos u) du, the second by its
    /// series sum (-1)^(n+1) x^(2n-a) / ((2n)! (2n - a)).
    fn g(&self, x: f64) -> f64 {
        let a = 2.0 * self.hurst;
        let mut j = 0.0;
        let mut term = 1.0; // x^(2n) / (2n)!
        for n in 1..200 {
            let m = 2.0 * n as f64;
            term *= x * x / (m * (m - 1.0));
            let add = term * x.powf(-a) / (m - a);
            j += if n % 2 == 1 { add } else { -add };
            if add.abs() < 1e-17 * j.abs().max(1e-300) {
                break;
            }
        }
        self.g0() - j
    }

    /// The model's structure function D(r) = E[(P(h + r) - P(h))^2] (m^2/s^2) at lag r (m),
    /// exact for the spectrum with its outer scale (use r up to about L_0 / 2).
    pub fn structure_function(&self, r_m: f64) -> f64 {
        if r_m <= 0.0 {
            return 0.0;
        }
        2.0 * self.c * r_m.powf(2.0 * self.hurst) * self.g(self.k0 * r_m)
    }

    /// The pure power law the model follows far below the outer scale: 2 c G(0) r^(2H).
    pub fn power_law(&self, r_m: f64) -> f64 {
        2.0 * self.c * self.g0() * r_m.powf(2.0 * self.hurst)
    }

    /// The variance of the perturbation, c k_0^-2H / (2H) (m^2/s^2).
    pub fn variance(&self) -> f64 {
        self.c * self.k0.powf(-2.0 * self.hurst) / (2.0 * self.hurst)
    }

    /// The power in bin `b` (the last runs to infinity) and a wavenumber drawn from the
    /// spectrum inside it by the inverse of its distribution function at `u` in (0, 1).
    fn bin(&self, b: usize, u: f64) -> (f64, f64) {
        let a = 2.0 * self.hurst;
        let lo = self.edges[b].powf(-a);
        let hi = self.edges.get(b + 1).map_or(0.0, |k| k.powf(-a));
        let power = self.c / a * (lo - hi);
        let k = (lo - u * (lo - hi)).powf(-1.0 / a);
        (power, k)
    }

    fn bins(&self) -> usize {
        self.edges.len()
    }
}

/// The random-number stream of profile `index` of `seed` (ChaCha8, key = seed LE, stream =
/// index); with a tag, another family of streams of the same seed (key bytes 8 to 15 = the
/// tag), as the vehicle dispersions draw from.
pub(crate) struct Stream(ChaCha8Rng);

impl Stream {
    fn new(seed: u64, index: u64) -> Stream {
        Stream::tagged(seed, [0; 8], index)
    }

    /// The stream `index` of `seed` in the family `tag` (all zero: the profiles').
    pub(crate) fn tagged(seed: u64, tag: [u8; 8], index: u64) -> Stream {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..16].copy_from_slice(&tag);
        let mut r = ChaCha8Rng::from_seed(key);
        r.set_stream(index);
        Stream(r)
    }

    /// Uniform in (0, 1): the top 53 bits of a word, centred in their interval.
    pub(crate) fn uniform(&mut self) -> f64 {
        ((self.0.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box-Muller, the cosine branch).
    pub(crate) fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }

    /// Truncated normal by rejection (after 1,000 rejections: the mean, which a
    /// distribution that far out of its bounds never reaches in practice).
    fn truncated(&mut self, d: TruncatedNormal) -> f64 {
        if d.sd == 0.0 {
            return d.mean;
        }
        for _ in 0..1000 {
            let x = d.mean + d.sd * self.normal();
            if x >= d.min && x <= d.max {
                return x;
            }
        }
        d.mean
    }
}

/// The base wind of one profile, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BaseWind {
    /// Surface speed B_surface (m/s).
    pub surface_speed_m_s: f64,
    /// Peak speed B_peak (m/s).
    pub peak_speed_m_s: f64,
    /// Altitude of the peak h_peak (m).
    pub peak_altitude_m: f64,
    /// Exponent of the rise n.
    pub rise_exponent: f64,
    /// Width of the decay over the peak w (m).
    pub width_above_m: f64,
    /// Speed far above the peak B_top (m/s).
    pub top_speed_m_s: f64,
    /// Meteorological direction (from) at the peak (deg).
    pub direction_deg: f64,
    /// Turning of the direction (deg/m).
    pub turning_deg_per_m: f64,
}

impl BaseWind {
    /// The base speed B(h) (m/s).
    pub fn speed_m_s(&self, h: f64) -> f64 {
        let (hp, bp) = (self.peak_altitude_m, self.peak_speed_m_s);
        if h < hp {
            let x = (h / hp).max(0.0);
            self.surface_speed_m_s + (bp - self.surface_speed_m_s) * x.powf(self.rise_exponent)
        } else {
            let z = (h - hp) / self.width_above_m;
            self.top_speed_m_s + (bp - self.top_speed_m_s) * (-0.5 * z * z).exp()
        }
    }

    /// The base direction (deg, meteorological) at h (m).
    pub fn direction_deg(&self, h: f64) -> f64 {
        self.direction_deg + self.turning_deg_per_m * (h - self.peak_altitude_m)
    }
}

/// One generated profile and its parts.
#[derive(Debug, Clone)]
pub struct SyntheticProfile {
    /// The profile (SI), with its metadata.
    pub profile: WindProfile,
    /// The drawn base wind.
    pub base: BaseWind,
    /// The grid altitudes (m).
    pub altitude_m: Vec<f64>,
    /// The base speed B at each point (m/s), before the surface taper.
    pub base_speed_m_s: Vec<f64>,
    /// The along-wind perturbation P_a at each point (m/s), before the taper.
    pub along_m_s: Vec<f64>,
    /// The cross-wind perturbation P_c at each point (m/s), before the taper.
    pub cross_m_s: Vec<f64>,
}

/// Adds one random field with spectrum `s`, scaled by `scale`, to `out` (grid spacing
/// `step` m, first point at 0).
fn add_field(rng: &mut Stream, s: &Spectrum, scale: f64, step: f64, out: &mut [f64]) {
    for b in 0..s.bins() {
        let (power, k) = s.bin(b, rng.uniform());
        let amp = power.sqrt() * scale;
        let (a, bb) = (amp * rng.normal(), amp * rng.normal());
        let (s1, c1) = (k * step).sin_cos();
        let (mut c, mut sn) = (1.0f64, 0.0f64);
        for o in out.iter_mut() {
            *o += a * c + bb * sn;
            let c2 = c * c1 - sn * s1;
            sn = sn * c1 + c * s1;
            c = c2;
        }
    }
}

/// Generates profile `index` of `seed` from `model` (deterministic; see the module docs).
pub fn generate(model: &SynthModel, seed: u64, index: u64) -> SyntheticProfile {
    generate_with(model, &model.spectrum(), seed, index)
}

/// As [`generate`], with the model's spectrum computed once by the caller.
pub fn generate_with(
    model: &SynthModel,
    spectrum: &Spectrum,
    seed: u64,
    index: u64,
) -> SyntheticProfile {
    let mut rng = Stream::new(seed, index);
    let b = &model.base;
    let base = BaseWind {
        surface_speed_m_s: rng.truncated(b.surface_speed_ft_s) * FT,
        peak_speed_m_s: rng.truncated(b.peak_speed_ft_s) * FT,
        peak_altitude_m: rng.truncated(b.peak_altitude_ft) * FT,
        rise_exponent: rng.truncated(b.rise_exponent),
        width_above_m: rng.truncated(b.width_above_ft) * FT,
        top_speed_m_s: rng.truncated(b.top_speed_ft_s) * FT,
        direction_deg: rng.truncated(b.direction_deg),
        turning_deg_per_m: rng.truncated(b.turning_deg_per_10000_ft) / (10_000.0 * FT),
    };
    let alt = model.altitudes_m();
    let n = alt.len();
    let step = model.grid.step_ft * FT;
    let mut along = vec![0.0; n];
    let mut cross = vec![0.0; n];
    add_field(&mut rng, spectrum, 1.0, step, &mut along);
    let ratio = model.perturbation.crosswind_ratio;
    add_field(&mut rng, spectrum, ratio, step, &mut cross);
    let taper = model.grid.surface_taper_ft * FT;
    let base_speed: Vec<f64> = alt.iter().map(|&h| base.speed_m_s(h)).collect();
    let (mut east, mut north) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for j in 0..n {
        let h = alt[j];
        let tau = if taper > 0.0 {
            (h / taper).min(1.0)
        } else {
            1.0
        };
        let (ae, an) = components_from_direction(1.0, base.direction_deg(h));
        let (ce, cn) = (-an, ae);
        let a = base_speed[j] + along[j];
        east.push(tau * (a * ae + cross[j] * ce));
        north.push(tau * (a * an + cross[j] * cn));
    }
    let p = &model.perturbation;
    let metadata = ProfileMetadata {
        name: format!("{}-s{seed}-{index:05}", model.name),
        site: Some("none (synthetic profile)".into()),
        date: Some("not applicable (synthetic)".into()),
        source: Some(format!("lvwind synth, model '{}'", model.name)),
        method: Some(format!(
            "synthetic: jet-stream base plus a randomized-spectral power-law perturbation (H = {}, {} ft/s RMS over {} ft, outer scale {} ft), seed {seed}, index {index}; jet {:.1} ft/s at {:.0} ft from {:.1} deg",
            p.hurst_exponent,
            p.rms_change_at_reference_ft_s,
            p.reference_thickness_ft,
            p.outer_scale_ft,
            base.peak_speed_m_s / FT,
            base.peak_altitude_m / FT,
            base.direction_deg.rem_euclid(360.0),
        )),
    };
    let profile = WindProfile::from_components(metadata, alt.clone(), east, north)
        .expect("a generated profile has increasing altitudes and finite values");
    SyntheticProfile {
        profile,
        base,
        altitude_m: alt,
        base_speed_m_s: base_speed,
        along_m_s: along,
        cross_m_s: cross,
    }
}

/// The file name of profile `index` among `count`: `synth-00042.csv` (five digits or more).
pub fn file_name(index: u64, count: u64) -> String {
    let width = count.saturating_sub(1).to_string().len().max(5);
    format!("synth-{index:0width$}.csv")
}

/// Ok when `v` is a positive finite number; else the error naming `key`.
fn positive(v: f64, key: &str) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{key} = {v}: must be a positive number"))
    }
}

/// Checks `m` against the bounds of [`bounds`]; the error names the key.
fn check_bounds(m: &SynthModel) -> Result<(), String> {
    if m.name.trim().is_empty() || m.name.chars().count() > 80 {
        return Err("name: must be 1 to 80 characters".into());
    }
    if m.name.chars().any(char::is_control) {
        return Err(format!(
            "name = '{}': control characters cannot be written into a profile's metadata",
            crate::io::shorten(&m.name)
        ));
    }
    let g = &m.grid;
    if g.step_ft < 1.0 {
        return Err(format!(
            "grid.step_ft = {}: at least 1 ft (the written files carry 4 decimals)",
            g.step_ft
        ));
    }
    if g.top_ft > MAX_TOP_FT {
        return Err(format!(
            "grid.top_ft = {}: at most {MAX_TOP_FT} ft",
            g.top_ft
        ));
    }
    let b = &m.base;
    for (key, d) in [
        ("base.surface_speed_ft_s", b.surface_speed_ft_s),
        ("base.peak_speed_ft_s", b.peak_speed_ft_s),
        ("base.top_speed_ft_s", b.top_speed_ft_s),
    ] {
        if d.max > MAX_SPEED_FT_S || d.mean > MAX_SPEED_FT_S {
            return Err(format!(
                "{key}: max = {} is above {MAX_SPEED_FT_S} ft/s",
                d.max
            ));
        }
    }
    for (key, d, hi) in [
        ("base.peak_altitude_ft", b.peak_altitude_ft, MAX_TOP_FT),
        ("base.width_above_ft", b.width_above_ft, MAX_TOP_FT),
        ("base.rise_exponent", b.rise_exponent, 20.0),
    ] {
        if d.max > hi {
            return Err(format!("{key}: max = {} is above {hi}", d.max));
        }
    }
    for (key, d) in [
        ("base.direction_deg", b.direction_deg),
        ("base.turning_deg_per_10000_ft", b.turning_deg_per_10000_ft),
    ] {
        if d.min < -3600.0 || d.max > 3600.0 {
            return Err(format!(
                "{key}: min and max must be within -3,600 to 3,600 (got {} to {})",
                d.min, d.max
            ));
        }
    }
    let p = &m.perturbation;
    if p.reference_thickness_ft > g.top_ft {
        return Err(format!(
            "perturbation.reference_thickness_ft = {}: at most grid.top_ft",
            p.reference_thickness_ft
        ));
    }
    if p.outer_scale_ft > 100.0 * g.top_ft {
        return Err(format!(
            "perturbation.outer_scale_ft = {}: at most 100 grid.top_ft",
            p.outer_scale_ft
        ));
    }
    if p.crosswind_ratio > 10.0 {
        return Err(format!(
            "perturbation.crosswind_ratio = {}: at most 10",
            p.crosswind_ratio
        ));
    }
    let work = (g.top_ft / g.step_ft) * p.spectral_bins as f64;
    if work > MAX_POINTS_TIMES_BINS {
        return Err(format!(
            "grid and perturbation.spectral_bins: {:.0} points x {} bins = {work:.3e} wave evaluations per field, more than {MAX_POINTS_TIMES_BINS:e}: use a coarser grid or fewer bins",
            g.top_ft / g.step_ft,
            p.spectral_bins
        ));
    }
    let rms = m.spectrum().variance().sqrt() / FT * (1.0 + p.crosswind_ratio);
    if !(rms.is_finite() && rms <= MAX_RMS_PERTURBATION_FT_S) {
        return Err(format!(
            "perturbation: the RMS perturbation would be {rms:.4e} ft/s, above {MAX_RMS_PERTURBATION_FT_S} ft/s (lower rms_change_at_reference_ft_s or outer_scale_ft)"
        ));
    }
    Ok(())
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_matches_known_values() {
        assert!((gamma(0.5) - PI.sqrt()).abs() < 1e-13);
        assert!((gamma(0.6) - 1.489_192_248_812_817).abs() < 1e-12);
        assert!((gamma(5.0) - 24.0).abs() < 1e-10);
    }

    #[test]
    fn g0_is_the_integral() {
        // midpoint rule on u in (0, 2000) after u = v^4 (smooth near 0), plus the tail
        // integral of u^-(1+a) (the cosine part of the tail is below 1e-6)
        let s = SynthModel::default_winter().spectrum();
        let a = 2.0 * s.hurst;
        let (n, vmax) = (2_000_000, 2000f64.powf(0.25));
        let mut sum = 0.0;
        for i in 0..n {
            let v = (i as f64 + 0.5) * vmax / n as f64;
            let u = v.powi(4);
            sum += u.powf(-1.0 - a) * (1.0 - u.cos()) * 4.0 * v.powi(3);
        }
        sum *= vmax / n as f64;
        sum += 2000f64.powf(-a) / a;
        assert!((sum - s.g0()).abs() < 1e-4 * s.g0(), "{sum} vs {}", s.g0());
    }

    #[test]
    fn the_reference_amplitude_is_exact_and_the_bins_hold_all_the_power() {
        let m = SynthModel::default_winter();
        let s = m.spectrum();
        let r = m.perturbation.reference_thickness_ft * FT;
        let sigma = m.perturbation.rms_change_at_reference_ft_s * FT;
        assert!((s.structure_function(r).sqrt() - sigma).abs() < 1e-12 * sigma);
        let total: f64 = (0..s.bins()).map(|b| s.bin(b, 0.5).0).sum();
        assert!((total - s.variance()).abs() < 1e-12 * s.variance());
        // far below the outer scale, the power law
        let tiny = 0.1;
        assert!((s.structure_function(tiny) / s.power_law(tiny) - 1.0).abs() < 1e-3);
        // the wavenumber drawn lies in its bin
        for b in 0..s.bins() - 1 {
            for u in [1e-9, 0.5, 1.0 - 1e-9] {
                let k = s.bin(b, u).1;
                assert!(k >= s.edges[b] * (1.0 - 1e-9) && k <= s.edges[b + 1] * (1.0 + 1e-9));
            }
        }
    }

    #[test]
    fn deterministic_and_seed_dependent() {
        let m = SynthModel::default_winter();
        let a = generate(&m, 1, 3);
        let b = generate(&m, 1, 3);
        let c = generate(&m, 1, 4);
        let d = generate(&m, 2, 3);
        assert_eq!(a.profile, b.profile);
        assert_ne!(a.profile.speeds_m_s(), c.profile.speeds_m_s());
        assert_ne!(a.profile.speeds_m_s(), d.profile.speeds_m_s());
        assert_eq!(a.profile.len(), 1201);
        assert_eq!(a.profile.speeds_m_s()[0], 0.0);
        assert!((a.profile.top_m() - 60_000.0 * FT).abs() < 1e-9);
    }

    #[test]
    fn the_first_numbers_of_a_stream_are_pinned() {
        // guards the documented stream (ChaCha8, key = seed LE, stream = index): a change
        // of the generator, its seeding or its version shows here
        let mut s = Stream::new(1, 0);
        let first: Vec<u64> = (0..2).map(|_| s.0.next_u64()).collect();
        assert_eq!(first, PINNED);
        let mut t = Stream::new(1, 7);
        assert_ne!(t.0.next_u64(), PINNED[0]);
    }

    const PINNED: [u64; 2] = [7_037_237_572_835_827_407, 5_440_448_899_038_119_230];

    #[test]
    fn bad_model_files_name_the_key() {
        let bad = DEFAULT_MODEL_TOML.replace("step_ft = 50.0", "step_ft = 150.0");
        let e = SynthModel::from_toml(&bad, "m.toml").unwrap_err();
        assert!(e.to_string().contains("grid.step_ft"), "{e}");
        let bad = DEFAULT_MODEL_TOML.replace("hurst_exponent = 0.7", "hurst_exponent = 1.2");
        let e = SynthModel::from_toml(&bad, "m.toml").unwrap_err();
        assert!(e.to_string().contains("hurst_exponent"), "{e}");
        let bad = DEFAULT_MODEL_TOML.replace("crosswind_ratio", "crosswind_ratio_x");
        let e = SynthModel::from_toml(&bad, "m.toml").unwrap_err();
        assert!(e.to_string().contains("crosswind_ratio_x"), "{e}");
        let bad = DEFAULT_MODEL_TOML.replace(
            "peak_speed_ft_s = { mean = 180.0, sd = 50.0",
            "peak_speed_ft_s = { mean = 180.0, sd = -50.0",
        );
        let e = SynthModel::from_toml(&bad, "m.toml").unwrap_err();
        assert!(e.to_string().contains("peak_speed_ft_s"), "{e}");
    }

    #[test]
    fn file_names_sort_in_index_order() {
        assert_eq!(file_name(42, 1000), "synth-00042.csv");
        assert_eq!(file_name(42, 1_000_001), "synth-0000042.csv");
    }
}
