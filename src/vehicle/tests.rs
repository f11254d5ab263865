//! Unit tests of the vehicle against independent oracles: mass conservation against the
//! integrated engine flow, hand-computed mass properties of a tiny vehicle (parallel-axis
//! theorem), tank draining, the default booster's design figures (T/W, first bending
//! frequency, proportions), rigid-body orthogonality of the modes by exact Gauss quadrature
//! of the beam's mass, and the aerodynamic influence coefficients as direct sums.

use super::definition::PropellantRole;
use super::slosh::cylinder_analog;
use super::snapshot::Snapshot;
use super::structure::{self, Beam, FreeFreeModes};
use super::Vehicle;
use std::f64::consts::PI;

/// Standard gravity (m/s^2), written out here rather than taken from `units`.
const G0: f64 = 9.806_65;
/// Sea-level pressure of the US Standard Atmosphere 1976 (Pa).
const P0: f64 = 101_325.0;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// 4-point Gauss-Legendre on [-1, 1]: exact for polynomials up to degree 7.
const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// int_a^b f(s) ds by 4-point Gauss-Legendre.
fn gauss(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    GAUSS4.iter().map(|&(x, w)| w * h * f(c + h * x)).sum()
}

/// int_a^b m_s(s) s^k ds of the dry-structure table, by Gauss quadrature on each
/// piece between the table's knots (exact: the table is piecewise linear).
fn structure_moment(v: &Vehicle, a: f64, b: f64, k: i32) -> f64 {
    let mut knots = vec![a];
    knots.extend(
        v.structure_mass
            .xs()
            .iter()
            .copied()
            .filter(|&x| x > a && x < b),
    );
    knots.push(b);
    knots
        .windows(2)
        .map(|w| gauss(w[0], w[1], |s| v.structure_mass.eval(s) * s.powi(k)))
        .sum()
}

/// A part of the mass distribution: mass (kg), centroid station (m), own pitch inertia
/// about its centroid (kg m^2).
type Part = (f64, f64, f64);

/// Total mass, CG and pitch inertia about the CG of `parts` by the parallel-axis theorem.
fn combine(parts: &[Part]) -> (f64, f64, f64) {
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let cg = parts.iter().map(|p| p.0 * p.1).sum::<f64>() / m;
    let i = parts
        .iter()
        .map(|&(mass, x, own)| own + mass * (x - cg) * (x - cg))
        .sum();
    (m, cg, i)
}

/// The liquid of a tank of radius `r`, density `rho` and bottom `bottom` holding `mass`:
/// the fixed part as a uniform column from the bottom to the surface, the slosh mass at
/// its analog's height above the bottom.
fn liquid_parts(r: f64, rho: f64, bottom: f64, mass: f64) -> [Part; 2] {
    let h = mass / (rho * PI * r * r);
    let a = cylinder_analog(r, h, mass);
    [
        (
            a.fixed_mass_kg,
            bottom + 0.5 * h,
            a.fixed_mass_kg * h * h / 12.0,
        ),
        (a.slosh_mass_kg, bottom + a.slosh_height_m, 0.0),
    ]
}

/// A minimal valid vehicle file: a 10 m uniform rod of 100 kg/m, two point masses, a
/// fuel and an oxidizer tank (mixture ratio 2, loaded 100 kg and 200 kg).
const TINY: &str = r#"
name = "tiny"

[geometry]
length_m = 10.0
diameter_m = 1.0
nose_cone_length_m = 1.0

[structure]
station_m = [0.0, 10.0]
mass_per_length_kg_m = [100.0, 100.0]
bending_stiffness_n_m2 = [1.0e8, 1.0e8]
modes = 2
damping_ratio = [0.01, 0.02]
elements = 40
snapshot_interval_s = 5.0

[[point_mass]]
name = "engine"
station_m = 0.5
mass_kg = 50.0
pitch_inertia_kg_m2 = 3.0

[[point_mass]]
name = "payload"
station_m = 9.0
mass_kg = 20.0

[[tank]]
name = "fuel"
role = "fuel"
bottom_station_m = 1.0
top_station_m = 3.0
radius_m = 0.4
density_kg_m3 = 800.0
propellant_mass_kg = 100.0
slosh_damping_ratio = 0.01

[[tank]]
name = "ox"
role = "oxidizer"
bottom_station_m = 4.0
top_station_m = 7.0
radius_m = 0.4
density_kg_m3 = 1100.0
propellant_mass_kg = 200.0
slosh_damping_ratio = 0.02

[propulsion]
sea_level_thrust_n = 20000.0
vacuum_specific_impulse_s = 250.0
nozzle_exit_area_m2 = 0.1
mixture_ratio = 2.0

[aerodynamics]
mach = [0.0, 5.0]
cone_normal_force_slope_per_rad = [2.0, 2.0]
cylinder_normal_force_slope_per_rad = [0.4, 0.4]
axial_force_coefficient = [0.3, 0.3]

[control]
attitude_gain = 1.0
rate_gain_s = 0.5
attitude_sensor_station_m = 5.0
rate_sensor_station_m = 5.0
filter_frequency_hz = 3.0
filter_damping_ratio = 0.5
actuator_pole_rad_s = 25.0
actuator_frequency_hz = 8.0
actuator_damping_ratio = 0.6
max_gimbal_deg = 6.0
max_gimbal_rate_deg_s = 20.0

[control.pitch_program]
vertical_until_s = 5.0
time_s = [0.0, 5.0, 20.0]
attitude_deg = [90.0, 90.0, 80.0]
"#;

fn tiny() -> Vehicle {
    Vehicle::from_toml(TINY, "tiny.toml").expect("the tiny vehicle is valid")
}

/// The tiny vehicle's engine flow, from its file's numbers: T_vac / (Isp g0).
fn tiny_mdot() -> f64 {
    (20_000.0 + P0 * 0.1) / (250.0 * G0)
}

#[test]
fn mass_is_conserved_against_the_integrated_engine_flow() {
    let v = Vehicle::default_booster();
    let p = &v.propulsion;
    // The engine flow from its definition, T_vac = T_sl + p0 A_e and mdot = T_vac / (Isp g0).
    let t_vac = p.sea_level_thrust_n + P0 * p.nozzle_exit_area_m2;
    let mdot = t_vac / (p.vacuum_specific_impulse_s * G0);
    println!(
        "engine flow {mdot:.6} kg/s (vehicle {:.6}), T_vac {t_vac:.1} N",
        p.mass_flow_kg_s
    );
    assert!(rel(p.vacuum_thrust_n, t_vac) < 1e-12);
    assert!(rel(p.mass_flow_kg_s, mdot) < 1e-12);

    // The tank flows add up to the engine flow and split by the mixture ratio; within a
    // role, in proportion to the loads.
    let role_sum = |r: PropellantRole, f: &dyn Fn(&super::Tank) -> f64| -> f64 {
        v.tanks.iter().filter(|k| k.role == r).map(f).sum()
    };
    let ox = role_sum(PropellantRole::Oxidizer, &|k| k.flow_kg_s);
    let fu = role_sum(PropellantRole::Fuel, &|k| k.flow_kg_s);
    let sum: f64 = v.tanks.iter().map(|k| k.flow_kg_s).sum();
    println!(
        "oxidizer {ox:.6} + fuel {fu:.6} = {sum:.6} kg/s, ratio {:.6} (mixture ratio {})",
        ox / fu,
        p.mixture_ratio
    );
    assert!(rel(sum, mdot) < 1e-12);
    assert!(rel(ox + fu, mdot) < 1e-12);
    assert!(rel(ox / fu, p.mixture_ratio) < 1e-12);
    assert!(rel(ox, mdot * p.mixture_ratio / (1.0 + p.mixture_ratio)) < 1e-12);
    for k in &v.tanks {
        let (share_flow, share_load) = match k.role {
            PropellantRole::Oxidizer => (ox, role_sum(k.role, &|t| t.initial_mass_kg)),
            PropellantRole::Fuel => (fu, role_sum(k.role, &|t| t.initial_mass_kg)),
        };
        assert!(rel(k.flow_kg_s, share_flow * k.initial_mass_kg / share_load) < 1e-12);
    }

    // Burn time: the first tank to run dry, and that tank is empty then.
    let t_b = v
        .tanks
        .iter()
        .map(|k| k.initial_mass_kg / k.flow_kg_s)
        .fold(f64::INFINITY, f64::min);
    assert!(rel(v.burn_time_s, t_b) < 1e-12);
    let first_dry = v
        .tanks
        .iter()
        .find(|k| rel(k.initial_mass_kg / k.flow_kg_s, t_b) < 1e-12)
        .unwrap();
    assert!(first_dry.propellant_mass(t_b) <= 1e-9 * first_dry.initial_mass_kg);

    // mass(0) - mass(t) against the trapezoid integral of the flow of the tanks still
    // holding propellant (the engine flow throughout the burn).
    let m0 = v.mass_properties(0.0);
    let mut worst = 0.0_f64;
    for t in [0.5, 1.0, 10.0, 37.3, 60.0, 90.0, 120.0, 150.0, t_b] {
        let t = t.min(t_b);
        let n = 1000;
        let h = t / n as f64;
        let flow = |tau: f64| -> f64 {
            v.tanks
                .iter()
                .filter(|k| tau < k.initial_mass_kg / k.flow_kg_s)
                .map(|k| k.flow_kg_s)
                .sum()
        };
        // The flow at tau = t_b is taken from the left (the first tank empties at t_b).
        let end = |tau: f64| flow(tau.min(t_b * (1.0 - 1e-12)));
        let integral: f64 = (0..n)
            .map(|i| 0.5 * h * (end(i as f64 * h) + end((i + 1) as f64 * h)))
            .sum();
        let engine: f64 = (0..n).map(|_| h * p.mass_flow_kg_s).sum();
        let mt = v.mass_properties(t);
        let drop = m0.mass_kg - mt.mass_kg;
        let e = rel(drop, integral);
        println!(
            "t = {t:7.3} s: mass drop {drop:.6} kg, integrated flow {integral:.6} kg, rel error {e:.2e}"
        );
        worst = worst.max(e);
        assert!(e < 1e-9, "t = {t}: {drop} vs {integral}");
        assert!(rel(drop, engine) < 1e-9);
        assert!(rel(m0.propellant_kg - mt.propellant_kg, integral) < 1e-9);
    }
    println!("worst relative mass-conservation error {worst:.2e}");
}

#[test]
fn mass_properties_of_the_tiny_vehicle_match_the_hand_calculation() {
    let v = tiny();
    let mdot = tiny_mdot();
    assert!(rel(v.propulsion.mass_flow_kg_s, mdot) < 1e-12);
    let (fuel_flow, ox_flow) = (mdot / 3.0, 2.0 * mdot / 3.0);
    assert!(rel(v.tanks[0].flow_kg_s, fuel_flow) < 1e-12);
    assert!(rel(v.tanks[1].flow_kg_s, ox_flow) < 1e-12);
    let t_b = 100.0 / fuel_flow;
    assert!(rel(v.burn_time_s, t_b) < 1e-12);
    for t in [0.0, 5.0, 12.0, 20.0, t_b - 1.0] {
        let rod = (1000.0, 5.0, 1000.0 * 10.0 * 10.0 / 12.0);
        let mut parts = vec![rod, (50.0, 0.5, 3.0), (20.0, 9.0, 0.0)];
        parts.extend(liquid_parts(0.4, 800.0, 1.0, 100.0 - fuel_flow * t));
        parts.extend(liquid_parts(0.4, 1100.0, 4.0, 200.0 - ox_flow * t));
        let (m, cg, i) = combine(&parts);
        let mp = v.mass_properties(t);
        println!(
            "t = {t:6.2} s: mass {:.9} (hand {m:.9}) kg, cg {:.12} (hand {cg:.12}) m, I {:.9} (hand {i:.9}) kg m^2",
            mp.mass_kg, mp.cg_station_m, mp.pitch_inertia_kg_m2
        );
        assert!(rel(mp.mass_kg, m) < 1e-9, "t = {t}: mass");
        assert!(rel(mp.cg_station_m, cg) < 1e-9, "t = {t}: cg");
        assert!(rel(mp.pitch_inertia_kg_m2, i) < 1e-9, "t = {t}: inertia");
        assert!(rel(mp.propellant_kg, 300.0 - mdot * t) < 1e-9);
        // The beam carries everything but the slosh masses.
        let s = Snapshot::compute(&v, t).unwrap();
        let slosh: f64 = s.slosh.iter().map(|k| k.mass_kg).sum();
        assert!(rel(v.beam(t).total_mass() + slosh, m) < 1e-12);
        let distributed: f64 = s.segment_mass_kg.iter().sum();
        assert!(rel(distributed + 70.0 + slosh, m) < 1e-12);
    }
    // Lift-off thrust-to-weight from the hand mass.
    let tw = 20_000.0 / (1370.0 * G0);
    assert!(rel(v.liftoff_thrust_to_weight(), tw) < 1e-12);
}

#[test]
fn the_default_boosters_mass_properties_match_an_independent_sum() {
    let v = Vehicle::default_booster();
    let l = v.length_m;
    let rod = [0, 1, 2].map(|k| structure_moment(&v, 0.0, l, k));
    let rod_cg = rod[1] / rod[0];
    let rod_part = (rod[0], rod_cg, rod[2] - rod[0] * rod_cg * rod_cg);
    for t in [0.0, 30.0, 60.0, 90.0, 120.0, v.burn_time_s] {
        let mut parts = vec![rod_part];
        for p in &v.point_masses {
            parts.push((p.mass_kg, p.station_m, p.pitch_inertia_kg_m2));
        }
        for k in &v.tanks {
            let left = (k.initial_mass_kg - k.flow_kg_s * t).max(0.0);
            if left > 0.0 {
                parts.extend(liquid_parts(
                    k.radius_m,
                    k.density_kg_m3,
                    k.bottom_station_m,
                    left,
                ));
            }
        }
        let (m, cg, i) = combine(&parts);
        let mp = v.mass_properties(t);
        println!(
            "t = {t:7.3} s: mass {:.3} kg, cg {:.6} m, I {:.6e} kg m^2; errors {:.1e} {:.1e} {:.1e}",
            mp.mass_kg,
            mp.cg_station_m,
            mp.pitch_inertia_kg_m2,
            rel(mp.mass_kg, m),
            rel(mp.cg_station_m, cg),
            rel(mp.pitch_inertia_kg_m2, i)
        );
        assert!(rel(mp.mass_kg, m) < 1e-9);
        assert!(rel(mp.cg_station_m, cg) < 1e-9);
        assert!(rel(mp.pitch_inertia_kg_m2, i) < 1e-9);
    }
}

#[test]
fn tanks_drain_linearly_from_the_top_and_never_below_empty() {
    for v in [Vehicle::default_booster(), tiny()] {
        let dry = structure_moment(&v, 0.0, v.length_m, 0)
            + v.point_masses.iter().map(|p| p.mass_kg).sum::<f64>();
        for k in &v.tanks {
            let area = PI * k.radius_m * k.radius_m;
            let h0 = k.initial_mass_kg / (k.density_kg_m3 * area);
            let t_empty = k.initial_mass_kg / k.flow_kg_s;
            assert!(rel(k.depth(0.0), h0) < 1e-12);
            assert!(k.bottom_station_m + h0 <= k.top_station_m * (1.0 + 1e-12));
            // Linear in time until empty.
            for j in 0..=20 {
                let t = t_empty * j as f64 / 20.0;
                let h = h0 * (1.0 - t / t_empty);
                assert!((k.depth(t) - h).abs() <= 1e-12 * h0, "{}: t = {t}", k.name);
                let expected = k.initial_mass_kg - k.flow_kg_s * t;
                assert!((k.propellant_mass(t) - expected).abs() <= 1e-9 * k.initial_mass_kg);
            }
            // Never negative past burnout.
            for f in [1.0 + 1e-9, 1.5, 10.0, 1e6] {
                let t = f * t_empty;
                assert_eq!(k.propellant_mass(t), 0.0, "{}: t = {t}", k.name);
                assert_eq!(k.depth(t), 0.0);
            }
            for j in 0..=100 {
                let t = 2.0 * t_empty * j as f64 / 100.0;
                assert!(k.propellant_mass(t) >= 0.0 && k.depth(t) >= 0.0);
            }
            assert_eq!(k.propellant_mass(-5.0), k.initial_mass_kg);
        }

        // The liquid column stands on the tank bottom: each tank's non-sloshing propellant
        // is spread uniformly over [bottom, bottom + h], none from the surface to the top.
        // Every grid segment's mass per length is the structure plus these columns.
        let times = [0.0, 0.3, 0.6, 0.9, 1.0].map(|f| f * v.burn_time_s);
        for t in times {
            let s = Snapshot::compute(&v, t).unwrap();
            let per_length = v.beam_mass_per_length(t);
            let mut columns = Vec::new();
            for (k, sl) in v.tanks.iter().zip(&s.slosh) {
                let h = k.depth(t);
                let m = k.propellant_mass(t);
                let a = cylinder_analog(k.radius_m, h, m);
                let (lo, hi) = (k.bottom_station_m, k.bottom_station_m + h);
                assert!((sl.mass_kg - a.slosh_mass_kg).abs() <= 1e-12 * k.initial_mass_kg);
                if m > 0.0 {
                    assert!(rel(sl.station_m, lo + a.slosh_height_m) < 1e-12);
                    assert!(sl.station_m > lo && sl.station_m < hi);
                }
                columns.push((lo, hi, a.fixed_mass_kg));
            }
            let mut held = vec![0.0; columns.len()];
            for (j, w) in v.grid.edges.windows(2).enumerate() {
                let (sa, sb) = (w[0], w[1]);
                let liquid = per_length[j] - structure_moment(&v, sa, sb, 0) / (sb - sa);
                let mut expected = 0.0;
                for (c, &(lo, hi, fixed)) in columns.iter().enumerate() {
                    let overlap = (sb.min(hi) - sa.max(lo)).max(0.0);
                    if overlap > 0.0 {
                        expected += fixed * overlap / (hi - lo) / (sb - sa);
                        held[c] += fixed * overlap / (hi - lo);
                    }
                }
                assert!(
                    (liquid - expected).abs() <= 1e-9 * per_length[j],
                    "t = {t}, segment [{sa}, {sb}]: {liquid} kg/m of liquid, expected {expected}"
                );
                // Between a tank's surface and its top there is no liquid.
                for (k, &(_, hi, _)) in v.tanks.iter().zip(&columns) {
                    let eps = 1e-9 * (sb - sa);
                    if sa >= hi - eps && sb <= k.top_station_m + eps {
                        assert!(liquid.abs() <= 1e-9 * per_length[j], "{}: t = {t}", k.name);
                    }
                }
            }
            for (c, &(_, _, fixed)) in columns.iter().enumerate() {
                assert!((held[c] - fixed).abs() <= 1e-9 * (1.0 + fixed));
            }
        }
        // Long after burnout only the dry mass is left.
        let late = v.mass_properties(1e6);
        assert!(rel(late.mass_kg, dry) < 1e-12, "{} vs {dry}", late.mass_kg);
        assert_eq!(late.propellant_kg, 0.0);
        assert!(late.cg_station_m.is_finite() && late.pitch_inertia_kg_m2 > 0.0);
        // The mass never rises.
        let mut last = f64::INFINITY;
        for j in 0..=200 {
            let m = v
                .mass_properties(2.0 * v.burn_time_s * j as f64 / 200.0)
                .mass_kg;
            assert!(m <= last && m >= dry * (1.0 - 1e-12));
            last = m;
        }
    }
}

#[test]
fn default_booster_meets_the_seed_papers_figures() {
    let v = Vehicle::default_booster();
    // T/W from an independent lift-off mass: structure, point masses, loaded propellant.
    let m0 = structure_moment(&v, 0.0, v.length_m, 0)
        + v.point_masses.iter().map(|p| p.mass_kg).sum::<f64>()
        + v.tanks.iter().map(|k| k.initial_mass_kg).sum::<f64>();
    assert!(rel(v.mass_properties(0.0).mass_kg, m0) < 1e-12);
    let tw = v.propulsion.sea_level_thrust_n / (m0 * G0);
    println!(
        "lift-off mass {m0:.1} kg, T/W {tw:.5} (vehicle {:.5})",
        v.liftoff_thrust_to_weight()
    );
    assert!(rel(v.liftoff_thrust_to_weight(), tw) < 1e-12);
    assert!(rel(tw, 1.25) < 0.02, "T/W {tw}");

    for (t, target) in [(0.0, 2.0), (90.0, 2.5)] {
        let s = Snapshot::compute(&v, t).unwrap();
        let f1 = s.frequency_hz(0);
        println!(
            "t = {t} s: f = {:?} Hz",
            (0..s.modes).map(|i| s.frequency_hz(i)).collect::<Vec<_>>()
        );
        assert!(rel(f1, target) < 0.05, "t = {t}: f1 = {f1} Hz");
        assert!(rel(f1, s.frequency_rad_s[0] / (2.0 * PI)) < 1e-15);
        for w in s.frequency_rad_s.windows(2) {
            assert!(w[1] > w[0]);
        }
    }
    let cone = v.nose_cone_length_m / v.length_m;
    let diameter = v.diameter_m / v.length_m;
    println!("cone {cone:.5} L, diameter {diameter:.5} L");
    assert!(rel(cone, 0.15) < 0.01, "cone {cone}");
    assert!(rel(diameter, 0.085) < 0.01, "diameter {diameter}");
}

/// Inner products of the beam's mass distribution by exact Gauss quadrature over each
/// element (the Hermite-cubic mode shapes make every integrand a polynomial of degree <= 6
/// on an element of constant mass per length), plus the point masses and their inertias.
struct MassProduct<'a> {
    beam: &'a Beam,
}

impl MassProduct<'_> {
    /// int m u w ds + sum (m_p u w + J_p u' w') for u and w given as (value, slope).
    fn dot(&self, u: &dyn Fn(f64) -> (f64, f64), w: &dyn Fn(f64) -> (f64, f64)) -> f64 {
        let b = self.beam;
        let distributed: f64 = b
            .node_s
            .windows(2)
            .zip(&b.mass_per_length)
            .map(|(e, m)| m * gauss(e[0], e[1], |s| u(s).0 * w(s).0))
            .sum();
        let points: f64 = b
            .point_masses
            .iter()
            .map(|p| {
                let (uu, wu) = (u(p.station_m), w(p.station_m));
                p.mass_kg * uu.0 * wu.0 + p.pitch_inertia_kg_m2 * uu.1 * wu.1
            })
            .sum();
        distributed + points
    }
}

fn mode_fn(modes: &FreeFreeModes, i: usize) -> impl Fn(f64) -> (f64, f64) + '_ {
    move |s| (modes.shape(i, s), modes.slope(i, s))
}

#[test]
fn modes_are_mass_orthogonal_to_rigid_motion_and_to_each_other() {
    let booster = Vehicle::default_booster();
    let mut worst = 0.0_f64;
    for (v, t) in [
        (&booster, 0.0),
        (&booster, 60.0),
        (&booster, 90.0),
        (&booster, booster.burn_time_s),
        (&tiny(), 0.0),
    ] {
        let beam = v.beam(t);
        let n = v.modal_damping.len();
        let modes = structure::free_free_modes(&beam, n).unwrap();
        let mp = MassProduct { beam: &beam };
        let translation = |_: f64| (1.0, 0.0);
        let rotation = |s: f64| (s, 1.0);
        assert!(rel(mp.dot(&translation, &translation), beam.total_mass()) < 1e-12);
        let cg = mp.dot(&translation, &rotation) / beam.total_mass();
        let about_cg = move |s: f64| (s - cg, 1.0);
        let rigid: [&dyn Fn(f64) -> (f64, f64); 3] = [&translation, &rotation, &about_cg];
        let snap = Snapshot::compute(v, t).unwrap();
        for i in 0..n {
            let phi = mode_fn(&modes, i);
            let mi = mp.dot(&phi, &phi);
            assert!(rel(mi, modes.generalized_mass(i)) < 1e-9, "M_{i}");
            assert!(rel(mi, snap.generalized_mass_kg[i]) < 1e-9);
            assert!((modes.shape(i, v.length_m) - 1.0).abs() < 1e-12);
            for r in rigid {
                let c = mp.dot(r, &phi).abs() / (mp.dot(r, r) * mi).sqrt();
                worst = worst.max(c);
                assert!(c < 1e-9, "t = {t}, mode {i}: rigid M-cosine {c:.2e}");
            }
            for j in 0..i {
                let psi = mode_fn(&modes, j);
                let c = mp.dot(&phi, &psi).abs() / (mi * mp.dot(&psi, &psi)).sqrt();
                worst = worst.max(c);
                assert!(c < 1e-9, "t = {t}, modes {i}, {j}: M-cosine {c:.2e}");
            }
        }
    }
    println!(
        "worst M-cosine (rigid and inter-modal, Gauss quadrature of the beam's mass) {worst:.2e}"
    );
}

/// The shares of the cone's and the cylinder's C_N_alpha on [a, b], computed here from
/// their densities: 2 (L - s) / lc^2 on [L - lc, L] and 1 / c0 on [0, c0].
fn weights(v: &Vehicle, a: f64, b: f64) -> (f64, f64) {
    let (l, lc) = (v.length_m, v.nose_cone_length_m);
    let c0 = l - lc;
    let clip = |lo: f64, hi: f64| (a.max(lo), b.min(hi));
    let (ca, cb) = clip(c0, l);
    let cone = if cb > ca {
        gauss(ca, cb, |s| 2.0 * (l - s) / (lc * lc))
    } else {
        0.0
    };
    let (ya, yb) = clip(0.0, c0);
    let cyl = if yb > ya { (yb - ya) / c0 } else { 0.0 };
    (cone, cyl)
}

#[test]
fn aerodynamic_influence_coefficients_are_the_direct_sums() {
    for (v, t) in [
        (Vehicle::default_booster(), 0.0),
        (Vehicle::default_booster(), 90.0),
        (tiny(), 10.0),
    ] {
        let s = Snapshot::compute(&v, t).unwrap();
        let n = s.modes;
        let modes = structure::free_free_modes(&v.beam(t), n).unwrap();
        let g = &v.grid;
        for (c, which) in s.aero.iter().zip([0, 1]) {
            let w: Vec<f64> = g
                .edges
                .windows(2)
                .map(|e| {
                    let (cone, cyl) = weights(&v, e[0], e[1]);
                    if which == 0 {
                        cone
                    } else {
                        cyl
                    }
                })
                .collect();
            let stored = if which == 0 {
                &g.cone_weight
            } else {
                &g.cylinder_weight
            };
            for (a, b) in w.iter().zip(stored) {
                assert!((a - b).abs() < 1e-12);
            }
            let sum = |f: &dyn Fn(usize, f64) -> f64| -> (f64, f64) {
                g.mids.iter().enumerate().fold((0.0, 0.0), |acc, (j, &x)| {
                    let term = w[j] * f(j, x);
                    (acc.0 + term, acc.1 + term.abs())
                })
            };
            let check = |got: f64, (want, scale): (f64, f64), what: &str| {
                assert!(
                    (got - want).abs() <= 1e-9 * scale.max(1e-300),
                    "t = {t}, component {which}, {what}: {got} vs {want}"
                );
            };
            check(c.a[0], sum(&|_, _| 1.0), "a0");
            check(c.a[1], sum(&|_, x| x), "a1");
            check(c.a[2], sum(&|_, x| x * x), "a2");
            assert!(
                (c.a[0] - 1.0).abs() < 1e-12,
                "sum of the weights {}",
                c.a[0]
            );
            for i in 0..n {
                let phi = |x: f64| modes.shape(i, x);
                let slope = |x: f64| modes.slope(i, x);
                check(c.f[i][0], sum(&|_, x| phi(x)), "f0");
                check(c.f[i][1], sum(&|_, x| x * phi(x)), "f1");
                check(c.g[i][0], sum(&|_, x| slope(x)), "g0");
                check(c.g[i][1], sum(&|_, x| x * slope(x)), "g1");
                for l in 0..n {
                    check(c.ff[i][l], sum(&|_, x| phi(x) * modes.shape(l, x)), "ff");
                    check(c.fg[i][l], sum(&|_, x| phi(x) * modes.slope(l, x)), "fg");
                }
            }
            for i in n..super::MAX_MODES {
                assert_eq!(c.f[i], [0.0; 2]);
                assert_eq!(c.g[i], [0.0; 2]);
            }
        }
    }

    // Closed forms of the midpoint sums of the tiny vehicle (the cone's base, 9 m, is a
    // node of its 0.25 m grid): cone sum w s = L - 2 lc/3 + h^2/(6 lc), sum w s^2 =
    // L^2 - 4 L lc/3 + lc^2/2 - h^2/12 + h^2 (c0 + L)/(6 lc); cylinder c0/2, c0^2/3 - h^2/12.
    let v = tiny();
    let s = Snapshot::compute(&v, 0.0).unwrap();
    let (l, lc, h) = (10.0_f64, 1.0_f64, 0.25_f64);
    let c0 = l - lc;
    let cone = &s.aero[0].a;
    let cyl = &s.aero[1].a;
    println!("tiny vehicle: cone a = {cone:?}, cylinder a = {cyl:?}");
    assert!((cone[0] - 1.0).abs() < 1e-12);
    assert!(rel(cone[1], l - 2.0 * lc / 3.0 + h * h / (6.0 * lc)) < 1e-12);
    let a2 =
        l * l - 4.0 * l * lc / 3.0 + lc * lc / 2.0 - h * h / 12.0 + h * h * (c0 + l) / (6.0 * lc);
    assert!(rel(cone[2], a2) < 1e-12);
    assert!((cyl[0] - 1.0).abs() < 1e-12);
    assert!(rel(cyl[1], c0 / 2.0) < 1e-12);
    assert!(rel(cyl[2], c0 * c0 / 3.0 - h * h / 12.0) < 1e-12);
}

/// Largest relative differences of two mode sets: (frequencies, generalized masses and
/// the nodal vectors relative to each vector's largest entry).
fn modes_difference(a: &FreeFreeModes, b: &FreeFreeModes) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let (mut freq, mut rest) = (0.0_f64, 0.0_f64);
    for i in 0..a.len() {
        freq = freq.max(rel(a.frequency_rad_s(i), b.frequency_rad_s(i)));
        rest = rest.max(rel(a.generalized_mass(i), b.generalized_mass(i)));
        let (u, w) = (a.nodal_vector(i), b.nodal_vector(i));
        let scale = w.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        for (x, y) in u.iter().zip(w) {
            rest = rest.max((x - y).abs() / scale);
        }
    }
    (freq, rest)
}

/// Compares the band solver with the dense one on `beam`: (frequencies against the dense
/// vectors' Rayleigh quotients, frequencies against the dense eigenvalues, the rest).
fn compare_solvers(beam: &Beam, n: usize) -> [f64; 3] {
    let fast = structure::free_free_modes(beam, n).unwrap();
    let dense = structure::free_free_modes_dense(beam, n).unwrap();
    let rq = structure::rayleigh_quotients(beam, &dense);
    let to_rq = (0..n)
        .map(|i| rel(fast.frequency_rad_s(i), rq[i].sqrt()))
        .fold(0.0, f64::max);
    let (freq, rest) = modes_difference(&fast, &dense);
    [to_rq, freq, rest]
}

#[test]
fn the_band_solver_agrees_with_the_dense_eigenproblem_at_every_snapshot() {
    // The subspace iteration on the band matrices against the full dense symmetric
    // eigen-solve of the same K and M, for every snapshot of the booster (also with its
    // largest allowed number of modes and elements) and for the tiny vehicle. The dense
    // eigenvalues carry a round-off of about eps omega_max^2 / omega_i^2 (some 1e-9 here):
    // the frequencies agree far better with the Rayleigh quotients of the dense vectors.
    let booster = Vehicle::default_booster();
    let mut fine = booster.clone();
    fine.elements = 300;
    fine.grid = super::Grid::new(fine.length_m, 300, &fine.aero);
    let mut cases: Vec<(&Vehicle, f64, usize)> = Vec::new();
    let tiny = tiny();
    for (v, n) in [(&booster, 3), (&booster, 5), (&tiny, 2)] {
        cases.extend(v.snapshots.iter().map(|s| (v, s.time_s, n)));
    }
    cases.extend([0.0, 80.0, fine.burn_time_s].map(|t| (&fine, t, 5)));
    let (mut worst, mut fine_worst) = ([0.0_f64; 3], [0.0_f64; 3]);
    let mut largest = 0.0_f64;
    for (v, t, n) in cases {
        let (estimate, exact) = structure::largest_eigenvalue_both(&v.beam(t));
        largest = largest.max(rel(estimate, exact));
        let d = compare_solvers(&v.beam(t), n);
        let e = v.elements;
        // the dense round-off grows as omega_max^2: some 1e-6 at 300 elements
        let dense_tol = if e == 300 { 1e-5 } else { 1e-8 };
        assert!(
            d[0] < 1e-8,
            "{e} elements, t = {t} s, {n} modes: {:.2e}",
            d[0]
        );
        assert!(
            d[1] < dense_tol && d[2] < dense_tol,
            "{e} elements, t = {t} s, {n} modes: {d:?}"
        );
        if e == 300 {
            fine_worst = std::array::from_fn(|k| fine_worst[k].max(d[k]));
        } else {
            worst = std::array::from_fn(|k| worst[k].max(d[k]));
        }
    }
    // the round-off level of the rigid-mode check: the power iteration's omega_max^2
    println!("omega_max^2 by the power iteration within {largest:.2e} of the dense solver's");
    assert!(largest < 1e-4);
    for (what, w) in [
        ("the vehicles' own meshes", worst),
        ("300 elements", fine_worst),
    ] {
        println!(
            "band vs dense solver, {what}: largest relative differences: frequencies {:.2e} (to \
             the dense vectors' Rayleigh quotients {:.2e}), generalized masses and shapes {:.2e}",
            w[1], w[0], w[2]
        );
    }
}
#[test]
#[ignore = "a timing, run by hand: cargo test --release --lib preparation_timing -- --ignored --nocapture"]
fn preparation_timing() {
    let runs = 20;
    let t0 = std::time::Instant::now();
    for _ in 0..runs {
        std::hint::black_box(Vehicle::default_booster());
    }
    let whole = t0.elapsed().as_secs_f64() / runs as f64;
    let v = Vehicle::default_booster();
    let t0 = std::time::Instant::now();
    for _ in 0..runs {
        for s in &v.snapshots {
            let beam = v.beam(s.time_s);
            std::hint::black_box(structure::free_free_modes(&beam, 3).unwrap());
        }
    }
    let band = t0.elapsed().as_secs_f64() / runs as f64;
    let t0 = std::time::Instant::now();
    for _ in 0..runs {
        for s in &v.snapshots {
            let beam = v.beam(s.time_s);
            std::hint::black_box(structure::free_free_modes_dense(&beam, 3).unwrap());
        }
    }
    let dense = t0.elapsed().as_secs_f64() / runs as f64;
    println!(
        "default_booster(): {:.2} ms; the {} eigenproblems: band {:.2} ms, dense {:.2} ms",
        1e3 * whole,
        v.snapshots.len(),
        1e3 * band,
        1e3 * dense
    );
}
