//! Appendix "The Cassini states" of the paper: `fig:cs`, the left-hand side of `equ:csavant`,
//! (α/(2Ω̇)) sin 2ε + sin(I + ε), against the obliquity ε for α/Ω̇ = −100 (left panel) and −1.3
//! (right panel) with I = 0.01 rad, the Cassini states being its roots.
//!
//! The figure is a pure function of the three numbers stated in its caption; it needs no
//! orbital input. The curve and the labelled roots come from
//! [`crate::analytic::cassini::figure_cassini_states`]; this module only shapes them into an
//! [`Artifact`] (two panels, roots marked, and a small table of the roots).

use crate::analytic::cassini::{figure_cassini_states, CassiniCurve};
use crate::analytic::AnalyticError;
use crate::paper::artifact::{Artifact, Figure, Panel, PanelFrame, Section, Series, TableRows};

/// Grid points per panel of `fig:cs` (the curve is smooth; 1201 points resolve it far beyond
/// the printed resolution).
pub const CASSINI_FIGURE_SAMPLES: usize = 1201;

/// Title of a panel: the ratio and inclination it is drawn for.
fn panel_title(curve: &CassiniCurve) -> String {
    format!(
        "α/(dΩ/dt) = {}, I = {} rad",
        curve.precession_ratio, curve.inclination_rad
    )
}

/// One panel of `fig:cs`: the curve, then one marked point per Cassini state.
fn cassini_panel(curve: &CassiniCurve) -> Panel {
    let mut series = vec![Series::line(
        "left side of the Cassini-state equation",
        curve.obliquity_rad.clone(),
        curve.value.clone(),
    )];
    series.extend(curve.states.iter().map(|&(state, obliquity_rad)| {
        Series::points(format!("state {state}"), vec![obliquity_rad], vec![0.0])
    }));
    Panel {
        title: panel_title(curve),
        x_label: "obliquity ε (rad)".into(),
        y_label: "(α/(2 dΩ/dt)) sin 2ε + sin(I + ε)".into(),
        series,
        frame: PanelFrame::Axes,
    }
}

/// The artifact `fig:cs`: two panels (α/Ω̇ = −100 and −1.3, I = 0.01 rad) and the table of the
/// roots (ε of each state, in the plotted window and in degrees).
pub fn figure_cassini_states_artifact() -> Result<Artifact, AnalyticError> {
    let curves = figure_cassini_states(CASSINI_FIGURE_SAMPLES)?;
    let mut artifact = Artifact::new(
        "fig:cs",
        "Locations of the Cassini states (equ:csavant)",
        Section::Appendix,
    );
    // One panel per row, at the full width of the page, so that the four roots of the narrow
    // −1.3 curve stand apart.
    artifact.figure = Some(Figure {
        panels: curves.iter().map(cassini_panel).collect(),
        columns: 1,
    });
    let rows = curves
        .iter()
        .flat_map(|curve| {
            curve.states.iter().map(move |&(state, obliquity_rad)| {
                vec![
                    format!("{}", curve.precession_ratio),
                    format!("{}", curve.inclination_rad),
                    format!("{state}"),
                    format!("{obliquity_rad:.12}"),
                    format!("{:.9}", obliquity_rad.to_degrees()),
                ]
            })
        })
        .collect();
    artifact.table = Some(TableRows {
        header: [
            "α/Ω̇",
            "I (rad)",
            "state",
            "obliquity ε (rad)",
            "obliquity ε (deg)",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    artifact.note(
        "Roots found by bracketing the extrema of the left side of equ:csavant and bisecting to adjacent doubles; \
         states ordered 1, 4, 3, 2 from left to right, as in the caption.",
    );
    Ok(artifact)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::cassini::cassini_equation;

    #[test]
    fn figure_has_two_panels_with_four_marked_roots_of_the_cassini_equation() {
        let artifact = figure_cassini_states_artifact().unwrap();
        let figure = artifact.figure.as_ref().unwrap();
        assert_eq!(figure.panels.len(), 2);
        for (panel, ratio) in figure.panels.iter().zip([-100.0, -1.3]) {
            let marked: Vec<&Series> = panel.series.iter().filter(|s| s.is_markers()).collect();
            let names: Vec<&str> = marked.iter().map(|s| s.name.as_str()).collect();
            assert_eq!(names, ["state 1", "state 4", "state 3", "state 2"]);
            for s in marked {
                // Each marked point is a root of equ:csavant (scaled by 1 + |r|, see analytic::cassini).
                let residual = cassini_equation(s.x[0], ratio, 0.01);
                assert!(
                    residual.abs() / (1.0 + ratio.abs()) < 1e-14,
                    "{} residual {residual:e}",
                    s.name
                );
            }
            // The plotted curve is the left side of equ:csavant on its grid.
            let curve = &panel.series[0];
            for k in (0..curve.x.len()).step_by(97) {
                assert_eq!(curve.y[k], cassini_equation(curve.x[k], ratio, 0.01));
            }
        }
        assert_eq!(artifact.table.as_ref().unwrap().rows.len(), 8);
    }
}
