//! Gust penetration: each segment's angle of attack from the wind at its own altitude.
//!
//! Station s of the body is at the altitude h(s) = h + (s - x_cg) sin(theta) (the reference
//! point P at station x_cg and altitude h, the body axis at attitude theta from the
//! horizontal; the elastic deflection's share u(s) cos(theta) is left out). With the wind
//! W(s) = W(h(s)) there, the air velocity of the station in body axes is
//! (u - W(s) cos(theta), v + W(s) sin(theta)), and the extra local angle of attack is the
//! difference of the wind-induced angles at the station and at P:
//!
//!   Delta alpha(s) = atan2(-(v + W(s) sin theta), u - W(s) cos theta) - alpha_t,
//!
//! zero wherever W(s) = W(h) (to the bit: the same arithmetic), so that a wind uniform along
//! the body gives the influence-coefficient sums alone. It is the angle between the air
//! velocities at the station and at P: in the Earth frame P's is (p, h') = (X' - W(h), Z'),
//! the station's (p - dW, h') with dW = W(s) - W(h), so
//!
//!   Delta alpha(s) = atan2(-dW h', V_a^2 - dW p),
//!
//! with p = u_a cos(theta) - v_a sin(theta) and h' = u_a sin(theta) + v_a cos(theta) from
//! P's air velocity (u_a, v_a) ([`extra_angle`]); to first order -dW h' / V_a^2. Delta alpha is evaluated at the segment midpoints s_j and enters the normal force,
//! its moment, the generalized forces (`aerodynamics.rs`) and the loads
//! ([`crate::flight::bending_moments`]) through the same per-segment sums; the
//! dynamic pressure and the Mach number stay those at P (their change along the body is of
//! the order (W(s) - W(h)) cos(theta) / V_a, and multiplies the whole angle).

use super::air::AirData;
use crate::flight::ModelOptions;
use crate::numerics::Pair;
use crate::wind::WindProfile;

/// The extra local angle (rad) of a wind `dw` = W(s) - W(h) (m/s) more at a station than at
/// P, whose air velocity in the Earth frame is (`horizontal`, `vertical`) = (p, h') (m/s)
/// and `airspeed_squared` = V_a^2 = p^2 + h'^2 (m^2/s^2): atan2(-dW h', V_a^2 - dW p), by
/// its series z - z^3/3 + z^5/5 - z^7/7 where |z| = |dW h' / (V_a^2 - dW p)| < 0.01 (the
/// first term left out, z^9 / 9, within 1.2e-17 of z: the atan2 to round-off in a fraction
/// of its time; along a measured profile z is some 1e-3), by atan2 elsewhere.
#[inline(always)]
pub fn extra_angle(dw: f64, (horizontal, vertical): (f64, f64), airspeed_squared: f64) -> f64 {
    let (y, x) = (-dw * vertical, airspeed_squared - dw * horizontal);
    if x > 0.0 && y.abs() < 0.01 * x {
        small_atan(y / x)
    } else {
        y.atan2(x)
    }
}

/// atan(z) by its series z - z^3/3 + z^5/5 - z^7/7, for |z| < 0.01 (the first term left
/// out, z^9 / 9, within 1.2e-17 of z): the extra angles' arctangent of a small argument.
#[inline(always)]
fn small_atan(z: f64) -> f64 {
    let z2 = z * z;
    let tail = (-1.0 / 3.0 + z2 * (1.0 / 5.0)) + (z2 * z2) * (-1.0 / 7.0);
    z + z * (z2 * tail)
}

/// What the extra local angles of one evaluation need: the profile and the air at P.
#[derive(Debug, Clone, Copy)]
pub struct Penetration<'a> {
    /// The wind profile.
    profile: &'a WindProfile,
    /// The axes of the options' wind mode ([`crate::wind::WindMode::axes`]).
    axes: crate::wind::WindAxes,
    /// Whether this is the yaw plane's: the crosswind's extra angles.
    crosswind: bool,
    /// The factor on the profile's in-plane wind and the wind added at every altitude
    /// (m/s), as the reference wind has them: W = scale W_profile(h) + offset.
    scale_offset: (f64, f64),
    /// The altitude h of P (m).
    altitude_m: f64,
    /// sin of the body axis's elevation (sin theta; sin theta cos psi in both planes).
    sin_elevation: f64,
    /// P's air velocity in the Earth frame (p, h') (m/s): horizontal (X' - W, or in the yaw
    /// plane Y' - W_c) and vertical.
    air_velocity_m_s: (f64, f64),
    /// V_a^2 at P (m^2/s^2).
    airspeed_squared: f64,
    /// The wind at P, W(h) (m/s).
    wind_m_s: f64,
    /// Flown in both planes: the body-frame geometry of both planes' extra angles (None in
    /// the pitch plane alone).
    planes: Option<PlaneGeometry>,
}

/// What the extra angles of a flight in both planes need (docs/equations.md, "The yaw
/// plane"): the station's air velocity is P's less the difference of the wind vectors,
/// dW e_X + dW_c e_Y, resolved on the body axes, and its two angles are the total angle of
/// attack's components, as at P.
#[derive(Debug, Clone, Copy)]
struct PlaneGeometry {
    /// P's air velocity in body axes (u_a, v_a, w_a) (m/s).
    air_m_s: [f64; 3],
    /// P's angles (alpha, beta) by [`plane_angles`] (rad).
    angles_rad: (f64, f64),
    /// P's total angle of attack alpha_T = atan2(|(v_a, w_a)|, u_a) (rad) and its tangent
    /// |(v_a, w_a)| / u_a (NaN where u_a is not positive).
    total_rad: (f64, f64),
    /// The winds at P (W, W_c) (m/s), as the reference winds have them.
    winds_m_s: (f64, f64),
    /// The offsets added to the profile's winds (m/s).
    offsets_m_s: (f64, f64),
    /// The body-axis change of the station's air velocity per m/s of tailwind difference dW.
    per_tailwind: [f64; 3],
    /// The same per m/s of crosswind difference dW_c.
    per_crosswind: [f64; 3],
    /// Whether the body lies in the pitch plane (psi = phi = 0 and w_a = 0, exactly): then a
    /// station without a crosswind difference takes the pitch plane's [`extra_angle`], the
    /// same angle without the round-off of the general expression.
    in_pitch_plane: bool,
}

/// The coefficients of atan(r) / r = 1 - t/3 + t^2/5 - ... + t^8/17 (t = r^2), each term's
/// divisor: [`atan_over`]'s series, by Horner's rule.
const PLANE_SERIES: [f64; 9] = [
    1.0,
    1.0 / 3.0,
    1.0 / 5.0,
    1.0 / 7.0,
    1.0 / 9.0,
    1.0 / 11.0,
    1.0 / 13.0,
    1.0 / 15.0,
    1.0 / 17.0,
];

/// The two plane components (alpha, beta) (rad) of the total angle of attack of the body-axis
/// air velocity (u, v, w): alpha_T = atan2(|(v, w)|, u), alpha = -alpha_T v / |(v, w)|,
/// beta = -alpha_T w / |(v, w)|. Where |(v, w)| < 0.1 u, as -(v, w) / u times
/// atan(r) / r = 1 - r^2/3 + r^4/5 - ... (r = |(v, w)| / u; nine terms, the first left out
/// within 6e-18 of 1): the same angles to round-off in a fraction of the time of the atan2.
#[inline(always)]
pub fn plane_angles(u: f64, v: f64, w: f64) -> (f64, f64) {
    let across2 = v * v + w * w;
    if u > 0.0 && across2 < 0.01 * u * u {
        small_plane_angles((u, v, w), across2)
    } else {
        let across = across2.sqrt();
        if across == 0.0 {
            return (0.0, 0.0);
        }
        let total = across.atan2(u);
        (total * (-v / across), total * (-w / across))
    }
}

/// [`plane_angles`] of a small angle, |(v, w)|^2 = `across2` < 0.01 u^2: -(v, w) / u times
/// atan(r) / r.
#[inline(always)]
fn small_plane_angles((u, v, w): (f64, f64, f64), across2: f64) -> (f64, f64) {
    let inv = 1.0 / u;
    let g = atan_over(across2 * inv * inv);
    (-(v * inv) * g, -(w * inv) * g)
}

/// atan(r) / r = 1 - t/3 + t^2/5 - ... + t^8/17 of t = r^2 < 0.01, by Horner's rule
/// ([`PLANE_SERIES`]).
#[inline(always)]
fn atan_over(t: f64) -> f64 {
    let mut g = PLANE_SERIES[8];
    for c in PLANE_SERIES[..8].iter().rev() {
        g = c - t * g;
    }
    g
}

impl PlaneGeometry {
    /// The body-axis air velocity (u, v, w) (m/s) of a station whose winds are `dw` and
    /// `dwc` (m/s) more than P's.
    #[inline(always)]
    fn station_air(&self, dw: f64, dwc: f64) -> (f64, f64, f64) {
        let [u, v, w] = self.air_m_s;
        let (a, b) = (self.per_tailwind, self.per_crosswind);
        (
            u + dw * a[0] + dwc * b[0],
            v + dw * a[1] + dwc * b[1],
            w + dw * a[2] + dwc * b[2],
        )
    }

    /// The extra angles (alpha - alpha_P, beta - beta_P) (rad) of a station of the air
    /// velocity (u, v, w) (m/s) and |(v, w)|^2 = `across2` that takes [`plane_angles`]'
    /// series (a small angle; the joint pass's vector loop).
    #[inline(always)]
    fn small_step(&self, air: (f64, f64, f64), across2: f64) -> (f64, f64) {
        let (alpha, beta) = small_plane_angles(air, across2);
        (alpha - self.angles_rad.0, beta - self.angles_rad.1)
    }

    /// A large angle's step from P's: d = (x - x_P) / (1 + x x_P) of the station's tangent
    /// x = `across` / `u` and P's, so that its alpha_T is P's plus atan(d).
    #[inline(always)]
    fn step_from_p(&self, across: f64, u: f64) -> f64 {
        let x_p = self.total_rad.1;
        let x = across / u;
        (x - x_p) / (1.0 + x * x_p)
    }

    /// The extra angles (Delta alpha, Delta beta) (rad) of a station whose winds are `dw`
    /// and `dwc` (m/s) more than P's.
    #[inline(always)]
    fn extra_angles(&self, dw: f64, dwc: f64, pitch: &Penetration) -> (f64, f64) {
        if self.in_pitch_plane && dwc == 0.0 {
            let a = extra_angle(dw, pitch.air_velocity_m_s, pitch.airspeed_squared);
            return (a, 0.0);
        }
        let (u, v, w) = self.station_air(dw, dwc);
        let across2 = v * v + w * w;
        let (alpha, beta) = if u > 0.0 && across2 >= 0.01 * u * u {
            // a large angle: the station's alpha_T from P's by the difference of the two
            // angles, by the series where that is small
            let across = across2.sqrt();
            let d = self.step_from_p(across, u);
            let total = if d.abs() < 0.01 {
                self.total_rad.0 + small_atan(d)
            } else {
                across.atan2(u)
            };
            let k = -total / across;
            (k * v, k * w)
        } else {
            plane_angles(u, v, w)
        };
        (alpha - self.angles_rad.0, beta - self.angles_rad.1)
    }
}

impl<'a> Penetration<'a> {
    /// The penetration of a flight with `options` through `profile` at the air `air` of P
    /// (attitude `sin_cos_theta`), with the wind `wind_offset_m_s` (m/s) added at every
    /// altitude; None when the option is off, in calm air (no profile, or a wind scale of
    /// zero), with the aerodynamics off or without airspeed: then every extra angle is zero.
    pub fn new(
        options: &ModelOptions,
        (profile, axes): (Option<&'a WindProfile>, crate::wind::WindAxes),
        wind_offset_m_s: f64,
        air: &AirData,
        sin_cos_theta: (f64, f64),
    ) -> Option<Penetration<'a>> {
        let profile = profile?;
        let on = options.gust_penetration
            && options.aerodynamics
            && options.wind_scale != 0.0
            && air.airspeed_m_s > 1e-6;
        let (sth, cth) = sin_cos_theta;
        let [ua, va] = air.air_velocity_m_s;
        on.then_some(Penetration {
            profile,
            axes,
            crosswind: false,
            scale_offset: (options.wind_scale, wind_offset_m_s),
            altitude_m: air.altitude_m,
            sin_elevation: sth,
            air_velocity_m_s: (ua * cth - va * sth, ua * sth + va * cth),
            airspeed_squared: ua * ua + va * va,
            wind_m_s: air.wind_m_s,
            planes: None,
        })
    }

    /// The penetration of a flight in both planes, of the pitch plane (the tailwind's
    /// extra angles) and of the yaw plane (the crosswind's), at the air `air` of P (its
    /// body-axis air velocity in the body frame) with the attitudes (sin, cos) `sin_cos_theta`,
    /// `sin_cos_psi` and the body's roll `sin_cos_phi` from the Euler frame, with the wind and
    /// the crosswind offsets (m/s) of the linear analysis's inputs added at every altitude
    /// (`offsets`, both zero in flight). The station's altitude is
    /// h + (s - x_cg) sin(theta) cos(psi); its air velocity is P's less the difference of the
    /// wind vectors dW e_X + dW_c e_Y on the body axes (e_X . x_b = cos(psi) cos(theta),
    /// e_Y . x_b = -sin(psi); on n_p, n_y the Euler frame's (-sin(theta), -sin(psi) cos(theta))
    /// and (0, -cos(psi)) rolled through phi), and its extra angles are its total angle of
    /// attack's components less P's ([`plane_angles`]): the same function of the wind
    /// vector's difference on the body in every direction, so that a profile turned about
    /// the vertical turns them with it.
    #[inline(always)]
    pub fn in_planes(
        options: &ModelOptions,
        (profile, axes): (Option<&'a WindProfile>, crate::wind::WindAxes),
        (wind_offset_m_s, crosswind_offset_m_s): (f64, f64),
        air: &AirData,
        (sth, cth): (f64, f64),
        (sps, cps): (f64, f64),
        sc_phi: (f64, f64),
    ) -> (Option<Penetration<'a>>, Option<Penetration<'a>>) {
        let Some(profile) = profile else {
            return (None, None);
        };
        let on = options.gust_penetration
            && options.aerodynamics
            && options.wind_scale != 0.0
            && air.airspeed_m_s > 1e-6;
        if !on {
            return (None, None);
        }
        let ([ua, va], wa) = (air.air_velocity_m_s, air.air_velocity_yaw_m_s);
        let rolled = super::cross_plane::body_rolled;
        let (tp, ty) = rolled((sth, sps * cth), sc_phi);
        let (cp, cy) = rolled((0.0, cps), sc_phi);
        let geometry = PlaneGeometry {
            air_m_s: [ua, va, wa],
            angles_rad: plane_angles(ua, va, wa),
            total_rad: {
                let across = crate::numerics::norm2(va, wa);
                let x = if ua > 0.0 { across / ua } else { f64::NAN };
                // the air data's alpha_T where it has one (the same atan2 of the same
                // values): one arctangent less
                let total = if across > 0.0 {
                    air.total_angle_of_attack_rad
                } else {
                    across.atan2(ua)
                };
                (total, x)
            },
            winds_m_s: (air.wind_m_s, air.crosswind_m_s),
            offsets_m_s: (wind_offset_m_s, crosswind_offset_m_s),
            per_tailwind: [-(cps * cth), tp, ty],
            per_crosswind: [sps, cp, cy],
            in_pitch_plane: sps == 0.0 && sc_phi.0 == 0.0 && wa == 0.0,
        };
        // P's air velocity in the Earth frame, for the pitch plane's angle: X' - W and h'
        let (ua_c, wa_s) = (ua * cps, wa * sps);
        let vertical = ua_c * sth + va * cth - wa_s * sth;
        let pitch = Penetration {
            profile,
            axes,
            crosswind: false,
            scale_offset: (options.wind_scale, wind_offset_m_s),
            altitude_m: air.altitude_m,
            sin_elevation: sth * cps,
            air_velocity_m_s: (ua_c * cth - va * sth - wa_s * cth, vertical),
            airspeed_squared: ua * ua + va * va + wa * wa,
            wind_m_s: air.wind_m_s,
            planes: Some(geometry),
        };
        let yaw = Penetration {
            crosswind: true,
            scale_offset: (options.wind_scale, crosswind_offset_m_s),
            wind_m_s: air.crosswind_m_s,
            ..pitch
        };
        (Some(pitch), Some(yaw))
    }

    /// Whether this is a plane of a flight in both planes (its angles come from the joint
    /// pass).
    pub(crate) fn has_planes(&self) -> bool {
        self.planes.is_some()
    }

    /// Calls `each(j, Delta alpha_j)` (rad) for every station `stations[j]` (m from the
    /// gimbal) whose extra local angle is not zero, the reference point at station `x_cg`
    /// (m); the stations in order along the body (each wind look-up starts from the last).
    #[inline]
    pub fn for_each(&self, stations: &[f64], x_cg: f64, mut each: impl FnMut(usize, f64)) {
        if let Some(g) = &self.planes {
            // flown in both planes: this plane's angle of the joint pass
            let yaw = self.crosswind;
            self.both_planes(g, stations, x_cg, |j, a, b| {
                each(j, if yaw { b } else { a })
            });
            return;
        }
        self.chunks(stations, x_cg, |offset, dw, angle| {
            for (k, (&d, &a)) in dw.iter().zip(angle).enumerate() {
                // zero where the wind is the reference's (w - W = 0 exactly when w == W)
                if d != 0.0 {
                    each(offset + k, a);
                }
            }
        });
    }

    /// [`Penetration::for_each`] of the pitch plane alone (no [`PlaneGeometry`]) chunk by
    /// chunk: `each(first, dw, angle)` with the wind differences W(s) - W(h) (m/s) of the
    /// stations `first..first + dw.len()` and their extra angles (rad; zero where the
    /// difference is zero).
    #[inline(always)]
    pub(crate) fn chunks(
        &self,
        stations: &[f64],
        x_cg: f64,
        mut each: impl FnMut(usize, &[f64], &[f64]),
    ) {
        let (scale, offset) = self.scale_offset;
        let sth = self.sin_elevation;
        let mut cursor = if self.crosswind {
            match self.profile.crosswind_cursor_on(self.axes) {
                Some(c) => c,
                None => return,
            }
        } else {
            self.profile.in_plane_cursor_on(self.axes)
        };
        // in chunks: the look-ups first (one after the other, each from the last), then the
        // angles (independent of one another: a vector loop, [`series_angles`])
        let (mut dw, mut angle) = ([0.0; CHUNK], [0.0; CHUNK]);
        for (c, chunk) in stations.chunks(CHUNK).enumerate() {
            let (dw, angle) = (&mut dw[..chunk.len()], &mut angle[..chunk.len()]);
            for (d, &s) in dw.iter_mut().zip(chunk) {
                let h = self.altitude_m + (s - x_cg) * sth;
                // the reference wind's arithmetic (`Model::wind_at` plus the offset)
                *d = scale * cursor.at(h) + offset - self.wind_m_s;
            }
            // the stations off the series (none where every station took it)
            if !series_angles(dw, self.air_velocity_m_s, self.airspeed_squared, angle) {
                for (&d, a) in dw.iter().zip(angle.iter_mut()) {
                    if a.is_nan() {
                        *a = extra_angle(d, self.air_velocity_m_s, self.airspeed_squared);
                    }
                }
            }
            each(c * CHUNK, dw, angle);
        }
    }
}

/// The stations of one chunk of the passes along the body.
pub(crate) const CHUNK: usize = 64;

/// [`extra_angle`] of each wind difference `dw[k]` into `out[k]` where it takes the series
/// (to the bit), zero where the difference is zero, NaN where it takes the atan2: a loop
/// without branches, which the compiler makes a vector loop (AVX2's four lanes where the
/// processor has it; the same operations in the same order, so the same values as one at a
/// time). True when no station takes the atan2 (then no angle is NaN).
fn series_angles(dw: &[f64], air: (f64, f64), airspeed_squared: f64, out: &mut [f64]) -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { series_angles_avx2(dw, air, airspeed_squared, out) };
    }
    series_angles_any(dw, air, airspeed_squared, out)
}

/// [`series_angles`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn series_angles_avx2(
    dw: &[f64],
    air: (f64, f64),
    airspeed_squared: f64,
    out: &mut [f64],
) -> bool {
    series_angles_any(dw, air, airspeed_squared, out)
}

/// [`series_angles`] for any processor: [`extra_angle`]'s series branch, written out.
#[inline(always)]
fn series_angles_any(
    dw: &[f64],
    (horizontal, vertical): (f64, f64),
    airspeed_squared: f64,
    out: &mut [f64],
) -> bool {
    for (o, &dw) in out.iter_mut().zip(dw) {
        let (y, x) = (-dw * vertical, airspeed_squared - dw * horizontal);
        let a = small_atan(y / x);
        *o = if dw == 0.0 {
            0.0
        } else if x > 0.0 && y.abs() < 0.01 * x {
            a
        } else {
            f64::NAN
        };
    }
    // a second vector loop (a flag kept in the first makes it a loop one station at a time)
    !out.iter().fold(false, |nan, a| nan | a.is_nan())
}

/// [`PlaneGeometry::extra_angles`] of the wind differences `(dw[k], dwc[k])` into
/// `(alpha[k], beta[k])` where the station takes one of its series (to the bit): zero where
/// both differences are zero, [`plane_angles`]'s series at the station (a small angle) or
/// the series of the difference from P's angle (a large angle close to P's), less P's
/// angles; NaN where the station takes an atan2. Loops without branches, which the
/// compiler makes vector loops (AVX2's four lanes where the processor has it; the same
/// operations in the same order, each branch's computed and the station's kept): the small
/// angles' first, and only where a station of the chunk has a large angle, all of them.
/// True when every station took the small angles' series or had no difference (then no
/// angle is NaN).
fn series_plane_angles(
    g: &PlaneGeometry,
    (dw, dwc): (&[f64], &[f64]),
    out: (&mut [f64], &mut [f64]),
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { series_plane_angles_avx2(g, (dw, dwc), out) };
    }
    series_plane_angles_any(g, (dw, dwc), out)
}

/// [`series_plane_angles`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn series_plane_angles_avx2(
    g: &PlaneGeometry,
    winds: (&[f64], &[f64]),
    out: (&mut [f64], &mut [f64]),
) -> bool {
    series_plane_angles_any(g, winds, out)
}

/// [`series_plane_angles`] for any processor.
#[inline(always)]
fn series_plane_angles_any(
    g: &PlaneGeometry,
    (dw, dwc): (&[f64], &[f64]),
    (alpha, beta): (&mut [f64], &mut [f64]),
) -> bool {
    let (alpha_p, beta_p) = g.angles_rad;
    let total_p = g.total_rad.0;
    let n = dw.len().min(dwc.len()).min(alpha.len()).min(beta.len());
    let (dw, dwc, alpha, beta) = (&dw[..n], &dwc[..n], &mut alpha[..n], &mut beta[..n]);
    // the small angles first: where every station of the chunk takes plane_angles' series
    // or has no difference (along a measured profile, three chunks in four), that is all,
    // and the large angles' square roots and divisions are not taken
    let mut all_small = true;
    for k in 0..n {
        let (dw, dwc) = (dw[k], dwc[k]);
        let (u, v, w) = g.station_air(dw, dwc);
        let across2 = v * v + w * w;
        let small = u > 0.0 && across2 < 0.01 * u * u;
        let (x, y) = g.small_step((u, v, w), across2);
        let none = dw == 0.0 && dwc == 0.0;
        all_small &= small || none;
        (alpha[k], beta[k]) = if none { (0.0, 0.0) } else { (x, y) };
    }
    if all_small {
        return true;
    }
    // the large angles, the small ones and the stations without a difference kept as the
    // first pass wrote them (the first lines are the first pass's: through one helper that
    // returns the small-angle flag too, the compiler makes neither loop a vector loop)
    for k in 0..n {
        let (dw, dwc) = (dw[k], dwc[k]);
        let (u, v, w) = g.station_air(dw, dwc);
        let across2 = v * v + w * w;
        let small = u > 0.0 && across2 < 0.01 * u * u;
        // a large angle close to P's: the difference of the two angles' series
        let across = across2.sqrt();
        let d = g.step_from_p(across, u);
        let kt = -(total_p + small_atan(d)) / across;
        let near = u > 0.0 && !small && d.abs() < 0.01;
        let (xl, yl) = (kt * v - alpha_p, kt * w - beta_p);
        let none = dw == 0.0 && dwc == 0.0;
        (alpha[k], beta[k]) = if none || small {
            (alpha[k], beta[k])
        } else if near {
            (xl, yl)
        } else {
            (f64::NAN, f64::NAN)
        };
    }
    false
}

impl Penetration<'_> {
    /// Writes the extra angle of every station `stations[j]` (m from the gimbal) into
    /// `out[j]` (rad; zero where there is none), the reference point at station `x_cg`: the
    /// angles of [`Penetration::for_each`], each to the bit (flown in both planes, this
    /// plane's of the joint pass). A flight sample's loads read the angles its evaluation's
    /// pass took instead ([`crate::flight::Model::evaluate_keeping_angles`]).
    pub fn write_extra_angles(&self, stations: &[f64], x_cg: f64, out: &mut [f64]) {
        out.fill(0.0);
        self.for_each(stations, x_cg, |j, d| out[j] = d);
    }
}

impl Penetration<'_> {
    /// Calls `each(j, Delta alpha_j, Delta beta_j)` (rad) for every station `stations[j]` (m
    /// from the gimbal) where the wind differs from P's, the reference point at station
    /// `x_cg` (m): the two planes' extra angles of a flight in both planes
    /// ([`Penetration::in_planes`], the geometry `g` of both) in one pass along the body (one
    /// altitude and one look-up of the profile's levels per station for both winds), each
    /// angle to the bit the one its own plane's [`Penetration::for_each`] gives.
    #[inline(always)]
    fn both_planes(
        &self,
        g: &PlaneGeometry,
        stations: &[f64],
        x_cg: f64,
        mut each: impl FnMut(usize, f64, f64),
    ) {
        self.chunks_in_planes(g, stations, x_cg, |first, (dw, dwc), (alpha, beta)| {
            for k in 0..dw.len() {
                if dw[k] != 0.0 || dwc[k] != 0.0 {
                    each(first + k, alpha[k], beta[k]);
                }
            }
        });
    }

    /// The joint pass chunk by chunk: `each(first, (dw, dwc), (alpha, beta))` with the
    /// tailwind's and the crosswind's differences from P's (m/s) at the stations
    /// `first..first + dw.len()` and their two planes' extra angles (rad; zero where both
    /// differences are zero).
    #[inline(always)]
    fn chunks_in_planes(
        &self,
        g: &PlaneGeometry,
        stations: &[f64],
        x_cg: f64,
        mut each: impl FnMut(usize, (&[f64], &[f64]), (&[f64], &[f64])),
    ) {
        let Some(mut cursor) = self.profile.vector_cursor_on(self.axes) else {
            return;
        };
        let scale = Pair::splat(self.scale_offset.0);
        let offsets = Pair::new(g.offsets_m_s.0, g.offsets_m_s.1);
        let winds_p = Pair::new(g.winds_m_s.0, g.winds_m_s.1);
        let sth = self.sin_elevation;
        // in chunks, as `for_each`: the look-ups, then the angles' series in a vector loop
        // (the body in the pitch plane, and the stations off the series, one at a time)
        let (mut dw, mut dwc) = ([0.0; CHUNK], [0.0; CHUNK]);
        let (mut alpha, mut beta) = ([0.0; CHUNK], [0.0; CHUNK]);
        for (c, chunk) in stations.chunks(CHUNK).enumerate() {
            let n = chunk.len();
            let (dw, dwc) = (&mut dw[..n], &mut dwc[..n]);
            for ((d, dc), &s) in dw.iter_mut().zip(dwc.iter_mut()).zip(chunk) {
                let h = self.altitude_m + (s - x_cg) * sth;
                // each reference wind's arithmetic (`Model::wind_at` and
                // `Model::crosswind_at`, each plus its offset), in the two lanes
                [*d, *dc] = (scale * cursor.at_pair(h) + offsets - winds_p).lanes();
            }
            let (alpha, beta) = (&mut alpha[..n], &mut beta[..n]);
            if g.in_pitch_plane {
                // the body in the pitch plane: one station at a time
                for k in 0..n {
                    let (dp, dy) = (dw[k], dwc[k]);
                    (alpha[k], beta[k]) = if dp == 0.0 && dy == 0.0 {
                        (0.0, 0.0)
                    } else {
                        g.extra_angles(dp, dy, self)
                    };
                }
            } else {
                // the stations off the series (none where every station took one)
                if !series_plane_angles(g, (dw, dwc), (alpha, beta)) {
                    for k in 0..n {
                        if alpha[k].is_nan() {
                            (alpha[k], beta[k]) = g.extra_angles(dw[k], dwc[k], self);
                        }
                    }
                }
            }
            each(c * CHUNK, (dw, dwc), (alpha, beta));
        }
    }
}

/// The two planes' extra angles of a flight in both planes ([`Penetration::in_planes`],
/// either plane's Penetration `pen`: they share the geometry of both) in one pass along the
/// body, chunk by chunk ([`Penetration::chunks_in_planes`]): `each(first, (dw, dwc), (alpha,
/// beta))`, the angles zero where both differences are zero; nothing flown in one plane.
#[inline(always)]
pub(crate) fn chunks_in_planes(
    pen: &Penetration,
    stations: &[f64],
    x_cg: f64,
    each: impl FnMut(usize, (&[f64], &[f64]), (&[f64], &[f64])),
) {
    if let Some(g) = &pen.planes {
        pen.chunks_in_planes(g, stations, x_cg, each);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::{ProfileMetadata, WindProfile};

    /// The air at P of a flight at altitude `h` with body velocity (u, v), attitude theta and
    /// wind `w` there, as `air_data` makes it (only the fields the penetration reads).
    fn air(h: f64, (u, v): (f64, f64), (sth, cth): (f64, f64), w: f64) -> AirData {
        let (ua, va) = (u - w * cth, v + w * sth);
        AirData {
            altitude_m: h,
            gravity_m_s2: 9.8,
            pressure_pa: 1e5,
            density_kg_m3: 1.0,
            wind_m_s: w,
            air_velocity_m_s: [ua, va],
            airspeed_m_s: ua.hypot(va),
            mach: 0.5,
            dynamic_pressure_pa: 1e4,
            alpha_total_rad: (-va).atan2(ua),
            crosswind_m_s: 0.0,
            air_velocity_yaw_m_s: 0.0,
            sideslip_rad: 0.0,
            total_angle_of_attack_rad: (-va).atan2(ua).abs(),
        }
    }

    /// Attitudes theta (rad), body velocities (u, v) (m/s) and winds W (m/s) of P from the
    /// pad to burnout.
    const AIR_STATES: [(f64, f64, f64, f64); 4] = [
        (1.55, 15.0, 0.1, 3.0),
        (1.2, 300.0, -2.0, 25.0),
        (0.7, 1500.0, 5.0, -40.0),
        (1.0, 40.0, 1.0, 10.0),
    ];

    fn profile(alt: Vec<f64>, east: Vec<f64>) -> WindProfile {
        let north = vec![0.0; alt.len()];
        WindProfile::from_components(ProfileMetadata::default(), alt, east, north).unwrap()
    }

    fn extra_angles(p: &Penetration, stations: &[f64], xcg: f64) -> Vec<f64> {
        let mut out = vec![0.0; stations.len()];
        p.for_each(stations, xcg, |j, a| out[j] = a);
        out
    }

    #[test]
    fn a_linear_wind_gives_the_angle_of_the_wind_at_each_stations_altitude() {
        // W(h) = 0.01 h m/s (east, tailwind in magnitude mode above 0); at theta = 60 deg the
        // station 10 m ahead of P is 10 sin(60) m higher: its wind is 0.1 sin(60) m/s more,
        // and its angle the atan2 of that wind's air velocity, computed here from scratch
        let p = profile(vec![0.0, 10_000.0], vec![0.0, 100.0]);
        let th = 60f64.to_radians();
        let sc = th.sin_cos();
        let (h, u, v) = (5000.0, 300.0, 2.0);
        let w = |z: f64| 0.01 * z;
        let a = air(h, (u, v), sc, w(h));
        let o = ModelOptions::default();
        let pen = Penetration::new(&o, (Some(&p), o.wind_mode.axes()), 0.0, &a, sc).unwrap();
        let (xcg, stations) = (15.0, [5.0, 15.0, 25.0]);
        let got = extra_angles(&pen, &stations, xcg);
        for (j, &s) in stations.iter().enumerate() {
            let ws = w(h + (s - xcg) * sc.0);
            let want = (-(v + ws * sc.0)).atan2(u - ws * sc.1) - a.alpha_total_rad;
            assert!(
                (got[j] - want).abs() < 1e-12,
                "station {s}: {} against {want}",
                got[j]
            );
        }
        // at P itself nothing; ahead of P (higher, more tailwind) the angle is more negative
        // by about dW h' / V^2
        assert_eq!(got[1], 0.0);
        let climb = u * sc.0 + v * sc.1;
        let first_order = -0.1 * sc.0 * climb / (a.airspeed_m_s * a.airspeed_m_s);
        assert!(
            (got[2] / first_order - 1.0).abs() < 1e-3,
            "{} {first_order}",
            got[2]
        );
        assert!(got[0] > 0.0 && got[2] < 0.0);
    }

    #[test]
    fn the_extra_angle_is_the_difference_of_the_atan2_of_the_two_air_velocities() {
        // air velocities of P at attitudes and speeds from the pad to burnout, and wind
        // differences from round-off to a 60 m/s jump (series and atan2 branches both)
        for &(th, u, v, w) in &AIR_STATES {
            let (s, c) = f64::sin_cos(th);
            let alpha = |w: f64| (-(v + w * s)).atan2(u - w * c);
            let (ua, va) = (u - w * c, v + w * s);
            let air = (ua * c - va * s, ua * s + va * c);
            for dw in [1e-9, -0.3, 2.0, 9.0, -9.0, 60.0] {
                let want = alpha(w + dw) - alpha(w);
                let got = extra_angle(dw, air, ua * ua + va * va);
                assert!(
                    (got - want).abs() <= 1e-15 + 1e-13 * want.abs(),
                    "theta {th}, V {u}, dW {dw}: {got:e} against {want:e}"
                );
            }
        }
    }

    #[test]
    fn the_vector_loops_give_the_angles_of_one_station_at_a_time_to_the_bit() {
        // wind differences from round-off to 60 m/s (series and atan2 branches both), at
        // air velocities from the pad to burnout (small and large angles of attack): where
        // the loop takes a series it gives the scalar functions' bits, and NaN where they
        // take the atan2
        let dws: Vec<f64> = [1e-9, -0.3, 2.0, 9.0, -9.0, 60.0, -60.0, 0.0, 0.01, 25.0]
            .into_iter()
            .cycle()
            .take(67)
            .enumerate()
            .map(|(k, d)| d * (1.0 + 0.01 * k as f64))
            .collect();
        let mut dwcs: Vec<f64> = dws.iter().rev().map(|d| 0.7 * d).collect();
        // and stations where neither wind differs from P's
        let mut dws = dws;
        for k in [0, 33] {
            (dws[k], dwcs[k]) = (0.0, 0.0);
        }
        let (mut out, mut beta) = (vec![0.0; dws.len()], vec![0.0; dws.len()]);
        let (mut series, mut atan2, mut large, mut none) = (0, 0, 0, 0);
        let mut small_chunks = 0;
        for &(th, u, v, w) in &AIR_STATES {
            let (s, c) = f64::sin_cos(th);
            let earth = (u * c - v * s, u * s + v * c);
            let all = series_angles(&dws, earth, u * u + v * v, &mut out);
            assert_eq!(all, out.iter().all(|a| !a.is_nan()));
            for (&d, &a) in dws.iter().zip(&out) {
                let want = extra_angle(d, earth, u * u + v * v);
                if a.is_nan() {
                    atan2 += 1;
                    let (y, x) = (-d * earth.1, u * u + v * v - d * earth.0);
                    assert!(
                        !(x > 0.0 && y.abs() < 0.01 * x),
                        "dW {d}: NaN on the series"
                    );
                } else {
                    series += 1;
                    assert_eq!(a.to_bits(), want.to_bits(), "dW {d}");
                }
            }
            // the two planes: P's air velocity (u, v, w) in body axes, turned body
            let (sps, cps) = 0.3f64.sin_cos();
            let g = PlaneGeometry {
                air_m_s: [u, v, w],
                angles_rad: plane_angles(u, v, w),
                total_rad: {
                    let across = crate::numerics::norm2(v, w);
                    (across.atan2(u), across / u)
                },
                winds_m_s: (0.0, 0.0),
                offsets_m_s: (0.0, 0.0),
                per_tailwind: [-(cps * c), s, sps * c],
                per_crosswind: [sps, 0.0, cps],
                in_pitch_plane: false,
            };
            let o = ModelOptions::default();
            let p = profile(vec![0.0, 1000.0], vec![0.0, 1.0]);
            let a = air(1000.0, (u, v), (s, c), 0.0);
            let pen =
                Penetration::new(&o, (Some(&p), o.wind_mode.axes()), 0.0, &a, (s, c)).unwrap();
            let all_small = series_plane_angles(&g, (&dws, &dwcs), (&mut out, &mut beta));
            assert!(!all_small || out.iter().all(|a| !a.is_nan()));
            for k in 0..dws.len() {
                let (want_a, want_b) = if dws[k] == 0.0 && dwcs[k] == 0.0 {
                    // chunks_in_planes' zero where neither wind differs
                    none += 1;
                    (0.0, 0.0)
                } else {
                    g.extra_angles(dws[k], dwcs[k], &pen)
                };
                if out[k].is_nan() {
                    atan2 += 1;
                    assert!(beta[k].is_nan());
                } else {
                    series += 1;
                    // a large angle at the station: the series of the difference from P's
                    let d = (dws[k], dwcs[k]);
                    let (u, v, w) = g.station_air(d.0, d.1);
                    large += usize::from(d != (0.0, 0.0) && v * v + w * w >= 0.01 * u * u);
                    assert_eq!(
                        (out[k].to_bits(), beta[k].to_bits()),
                        (want_a.to_bits(), want_b.to_bits()),
                        "dW {}, dWc {}",
                        dws[k],
                        dwcs[k]
                    );
                }
            }
            // a chunk of small angles alone (and no difference) takes the loop's first
            // pass only: the same bits
            let small: Vec<usize> = (0..dws.len())
                .filter(|&k| {
                    let d = (dws[k], dwcs[k]);
                    let (u, v, w) = g.station_air(d.0, d.1);
                    d == (0.0, 0.0) || (u > 0.0 && v * v + w * w < 0.01 * u * u)
                })
                .collect();
            if small.len() < dws.len() && !small.is_empty() {
                small_chunks += 1;
                let pick = |x: &[f64]| small.iter().map(|&k| x[k]).collect::<Vec<f64>>();
                let (mut a, mut b) = (vec![0.0; small.len()], vec![0.0; small.len()]);
                assert!(series_plane_angles(
                    &g,
                    (&pick(&dws), &pick(&dwcs)),
                    (&mut a, &mut b)
                ));
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
                assert_eq!(
                    (bits(&a), bits(&b)),
                    (bits(&pick(&out)), bits(&pick(&beta)))
                );
            }
        }
        assert!(
            series > 100 && atan2 > 10 && large > 10 && none == 8 && small_chunks > 2,
            "{series} on the series ({large} of them at a large angle), {atan2} off it, \
             {none} with no difference, {small_chunks} chunks of small angles alone"
        );
    }

    #[test]
    fn a_uniform_wind_calm_air_or_the_switch_off_gives_no_extra_angle() {
        let sc = 1.2f64.sin_cos();
        let (u, v) = (200.0, -1.0);
        let uniform = profile(vec![0.0, 20_000.0], vec![25.0, 25.0]);
        let a = air(3000.0, (u, v), sc, 25.0);
        let o = ModelOptions::default();
        let stations: Vec<f64> = (0..60).map(|j| 0.325 + 0.65 * j as f64).collect();
        let pen = Penetration::new(&o, (Some(&uniform), o.wind_mode.axes()), 0.0, &a, sc).unwrap();
        let mut calls = 0;
        pen.for_each(&stations, 14.0, |_, _| calls += 1);
        assert_eq!(calls, 0, "a uniform wind must give no extra angle");
        // a wind offset (the linear analysis's input) is uniform too
        let a5 = air(3000.0, (u, v), sc, 30.0);
        let pen = Penetration::new(&o, (Some(&uniform), o.wind_mode.axes()), 5.0, &a5, sc).unwrap();
        pen.for_each(&stations, 14.0, |_, _| calls += 1);
        assert_eq!(calls, 0);
        let off = ModelOptions {
            gust_penetration: false,
            ..o
        };
        assert!(
            Penetration::new(&off, (Some(&uniform), off.wind_mode.axes()), 0.0, &a, sc).is_none()
        );
        assert!(Penetration::new(&o, (None, o.wind_mode.axes()), 0.0, &a, sc).is_none());
        let calm = ModelOptions {
            wind_scale: 0.0,
            ..o
        };
        assert!(
            Penetration::new(&calm, (Some(&uniform), calm.wind_mode.axes()), 0.0, &a, sc).is_none()
        );
    }
}
