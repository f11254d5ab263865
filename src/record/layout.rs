//! The default layout of the recording (the blueprint) and how it is sent.

use super::focus::{flight_focus, Focus};
use super::{paths, RecordError, RecordOptions, APPLICATION_ID, TIMELINE};
use crate::flight::Trajectory;
use crate::study::Study;
use crate::vehicle::Vehicle;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Spatial3DView, Tabs,
    TextDocumentView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder};

/// Flown in both planes: the title of the vehicle view at the time cursor that looks
/// square-on at the yaw plane (along the pitch plane, from -y: z, the yaw-normal axis, to
/// the left, as y is in the pitch plane's view).
pub fn yaw_plane_vehicle_title(options: &RecordOptions) -> String {
    format!(
        "vehicle at the time cursor, yaw plane (deflection x{})",
        options.deflection_scale
    )
}

/// The title of the vehicle view pinned at `focus` (shown at that instant whatever the
/// time cursor).
pub fn pinned_vehicle_title(focus: &Focus) -> String {
    format!("vehicle at {}", focus.what)
}

/// The default layout: the vehicle in body axes at the time cursor and, beside it, at the
/// event the recording opens on ([`flight_focus`]: the strongest shear-layer response, or
/// the peak bending moment), the bending moment along the body and the environment, then
/// the key time series, one plot per group: loads (the bending moment at the load station,
/// flexible and rigid), control (gimbal angle and command), bending modes, slosh, and tabs
/// with the dynamic increment, the angles of attack, q alpha, wind, attitude, altitude,
/// Mach and dynamic pressure; the events log beside the environment. The time panel opens
/// with the event's stretch of flight selected.
///
/// Flown in both planes, the plots add the yaw plane's lines (the yaw moment and the
/// resultant at the load station, the gimbal's yaw angle and command, the sideslip and the
/// total angle of attack of both planes, the crosswind) and tabs of their own (the
/// resultant's direction, the yaw attitude, the yaw plane's modes and slosh, the
/// crossrange); the titles name the yaw plane's colours. The vehicle at the time cursor is
/// then shown twice side by side, square-on to each plane ([`yaw_plane_vehicle_title`]),
/// and at the event obliquely ([`send_blueprint`]).
pub fn blueprint(study: &Study, options: &RecordOptions) -> Blueprint {
    let flight = &study.flight;
    let two_plane = super::series::is_two_plane(flight);
    let focus = flight_focus(study);
    let vehicle = Spatial3DView::new(if two_plane {
        format!(
            "vehicle at the time cursor, pitch plane (deflection x{})",
            options.deflection_scale
        )
    } else {
        format!(
            "vehicle at the time cursor (deflection x{})",
            options.deflection_scale
        )
    })
    .with_origin(paths::VEHICLE);
    let vehicle: rerun::blueprint::ContainerLike = if two_plane {
        Horizontal::new([
            vehicle.into(),
            Spatial3DView::new(yaw_plane_vehicle_title(options))
                .with_origin(paths::VEHICLE)
                .into(),
        ])
        .into()
    } else {
        vehicle.into()
    };
    let pinned = Spatial3DView::new(pinned_vehicle_title(&focus)).with_origin(paths::VEHICLE);
    let along = Spatial2DView::new(if two_plane {
        "bending moment along the body: pitch orange, yaw purple, resultant magenta, its envelope mauve"
    } else {
        "bending moment along the body"
    })
    .with_origin(paths::LOADS_ALONG_BODY);
    let world = Spatial3DView::new("trajectory and wind profile").with_origin(paths::WORLD);
    let about = TextDocumentView::new("about").with_origin(paths::ABOUT);
    let events = TextLogView::new("shear layers and warnings").with_origin(paths::EVENTS);
    let ts = |name: &str, origin: &str| TimeSeriesView::new(name).with_origin(origin);
    // the plots have no legends (a legend covers a small plot's data): each title names
    // its lines by colour; hovering a line names it too
    let mut tabs: Vec<rerun::blueprint::ContainerLike> = vec![
            ts(
                if two_plane {
                    "dynamic increment M_flex - M_static-elastic (N m): pitch red, envelope grey, slosh part purple; yaw plane's cyan"
                } else {
                    "dynamic increment M_flex - M_static-elastic (N m): red, envelope grey, slosh part purple"
                },
                paths::DYNAMIC_INCREMENT,
            )
            .into(),
            ts("slosh (mm): xi1 orange, xi2 green", paths::SLOSH_PLOTS).into(),
            ts(
                if two_plane {
                    "gimbal angles (deg): pitch delta orange, its command grey; yaw delta_y purple, its command lilac"
                } else {
                    "gimbal angle (deg): delta orange, command beta_c grey"
                },
                paths::GIMBAL,
            )
            .into(),
            ts(
                if two_plane {
                    "angles of attack (deg): rigid blue, wind orange, total grey; sideslip beta purple, alpha_T of both planes brown"
                } else {
                    "angles of attack (deg): rigid blue, wind orange, total grey"
                },
                paths::ANGLES_OF_ATTACK,
            )
            .into(),
            ts("q alpha (Pa deg)", paths::Q_ALPHA).into(),
            ts(
                if two_plane {
                    "wind at the vehicle (m/s): tailwind W cyan, crosswind W_c purple"
                } else {
                    "wind at the vehicle (m/s)"
                },
                paths::WIND_AT_VEHICLE,
            )
            .into(),
            ts(
                "attitude (deg): theta blue, command grey",
                paths::ATTITUDE,
            )
            .into(),
            ts("altitude (m)", paths::ALTITUDE).into(),
            ts("Mach", paths::MACH).into(),
            ts("dynamic pressure (Pa)", paths::DYNAMIC_PRESSURE).into(),
    ];
    if study.summary.structural_margins.is_some() {
        tabs.insert(
            5,
            ts(
                "smallest margin of safety (any indicator and station)",
                paths::MINIMUM_MARGIN,
            )
            .into(),
        );
    }
    if two_plane {
        // after the slosh tab: the yaw plane's own plots
        let yaw_tabs: [rerun::blueprint::ContainerLike; 4] = [
            ts(
                "direction of the resultant moment at the load station, atan2(M_yaw, M_pitch) (deg)",
                paths::RESULTANT_DIRECTION,
            )
            .into(),
            ts("yaw attitude psi (deg)", paths::YAW_ATTITUDE).into(),
            ts("yaw slosh (mm): eta1 orange, eta2 green", paths::YAW_SLOSH_PLOTS).into(),
            ts("crossrange Y (m)", paths::CROSSRANGE).into(),
        ];
        for (i, t) in yaw_tabs.into_iter().enumerate() {
            tabs.insert(2 + i, t);
        }
    }
    let pitch_modes = ts(
        "bending modes (mm at the nose): q1 blue, q2 orange, q3 green",
        paths::MODES,
    );
    // flown in both planes, the yaw plane's modes beside the pitch plane's
    let modes: rerun::blueprint::ContainerLike = if two_plane {
        Horizontal::new([
            pitch_modes.into(),
            ts(
                "yaw bending modes (mm at the nose): r1 blue, r2 orange, r3 green",
                paths::YAW_MODES,
            )
            .into(),
        ])
        .into()
    } else {
        pitch_modes.into()
    };
    let plots = Vertical::new([
        ts(
            &format!(
                "bending moment at {:.1} m (N m): flexible red, rigid blue, static-elastic green, mode-displacement pink{}",
                flight.load_station_m,
                if two_plane { "; yaw purple, resultant |M| magenta" } else { "" }
            ),
            paths::BENDING_MOMENT,
        )
        .into(),
        modes,
        Tabs::new(tabs)
        .into(),
    ])
    .with_row_shares([0.4, 0.3, 0.3]);
    let mut middle = vec![along.into()];
    let mut shares = vec![0.5];
    let factor_of_safety = (study.summary.structural_margins.as_ref()).map(|m| m.factor_of_safety);
    if let Some(a) = factor_of_safety {
        middle.push(
            Spatial2DView::new(format!("margin of safety (FS {}): green >= 0, red < 0", a))
                .with_origin(paths::MARGINS_ALONG_BODY)
                .into(),
        );
        shares = vec![0.35, 0.3];
    }
    middle.push(Tabs::new([events.into(), world.into(), about.into()]).into());
    shares.push(1.0 - shares.iter().sum::<f32>());
    let left = Horizontal::new([
        Vertical::new([pinned.into(), vehicle]).into(),
        Vertical::new(middle).with_row_shares(shares).into(),
    ])
    .with_column_shares([0.5, 0.5]);
    let ns = |t: f64| rerun::time::TimeInt::new_temporal((1e9 * t.max(0.0)).round() as i64);
    Blueprint::new(Horizontal::new([left.into(), plots.into()]).with_column_shares([0.55, 0.45]))
        .with_auto_views(false)
        .with_time_panel(
            TimePanel::new()
                .with_timeline(TIMELINE)
                .with_state(rerun::blueprint::components::PanelState::Collapsed)
                .with_time_selection(
                    ns(focus.window_s.0)..=ns(focus.window_s.1.max(focus.window_s.0)),
                ),
        )
        .with_blueprint_panel(
            BlueprintPanel::new().with_state(rerun::blueprint::components::PanelState::Collapsed),
        )
        .with_selection_panel(
            SelectionPanel::new().with_state(rerun::blueprint::components::PanelState::Collapsed),
        )
}

/// Sends the default layout ([`blueprint`]) to `rec`, active at once.
///
/// The layout is built with the SDK's blueprint API. View properties that the Rust SDK's
/// view builders do not expose (the Python SDK's `axis_x`, `plot_legend`, `time_ranges` and
/// `eye_controls`) are then added to its messages, as the blueprint archetypes the viewer
/// reads at `view/<id>/<Archetype>`: every time-series view shows the event's stretch with
/// [`super::focus::PLOT_MARGIN_S`] on each side (double-click a plot for the whole flight),
/// its legend at the bottom right; the pinned vehicle view's visible time range is the
/// event's instant; the 3-D views look at their scenes square-on (the vehicle from the
/// side, nose up; the trajectory across the pitch plane, downrange to the right). Flown in
/// both planes, the vehicle at the event and the trajectory are seen obliquely, so that the
/// yaw plane's deflection and the crossrange show, and the yaw plane's view of the vehicle
/// square-on to the yaw plane.
pub fn send_blueprint(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    study: &Study,
    options: &RecordOptions,
) -> Result<(), RecordError> {
    let focus = flight_focus(study);
    let end = last_time(&study.flight);
    let times = ViewTimes {
        plot_range_s: Some(focus.plot_range_s(end)),
        pinned: vec![(pinned_vehicle_title(&focus), focus.time_s)],
        legends: false,
    };
    let cameras = if super::series::is_two_plane(&study.flight) {
        Cameras {
            oblique: vec![pinned_vehicle_title(&focus)],
            yaw_plane: vec![yaw_plane_vehicle_title(options)],
            oblique_world: true,
        }
    } else {
        Cameras::default()
    };
    send_layout_with(
        rec,
        blueprint(study, options),
        (vehicle, &study.flight),
        &times,
        &cameras,
    )
}

/// How a layout's 3-D views look at their scenes: square-on (the vehicle from the side,
/// square-on to its pitch plane; the trajectory across the pitch plane), but for the views
/// named here.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
struct Cameras {
    /// Vehicle views, by title, seen obliquely ([`OBLIQUE_VEHICLE_EYE`]), so that the
    /// deflections of both planes show.
    oblique: Vec<String>,
    /// Vehicle views, by title, seen square-on to the yaw plane: from -y, z to the left.
    yaw_plane: Vec<String>,
    /// The world view seen obliquely ([`OBLIQUE_WORLD_EYE`]), so that the crossrange and
    /// the crosswind show.
    oblique_world: bool,
}

/// The oblique vehicle camera's offset from its target, in vehicle lengths along the body
/// axes (x to the nose, y left, z toward the viewer of the side view): beside the body,
/// turned 40 degrees about its axis toward -y and raised toward the nose.
const OBLIQUE_VEHICLE_EYE: [f32; 3] = [0.3, -1.2, 1.2];

/// The oblique world camera's offset from its target, in heights of the flight along X, Y
/// and Z: uprange of the pad, to the right of the flight azimuth and above.
const OBLIQUE_WORLD_EYE: [f32; 3] = [-0.9, -1.3, 0.5];

/// The time of the last sample of `t` (s; 0 for none).
fn last_time(t: &Trajectory) -> f64 {
    t.samples.last().map_or(0.0, |s| s.time_s)
}

/// The time properties of a layout's views.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ViewTimes {
    /// The time-series views' time axis range (s); `None`: the whole timeline.
    pub plot_range_s: Option<(f64, f64)>,
    /// Views, by title, that show one instant (s) of the timeline whatever the time cursor
    /// (their visible time range is that instant: pick a drawn sample's time).
    pub pinned: Vec<(String, f64)>,
    /// Show the time-series views' legends (top left); without, the titles name the lines.
    pub legends: bool,
}

/// Sends the layout `bp` to `rec`, active at once, with the view properties that
/// [`send_blueprint`] describes: the time axes, pinned views and legends of `times`, the
/// events log's time and text columns only, and square-on cameras for every vehicle view (a 3-D view whose origin is
/// `vehicle` or ends in `/vehicle`, sized by `vehicle`) and the world view.
pub fn send_layout(
    rec: &RecordingStream,
    bp: Blueprint,
    vehicle: &Vehicle,
    flight: &Trajectory,
    times: &ViewTimes,
) -> Result<(), RecordError> {
    send_layout_with(rec, bp, (vehicle, flight), times, &Cameras::default())
}

/// [`send_layout`] with the 3-D views' `cameras`.
fn send_layout_with(
    rec: &RecordingStream,
    bp: Blueprint,
    (vehicle, flight): (&Vehicle, &Trajectory),
    times: &ViewTimes,
    cameras: &Cameras,
) -> Result<(), RecordError> {
    use rerun::blueprint::components::Eye3DKind;
    use rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D;
    let (len, r) = (vehicle.length_m as f32, 0.5 * vehicle.diameter_m as f32);
    let (xmax, zmax) = flight.samples.iter().fold((1.0f32, 1.0f32), |(x, z), s| {
        (x.max(s.downrange_m as f32), z.max(s.altitude_m as f32))
    });
    send_with_view_properties(rec, bp, times, |props, path, class, origin, title| {
        let named = |titles: &[String]| titles.iter().any(|t| t == title);
        match class {
            "3D" if origin == paths::VEHICLE || origin.ends_with("/vehicle") => {
                // body axes: x up, y left, z toward the viewer
                let (centre, position) = if named(&cameras.oblique) {
                    let c = [0.47 * len, -r, 0.0];
                    let e = OBLIQUE_VEHICLE_EYE;
                    (c, [c[0] + e[0] * len, c[1] + e[1] * len, e[2] * len])
                } else if named(&cameras.yaw_plane) {
                    let c = [0.47 * len, 0.0, 0.0];
                    (c, [c[0], -1.7 * len, 0.0])
                } else {
                    let c = [0.47 * len, -r, 0.0];
                    (c, [c[0], c[1], 1.7 * len])
                };
                props.log(
                    format!("{path}/EyeControls3D"),
                    &EyeControls3D::new()
                        .with_kind(Eye3DKind::Orbital)
                        .with_look_target(centre)
                        .with_position(position)
                        .with_eye_up([1.0, 0.0, 0.0]),
                )?;
            }
            "3D" if origin == paths::WORLD => {
                let centre = [0.3 * xmax, 0.0, 0.5 * zmax];
                let position = if cameras.oblique_world {
                    let e = OBLIQUE_WORLD_EYE;
                    [
                        centre[0] + e[0] * zmax,
                        e[1] * zmax,
                        centre[2] + e[2] * zmax,
                    ]
                } else {
                    [centre[0], -1.6 * zmax, centre[2]]
                };
                props.log(
                    format!("{path}/EyeControls3D"),
                    &EyeControls3D::new()
                        .with_kind(Eye3DKind::Orbital)
                        .with_look_target(centre)
                        .with_position(position)
                        .with_eye_up([0.0, 0.0, 1.0]),
                )?;
            }
            _ => {}
        }
        Ok(())
    })
}

/// Sends `bp` to `rec`, active at once, with view properties the Rust SDK's view builders
/// do not expose, logged as the blueprint archetypes the viewer reads at
/// `view/<id>/<Archetype>`: every time-series view shows the range of `times` (or its whole
/// range) with its legend top left or none, the views `times` pins show their instant, a
/// text log shows its time and text columns (not the entity path and level),
/// and `more(props, view path, view class, view origin, view title)` logs whatever else a view needs
/// (cameras). Used by [`send_layout`] and the stability recording.
pub(super) fn send_with_view_properties(
    rec: &RecordingStream,
    bp: Blueprint,
    times: &ViewTimes,
    more: impl Fn(&RecordingStream, &str, &str, &str, &str) -> Result<(), RecordError>,
) -> Result<(), RecordError> {
    use rerun::blueprint::components::Corner2D;
    use rerun::blueprint::BlueprintActivation;
    use rerun::datatypes::{TimeInt, TimeRange, TimeRangeBoundary, VisibleTimeRange};
    use rerun::external::re_sdk_types::blueprint::archetypes::{
        PlotLegend, TimeAxis, ViewBlueprint, VisibleTimeRanges,
    };
    let at = |t: f64| TimeRangeBoundary::Absolute(TimeInt((1e9 * t.max(0.0)).round() as i64));
    use rerun::log::{Chunk, LogMsg};
    let (mem, storage) = RecordingStreamBuilder::new(APPLICATION_ID).memory()?;
    bp.send(&mem, BlueprintActivation::default())?;
    let msgs = storage.take();
    drop(mem);
    let mut store = None;
    // (view path, class, origin, title)
    let mut views: Vec<(String, String, String, String)> = Vec::new();
    let class = ViewBlueprint::descriptor_class_identifier().component;
    let origin = ViewBlueprint::descriptor_space_origin().component;
    let title = ViewBlueprint::descriptor_display_name().component;
    for m in &msgs {
        if let LogMsg::ArrowMsg(id, arrow) = m {
            if !id.is_blueprint() {
                continue;
            }
            store = Some(id.clone());
            let chunk = Chunk::from_arrow_msg(arrow).map_err(|e| {
                RecordError::Options(format!("the SDK's blueprint cannot be read back: {e}"))
            })?;
            let first = |c| {
                chunk
                    .iter_slices::<String>(c)
                    .flat_map(|v| v.into_iter().map(|x| x.to_string()))
                    .next()
            };
            if let Some(cl) = first(class) {
                let o = first(origin).unwrap_or_default();
                let name = first(title).unwrap_or_default();
                views.push((chunk.entity_path().to_string(), cl, o, name));
            }
        }
    }
    let Some(store) = store else {
        return Err(RecordError::Options(
            "the SDK made an empty blueprint".into(),
        ));
    };
    let (props, props_storage) = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(store.recording_id().clone())
        .blueprint()
        .memory()?;
    props.set_time_sequence("blueprint", 0);
    let range = match times.plot_range_s {
        Some((a, b)) => TimeRange {
            start: at(a),
            end: at(b),
        },
        None => TimeRange {
            start: TimeRangeBoundary::Infinite,
            end: TimeRangeBoundary::Infinite,
        },
    };
    for (path, class, origin, name) in &views {
        let path = path.trim_start_matches('/');
        let origin = origin.trim_start_matches('/');
        if class == "TimeSeries" {
            props.log(
                format!("{path}/TimeAxis"),
                &TimeAxis::new().with_view_range(range),
            )?;
            props.log(
                format!("{path}/PlotLegend"),
                &PlotLegend::new()
                    .with_corner(Corner2D::LeftTop)
                    .with_visible(times.legends),
            )?;
        }
        if class == "TextLog" {
            use rerun::external::re_sdk_types::blueprint::archetypes::TextLogColumns;
            use rerun::external::re_sdk_types::blueprint::datatypes::{
                TextLogColumn, TextLogColumnKind,
            };
            let column = |kind, visible: bool| TextLogColumn {
                visible: visible.into(),
                kind,
            };
            props.log(
                format!("{path}/TextLogColumns"),
                &TextLogColumns::new().with_text_log_columns([
                    column(TextLogColumnKind::EntityPath, false),
                    column(TextLogColumnKind::LogLevel, false),
                    column(TextLogColumnKind::Body, true),
                ]),
            )?;
        }
        if let Some((_, t)) = times.pinned.iter().find(|(n, _)| n == name) {
            props.log(
                format!("{path}/VisibleTimeRanges"),
                &VisibleTimeRanges::new([VisibleTimeRange {
                    timeline: TIMELINE.into(),
                    range: TimeRange {
                        start: at(*t),
                        end: at(*t),
                    },
                }]),
            )?;
        }
        more(&props, path, class, origin, name)?;
    }
    let extra = props_storage.take();
    drop(props);
    send_with_properties(rec, msgs, extra)
}

/// Sends to `rec` the blueprint messages `msgs` that the SDK made (its activation
/// command among them) with the view properties `extra` logged beside them into the same
/// blueprint store: the last step of [`send_with_view_properties`].
fn send_with_properties(
    rec: &RecordingStream,
    msgs: Vec<rerun::log::LogMsg>,
    extra: Vec<rerun::log::LogMsg>,
) -> Result<(), RecordError> {
    use rerun::log::LogMsg;
    let mut out = Vec::with_capacity(msgs.len() + extra.len());
    let mut activation = None;
    for m in msgs {
        match m {
            LogMsg::BlueprintActivationCommand(cmd) => activation = Some(cmd),
            m if m.store_id().is_blueprint() => out.push(m),
            _ => {}
        }
    }
    out.extend(
        extra
            .into_iter()
            .filter(|m| matches!(m, LogMsg::ArrowMsg(id, _) if id.is_blueprint())),
    );
    let activation = activation
        .ok_or_else(|| RecordError::Options("the SDK's blueprint has no activation".into()))?;
    rec.send_blueprint(out, activation);
    Ok(())
}
