//! The header of a HORIZONS vector table: the target, the centre (Saturn's body centre,
//! NAIF 699), the frame, the output units and the column names, each checked and reported
//! with its file and line (see [`super`] for what is accepted and why).

use super::*;

/// Index of the first line at or after `from` whose trimmed text is `marker`.
pub(super) fn find_marker(lines: &[&str], from: usize, marker: &str) -> Option<usize> {
    (from..lines.len()).find(|&i| lines[i].trim() == marker)
}

/// The header entries the reader needs, validated.
pub(super) struct HeaderEntries {
    pub(super) target_body: String,
    pub(super) target_naif_id: Option<i32>,
    pub(super) target_body_line: usize,
    pub(super) centre_body: String,
    pub(super) frame: FrameId,
    pub(super) units: OutputUnits,
    /// CSV column names and their line, when the header lists them.
    pub(super) column_names: Option<(usize, Vec<String>)>,
}

/// Parses and validates the header (`header_lines` are the lines before `$$SOE`, whose line number
/// is `start_marker_line`).
pub(super) fn parse_header(
    ctx: &Context,
    header_lines: &[&str],
    start_marker_line: usize,
) -> Result<HeaderEntries, HorizonsError> {
    let entry = |key: &str| -> Option<(usize, String)> {
        header_lines.iter().enumerate().find_map(|(i, line)| {
            let (k, v) = line.split_once(':')?;
            (k.trim().eq_ignore_ascii_case(key)).then(|| (i + 1, strip_source_note(v)))
        })
    };
    let missing = |entry: &'static str| HorizonsError::MissingHeader {
        file: ctx.path(),
        line: start_marker_line,
        entry,
    };

    let (target_body_line, target_body) =
        entry("Target body name").ok_or_else(|| missing("Target body name"))?;
    let (centre_line, centre_body) = entry("Center body name").ok_or_else(|| missing("Center body name"))?;
    check_centre(ctx, centre_line, &centre_body)?;
    if let Some((site_line, site)) = entry("Center-site name") {
        if !site.eq_ignore_ascii_case("BODY CENTER") {
            return Err(HorizonsError::WrongCentre {
                file: ctx.path(),
                line: site_line,
                found: site,
                reason: "the centre site must be the body centre, not a site on Saturn",
            });
        }
    }
    let frame_entry = entry("Reference frame").ok_or_else(|| missing("Reference frame"))?;
    let frame = parse_frame(
        ctx,
        frame_entry,
        entry("Coordinate systm").or_else(|| entry("Coordinate system")),
    )?;
    let (units_line, units_text) = entry("Output units").ok_or_else(|| missing("Output units"))?;
    let units = parse_units(&units_text).ok_or_else(|| HorizonsError::UnsupportedUnits {
        file: ctx.path(),
        line: units_line,
        found: units_text.clone(),
    })?;
    let column_names = find_column_names(ctx, header_lines)?;
    Ok(HeaderEntries {
        target_naif_id: naif_id_in_parentheses(&target_body),
        target_body,
        target_body_line,
        centre_body,
        frame,
        units,
        column_names,
    })
}

/// The character that opens HORIZONS' trailing `{source: ...}` note of a header entry.
const SOURCE_NOTE_OPENING: char = '{';

/// The value of a header entry without HORIZONS' trailing `{source: ...}` note.
pub(super) fn strip_source_note(value: &str) -> String {
    value
        .split(SOURCE_NOTE_OPENING)
        .next()
        .unwrap_or("")
        .trim()
        .to_string()
}

/// The NAIF id written in parentheses at the end of a body name, e.g. 699 in `Saturn (699)`.
pub(super) fn naif_id_in_parentheses(body: &str) -> Option<i32> {
    let open = body.rfind('(')?;
    let close = body[open..].find(')')? + open;
    body[open + 1..close].trim().parse().ok()
}

/// A body name without its parenthesised id.
pub(super) fn body_name_part(body: &str) -> &str {
    body.split('(').next().unwrap_or("").trim()
}

/// Accepts only Saturn's body centre (see the module documentation).
pub(super) fn check_centre(ctx: &Context, line: usize, centre: &str) -> Result<(), HorizonsError> {
    let name = body_name_part(centre);
    let refuse = |reason| HorizonsError::WrongCentre {
        file: ctx.path(),
        line,
        found: centre.to_string(),
        reason,
    };
    match naif_id_in_parentheses(centre) {
        Some(SATURN_NAIF_ID) => Ok(()),
        Some(SATURN_BARYCENTRE_NAIF_ID) => Err(refuse(
            "the Saturn system barycentre (6) is ~290 km from Saturn's centre; request centre 699 (@699)",
        )),
        Some(_) => Err(refuse(
            "states must be relative to Saturn's body centre, NAIF 699 (@699)",
        )),
        None if name.eq_ignore_ascii_case("Saturn") => Ok(()),
        None => Err(refuse(
            "states must be relative to Saturn's body centre, NAIF 699 (@699)",
        )),
    }
}

/// Frame from the `Reference frame` entry and, in older HORIZONS headers, `Coordinate systm`.
pub(super) fn parse_frame(
    ctx: &Context,
    (frame_line, frame_text): (usize, String),
    coordinate_system: Option<(usize, String)>,
) -> Result<FrameId, HorizonsError> {
    let unknown = |line: usize, found: &str| HorizonsError::UnknownFrame {
        file: ctx.path(),
        line,
        found: found.to_string(),
    };
    let reference = frame_text.to_ascii_lowercase();
    let base = if reference == "icrf" || reference == "icrf/j2000.0" || reference == "j2000" {
        FrameId::Icrf
    } else if reference == "ecliptic of j2000.0" {
        FrameId::EclipticJ2000
    } else {
        return Err(unknown(frame_line, &frame_text));
    };
    let Some((system_line, system_text)) = coordinate_system else {
        return Ok(base);
    };
    let system = system_text.to_ascii_lowercase();
    match (base, system.as_str()) {
        (_, "ecliptic and mean equinox of reference epoch") => Ok(FrameId::EclipticJ2000),
        (FrameId::Icrf, "earth mean equator and equinox of reference epoch") => Ok(FrameId::Icrf),
        _ => Err(unknown(system_line, &system_text)),
    }
}

/// Units from the `Output units` entry.
pub(super) fn parse_units(text: &str) -> Option<OutputUnits> {
    match text.trim().to_ascii_uppercase().as_str() {
        "KM-S" => Some(OutputUnits::KmS),
        "KM-D" => Some(OutputUnits::KmD),
        "AU-D" => Some(OutputUnits::AuD),
        _ => None,
    }
}

/// The column-name line of the header (it starts with the time column, `JDTDB`), checked for the
/// time scale. Returns its line and its comma-separated names when it has commas (CSV layout).
pub(super) fn find_column_names(
    ctx: &Context,
    header_lines: &[&str],
) -> Result<Option<(usize, Vec<String>)>, HorizonsError> {
    let found = header_lines.iter().enumerate().rev().find(|(_, l)| {
        let t = l.trim_start();
        t.starts_with("JD") && t[2..].starts_with(|c: char| c.is_ascii_uppercase())
    });
    let Some((index, line)) = found else {
        return Ok(None);
    };
    let names: Vec<String> = line
        .split(',')
        .map(|n| n.trim().to_string())
        .filter(|n| !n.is_empty())
        .collect();
    let time_name = names.first().map(String::as_str).unwrap_or("");
    if time_name != "JDTDB" {
        return Err(HorizonsError::UnsupportedTimeScale {
            file: ctx.path(),
            line: index + 1,
            found: time_name.trim_start_matches("JD").to_string(),
        });
    }
    Ok(line.contains(',').then_some((index + 1, names)))
}
