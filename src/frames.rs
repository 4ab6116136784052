//! Reference frames and the rotations between them.
//!
//! * The elementary rotations `R_1` and `R_3` of the paper (Eq. `equ:r1`, Eq. `equ:r3`), as active,
//!   counter-clockwise rotations of a vector about the x and z axes.
//! * The constant rotation between the ICRF (Earth mean equator and equinox of J2000, realised by the
//!   ICRF) and the mean ecliptic of J2000, with the IAU 1976 obliquity 84381.448″ (Lieske et al. 1977,
//!   A&A 58, 1). That is the value JPL HORIZONS and the SPICE `ECLIPJ2000` frame use to define their
//!   "Ecliptic of J2000.0", so a HORIZONS ecliptic table read here lands on the same ICRF vectors as
//!   the equatorial table of the same query. (The IAU 2006 value 84381.406″ would tilt that ecliptic
//!   by 0.042″, i.e. about 31 m at Janus' distance from Saturn.)
//! * Saturn's equatorial frame, the frame of the paper: "the equatorial plane of Saturn and the node
//!   of this plane with the ecliptic at J2000.0" (section 2), also called "mean Saturnian equator and
//!   mean equinox for J2000.0" (section 3). Its z axis is Saturn's mean pole, its x axis the ascending
//!   node of Saturn's equator on the J2000 ecliptic, and y completes a right-handed triad.
//!
//! Saturn's pole comes from the IAU Working Group on Cartographic Coordinates and Rotational Elements,
//! 2006 report (Seidelmann et al. 2007, Celest. Mech. Dyn. Astron. 98, 155–180, Table I; the report
//! the paper cites for Saturn's mean radius in `tab:param`):
//! α0 = 40.589° − 0.036° T, δ0 = 83.537° − 0.004° T (ICRF, T in Julian centuries of TDB from J2000).
//! The 2009 and 2015 reports keep the same expression. We use the J2000 value (T = 0) as a fixed mean
//! pole, so the frame is inertial; the secular drift (≈ 0.036°/century in α0) is left out, as in the
//! paper's "mean Saturnian equator ... for J2000.0".
//!
//! Convention for matrices: a matrix named `a_to_b` maps the components of a vector in frame `a` to
//! its components in frame `b` (`v_b = M v_a`).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::units::{ARCSEC_PER_RAD, DEG_PER_RAD};

/// A 3×3 rotation matrix (orthonormal, determinant +1).
pub type RotationMatrix = Matrix3<f64>;

/// Obliquity of the mean ecliptic of J2000 on the mean equator of J2000, IAU 1976 value, in
/// arcseconds (Lieske et al. 1977). The value used by JPL HORIZONS and SPICE's `ECLIPJ2000`.
pub const OBLIQUITY_J2000_IAU1976_ARCSEC: f64 = 84_381.448;

/// Obliquity of J2000 in the IAU 2006 precession (Capitaine et al. 2003), in arcseconds. Given for
/// reference only; no frame of this crate uses it.
pub const OBLIQUITY_J2000_IAU2006_ARCSEC: f64 = 84_381.406;

/// Obliquity used by [`icrf_to_ecliptic_j2000`], in radians (the IAU 1976 value).
pub fn obliquity_j2000_rad() -> f64 {
    OBLIQUITY_J2000_IAU1976_ARCSEC / ARCSEC_PER_RAD
}

/// Eq. `equ:r1`: rotation by `angle_rad` about the x axis (counter-clockwise seen from +x).
pub fn r1(angle_rad: f64) -> RotationMatrix {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Eq. `equ:r3`: rotation by `angle_rad` about the z axis (counter-clockwise seen from +z).
pub fn r3(angle_rad: f64) -> RotationMatrix {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The reference frames this crate reads or writes states in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FrameId {
    /// International Celestial Reference Frame: HORIZONS "ICRF" (older headers "ICRF/J2000.0") and
    /// the "J2000" of JPL's SPK kernels, whose axes are the ICRF's. No frame bias is applied (the
    /// 23 mas offset of the old FK5/dynamical J2000 axes would be about 17 m at Janus' distance).
    Icrf,
    /// Mean ecliptic and equinox of J2000, tilted from the ICRF by the IAU 1976 obliquity.
    EclipticJ2000,
    /// Saturn's mean equator (IAU pole at J2000) and its ascending node on the J2000 ecliptic:
    /// the paper's frame.
    SaturnEquatorJ2000,
}

impl FrameId {
    /// A short human-readable name.
    pub fn name(self) -> &'static str {
        match self {
            FrameId::Icrf => "ICRF",
            FrameId::EclipticJ2000 => "Ecliptic of J2000.0",
            FrameId::SaturnEquatorJ2000 => "Saturn mean equator and node on the J2000 ecliptic",
        }
    }
}

/// Direction of a planet's north pole, as right ascension and declination in the ICRF.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PolePosition {
    /// Right ascension of the pole α0, degrees.
    pub right_ascension_deg: f64,
    /// Declination of the pole δ0, degrees.
    pub declination_deg: f64,
}

/// Saturn's pole right ascension at J2000 (IAU WGCCRE 2006, Seidelmann et al. 2007), degrees.
pub const SATURN_POLE_RA_J2000_DEG: f64 = 40.589;
/// Secular rate of Saturn's pole right ascension (same report), degrees per Julian century.
pub const SATURN_POLE_RA_RATE_DEG_PER_CENTURY: f64 = -0.036;
/// Saturn's pole declination at J2000 (same report), degrees.
pub const SATURN_POLE_DEC_J2000_DEG: f64 = 83.537;
/// Secular rate of Saturn's pole declination (same report), degrees per Julian century.
pub const SATURN_POLE_DEC_RATE_DEG_PER_CENTURY: f64 = -0.004;

impl PolePosition {
    /// Saturn's IAU pole (WGCCRE 2006) at `centuries_tdb_from_j2000` Julian centuries after J2000.
    pub fn saturn_iau_at(centuries_tdb_from_j2000: f64) -> Self {
        PolePosition {
            right_ascension_deg: SATURN_POLE_RA_J2000_DEG
                + SATURN_POLE_RA_RATE_DEG_PER_CENTURY * centuries_tdb_from_j2000,
            declination_deg: SATURN_POLE_DEC_J2000_DEG
                + SATURN_POLE_DEC_RATE_DEG_PER_CENTURY * centuries_tdb_from_j2000,
        }
    }

    /// Saturn's fixed mean pole used for the paper's frame: the IAU expression at J2000 (T = 0).
    pub fn saturn_mean_j2000() -> Self {
        Self::saturn_iau_at(0.0)
    }

    /// Unit vector of the pole in ICRF components.
    pub fn unit_vector_icrf(&self) -> Vector3<f64> {
        let alpha = self.right_ascension_deg / DEG_PER_RAD;
        let delta = self.declination_deg / DEG_PER_RAD;
        Vector3::new(delta.cos() * alpha.cos(), delta.cos() * alpha.sin(), delta.sin())
    }
}

/// Orientation of a planet's equator with respect to the J2000 ecliptic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EquatorOnEcliptic {
    /// Ecliptic longitude of the ascending node of the equator on the ecliptic, radians in (−π, π].
    pub node_longitude_rad: f64,
    /// Inclination of the equator on the ecliptic, radians in [0, π].
    pub inclination_rad: f64,
}

/// Node and inclination on the J2000 ecliptic of the equator whose pole is `pole`.
///
/// A plane with node longitude Ω and inclination I has its pole at ecliptic components
/// (sin I sin Ω, −sin I cos Ω, cos I); this inverts that relation.
pub fn equator_on_ecliptic(pole: &PolePosition) -> EquatorOnEcliptic {
    let pole_ecliptic = icrf_to_ecliptic_j2000() * pole.unit_vector_icrf();
    EquatorOnEcliptic {
        node_longitude_rad: pole_ecliptic.x.atan2(-pole_ecliptic.y),
        inclination_rad: pole_ecliptic.z.clamp(-1.0, 1.0).acos(),
    }
}

/// ICRF → mean ecliptic of J2000: `R_1(−ε)` with the IAU 1976 obliquity ε.
pub fn icrf_to_ecliptic_j2000() -> RotationMatrix {
    r1(-obliquity_j2000_rad())
}

/// Mean ecliptic of J2000 → ICRF: `R_1(ε)`.
pub fn ecliptic_j2000_to_icrf() -> RotationMatrix {
    r1(obliquity_j2000_rad())
}

/// Mean ecliptic of J2000 → the equatorial frame of the planet whose pole is `pole`:
/// `R_1(−I) R_3(−Ω)`, with Ω and I from [`equator_on_ecliptic`].
pub fn ecliptic_j2000_to_equator(pole: &PolePosition) -> RotationMatrix {
    let equator = equator_on_ecliptic(pole);
    r1(-equator.inclination_rad) * r3(-equator.node_longitude_rad)
}

/// ICRF → the equatorial frame of the planet whose pole is `pole` (x axis at the ascending node of
/// its equator on the J2000 ecliptic).
pub fn icrf_to_equator(pole: &PolePosition) -> RotationMatrix {
    ecliptic_j2000_to_equator(pole) * icrf_to_ecliptic_j2000()
}

/// ICRF → Saturn's equatorial frame of the paper (fixed IAU pole at J2000).
pub fn icrf_to_saturn_equator_j2000() -> RotationMatrix {
    icrf_to_equator(&PolePosition::saturn_mean_j2000())
}

/// The rotation from components in `from` to components in `to`, with Saturn's fixed J2000 pole
/// for [`FrameId::SaturnEquatorJ2000`].
pub fn rotation_between(from: FrameId, to: FrameId) -> RotationMatrix {
    to_icrf(to).transpose() * to_icrf(from)
}

/// The rotation from components in `frame` to ICRF components.
fn to_icrf(frame: FrameId) -> RotationMatrix {
    match frame {
        FrameId::Icrf => Matrix3::identity(),
        FrameId::EclipticJ2000 => ecliptic_j2000_to_icrf(),
        FrameId::SaturnEquatorJ2000 => icrf_to_saturn_equator_j2000().transpose(),
    }
}

/// Applies `rotation` to a vector stored as an array.
pub fn rotate_vector(rotation: &RotationMatrix, vector: [f64; 3]) -> [f64; 3] {
    let rotated = rotation * Vector3::from(vector);
    [rotated.x, rotated.y, rotated.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_orthonormal(m: &RotationMatrix) {
        let defect = (m * m.transpose() - Matrix3::identity()).abs().max();
        assert!(defect < 1e-15, "M Mᵀ − I = {defect:e}");
        assert!((m.determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn elementary_rotations_turn_axes_counter_clockwise() {
        let quarter = std::f64::consts::FRAC_PI_2;
        // R3(π/2) takes x to y; R1(π/2) takes y to z.
        let x_to_y = r3(quarter) * Vector3::x();
        assert!((x_to_y - Vector3::y()).norm() < 1e-15);
        let y_to_z = r1(quarter) * Vector3::y();
        assert!((y_to_z - Vector3::z()).norm() < 1e-15);
        // Composition law R(a) R(b) = R(a + b) and inverse R(−a) = R(a)ᵀ.
        let (a, b) = (0.3, -1.1);
        assert!((r1(a) * r1(b) - r1(a + b)).abs().max() < 1e-15);
        assert!((r3(a) * r3(b) - r3(a + b)).abs().max() < 1e-15);
        assert!((r1(-a) - r1(a).transpose()).abs().max() < 1e-16);
    }

    #[test]
    fn ecliptic_pole_in_icrf_is_tilted_by_the_obliquity_towards_minus_y() {
        // The ecliptic pole sits at RA 270°, Dec 90° − ε.
        let eps = obliquity_j2000_rad();
        let pole_icrf = ecliptic_j2000_to_icrf() * Vector3::z();
        let expected = Vector3::new(0.0, -eps.sin(), eps.cos());
        assert!((pole_icrf - expected).norm() < 1e-16);
        // The equinox (x axis) is shared by both frames.
        assert!((icrf_to_ecliptic_j2000() * Vector3::x() - Vector3::x()).norm() < 1e-16);
    }

    #[test]
    fn saturn_frame_matches_independent_pole_and_node_construction() {
        let pole = PolePosition::saturn_mean_j2000();
        let m = icrf_to_saturn_equator_j2000();
        assert_orthonormal(&m);
        // Independent construction: rows of the matrix are the new axes in ICRF components.
        let z_axis = pole.unit_vector_icrf();
        let ecliptic_pole_icrf = Vector3::new(0.0, -obliquity_j2000_rad().sin(), obliquity_j2000_rad().cos());
        let x_axis = ecliptic_pole_icrf.cross(&z_axis).normalize();
        let y_axis = z_axis.cross(&x_axis);
        assert!((m * z_axis - Vector3::z()).norm() < 1e-15);
        assert!((m * x_axis - Vector3::x()).norm() < 1e-15);
        assert!((m * y_axis - Vector3::y()).norm() < 1e-15);
        // The node lies in the ecliptic, and the equator rises northwards (towards the ecliptic
        // pole) after the ascending node: the frame's +y axis has a positive ecliptic-pole part.
        assert!(x_axis.dot(&ecliptic_pole_icrf).abs() < 1e-16);
        assert!(y_axis.dot(&ecliptic_pole_icrf) > 0.0);
    }

    #[test]
    fn rotations_between_all_frames_are_consistent() {
        let frames = [FrameId::Icrf, FrameId::EclipticJ2000, FrameId::SaturnEquatorJ2000];
        let v = [123_456.789, -98_765.432, 1_234.5];
        for &a in &frames {
            for &b in &frames {
                let m = rotation_between(a, b);
                assert_orthonormal(&m);
                // Round trip a → b → a.
                let back = rotate_vector(&rotation_between(b, a), rotate_vector(&m, v));
                for k in 0..3 {
                    assert!((back[k] - v[k]).abs() < 1e-10, "{a:?}→{b:?}→{a:?}");
                }
                // Chaining through the third frame gives the same rotation.
                for &c in &frames {
                    let chained = rotation_between(c, b) * rotation_between(a, c);
                    assert!((chained - m).abs().max() < 1e-15);
                }
            }
        }
        assert!(
            (rotation_between(FrameId::EclipticJ2000, FrameId::SaturnEquatorJ2000)
                - ecliptic_j2000_to_equator(&PolePosition::saturn_mean_j2000()))
            .abs()
            .max()
                < 1e-15
        );
    }

    #[test]
    fn node_and_inclination_rebuild_the_pole() {
        // Reconstruct the pole from (Ω, I) with the elementary rotations and compare.
        let pole = PolePosition::saturn_mean_j2000();
        let eq = equator_on_ecliptic(&pole);
        let pole_ecl = r3(eq.node_longitude_rad) * r1(eq.inclination_rad) * Vector3::z();
        let expected = icrf_to_ecliptic_j2000() * pole.unit_vector_icrf();
        assert!((pole_ecl - expected).norm() < 1e-15);
        // A pole on the ICRF z axis gives the Earth's equator: inclination ε, and its ascending
        // node on the ecliptic is the autumnal equinox (longitude 180°), so the frame is the ICRF
        // turned by 180° about z.
        let icrf_pole = PolePosition {
            right_ascension_deg: 0.0,
            declination_deg: 90.0,
        };
        let eq = equator_on_ecliptic(&icrf_pole);
        assert!((eq.inclination_rad - obliquity_j2000_rad()).abs() < 1e-15);
        assert!((eq.node_longitude_rad - std::f64::consts::PI).abs() < 1e-15);
        let half_turn = r3(std::f64::consts::PI);
        assert!((icrf_to_equator(&icrf_pole) - half_turn).abs().max() < 1e-15);
    }

    #[test]
    fn saturn_equator_orientation_on_the_ecliptic() {
        let eq = equator_on_ecliptic(&PolePosition::saturn_mean_j2000());
        eprintln!(
            "Saturn equator on the J2000 ecliptic: node {:.4} deg, inclination {:.4} deg",
            eq.node_longitude_rad * DEG_PER_RAD,
            eq.inclination_rad * DEG_PER_RAD
        );
        // Spherical trigonometry, independently (ecliptic pole at α = 270°, δ = 90° − ε):
        // cos I = sin δ cos ε − cos δ sin ε sin α.
        let (alpha, delta) = (
            SATURN_POLE_RA_J2000_DEG / DEG_PER_RAD,
            SATURN_POLE_DEC_J2000_DEG / DEG_PER_RAD,
        );
        let eps = obliquity_j2000_rad();
        let cos_i = delta.sin() * eps.cos() - delta.cos() * eps.sin() * alpha.sin();
        assert!((eq.inclination_rad.cos() - cos_i).abs() < 1e-15);
        // The pole's ecliptic longitude is Ω − 90°: tan(λ) = (sin α cos ε + tan δ sin ε) / cos α.
        let pole_longitude = (alpha.sin() * eps.cos() + delta.tan() * eps.sin()).atan2(alpha.cos());
        let expected_node = crate::units::wrap_pi(pole_longitude + std::f64::consts::FRAC_PI_2);
        assert!((eq.node_longitude_rad - expected_node).abs() < 1e-14);
    }

    #[test]
    fn iau_pole_drift_is_linear_in_centuries() {
        let p0 = PolePosition::saturn_iau_at(0.0);
        let p1 = PolePosition::saturn_iau_at(1.0);
        assert!(
            (p1.right_ascension_deg - p0.right_ascension_deg - SATURN_POLE_RA_RATE_DEG_PER_CENTURY).abs()
                < 1e-12
        );
        assert!(
            (p1.declination_deg - p0.declination_deg - SATURN_POLE_DEC_RATE_DEG_PER_CENTURY).abs() < 1e-12
        );
        assert!((p0.unit_vector_icrf().norm() - 1.0).abs() < 1e-15);
    }
}
