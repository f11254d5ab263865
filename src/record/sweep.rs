//! The recording of a tuned-gust sweep (`sweep.rrd`): two heat maps of half-wavelength
//! against altitude, the peak dynamic increment and the peak bending moment at the load
//! station, each cell coloured by its value (dark blue smallest, yellow largest) with the
//! worst cell outlined, and the sweep's table as a text document.
//!
//! Entities: `sweep/dynamic_increment/{cells,worst,axes}` and
//! `sweep/bending_moment/{cells,worst,axes}` (static, 2-D: `cells` an image of one pixel
//! per cell, scaled to cells 10 wide and 6 high, column i the i-th half-wavelength, the
//! highest altitude on top), `sweep/table` (the printed report).

use crate::study::sweep::{Sweep, SweepCell};
use crate::units::UnitSystem;
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Tabs, TextDocumentView,
    Vertical,
};
use rerun::{Boxes2D, Color, Points2D, Radius, TextDocument};
use std::path::Path;

/// The width and height of a cell in the view's units.
const CELL: (f32, f32) = (10.0, 6.0);

/// The entity paths of `sweep.rrd`.
pub mod paths {
    /// The heat map of the peak dynamic increment.
    pub const DYNAMIC: &str = "sweep/dynamic_increment";
    /// The heat map of the peak bending moment.
    pub const MOMENT: &str = "sweep/bending_moment";
    /// The printed table.
    pub const TABLE: &str = "sweep/table";
}

/// A colour from dark blue (0) through teal and green to yellow (1), after matplotlib's
/// viridis at five stops.
fn viridis(x: f64) -> Color {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let x = x.clamp(0.0, 1.0);
    let i = STOPS.iter().position(|s| s.0 >= x).unwrap_or(4).max(1);
    let (a, b) = (STOPS[i - 1], STOPS[i]);
    let w = (x - a.0) / (b.0 - a.0);
    let c = |k: usize| (a.1[k] + w * (b.1[k] - a.1[k])).round() as u8;
    Color::from_rgb(c(0), c(1), c(2))
}

/// Logs one heat map under `base`: the cells of `s` coloured by |`value`| over the largest,
/// the worst outlined, the axes labelled.
fn heat_map(
    rec: &rerun::RecordingStream,
    base: &str,
    s: &Sweep,
    value: fn(&SweepCell) -> Option<f64>,
    worst: Option<usize>,
    scale: (f64, &str),
) -> Result<(), rerun::RecordingStreamError> {
    let (nh, na) = (
        s.options.half_wavelengths_m.len(),
        s.options.altitudes_m.len(),
    );
    let top = s
        .cells
        .iter()
        .filter_map(|c| value(c).map(f64::abs))
        .fold(0.0, f64::max)
        .max(1e-300);
    // one pixel per cell, drawn CELL wide and high: column i the i-th half-wavelength, the
    // highest altitude on the top row
    let at = |i: usize| ((i / na) as f32 * CELL.0, (na - 1 - i % na) as f32 * CELL.1);
    let mut rgb = vec![0u8; 3 * nh * na];
    for (i, c) in s.cells.iter().enumerate() {
        let colour = match value(c) {
            Some(v) => viridis(v.abs() / top),
            None => Color::from_rgb(90, 90, 90),
        };
        let [r, g, b, _] = colour.to_array();
        let px = 3 * ((na - 1 - i % na) * nh + i / na);
        rgb[px..px + 3].copy_from_slice(&[r, g, b]);
    }
    rec.log_static(
        format!("{base}/cells"),
        &rerun::Image::from_rgb24(rgb, [nh as u32, na as u32])
            .with_magnification_filter(rerun::components::MagnificationFilter::Nearest),
    )?;
    rec.log_static(
        format!("{base}/cells"),
        &rerun::Transform3D::from_scale([CELL.0, CELL.1, 1.0]),
    )?;
    if let Some(w) = worst {
        let v = value(&s.cells[w]).unwrap_or(0.0);
        rec.log_static(
            format!("{base}/worst"),
            &Boxes2D::from_mins_and_sizes([at(w)], [CELL])
                .with_colors([Color::from_rgb(230, 40, 40)])
                .with_radii([Radius::new_ui_points(2.0)])
                .with_labels([format!(
                    "worst: {:.0} {} (H {} m, {:.1} km)",
                    v.abs() * scale.0,
                    scale.1,
                    s.cells[w].half_wavelength_m,
                    s.cells[w].altitude_m / 1000.0
                )]),
        )?;
    }
    // the half-wavelengths below the columns, the altitudes left of the rows
    let mut pts = Vec::new();
    let mut labels = Vec::new();
    let bottom = na as f32 * CELL.1;
    for (i, h) in s.options.half_wavelengths_m.iter().enumerate() {
        pts.push(((i as f32 + 0.5) * CELL.0, bottom + 3.0));
        labels.push(format!("{h}"));
    }
    for (k, a) in s.options.altitudes_m.iter().enumerate() {
        pts.push((-6.0, (na - 1 - k) as f32 * CELL.1 + 0.5 * CELL.1));
        labels.push(format!("{:.1}", a / 1000.0));
    }
    pts.push((nh as f32 * CELL.0 * 0.5, bottom + 9.0));
    labels.push("half-wavelength H (m) across, gust centre altitude (km) up".into());
    // a point without a label left of the altitudes, so that the view's bounds hold their
    // labels whole
    pts.push((-14.0, 0.0));
    labels.push(String::new());
    // each label an entity of its own: the viewer hides the labels of a batch of many
    for (n, (p, l)) in pts.into_iter().zip(labels).enumerate() {
        rec.log_static(
            format!("{base}/axes/{n}"),
            &Points2D::new([p])
                .with_colors([Color::from_rgb(160, 160, 160)])
                .with_radii([Radius::new_ui_points(0.5)])
                .with_labels([l]),
        )?;
    }
    Ok(())
}

/// The layout: the two heat maps in tabs beside the table.
fn blueprint(s: &Sweep, units: UnitSystem) -> Blueprint {
    use crate::units::Quantity;
    let unit = units.label(Quantity::Moment);
    let title = |what: &str| {
        format!(
            "{what} at the load station ({unit}; {} m/s 1-cosine gust, {})",
            s.options.amplitude_m_s, s.profile
        )
    };
    Blueprint::new(
        Horizontal::new([
            Vertical::new([Tabs::new([
                Spatial2DView::new(title("peak dynamic increment M_flex - M_static-elastic"))
                    .with_origin(paths::DYNAMIC)
                    .into(),
                Spatial2DView::new(title("peak bending moment"))
                    .with_origin(paths::MOMENT)
                    .into(),
            ])
            .into()])
            .into(),
            TextDocumentView::new("the sweep")
                .with_origin(paths::TABLE)
                .into(),
        ])
        .with_column_shares([0.55, 0.45]),
    )
    .with_auto_views(false)
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

/// Writes `sweep.rrd` of `s` at `path` through [`super::write_stream`] (atomically, with its
/// checks of a full disk and an incomplete file), its values in `units`; `table` is the
/// printed report shown beside the heat maps.
pub fn save_sweep_recording(
    path: &Path,
    s: &Sweep,
    units: UnitSystem,
    table: &str,
) -> Result<(), super::RecordError> {
    use crate::units::Quantity;
    let scale = (
        units.factor(Quantity::Moment),
        units.label(Quantity::Moment),
    );
    let dest = super::Destinations {
        save: Some(path.to_path_buf()),
        ..super::Destinations::default()
    };
    let name = format!("tuned-gust sweep of {} through {}", s.vehicle, s.profile);
    let (s, table) = (s.clone(), table.to_string());
    super::write_stream(&dest, &name, move |rec| {
        blueprint(&s, units).send(rec, rerun::blueprint::BlueprintActivation::default())?;
        heat_map(
            rec,
            paths::DYNAMIC,
            &s,
            |c| c.peak_dynamic_increment_n_m,
            s.worst_dynamic_increment,
            scale,
        )?;
        heat_map(
            rec,
            paths::MOMENT,
            &s,
            |c| c.peak_bending_moment_n_m,
            s.worst_load,
            scale,
        )?;
        rec.log_static(
            paths::TABLE,
            &TextDocument::new(format!("```\n{table}```\n"))
                .with_media_type(rerun::MediaType::markdown()),
        )?;
        Ok(())
    })
}
