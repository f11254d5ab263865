//! The Rerun recording of a flight: the bending, the slosh and the wind together, for
//! inspection in the Rerun viewer.
//!
//! Everything here consumes a flown and summarized [`Study`](crate::study::Study) after the fact; nothing is
//! logged from inside the integrator, and nothing is analysed again: the shear layers and
//! warnings recorded are the summary's. [`record_flight`] logs a study into any
//! [`rerun::RecordingStream`]; [`write_recording`] builds the stream (file, spawned viewer,
//! running viewer), sends the default layout ([`blueprint`], by [`send_blueprint`]) with it and, for a file, writes
//! it atomically; [`save_recording`] is the file-only case.
//!
//! # What is recorded
//!
//! One timeline, [`TIMELINE`] (`flight_time`, a duration in seconds): the time series have
//! one row per sample, the vehicle, the moment along the body and the environment's marks
//! one per drawn sample ([`GEOMETRY_RATE_HZ`], [`focus`]). Every entity path is a constant
//! of [`paths`]. The layout opens on the flight's event ([`flight_focus`]): its stretch
//! selected, the plots around it, a vehicle view pinned at its instant.
//!
//! - **The vehicle in body axes** (`vehicle/...`, a 3-D view). The origin is the gimbal
//!   (station s = 0); x runs along the undeformed centreline to the nose (s = L) and is *up*
//!   on screen; y is x turned +90 degrees (docs/equations.md), to the *left* on screen, so at
//!   lift-off downrange is to the right. Lengths are in metres. The frame turns with the
//!   vehicle: the rigid attitude shows in the direction of the wind arrow, not in the body.
//!   - the deformed centreline u(s) = sum_i phi_i(s) q_i at every other grid edge (31 of
//!     the booster's 61), the shapes from [`EdgeShapes`], drawn in 15
//!     pieces coloured by the local bending moment (blue negative, red
//!     positive, full colour at the flight's peak |M|), with the lateral deflection
//!     multiplied by [`RecordOptions::deflection_scale`];
//!   - the outline (cylinder and nose cone) bent with the centreline (at every sixth grid
//!     edge and the cone base), and the undeformed
//!     outline as a faint reference;
//!   - the slosh masses at s_k, y_k = sum_i phi_i(s_k) q_i + xi_k (magnified like the
//!     deflection), their radii growing as the cube root of the slosh mass;
//!   - the thrust as an arrow whose tip is the gimbal, along T (cos psi, -sin psi) with
//!     psi = delta - sigma, the gimbal angle delta multiplied by
//!     [`RecordOptions::gimbal_angle_scale`] and the elastic slope sigma at the gimbal by the
//!     deflection scale (so the thrust line stays true to the drawn centreline); its length
//!     is proportional to the thrust;
//!   - the velocity relative to the air, along (cos alpha_t, -sin alpha_t), from the nose,
//!     of a fixed length ([`RecordOptions::air_velocity_arrow_m`]) and labelled with the
//!     airspeed and alpha_t; the wind at the vehicle, W (cos theta, -sin theta), from beside
//!     the body at the CG station, W times [`RecordOptions::wind_arrow_s`] long. Both angles
//!     are true (not magnified); the values are those of the reference point (the CG).
//! - **The environment** (`world/...`, a 3-D view, X downrange, Z up, metres): the
//!   trajectory, the vehicle's position, the in-plane wind profile as flown (the profile's
//!   wind reduced by the flight's wind mode and scale) as a line and arrows against altitude
//!   beside the pad, static, and an arrow and a line marking the vehicle's current altitude
//!   on it.
//! - **The bending moment along the body** (`loads_along_body/...`, a 2-D view with the
//!   station up, as in the vehicle view, and the moment across): the flexible distribution
//!   at each sample, the rigid one when flown, the flight's envelope (static), the load
//!   station and labelled scales.
//! - **The margin of safety along the body** (`margins_along_body/...`, a 2-D view beside
//!   the moment, for a vehicle with allowables): at 10 Hz the smallest margin of the body
//!   indicators at every third station ([`crate::analysis::margins_along_body`]), green where
//!   it is at least zero and red where it is negative, from -1 to +4 across, with the section
//!   boundaries (static).
//! - **Time series** (`plots/...`): one entity a series, sent as columns, each named, with
//!   its unit, and coloured by a static `SeriesLines`. Lengths in metres except the modal and
//!   slosh coordinates (millimetres), angles in degrees, the rest SI. When the flight carries
//!   its decomposition ([`crate::analysis::decompose`]), the static-aeroelastic reference's moment
//!   at the station beside the flexible and rigid ones, and the dynamic increment
//!   M_flex - M_static-elastic with its envelope (+ and -) and the slosh contribution
//!   (`plots/loads/dynamic_increment/...`, a tab of its own).
//! - **Shear layers and warnings** (`marks.rs`): the profile's significant shear layers
//!   ([`crate::analysis::inspect`]) as thick strips on the wind profile of the environment view, a
//!   marker at each crossing on the bending-moment and q1 plots, and a text log (`events`)
//!   with one entry per crossing (its response) and per warning ([`crate::analysis::assess`]), at its
//!   time, so that scrubbing to a layer shows what it did.
//! - `about`: a short text that says all this in the viewer.
//!
//! # Flown in both planes
//!
//! A flight in both planes (the vector wind, [`crate::wind::WindMode::Vector`]: its samples
//! carry [`crate::flight::YawSample`]) records all of the above and its yaw plane; a flight
//! in the pitch plane alone records none of this. In the vehicle view z is the yaw-normal
//! axis n_y (the body axes (x_b, n_p, n_y) right-handed; at lift-off n_y is -Y, to the right
//! of the flight azimuth):
//! - the centreline and the outline are deflected along z by u_y(s) = sum_i phi_i(s) r_i,
//!   magnified as the pitch plane's; the outline is drawn as two silhouettes, the pitch
//!   plane's and the yaw plane's; the slosh masses are displaced along z by
//!   sum_i phi_i(s_k) r_i + eta_k; the centreline is coloured by the resultant
//!   |(M_pitch, M_yaw)| (light grey at zero to red at the flight's peak along the body);
//! - the thrust is turned through both planes' angles as the flight turns it, the
//!   air-relative velocity through alpha and the sideslip beta, the wind arrow is the
//!   flight frame's (W, W_c, 0) in body axes;
//! - the resultant moment at the load station is an arrow across the body
//!   (`vehicle/resultant_moment`): (0, M_pitch, M_yaw) from the drawn centreline,
//!   [`RecordOptions::resultant_moment_arrow_m`] long at the flight's peak there, labelled
//!   with |M| and its direction atan2(M_yaw, M_pitch);
//! - the nose's drawn deflection in each plane (`vehicle/nose_deflection`): from the
//!   undeformed nose an arrow along y (the pitch plane's), then one along z (the yaw
//!   plane's), labelled with the true deflections.
//!
//! The world view marks X and Y at the pad (`world/axes`); the trajectory leaves the X-Z
//! plane by the crossrange Y and the wind
//! profile is drawn as the vector (W, W_c) at each altitude (tailwind along X, crosswind
//! along Y). The moment along the body adds the yaw plane's distribution, the resultant's
//! and its envelope, and the resultant at the load station with its direction. The time
//! series add the crossrange, the sideslip and alpha_T (lines 3 and 4 of the angles of
//! attack), the yaw moment and the resultant at the load station and the resultant's
//! direction, the gimbal's yaw angle and command (lines 2 and 3 of the gimbal), the yaw
//! attitude, the yaw plane's modes r_i and slosh eta_k, and the crosswind (each path in
//! [`paths`]). The vehicle at the time cursor is shown square-on to each plane side by side,
//! the vehicle at the event and the world obliquely, so that both planes show.

pub mod compare;
mod flight;
pub mod focus;
mod geometry;
mod layout;
mod marks;
mod options;
pub mod paths;
mod scene;
mod series;
mod stability;
mod sweep;
mod write;

pub use flight::record_flight;
pub use focus::{flight_focus, Focus, GEOMETRY_RATE_HZ};
pub use geometry::{moment_color, EdgeShapes};
pub use layout::{
    blueprint, pinned_vehicle_title, send_blueprint, send_layout, yaw_plane_vehicle_title,
    ViewTimes,
};
pub use marks::crossing_text;
pub use options::{
    Destinations, RecordError, RecordOptions, RecordSummary, APPLICATION_ID, TIMELINE,
};
pub use series::CHUNK_ROWS;
pub use stability::{
    record_stability, save_stability_recording, send_stability_blueprint, stability_blueprint,
    stability_focus,
};
pub use sweep::save_sweep_recording;
pub use write::{check_viewer_url, save_recording, write_recording, write_stream, LogFn};
