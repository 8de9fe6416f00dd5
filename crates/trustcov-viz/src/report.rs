//! `report.html`: one self-contained page (inline CSS, figures embedded as
//! data URIs, no network access) with the scenario, the summary tables and
//! every figure with its caption.

use base64::Engine;

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// A figure of the report: the embedded image and links to its files.
pub struct ReportFigure {
    /// Heading.
    pub title: String,
    /// Caption under the image.
    pub caption: String,
    /// MIME type of `bytes` (`image/png` or `image/gif`).
    pub mime: &'static str,
    /// The image, embedded as a data URI.
    pub bytes: Vec<u8>,
    /// Files beside the report (relative names), linked under the image.
    pub files: Vec<String>,
}

/// A table: header row and body rows (cells are escaped; a row of one cell
/// spans the whole table), with an optional note under it.
pub struct Table {
    /// Column headings.
    pub header: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<String>>,
    /// A note under the table (say, that rows were left out and where they are).
    pub note: Option<TableNote>,
}

/// A paragraph under a table, followed by links to local files.
pub struct TableNote {
    /// The text (escaped).
    pub text: String,
    /// Links: (relative href, text).
    pub links: Vec<(String, String)>,
}

impl Table {
    fn html(&self) -> String {
        let mut s = String::from("<table>\n<thead><tr>");
        for h in &self.header {
            s.push_str(&format!("<th>{}</th>", esc(h)));
        }
        s.push_str("</tr></thead>\n<tbody>\n");
        for row in &self.rows {
            if let [only] = row.as_slice() {
                s.push_str(&format!(
                    "<tr><td class=\"gap\" colspan=\"{}\">{}</td></tr>\n",
                    self.header.len().max(1),
                    esc(only)
                ));
                continue;
            }
            s.push_str("<tr>");
            for c in row {
                s.push_str(&format!("<td>{}</td>", esc(c)));
            }
            s.push_str("</tr>\n");
        }
        s.push_str("</tbody></table>\n");
        if let Some(note) = &self.note {
            s.push_str(&format!("<p class=\"note\">{}", esc(&note.text)));
            for (href, text) in &note.links {
                s.push_str(&format!(" <a href=\"{}\">{}</a>", esc(href), esc(text)));
            }
            s.push_str("</p>\n");
        }
        s
    }
}

/// The contents of a report page.
pub struct Report {
    /// Page title.
    pub title: String,
    /// Paragraphs under the title (escaped).
    pub intro: Vec<String>,
    /// Tables with their headings.
    pub tables: Vec<(String, Table)>,
    /// Links to other local pages: (relative href, text).
    pub links: Vec<(String, String)>,
    /// The figures.
    pub figures: Vec<ReportFigure>,
    /// The scenario as TOML, shown in a `<pre>`.
    pub scenario_toml: Option<String>,
    /// Which trustcov wrote the data, and the command line (see
    /// [`provenance`]), shown under the title.
    pub provenance: Option<String>,
}

/// The provenance line of a report: the trustcov version and the command
/// recorded in `summary.json` / `compare.json`; `None` when neither is known
/// (folders of older versions).
pub fn provenance(version: &str, command: &str) -> Option<String> {
    match (version.is_empty(), command.is_empty()) {
        (true, true) => None,
        (false, true) => Some(format!("Written by trustcov {version}.")),
        (true, false) => Some(format!("Command: {command}")),
        (false, false) => Some(format!("Written by trustcov {version}. Command: {command}")),
    }
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.7em;margin-bottom:.2em}h2{font-size:1.3em;margin-top:1.8em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:.6em 0;font-size:.95em}th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}\
th{background:#eee}td:first-child,th:first-child{text-align:left}\
figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.95em;color:#444;margin-top:.3em}\
pre{background:#f6f6f6;border:1px solid #ddd;padding:.8em;overflow-x:auto;font-size:.9em}.files{font-size:.85em}\
td.gap{text-align:center;color:#777;font-style:italic}.note{font-size:.9em;color:#444}";

impl Report {
    /// The page as HTML.
    pub fn html(&self) -> String {
        let mut s = String::new();
        s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        s.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        s.push_str(&format!(
            "<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n",
            esc(&self.title),
            STYLE
        ));
        s.push_str(&format!("<h1>{}</h1>\n", esc(&self.title)));
        if let Some(p) = &self.provenance {
            s.push_str(&format!("<p class=\"files\">{}</p>\n", esc(p)));
        }
        for p in &self.intro {
            s.push_str(&format!("<p>{}</p>\n", esc(p)));
        }
        if !self.links.is_empty() {
            s.push_str("<ul>\n");
            for (href, text) in &self.links {
                s.push_str(&format!(
                    "<li><a href=\"{}\">{}</a></li>\n",
                    esc(href),
                    esc(text)
                ));
            }
            s.push_str("</ul>\n");
        }
        for (heading, table) in &self.tables {
            s.push_str(&format!("<h2>{}</h2>\n", esc(heading)));
            s.push_str(&table.html());
        }
        for f in &self.figures {
            s.push_str(&format!("<h2>{}</h2>\n<figure>\n", esc(&f.title)));
            let data = base64::engine::general_purpose::STANDARD.encode(&f.bytes);
            s.push_str(&format!(
                "<img src=\"data:{};base64,{}\" alt=\"{}\">\n",
                f.mime,
                data,
                esc(&f.title)
            ));
            s.push_str(&format!("<figcaption>{}", esc(&f.caption)));
            if !f.files.is_empty() {
                s.push_str(" <span class=\"files\">Files:");
                for name in &f.files {
                    s.push_str(&format!(" <a href=\"{0}\">{0}</a>", esc(name)));
                }
                s.push_str("</span>");
            }
            s.push_str("</figcaption>\n</figure>\n");
        }
        if let Some(t) = &self.scenario_toml {
            s.push_str("<h2>Scenario (TOML)</h2>\n<pre>");
            s.push_str(&esc(t));
            s.push_str("</pre>\n");
        }
        s.push_str("</body>\n</html>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_provenance_line_names_version_and_command() {
        assert_eq!(provenance("", ""), None);
        let p = provenance("0.1.0", "trustcov run a.toml").unwrap();
        assert!(p.contains("0.1.0") && p.contains("trustcov run a.toml"));
    }

    #[test]
    fn escaping_neutralises_markup() {
        assert_eq!(
            esc("<a href='x'>&\"</a>"),
            "&lt;a href=&#39;x&#39;&gt;&amp;&quot;&lt;/a&gt;"
        );
    }
}
