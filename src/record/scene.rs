//! The scenes: the vehicle in body axes, the environment, the bending moment along the
//! body, and the explanatory text.

use super::geometry::{
    centreline_pieces, interpolate_edges, lerp_snap, moment_color, moment_text, nice_step, outline,
    outline_stations, EdgeShapes,
};
use super::series::{send_rows, send_rows_of, Rows};
use super::{paths, RecordError, RecordOptions, TIMELINE};
use crate::flight::Trajectory;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;
use rerun::{
    Arrows3D, Color, LineStrips2D, LineStrips3D, Points2D, Points3D, Radius, RecordingStream,
    TextDocument, ViewCoordinates,
};

pub(super) fn log_about(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
    o: &RecordOptions,
) -> Result<(), RecordError> {
    let last = flight.samples.last().expect("checked");
    let text = format!(
        "# {vehicle} through {profile}\n\n\
         Flight of {t:.1} s ({n} samples), ended at {stop}. Timeline `{TIMELINE}` (s).\n\n\
         **Vehicle view** (body axes; origin at the gimbal, the nose up, y to the left; metres): \
         the centreline is coloured by the local bending moment (blue negative, red positive, \
         full colour at the flight's peak |M|), the lateral deflection and the slosh \
         displacements are magnified **x{a}**, the gimbal angle **x{g}**. The thrust arrow ends \
         at the gimbal. From the nose, the direction of the velocity relative to the air \
         (alpha true); beside the body at the CG, the wind at the vehicle ({vs} m per m/s).\n\n\
         **Bending moment along the body**: station up, moment across; orange the flexible \
         vehicle now, {rigid}grey the envelope of the flight; the line marks the load station \
         ({station:.1} m).\n\n\
         **Trajectory and wind**: X downrange, Z up (m); the in-plane wind profile as flown \
         beside the pad, the vehicle's altitude marked on it, the profile's significant \
         shear layers in yellow.\n\n\
         **Shear layers and warnings** (text log): one entry per layer crossing (its \
         response) and per warning, at its time; the crossings are also black diamonds on \
         the bending-moment and mode plots.\n\n\
         **Plots**: the bending moment at the load station, the bending modes (q_i, mm at \
         the nose), and tabs with the rest; each title names its lines by colour. They open \
         on the event of the top-left vehicle view (the strongest shear-layer response, or \
         the peak moment): double-click a plot for the whole flight.\n\n\
         **Two vehicle views**: the top one shows the vehicle at that event whatever the \
         time cursor; the one below follows the cursor. The vehicle is drawn at \
         {rate:.0} Hz, the plots have every sample.",
        vehicle = vehicle.name,
        profile = flight.profile.as_deref().unwrap_or("calm air"),
        t = last.time_s,
        n = flight.samples.len(),
        stop = flight.stop,
        a = o.deflection_scale,
        g = o.gimbal_angle_scale,
        vs = o.wind_arrow_s,
        rigid = if rigid.is_some() {
            "blue the rigid vehicle now, "
        } else {
            ""
        },
        station = flight.load_station_m,
        rate = flight.options.sample_rate_hz
            / super::focus::geometry_stride(flight.options.sample_rate_hz) as f64,
    );
    rec.log_static(paths::ABOUT, &TextDocument::from_markdown(text))?;
    Ok(())
}

/// Logs the vehicle view: the static outline and marked stations, then at every drawn
/// sample (`drawn`: the samples of `flight` at the geometry rate,
/// [`super::focus::GEOMETRY_RATE_HZ`]) the deformed centreline (coloured by the local
/// bending moment), the outline, the slosh masses and the thrust, air-velocity and wind
/// arrows, each entity's chunk at `first_s` (the instant the recording opens on) sent
/// before its others. The colour and arrow scales are the whole flight's.
pub(super) fn log_vehicle(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    shapes: &EdgeShapes,
    (flight, drawn): (&Trajectory, &Trajectory),
    o: &RecordOptions,
    first_s: f64,
) -> Result<(), RecordError> {
    rec.log_static(paths::VEHICLE, &ViewCoordinates::ULB())?;
    let ost = outline_stations(vehicle);
    let os: Vec<f64> = ost.iter().map(|x| x.0).collect();
    log_vehicle_statics(rec, vehicle, flight, &os)?;
    let scales = FrameScales::of(vehicle, flight);
    let mut frames = VehicleFrames::with_capacity(vehicle, drawn);
    for s in &drawn.samples {
        frames.push(vehicle, shapes, drawn, o, &scales, (&ost, &os), s);
    }
    // the chunk at `first_s` of every entity first, then the others
    let first = super::focus::nearest_sample(&drawn.samples, first_s);
    for rows in [Rows::Only(first), Rows::AllBut(first)] {
        log_body_frames(rec, vehicle, drawn, &frames, rows)?;
        log_arrow_frames(rec, drawn, &frames, o, rows)?;
    }
    Ok(())
}

/// Logs the static part of the vehicle view: the undeformed outline at the outline
/// stations `os` and the marked stations (load station, gyros).
fn log_vehicle_statics(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    os: &[f64],
) -> Result<(), RecordError> {
    rec.log_static(
        paths::OUTLINE_UNDEFORMED,
        &LineStrips3D::new([outline(vehicle, os, &vec![0.0; os.len()])])
            .with_colors([Color::from_rgb(90, 90, 90)])
            .with_radii([Radius::new_ui_points(0.75)]),
    )?;
    let c = &vehicle.control;
    let r = 0.5 * vehicle.diameter_m;
    let mut marks = vec![(
        flight.load_station_m,
        format!("load station {:.1} m", flight.load_station_m),
    )];
    if (c.attitude_sensor_station_m - c.rate_sensor_station_m).abs() < 1e-9 {
        marks.push((
            c.attitude_sensor_station_m,
            format!("gyros {:.1} m", c.attitude_sensor_station_m),
        ));
    } else {
        marks.push((c.attitude_sensor_station_m, "attitude gyro".into()));
        marks.push((c.rate_sensor_station_m, "rate gyro".into()));
    }
    rec.log_static(
        paths::STATIONS,
        &Points3D::new(
            marks
                .iter()
                .map(|(s, _)| [*s as f32, -(1.6 * r) as f32, 0.0]),
        )
        .with_labels(marks.iter().map(|(_, l)| l.as_str()))
        .with_colors([Color::from_rgb(160, 160, 160)])
        .with_radii([Radius::new_ui_points(3.0)]),
    )?;
    Ok(())
}

/// The flight's extremes that scale the vehicle view: the peak |bending moment| (full
/// colour), the peak thrust (the longest arrow), the heaviest slosh mass (the largest
/// sphere) and that sphere's radius.
struct FrameScales {
    /// The peak |M| over the flight and the body (N m).
    peak_moment_n_m: f64,
    /// The peak thrust (N).
    peak_thrust_n: f64,
    /// The heaviest slosh mass (kg).
    peak_slosh_mass_kg: f64,
    /// The radius of the heaviest slosh mass's sphere (m).
    slosh_radius_m: f64,
}

impl FrameScales {
    /// The scales of `flight` of `vehicle`.
    fn of(vehicle: &Vehicle, flight: &Trajectory) -> FrameScales {
        let samples = &flight.samples;
        let peak_moment_n_m = samples
            .iter()
            .flat_map(|s| s.bending_moment_distribution_n_m.iter())
            .fold(0.0f64, |m, x| m.max(x.abs()))
            .max(1e-9);
        let peak_thrust_n = samples
            .iter()
            .fold(0.0f64, |m, s| m.max(s.thrust_n))
            .max(1e-9);
        let peak_slosh_mass_kg = samples
            .iter()
            .flat_map(|s| s.slosh_mass_kg[..flight.slosh].iter())
            .fold(0.0f64, |m, x| m.max(*x))
            .max(1e-9);
        let slosh_radius_m = 0.6 * vehicle.tanks.iter().map(|t| t.radius_m).fold(0.0, f64::max);
        FrameScales {
            peak_moment_n_m,
            peak_thrust_n,
            peak_slosh_mass_kg,
            slosh_radius_m,
        }
    }
}

/// An arrow of the vehicle view at every sample: its origin and its vector.
type ArrowFrames = (Vec<[f32; 3]>, Vec<[f32; 3]>);

/// The vehicle view at every sample, ready to send as columns: the centreline pieces
/// and their colours (one per [`centreline_pieces`] a sample), the outlines, the slosh positions and radii
/// (one per slosh mode a sample), the three arrows and the arrows' labels.
struct VehicleFrames {
    segments: Vec<Vec<[f32; 3]>>,
    seg_colors: Vec<Color>,
    outlines: Vec<Vec<[f32; 3]>>,
    slosh_pos: Vec<[f32; 3]>,
    slosh_radii: Vec<Radius>,
    thrust: ArrowFrames,
    air: ArrowFrames,
    wind: ArrowFrames,
    air_labels: Vec<String>,
    wind_labels: Vec<String>,
}

impl VehicleFrames {
    /// Empty frames with room for every sample of `flight`.
    fn with_capacity(vehicle: &Vehicle, flight: &Trajectory) -> VehicleFrames {
        let n = flight.samples.len();
        let ne = centreline_pieces(vehicle.grid.edges.len()).len();
        let nk = flight.slosh;
        VehicleFrames {
            segments: Vec::with_capacity(n * ne),
            seg_colors: Vec::with_capacity(n * ne),
            outlines: Vec::with_capacity(n),
            slosh_pos: Vec::with_capacity(n * nk),
            slosh_radii: Vec::with_capacity(n * nk),
            thrust: (Vec::with_capacity(n), Vec::with_capacity(n)),
            air: (Vec::with_capacity(n), Vec::with_capacity(n)),
            wind: (Vec::with_capacity(n), Vec::with_capacity(n)),
            air_labels: Vec::with_capacity(n),
            wind_labels: Vec::with_capacity(n),
        }
    }

    /// Adds the sample `s`: the centreline deflected (magnified) by the modes, coloured by
    /// the moment, the outline around it (`outline_at`: the outline stations and their
    /// positions), the slosh masses and the arrows.
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        vehicle: &Vehicle,
        shapes: &EdgeShapes,
        flight: &Trajectory,
        o: &RecordOptions,
        scales: &FrameScales,
        outline_at: (&[(f64, usize, f64)], &[f64]),
        s: &crate::flight::Sample,
    ) {
        let edges = &vehicle.grid.edges;
        let a = o.deflection_scale;
        let t = s.time_s;
        let u = shapes.deflection(vehicle, t, &s.modal_m[..flight.modes]);
        let y: Vec<f64> = u.iter().map(|x| a * x).collect();
        let m = &s.bending_moment_distribution_n_m;
        for piece in centreline_pieces(edges.len()) {
            self.segments.push(
                piece
                    .iter()
                    .map(|&j| [edges[j] as f32, y[j] as f32, 0.0])
                    .collect(),
            );
            let mj = piece
                .iter()
                .map(|&j| m.get(j).copied().unwrap_or(0.0))
                .sum::<f64>()
                / piece.len() as f64;
            self.seg_colors
                .push(moment_color(mj / scales.peak_moment_n_m));
        }
        let (ost, os) = outline_at;
        self.outlines
            .push(outline(vehicle, os, &interpolate_edges(&y, ost)));
        for k in 0..flight.slosh {
            let phi: f64 = (0..flight.modes)
                .map(|i| lerp_snap(vehicle, t, |x| x.slosh[k].phi[i]) * s.modal_m[i])
                .sum();
            let yk = phi + s.slosh_m[k];
            self.slosh_pos
                .push([s.slosh_station_m[k] as f32, (a * yk) as f32, 0.0]);
            self.slosh_radii.push(Radius::new_scene_units(
                (scales.slosh_radius_m
                    * (s.slosh_mass_kg[k] / scales.peak_slosh_mass_kg)
                        .max(0.0)
                        .cbrt()) as f32,
            ));
        }
        self.push_arrows(vehicle, flight, o, scales, s, &y);
    }

    /// Adds the arrows of the sample `s` (centreline deflection `y`, magnified): the
    /// thrust ending at the gimbal, the air-relative velocity from the nose, the wind
    /// beside the body at the CG.
    fn push_arrows(
        &mut self,
        vehicle: &Vehicle,
        flight: &Trajectory,
        o: &RecordOptions,
        scales: &FrameScales,
        s: &crate::flight::Sample,
        y: &[f64],
    ) {
        let a = o.deflection_scale;
        let t = s.time_s;
        // thrust: T (cos psi, -sin psi), psi = delta - sigma (the engine turns with the
        // tail: the slope sigma turns it toward +y), drawn magnified
        let sigma: f64 = (0..flight.modes)
            .map(|i| lerp_snap(vehicle, t, |x| x.gimbal[i][1]) * s.modal_m[i])
            .sum();
        let psi = o.gimbal_angle_scale * s.gimbal_rad - a * sigma;
        let l = o.thrust_arrow_m * (s.thrust_n / scales.peak_thrust_n).max(0.0);
        let d = [l * psi.cos(), -l * psi.sin()];
        self.thrust
            .0
            .push([(-d[0]) as f32, (y[0] - d[1]) as f32, 0.0]);
        self.thrust.1.push([d[0] as f32, d[1] as f32, 0.0]);
        // the air-relative velocity from the nose, the wind beside the body at the CG
        let nose = [vehicle.length_m, y[vehicle.grid.edges.len() - 1]];
        let la = if s.airspeed_m_s > 1e-3 {
            o.air_velocity_arrow_m
        } else {
            0.0
        };
        let va = [la * s.alpha_total_rad.cos(), -la * s.alpha_total_rad.sin()];
        let kw = o.wind_arrow_s * s.wind_m_s;
        let w = [kw * s.theta_rad.cos(), -kw * s.theta_rad.sin()];
        self.air.0.push([nose[0] as f32, nose[1] as f32, 0.0]);
        self.air.1.push([va[0] as f32, va[1] as f32, 0.0]);
        let r = 0.5 * vehicle.diameter_m;
        self.wind
            .0
            .push([s.cg_station_m as f32, (-2.0 * r) as f32, 0.0]);
        self.wind.1.push([w[0] as f32, w[1] as f32, 0.0]);
        self.air_labels.push(format!(
            "air-relative {:.0} m/s, alpha {:+.2} deg",
            s.airspeed_m_s,
            s.alpha_total_rad.to_degrees()
        ));
        self.wind_labels.push(format!("wind {:.1} m/s", s.wind_m_s));
    }
}

/// Sends the body's frames: the centreline segments with their colours, the outlines and
/// (where there are slosh modes) the slosh masses, styled once.
fn log_body_frames(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    f: &VehicleFrames,
    rows: Rows,
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    rec.log_static(
        paths::CENTRELINE,
        &LineStrips3D::update_fields().with_radii([Radius::new_ui_points(2.5)]),
    )?;
    let m = centreline_pieces(vehicle.grid.edges.len()).len();
    send_rows_of(rec, paths::CENTRELINE, samples, rows, |r| {
        Ok(LineStrips3D::new(f.segments[r.start * m..r.end * m].iter())
            .with_colors(f.seg_colors[r.start * m..r.end * m].iter().copied())
            .columns(std::iter::repeat_n(m, r.len()))?)
    })?;
    rec.log_static(
        paths::OUTLINE,
        &LineStrips3D::update_fields()
            .with_radii([Radius::new_ui_points(1.2)])
            .with_colors([Color::from_rgb(200, 200, 200)]),
    )?;
    send_rows_of(rec, paths::OUTLINE, samples, rows, |r| {
        Ok(LineStrips3D::new(f.outlines[r].iter()).columns_of_unit_batches()?)
    })?;
    let nk = flight.slosh;
    if nk == 0 {
        return Ok(());
    }
    let colors: Vec<Color> = (0..nk)
        .map(|k| match vehicle.tanks.get(k).map(|t| t.role) {
            Some(crate::vehicle::PropellantRole::Oxidizer) => Color::from_rgb(120, 190, 255),
            _ => Color::from_rgb(255, 170, 60),
        })
        .collect();
    rec.log_static(
        paths::SLOSH,
        &Points3D::update_fields()
            .with_colors(colors)
            .with_labels((0..nk).map(|k| {
                vehicle
                    .tanks
                    .get(k)
                    .map(|t| format!("slosh: {}", t.name))
                    .unwrap_or_default()
            })),
    )?;
    send_rows_of(rec, paths::SLOSH, samples, rows, |r| {
        Ok(
            Points3D::new(f.slosh_pos[r.start * nk..r.end * nk].iter().copied())
                .with_radii(f.slosh_radii[r.start * nk..r.end * nk].iter().copied())
                .columns(std::iter::repeat_n(nk, r.len()))?,
        )
    })?;
    Ok(())
}

/// Sends the arrows' frames: the thrust (labelled with the gimbal magnification), the
/// air-relative velocity and the wind (labelled at every sample), styled once.
fn log_arrow_frames(
    rec: &RecordingStream,
    flight: &Trajectory,
    f: &VehicleFrames,
    o: &RecordOptions,
    rows: Rows,
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    let arrow_style = |path: &str, color: Color, label: Option<String>| {
        let mut a = Arrows3D::update_fields()
            .with_colors([color])
            .with_radii([Radius::new_ui_points(2.0)]);
        if let Some(l) = label {
            a = a.with_labels([l]);
        }
        rec.log_static(path, &a)
    };
    arrow_style(
        paths::THRUST,
        Color::from_rgb(255, 200, 40),
        Some(format!("thrust (gimbal angle x{})", o.gimbal_angle_scale)),
    )?;
    send_rows_of(rec, paths::THRUST, samples, rows, |r| {
        Ok(
            Arrows3D::from_vectors(f.thrust.1[r.clone()].iter().copied())
                .with_origins(f.thrust.0[r].iter().copied())
                .columns_of_unit_batches()?,
        )
    })?;
    let labelled = [
        (
            paths::AIR_VELOCITY,
            Color::from_rgb(80, 220, 120),
            &f.air,
            &f.air_labels,
        ),
        (
            paths::WIND,
            Color::from_rgb(40, 200, 255),
            &f.wind,
            &f.wind_labels,
        ),
    ];
    for (path, color, arrows, labels) in labelled {
        arrow_style(path, color, None)?;
        send_rows_of(rec, path, samples, rows, |r| {
            Ok(Arrows3D::from_vectors(arrows.1[r.clone()].iter().copied())
                .with_origins(arrows.0[r.clone()].iter().copied())
                .with_labels(labels[r].iter().map(String::as_str))
                .columns_of_unit_batches()?)
        })?;
    }
    Ok(())
}

/// Logs the world view: the trajectory (static) with the vehicle on it at every drawn
/// sample (`drawn`, as for the vehicle view) and, when a profile is flown, the wind profile
/// beside the pad ([`log_wind_profile`]).
pub(super) fn log_world(
    rec: &RecordingStream,
    profile: Option<&WindProfile>,
    (flight, drawn): (&Trajectory, &Trajectory),
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    rec.log_static(paths::WORLD, &ViewCoordinates::RIGHT_HAND_Z_UP())?;
    let path: Vec<[f32; 3]> = samples
        .iter()
        .map(|s| [s.downrange_m as f32, 0.0, s.altitude_m as f32])
        .collect();
    rec.log_static(
        paths::TRAJECTORY,
        &LineStrips3D::new([path.clone()])
            .with_colors([Color::from_rgb(230, 230, 230)])
            .with_radii([Radius::new_ui_points(1.5)])
            .with_labels(["trajectory"]),
    )?;
    rec.log_static(
        paths::WORLD_VEHICLE,
        &Points3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(6.0)]),
    )?;
    send_rows(rec, paths::WORLD_VEHICLE, &drawn.samples, |r| {
        Ok(Points3D::new(
            drawn.samples[r]
                .iter()
                .map(|s| [s.downrange_m as f32, 0.0, s.altitude_m as f32]),
        )
        .columns_of_unit_batches()?)
    })?;
    match profile {
        Some(p) => log_wind_profile(rec, p, (flight, drawn)),
        None => Ok(()),
    }
}

/// Logs the in-plane wind of `p` as flown (scaled, in the flight's wind mode) against
/// altitude beside the pad: the profile line and its zero line, arrows along it (static),
/// and at every sample the wind at the vehicle and a line to the vehicle's altitude.
fn log_wind_profile(
    rec: &RecordingStream,
    p: &WindProfile,
    (flight, drawn): (&Trajectory, &Trajectory),
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    let mode = flight.options.model.wind_mode;
    let scale = flight.options.model.wind_scale;
    let top = p.top_m();
    let hmax = samples.iter().fold(top, |m, s| m.max(s.altitude_m));
    let mut alts: Vec<f64> = vec![0.0];
    alts.extend(p.altitudes_m().iter().copied().filter(|&h| h > 0.0));
    if hmax > top + 1.0 {
        alts.push(hmax);
    }
    let w: Vec<f64> = alts.iter().map(|&h| scale * p.in_plane(h, mode)).collect();
    let wmax = w.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-6);
    // a metre per m/s such that the strongest wind spans a quarter of the height
    let k = 0.25 * hmax / wmax;
    let x0 = -(k * wmax) - 0.05 * hmax;
    let line: Vec<[f32; 3]> = alts
        .iter()
        .zip(&w)
        .map(|(h, w)| [(x0 + k * w) as f32, 0.0, *h as f32])
        .collect();
    rec.log_static(
        paths::WIND_PROFILE,
        &LineStrips3D::new([
            line,
            vec![[x0 as f32, 0.0, 0.0], [x0 as f32, 0.0, hmax as f32]],
        ])
        .with_colors([
            Color::from_rgb(40, 200, 255),
            Color::from_rgb(110, 110, 110),
        ])
        .with_radii([Radius::new_ui_points(1.5), Radius::new_ui_points(0.75)])
        .with_labels([
            format!("in-plane wind W(h) as flown, {k:.0} m per m/s"),
            "W = 0".to_string(),
        ]),
    )?;
    let every = (alts.len() / 40).max(1);
    let arrows: Vec<(f64, f64)> = alts
        .iter()
        .zip(&w)
        .step_by(every)
        .map(|(h, w)| (*h, *w))
        .collect();
    rec.log_static(
        paths::WIND_PROFILE_ARROWS,
        &Arrows3D::from_vectors(arrows.iter().map(|(_, w)| [(k * w) as f32, 0.0, 0.0]))
            .with_origins(arrows.iter().map(|(h, _)| [x0 as f32, 0.0, *h as f32]))
            .with_colors([Color::from_rgb(40, 140, 200)])
            .with_radii([Radius::new_ui_points(1.0)]),
    )?;
    log_wind_marks(rec, &drawn.samples, k, x0)
}

/// Logs at every sample of `samples` (the drawn ones) the wind at the vehicle on the wind
/// profile (drawn at `k` metres per m/s from the profile's zero line at x = `x0`; unlabelled,
/// the vehicle view's wind arrow carries the value) and a line from there to the vehicle.
fn log_wind_marks(
    rec: &RecordingStream,
    samples: &[crate::flight::Sample],
    k: f64,
    x0: f64,
) -> Result<(), RecordError> {
    rec.log_static(
        paths::WIND_PROFILE_MARK,
        &Arrows3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(3.0)]),
    )?;
    send_rows(rec, paths::WIND_PROFILE_MARK, samples, |r| {
        let s = &samples[r];
        Ok(
            Arrows3D::from_vectors(s.iter().map(|s| [(k * s.wind_m_s) as f32, 0.0, 0.0]))
                .with_origins(s.iter().map(|s| [x0 as f32, 0.0, s.altitude_m as f32]))
                .columns_of_unit_batches()?,
        )
    })?;
    rec.log_static(
        paths::ALTITUDE_MARK,
        &LineStrips3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(0.75)]),
    )?;
    send_rows(rec, paths::ALTITUDE_MARK, samples, |r| {
        Ok(LineStrips3D::new(samples[r].iter().map(|s| {
            [
                [x0 as f32, 0.0, s.altitude_m as f32],
                [s.downrange_m as f32, 0.0, s.altitude_m as f32],
            ]
        }))
        .columns_of_unit_batches()?)
    })?;
    Ok(())
}

/// The bending-moment view's drawing: x = M k (the flight's peak spans half the length),
/// y = -s (station up), at the load stations.
struct MomentPlot<'a> {
    /// Drawing units per N m.
    k: f64,
    /// The load stations (m).
    stations: &'a [f64],
}

impl MomentPlot<'_> {
    /// The point of moment `m` at station `s`.
    fn pt(&self, m: f64, s: f64) -> [f32; 2] {
        [(self.k * m) as f32, (-s) as f32]
    }

    /// The line of the moments `m` along the load stations.
    fn strip(&self, m: &[f64]) -> Vec<[f32; 2]> {
        m.iter()
            .zip(self.stations)
            .map(|(m, s)| self.pt(*m, *s))
            .collect()
    }

    /// The line of the moments `m` through every third load station (the last among
    /// them): the per-sample drawing (the envelope has every station).
    fn drawn_strip(&self, m: &[f64]) -> Vec<[f32; 2]> {
        every_third(m.len().min(self.stations.len()))
            .into_iter()
            .map(|j| self.pt(m[j], self.stations[j]))
            .collect()
    }
}

/// The indices 0, 3, 6, ... of `n` stations, and the last (the per-sample drawings' stations).
fn every_third(n: usize) -> Vec<usize> {
    let mut j: Vec<usize> = (0..n).step_by(3).collect();
    if n > 0 && j.last() != Some(&(n - 1)) {
        j.push(n - 1);
    }
    j
}

/// The envelope of the flight's bending moment at each load station: the highest and
/// the lowest (infinite where no sample reaches the station).
fn moment_envelope(flight: &Trajectory) -> (Vec<f64>, Vec<f64>) {
    let nst = flight.load_stations_m.len();
    let mut hi = vec![f64::NEG_INFINITY; nst];
    let mut lo = vec![f64::INFINITY; nst];
    for s in &flight.samples {
        for (j, m) in s
            .bending_moment_distribution_n_m
            .iter()
            .enumerate()
            .take(nst)
        {
            hi[j] = hi[j].max(*m);
            lo[j] = lo[j].min(*m);
        }
    }
    (hi, lo)
}

/// Logs the bending moment along the body: the flight's envelope and the axes (static),
/// then at every drawn sample (`drawn` of the flight and of the rigid comparison, as for the
/// vehicle view) the flexible (and rigid) vehicle's moment along the body, and at every
/// sample the moment at the load station.
pub(super) fn log_moment_along_body(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    drawn: (&Trajectory, Option<&Trajectory>),
) -> Result<(), RecordError> {
    let len = vehicle.length_m;
    let (hi, lo) = moment_envelope(flight);
    let peak = hi
        .iter()
        .chain(&lo)
        .filter(|x| x.is_finite())
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1.0);
    let plot = MomentPlot {
        k: 0.5 * len / peak,
        stations: &flight.load_stations_m,
    };
    let clean = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .map(|x| if x.is_finite() { *x } else { 0.0 })
            .collect()
    };
    rec.log_static(
        paths::MOMENT_ENVELOPE,
        &LineStrips2D::new([plot.strip(&clean(&hi)), plot.strip(&clean(&lo))])
            .with_colors([Color::from_rgb(130, 130, 130)])
            .with_radii([Radius::new_ui_points(1.0)])
            .with_labels(["envelope", ""])
            .with_draw_order(1.0),
    )?;
    log_moment_axes(rec, &plot, len, peak, flight.load_station_m)?;
    let (drawn, drawn_rigid) = drawn;
    if let Some(r) = drawn_rigid {
        log_moment_frames(
            rec,
            &plot,
            paths::MOMENT_RIGID,
            r,
            Color::from_rgb(90, 150, 255),
            2.0,
        )?;
    }
    log_moment_frames(
        rec,
        &plot,
        paths::MOMENT_FLEXIBLE,
        drawn,
        Color::from_rgb(255, 140, 30),
        3.0,
    )?;
    log_moment_at_station(rec, &plot, drawn)
}

/// The margins of safety the margin view shows: from [`MARGIN_VIEW_RANGE`]'s low end to
/// its high end (a margin beyond is drawn at the end).
pub const MARGIN_VIEW_RANGE: (f64, f64) = (-1.0, 4.0);

/// The rate (Hz) at which the margin along the body is drawn: the loads' quasi-static part
/// sets the margins, which change over seconds.
pub const MARGIN_RATE_HZ: f64 = 10.0;

/// Logs the margin of safety along the body ([`crate::analysis::margins_along_body`], the
/// smallest of the body indicators at each grid edge, without increment) at the samples of
/// `drawn` thinned to [`MARGIN_RATE_HZ`], through every third station: green where it is at
/// least zero, red where it is negative; with its axes (station up, margin across, a
/// vertical line at MS = 0). Nothing when the vehicle has no allowables.
pub(super) fn log_margin_along_body(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    drawn: &Trajectory,
) -> Result<(), RecordError> {
    let Some(a) = &vehicle.allowables else {
        return Ok(());
    };
    let len = vehicle.length_m;
    let (lo, hi) = MARGIN_VIEW_RANGE;
    let k = 0.5 * len / (hi - lo);
    let pt = |ms: f64, s: f64| [(k * ms.clamp(lo, hi)) as f32, (-s) as f32];
    let mut axes = vec![vec![pt(0.0, 0.0), pt(0.0, len)]];
    let mut labels = Vec::new();
    for ms in (lo as i64)..=(hi as i64) {
        let m = ms as f64;
        axes.push(vec![pt(m, -0.01 * len), pt(m, -0.03 * len)]);
        labels.push((pt(m, -0.06 * len), format!("{m:+.0}")));
    }
    axes.push(vec![pt(lo, 0.0), pt(hi, 0.0)]);
    labels.push((
        pt(hi, -0.10 * len),
        format!("MS (FS {})", a.factor_of_safety),
    ));
    labels.push((pt(0.0, len), format!("nose, {len:.1} m")));
    for &b in &a.section_station_m[1..a.section_station_m.len() - 1] {
        axes.push(vec![pt(lo, b), pt(hi, b)]);
    }
    log_plot_axes(
        rec,
        (paths::MARGIN_AXES, paths::MARGIN_LABELS),
        axes,
        &labels,
    )?;
    let stations = &drawn.load_stations_m;
    let edges = every_third(stations.len());
    let every = ((super::focus::GEOMETRY_RATE_HZ / MARGIN_RATE_HZ).round() as usize).max(1);
    let samples: Vec<crate::flight::Sample> =
        drawn.samples.iter().step_by(every).cloned().collect();
    rec.log_static(
        paths::MARGIN_ALONG_BODY,
        &LineStrips2D::update_fields()
            .with_radii([Radius::new_ui_points(2.0)])
            .with_draw_order(3.0),
    )?;
    let (green, red) = (Color::from_rgb(60, 200, 90), Color::from_rgb(230, 50, 50));
    send_rows(rec, paths::MARGIN_ALONG_BODY, &samples, |r| {
        let mut strips = Vec::new();
        let mut colors = Vec::new();
        let mut lengths = Vec::new();
        for s in &samples[r] {
            let ms = crate::analysis::margins_along_body(vehicle, stations, s, None);
            // runs of one sign, each joined to the next run's first point
            let mut runs: Vec<(bool, Vec<[f32; 2]>)> = Vec::new();
            for &e in &edges {
                if !ms[e].is_finite() {
                    continue;
                }
                let p = pt(ms[e], stations[e]);
                let ok = ms[e] >= 0.0;
                match runs.last_mut() {
                    Some((sign, pts)) if *sign == ok => pts.push(p),
                    Some((_, pts)) => {
                        pts.push(p);
                        runs.push((ok, vec![p]));
                    }
                    None => runs.push((ok, vec![p])),
                }
            }
            lengths.push(runs.len());
            for (ok, pts) in runs {
                colors.push(if ok { green } else { red });
                strips.push(pts);
            }
        }
        Ok(LineStrips2D::new(strips)
            .with_colors(colors)
            .columns(lengths)?)
    })?;
    Ok(())
}

/// Logs the axes of the bending-moment view (static): the zero line, the moment scale
/// with its ticks and labels up to `peak`, the load station `ls`, the nose (at `len`) and
/// the gimbal.
fn log_moment_axes(
    rec: &RecordingStream,
    plot: &MomentPlot,
    len: f64,
    peak: f64,
    ls: f64,
) -> Result<(), RecordError> {
    let pt = |m: f64, s: f64| plot.pt(m, s);
    let step = nice_step(4.0 * peak);
    let nticks = (peak / step).floor() as i64;
    let mut axes = vec![vec![pt(0.0, 0.0), pt(0.0, len)]];
    let mut labels = Vec::new();
    for i in -nticks..=nticks {
        let m = i as f64 * step;
        axes.push(vec![pt(m, -0.01 * len), pt(m, -0.03 * len)]);
        labels.push((pt(m, -0.06 * len), moment_text(m)));
    }
    axes.push(vec![
        pt(-step * nticks as f64, 0.0),
        pt(step * nticks as f64, 0.0),
    ]);
    axes.push(vec![pt(-peak, ls), pt(peak, ls)]);
    labels.push((pt(peak, ls), format!("load station {ls:.1} m")));
    labels.push((pt(0.0, len), format!("nose, {len:.1} m")));
    labels.push((pt(0.0, 0.0), "gimbal, 0 m".to_string()));
    log_plot_axes(
        rec,
        (paths::MOMENT_AXES, paths::MOMENT_LABELS),
        axes,
        &labels,
    )
}

/// Logs a 2-D plot's axes (static): the lines `axes` in grey under `paths.0`, and the
/// labelled points `labels` under `paths.1`.
fn log_plot_axes(
    rec: &RecordingStream,
    paths: (&str, &str),
    axes: Vec<Vec<[f32; 2]>>,
    labels: &[([f32; 2], String)],
) -> Result<(), RecordError> {
    rec.log_static(
        paths.0,
        &LineStrips2D::new(axes)
            .with_colors([Color::from_rgb(90, 90, 90)])
            .with_radii([Radius::new_ui_points(0.75)])
            .with_draw_order(0.5),
    )?;
    rec.log_static(
        paths.1,
        &Points2D::new(labels.iter().map(|(p, _)| *p))
            .with_labels(labels.iter().map(|(_, l)| l.as_str()))
            .with_colors([Color::from_rgb(170, 170, 170)])
            .with_radii([Radius::new_ui_points(1.5)]),
    )?;
    Ok(())
}

/// Logs the moment along the body of `t` at every sample under `path`, in `color` at
/// draw order `order` (styled once).
fn log_moment_frames(
    rec: &RecordingStream,
    plot: &MomentPlot,
    path: &str,
    t: &Trajectory,
    color: Color,
    order: f32,
) -> Result<(), RecordError> {
    rec.log_static(
        path,
        &LineStrips2D::update_fields()
            .with_colors([color])
            .with_radii([Radius::new_ui_points(2.0)])
            .with_draw_order(order),
    )?;
    send_rows(rec, path, &t.samples, |r| {
        Ok(LineStrips2D::new(
            t.samples[r]
                .iter()
                .map(|s| plot.drawn_strip(&s.bending_moment_distribution_n_m)),
        )
        .columns_of_unit_batches()?)
    })?;
    Ok(())
}

/// Logs at every sample the flexible vehicle's moment at the load station, labelled.
fn log_moment_at_station(
    rec: &RecordingStream,
    plot: &MomentPlot,
    flight: &Trajectory,
) -> Result<(), RecordError> {
    let ls = flight.load_station_m;
    rec.log_static(
        paths::MOMENT_AT_STATION,
        &Points2D::update_fields()
            .with_colors([Color::from_rgb(255, 140, 30)])
            .with_radii([Radius::new_ui_points(4.0)])
            .with_draw_order(4.0),
    )?;
    send_rows(rec, paths::MOMENT_AT_STATION, &flight.samples, |r| {
        let s = &flight.samples[r];
        Ok(
            Points2D::new(s.iter().map(|s| plot.pt(s.bending_moment_n_m, ls)))
                .with_labels(
                    s.iter()
                        .map(|s| format!("M = {}", moment_text(s.bending_moment_n_m))),
                )
                .columns_of_unit_batches()?,
        )
    })?;
    Ok(())
}
