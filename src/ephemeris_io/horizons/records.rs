//! The records of a HORIZONS vector table between `$$SOE` and `$$EOE`, in the plain and the
//! CSV layout: the JD parsed digit by digit (days from J2000), positions and velocities, and
//! the checks of the time column (see [`super`]).

use super::*;

/// One epoch as read, before unit conversion.
pub(super) struct RawRecord {
    pub(super) line: usize,
    pub(super) time_days_from_j2000: f64,
    pub(super) position: [f64; 3],
    pub(super) velocity: [f64; 3],
}

/// Parses a JD written in decimal into days from J2000, keeping the integer and fractional parts
/// apart so that no digit of the fraction is lost.
pub(super) fn parse_jd_as_days_from_j2000(text: &str) -> Option<f64> {
    let text = text.trim();
    let (integer, fraction) = text.split_once('.').unwrap_or((text, ""));
    let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if integer.is_empty() || !digits(integer) || !digits(fraction) || integer.len() > 15 {
        return None;
    }
    let whole_days = integer.parse::<i64>().ok()? - J2000_JD as i64;
    let fraction_days = if fraction.is_empty() {
        0.0
    } else {
        format!("0.{fraction}").parse::<f64>().ok()?
    };
    Some(whole_days as f64 + fraction_days)
}

/// Parses a number field; Fortran-style `D` exponents are accepted.
pub(super) fn parse_number(text: &str) -> Option<f64> {
    let text = text.trim();
    let value: f64 = match text.parse() {
        Ok(value) => value,
        Err(_) if text.contains(['D', 'd']) => text.replace(['D', 'd'], "E").parse().ok()?,
        Err(_) => return None,
    };
    value.is_finite().then_some(value)
}

/// Splits a plain-layout line `X = 1.0 Y =-2.0 Z = 3.0` into (key, value) pairs; a key whose value
/// is missing gets `None`.
pub(super) fn key_value_pairs(line: &str) -> Vec<(&str, Option<&str>)> {
    let mut tokens: Vec<&str> = Vec::with_capacity(9);
    for word in line.split_whitespace() {
        let mut rest = word;
        while let Some(position) = rest.find('=') {
            if position > 0 {
                tokens.push(&rest[..position]);
            }
            tokens.push("=");
            rest = &rest[position + 1..];
        }
        if !rest.is_empty() {
            tokens.push(rest);
        }
    }
    let mut pairs = Vec::with_capacity(3);
    let mut i = 0;
    while i < tokens.len() {
        let key = tokens[i];
        if tokens.get(i + 1) == Some(&"=") {
            let value = tokens.get(i + 2).copied().filter(|v| *v != "=");
            i += if value.is_some() { 3 } else { 2 };
            pairs.push((key, value));
        } else {
            pairs.push((key, None));
            i += 1;
        }
    }
    pairs
}

/// True when a plain-layout line starts with a field name (`X`, `VX`, `LT`) rather than a JD.
pub(super) fn is_field_line(line: &str) -> bool {
    line.trim_start().starts_with(|c: char| c.is_ascii_alphabetic())
}

/// Reads the three numbers named `keys` from a plain-layout line.
pub(super) fn parse_labelled_triple(
    ctx: &Context,
    line_number: usize,
    line: &str,
    keys: [&str; 3],
) -> Result<[f64; 3], HorizonsError> {
    let pairs = key_value_pairs(line);
    let mut values = [0.0; 3];
    for (k, key) in keys.iter().enumerate() {
        let Some((found_key, value)) = pairs.get(k) else {
            return Err(ctx.truncated(line_number, key));
        };
        if found_key != key {
            return Err(HorizonsError::UnexpectedField {
                file: ctx.path(),
                line: line_number,
                expected: key.to_string(),
                found: found_key.to_string(),
            });
        }
        let text = value.as_deref().ok_or_else(|| ctx.truncated(line_number, key))?;
        values[k] = parse_number(text).ok_or_else(|| ctx.non_numeric(line_number, key, text))?;
    }
    if let Some((extra, _)) = pairs.get(3) {
        return Err(HorizonsError::UnexpectedField {
            file: ctx.path(),
            line: line_number,
            expected: "end of line".to_string(),
            found: extra.to_string(),
        });
    }
    Ok(values)
}

/// Parses a plain-layout epoch line `JD = A.D. date time TDB` into days from J2000.
pub(super) fn parse_epoch_line(ctx: &Context, line_number: usize, line: &str) -> Result<f64, HorizonsError> {
    let (jd_text, calendar) = line.split_once('=').unwrap_or((line, ""));
    let jd_text = jd_text.trim();
    let days =
        parse_jd_as_days_from_j2000(jd_text).ok_or_else(|| ctx.non_numeric(line_number, "JDTDB", jd_text))?;
    let scale = calendar.split_whitespace().last();
    match scale {
        None => Err(ctx.truncated(line_number, "calendar date and time scale")),
        Some("TDB") => Ok(days),
        Some(s) if s.chars().all(|c| c.is_ascii_alphabetic()) => Err(HorizonsError::UnsupportedTimeScale {
            file: ctx.path(),
            line: line_number,
            found: s.to_string(),
        }),
        Some(_) => Err(ctx.truncated(line_number, "time scale after the calendar date")),
    }
}

/// Parses the records of the plain layout.
pub(super) fn parse_plain_records(
    ctx: &Context,
    data_lines: &[(usize, &str)],
    end_marker_line: usize,
) -> Result<Vec<RawRecord>, HorizonsError> {
    let mut records = Vec::new();
    let mut i = 0;
    while i < data_lines.len() {
        let (record_line, epoch_text) = data_lines[i];
        if is_field_line(epoch_text) {
            return Err(HorizonsError::UnexpectedField {
                file: ctx.path(),
                line: record_line,
                expected: "JDTDB".to_string(),
                found: key_value_pairs(epoch_text)
                    .first()
                    .map(|p| p.0.to_string())
                    .unwrap_or_default(),
            });
        }
        let time_days_from_j2000 = parse_epoch_line(ctx, record_line, epoch_text)?;
        let next_field_line = |offset: usize, expected: &'static str| {
            match data_lines.get(i + offset) {
                Some(&(n, text)) if is_field_line(text) => Ok((n, text)),
                Some(&(n, _)) => Err((n, expected)),
                None => Err((end_marker_line, expected)),
            }
            .map_err(|(line, expected)| HorizonsError::TruncatedRecord {
                file: ctx.path(),
                line,
                record_line,
                expected,
            })
        };
        let (position_line, position_text) = next_field_line(1, "X")?;
        let position = parse_labelled_triple(ctx, position_line, position_text, ["X", "Y", "Z"])?;
        let (velocity_line, velocity_text) = next_field_line(2, "VX")?;
        let velocity = parse_labelled_triple(ctx, velocity_line, velocity_text, ["VX", "VY", "VZ"])?;
        i += 3;
        if let Some(&(extra_line, extra_text)) = data_lines.get(i) {
            if is_field_line(extra_text) {
                parse_labelled_triple(ctx, extra_line, extra_text, ["LT", "RG", "RR"])?;
                i += 1;
            }
        }
        records.push(RawRecord {
            line: record_line,
            time_days_from_j2000,
            position,
            velocity,
        });
    }
    Ok(records)
}

/// Positions in a CSV row of the columns the reader needs.
pub(super) struct CsvColumns {
    pub(super) count: usize,
    pub(super) names_line: usize,
    /// Without column names in the header: the row may also carry HORIZONS' `LT, RG, RR`.
    pub(super) default_names: bool,
    pub(super) names: Vec<String>,
    pub(super) time: usize,
    pub(super) position: [usize; 3],
    pub(super) velocity: [usize; 3],
    pub(super) extra_numeric: Vec<usize>,
}

/// Locates the needed columns among the header's names (or HORIZONS' default order).
pub(super) fn csv_columns(
    ctx: &Context,
    column_names: Option<&(usize, Vec<String>)>,
) -> Result<CsvColumns, HorizonsError> {
    let default_names = ["JDTDB", "Calendar Date (TDB)", "X", "Y", "Z", "VX", "VY", "VZ"];
    let (names_line, names): (usize, Vec<String>) = match column_names {
        Some((line, names)) => (*line, names.clone()),
        None => (0, default_names.iter().map(|s| s.to_string()).collect()),
    };
    let index_of = |column: &'static str| {
        names
            .iter()
            .position(|n| n == column)
            .ok_or(HorizonsError::MissingColumn {
                file: ctx.path(),
                line: names_line,
                column,
            })
    };
    let time = index_of("JDTDB")?;
    let position = [index_of("X")?, index_of("Y")?, index_of("Z")?];
    let velocity = [index_of("VX")?, index_of("VY")?, index_of("VZ")?];
    let extra_numeric = ["LT", "RG", "RR"]
        .iter()
        .filter_map(|c| names.iter().position(|n| n == c))
        .collect();
    Ok(CsvColumns {
        count: names.len(),
        names_line,
        default_names: column_names.is_none(),
        names,
        time,
        position,
        velocity,
        extra_numeric,
    })
}

/// Parses the records of the CSV layout.
pub(super) fn parse_csv_records(
    ctx: &Context,
    data_lines: &[(usize, &str)],
    column_names: Option<&(usize, Vec<String>)>,
) -> Result<Vec<RawRecord>, HorizonsError> {
    let columns = csv_columns(ctx, column_names)?;
    let mut records = Vec::with_capacity(data_lines.len());
    for &(line, text) in data_lines {
        let mut fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.last() == Some(&"") {
            fields.pop();
        }
        if fields.len() < columns.count {
            return Err(ctx.truncated(line, &columns.names[fields.len()]));
        }
        // HORIZONS' layout with light time adds three numeric columns to the default eight.
        let default_with_light_time = columns.default_names && fields.len() == columns.count + 3;
        if fields.len() > columns.count && !default_with_light_time {
            return Err(HorizonsError::FieldCount {
                file: ctx.path(),
                line,
                names_line: columns.names_line,
                expected: columns.count,
                found: fields.len(),
            });
        }
        let number = |index: usize| {
            parse_number(fields[index])
                .ok_or_else(|| ctx.non_numeric(line, &columns.names[index], fields[index]))
        };
        let time_days_from_j2000 = parse_jd_as_days_from_j2000(fields[columns.time])
            .ok_or_else(|| ctx.non_numeric(line, "JDTDB", fields[columns.time]))?;
        let position = [
            number(columns.position[0])?,
            number(columns.position[1])?,
            number(columns.position[2])?,
        ];
        let velocity = [
            number(columns.velocity[0])?,
            number(columns.velocity[1])?,
            number(columns.velocity[2])?,
        ];
        for &index in &columns.extra_numeric {
            number(index)?;
        }
        if default_with_light_time {
            for (name, text) in ["LT", "RG", "RR"].iter().zip(&fields[columns.count..]) {
                parse_number(text).ok_or_else(|| ctx.non_numeric(line, name, text))?;
            }
        }
        records.push(RawRecord {
            line,
            time_days_from_j2000,
            position,
            velocity,
        });
    }
    Ok(records)
}

/// Checks that the times increase on a uniform grid, naming the line of the first bad record.
pub(super) fn check_time_column(ctx: &Context, records: &[RawRecord]) -> Result<(), HorizonsError> {
    let times: Vec<f64> = records.iter().map(|r| r.time_days_from_j2000).collect();
    match check_uniform_grid(&times) {
        Ok(()) => Ok(()),
        Err(GridDefect::NotIncreasing {
            index,
            previous_days,
            time_days,
        }) => Err(HorizonsError::NonMonotonicTime {
            file: ctx.path(),
            line: records[index].line,
            previous_jd_tdb: previous_days + J2000_JD,
            jd_tdb: time_days + J2000_JD,
        }),
        Err(GridDefect::Gap {
            index,
            step_days,
            first_step_days,
        }) => Err(HorizonsError::GappedTime {
            file: ctx.path(),
            line: records[index].line,
            step_days,
            first_step_days,
        }),
    }
}
