//! Sites from CSV: a header `x,y,w` (or `x,y` for equal weights), then one
//! site per line.

use crate::geometry::Site;
use crate::Vec2;

/// Why a sites CSV was rejected; line numbers count from 1 at the header.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SitesCsvError {
    /// No header line.
    #[error("the sites CSV is empty: expected a header `x,y,w` or `x,y`")]
    Empty,
    /// A header other than `x,y,w` or `x,y`.
    #[error("line 1: header is `{0}`; expected `x,y,w` or `x,y`")]
    BadHeader(String),
    /// A header but no site.
    #[error("the sites CSV has a header but no sites")]
    NoSites,
    /// A line with the wrong number of fields.
    #[error("line {line}: expected {expected} fields, found {found}")]
    FieldCount {
        /// Line number.
        line: usize,
        /// Fields the header asks for.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A field that is not a number.
    #[error("line {line}: field `{field}` is `{value}`, not a number")]
    NotANumber {
        /// Line number.
        line: usize,
        /// Column name.
        field: &'static str,
        /// What was there.
        value: String,
    },
    /// A NaN or infinite value.
    #[error("line {line}: field `{field}` is {}, which is not finite", crate::io::fmt_number(*.value))]
    NotFinite {
        /// Line number.
        line: usize,
        /// Column name.
        field: &'static str,
        /// The value.
        value: f64,
    },
}

/// Parses sites from CSV text. Blank lines are skipped; fields may carry
/// surrounding spaces. With a header `x,y` every weight is 0.
pub fn parse_sites_csv(text: &str) -> Result<Vec<Site>, SitesCsvError> {
    parse_sites_csv_with_lines(text).map(|(sites, _)| sites)
}

/// As [`parse_sites_csv`], with the line number (from 1) of every site, for
/// error messages about a site found later.
pub fn parse_sites_csv_with_lines(text: &str) -> Result<(Vec<Site>, Vec<usize>), SitesCsvError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let (_, header) = lines.next().ok_or(SitesCsvError::Empty)?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    const NAMES: [&str; 3] = ["x", "y", "w"];
    let columns = match names.as_slice() {
        ["x", "y", "w"] => 3,
        ["x", "y"] => 2,
        _ => return Err(SitesCsvError::BadHeader(header.to_string())),
    };
    let mut sites = Vec::new();
    let mut line_numbers = Vec::new();
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != columns {
            return Err(SitesCsvError::FieldCount {
                line,
                expected: columns,
                found: fields.len(),
            });
        }
        let mut values = [0.0; 3];
        for (k, field) in fields.iter().enumerate() {
            let value: f64 = field.parse().map_err(|_| SitesCsvError::NotANumber {
                line,
                field: NAMES[k],
                value: field.to_string(),
            })?;
            if !value.is_finite() {
                return Err(SitesCsvError::NotFinite {
                    line,
                    field: NAMES[k],
                    value,
                });
            }
            values[k] = value;
        }
        sites.push(Site::new(Vec2::new(values[0], values[1]), values[2]));
        line_numbers.push(line);
    }
    if sites.is_empty() {
        return Err(SitesCsvError::NoSites);
    }
    Ok((sites, line_numbers))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_and_unweighted_headers_parse() {
        let s = parse_sites_csv("x,y,w\n1,2,0.5\n\n 3 , 4 , -1\n").unwrap();
        assert_eq!(
            s,
            vec![
                Site::new(Vec2::new(1.0, 2.0), 0.5),
                Site::new(Vec2::new(3.0, 4.0), -1.0)
            ]
        );
        let s = parse_sites_csv("x,y\n1,2\n").unwrap();
        assert_eq!(s, vec![Site::new(Vec2::new(1.0, 2.0), 0.0)]);
        // A UTF-8 byte-order mark (as spreadsheets write) is not part of the header.
        let s = parse_sites_csv("\u{feff}x,y\n1,2\n").unwrap();
        assert_eq!(s, vec![Site::new(Vec2::new(1.0, 2.0), 0.0)]);
    }

    #[test]
    fn bad_input_names_the_line_and_field() {
        assert_eq!(parse_sites_csv(""), Err(SitesCsvError::Empty));
        assert_eq!(parse_sites_csv("x,y,w\n"), Err(SitesCsvError::NoSites));
        assert!(matches!(
            parse_sites_csv("a,b\n1,2"),
            Err(SitesCsvError::BadHeader(_))
        ));
        assert_eq!(
            parse_sites_csv("x,y,w\n1,2,3\n1,2\n"),
            Err(SitesCsvError::FieldCount {
                line: 3,
                expected: 3,
                found: 2
            })
        );
        let err = parse_sites_csv("x,y,w\n1,abc,3\n").unwrap_err();
        assert_eq!(err.to_string(), "line 2: field `y` is `abc`, not a number");
        let err = parse_sites_csv("x,y,w\n1,2,NaN\n").unwrap_err();
        assert!(err.to_string().starts_with("line 2: field `w` is NaN"));
        assert!(parse_sites_csv("x,y\n1,inf\n").is_err());
    }
}
