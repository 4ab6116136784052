//! The catalog of what the paper prints: every table, figure and passage of numbers of the
//! text, in the paper's order, with the section that regenerates it and a caption saying what
//! it is regenerated from. The report lays the paper out in this order.

use crate::paper::artifact::Section;
use crate::params::Body;

/// One printed artifact of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entry {
    /// LaTeX label (`tab:smajan`, `fig:swap`) or `text:<topic>`.
    pub label: &'static str,
    pub section: Section,
    /// What is regenerated, and from what.
    pub caption: &'static str,
    /// The body every number of the artifact is about, for a table of one body (`tab:smajan`);
    /// `None` for an artifact of both or of neither (its rows may name the body).
    pub body: Option<Body>,
}

const fn entry(label: &'static str, section: Section, caption: &'static str) -> Entry {
    Entry {
        label,
        section,
        caption,
        body: None,
    }
}

impl Entry {
    /// The entry of a table of one body.
    const fn of(self, body: Body) -> Entry {
        Entry {
            body: Some(body),
            ..self
        }
    }
}

use Body::{Epimetheus, Janus};
use Section::*;

/// Everything the paper prints, in its order.
pub const PAPER_ORDER: &[Entry] = &[
    entry("text:introduction", OrbitalMotion, "The mass ratio of Janus to Epimetheus, from the GM of tab:param."),
    entry("tab:propmod", OrbitalMotion, "Frequency analysis (NAFF, equ:naff) of the osculating elements of the built-in N-body ephemeris over 1950–2050 sampled every 3 h: the proper modes, named by the element they dominate."),
    entry("tab:smajan", OrbitalMotion, "NAFF of the semi-major axis of Janus; each line named by its integer combination of the proper modes.").of(Janus),
    entry("tab:smaepim", OrbitalMotion, "NAFF of the semi-major axis of Epimetheus.").of(Epimetheus),
    entry("text:drift", OrbitalMotion, "Linear least-squares fits of e and I over the century."),
    entry("text:horseshoe", OrbitalMotion, "The period of the resonant argument φ, from tab:propmod."),
    entry("fig:swap", OrbitalMotion, "The semi-major axes and the mean longitude of Epimetheus through the swaps, from the built-in ephemeris."),
    entry("text:swap", OrbitalMotion, "Amplitudes and duration of the swaps, and the slope removed from λ, from the same elements."),
    entry("fig:distance", OrbitalMotion, "Distance between the ephemeris positions and those rebuilt from the quasi-periodic series of the elements."),
    entry("text:distance", OrbitalMotion, "The largest of those distances, and the least distance between the two satellites."),
    entry("text:interpolation", OrbitalMotion, "The largest cubic-spline error of the positions at 3 h and 1 h sampling, at dates between the nodes."),
    entry("tab:param", Inputs, "The physical parameters of Saturn and of the two moons as data/parameters.toml holds them; J2 and C22 of the moons recomputed from their moments A, B, C."),
    entry("fig01", Rotation, "Drawn here, not regenerated from a run: the inertial plane, the plane normal to the angular momentum G and the body's equator, each as its unit circle (far halves dashed); h and K place the G-plane on the inertial plane (N its node), g and J place the equator on the G-plane (N′ its node), and l turns the long axis f₁ away from N′. The frames come from the rotations of equ:passage with angles enlarged for legibility."),
    entry("tab:meanmotion", Rotation, "Slopes of the mean longitudes between swaps, over the two plateaus."),
    entry("tab:freqlib", Rotation, "The free periods, found by NAFF in the undamped runs of the 3-degree-of-freedom rotation (equ:Htotal, ABM10) along the spline of the ephemeris."),
    entry("tab:longijan", Rotation, "NAFF of the tidal librations ψ of Janus (equ:psicross) over the century run from damped initial conditions.").of(Janus),
    entry("tab:latijan", Rotation, "NAFF of the latitudinal librations η of Janus (equ:etacross).").of(Janus),
    entry("tab:longiepi", Rotation, "NAFF of ψ of Epimetheus.").of(Epimetheus),
    entry("tab:latiepi", Rotation, "NAFF of η of Epimetheus.").of(Epimetheus),
    entry("tab:obli2", Rotation, "NAFF of the orbital obliquity ε of both bodies, after the removal of a fitted slope."),
    entry("text:obliquity", Rotation, "The slope removed from ε before its analysis."),
    entry("tab:err", Rotation, "Largest amplitudes of the output variables and largest residuals of their quasi-periodic series."),
    entry("fig:tidlongi", Rotation, "ψ of both bodies and its residual against the quasi-periodic series."),
    entry("text:tidlongi", Rotation, "The residual of ψ of Janus at the centre and at the edges of the span."),
    entry("fig:forlongi", Rotation, "The physical librations γ over the two plateaus, the fitted mean spin removed."),
    entry("text:forlongi", Rotation, "The mean spin removed from the orientation of the long axis over each plateau."),
    entry("tab:forlongi", Rotation, "NAFF of γ over each plateau: the averaged short-period line and its amplitude range."),
    entry("tab:lescassini", Validations, "Cassini states from equ:csavant with α of equ:alfa2 and our n, Ω̇ and I; the mean obliquities of the runs beside."),
    entry("tab:companafrek", Validations, "The free periods: numerical, from our linearisation of equ:Htotal (standing for HS 2004), equ:omegu, equ:tv and equ:tv2."),
    entry("tab:compamplibra", Validations, "γ and ψ from equ:libfor and equ:libtid with the numerical (1) and analytical (2) T_u, beside the runs' amplitudes."),
    entry("tab:observ", Discussion, "The observed shape parameters (inputs, printed back)."),
    entry("tab:uncert", Discussion, "γ, ψ and the mean obliquity across the tab:observ error bars, by the closed formulas (equ:libfor, equ:libtid, equ:cma)."),
    entry("text:uncertainty_mc", BeyondPaper, "Beyond the paper: the tab:observ bars through the full model, one damped start and 9-year run on the spline of the ephemeris per sample; quantiles with their order-statistic errors."),
    entry("fig:uncertainty_mc", BeyondPaper, "Beyond the paper: the distribution of |γ| of Epimetheus over the full-model samples, and |γ| against (B − A)/C over equ:libfor."),
    entry("text:inversion", BeyondPaper, "Beyond the paper: (B − A)/C inferred from the observed librations (Tiscareno et al. 2009; Lainey et al. 2023) through the full model, beside equ:libfor and the shape model."),
    entry("fig:inversion", BeyondPaper, "Beyond the paper: prior, likelihood and posterior of (B − A)/C, over the full-model γ against (B − A)/C and the observed bands."),
    entry("fig:errepime", Discussion, "γ of Epimetheus against (B − A)/C: equ:libfor, our models, and full-model runs."),
    entry("tab:compobserv", Discussion, "Our numerical and central values beside the observations of Tiscareno et al. (2009)."),
    entry("tab:lapla", Appendix, "Node rates of equ:omegi, equ:omegsun and equ:omegsat from the perturbers' inputs."),
    entry("text:laplace", Appendix, "The bound of equ:izero on the inclination of the Laplace plane."),
    entry("fig:cs", Appendix, "The function of equ:csavant whose roots are the Cassini states, for α/Ω̇ = −100 and −1.3."),
    entry("tab:lambjan", Supplemental, "NAFF of the mean longitude of Janus after removal of λ.").of(Janus),
    entry("tab:zjan", Supplemental, "NAFF of z = e exp(iϖ) of Janus.").of(Janus),
    entry("tab:zetajan", Supplemental, "NAFF of ζ = sin(I/2) exp(iΩ) of Janus.").of(Janus),
    entry("tab:lambepim", Supplemental, "NAFF of the mean longitude of Epimetheus after removal of λ − π.").of(Epimetheus),
    entry("tab:zepim", Supplemental, "NAFF of z of Epimetheus.").of(Epimetheus),
    entry("tab:zetaepim", Supplemental, "NAFF of ζ of Epimetheus.").of(Epimetheus),
    entry("tab:wobijan", Supplemental, "NAFF of the polar motion Q1 + iQ2 of Janus (equ:Q1, equ:Q2), in metres.").of(Janus),
    entry("tab:wobiepi", Supplemental, "NAFF of the polar motion of Epimetheus.").of(Epimetheus),
];

/// The figures of the paper, with their captions' short titles, in paper order.
pub const PAPER_FIGURES: [(&str, &str); 7] = [
    ("fig:swap", "The orbital swap"),
    (
        "fig:distance",
        "Distance between HORIZONS positions and the periodic representation",
    ),
    ("fig01", "The Andoyer variables"),
    ("fig:tidlongi", "Tidal longitudinal librations ψ"),
    ("fig:forlongi", "Physical longitudinal librations γ"),
    (
        "fig:errepime",
        "Sensitivity of the librations of Epimetheus to the moments of inertia",
    ),
    ("fig:cs", "Locations of the Cassini states"),
];

/// The numeric tables of the paper, in the order they appear in it (the report shows them so).
pub const PAPER_TABLES: [&str; 28] = [
    "tab:propmod",
    "tab:smajan",
    "tab:smaepim",
    "tab:param",
    "tab:meanmotion",
    "tab:freqlib",
    "tab:longijan",
    "tab:latijan",
    "tab:longiepi",
    "tab:latiepi",
    "tab:obli2",
    "tab:err",
    "tab:forlongi",
    "tab:lescassini",
    "tab:companafrek",
    "tab:compamplibra",
    "tab:observ",
    "tab:uncert",
    "tab:compobserv",
    "tab:lapla",
    "tab:lambjan",
    "tab:zjan",
    "tab:zetajan",
    "tab:lambepim",
    "tab:zepim",
    "tab:zetaepim",
    "tab:wobijan",
    "tab:wobiepi",
];

/// The number the paper gives a table or a figure ("Table 12", "Figure 4"), from its place in
/// [`PAPER_TABLES`] or [`PAPER_FIGURES`] (the paper numbers each kind in order of appearance);
/// `None` for a passage of the text or an item beyond the paper.
pub fn paper_number(label: &str) -> Option<String> {
    if let Some(i) = PAPER_TABLES.iter().position(|l| *l == label) {
        return Some(format!("Table {}", i + 1));
    }
    PAPER_FIGURES
        .iter()
        .position(|(l, _)| *l == label)
        .map(|i| format!("Figure {}", i + 1))
}

/// The catalog entry of a label.
pub fn entry_of(label: &str) -> Option<&'static Entry> {
    PAPER_ORDER.iter().find(|e| e.label == label)
}

/// Rank of a label in the paper's order (unknown labels last).
pub fn rank(label: &str) -> usize {
    PAPER_ORDER
        .iter()
        .position(|e| e.label == label)
        .unwrap_or(PAPER_ORDER.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_and_figures_carry_the_papers_numbers() {
        assert_eq!(paper_number("tab:err").as_deref(), Some("Table 12"));
        assert_eq!(paper_number("tab:param").as_deref(), Some("Table 4"));
        assert_eq!(paper_number("fig:tidlongi").as_deref(), Some("Figure 4"));
        assert_eq!(paper_number("fig01").as_deref(), Some("Figure 3"));
        assert_eq!(paper_number("text:drift"), None);
        // The catalog lists tables and figures in the same order as the numbered lists.
        let catalogued = |prefix: &str| -> Vec<&str> {
            PAPER_ORDER
                .iter()
                .map(|e| e.label)
                .filter(|l| l.starts_with(prefix) && paper_number(l).is_some())
                .collect()
        };
        assert_eq!(catalogued("tab:"), PAPER_TABLES.to_vec());
        let figures: Vec<&str> = PAPER_FIGURES.iter().map(|(l, _)| *l).collect();
        assert_eq!(catalogued("fig"), figures);
    }

    #[test]
    fn a_table_is_of_one_body_when_its_transcribed_title_names_that_body_alone() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published");
        let published = crate::paper::published::load_published_dir(dir).unwrap();
        let mut of_one_body = 0;
        for table in published.tables().iter().filter(|t| t.label != "text") {
            let named: Vec<Body> = Body::BOTH
                .into_iter()
                .filter(|b| table.title.contains(b.name()))
                .collect();
            let expected = match named[..] {
                [body] => Some(body),
                _ => None,
            };
            let entry = entry_of(&table.label).unwrap();
            assert_eq!(entry.body, expected, "{}: {}", table.label, table.title);
            of_one_body += usize::from(expected.is_some());
        }
        assert_eq!(of_one_body, 14);
    }

    #[test]
    fn every_published_label_and_paper_figure_is_catalogued_once() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/published");
        let published = crate::paper::published::load_published_dir(dir).unwrap();
        for p in published.iter() {
            let label = p.key.label.as_str();
            assert!(entry_of(label).is_some(), "{label} is not in the catalog");
        }
        let mut labels: Vec<&str> = PAPER_ORDER.iter().map(|e| e.label).collect();
        labels.sort();
        labels.dedup();
        assert_eq!(labels.len(), PAPER_ORDER.len(), "a label is catalogued twice");
        for (label, _) in PAPER_FIGURES {
            assert!(entry_of(label).is_some(), "{label}");
        }
    }
}
