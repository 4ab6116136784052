//! `fig01` of the paper: a schematic of the three frames of the rotation model and of the
//! Andoyer angles that link them (section 3.1, `equ:passage`).
//!
//! The frames are placed by the model's own rotations ([`passage_matrix_classical`],
//! R3(−l) R1(−J) R3(−g) R1(−K) R3(−h) from the inertial frame to the body): R3(−h) turns e1 onto
//! the node N of the plane normal to the angular momentum G on the inertial plane, R1(−K) tilts
//! that plane by K about N, R3(−g) turns N onto the node N′ of the body's equator on it, R1(−J)
//! tilts the equator by J, and R3(−l) turns N′ onto the long axis f1. Each plane is drawn as its
//! unit circle, seen in an orthographic projection (the far halves dashed); each angle as an arc
//! between the two directions it separates. The angles are chosen for legibility, not taken from
//! a run (Janus' J and K are below a degree).

use crate::paper::artifact::{
    Artifact, Figure, Panel, PanelFrame, Section, Series, SeriesStyle, SketchStroke,
};
use crate::rotation::andoyer::{mat_mul, passage_matrix_classical, r1, r3, Mat3};

/// The angles of the drawing (degrees): chosen so that each arc and its label stand apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SketchAngles {
    pub h_deg: f64,
    pub k_deg: f64,
    pub g_deg: f64,
    pub j_deg: f64,
    pub l_deg: f64,
}

/// The angles drawn in `fig01`.
pub const FIG01_ANGLES: SketchAngles = SketchAngles {
    h_deg: 40.0,
    k_deg: 32.0,
    g_deg: 70.0,
    j_deg: 24.0,
    l_deg: 55.0,
};

/// Azimuth (from e1 towards e2) and elevation above the inertial plane of the viewer, degrees.
const VIEW_AZIMUTH_DEG: f64 = 20.0;
const VIEW_ELEVATION_DEG: f64 = 24.0;

/// Points per drawn circle.
const CIRCLE_POINTS: usize = 241;

type Vec3 = [f64; 3];

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn scaled(a: Vec3, k: f64) -> Vec3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

fn normalised(a: Vec3) -> Vec3 {
    scaled(a, 1.0 / dot(a, a).sqrt())
}

/// The axes of a frame in inertial coordinates: the rows of its inertial → frame matrix.
fn axes(m: &Mat3<f64>) -> [Vec3; 3] {
    [m[0], m[1], m[2]]
}

/// The frames of the drawing, each as its three axes in inertial coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SketchFrames {
    /// e1, e2, e3.
    pub inertial: [Vec3; 3],
    /// x along the node N of the G-plane on the inertial plane, z along G.
    pub node_frame: [Vec3; 3],
    /// x along the node N′ of the body equator on the G-plane, z along G (n1, n2, n3).
    pub momentum: [Vec3; 3],
    /// f1, f2, f3.
    pub body: [Vec3; 3],
}

/// The frames for the given angles, by the rotations of `equ:passage`.
pub fn sketch_frames(angles: SketchAngles) -> SketchFrames {
    let (h, k, g, j, l) = (
        angles.h_deg.to_radians(),
        angles.k_deg.to_radians(),
        angles.g_deg.to_radians(),
        angles.j_deg.to_radians(),
        angles.l_deg.to_radians(),
    );
    let identity = r3(0.0);
    let node = mat_mul(&r1(-k), &r3(-h));
    let momentum = mat_mul(&r3(-g), &node);
    SketchFrames {
        inertial: axes(&identity),
        node_frame: axes(&node),
        momentum: axes(&momentum),
        body: axes(&passage_matrix_classical(l, j, g, k, h)),
    }
}

/// Orthographic view: screen right, screen up, and the direction towards the viewer.
struct View {
    right: Vec3,
    up: Vec3,
    towards_viewer: Vec3,
}

impl View {
    fn new() -> Self {
        let (az, el) = (VIEW_AZIMUTH_DEG.to_radians(), VIEW_ELEVATION_DEG.to_radians());
        let towards_viewer = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
        let right = normalised(cross([0.0, 0.0, 1.0], towards_viewer));
        let up = cross(towards_viewer, right);
        View {
            right,
            up,
            towards_viewer,
        }
    }
    fn project(&self, p: Vec3) -> (f64, f64) {
        (dot(p, self.right), dot(p, self.up))
    }
}

fn sketch(name: impl Into<String>, points: &[(f64, f64)], stroke: SketchStroke, colour: usize) -> Series {
    Series {
        name: name.into(),
        x: points.iter().map(|p| p.0).collect(),
        y: points.iter().map(|p| p.1).collect(),
        style: SeriesStyle::Sketch { stroke, colour },
    }
}

/// Palette indices of the report's colours: black, blue, vermillion.
const INERTIAL_COLOUR: usize = 6;
const MOMENTUM_COLOUR: usize = 0;
const BODY_COLOUR: usize = 1;

/// The unit circle of the plane spanned by `a` and `b` (orthonormal), its near half solid and
/// its far half dashed.
fn circle(view: &View, a: Vec3, b: Vec3, name: &str, colour: usize) -> Vec<Series> {
    let mut runs: Vec<(bool, Vec<(f64, f64)>)> = vec![];
    for k in 0..CIRCLE_POINTS {
        let t = std::f64::consts::TAU * k as f64 / (CIRCLE_POINTS - 1) as f64;
        let p = [0, 1, 2].map(|i| a[i] * t.cos() + b[i] * t.sin());
        let near = dot(p, view.towards_viewer) >= 0.0;
        match runs.last_mut() {
            Some((side, points)) if *side == near => points.push(view.project(p)),
            _ => {
                // Each run starts where the previous one ended, so the circle stays closed.
                let mut points: Vec<(f64, f64)> = runs
                    .last()
                    .and_then(|r| r.1.last().copied())
                    .into_iter()
                    .collect();
                points.push(view.project(p));
                runs.push((near, points));
            }
        }
    }
    runs.into_iter()
        .map(|(near, points)| {
            let stroke = if near {
                SketchStroke::Solid
            } else {
                SketchStroke::Dashed
            };
            sketch(name, &points, stroke, colour)
        })
        .collect()
}

/// An arc of radius `radius` from direction `from` to direction `to` (the shorter way), and the
/// angle's name written beyond its middle.
fn angle_arc(view: &View, from: Vec3, to: Vec3, radius: f64, name: &str, colour: usize) -> Vec<Series> {
    let (from, to) = (normalised(from), normalised(to));
    let angle = dot(from, to).clamp(-1.0, 1.0).acos();
    let along = |t: f64| {
        // Spherical interpolation between the two unit vectors.
        let (wa, wb) = (((1.0 - t) * angle).sin(), (t * angle).sin());
        let s = angle.sin();
        [0, 1, 2].map(|i| (from[i] * wa + to[i] * wb) / s)
    };
    let points: Vec<(f64, f64)> = (0..=40)
        .map(|k| view.project(scaled(along(k as f64 / 40.0), radius)))
        .collect();
    let label = view.project(scaled(along(0.5), radius + 0.13));
    vec![
        sketch(format!("angle {name}"), &points, SketchStroke::Solid, colour),
        sketch(name, &[label], SketchStroke::Text, colour),
    ]
}

/// An axis from the origin to `length` along `direction`, with its name beyond the tip.
fn axis(view: &View, direction: Vec3, length: f64, name: &str, colour: usize, arrow: bool) -> Vec<Series> {
    let tip = view.project(scaled(direction, length));
    let label = view.project(scaled(direction, length + 0.12));
    let stroke = if arrow {
        SketchStroke::Arrow
    } else {
        SketchStroke::Solid
    };
    vec![
        sketch(format!("axis {name}"), &[(0.0, 0.0), tip], stroke, colour),
        sketch(name, &[label], SketchStroke::Text, colour),
    ]
}

/// The artifact `fig01`: the schematic alone (no regenerated value; the angles are drawn, not
/// computed from a run).
pub fn andoyer_figure_artifact() -> Artifact {
    let frames = sketch_frames(FIG01_ANGLES);
    let view = View::new();
    let [e1, e2, e3] = frames.inertial;
    let [node, node_in_plane, _] = frames.node_frame;
    let [body_node, _, momentum] = frames.momentum;
    let [f1, f2, f3] = frames.body;
    let mut series = vec![];
    series.extend(circle(&view, e1, e2, "inertial plane", INERTIAL_COLOUR));
    series.extend(circle(
        &view,
        node,
        node_in_plane,
        "plane normal to G",
        MOMENTUM_COLOUR,
    ));
    series.extend(circle(&view, f1, f2, "body equator", BODY_COLOUR));
    series.extend(axis(&view, e1, 1.35, "e₁", INERTIAL_COLOUR, true));
    series.extend(axis(&view, e2, 1.35, "e₂", INERTIAL_COLOUR, true));
    series.extend(axis(&view, e3, 1.45, "e₃", INERTIAL_COLOUR, true));
    series.extend(axis(&view, momentum, 1.45, "G", MOMENTUM_COLOUR, true));
    series.extend(axis(&view, f3, 1.45, "f₃", BODY_COLOUR, true));
    series.extend(axis(&view, f1, 1.3, "f₁", BODY_COLOUR, true));
    series.extend(axis(&view, node, 1.0, "N", MOMENTUM_COLOUR, false));
    series.extend(axis(&view, body_node, 1.0, "N′", BODY_COLOUR, false));
    series.extend(angle_arc(&view, e1, node, 0.42, "h", INERTIAL_COLOUR));
    series.extend(angle_arc(&view, node, body_node, 0.55, "g", MOMENTUM_COLOUR));
    series.extend(angle_arc(&view, body_node, f1, 0.7, "l", BODY_COLOUR));
    series.extend(angle_arc(&view, e3, momentum, 0.8, "K", MOMENTUM_COLOUR));
    series.extend(angle_arc(&view, momentum, f3, 1.05, "J", BODY_COLOUR));
    // A key of the three planes in two rows above the drawing, clear of it.
    let left = series
        .iter()
        .flat_map(|s| s.x.iter().copied())
        .fold(f64::INFINITY, f64::min);
    let top = series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .fold(f64::NEG_INFINITY, f64::max);
    for (slot, (name, colour)) in [
        ("inertial plane (e₁, e₂)", INERTIAL_COLOUR),
        ("plane normal to G", MOMENTUM_COLOUR),
        ("body equator (f₁, f₂)", BODY_COLOUR),
        ("far halves dashed", INERTIAL_COLOUR),
    ]
    .into_iter()
    .enumerate()
    {
        let (row, column) = (slot / 2, slot % 2);
        series.push(sketch(
            name,
            &[(left + 1.35 * column as f64, top + 0.32 - 0.15 * row as f64)],
            SketchStroke::KeyText,
            colour,
        ));
    }
    let mut art = Artifact::new("fig01", "The Andoyer variables", Section::Rotation);
    art.figure = Some(Figure {
        panels: vec![Panel {
            title: "Frames and angles of the Andoyer variables".into(),
            x_label: String::new(),
            y_label: String::new(),
            series,
            frame: PanelFrame::Schematic,
        }],
        columns: 1,
    });
    art
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_placed_by_the_angles_of_equ_passage() {
        let a = FIG01_ANGLES;
        let f = sketch_frames(a);
        let cos = |deg: f64| deg.to_radians().cos();
        let [_, _, e3] = f.inertial;
        let [node, _, g_from_node] = f.node_frame;
        let [body_node, _, g] = f.momentum;
        let [f1, _, f3] = f.body;
        // G is the same axis in both momentum frames; K between e3 and G, J between G and f3.
        assert!(g.iter().zip(&g_from_node).all(|(x, y)| (x - y).abs() < 1e-15));
        assert!((dot(e3, g) - cos(a.k_deg)).abs() < 1e-14);
        assert!((dot(g, f3) - cos(a.j_deg)).abs() < 1e-14);
        // N lies in the inertial plane at longitude h; g from N to N′ within the G-plane; l from
        // N′ to f1 within the equator; N′ lies in the equator.
        assert!(node[2].abs() < 1e-15 && (node[0] - cos(a.h_deg)).abs() < 1e-15);
        assert!((dot(node, body_node) - cos(a.g_deg)).abs() < 1e-14);
        assert!(dot(body_node, g).abs() < 1e-14 && dot(body_node, f3).abs() < 1e-14);
        assert!((dot(body_node, f1) - cos(a.l_deg)).abs() < 1e-14);
    }

    #[test]
    fn the_schematic_names_every_angle_and_frame() {
        let art = andoyer_figure_artifact();
        let figure = art.figure.as_ref().unwrap();
        let panel = &figure.panels[0];
        assert_eq!(panel.frame, PanelFrame::Schematic);
        let texts: Vec<&str> = panel
            .series
            .iter()
            .filter(|s| {
                matches!(
                    s.style,
                    SeriesStyle::Sketch {
                        stroke: SketchStroke::Text,
                        ..
                    }
                )
            })
            .map(|s| s.name.as_str())
            .collect();
        for name in ["h", "g", "l", "K", "J", "G", "e₃", "f₁", "f₃", "N", "N′"] {
            assert!(texts.contains(&name), "{name} is not written on fig01: {texts:?}");
        }
    }
}
