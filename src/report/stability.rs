//! The printed report of `lvwind stability`: one summary table over the analysed times
//! (the rigid and flexible loops' margins, each mode's closed-loop frequency and damping,
//! the worst mode), the criteria the loops fall short of, and with `verbose` the details of
//! each time (eigenvalues, every crossing with what it belongs to, each mode's
//! stabilization, the wind-to-moment response, the derivative check).

use crate::linear::{self, Crossing, Margins, ModeStabilization, Stabilization};
use crate::linear::{Freedom, INPUT_WIND, OUTPUT_LOAD_MOMENT};
use crate::linear::{StabilityReport, TimeAnalysis};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// A value or "none" (a margin that does not exist: no crossing of that kind).
fn fmt_opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map(f).unwrap_or_else(|| "none".into())
}

/// One plane's loop at one analysed time, as the report reads it: the pitch plane's from
/// the [`TimeAnalysis`] itself, the yaw plane's from its [`crate::linear::YawAnalysis`].
struct View<'a> {
    /// The analysed time (its flight quantities).
    time: &'a TimeAnalysis,
    stable: bool,
    closed_loop_modes: &'a [crate::linear::Mode],
    rigid_loop: &'a Margins,
    flexible_loop: &'a Margins,
    mode_stabilization: &'a [ModeStabilization],
    shortfalls: &'a [crate::linear::Shortfall],
    wind_to_moment: &'a crate::linear::WindToMoment,
    derivative_check: &'a crate::linear::DerivativeCheck,
    /// The closed loop.
    closed: &'a crate::linear::StateSpace,
    /// The plane's wind input in words: "wind" (pitch), "crosswind" (yaw).
    wind: &'static str,
}

impl<'a> View<'a> {
    /// The pitch plane's loop at `a`.
    fn pitch(a: &'a TimeAnalysis) -> View<'a> {
        View {
            time: a,
            stable: a.stable,
            closed_loop_modes: &a.closed_loop_modes,
            rigid_loop: &a.rigid_loop,
            flexible_loop: &a.flexible_loop,
            mode_stabilization: &a.mode_stabilization,
            shortfalls: &a.shortfalls,
            wind_to_moment: &a.wind_to_moment,
            derivative_check: &a.derivative_check,
            closed: &a.models[0],
            wind: "wind",
        }
    }

    /// The yaw plane's loop at `a` (None flown in the pitch plane alone).
    fn yaw(a: &'a TimeAnalysis) -> Option<View<'a>> {
        let y = &a.yaw.as_ref()?.plane;
        Some(View {
            time: a,
            stable: y.stable,
            closed_loop_modes: &y.closed_loop_modes,
            rigid_loop: &y.rigid_loop,
            flexible_loop: &y.flexible_loop,
            mode_stabilization: &y.mode_stabilization,
            shortfalls: &y.shortfalls,
            wind_to_moment: &y.wind_to_moment,
            derivative_check: &y.derivative_check,
            closed: &y.models[0],
            wind: "crosswind",
        })
    }
}

/// The bending and slosh freedoms of the closed-loop modes of `views`, in order.
fn flexible_freedoms(views: &[View]) -> Vec<Freedom> {
    let mut f: Vec<Freedom> = views
        .iter()
        .flat_map(|a| a.closed_loop_modes.iter().map(|m| m.freedom))
        .filter(|f| matches!(f, Freedom::Bending(_) | Freedom::Slosh(_)))
        .collect();
    f.sort();
    f.dedup();
    f
}

/// How close a mode's stabilization comes to its criteria, as a fraction of them (1: just
/// meets; below 1: falls short): the attenuation over G for a gain-stabilized mode, the
/// arc's distance from -180 deg over Phi for a phase-stabilized one, the better of the two
/// for one that is neither.
fn criterion_fraction(m: &ModeStabilization, g: f64, p: f64) -> f64 {
    match m.stabilization {
        Stabilization::Gain { attenuation_db } => attenuation_db / g,
        Stabilization::Phase { phase_margin_deg } => phase_margin_deg / p,
        Stabilization::Insufficient {
            attenuation_db,
            phase_margin_deg,
        } => (attenuation_db / g).max(phase_margin_deg / p),
    }
}

/// The worst mode of `modes` (the one nearest to or furthest below its criteria), in words.
fn worst_mode(modes: &[ModeStabilization], g: f64, p: f64) -> String {
    modes
        .iter()
        .min_by(|x, y| criterion_fraction(x, g, p).total_cmp(&criterion_fraction(y, g, p)))
        .map_or_else(
            || "-".into(),
            |m| {
                let how = match m.stabilization {
                    Stabilization::Gain { .. } => "gain stab.",
                    Stabilization::Phase { .. } => "phase stab.",
                    Stabilization::Insufficient { .. } => "FAILS",
                };
                format!("{} {how}", m.freedom.label())
            },
        )
}

/// The summary table of one plane's loops `views` judged by `c`: one row per analysed time.
fn write_summary_table(s: &mut String, views: &[View], c: &crate::linear::MarginCriteria) {
    let freedoms = flexible_freedoms(views);
    let _ = write!(
        s,
        "\n{:>6} {:>6}  {:<22}  {:<22}  closed-loop modes: f (Hz) / damping ratio\n{:>6} {:>6}  {:>6} {:>7} {:>7}  {:>6} {:>7} {:>7} ",
        "t", "q", "rigid loop", "flexible loop", "s", "kPa", "PM deg", "GM+ dB", "GM- dB", "PM deg", "GM+ dB", "GM- dB"
    );
    for f in &freedoms {
        let _ = write!(s, " {:>11}", f.label());
    }
    let _ = writeln!(s, "  worst mode");
    for v in views {
        let a = v.time;
        let m = |l: &Margins| {
            format!(
                "{:>6} {:>7} {:>7}",
                fmt_opt(l.phase_margin_deg, |v| format!("{v:.1}")),
                fmt_opt(l.upper_gain_margin_db, |v| format!("{v:+.1}")),
                fmt_opt(l.lower_gain_margin_db, |v| format!("{v:+.1}")),
            )
        };
        let _ = write!(
            s,
            "{:>6.1} {:>6.1}  {}  {} ",
            a.time_s,
            a.dynamic_pressure_pa / 1000.0,
            m(v.rigid_loop),
            m(v.flexible_loop)
        );
        for f in &freedoms {
            let cell = crate::linear::find(v.closed_loop_modes, *f).map_or_else(
                || "-".to_string(),
                |m| format!("{:.2}/{:.3}", m.frequency_hz, m.damping_ratio),
            );
            let _ = write!(s, " {cell:>11}");
        }
        let _ = writeln!(
            s,
            "  {}",
            worst_mode(v.mode_stabilization, c.gain_margin_db, c.phase_margin_deg)
        );
    }
}

/// A state's name without its unit: "theta'" of "theta' (rad/s)".
fn bare(name: &str) -> &str {
    name.split(" (").next().unwrap_or(name)
}

/// The two planes side by side, flown in both: each time's headline margins and
/// wind-to-moment peaks, and how the yaw plane's linear model differs from the pitch
/// plane's (the rigid-body block of the open-loop A, yaw minus pitch, the other entries
/// that differ, and the coupling of the planes the two models leave out).
fn write_planes_compared(s: &mut String, r: &StabilityReport) {
    let o = |v: Option<f64>, f: fn(f64) -> String| fmt_opt(v, f);
    let pm = |v: f64| format!("{v:.1}");
    let gm = |v: f64| format!("{v:+.2}");
    let pair = |p: String, q: String| format!("{p:>7}/{q:<7}");
    let _ = writeln!(
        s,
        "\nthe planes compared, pitch/yaw:\n{:>6}  {:>15}  {:>15}  {:>15}  {:>15}  wind -> load-station moment, peak (N m per m/s at Hz)",
        "t s", "rigid PM deg", "rigid GM- dB", "flex PM deg", "flex GM+ dB"
    );
    for a in &r.times {
        let Some(y) = &a.yaw else { continue };
        let y = &y.plane;
        let (wp, wy) = (&a.wind_to_moment, &y.wind_to_moment);
        let _ = writeln!(
            s,
            "{:>6.1}  {:>15}  {:>15}  {:>15}  {:>15}  {:.4e}/{:.4e} at {:.3}/{:.3}",
            a.time_s,
            pair(
                o(a.rigid_loop.phase_margin_deg, pm),
                o(y.rigid_loop.phase_margin_deg, pm)
            ),
            pair(
                o(a.rigid_loop.lower_gain_margin_db, gm),
                o(y.rigid_loop.lower_gain_margin_db, gm)
            ),
            pair(
                o(a.flexible_loop.phase_margin_deg, pm),
                o(y.flexible_loop.phase_margin_deg, pm)
            ),
            pair(
                o(a.flexible_loop.upper_gain_margin_db, gm),
                o(y.flexible_loop.upper_gain_margin_db, gm)
            ),
            wp.peak_n_m_per_m_s,
            wy.peak_n_m_per_m_s,
            wp.peak_frequency_hz,
            wy.peak_frequency_hz,
        );
    }
    let _ = writeln!(
        s,
        "\nthe linear models, yaw minus pitch (open loop): the rigid-body entries of A, rows d/dt of v/w and theta'/psi' by v/w, theta/psi, theta'/psi' (SI; the row of theta/psi is the kinematic 1 in both); the entries of A that differ by more than {:.0e} of their row's largest; the coupling of the planes both models leave out (the largest entry of one plane's rates by the other's states, over its row's largest)",
        crate::linear::PLANE_DIFFERENCE_FLOOR
    );
    let _ = writeln!(
        s,
        "{:>6}  {:>10} {:>10} {:>10}  {:>10} {:>10} {:>10}  {:>7}  {:>17}  the largest difference",
        "t s",
        "v'/v",
        "v'/theta",
        "v'/theta'",
        "theta''/v",
        "theta''/th",
        "theta''/th'",
        "entries",
        "coupling p/y, y/p"
    );
    for a in &r.times {
        let Some(y) = &a.yaw else { continue };
        let d = &y.difference_from_pitch;
        let m = &d.yaw_minus_pitch_rigid;
        let largest = d.differing_entries.first().map_or_else(
            || "none".to_string(),
            |e| {
                format!(
                    "d/dt {} by {}: pitch {:.4e}, yaw {:.4e} ({:.1e} of the row)",
                    bare(&e.row),
                    bare(&e.column),
                    e.pitch,
                    e.yaw,
                    e.relative_difference
                )
            },
        );
        let _ = writeln!(
            s,
            "{:>6.1}  {:>+10.2e} {:>+10.2e} {:>+10.2e}  {:>+10.2e} {:>+10.2e} {:>+10.2e}  {:>7}  {:>8.1e},{:>8.1e}  {largest}",
            a.time_s,
            m[0][0],
            m[0][1],
            m[0][2],
            m[2][0],
            m[2][1],
            m[2][2],
            d.differing_entries.len(),
            y.coupling.pitch_by_yaw,
            y.coupling.yaw_by_pitch,
        );
    }
    let _ = writeln!(
        s,
        "  The normal gravity, -g cos(theta) in pitch and g sin(psi) sin(theta) in yaw, has the same derivative g sin(theta) in both planes: v'/theta and w'/psi agree, and gravity gives no other entry (its axial part's variation -g cos(theta) with theta acts on the held axial velocity u alone). What differs: the wind's geometry, and the terms of second order in the states at the pitch plane's gravity-turn reference (its pitch rate, trim angle of attack and gimbal angle, static deflections; about 1e-6 of their rows in calm air). The wind's normal component turns alike in both planes (d v_a/d theta = d w_a/d psi = W cos(theta)), its axial component by W sin(theta) with theta but by the crosswind W_c with psi, which through the trim angle of attack (the sideslip is small) makes the theta column differ; the stations' altitudes (gust penetration) turn with theta alone; the wind input is W sin(theta) normal to the body in pitch, the whole crosswind W_c in yaw."    );
}

/// The shortfalls of the whole report, one line per criterion and what it belongs to: at
/// how many of the analysed times it fails, and the worst case with its time.
fn write_shortfalls(s: &mut String, r: &StabilityReport) {
    // flown in both planes each time's list is its pitch plane's and its yaw plane's
    let lists: Vec<Vec<crate::linear::Shortfall>> = r
        .times
        .iter()
        .map(|a| {
            let mut l = a.shortfalls.clone();
            if let Some(y) = &a.yaw {
                l.extend(y.plane.shortfalls.iter().cloned());
            }
            l
        })
        .collect();
    let groups = crate::linear::group_shortfalls(lists.iter().map(|l| l.as_slice()));
    s.push_str(&format_shortfall_groups(
        &groups,
        &r.options.criteria,
        r.times.len(),
    ));
}

/// The grouped shortfalls of `n` analysed times judged by `c` as text: a warning line with
/// the criteria and one line per group, or the line saying that the loop meets them all.
pub fn format_shortfall_groups(
    groups: &[crate::linear::ShortfallGroup],
    c: &crate::linear::MarginCriteria,
    n: usize,
) -> String {
    let mut s = String::new();
    let (g, p) = (c.gain_margin_db, c.phase_margin_deg);
    if groups.is_empty() {
        let _ = writeln!(
            s,
            "\ncontrol margins: the loop meets the criteria at all {n} analysed times ({g:.0} dB of gain margin and {p:.0} deg of phase margin at every crossing of the rigid and flexible loops; every bending and slosh mode gain stabilized by {g:.0} dB or phase stabilized by {p:.0} deg)"
        );
        return s;
    }
    let _ = writeln!(
        s,
        "\nWARNING (control margins): the loop falls short of the criteria ({g:.0} dB of gain margin and {p:.0} deg of phase margin at every crossing; each bending and slosh mode gain stabilized by {g:.0} dB or phase stabilized by {p:.0} deg):"
    );
    for x in groups {
        let _ = writeln!(
            s,
            "  {}, {}: at {} of {} times; the worst {}",
            x.belongs_to, x.quantity, x.times, x.of, x.worst.message
        );
    }
    s
}

/// The report for the terminal: the summary table over the analysed times, the criteria
/// the loop falls short of, and with `verbose` the details of each time.
pub fn format_stability_report(r: &StabilityReport, verbose: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "lvwind stability: {} through {}, frozen-time linearization",
        r.vehicle,
        r.profile.as_deref().unwrap_or("calm air")
    );
    let c = &r.options.criteria;
    let pitch: Vec<View> = r.times.iter().map(View::pitch).collect();
    let yaw: Vec<View> = r.times.iter().filter_map(View::yaw).collect();
    if yaw.is_empty() {
        write_summary_table(&mut s, &pitch, c);
    } else {
        let _ = writeln!(
            s,
            "\npitch plane (the loop of the pitch gimbal axis; the in-plane wind W its input):"
        );
        write_summary_table(&mut s, &pitch, c);
        let _ = writeln!(
            s,
            "\nyaw plane (the loop of the yaw gimbal axis, attitude command 0; the crosswind W_c its input):"
        );
        write_summary_table(&mut s, &yaw, c);
        write_planes_compared(&mut s, r);
    }
    if verbose {
        for a in &r.times {
            write_details(&mut s, &View::pitch(a), "");
            if let Some(y) = View::yaw(a) {
                write_details(&mut s, &y, "yaw plane, ");
            }
        }
    }
    write_shortfalls(&mut s, r);
    if let Some(rows) = &r.robustness {
        write_robustness(&mut s, rows);
    }
    s
}

/// The robustness table: for each parameter and direction, the smallest dispersion that
/// breaks a criterion the nominal vehicle meets, and what it breaks.
fn write_robustness(s: &mut String, rows: &[crate::linear::RobustnessRow]) {
    let _ = writeln!(
        s,
        "\nrobustness: the smallest dispersion (one parameter at a time) that breaks a criterion the nominal vehicle meets at these times"
    );
    let _ = writeln!(
        s,
        "  {:<20} {:<8} {:<10} what breaks (the worst case)",
        "parameter", "way", "breaks at"
    );
    for r in rows {
        let tried = r.levels_tried.last().cloned().unwrap_or_else(|| "-".into());
        match &r.breaks_at {
            None => {
                let _ = writeln!(
                    s,
                    "  {:<20} {:<8} {:<10} nothing up to {tried}",
                    r.parameter.label(),
                    r.direction,
                    "-"
                );
            }
            Some(level) => {
                for (i, g) in r.broken.iter().enumerate() {
                    let (p, d, l) = if i == 0 {
                        (r.parameter.label(), r.direction.as_str(), level.as_str())
                    } else {
                        ("", "", "")
                    };
                    let _ = writeln!(
                        s,
                        "  {p:<20} {d:<8} {l:<10} {}, {}: {}",
                        g.belongs_to, g.quantity, g.worst.message
                    );
                }
            }
        }
    }
}

/// The details of one plane's loop `v` at its analysed time, its heading's closed loop
/// preceded by `plane` ("" for the pitch plane, "yaw plane, ").
fn write_details(s: &mut String, v: &View, plane: &str) {
    let a = v.time;
    let _ = writeln!(
        s,
        "\nt = {:.1} s   h = {:.0} m   Mach {:.2}   q = {:.1} kPa   {plane}closed loop {}",
        a.time_s,
        a.altitude_m,
        a.mach,
        a.dynamic_pressure_pa / 1000.0,
        if v.stable { "stable" } else { "UNSTABLE" }
    );
    write_modes(s, v);
    write_margins(s, v);
    write_wind_to_moment(s, v);
    let c = v.derivative_check;
    let _ = writeln!(
        s,
        "  derivatives: eigenvalues within {:.1e} relative, A within {:.1e}, steps {:.0e} and {:.0e}",
        c.eigenvalue_relative_difference,
        c.matrix_relative_difference,
        c.relative_step,
        c.second_relative_step
    );
    for x in v.shortfalls {
        let _ = writeln!(s, "  ! {}", x.message);
    }
}

/// Writes the closed-loop modes of one plane's loop `a` as a table.
fn write_modes(s: &mut String, a: &View) {
    let _ = writeln!(
        s,
        "  {:<14} {:>9} {:>9} {:>11} {:>11} {:>13}",
        "mode", "f (Hz)", "zeta", "Re (1/s)", "Im (rad/s)", "participation"
    );
    for m in a.closed_loop_modes {
        let _ = writeln!(
            s,
            "  {:<14} {:>9.3} {:>9.4} {:>11.4} {:>11.4} {:>13.2}",
            m.freedom.label(),
            m.frequency_hz,
            m.damping_ratio,
            m.real_per_s,
            m.imag_rad_s,
            m.participation
        );
    }
}

/// The crossings of a loop as text: "PM 33.1 deg at 0.512 Hz (rigid body); ...".
fn crossing_list(list: &[Crossing], unit: &str, signed: bool) -> String {
    if list.is_empty() {
        return "none".into();
    }
    list.iter()
        .map(|c| {
            let v = if signed {
                format!("{:+.2}", c.margin)
            } else {
                format!("{:.1}", c.margin)
            };
            format!(
                "{v} {unit} at {:.3} Hz ({})",
                c.frequency_hz,
                c.belongs_to_label()
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Writes the rigid and flexible loops' margins and each mode's stabilization of one
/// plane's loop `a`.
fn write_margins(s: &mut String, a: &View) {
    for (name, l) in [
        ("rigid loop", a.rigid_loop),
        ("flexible loop", a.flexible_loop),
    ] {
        let at = |v: Option<f64>, f: Option<f64>, unit: &str, signed: bool| match (v, f) {
            (Some(v), Some(f)) if signed => format!("{v:+.2} {unit} at {f:.3} Hz"),
            (Some(v), Some(f)) => format!("{v:.1} {unit} at {f:.3} Hz"),
            _ => "none".into(),
        };
        let _ = writeln!(
            s,
            "  {name}: phase margin {}; gain margin up {}, down {}",
            at(l.phase_margin_deg, l.gain_crossover_hz, "deg", false),
            at(l.upper_gain_margin_db, l.upper_gain_margin_hz, "dB", true),
            at(l.lower_gain_margin_db, l.lower_gain_margin_hz, "dB", true),
        );
    }
    let fl = a.flexible_loop;
    let _ = writeln!(
        s,
        "    gain crossings: {}\n    phase crossings: {}",
        crossing_list(&fl.gain_crossings, "deg", false),
        crossing_list(&fl.phase_crossings, "dB", true)
    );
    for m in a.mode_stabilization {
        let how = match m.stabilization {
            Stabilization::Gain { attenuation_db } => {
                format!("gain stabilized, {attenuation_db:.1} dB of attenuation")
            }
            Stabilization::Phase { phase_margin_deg } => format!(
                "phase stabilized, within the gain criterion its phase keeps {phase_margin_deg:.1} deg from -180"
            ),
            Stabilization::Insufficient {
                attenuation_db,
                phase_margin_deg,
            } => format!(
                "NEITHER gain stabilized ({attenuation_db:.1} dB of attenuation) nor phase stabilized (within the gain criterion its phase comes {phase_margin_deg:.1} deg from -180)"
            ),
        };
        let classic = fmt_opt(m.phase_margin_deg, |v| format!("{v:.1} deg from -180"));
        let _ = writeln!(
            s,
            "  {} ({:.3} Hz open loop): loop {:+.2} dB at {:.1} deg at its peak, {:.4} Hz; outside the unit circle {classic}; {how}{}",
            m.freedom.label(),
            m.frequency_hz,
            m.peak_gain_db,
            m.peak_phase_deg,
            m.peak_frequency_hz,
            if m.arc_closed { "" } else { " (arc open within 0.6 to 1.6 f)" }
        );
    }
}

/// Writes the wind-to-bending-moment response of one plane's loop `a`: the low-frequency
/// gain and the peak, and |G| at a few frequencies with their altitude wavelengths.
fn write_wind_to_moment(s: &mut String, a: &View) {
    let w = a.wind_to_moment;
    if !(w.peak_n_m_per_m_s > 0.0) {
        let _ = writeln!(
            s,
            "  {} -> bending moment: none to first order (at rest, the aerodynamic forces are of second order in the airspeed)",
            a.wind
        );
        return;
    }
    let _ = writeln!(
        s,
        "  {} -> bending moment at {:.2} m: {:.3e} N m per m/s at {:.3} Hz, peak {:.4e} at {:.4} Hz (altitude wavelength {:.0} m at {:.0} m/s vertical speed)",
        a.wind,
        w.station_m,
        w.low_frequency_n_m_per_m_s,
        w.frequency_hz.first().copied().unwrap_or(0.0),
        w.peak_n_m_per_m_s,
        w.peak_frequency_hz,
        w.peak_wavelength_m,
        w.vertical_speed_m_s
    );
    // |G| at a few frequencies, with their altitude wavelengths
    let mut f_row = String::from("    f (Hz)        ");
    let mut l_row = String::from("    wavelength (m)");
    let mut g_row = String::from("    |G| (N m/(m/s))");
    for f in [0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0] {
        let g = linear::response(a.closed, INPUT_WIND, OUTPUT_LOAD_MOMENT, 2.0 * PI * f).norm();
        let _ = write!(f_row, " {f:>8}");
        let _ = write!(l_row, " {:>8.0}", w.vertical_speed_m_s.abs() / f);
        let _ = write!(g_row, " {g:>8.2e}");
    }
    let _ = writeln!(s, "{f_row}\n{l_row}\n{g_row}");
}
