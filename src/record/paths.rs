//! Every entity path of the recording, in one place.

/// Root of the vehicle in body axes (origin at the gimbal, x to the nose).
pub const VEHICLE: &str = "vehicle";
/// The deformed centreline, one segment per beam element, coloured by bending moment.
pub const CENTRELINE: &str = "vehicle/centreline";
/// The outline (cylinder and cone), bent with the centreline.
pub const OUTLINE: &str = "vehicle/outline";
/// The undeformed outline (static, faint).
pub const OUTLINE_UNDEFORMED: &str = "vehicle/outline_undeformed";
/// The slosh masses at their displaced positions.
pub const SLOSH: &str = "vehicle/slosh";
/// The thrust of the gimbaled engine.
pub const THRUST: &str = "vehicle/thrust";
/// The velocity relative to the air.
pub const AIR_VELOCITY: &str = "vehicle/air_velocity";
/// The wind at the vehicle.
pub const WIND: &str = "vehicle/wind";
/// Marked stations: load station, gyros (static).
pub const STATIONS: &str = "vehicle/stations";
/// Flown in both planes: the resultant bending moment at the load station as an arrow
/// across the body, (M_pitch, M_yaw) along (y, z), labelled with |M| and its direction.
pub const RESULTANT_MOMENT: &str = "vehicle/resultant_moment";
/// Flown in both planes: the nose's drawn deflection in each plane, as two arrows from
/// the undeformed nose: the pitch plane's along y, then the yaw plane's along z.
pub const NOSE_DEFLECTION: &str = "vehicle/nose_deflection";

/// Root of the world frame (X downrange, Z up).
pub const WORLD: &str = "world";
/// The trajectory (static).
pub const TRAJECTORY: &str = "world/trajectory";
/// Flown in both planes: the X (downrange) and Y (crossrange) axes at the pad (static).
pub const WORLD_AXES: &str = "world/axes";
/// The vehicle's position.
pub const WORLD_VEHICLE: &str = "world/vehicle";
/// The in-plane wind profile against altitude, as a line (static).
pub const WIND_PROFILE: &str = "world/wind_profile";
/// The in-plane wind profile as arrows (static).
pub const WIND_PROFILE_ARROWS: &str = "world/wind_profile/arrows";
/// The wind at the vehicle's current altitude, on the profile.
pub const WIND_PROFILE_MARK: &str = "world/wind_profile/at_vehicle";
/// A line from the profile to the vehicle at its current altitude.
pub const ALTITUDE_MARK: &str = "world/altitude_mark";
/// The significant shear layers on the wind profile (static).
pub const SHEAR_LAYERS: &str = "world/wind_profile/shear_layers";
/// Markers at the shear-layer crossings on the bending-moment plot (N m).
pub const BENDING_MOMENT_LAYERS: &str = "plots/loads/bending_moment/layer_crossings";
/// Markers at the shear-layer crossings on the modes plot (q1, mm).
pub const MODE_LAYERS: &str = "plots/modes/layer_crossings";
/// Text log of the shear-layer crossings and the warnings, at their times.
pub const EVENTS: &str = "events";

/// Root of the margin of safety along the body (2-D).
pub const MARGINS_ALONG_BODY: &str = "margins_along_body";
/// The margin of safety along the body at the drawn samples, one strip per run of one sign.
pub const MARGIN_ALONG_BODY: &str = "margins_along_body/margin";
/// Its axes (static).
pub const MARGIN_AXES: &str = "margins_along_body/axes";
/// Its axes' labels (static).
pub const MARGIN_LABELS: &str = "margins_along_body/labels";
/// Root of the bending moment along the body (2-D).
pub const LOADS_ALONG_BODY: &str = "loads_along_body";
/// The flexible vehicle's distribution at each sample.
pub const MOMENT_FLEXIBLE: &str = "loads_along_body/flexible";
/// The rigid vehicle's distribution at each sample.
pub const MOMENT_RIGID: &str = "loads_along_body/rigid";
/// The envelope of the flexible distribution over the flight (static).
pub const MOMENT_ENVELOPE: &str = "loads_along_body/envelope";
/// Axes, scale marks and the load station (static).
pub const MOMENT_AXES: &str = "loads_along_body/axes";
/// Scale labels (static).
pub const MOMENT_LABELS: &str = "loads_along_body/labels";
/// The value at the load station, labelled.
pub const MOMENT_AT_STATION: &str = "loads_along_body/at_station";
/// Flown in both planes: the yaw plane's distribution M_yaw(s) at each drawn sample.
pub const MOMENT_YAW: &str = "loads_along_body/yaw";
/// Flown in both planes: the resultant |(M_pitch, M_yaw)|(s) at each drawn sample.
pub const MOMENT_RESULTANT: &str = "loads_along_body/resultant";
/// Flown in both planes: the envelope of the resultant over the flight (static).
pub const MOMENT_RESULTANT_ENVELOPE: &str = "loads_along_body/resultant_envelope";
/// Flown in both planes: the resultant at the load station, labelled with its direction.
pub const RESULTANT_AT_STATION: &str = "loads_along_body/resultant_at_station";

/// Root of the time series.
pub const PLOTS: &str = "plots";
/// Altitude (m).
pub const ALTITUDE: &str = "plots/flight/altitude";
/// Mach number.
pub const MACH: &str = "plots/flight/mach";
/// Dynamic pressure (Pa).
pub const DYNAMIC_PRESSURE: &str = "plots/flight/dynamic_pressure";
/// Flown in both planes: crossrange Y (m, to the left of the flight azimuth).
pub const CROSSRANGE: &str = "plots/flight/crossrange";
/// Angles of attack (deg): one entity, three lines ([`ALPHA`], [`ALPHA_WIND`],
/// [`ALPHA_TOTAL`]); flown in both planes, five ([`SIDESLIP`], [`ANGLE_OF_ATTACK_BOTH_PLANES`]).
pub const ANGLES_OF_ATTACK: &str = "plots/aero";
/// Rigid angle of attack alpha (deg).
pub const ALPHA: Line = Line::of(ANGLES_OF_ATTACK, 0);
/// Wind-induced angle of attack alpha_w (deg).
pub const ALPHA_WIND: Line = Line::of(ANGLES_OF_ATTACK, 1);
/// Total angle of attack (deg).
pub const ALPHA_TOTAL: Line = Line::of(ANGLES_OF_ATTACK, 2);
/// Flown in both planes: the sideslip beta, the yaw plane's angle of the air (deg).
pub const SIDESLIP: Line = Line::of(ANGLES_OF_ATTACK, 3);
/// Flown in both planes: the total angle of attack of both planes
/// alpha_T = atan2(|(v_a, w_a)|, u_a) (deg).
pub const ANGLE_OF_ATTACK_BOTH_PLANES: Line = Line::of(ANGLES_OF_ATTACK, 4);
/// q alpha (Pa deg).
pub const Q_ALPHA: &str = "plots/loads/q_alpha";
/// Bending moments at the load station.
pub const BENDING_MOMENT: &str = "plots/loads/bending_moment";
/// Bending moment at the load station, flexible, force summation (N m).
pub const BENDING_MOMENT_FLEXIBLE: &str = "plots/loads/bending_moment/flexible";
/// Bending moment at the load station, flexible, mode-displacement check (N m).
pub const BENDING_MOMENT_MODAL: &str = "plots/loads/bending_moment/mode_displacement";
/// Bending moment at the load station, rigid comparison (N m).
pub const BENDING_MOMENT_RIGID: &str = "plots/loads/bending_moment/rigid";
/// Bending moment at the load station, static-aeroelastic reference (N m).
pub const BENDING_MOMENT_STATIC_ELASTIC: &str = "plots/loads/bending_moment/static_elastic";
/// Flown in both planes: the yaw plane's bending moment at the load station M_yaw, by force
/// summation (N m).
pub const BENDING_MOMENT_YAW: &str = "plots/loads/bending_moment/yaw";
/// Flown in both planes: the resultant bending moment at the load station
/// |(M_pitch, M_yaw)| (N m).
pub const BENDING_MOMENT_RESULTANT: &str = "plots/loads/bending_moment/resultant";
/// Flown in both planes: the direction of the resultant at the load station,
/// atan2(M_yaw, M_pitch) (deg from the pitch plane's positive moment toward the yaw plane's).
pub const RESULTANT_DIRECTION: &str = "plots/loads/resultant_direction";
/// The dynamic increment at the load station, M_flex - M_static-elastic, its envelope and
/// the slosh part (N m), flown in both planes the yaw plane's increment: one entity, four
/// or five lines.
pub const DYNAMIC_INCREMENT: &str = "plots/loads/dynamic_increment";
/// The smallest margin of safety of each sample, of any indicator and station (for a
/// vehicle with allowables).
pub const MINIMUM_MARGIN: &str = "plots/loads/minimum_margin_of_safety";
/// The dynamic increment M_flex - M_static-elastic (N m).
pub const DYNAMIC_INCREMENT_VALUE: Line = Line::of(DYNAMIC_INCREMENT, 0);
/// Its envelope, + (N m).
pub const DYNAMIC_INCREMENT_ENVELOPE_UPPER: Line = Line::of(DYNAMIC_INCREMENT, 1);
/// Its envelope, - (N m).
pub const DYNAMIC_INCREMENT_ENVELOPE_LOWER: Line = Line::of(DYNAMIC_INCREMENT, 2);
/// The slosh contribution to the station moment (N m).
pub const SLOSH_MOMENT: Line = Line::of(DYNAMIC_INCREMENT, 3);
/// Flown in both planes: the yaw plane's dynamic increment at the load station,
/// M_flex - M_static-elastic of its moment (N m).
pub const YAW_DYNAMIC_INCREMENT: Line = Line::of(DYNAMIC_INCREMENT, 4);
/// Attitude and its command (deg): one entity, two lines.
pub const ATTITUDE: &str = "plots/control/attitude";
/// Attitude theta (deg).
pub const THETA: Line = Line::of(ATTITUDE, 0);
/// Attitude command theta_c (deg).
pub const THETA_COMMAND: Line = Line::of(ATTITUDE, 1);
/// Gimbal angle and the autopilot's command (deg): one entity, two lines; flown in both
/// planes, four (the yaw axis's, [`GIMBAL_YAW_ANGLE`] and [`GIMBAL_YAW_COMMAND`]).
pub const GIMBAL: &str = "plots/control/gimbal";
/// Gimbal angle delta (deg).
pub const GIMBAL_ANGLE: Line = Line::of(GIMBAL, 0);
/// Autopilot command beta_c (deg).
pub const GIMBAL_COMMAND: Line = Line::of(GIMBAL, 1);
/// Flown in both planes: the gimbal's yaw angle delta_y (deg).
pub const GIMBAL_YAW_ANGLE: Line = Line::of(GIMBAL, 2);
/// Flown in both planes: the yaw autopilot's command (deg).
pub const GIMBAL_YAW_COMMAND: Line = Line::of(GIMBAL, 3);
/// Flown in both planes: the yaw attitude psi (deg, the body axis turned toward -Y).
pub const YAW_ATTITUDE: &str = "plots/control/yaw_attitude";
/// Modal coordinates q_i (mm at the nose): one entity, a line per mode ([`mode`]).
pub const MODES: &str = "plots/modes";
/// Slosh coordinates xi_k (mm): one entity, a line per slosh mass ([`slosh`]).
pub const SLOSH_PLOTS: &str = "plots/slosh";
/// Flown in both planes: the yaw plane's modal coordinates r_i (mm at the nose): one
/// entity, a line per mode ([`yaw_mode`]).
pub const YAW_MODES: &str = "plots/yaw_modes";
/// Flown in both planes: the yaw plane's slosh coordinates eta_k (mm): one entity, a line
/// per slosh mass ([`yaw_slosh`]).
pub const YAW_SLOSH_PLOTS: &str = "plots/yaw_slosh";
/// Wind at the vehicle (m/s): the in-plane wind W; flown in both planes, two lines (W at
/// instance 0, [`CROSSWIND`]).
pub const WIND_AT_VEHICLE: &str = "plots/wind/at_vehicle";
/// Flown in both planes: the crosswind at the vehicle W_c (m/s, along +Y), line 1 of
/// [`WIND_AT_VEHICLE`].
pub const CROSSWIND: Line = Line::of(WIND_AT_VEHICLE, 1);
/// Explanatory text.
pub const ABOUT: &str = "about";

/// The line of modal coordinate `i` (0-based): instance `i` of [`MODES`].
pub fn mode(i: usize) -> Line {
    Line::of(MODES, i)
}

/// The line of slosh coordinate `k` (0-based): instance `k` of [`SLOSH_PLOTS`].
pub fn slosh(k: usize) -> Line {
    Line::of(SLOSH_PLOTS, k)
}

/// The line of the yaw plane's modal coordinate r_i, `i` 0-based: instance `i` of
/// [`YAW_MODES`].
pub fn yaw_mode(i: usize) -> Line {
    Line::of(YAW_MODES, i)
}

/// The line of the yaw plane's slosh coordinate eta_k, `k` 0-based: instance `k` of
/// [`YAW_SLOSH_PLOTS`].
pub fn yaw_slosh(k: usize) -> Line {
    Line::of(YAW_SLOSH_PLOTS, k)
}

/// One line of a time-series entity that holds several: the entity, and the line's place
/// (instance) in every row's batch of scalars. Lines of one plot that share the flight's
/// samples share an entity, so that the recording stores their times once (a series costs
/// about 22 bytes a sample on its own, 8 beside others).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Line {
    /// The entity path.
    pub entity: &'static str,
    /// The instance index in each row.
    pub instance: usize,
}

impl Line {
    /// Instance `instance` of `entity`.
    pub const fn of(entity: &'static str, instance: usize) -> Line {
        Line { entity, instance }
    }
}
