//! `stability.rrd`: the frozen-time linear analysis along the flight in a Rerun recording.
//!
//! One timeline, [`super::TIMELINE`] (`flight_time`), one row per analysed time.
//!
//! - `eigenvalues/track` (static, a 2-D view of the s-plane, x = Re lambda (1/s),
//!   up = Im lambda / 2 pi (Hz); the 2-D view's y axis points down, so the points are
//!   logged at (Re, -Im / 2 pi)): every closed-loop eigenvalue of every analysed time (upper half plane),
//!   coloured by time from blue (lift-off) to red (the last time), drawn with the damped
//!   frequency Im lambda / 2 pi (Hz) upward; `eigenvalues/current`:
//!   the eigenvalues of the time at the cursor, the bending, slosh and short-period ones
//!   labelled (above 3.5 Hz with their frequency and damping, below with a short tag: "sp",
//!   "s1", "b1"); a second view shows the same zoomed below 3.5 Hz and above -3.5 1/s;
//!   `eigenvalues/axes`: the axes.
//! - `margins/...` (time series): the rigid and flexible loops' phase margin (deg) and gain
//!   margins (dB), and each bending and slosh mode's attenuation (dB, when gain stabilized)
//!   or its loop phase's distance from -180 deg within 6 dB of 0 dB (deg, otherwise); `modes/damping/...` and `modes/frequency/...`: the closed-loop damping
//!   ratio and frequency (Hz) of each labelled mode.
//! - `yaw_margins/...` (a flight in both planes): the yaw plane's loop's margins, as
//!   `margins/...` are the pitch plane's (in a tab beside them).
//! - `bode/loop_magnitude`, `bode/loop_phase`: the loop transfer function L at the actuator
//!   input at the cursor's time, flexible and rigid, x = 100 log10(f / 1 Hz), up = |L| in dB
//!   and arg L / 4 in degrees (labelled lines at 0 dB, -180 deg, ...); `bode/wind_moment`: |G| from wind to bending moment at the load
//!   station in dB re 1 N m per m/s against frequency, `bode/wind_moment_wavelength` against
//!   the altitude wavelength, x = 100 log10(lambda / 1 m). Decade lines and labels are static.
//! - `about`: what this is.

use super::focus::Focus;
use super::{RecordError, TIMELINE};
use crate::linear::Freedom;
use crate::linear::{Margins, ModeStabilization, Stabilization};
use crate::linear::{StabilityReport, TimeAnalysis};
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Tabs, TextDocumentView,
    TimePanel, TimeSeriesView, Vertical,
};
use rerun::{
    Color, LineStrips2D, Points2D, Radius, RecordingStream, Scalars, SeriesLines, TextDocument,
};
use std::path::Path;

/// The entity paths of `stability.rrd`.
pub mod paths {
    /// Root of the s-plane view.
    pub const EIGENVALUES: &str = "eigenvalues";
    /// Every eigenvalue of every time, coloured by time (static).
    pub const TRACK: &str = "eigenvalues/track";
    /// The eigenvalues of the current time, labelled.
    pub const CURRENT: &str = "eigenvalues/current";
    /// The axes of the s-plane (static).
    pub const AXES: &str = "eigenvalues/axes";
    /// Root of the margins against time.
    pub const MARGINS: &str = "margins";
    /// Root of the yaw plane's margins against time (a flight in both planes).
    pub const YAW_MARGINS: &str = "yaw_margins";
    /// Root of the closed-loop damping ratios against time.
    pub const DAMPING: &str = "modes/damping";
    /// Root of the closed-loop frequencies against time.
    pub const FREQUENCY: &str = "modes/frequency";
    /// Loop magnitude (2-D).
    pub const LOOP_MAGNITUDE: &str = "bode/loop_magnitude";
    /// Loop phase (2-D).
    pub const LOOP_PHASE: &str = "bode/loop_phase";
    /// Wind to bending moment against frequency (2-D).
    pub const WIND_MOMENT: &str = "bode/wind_moment";
    /// Wind to bending moment against the altitude wavelength (2-D).
    pub const WIND_MOMENT_WAVELENGTH: &str = "bode/wind_moment_wavelength";
    /// The explanation.
    pub const ABOUT: &str = "about";
    /// Which colour is which line in the plots (static text; the plots have no legends).
    pub const LINES: &str = "lines";
}

/// Blue to red as `f` goes from 0 to 1.
fn time_color(f: f64) -> Color {
    let f = f.clamp(0.0, 1.0);
    Color::from_rgb(
        (40.0 + 200.0 * f) as u8,
        (90.0 + 40.0 * (1.0 - (2.0 * f - 1.0).abs())) as u8,
        (235.0 - 200.0 * f) as u8,
    )
}

fn flex_color() -> Color {
    Color::from_rgb(31, 119, 180)
}
fn rigid_color() -> Color {
    Color::from_rgb(255, 127, 14)
}
fn grid_color() -> Color {
    Color::from_rgb(110, 110, 110)
}

/// Drawing units per degree of phase in the loop-phase view.
const PHASE_SCALE: f32 = 0.25;

/// x of a frequency (Hz) or a wavelength (m) on the logarithmic axes.
fn log_x(v: f64) -> f32 {
    (100.0 * v.max(1e-12).log10()) as f32
}

/// The layout: the s-plane beside the Bode diagrams, the margins and damping below.
/// The analysed time a stability recording opens on: the time with the most shortfalls of
/// the criteria (ties: the smallest flexible-loop phase margin), or without any shortfall
/// the time of the highest dynamic pressure; its half-spacing to the neighbouring times
/// selected.
pub fn stability_focus(r: &StabilityReport) -> Focus {
    let key = |a: &TimeAnalysis| {
        (
            a.shortfalls.len(),
            -a.flexible_loop.phase_margin_deg.unwrap_or(f64::INFINITY),
        )
    };
    let any = r.times.iter().any(|a| !a.shortfalls.is_empty());
    let worst = if any {
        r.times.iter().max_by(|a, b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        })
    } else {
        r.times
            .iter()
            .max_by(|a, b| a.dynamic_pressure_pa.total_cmp(&b.dynamic_pressure_pa))
    };
    let Some(w) = worst else {
        return Focus {
            time_s: 0.0,
            window_s: (0.0, 0.0),
            what: "no analysed time".into(),
        };
    };
    let t = w.time_s;
    let i = r.times.iter().position(|a| a.time_s == t).unwrap_or(0);
    let before = if i > 0 { r.times[i - 1].time_s } else { t };
    let after = r.times.get(i + 1).map_or(t, |a| a.time_s);
    Focus {
        time_s: t,
        window_s: (0.5 * (before + t), 0.5 * (t + after)),
        what: if any {
            format!(
                "{t:.1} s (the worst time: {} shortfalls)",
                w.shortfalls.len()
            )
        } else {
            format!("{t:.1} s (max q)")
        },
    }
}

/// The title of a loop-magnitude view at `when` (the pinned time or the time cursor).
fn magnitude_title(when: &str) -> String {
    format!("loop |L| at {when} (dB; x 100 log10 f/Hz); blue flexible, orange rigid")
}

/// The title of the loop-magnitude view pinned at `focus`.
fn pinned_magnitude_title(focus: &Focus) -> String {
    magnitude_title(&focus.what)
}

/// The layout of a stability recording: the s-plane, the loop's Bode diagram (its magnitude
/// at the time the recording opens on, [`stability_focus`], and at the cursor, in tabs)
/// and the wind-to-moment response, the margins and modes against time below; the time
/// panel opens with the focus time selected.
pub fn stability_blueprint(r: &StabilityReport) -> Blueprint {
    let focus = stability_focus(r);
    let ts = |name: &str, origin: &str| TimeSeriesView::new(name).with_origin(origin);
    let plane = Vertical::new([
        Spatial2DView::new(
            "closed-loop eigenvalues: x Re lambda (1/s), up Im lambda / 2 pi (Hz); blue first time, red last",
        )
        .with_origin(paths::EIGENVALUES)
        .into(),
        // the same points, zoomed on the rigid body, slosh and mode 1 (their bounds set by
        // send_stability_blueprint: this view's origin is the root)
        Spatial2DView::new(
            "the same below 3.5 Hz, Re above -3.5 1/s: sp short period, s1 s2 slosh, b1 bending 1",
        )
        .with_origin("/")
        .with_contents(["+ /eigenvalues/**"])
        .into(),
    ])
    .with_row_shares([0.45, 0.55]);
    let bode = Vertical::new([
        Tabs::new([
            Spatial2DView::new(pinned_magnitude_title(&focus))
                .with_origin(paths::LOOP_MAGNITUDE)
                .into(),
            Spatial2DView::new(magnitude_title("the time cursor"))
                .with_origin(paths::LOOP_MAGNITUDE)
                .into(),
        ])
        .into(),
        Spatial2DView::new("loop phase arg L (deg, grey lines every 180)")
            .with_origin(paths::LOOP_PHASE)
            .into(),
        Tabs::new([
            Spatial2DView::new("wind to bending moment at the load station (dB re 1 N m per m/s) against frequency")
                .with_origin(paths::WIND_MOMENT)
                .into(),
            Spatial2DView::new("wind to bending moment against altitude wavelength (x 100 log10 lambda/m)")
                .with_origin(paths::WIND_MOMENT_WAVELENGTH)
                .into(),
        ])
        .into(),
    ]);
    // no legends (ten lines cover a plot): the text beside the plots says which colour is
    // which line
    let margins = if r.times.iter().any(|a| a.yaw.is_some()) {
        Tabs::new([
            ts(
                "pitch plane's margins against time (deg, dB)",
                paths::MARGINS,
            )
            .into(),
            ts(
                "yaw plane's margins against time (deg, dB)",
                paths::YAW_MARGINS,
            )
            .into(),
        ])
        .into()
    } else {
        ts("margins against time (deg, dB)", paths::MARGINS).into()
    };
    let lower = Horizontal::new([
        margins,
        ts("closed-loop damping ratio", paths::DAMPING).into(),
        ts("closed-loop frequency (Hz)", paths::FREQUENCY).into(),
        Tabs::new([
            TextDocumentView::new("the plots' lines")
                .with_origin(paths::LINES)
                .into(),
            TextDocumentView::new("about")
                .with_origin(paths::ABOUT)
                .into(),
        ])
        .into(),
    ])
    .with_column_shares([0.3, 0.25, 0.25, 0.2]);
    let upper = Horizontal::new([plane.into(), bode.into()]).with_column_shares([0.5, 0.5]);
    use rerun::blueprint::components::PanelState;
    Blueprint::new(Vertical::new([upper.into(), lower.into()]).with_row_shares([0.62, 0.38]))
        .with_auto_views(false)
        .with_time_panel(
            TimePanel::new()
                .with_timeline(TIMELINE)
                .with_time_selection(
                    rerun::time::TimeInt::from_secs(focus.window_s.0.max(0.0))
                        ..=rerun::time::TimeInt::from_secs(focus.window_s.1.max(focus.window_s.0)),
                ),
        )
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

/// `root/label` with the label reduced to lower-case letters, digits and single `_`.
fn label_path(root: &str, label: &str) -> String {
    let mut name = String::new();
    for c in label.to_lowercase().chars() {
        if c.is_ascii_alphanumeric() {
            name.push(c);
        } else if !name.ends_with('_') {
            name.push('_');
        }
    }
    format!("{root}/{}", name.trim_matches('_'))
}

/// Logs the analysis `r` into `rec`: the explanation, the static s-plane track and Bode
/// grids, then at every analysed time its eigenvalues, margins, modes and Bode curves.
pub fn record_stability(rec: &RecordingStream, r: &StabilityReport) -> Result<(), RecordError> {
    log_stability_about(rec, r)?;
    log_eigenvalue_track(rec, r)?;
    log_bode_grids(rec)?;
    let mut styles = SeriesStyles::default();
    for (i, a) in r.times.iter().enumerate() {
        rec.set_duration_secs(TIMELINE, a.time_s);
        log_current_eigenvalues(rec, a, time_color(time_fraction(i, r.times.len())))?;
        log_margins(
            rec,
            (&a.rigid_loop, &a.flexible_loop, &a.mode_stabilization),
            paths::MARGINS,
            &mut styles,
        )?;
        if let Some(y) = &a.yaw {
            let y = &y.plane;
            log_margins(
                rec,
                (&y.rigid_loop, &y.flexible_loop, &y.mode_stabilization),
                paths::YAW_MARGINS,
                &mut styles,
            )?;
        }
        log_mode_series(rec, a, &mut styles)?;
        log_bode_curves(rec, a)?;
    }
    log_line_colours(rec, &styles)
}

/// The name of a colour of the stability recording's lines.
fn colour_name(c: Color) -> &'static str {
    let [r, g, b, _] = c.to_array();
    match (r, g, b) {
        (31, 119, 180) => "blue",
        (255, 127, 14) => "orange",
        (44, 160, 44) => "green",
        (214, 39, 40) => "red",
        (148, 103, 189) => "purple",
        (140, 86, 75) => "brown",
        (227, 119, 194) => "pink",
        (127, 127, 127) => "grey",
        (188, 189, 34) => "olive",
        (23, 190, 207) => "cyan",
        (60, 60, 60) => "dark grey",
        (150, 120, 40) => "ochre",
        _ => "another colour",
    }
}

/// Logs the text that says which colour is which line of the margin and mode plots (they
/// have no legends: a legend of ten lines covers a plot's data).
fn log_line_colours(rec: &RecordingStream, styles: &SeriesStyles) -> Result<(), RecordError> {
    let mut text = String::from("# The plots' lines\n");
    for (root, title) in [
        (paths::MARGINS, "margins against time"),
        (paths::YAW_MARGINS, "the yaw plane's margins against time"),
        (paths::DAMPING, "closed-loop damping ratio"),
        (paths::FREQUENCY, "closed-loop frequency"),
    ] {
        // (a flight in the pitch plane alone has no yaw plane's lines)
        if root == paths::YAW_MARGINS && !styles.lines.iter().any(|l| l.0 == root) {
            continue;
        }
        text.push_str(&format!("\n**{title}**\n\n"));
        for (r, name, c) in &styles.lines {
            if r == root {
                text.push_str(&format!("- {}: {name}\n", colour_name(*c)));
            }
        }
    }
    rec.log_static(paths::LINES, &TextDocument::from_markdown(text))?;
    Ok(())
}

/// Logs the explanation of the recording (static).
fn log_stability_about(rec: &RecordingStream, r: &StabilityReport) -> Result<(), RecordError> {
    let text = format!(
        "# Frozen-time linear analysis\n\n{} through {}, {} times.\n\n\
         **s-plane**: the closed-loop eigenvalues at every analysed time, coloured from blue \
         (first) to red (last); the labelled points are those of the time at the cursor.\n\n\
         **Bode**: the loop transfer function L = -beta_c / u_a with the loop broken at the \
         actuator input (blue: flexible vehicle, orange: rigid loop); 0 dB and -180 deg are \
         the grey lines; x = 100 log10(f / 1 Hz). Wind to bending moment at the load \
         station in dB re 1 N m per m/s, against frequency and against the altitude \
         wavelength (vertical speed / frequency).\n\n**Margins**: the rigid and flexible \
         loops' phase margin (deg) and gain margins (dB), asked: 6 dB and 30 deg at every \
         crossing; each bending and slosh mode's attenuation (dB below 0 dB at its peak, \
         asked: 6 dB) or, when less, how far its loop phase keeps from -180 deg wherever its \
         loop gain is within 6 dB of 0 dB (asked: 30 deg; negative: the arc covers -180).",
        r.vehicle,
        r.profile.as_deref().unwrap_or("calm air"),
        r.times.len()
    );
    rec.log_static(paths::ABOUT, &TextDocument::from_markdown(text))?;
    Ok(())
}

/// Where the analysed time `i` of `n` stands from the first (0) to the last (1).
fn time_fraction(i: usize, n: usize) -> f64 {
    if n > 1 {
        i as f64 / (n - 1) as f64
    } else {
        0.0
    }
}

/// Logs the static s-plane track (every closed-loop eigenvalue of every time, coloured by
/// time) and the axes around it.
fn log_eigenvalue_track(rec: &RecordingStream, r: &StabilityReport) -> Result<(), RecordError> {
    let mut pts = Vec::new();
    let mut cols = Vec::new();
    let (mut re_min, mut re_max, mut im_max) = (0.0f64, 0.0f64, 0.0f64);
    for (i, a) in r.times.iter().enumerate() {
        for m in &a.closed_loop_modes {
            pts.push([m.real_per_s as f32, -(m.damped_frequency_hz as f32)]);
            cols.push(time_color(time_fraction(i, r.times.len())));
            re_min = re_min.min(m.real_per_s);
            re_max = re_max.max(m.real_per_s);
            im_max = im_max.max(m.damped_frequency_hz);
        }
    }
    rec.log_static(
        paths::TRACK,
        &Points2D::new(pts)
            .with_colors(cols)
            .with_radii([Radius::new_ui_points(2.5)]),
    )?;
    rec.log_static(
        paths::AXES,
        &LineStrips2D::new([
            vec![[re_min as f32 - 1.0, 0.0], [re_max.max(1.0) as f32, 0.0]],
            vec![[0.0, 1.0], [0.0, -im_max as f32 - 1.0]],
        ])
        .with_colors([grid_color()])
        .with_radii([Radius::new_ui_points(1.0)]),
    )?;
    Ok(())
}

/// Logs the static grid of one Bode view under `path/grid`: a labelled line at every
/// decade from `decades.0` to `decades.1` (in `unit`) spanning `y_span`, and the labelled
/// level lines `levels` (drawing y, label).
fn log_bode_grid(
    rec: &RecordingStream,
    path: &str,
    decades: (i32, i32),
    unit: &str,
    levels: &[(f32, String)],
    y_span: (f32, f32),
) -> Result<(), RecordError> {
    let (lo, hi) = decades;
    let (x0, x1) = (100.0 * lo as f32 - 50.0, 100.0 * hi as f32 + 50.0);
    let mut strips: Vec<Vec<[f32; 2]>> = Vec::new();
    // the labels as points outside the curves' frame: the decades below it, the levels
    // left of it (a strip's own label sits at its middle, over the curves)
    let mut at: Vec<[f32; 2]> = Vec::new();
    let mut labels: Vec<String> = Vec::new();
    for d in lo..=hi {
        let x = 100.0 * d as f32;
        strips.push(vec![[x, y_span.0], [x, y_span.1]]);
        at.push([x, y_span.1 + 0.06 * (y_span.1 - y_span.0)]);
        labels.push(format!("{} {unit}", 10f64.powi(d)));
    }
    for (y, label) in levels {
        strips.push(vec![[x0, *y], [x1, *y]]);
        at.push([x0 - 0.12 * (x1 - x0), *y]);
        labels.push(label.clone());
    }
    rec.log_static(
        format!("{path}/grid"),
        &LineStrips2D::new(strips)
            .with_colors([grid_color()])
            .with_radii([Radius::new_ui_points(0.75)]),
    )?;
    rec.log_static(
        format!("{path}/grid_labels"),
        &Points2D::new(at)
            .with_colors([grid_color()])
            .with_radii([Radius::new_ui_points(0.5)])
            .with_labels(labels),
    )?;
    Ok(())
}

/// The frames of the Bode views in their y units (up = -y): the loop's magnitude -45 to
/// +45 dB, its phase -560 to +380 deg at a quarter scale, wind to moment 50 to 110 dB re
/// 1 N m per m/s; a curve beyond its frame runs along its edge.
const MAGNITUDE_SPAN: (f32, f32) = (-45.0, 45.0);
/// See [`MAGNITUDE_SPAN`].
const PHASE_SPAN: (f32, f32) = (-95.0, 140.0);
/// See [`MAGNITUDE_SPAN`].
const MOMENT_SPAN: (f32, f32) = (-110.0, -50.0);

/// Logs the grids of the four Bode views: decade lines and level lines (labelled); phase
/// is drawn at a quarter scale (45 units per 180 deg) to fit beside the magnitudes.
fn log_bode_grids(rec: &RecordingStream) -> Result<(), RecordError> {
    let db_levels: Vec<(f32, String)> = [-40, -20, 0, 20, 40]
        .iter()
        .map(|d| (-(*d as f32), format!("{d:+} dB")))
        .collect();
    log_bode_grid(
        rec,
        paths::LOOP_MAGNITUDE,
        (-2, 1),
        "Hz",
        &db_levels,
        MAGNITUDE_SPAN,
    )?;
    let phase_levels: Vec<(f32, String)> = [-540, -360, -180, 0, 180, 360]
        .iter()
        .map(|p| (-(*p as f32) * PHASE_SCALE, format!("{p} deg")))
        .collect();
    log_bode_grid(
        rec,
        paths::LOOP_PHASE,
        (-2, 1),
        "Hz",
        &phase_levels,
        PHASE_SPAN,
    )?;
    let moment_levels: Vec<(f32, String)> = [3, 4, 5]
        .iter()
        .map(|e| (-(20.0 * *e as f32), format!("1e{e} N m per m/s")))
        .collect();
    let moment_span = MOMENT_SPAN;
    log_bode_grid(
        rec,
        paths::WIND_MOMENT,
        (-2, 1),
        "Hz",
        &moment_levels,
        moment_span,
    )?;
    log_bode_grid(
        rec,
        paths::WIND_MOMENT_WAVELENGTH,
        (1, 5),
        "m",
        &moment_levels,
        moment_span,
    )
}

/// The series whose style (name and colour) has been logged: each once, when it first
/// appears.
#[derive(Default)]
struct SeriesStyles {
    styled: std::collections::BTreeSet<String>,
    /// (plot root, line name, colour) in the order styled.
    lines: Vec<(String, String, Color)>,
}

impl SeriesStyles {
    /// Logs the style of the series at `path` (named `name`, in `color`) if it is not yet
    /// styled.
    fn style(
        &mut self,
        rec: &RecordingStream,
        path: &str,
        name: &str,
        color: Color,
    ) -> Result<(), RecordError> {
        if self.styled.insert(path.to_string()) {
            let root = path.rsplit_once('/').map_or("", |(r, _)| r).to_string();
            self.lines.push((root, name.to_string(), color));
            rec.log_static(
                path,
                &SeriesLines::new().with_names([name]).with_colors([color]),
            )?;
        }
        Ok(())
    }

    /// Styles the series at `path` (colour of `name`'s freedom) and logs `value` into it.
    fn log(
        &mut self,
        rec: &RecordingStream,
        path: &str,
        name: &str,
        color: Color,
        value: f64,
    ) -> Result<(), RecordError> {
        self.style(rec, path, name, color)?;
        rec.log(path, &Scalars::new([value]))?;
        Ok(())
    }
}

/// The series colours, one per freedom.
const PALETTE: [(u8, u8, u8); 9] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
];

/// The colour of the series `label`: one colour per freedom (the margins' series take
/// their mode's; the rigid loop's phase margin the first, its upper gain margin the
/// second, the flexible loop's three their own, anything else the eighth).
fn color_of(label: &str) -> Color {
    // the flexible loop's margins: colours of their own (teal, dark grey, olive-brown)
    if label.starts_with("flexible loop") {
        let (r, g, b) = if label.contains("phase margin") {
            (23, 190, 207)
        } else if label.contains("upper") {
            (60, 60, 60)
        } else {
            (150, 120, 40)
        };
        return Color::from_rgb(r, g, b);
    }
    let order = [
        "rigid/drift",
        "short period",
        "bending 1",
        "bending 2",
        "bending 3",
        "slosh 1",
        "slosh 2",
        "filter",
        "actuator",
    ];
    let i = order
        .iter()
        .position(|o| label.starts_with(o))
        .unwrap_or_else(|| {
            if label.contains("phase margin") {
                0
            } else if label.contains("upper") {
                1
            } else {
                7
            }
        });
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    Color::from_rgb(r, g, b)
}

/// Below this frequency (Hz) the eigenvalues carry short tags ([`short_tag`]): the short
/// period, the slosh masses and mode 1 sit within a few pixels of each other in the s-plane.
const LOW_FREQUENCY_HZ: f64 = 3.5;

/// The short tag of a freedom: "sp", "b1", "s2".
fn short_tag(f: Freedom) -> String {
    match f {
        Freedom::ShortPeriod => "sp".into(),
        Freedom::Bending(i) => format!("b{}", i + 1),
        Freedom::Slosh(k) => format!("s{}", k + 1),
        other => other.label(),
    }
}

/// Logs the closed-loop eigenvalues of the analysed time `a`, labelled by their freedom,
/// frequency and damping, in `color`.
fn log_current_eigenvalues(
    rec: &RecordingStream,
    a: &TimeAnalysis,
    color: Color,
) -> Result<(), RecordError> {
    // the bending, slosh and short-period modes labelled; the filter, actuator and drift
    // points unlabelled (their labels, far left and on the real axis, covered the others)
    let (p, l): (Vec<[f32; 2]>, Vec<String>) = a
        .closed_loop_modes
        .iter()
        .map(|m| {
            let labelled = matches!(
                m.freedom,
                Freedom::Bending(_) | Freedom::Slosh(_) | Freedom::ShortPeriod
            );
            (
                [m.real_per_s as f32, -(m.damped_frequency_hz as f32)],
                if !labelled {
                    String::new()
                } else if m.frequency_hz > LOW_FREQUENCY_HZ {
                    format!(
                        "{} {:.2} Hz z={:.3}",
                        m.freedom.label(),
                        m.frequency_hz,
                        m.damping_ratio
                    )
                } else {
                    // the crowded corner: a short tag (the zoomed view and the damping and
                    // frequency plots give the figures)
                    short_tag(m.freedom)
                },
            )
        })
        .unzip();
    rec.log(
        paths::CURRENT,
        &Points2D::new(p)
            .with_labels(l)
            .with_colors([color])
            .with_radii([Radius::new_ui_points(5.0)]),
    )?;
    Ok(())
}

/// Logs the margins of one plane's loop at an analysed time under `root`: the rigid and
/// flexible loops' phase and gain margins (those that exist) and each mode's stabilization
/// margin (where finite).
fn log_margins(
    rec: &RecordingStream,
    (rl, fl, modes): (&Margins, &Margins, &[ModeStabilization]),
    root: &str,
    styles: &mut SeriesStyles,
) -> Result<(), RecordError> {
    for (name, v) in [
        ("rigid loop phase margin (deg)", rl.phase_margin_deg),
        ("rigid loop upper gain margin (dB)", rl.upper_gain_margin_db),
        ("rigid loop lower gain margin (dB)", rl.lower_gain_margin_db),
        (
            "flexible loop phase margin (deg)",
            fl.phase_margin_deg.map(f64::abs),
        ),
        (
            "flexible loop upper gain margin (dB)",
            fl.upper_gain_margin_db,
        ),
        (
            "flexible loop lower gain margin (dB)",
            fl.lower_gain_margin_db,
        ),
    ] {
        if let Some(v) = v {
            let path = label_path(root, name);
            styles.log(rec, &path, name, color_of(name), v)?;
        }
    }
    for m in modes {
        let (name, v) = match m.stabilization {
            Stabilization::Gain { attenuation_db } => (
                format!("{} attenuation (dB)", m.freedom.label()),
                attenuation_db,
            ),
            Stabilization::Phase { phase_margin_deg }
            | Stabilization::Insufficient {
                phase_margin_deg, ..
            } => (
                format!("{} phase from -180 within 6 dB (deg)", m.freedom.label()),
                phase_margin_deg,
            ),
        };
        if v.is_finite() {
            let path = label_path(root, &name);
            styles.log(rec, &path, &name, color_of(&name), v)?;
        }
    }
    Ok(())
}

/// Logs the damping ratio and frequency of each labelled closed-loop mode of the analysed
/// time `a` (the first mode of each label).
fn log_mode_series(
    rec: &RecordingStream,
    a: &TimeAnalysis,
    styles: &mut SeriesStyles,
) -> Result<(), RecordError> {
    let mut seen = std::collections::BTreeSet::new();
    for m in &a.closed_loop_modes {
        let label = m.freedom.label();
        if !seen.insert(label.clone()) {
            continue;
        }
        let c = color_of(&label);
        let pd = label_path(paths::DAMPING, &label);
        styles.log(rec, &pd, &label, c, m.damping_ratio)?;
        let pf = label_path(paths::FREQUENCY, &label);
        styles.log(rec, &pf, &label, c, m.frequency_hz)?;
    }
    Ok(())
}

/// The points of a Bode curve: x of each frequency `f`, up `-y k` (the view's y axis
/// points down), the points whose `y` is not finite left out, the rest held within the
/// frame `span` (a curve beyond it runs along its edge).
fn bode_curve(f: &[f64], y: &[f64], k: f32, span: (f32, f32)) -> Vec<[f32; 2]> {
    f.iter()
        .zip(y)
        .filter(|(_, v)| v.is_finite())
        .map(|(f, v)| [log_x(*f), (-(*v as f32) * k).clamp(span.0, span.1)])
        .collect()
}

/// Logs the Bode curves of the analysed time `a`: the loop's magnitude and phase (flexible
/// and rigid) and the wind to bending moment against frequency and wavelength.
fn log_bode_curves(rec: &RecordingStream, a: &TimeAnalysis) -> Result<(), RecordError> {
    let strips = |curves: Vec<Vec<[f32; 2]>>, colors: &[Color]| {
        LineStrips2D::new(curves)
            .with_colors(colors.to_vec())
            .with_radii([Radius::new_ui_points(1.5)])
    };
    let both = [flex_color(), rigid_color()];
    let (fb, rb) = (&a.loop_bode, &a.rigid_loop_bode);
    rec.log(
        paths::LOOP_MAGNITUDE.to_string() + "/curves",
        &strips(
            vec![
                bode_curve(&fb.frequency_hz, &fb.magnitude_db, 1.0, MAGNITUDE_SPAN),
                bode_curve(&rb.frequency_hz, &rb.magnitude_db, 1.0, MAGNITUDE_SPAN),
            ],
            &both,
        ),
    )?;
    rec.log(
        paths::LOOP_PHASE.to_string() + "/curves",
        &strips(
            vec![
                bode_curve(&fb.frequency_hz, &fb.phase_deg, PHASE_SCALE, PHASE_SPAN),
                bode_curve(&rb.frequency_hz, &rb.phase_deg, PHASE_SCALE, PHASE_SPAN),
            ],
            &both,
        ),
    )?;
    let w = &a.wind_to_moment;
    let db: Vec<f64> = w
        .magnitude_n_m_per_m_s
        .iter()
        .map(|m| 20.0 * m.max(1e-30).log10())
        .collect();
    rec.log(
        paths::WIND_MOMENT.to_string() + "/curve",
        &strips(
            vec![bode_curve(&w.frequency_hz, &db, 1.0, MOMENT_SPAN)],
            &[flex_color()],
        ),
    )?;
    rec.log(
        paths::WIND_MOMENT_WAVELENGTH.to_string() + "/curve",
        &strips(
            vec![bode_curve(&w.wavelength_m, &db, 1.0, MOMENT_SPAN)],
            &[flex_color()],
        ),
    )?;
    Ok(())
}

/// Sends [`stability_blueprint`] to `rec`, active at once, with two view properties the
/// Rust view builders do not expose (as [`super::send_blueprint`] does for the flight):
/// every time-series view shows all the analysed times (not the viewer's default window
/// around the cursor) with its legend at the top left.
pub fn send_stability_blueprint(
    rec: &RecordingStream,
    r: &StabilityReport,
) -> Result<(), RecordError> {
    let focus = stability_focus(r);
    use rerun::datatypes::{Range1D, Range2D};
    use rerun::external::re_sdk_types::blueprint::archetypes::VisualBounds2D;
    super::layout::send_with_view_properties(
        rec,
        stability_blueprint(r),
        &super::layout::ViewTimes {
            legends: false,
            pinned: vec![(pinned_magnitude_title(&focus), focus.time_s)],
            ..Default::default()
        },
        |props, path, class, origin, _title| {
            if class == "2D" && origin.is_empty() {
                // the zoomed s-plane: Re -3.5 to 0.5 1/s, Im / 2 pi 0 to 3.5 Hz (logged
                // downward: y = -Im / 2 pi)
                props.log(
                    format!("{path}/VisualBounds2D"),
                    &VisualBounds2D::new(Range2D {
                        x_range: Range1D([-3.5, 0.5]),
                        y_range: Range1D([-3.6, 0.25]),
                    }),
                )?;
            }
            Ok(())
        },
    )
}

/// Writes `r` to the file `path` as a Rerun recording with its blueprint, atomically (a
/// temporary sibling renamed when complete; removed on failure).
pub fn save_stability_recording(path: &Path, r: &StabilityReport) -> Result<(), RecordError> {
    let name = format!(
        "stability of {} through {}",
        r.vehicle,
        r.profile.as_deref().unwrap_or("calm air")
    );
    let dest = super::Destinations {
        save: Some(path.to_path_buf()),
        ..super::Destinations::default()
    };
    let r = r.clone();
    super::write_stream(&dest, &name, move |rec| {
        send_stability_blueprint(rec, &r)?;
        record_stability(rec, &r)
    })
}
