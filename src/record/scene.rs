//! The scenes: the vehicle in body axes, the environment, the bending moment along the
//! body, and the explanatory text.

use super::geometry::{
    interpolate_edges, lerp_snap, moment_color, moment_text, nice_step, outline, outline_stations,
    EdgeShapes,
};
use super::series::send_rows;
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
         Flight of {t:.1} s ({n} samples), ended by {stop:?}. Timeline `{TIMELINE}` (s).\n\n\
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
         **Plots**: loads (bending moment at the load station), control (gimbal), bending \
         modes (q_i, mm at the nose), slosh (xi_k, mm), and tabs with the rest.",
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
    );
    rec.log_static(paths::ABOUT, &TextDocument::from_markdown(text))?;
    Ok(())
}

pub(super) fn log_vehicle(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    shapes: &EdgeShapes,
    flight: &Trajectory,
    o: &RecordOptions,
) -> Result<(), RecordError> {
    let samples = &flight.samples;
    let n = samples.len();
    let edges = &vehicle.grid.edges;
    let ne = edges.len();
    let a = o.deflection_scale;
    let len = vehicle.length_m;
    rec.log_static(paths::VEHICLE, &ViewCoordinates::ULB())?;

    // static: the undeformed outline and the marked stations
    let ost = outline_stations(vehicle);
    let os: Vec<f64> = ost.iter().map(|x| x.0).collect();
    rec.log_static(
        paths::OUTLINE_UNDEFORMED,
        &LineStrips3D::new([outline(vehicle, &os, &vec![0.0; os.len()])])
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

    // per sample
    let peak = samples
        .iter()
        .flat_map(|s| s.bending_moment_distribution_n_m.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1e-9);
    let t_max = samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.thrust_n))
        .max(1e-9);
    let nk = flight.slosh;
    let m_max = samples
        .iter()
        .flat_map(|s| s.slosh_mass_kg[..nk].iter())
        .fold(0.0f64, |m, x| m.max(*x))
        .max(1e-9);
    let slosh_r0 = 0.6 * vehicle.tanks.iter().map(|t| t.radius_m).fold(0.0, f64::max);

    let mut segments: Vec<[[f32; 3]; 2]> = Vec::with_capacity(n * (ne - 1));
    let mut seg_colors: Vec<Color> = Vec::with_capacity(n * (ne - 1));
    let mut outlines: Vec<Vec<[f32; 3]>> = Vec::with_capacity(n);
    let mut slosh_pos: Vec<[f32; 3]> = Vec::with_capacity(n * nk);
    let mut slosh_radii: Vec<Radius> = Vec::with_capacity(n * nk);
    let mut thrust = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut air = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut wind = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut air_labels = Vec::with_capacity(n);
    let mut wind_labels = Vec::with_capacity(n);
    for s in samples {
        let t = s.time_s;
        let u = shapes.deflection(vehicle, t, &s.modal_m[..flight.modes]);
        let y: Vec<f64> = u.iter().map(|x| a * x).collect();
        let m = &s.bending_moment_distribution_n_m;
        for j in 0..ne - 1 {
            segments.push([
                [edges[j] as f32, y[j] as f32, 0.0],
                [edges[j + 1] as f32, y[j + 1] as f32, 0.0],
            ]);
            let mj = match (m.get(j), m.get(j + 1)) {
                (Some(p), Some(q)) => 0.5 * (p + q),
                _ => 0.0,
            };
            seg_colors.push(moment_color(mj / peak));
        }
        outlines.push(outline(vehicle, &os, &interpolate_edges(&y, &ost)));
        for k in 0..nk {
            let phi: f64 = (0..flight.modes)
                .map(|i| lerp_snap(vehicle, t, |x| x.slosh[k].phi[i]) * s.modal_m[i])
                .sum();
            let yk = phi + s.slosh_m[k];
            slosh_pos.push([s.slosh_station_m[k] as f32, (a * yk) as f32, 0.0]);
            slosh_radii.push(Radius::new_scene_units(
                (slosh_r0 * (s.slosh_mass_kg[k] / m_max).max(0.0).cbrt()) as f32,
            ));
        }
        // thrust: T (cos psi, -sin psi), psi = delta - sigma (the engine turns with the
        // tail: the slope sigma turns it toward +y), drawn magnified
        let sigma: f64 = (0..flight.modes)
            .map(|i| lerp_snap(vehicle, t, |x| x.gimbal[i][1]) * s.modal_m[i])
            .sum();
        let psi = o.gimbal_angle_scale * s.gimbal_rad - a * sigma;
        let l = o.thrust_arrow_m * (s.thrust_n / t_max).max(0.0);
        let d = [l * psi.cos(), -l * psi.sin()];
        thrust.0.push([(-d[0]) as f32, (y[0] - d[1]) as f32, 0.0]);
        thrust.1.push([d[0] as f32, d[1] as f32, 0.0]);
        // the air-relative velocity from the nose, the wind beside the body at the CG
        let nose = [len, y[ne - 1]];
        let la = if s.airspeed_m_s > 1e-3 {
            o.air_velocity_arrow_m
        } else {
            0.0
        };
        let va = [la * s.alpha_total_rad.cos(), -la * s.alpha_total_rad.sin()];
        let kw = o.wind_arrow_s * s.wind_m_s;
        let w = [kw * s.theta_rad.cos(), -kw * s.theta_rad.sin()];
        air.0.push([nose[0] as f32, nose[1] as f32, 0.0]);
        air.1.push([va[0] as f32, va[1] as f32, 0.0]);
        wind.0.push([s.cg_station_m as f32, (-2.0 * r) as f32, 0.0]);
        wind.1.push([w[0] as f32, w[1] as f32, 0.0]);
        air_labels.push(format!(
            "air-relative {:.0} m/s, alpha {:+.2} deg",
            s.airspeed_m_s,
            s.alpha_total_rad.to_degrees()
        ));
        wind_labels.push(format!("wind {:.1} m/s", s.wind_m_s));
    }

    rec.log_static(
        paths::CENTRELINE,
        &LineStrips3D::update_fields().with_radii([Radius::new_ui_points(2.5)]),
    )?;
    let m = ne - 1;
    send_rows(rec, paths::CENTRELINE, samples, |r| {
        Ok(
            LineStrips3D::new(segments[r.start * m..r.end * m].iter().copied())
                .with_colors(seg_colors[r.start * m..r.end * m].iter().copied())
                .columns(std::iter::repeat_n(m, r.len()))?,
        )
    })?;
    rec.log_static(
        paths::OUTLINE,
        &LineStrips3D::update_fields()
            .with_radii([Radius::new_ui_points(1.2)])
            .with_colors([Color::from_rgb(200, 200, 200)]),
    )?;
    send_rows(rec, paths::OUTLINE, samples, |r| {
        Ok(LineStrips3D::new(outlines[r].iter()).columns_of_unit_batches()?)
    })?;
    if nk > 0 {
        let colors: Vec<Color> = (0..nk)
            .map(|k| match vehicle.tanks.get(k).map(|t| t.role) {
                Some(crate::vehicle::definition::PropellantRole::Oxidizer) => {
                    Color::from_rgb(120, 190, 255)
                }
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
        send_rows(rec, paths::SLOSH, samples, |r| {
            Ok(
                Points3D::new(slosh_pos[r.start * nk..r.end * nk].iter().copied())
                    .with_radii(slosh_radii[r.start * nk..r.end * nk].iter().copied())
                    .columns(std::iter::repeat_n(nk, r.len()))?,
            )
        })?;
    }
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
    send_rows(rec, paths::THRUST, samples, |r| {
        Ok(Arrows3D::from_vectors(thrust.1[r.clone()].iter().copied())
            .with_origins(thrust.0[r].iter().copied())
            .columns_of_unit_batches()?)
    })?;
    arrow_style(paths::AIR_VELOCITY, Color::from_rgb(80, 220, 120), None)?;
    send_rows(rec, paths::AIR_VELOCITY, samples, |r| {
        Ok(Arrows3D::from_vectors(air.1[r.clone()].iter().copied())
            .with_origins(air.0[r.clone()].iter().copied())
            .with_labels(air_labels[r].iter().map(String::as_str))
            .columns_of_unit_batches()?)
    })?;
    arrow_style(paths::WIND, Color::from_rgb(40, 200, 255), None)?;
    send_rows(rec, paths::WIND, samples, |r| {
        Ok(Arrows3D::from_vectors(wind.1[r.clone()].iter().copied())
            .with_origins(wind.0[r.clone()].iter().copied())
            .with_labels(wind_labels[r].iter().map(String::as_str))
            .columns_of_unit_batches()?)
    })?;
    Ok(())
}

pub(super) fn log_world(
    rec: &RecordingStream,
    profile: Option<&WindProfile>,
    flight: &Trajectory,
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
    send_rows(rec, paths::WORLD_VEHICLE, samples, |r| {
        Ok(Points3D::new(path[r].iter().copied()).columns_of_unit_batches()?)
    })?;
    let Some(p) = profile else {
        return Ok(());
    };
    // the in-plane wind as flown, against altitude, beside the pad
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
                .with_labels(
                    s.iter()
                        .map(|s| format!("W = {:.1} m/s at {:.0} m", s.wind_m_s, s.altitude_m)),
                )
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

pub(super) fn log_moment_along_body(
    rec: &RecordingStream,
    vehicle: &Vehicle,
    flight: &Trajectory,
    rigid: Option<&Trajectory>,
) -> Result<(), RecordError> {
    let st = &flight.load_stations_m;
    let len = vehicle.length_m;
    let nst = st.len();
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
    let peak = hi
        .iter()
        .chain(&lo)
        .filter(|x| x.is_finite())
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1.0);
    // 2-D: x = M k (the flight's peak spans half the length), y = -s (station up)
    let k = 0.5 * len / peak;
    let pt = |m: f64, s: f64| [(k * m) as f32, (-s) as f32];
    let strip =
        |m: &[f64]| -> Vec<[f32; 2]> { m.iter().zip(st).map(|(m, s)| pt(*m, *s)).collect() };
    let clean = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .map(|x| if x.is_finite() { *x } else { 0.0 })
            .collect()
    };
    rec.log_static(
        paths::MOMENT_ENVELOPE,
        &LineStrips2D::new([strip(&clean(&hi)), strip(&clean(&lo))])
            .with_colors([Color::from_rgb(130, 130, 130)])
            .with_radii([Radius::new_ui_points(1.0)])
            .with_labels(["envelope", ""])
            .with_draw_order(1.0),
    )?;
    // axes: the zero line, the moment scale, the load station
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
    let ls = flight.load_station_m;
    axes.push(vec![pt(-peak, ls), pt(peak, ls)]);
    labels.push((pt(peak, ls), format!("load station {ls:.1} m")));
    labels.push((pt(0.0, len), format!("nose, {len:.1} m")));
    labels.push((pt(0.0, 0.0), "gimbal, 0 m".to_string()));
    rec.log_static(
        paths::MOMENT_AXES,
        &LineStrips2D::new(axes)
            .with_colors([Color::from_rgb(90, 90, 90)])
            .with_radii([Radius::new_ui_points(0.75)])
            .with_draw_order(0.5),
    )?;
    rec.log_static(
        paths::MOMENT_LABELS,
        &Points2D::new(labels.iter().map(|(p, _)| *p))
            .with_labels(labels.iter().map(|(_, l)| l.as_str()))
            .with_colors([Color::from_rgb(170, 170, 170)])
            .with_radii([Radius::new_ui_points(1.5)]),
    )?;
    let per_sample =
        |path: &str, t: &Trajectory, color: Color, order: f32| -> Result<(), RecordError> {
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
                        .map(|s| strip(&s.bending_moment_distribution_n_m)),
                )
                .columns_of_unit_batches()?)
            })?;
            Ok(())
        };
    if let Some(r) = rigid {
        per_sample(paths::MOMENT_RIGID, r, Color::from_rgb(90, 150, 255), 2.0)?;
    }
    per_sample(
        paths::MOMENT_FLEXIBLE,
        flight,
        Color::from_rgb(255, 140, 30),
        3.0,
    )?;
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
            Points2D::new(s.iter().map(|s| pt(s.bending_moment_n_m, ls)))
                .with_labels(
                    s.iter()
                        .map(|s| format!("M = {}", moment_text(s.bending_moment_n_m))),
                )
                .columns_of_unit_batches()?,
        )
    })?;
    Ok(())
}
