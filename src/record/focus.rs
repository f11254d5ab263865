//! The moment a recording opens on, and the rate at which it draws the vehicle.
//!
//! A Rerun file opens with its time cursor at the last time logged, where the flight has
//! ended and nothing happens; the 0.36 blueprint cannot move the cursor (shared notes,
//! "Where the viewer opens"). What it can set, and what every lvwind recording sets:
//! the time panel's selection on the event's stretch of flight, the plots' time axes
//! around it, and a second vehicle view whose visible time range is the event's instant,
//! so that the vehicle at the event is on screen whatever the cursor.

use crate::flight::{Sample, Trajectory};
use crate::study::Study;

/// The most vehicle drawings a second of flight gets in a single flight's recording (Hz):
/// above twice the third bending mode's frequency (9.4 Hz at lift-off, 16.3 Hz at 90 s for
/// the shipped booster), so that mode 3 is drawn without aliasing; the time series keep
/// every sample.
pub const GEOMETRY_RATE_HZ: f64 = 50.0;

/// Seconds of flight the plots show on each side of the event's stretch.
pub const PLOT_MARGIN_S: f64 = 10.0;

/// The moment a recording opens on.
#[derive(Debug, Clone, PartialEq)]
pub struct Focus {
    /// The instant the second vehicle view shows (s): a drawn sample's time.
    pub time_s: f64,
    /// The stretch of flight selected in the time panel (s).
    pub window_s: (f64, f64),
    /// What happens then, in words (the pinned view's title).
    pub what: String,
}

impl Focus {
    /// The plots' time range: the window with [`PLOT_MARGIN_S`] on each side, within
    /// `[0, end]`.
    pub fn plot_range_s(&self, end_s: f64) -> (f64, f64) {
        let a = (self.window_s.0 - PLOT_MARGIN_S).max(0.0);
        let b = (self.window_s.1 + PLOT_MARGIN_S).min(end_s.max(a));
        (a, b)
    }
}

/// The samples of `samples` (taken at `sample_rate_hz`) that the vehicle is drawn at:
/// every k-th, k = round(rate / [`GEOMETRY_RATE_HZ`]) (at least 1), the first among them.
pub fn drawn_samples(samples: &[Sample], sample_rate_hz: f64) -> Vec<Sample> {
    samples
        .iter()
        .step_by(geometry_stride(sample_rate_hz))
        .cloned()
        .collect()
}

/// `flight` with only its drawn samples ([`drawn_samples`]), for the per-sample geometry.
pub fn drawn(flight: &Trajectory) -> Trajectory {
    Trajectory {
        vehicle: flight.vehicle.clone(),
        profile: flight.profile.clone(),
        profile_top_m: flight.profile_top_m,
        options: flight.options.clone(),
        modes: flight.modes,
        slosh: flight.slosh,
        samples: drawn_samples(&flight.samples, flight.options.sample_rate_hz),
        stop: flight.stop,
        stats: flight.stats,
        load_stations_m: flight.load_stations_m.clone(),
        load_station_m: flight.load_station_m,
        static_on_trajectory: Vec::new(),
    }
}

/// The stride [`drawn_samples`] takes.
pub fn geometry_stride(sample_rate_hz: f64) -> usize {
    let k = (sample_rate_hz / GEOMETRY_RATE_HZ).round();
    if k.is_finite() && k >= 1.0 {
        k as usize
    } else {
        1
    }
}

/// The index of the sample of `samples` nearest `t` (s): the first of equally near ones, 0
/// for none.
pub fn nearest_sample(samples: &[Sample], t: f64) -> usize {
    samples
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1.time_s - t).abs().total_cmp(&(b.1.time_s - t).abs()))
        .map_or(0, |(i, _)| i)
}

/// The time of the sample nearest `t` (s) among every `stride`-th sample of `flight` (the
/// ones a recording draws), 0 for none.
pub fn nearest_drawn_time_at(flight: &Trajectory, stride: usize, t: f64) -> f64 {
    flight
        .samples
        .iter()
        .step_by(stride.max(1))
        .map(|s| s.time_s)
        .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
        .unwrap_or(0.0)
}

/// The time of the drawn sample of `flight` nearest `t` (s), drawn at the geometry rate.
pub fn nearest_drawn_time(flight: &Trajectory, t: f64) -> f64 {
    nearest_drawn_time_at(flight, geometry_stride(flight.options.sample_rate_hz), t)
}

/// The event a single flight's recording opens on: the shear-layer crossing with the
/// largest response (|dynamic increment|) in the study's layer inspection, in either plane
/// of a flight in both (the yaw plane's responses are its own table's,
/// [`crate::analysis::TwoPlaneSummary::yaw_layers`]), at the time of that response's peak,
/// its response window selected; without one (calm air, no significant layer, no
/// decomposition), the peak bending moment at the load station, +-2 s selected.
pub fn flight_focus(study: &Study) -> Focus {
    let flight = &study.flight;
    let yaw_layers = study
        .summary
        .two_plane
        .as_ref()
        .and_then(|t| t.yaw_layers.as_ref());
    let planes = [
        ("", study.summary.layers.as_ref()),
        ("yaw plane, ", yaw_layers),
    ];
    let strongest = planes
        .iter()
        .filter_map(|(plane, l)| Some((*plane, (*l)?)))
        .flat_map(|(plane, l)| l.layers.iter().map(move |r| (plane, r)))
        .filter_map(|(plane, r)| Some((plane, r, r.peak_increment_n_m?.abs(), r.window_s?)))
        // the first of equal responses: the pitch plane's before the yaw plane's
        .fold(None, |best: Option<(&str, _, f64, _)>, c| match best {
            Some(b) if b.2 >= c.2 => Some(b),
            _ => Some(c),
        });
    if let Some((plane, r, _, window)) = strongest {
        let t = r
            .peak_increment_time_s
            .or(r.crossing_time_s)
            .unwrap_or(0.5 * (window.0 + window.1));
        let t = nearest_drawn_time(flight, t);
        return Focus {
            time_s: t,
            window_s: window,
            what: format!(
                "{t:.2} s (strongest layer response, {plane}{:.0}-{:.0} m)",
                r.layer.bottom_m, r.layer.top_m
            ),
        };
    }
    let p = study.summary.peak_bending_moment_n_m;
    let t = nearest_drawn_time(flight, p.time_s);
    Focus {
        time_s: t,
        window_s: ((p.time_s - 2.0).max(0.0), p.time_s + 2.0),
        what: format!("{t:.2} s (peak bending moment)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stride_draws_at_most_the_geometry_rate() {
        assert_eq!(geometry_stride(100.0), 2);
        assert_eq!(geometry_stride(50.0), 1);
        assert_eq!(geometry_stride(20.0), 1);
        assert_eq!(geometry_stride(1000.0), 20);
        assert_eq!(geometry_stride(f64::NAN), 1);
    }

    #[test]
    fn the_plot_range_stays_inside_the_flight() {
        let f = Focus {
            time_s: 5.0,
            window_s: (3.0, 7.0),
            what: String::new(),
        };
        assert_eq!(f.plot_range_s(12.0), (0.0, 12.0));
        assert_eq!(f.plot_range_s(100.0), (0.0, 17.0));
    }
}
