//! Geometry of the vehicle view: mode shapes at the grid edges, the outline, colours
//! and scale marks.

use crate::numerics::lerp;
use crate::vehicle::Vehicle;
use rerun::Color;

/// The mode shapes phi_i at the grid edges of every snapshot of a vehicle, read once from
/// the snapshots' own beam solutions, and interpolated in time exactly as the flight
/// interpolates the snapshots ([`Vehicle::at`]).
#[derive(Debug, Clone)]
pub struct EdgeShapes {
    /// phi_i(s_j) per snapshot, indexed `[snapshot][mode][edge]`.
    shapes: Vec<Vec<Vec<f64>>>,
}

impl EdgeShapes {
    /// The shapes of `vehicle`'s snapshots at its grid edges, read off each snapshot's beam
    /// solution (no eigenproblem is solved).
    pub fn compute(vehicle: &Vehicle) -> EdgeShapes {
        let mut shapes = Vec::with_capacity(vehicle.snapshots.len());
        for snap in &vehicle.snapshots {
            let modes = &snap.beam_modes;
            shapes.push(
                (0..snap.modes)
                    .map(|i| {
                        vehicle
                            .grid
                            .edges
                            .iter()
                            .map(|&s| modes.shape(i, s))
                            .collect()
                    })
                    .collect(),
            );
        }
        EdgeShapes { shapes }
    }

    /// phi_i at the grid edges at time `t` (linear between snapshots), indexed `[mode][edge]`.
    pub fn at(&self, vehicle: &Vehicle, t: f64) -> Vec<Vec<f64>> {
        let (a, b, f) = vehicle.snapshot_pair(t);
        let index = |x: &crate::vehicle::Snapshot| {
            vehicle
                .snapshots
                .iter()
                .position(|s| std::ptr::eq(s, x))
                .expect("a snapshot of the vehicle")
        };
        let (ia, ib) = (index(a), index(b));
        self.shapes[ia]
            .iter()
            .zip(&self.shapes[ib])
            .map(|(pa, pb)| pa.iter().zip(pb).map(|(x, y)| lerp(*x, *y, f)).collect())
            .collect()
    }

    /// The elastic deflection u(s_j) = sum_i phi_i(s_j) q_i at the grid edges (m) at time
    /// `t` for the modal coordinates `q`.
    pub fn deflection(&self, vehicle: &Vehicle, t: f64, q: &[f64]) -> Vec<f64> {
        let phi = self.at(vehicle, t);
        let mut u = vec![0.0; vehicle.grid.edges.len()];
        for (shape, qi) in phi.iter().zip(q) {
            for (uj, p) in u.iter_mut().zip(shape) {
                *uj += p * qi;
            }
        }
        u
    }
}

/// Snapshot values interpolated at `t` the way the flight does ([`Vehicle::at`]), without
/// interpolating the rest of the vehicle.
pub(super) fn lerp_snap(
    vehicle: &Vehicle,
    t: f64,
    f: impl Fn(&crate::vehicle::Snapshot) -> f64,
) -> f64 {
    let (a, b, w) = vehicle.snapshot_pair(t);
    lerp(f(a), f(b), w)
}

/// Outline radius at station `s` (m): the cylinder, then the cone to the tip.
fn outline_radius(v: &Vehicle, s: f64) -> f64 {
    let r = 0.5 * v.diameter_m;
    let cone_base = v.length_m - v.nose_cone_length_m;
    if s <= cone_base || v.nose_cone_length_m <= 0.0 {
        r
    } else {
        r * ((v.length_m - s) / v.nose_cone_length_m).max(0.0)
    }
}

/// The outline of the body with the centreline at lateral positions `y` (drawn) over the
/// stations `s`: up one side, over the tip, down the other and across the base, with each
/// side offset along the local normal of the drawn centreline.
pub(super) fn outline(v: &Vehicle, s: &[f64], y: &[f64]) -> Vec<[f32; 3]> {
    let n = s.len();
    let normal = |j: usize| {
        let (a, b) = (j.saturating_sub(1), (j + 1).min(n - 1));
        let (dx, dy) = (s[b] - s[a], y[b] - y[a]);
        let l = dx.hypot(dy).max(1e-12);
        (-dy / l, dx / l)
    };
    let mut pts = Vec::with_capacity(2 * n + 1);
    for j in 0..n {
        let (nx, ny) = normal(j);
        let r = outline_radius(v, s[j]);
        pts.push([(s[j] + r * nx) as f32, (y[j] + r * ny) as f32, 0.0]);
    }
    for j in (0..n).rev() {
        let (nx, ny) = normal(j);
        let r = outline_radius(v, s[j]);
        pts.push([(s[j] - r * nx) as f32, (y[j] - r * ny) as f32, 0.0]);
    }
    pts.push(pts[0]);
    pts
}

/// The outline of a body deflected in both planes, as two silhouettes: the pitch plane's
/// ([`outline`] with the drawn pitch-plane centreline `y`, in the x-y plane) carried out of
/// that plane by the drawn yaw-plane centreline `z`, and the yaw plane's ([`outline`] of `z`,
/// in the x-z plane) carried by `y`; `y` and `z` at the stations `s`.
pub(super) fn outline_in_planes(
    v: &Vehicle,
    s: &[f64],
    y: &[f64],
    z: &[f64],
) -> [Vec<[f32; 3]>; 2] {
    let n = s.len();
    // the station of the k-th point of an outline: up one side, down the other, closed
    let station = |k: usize| {
        if k < n {
            k
        } else if k < 2 * n {
            2 * n - 1 - k
        } else {
            0
        }
    };
    let carried = |lateral: &[f64], other: &[f64], swap: bool| -> Vec<[f32; 3]> {
        outline(v, s, lateral)
            .into_iter()
            .enumerate()
            .map(|(k, p)| {
                let o = other[station(k)] as f32;
                if swap {
                    [p[0], o, p[1]]
                } else {
                    [p[0], p[1], o]
                }
            })
            .collect()
    };
    [carried(y, z, false), carried(z, y, true)]
}

/// The stations of the outline: the grid edges with the cone base inserted, and the
/// interpolation weights from the edges: (station, edge index j, weight of edge j + 1).
pub(super) fn outline_stations(v: &Vehicle) -> Vec<(f64, usize, f64)> {
    let e = &v.grid.edges;
    let cone_base = v.length_m - v.nose_cone_length_m;
    let mut out = Vec::with_capacity(e.len() + 1);
    for j in 0..e.len() {
        // every sixth edge is smooth enough for the outline (it follows the drawn
        // centreline, itself at every other edge), a sixth of the data
        if j % 6 == 0 || j + 1 == e.len() || (e[j] - cone_base).abs() < 1e-9 {
            out.push((e[j], j, 0.0));
        }
        if j + 1 < e.len() && e[j] < cone_base && cone_base < e[j + 1] {
            let f = (cone_base - e[j]) / (e[j + 1] - e[j]);
            if f > 1e-9 && f < 1.0 - 1e-9 {
                out.push((cone_base, j, f));
            }
        }
    }
    out
}

/// The grid edges the centreline is drawn through: every other edge, the last among them
/// (31 of the booster's 61; mode 3 has about four half-waves along the body, each then drawn
/// with seven or more points).
pub(super) fn centreline_nodes(edges: usize) -> Vec<usize> {
    let mut out: Vec<usize> = (0..edges).step_by(2).collect();
    if edges > 0 && out.last() != Some(&(edges - 1)) {
        out.push(edges - 1);
    }
    out
}

/// The coloured pieces of the drawn centreline: [`centreline_nodes`] in runs of three
/// (two drawn segments, four beam elements, a piece), each sharing its ends with its
/// neighbours; the last piece is shorter when the nodes do not divide evenly. The booster's
/// 61 edges make 15 pieces.
pub(super) fn centreline_pieces(edges: usize) -> Vec<Vec<usize>> {
    let nodes = centreline_nodes(edges);
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < nodes.len() {
        let end = (i + 2).min(nodes.len() - 1);
        out.push(nodes[i..=end].to_vec());
        i = end;
    }
    out
}

pub(super) fn interpolate_edges(values: &[f64], stations: &[(f64, usize, f64)]) -> Vec<f64> {
    stations
        .iter()
        .map(|&(_, j, f)| {
            if f == 0.0 {
                values[j]
            } else {
                lerp(values[j], values[j + 1], f)
            }
        })
        .collect()
}

/// Diverging colour of a bending moment: `x` = M / M_peak, blue (-1) through light grey (0)
/// to red (+1).
pub fn moment_color(x: f64) -> Color {
    let x = if x.is_finite() {
        x.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let grey = [215.0, 215.0, 215.0];
    let end = if x < 0.0 {
        [40.0, 100.0, 235.0]
    } else {
        [235.0, 45.0, 35.0]
    };
    let a = x.abs();
    let c = |k: usize| (grey[k] + a * (end[k] - grey[k])).round() as u8;
    Color::from_rgb(c(0), c(1), c(2))
}

/// A round step of about a fifth of `range`: 1, 2 or 5 times a power of ten.
pub(super) fn nice_step(range: f64) -> f64 {
    if !(range > 0.0) || !range.is_finite() {
        return 1.0;
    }
    let raw = range / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// A bending moment as text with a metric prefix: `-1.37 MN m`.
pub(super) fn moment_text(m: f64) -> String {
    let a = m.abs();
    if a >= 1e6 {
        format!("{:.2} MN m", m / 1e6)
    } else if a >= 1e3 {
        format!("{:.0} kN m", m / 1e3)
    } else {
        format!("{m:.0} N m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_shapes_match_the_snapshots() {
        let v = Vehicle::default_booster();
        let shapes = EdgeShapes::compute(&v);
        let n = v.grid.edges.len();
        for snap in &v.snapshots {
            let phi = shapes.at(&v, snap.time_s);
            assert_eq!(phi.len(), snap.modes);
            for i in 0..snap.modes {
                // normalized to 1 at the nose, and the gimbal value the flight uses
                assert!((phi[i][n - 1] - 1.0).abs() < 1e-9);
                assert!((phi[i][0] - snap.gimbal[i][0]).abs() < 1e-9);
                // the mean of two neighbouring edges is close to the stored midpoint value
                for j in 0..n - 1 {
                    let mean = 0.5 * (phi[i][j] + phi[i][j + 1]);
                    assert!(
                        (mean - snap.phi_mid[i][j]).abs() < 0.02,
                        "mode {i} segment {j}: {mean} vs {}",
                        snap.phi_mid[i][j]
                    );
                }
            }
        }
        // between snapshots: linear in time, as the flight interpolates
        let (a, b) = (&v.snapshots[1], &v.snapshots[2]);
        let t = 0.25 * a.time_s + 0.75 * b.time_s;
        let (pa, pb, pt) = (
            shapes.at(&v, a.time_s),
            shapes.at(&v, b.time_s),
            shapes.at(&v, t),
        );
        for j in 0..n {
            let want = 0.25 * pa[0][j] + 0.75 * pb[0][j];
            assert!((pt[0][j] - want).abs() < 1e-12);
        }
        // the deflection is the modal sum
        let q = [0.1, -0.02, 0.005];
        let u = shapes.deflection(&v, t, &q[..a.modes]);
        let want: f64 = (0..a.modes).map(|i| pt[i][n - 1] * q[i]).sum();
        assert!((u[n - 1] - want).abs() < 1e-12);
    }

    #[test]
    fn colours_scales_and_outline() {
        assert_eq!(centreline_nodes(5), vec![0, 2, 4]);
        assert_eq!(centreline_nodes(6), vec![0, 2, 4, 5]);
        assert_eq!(centreline_nodes(1), vec![0]);
        assert_eq!(centreline_pieces(5), vec![vec![0, 2, 4]]);
        assert_eq!(centreline_pieces(6), vec![vec![0, 2, 4], vec![4, 5]]);
        assert_eq!(centreline_pieces(61).len(), 15);
        assert!(centreline_pieces(1).is_empty());
        assert_eq!(moment_color(0.0), Color::from_rgb(215, 215, 215));
        assert_eq!(moment_color(-1.0), Color::from_rgb(40, 100, 235));
        assert_eq!(moment_color(2.0), Color::from_rgb(235, 45, 35));
        assert_eq!(moment_color(f64::NAN), moment_color(0.0));
        assert_eq!(nice_step(5.0), 1.0);
        assert_eq!(nice_step(4.0 * 1.37e6), 1e6);
        assert_eq!(moment_text(-1.37e6), "-1.37 MN m");
        let v = Vehicle::default_booster();
        let st = outline_stations(&v);
        let cone_base = v.length_m - v.nose_cone_length_m;
        assert!(st.iter().any(|s| (s.0 - cone_base).abs() < 1e-9));
        assert_eq!(st.last().unwrap().0, v.length_m);
        let s: Vec<f64> = st.iter().map(|x| x.0).collect();
        let o = outline(&v, &s, &vec![0.0; s.len()]);
        // closed, as wide as the vehicle, pointed at the nose
        assert_eq!(o.first(), o.last());
        let half = 0.5 * v.diameter_m as f32;
        assert!(o.iter().all(|p| p[1].abs() <= half + 1e-5));
        assert!(o
            .iter()
            .any(|p| (p[0] - v.length_m as f32).abs() < 1e-4 && p[1].abs() < 1e-5));
        // in both planes: each silhouette is its plane's outline, carried out of its plane
        // by the other plane's centreline at the point's station (a straight centreline
        // z = -0.02 s, y = 0: the pitch silhouette's points at x = s, z = -0.02 x; the yaw
        // silhouette's in the x-z plane, at y = 0)
        let zero = vec![0.0; s.len()];
        let z: Vec<f64> = s.iter().map(|x| -0.02 * x).collect();
        let [pitch, yaw] = outline_in_planes(&v, &s, &zero, &z);
        assert_eq!(pitch.len(), o.len());
        for (p, q) in pitch.iter().zip(&o) {
            assert_eq!((p[0], p[1]), (q[0], q[1]));
            assert!((p[2] + 0.02 * p[0]).abs() < 1e-5, "{p:?}");
        }
        let oz = outline(&v, &s, &z);
        for (p, q) in yaw.iter().zip(&oz) {
            assert_eq!([p[0], p[1], p[2]], [q[0], 0.0, q[1]]);
        }
        // and the other way round
        let [pitch, yaw] = outline_in_planes(&v, &s, &z, &zero);
        for (p, q) in yaw.iter().zip(&o) {
            assert_eq!((p[0], p[2]), (q[0], q[1]));
            assert!((p[1] + 0.02 * p[0]).abs() < 1e-5, "{p:?}");
        }
        assert!(pitch.iter().all(|p| p[2] == 0.0));
        assert_eq!(pitch.first(), pitch.last());
        assert_eq!(yaw.first(), yaw.last());
    }
}
