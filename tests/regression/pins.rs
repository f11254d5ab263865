//! Regression pins: figures measured once and held within a stated band, so that any
//! drift is seen (docs/verification.md, "Regression: pinned figures"). They are not
//! evidence that the figures are right; the verification tests are.

use crate::common::{peak, trail};
use lvwind::flight::{fly, FlightOptions};
use lvwind::vehicle::Vehicle;

#[test]
fn the_booster_flies_the_one_percent_design_wind() {
    // The design requirement behind the gimbal limit: the synthetic 1 % profile (300 ft/s
    // at 35,000 ft, 0.045 1/s below the peak) is flown, flexible and rigid, within the
    // gimbal's deflection limit and the model's 30-degree angle-of-attack bound.
    let v = Vehicle::default_booster();
    let p = trail("design-1pct.csv");
    for flexible in [true, false] {
        let mut o = FlightOptions::default();
        o.model.response = lvwind::flight::Response::dynamic(flexible, flexible);
        let t = fly(&v, Some(&p), &o).unwrap_or_else(|e| panic!("flexible {flexible}: {e}"));
        // the command (before the clamp) stays inside the limit: the limit is never hit
        let g = peak(&t, |s| s.gimbal_command_rad).abs();
        eprintln!(
            "1 % design wind (flexible {flexible}): peak gimbal command {:.2} deg, margin {:.2} deg",
            g.to_degrees(),
            (v.control.max_gimbal_rad - g).to_degrees()
        );
        assert!(
            g < v.control.max_gimbal_rad,
            "gimbal command {g} rad beyond the limit"
        );
        assert_eq!(t.stop, lvwind::flight::StopReason::ProfileTop);
    }
}

#[test]
fn table_i_is_pinned() {
    // The seed paper's Table I was the calibration target of the booster (its length, the
    // rate gain and trails F and G were set by it: docs/verification.md, "Calibration"), so
    // it cannot validate the model. It is kept as a regression check: each trail's bending
    // moment (of the paper's sign) within 5 % of the value measured after the P-delta change,
    // its time within 1 s and its dynamic amplification within 5 % of its value.
    // (trail, ft-lb, s, amplification)
    let pins = [
        ("C", -7.16e5, 64.6, 0.134),
        ("D", -3.07e5, 75.7, 0.132),
        ("E", -3.63e5, 57.4, 0.137),
        ("F", 2.68e5, 76.8, 0.148),
        ("G", 4.07e5, 80.6, 0.130),
    ];
    let v = Vehicle::default_booster();
    let rows = lvwind::study::table_rows(&v, None).unwrap();
    assert_eq!(rows.len(), pins.len());
    for (r, (trail, bm, t, amp)) in rows.iter().zip(pins) {
        let ratio = r.bending_moment_ft_lb / r.paper_bending_moment_ft_lb;
        eprintln!(
            "{}: {:.4e} ft-lb at {:.2} s (paper {:.2e} at {} s), ratio {ratio:.3}, amplification {:+.2} %",
            r.trail,
            r.bending_moment_ft_lb,
            r.time_s,
            r.paper_bending_moment_ft_lb,
            r.paper_time_s,
            100.0 * r.elastic_increment_fraction
        );
        assert_eq!(r.trail, trail);
        assert!(
            (r.bending_moment_ft_lb / bm - 1.0).abs() <= 0.05,
            "trail {trail}: {:.4e} ft-lb drifted from the pinned {bm:e}",
            r.bending_moment_ft_lb
        );
        assert!(
            (r.time_s - t).abs() <= 1.0,
            "trail {trail}: peak at {:.2} s, pinned {t} s",
            r.time_s
        );
        assert!(
            (r.elastic_increment_fraction / amp - 1.0).abs() <= 0.05,
            "trail {trail}: amplification {:.4} drifted from the pinned {amp}",
            r.elastic_increment_fraction
        );
    }
}
