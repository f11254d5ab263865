//! The scenes: the vehicle in body axes, the environment, the bending moment along the
//! body, and the explanatory text.

use super::geometry::{
    centreline_pieces, interpolate_edges, lerp_snap, moment_color, moment_text, nice_step, outline,
    outline_in_planes, outline_stations, EdgeShapes,
};
use super::series::{is_two_plane, send_rows, send_rows_of, Rows};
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
    let text = if is_two_plane(flight) {
        format!(
            "{text}\n\n**Flown in both planes** (the vector wind): the yaw plane is the pitch \
             plane turned 90 degrees about the vertical. In the vehicle view z (toward the \
             viewer of the side view) is the yaw-normal axis n_y: the centreline is deflected \
             along y by the pitch modes and along z by the yaw modes (both x{a}), the outline \
             drawn as two silhouettes (pitch and yaw), the slosh masses displaced in both \
             planes; the centreline is coloured by the resultant |(M_pitch, M_yaw)| (grey at \
             zero, red at the flight's peak along the body); the magenta arrow at the load \
             station is the resultant moment, M_pitch along y and M_yaw along z ({m} m at the \
             flight's peak there), labelled with |M| and its direction atan2(M_yaw, M_pitch); \
             at the nose, its drawn deflection in each plane (orange the pitch plane's along y, \
             purple the yaw plane's along z, labelled with the true values). The vehicle at the \
             time cursor is shown square-on to each plane, side by side; at the event, \
             obliquely. The thrust is \
             turned through both gimbal angles, the air-relative velocity through alpha and \
             the sideslip beta, and the wind arrow is the wind (tailwind and crosswind) in body \
             axes. Along the body: yaw purple, the resultant magenta, its envelope mauve. The \
             world view (X and Y marked at the pad): the trajectory leaves the X-Z plane by its \
             crossrange (Y, to the left of the azimuth), and the wind profile's arrows point the \
             wind's real way at each altitude, tailwind along X and crosswind along Y.",
            a = o.deflection_scale,
            m = o.resultant_moment_arrow_m,
        )
    } else {
        text
    };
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
    let scales = FrameScales::of(vehicle, flight, o);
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
/// stations `os` (flown in both planes, its two silhouettes) and the marked stations (load
/// station, gyros).
fn log_vehicle_statics(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    os: &[f64],
) -> Result<(), RecordError> {
    let zero = vec![0.0; os.len()];
    let undeformed = if is_two_plane(flight) {
        outline_in_planes(vehicle, os, &zero, &zero).to_vec()
    } else {
        vec![outline(vehicle, os, &zero)]
    };
    rec.log_static(
        paths::OUTLINE_UNDEFORMED,
        &LineStrips3D::new(undeformed)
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
/// sphere) and that sphere's radius; flown in both planes, the peak resultant along the
/// body (full colour) and at the load station (the longest moment arrow).
struct FrameScales {
    /// The peak |M| over the flight and the body (N m).
    peak_moment_n_m: f64,
    /// Flown in both planes: the peak resultant |(M_pitch, M_yaw)| over the flight and the
    /// body (N m; 1e-9 flown in one plane).
    peak_resultant_n_m: f64,
    /// Flown in both planes: drawing metres per N m of the resultant arrow at the load
    /// station, [`RecordOptions::resultant_moment_arrow_m`] at the flight's peak there.
    resultant_arrow_m_per_n_m: f64,
    /// The peak thrust (N).
    peak_thrust_n: f64,
    /// The heaviest slosh mass (kg).
    peak_slosh_mass_kg: f64,
    /// The radius of the heaviest slosh mass's sphere (m).
    slosh_radius_m: f64,
}

impl FrameScales {
    /// The scales of `flight` of `vehicle`, drawn with `o`.
    fn of(vehicle: &Vehicle, flight: &Trajectory, o: &RecordOptions) -> FrameScales {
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
        let yaw_peak = |f: fn(&crate::flight::YawSample) -> f64| {
            samples
                .iter()
                .filter_map(|s| s.yaw.as_ref())
                .fold(0.0f64, |m, y| m.max(f(y)))
                .max(1e-9)
        };
        FrameScales {
            peak_moment_n_m,
            peak_resultant_n_m: yaw_peak(|y| y.peak_resultant_along_body_n_m),
            resultant_arrow_m_per_n_m: o.resultant_moment_arrow_m
                / yaw_peak(|y| y.resultant_moment_n_m),
            peak_thrust_n,
            peak_slosh_mass_kg,
            slosh_radius_m,
        }
    }
}

/// An arrow of the vehicle view at every sample: its origin and its vector.
type ArrowFrames = (Vec<[f32; 3]>, Vec<[f32; 3]>);

/// The vehicle view at every sample, ready to send as columns: the centreline pieces
/// and their colours (one per [`centreline_pieces`] a sample), the outlines (one a sample;
/// flown in both planes, two: the silhouettes of [`outline_in_planes`]), the slosh positions
/// and radii (one per slosh mode a sample), the three arrows and the arrows' labels, and,
/// flown in both planes, the resultant moment's arrow and label.
struct VehicleFrames {
    segments: Vec<Vec<[f32; 3]>>,
    seg_colors: Vec<Color>,
    outlines: Vec<Vec<[f32; 3]>>,
    /// Outline strips a sample: 1, or 2 flown in both planes.
    outline_strips: usize,
    slosh_pos: Vec<[f32; 3]>,
    slosh_radii: Vec<Radius>,
    thrust: ArrowFrames,
    air: ArrowFrames,
    wind: ArrowFrames,
    air_labels: Vec<String>,
    wind_labels: Vec<String>,
    /// Flown in both planes: the resultant moment at the load station (empty otherwise).
    resultant: ArrowFrames,
    resultant_labels: Vec<String>,
    /// Flown in both planes: the nose's deflection in each plane, two arrows a sample
    /// (empty otherwise).
    nose: ArrowFrames,
    nose_labels: Vec<String>,
}

impl VehicleFrames {
    /// Empty frames with room for every sample of `flight`.
    fn with_capacity(vehicle: &Vehicle, flight: &Trajectory) -> VehicleFrames {
        let n = flight.samples.len();
        let ne = centreline_pieces(vehicle.grid.edges.len()).len();
        let nk = flight.slosh;
        let two_plane = is_two_plane(flight);
        let outline_strips = if two_plane { 2 } else { 1 };
        let nr = if two_plane { n } else { 0 };
        VehicleFrames {
            segments: Vec::with_capacity(n * ne),
            seg_colors: Vec::with_capacity(n * ne),
            outlines: Vec::with_capacity(n * outline_strips),
            outline_strips,
            slosh_pos: Vec::with_capacity(n * nk),
            slosh_radii: Vec::with_capacity(n * nk),
            thrust: (Vec::with_capacity(n), Vec::with_capacity(n)),
            air: (Vec::with_capacity(n), Vec::with_capacity(n)),
            wind: (Vec::with_capacity(n), Vec::with_capacity(n)),
            air_labels: Vec::with_capacity(n),
            wind_labels: Vec::with_capacity(n),
            resultant: (Vec::with_capacity(nr), Vec::with_capacity(nr)),
            resultant_labels: Vec::with_capacity(nr),
            nose: (Vec::with_capacity(2 * nr), Vec::with_capacity(2 * nr)),
            nose_labels: Vec::with_capacity(2 * nr),
        }
    }

    /// Adds the sample `s`: the centreline deflected (magnified) by the modes, coloured by
    /// the moment, the outline around it (`outline_at`: the outline stations and their
    /// positions), the slosh masses and the arrows. Flown in both planes the centreline is
    /// also deflected along z by the yaw plane's modes, u_y(s) = sum_i phi_i(s) r_i
    /// (magnified alike), and coloured by the resultant |(M_pitch, M_yaw)| (light grey at
    /// zero to red at the flight's peak along the body); the slosh masses are displaced along
    /// z by sum_i phi_i(s_k) r_i + eta_k.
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
        let yaw = s.yaw.as_ref();
        // flown in both planes: the yaw plane's deflection along z, magnified alike
        let z: Option<Vec<f64>> = yaw.map(|w| {
            shapes
                .deflection(vehicle, t, &w.modal_m[..flight.modes])
                .iter()
                .map(|x| a * x)
                .collect()
        });
        let zj = |j: usize| z.as_ref().map_or(0.0, |z| z[j] as f32);
        let m = &s.bending_moment_distribution_n_m;
        for piece in centreline_pieces(edges.len()) {
            self.segments.push(
                piece
                    .iter()
                    .map(|&j| [edges[j] as f32, y[j] as f32, zj(j)])
                    .collect(),
            );
            let mean = |f: &dyn Fn(usize) -> f64| {
                piece.iter().map(|&j| f(j)).sum::<f64>() / piece.len() as f64
            };
            let at = |v: &[f64], j: usize| v.get(j).copied().unwrap_or(0.0);
            let color = match yaw {
                None => moment_color(mean(&|j| at(m, j)) / scales.peak_moment_n_m),
                Some(w) => {
                    let my = &w.bending_moment_distribution_n_m;
                    moment_color(mean(&|j| at(m, j).hypot(at(my, j))) / scales.peak_resultant_n_m)
                }
            };
            self.seg_colors.push(color);
        }
        let (ost, os) = outline_at;
        let yo = interpolate_edges(&y, ost);
        match &z {
            None => self.outlines.push(outline(vehicle, os, &yo)),
            Some(z) => self.outlines.extend(outline_in_planes(
                vehicle,
                os,
                &yo,
                &interpolate_edges(z, ost),
            )),
        }
        for k in 0..flight.slosh {
            let phi_k = |i: usize| lerp_snap(vehicle, t, |x| x.slosh[k].phi[i]);
            let phi: f64 = (0..flight.modes).map(|i| phi_k(i) * s.modal_m[i]).sum();
            let yk = phi + s.slosh_m[k];
            let zk = yaw.map_or(0.0, |w| {
                let phi: f64 = (0..flight.modes).map(|i| phi_k(i) * w.modal_m[i]).sum();
                (a * (phi + w.slosh_m[k])) as f32
            });
            self.slosh_pos
                .push([s.slosh_station_m[k] as f32, (a * yk) as f32, zk]);
            self.slosh_radii.push(Radius::new_scene_units(
                (scales.slosh_radius_m
                    * (s.slosh_mass_kg[k] / scales.peak_slosh_mass_kg)
                        .max(0.0)
                        .cbrt()) as f32,
            ));
        }
        match (yaw, &z) {
            (Some(w), Some(z)) => {
                self.push_arrows_in_planes(vehicle, flight, o, scales, s, w, (&y, z))
            }
            _ => self.push_arrows(vehicle, flight, o, scales, s, &y),
        }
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

    /// [`VehicleFrames::push_arrows`] flown in both planes (`w` the sample's yaw plane, the
    /// drawn centreline `y` and `z`), in the body axes (x_b, n_p, n_y) of the view: the
    /// thrust turned through both planes' angles psi_p = delta - sigma and psi_y = delta_y -
    /// sigma_y (each magnified as in one plane), T (cos psi, -sin psi psi_p / psi, -sin psi
    /// psi_y / psi) with psi = |(psi_p, psi_y)|, as the flight turns it; the air-relative
    /// velocity along (cos alpha_T, -sin alpha_T alpha / alpha_T, -sin alpha_T beta / alpha_T)
    /// (the air's angles true); the wind (W, W_c, 0) of the flight frame in body axes,
    /// (W cos theta cos psi - W_c sin psi, -W sin theta, -W cos theta sin psi - W_c cos psi)
    /// with its lateral components rolled through the body's roll phi; and the resultant moment at the load station, (0, M_pitch, M_yaw) from the drawn
    /// centreline there.
    #[allow(clippy::too_many_arguments)]
    fn push_arrows_in_planes(
        &mut self,
        vehicle: &Vehicle,
        flight: &Trajectory,
        o: &RecordOptions,
        scales: &FrameScales,
        s: &crate::flight::Sample,
        w: &crate::flight::YawSample,
        (y, z): (&[f64], &[f64]),
    ) {
        let (a, g) = (o.deflection_scale, o.gimbal_angle_scale);
        let t = s.time_s;
        let slope = |q: &[f64]| -> f64 {
            (0..flight.modes)
                .map(|i| lerp_snap(vehicle, t, |x| x.gimbal[i][1]) * q[i])
                .sum()
        };
        let psi_p = g * s.gimbal_rad - a * slope(&s.modal_m);
        let psi_y = g * w.gimbal_rad - a * slope(&w.modal_m);
        let whole = psi_p.hypot(psi_y);
        let l = o.thrust_arrow_m * (s.thrust_n / scales.peak_thrust_n).max(0.0);
        let (sw, cw) = whole.sin_cos();
        let (across_p, across_y) = if whole > 0.0 {
            (sw * psi_p / whole, sw * psi_y / whole)
        } else {
            (0.0, 0.0)
        };
        let d = [l * cw, -l * across_p, -l * across_y];
        self.thrust
            .0
            .push([(-d[0]) as f32, (y[0] - d[1]) as f32, (z[0] - d[2]) as f32]);
        self.thrust.1.push(d.map(|x| x as f32));
        let tip = vehicle.grid.edges.len() - 1;
        let la = if s.airspeed_m_s > 1e-3 {
            o.air_velocity_arrow_m
        } else {
            0.0
        };
        let total = w.total_angle_of_attack_rad;
        let (st, ct) = total.sin_cos();
        let (fa, fb) = if total > 0.0 {
            (s.alpha_total_rad / total, w.sideslip_rad / total)
        } else {
            (0.0, 0.0)
        };
        let va = [la * ct, -la * st * fa, -la * st * fb];
        self.air
            .0
            .push([vehicle.length_m as f32, y[tip] as f32, z[tip] as f32]);
        self.air.1.push(va.map(|x| x as f32));
        let k = o.wind_arrow_s;
        let (sth, cth) = s.theta_rad.sin_cos();
        let (sps, cps) = w.yaw_rad.sin_cos();
        let (tail, cross) = (s.wind_m_s, w.crosswind_m_s);
        // the Euler frame's lateral components rolled to the body's axes through phi
        let (wp, wy) = crate::flight::terms::cross_plane::body_rolled(
            (-k * tail * sth, -k * (tail * cth * sps + cross * cps)),
            w.roll_rad.sin_cos(),
        );
        let wind = [k * (tail * cth * cps - cross * sps), wp, wy];
        let r = 0.5 * vehicle.diameter_m;
        self.wind
            .0
            .push([s.cg_station_m as f32, (-2.0 * r) as f32, 0.0]);
        self.wind.1.push(wind.map(|x| x as f32));
        self.air_labels.push(format!(
            "air-relative {:.0} m/s, alpha_T {:.2} deg (alpha {:+.2}, beta {:+.2})",
            s.airspeed_m_s,
            total.to_degrees(),
            s.alpha_total_rad.to_degrees(),
            w.sideslip_rad.to_degrees()
        ));
        self.wind_labels.push(format!(
            "wind {:.1} m/s, crosswind {:+.1} m/s",
            s.wind_m_s, w.crosswind_m_s
        ));
        // the resultant moment at the load station, from the drawn centreline there
        let ls = flight.load_station_m;
        let on_axis = |v: &[f64]| crate::flight::at_station(&vehicle.grid.edges, v, ls);
        let km = scales.resultant_arrow_m_per_n_m;
        self.resultant
            .0
            .push([ls as f32, on_axis(y) as f32, on_axis(z) as f32]);
        self.resultant.1.push([
            0.0,
            (km * s.bending_moment_n_m) as f32,
            (km * w.bending_moment_n_m) as f32,
        ]);
        self.resultant_labels.push(format!(
            "resultant M {} at {:+.0} deg",
            moment_text(w.resultant_moment_n_m),
            w.resultant_direction_deg
        ));
        // the nose's deflection, the pitch plane's along y, then the yaw plane's along z
        let len = vehicle.length_m as f32;
        let (yn, zn) = (y[tip] as f32, z[tip] as f32);
        self.nose.0.extend([[len, 0.0, 0.0], [len, yn, 0.0]]);
        self.nose.1.extend([[0.0, yn, 0.0], [0.0, 0.0, zn]]);
        // one label for the two (their ends are close on screen): the true deflections
        let true_mm = |d: f64| if a > 0.0 { 1e3 * d / a } else { 0.0 };
        self.nose_labels.extend([
            String::new(),
            format!(
                "nose: pitch {:+.0} mm, yaw {:+.0} mm",
                true_mm(y[tip]),
                true_mm(z[tip])
            ),
        ]);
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
    let no = f.outline_strips;
    send_rows_of(rec, paths::OUTLINE, samples, rows, |r| {
        Ok(
            LineStrips3D::new(f.outlines[r.start * no..r.end * no].iter())
                .columns(std::iter::repeat_n(no, r.len()))?,
        )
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
    let resultant = [(
        paths::RESULTANT_MOMENT,
        Color::from_rgb(230, 60, 200),
        &f.resultant,
        &f.resultant_labels,
    )];
    // flown in both planes, the resultant moment's arrow
    let n_resultant = if f.resultant_labels.is_empty() { 0 } else { 1 };
    for (path, color, arrows, labels) in labelled
        .into_iter()
        .chain(resultant.into_iter().take(n_resultant))
    {
        arrow_style(path, color, None)?;
        send_rows_of(rec, path, samples, rows, |r| {
            Ok(Arrows3D::from_vectors(arrows.1[r.clone()].iter().copied())
                .with_origins(arrows.0[r.clone()].iter().copied())
                .with_labels(labels[r].iter().map(String::as_str))
                .columns_of_unit_batches()?)
        })?;
    }
    if n_resultant == 0 {
        return Ok(());
    }
    // flown in both planes: the nose's deflection, two arrows a sample
    rec.log_static(
        paths::NOSE_DEFLECTION,
        &Arrows3D::update_fields()
            .with_colors([
                Color::from_rgb(255, 140, 30),
                Color::from_rgb(170, 120, 255),
            ])
            .with_radii([Radius::new_ui_points(2.0)]),
    )?;
    let (origins, vectors) = &f.nose;
    send_rows_of(rec, paths::NOSE_DEFLECTION, samples, rows, |r| {
        let k = 2 * r.start..2 * r.end;
        Ok(Arrows3D::from_vectors(vectors[k.clone()].iter().copied())
            .with_origins(origins[k.clone()].iter().copied())
            .with_labels(f.nose_labels[k].iter().map(String::as_str))
            .columns(std::iter::repeat_n(2, r.len()))?)
    })?;
    Ok(())
}

/// Logs the world view: the trajectory (static) with the vehicle on it at every drawn
/// sample (`drawn`, as for the vehicle view) and, when a profile is flown, the wind profile
/// beside the pad ([`log_wind_profile`]). Flown in both planes, the trajectory leaves the
/// X-Z plane by its crossrange Y.
pub(super) fn log_world(
    rec: &RecordingStream,
    profile: Option<&WindProfile>,
    (flight, drawn): (&Trajectory, &Trajectory),
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    rec.log_static(paths::WORLD, &ViewCoordinates::RIGHT_HAND_Z_UP())?;
    let path: Vec<[f32; 3]> = samples.iter().map(world_position).collect();
    rec.log_static(
        paths::TRAJECTORY,
        &LineStrips3D::new([path.clone()])
            .with_colors([Color::from_rgb(230, 230, 230)])
            .with_radii([Radius::new_ui_points(1.5)])
            .with_labels(["trajectory"]),
    )?;
    if is_two_plane(flight) {
        // the flight frame's horizontal axes at the pad
        let l = 0.1 * samples.iter().fold(1.0f64, |m, s| m.max(s.altitude_m)) as f32;
        rec.log_static(
            paths::WORLD_AXES,
            &Arrows3D::from_vectors([[l, 0.0, 0.0], [0.0, l, 0.0]])
                .with_colors([Color::from_rgb(200, 200, 200)])
                .with_radii([Radius::new_ui_points(1.5)])
                .with_labels(["X downrange", "Y crossrange (left of the azimuth)"]),
        )?;
    }
    rec.log_static(
        paths::WORLD_VEHICLE,
        &Points3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(6.0)]),
    )?;
    send_rows(rec, paths::WORLD_VEHICLE, &drawn.samples, |r| {
        Ok(Points3D::new(drawn.samples[r].iter().map(world_position)).columns_of_unit_batches()?)
    })?;
    match profile {
        Some(p) => log_wind_profile(rec, p, (flight, drawn)),
        None => Ok(()),
    }
}

/// The position of the vehicle of sample `s` in the world view (X downrange, Y crossrange,
/// Z altitude; m): Y = 0 flown in the pitch plane alone.
fn world_position(s: &crate::flight::Sample) -> [f32; 3] {
    [
        s.downrange_m as f32,
        s.yaw.as_ref().map_or(0.0, |y| y.crossrange_m as f32),
        s.altitude_m as f32,
    ]
}

/// The wind of a profile as the world view draws it beside the pad: at altitude h the
/// vector (W(h), W_c(h)) of the wind as flown (the profile's wind in the flight's wind mode,
/// times its scale; W_c = 0 flown in the pitch plane alone) drawn from the zero line at
/// (x0, 0, h), `k` metres per m/s, the strongest wind of `alts` (the profile's levels) a
/// quarter of the height `hmax` long.
struct ProfileDrawing<'a> {
    profile: &'a WindProfile,
    mode: crate::wind::WindMode,
    scale: f64,
    two_plane: bool,
    /// Drawing metres per m/s.
    k: f64,
    /// The zero line's X (m).
    x0: f64,
}

impl<'a> ProfileDrawing<'a> {
    /// The drawing of `p` as `flight` flew it, scaled on the winds at `alts`, up to `hmax`.
    fn new(p: &'a WindProfile, flight: &Trajectory, alts: &[f64], hmax: f64) -> ProfileDrawing<'a> {
        let mut d = ProfileDrawing {
            profile: p,
            mode: flight.options.model.wind_mode,
            scale: flight.options.model.wind_scale,
            two_plane: is_two_plane(flight),
            k: 0.0,
            x0: 0.0,
        };
        let wmax = alts
            .iter()
            .map(|&h| {
                let (w, c) = d.wind(h);
                w.hypot(c)
            })
            .fold(0.0f64, f64::max)
            .max(1e-6);
        // a metre per m/s such that the strongest wind spans a quarter of the height
        d.k = 0.25 * hmax / wmax;
        d.x0 = -(d.k * wmax) - 0.05 * hmax;
        d
    }

    /// The wind as flown at altitude `h` (m): (W, W_c) (m/s), W_c = 0 in the pitch plane alone.
    fn wind(&self, h: f64) -> (f64, f64) {
        let w = self.scale * self.profile.in_plane(h, self.mode);
        let c = if self.two_plane {
            self.scale * self.profile.crosswind(h, self.mode)
        } else {
            0.0
        };
        (w, c)
    }

    /// The drawn point of the wind (W, W_c) at altitude `h`.
    fn point(&self, (w, c): (f64, f64), h: f64) -> [f32; 3] {
        [(self.x0 + self.k * w) as f32, (self.k * c) as f32, h as f32]
    }

    /// The drawn vector of the wind (W, W_c).
    fn vector(&self, (w, c): (f64, f64)) -> [f32; 3] {
        [(self.k * w) as f32, (self.k * c) as f32, 0.0]
    }

    /// The point of the zero line at altitude `h`.
    fn zero(&self, h: f64) -> [f32; 3] {
        [self.x0 as f32, 0.0, h as f32]
    }
}

/// Logs the wind of `p` as flown (scaled, in the flight's wind mode) against altitude
/// beside the pad ([`ProfileDrawing`]): the profile line and its zero line, arrows along it
/// (static), and at every sample the wind at the vehicle and a line to the vehicle's
/// altitude. Flown in both planes each arrow is the wind's real direction at its
/// altitude: the tailwind W along X, the crosswind W_c along Y.
fn log_wind_profile(
    rec: &RecordingStream,
    p: &WindProfile,
    (flight, drawn): (&Trajectory, &Trajectory),
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    let top = p.top_m();
    let hmax = samples.iter().fold(top, |m, s| m.max(s.altitude_m));
    let mut alts: Vec<f64> = vec![0.0];
    alts.extend(p.altitudes_m().iter().copied().filter(|&h| h > 0.0));
    if hmax > top + 1.0 {
        alts.push(hmax);
    }
    let d = ProfileDrawing::new(p, flight, &alts, hmax);
    let k = d.k;
    let w: Vec<(f64, f64)> = alts.iter().map(|&h| d.wind(h)).collect();
    let line: Vec<[f32; 3]> = alts.iter().zip(&w).map(|(h, w)| d.point(*w, *h)).collect();
    let label = if d.two_plane {
        format!("wind as flown, tailwind W along X and crosswind W_c along Y, {k:.0} m per m/s")
    } else {
        format!("in-plane wind W(h) as flown, {k:.0} m per m/s")
    };
    rec.log_static(
        paths::WIND_PROFILE,
        &LineStrips3D::new([line, vec![d.zero(0.0), d.zero(hmax)]])
            .with_colors([
                Color::from_rgb(40, 200, 255),
                Color::from_rgb(110, 110, 110),
            ])
            .with_radii([Radius::new_ui_points(1.5), Radius::new_ui_points(0.75)])
            .with_labels([label, "W = 0".to_string()]),
    )?;
    let every = (alts.len() / 40).max(1);
    let arrows: Vec<(f64, (f64, f64))> = alts
        .iter()
        .zip(&w)
        .step_by(every)
        .map(|(h, w)| (*h, *w))
        .collect();
    rec.log_static(
        paths::WIND_PROFILE_ARROWS,
        &Arrows3D::from_vectors(arrows.iter().map(|(_, w)| d.vector(*w)))
            .with_origins(arrows.iter().map(|(h, _)| d.zero(*h)))
            .with_colors([Color::from_rgb(40, 140, 200)])
            .with_radii([Radius::new_ui_points(1.0)]),
    )?;
    log_wind_marks(rec, &drawn.samples, &d)
}

/// Logs at every sample of `samples` (the drawn ones) the wind at the vehicle on the wind
/// profile (drawn as `d` draws the profile; unlabelled, the vehicle view's wind arrow
/// carries the value) and a line from there to the vehicle.
fn log_wind_marks(
    rec: &RecordingStream,
    samples: &[crate::flight::Sample],
    d: &ProfileDrawing,
) -> Result<(), RecordError> {
    rec.log_static(
        paths::WIND_PROFILE_MARK,
        &Arrows3D::update_fields()
            .with_colors([Color::from_rgb(255, 120, 40)])
            .with_radii([Radius::new_ui_points(3.0)]),
    )?;
    send_rows(rec, paths::WIND_PROFILE_MARK, samples, |r| {
        let s = &samples[r];
        let at_vehicle = |s: &crate::flight::Sample| {
            (s.wind_m_s, s.yaw.as_ref().map_or(0.0, |y| y.crosswind_m_s))
        };
        Ok(
            Arrows3D::from_vectors(s.iter().map(|s| d.vector(at_vehicle(s))))
                .with_origins(s.iter().map(|s| d.zero(s.altitude_m)))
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
        Ok(LineStrips3D::new(
            samples[r]
                .iter()
                .map(|s| [d.zero(s.altitude_m), world_position(s)]),
        )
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

/// The envelope of the resultant bending moment |(M_pitch, M_yaw)| at each load station
/// over a flight in both planes: the highest (zero where no sample reaches the station).
fn resultant_envelope(flight: &Trajectory) -> Vec<f64> {
    let mut hi = vec![0.0f64; flight.load_stations_m.len()];
    let mut along = hi.clone();
    for s in flight.samples.iter().filter(|s| s.yaw.is_some()) {
        s.moment_magnitudes_into(&mut along);
        for (h, m) in hi.iter_mut().zip(&along) {
            *h = h.max(*m);
        }
    }
    hi
}

/// The resultant |(M_pitch, M_yaw)| at every load station of a sample flown in both planes
/// (N m, as the summary and the margins take it: [`crate::flight::Sample::moment_magnitudes_into`];
/// empty for a sample without its yaw plane).
fn resultant_along_body(s: &crate::flight::Sample) -> Vec<f64> {
    if s.yaw.is_none() {
        return Vec::new();
    }
    let mut along = vec![0.0; s.bending_moment_distribution_n_m.len()];
    s.moment_magnitudes_into(&mut along);
    along
}

/// Logs the bending moment along the body: the flight's envelope and the axes (static),
/// then at every drawn sample (`drawn` of the flight and of the rigid comparison, as for the
/// vehicle view) the flexible (and rigid) vehicle's moment along the body, and at every
/// sample the moment at the load station. Flown in both planes, also the yaw plane's
/// distribution, the resultant |(M_pitch, M_yaw)| along the body and its envelope, and the
/// resultant at the load station labelled with its direction; the scale then spans the
/// resultant's envelope.
pub(super) fn log_moment_along_body(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    drawn: (&Trajectory, Option<&Trajectory>),
) -> Result<(), RecordError> {
    let len = vehicle.length_m;
    let (hi, lo) = moment_envelope(flight);
    let two_plane = is_two_plane(flight);
    let resultant_hi = if two_plane {
        resultant_envelope(flight)
    } else {
        Vec::new()
    };
    let peak = hi
        .iter()
        .chain(&lo)
        .chain(&resultant_hi)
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
    if two_plane {
        rec.log_static(
            paths::MOMENT_RESULTANT_ENVELOPE,
            &LineStrips2D::new([plot.strip(&resultant_hi)])
                .with_colors([Color::from_rgb(150, 110, 140)])
                .with_radii([Radius::new_ui_points(1.0)])
                .with_draw_order(1.0),
        )?;
    }
    log_moment_axes(rec, &plot, len, peak, flight.load_station_m)?;
    let (drawn, drawn_rigid) = drawn;
    let pitch = |s: &crate::flight::Sample| s.bending_moment_distribution_n_m.clone();
    if let Some(r) = drawn_rigid {
        log_moment_frames(
            rec,
            &plot,
            (paths::MOMENT_RIGID, r, &pitch),
            Color::from_rgb(90, 150, 255),
            2.0,
        )?;
    }
    log_moment_frames(
        rec,
        &plot,
        (paths::MOMENT_FLEXIBLE, drawn, &pitch),
        Color::from_rgb(255, 140, 30),
        3.0,
    )?;
    if two_plane {
        let yaw = |s: &crate::flight::Sample| {
            s.yaw
                .as_ref()
                .map_or_else(Vec::new, |y| y.bending_moment_distribution_n_m.clone())
        };
        log_moment_frames(
            rec,
            &plot,
            (paths::MOMENT_YAW, drawn, &yaw),
            Color::from_rgb(170, 120, 255),
            2.5,
        )?;
        log_moment_frames(
            rec,
            &plot,
            (paths::MOMENT_RESULTANT, drawn, &resultant_along_body),
            Color::from_rgb(230, 60, 200),
            3.5,
        )?;
    }
    log_moment_at_station(rec, &plot, drawn)?;
    if two_plane {
        log_resultant_at_station(rec, &plot, drawn)?;
    }
    Ok(())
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

/// A distribution along the body of a sample (N m at the load stations).
type Distribution<'a> = dyn Fn(&crate::flight::Sample) -> Vec<f64> + 'a;

/// Logs the moment along the body `moment` of `t` at every sample under `path`, in `color`
/// at draw order `order` (styled once).
fn log_moment_frames(
    rec: &RecordingStream,
    plot: &MomentPlot,
    (path, t, moment): (&str, &Trajectory, &Distribution),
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
        Ok(
            LineStrips2D::new(t.samples[r].iter().map(|s| plot.drawn_strip(&moment(s))))
                .columns_of_unit_batches()?,
        )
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

/// Logs at every sample of `flight` (flown in both planes) the resultant at the load
/// station |(M_pitch, M_yaw)|, labelled with its direction atan2(M_yaw, M_pitch).
fn log_resultant_at_station(
    rec: &RecordingStream,
    plot: &MomentPlot,
    flight: &Trajectory,
) -> Result<(), RecordError> {
    let ls = flight.load_station_m;
    rec.log_static(
        paths::RESULTANT_AT_STATION,
        &Points2D::update_fields()
            .with_colors([Color::from_rgb(230, 60, 200)])
            .with_radii([Radius::new_ui_points(4.0)])
            .with_draw_order(4.0),
    )?;
    let yaw = |s: &crate::flight::Sample| -> (f64, f64) {
        s.yaw.as_ref().map_or((0.0, 0.0), |y| {
            (y.resultant_moment_n_m, y.resultant_direction_deg)
        })
    };
    send_rows(rec, paths::RESULTANT_AT_STATION, &flight.samples, |r| {
        let s = &flight.samples[r];
        Ok(Points2D::new(s.iter().map(|s| plot.pt(yaw(s).0, ls)))
            .with_labels(s.iter().map(|s| {
                let (m, d) = yaw(s);
                format!("|M| = {} at {d:+.0} deg", moment_text(m))
            }))
            .columns_of_unit_batches()?)
    })?;
    Ok(())
}
