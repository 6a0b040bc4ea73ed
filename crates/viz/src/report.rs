//! A self-contained HTML run report: title, notes, a summary table in the
//! paper's notation, figures referenced by relative file name, and the
//! resolved case file. Inline CSS only; no scripts, fonts or other external
//! resources. All caller text is HTML-escaped.

use crate::util::escape_xml;

/// One row of the summary table.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SummaryRow {
    /// Symbol in the paper's notation with TeX-like sub/superscripts:
    /// `"p̄_ss"` → p̄<sub>ss</sub>, `"Ī_t^ss"` → Ī<sub>t</sub><sup>ss</sup>,
    /// `"x_{t,0}"` (braces group). Everything is escaped.
    pub symbol: String,
    /// What the quantity is, e.g. "steady pressure (mean over 2000 ≤ t̄ ≤ 4000)".
    pub description: String,
    /// The value, already formatted by the caller (e.g. "1.21 ± 0.03").
    pub value: String,
    /// Unit, e.g. "–" (dimensionless) or "m/s".
    pub unit: String,
}

/// A figure shown in the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FigureRef {
    /// File name relative to the report, e.g. "figures/pressure.png". A name
    /// that is not a plain relative path (absolute, a URL, `..`, a backslash)
    /// is not linked; the report shows a notice instead.
    pub file: String,
    /// Caption text.
    pub caption: String,
}

/// The content of a run report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Page title and heading.
    pub title: String,
    /// Paragraphs under the heading (e.g. "quick scale: W = 100 D").
    pub notes: Vec<String>,
    /// Summary table rows.
    pub summary: Vec<SummaryRow>,
    /// Figures, in display order.
    pub figures: Vec<FigureRef>,
    /// The resolved case file text, shown verbatim in a `<pre>` block.
    pub case_text: String,
}

const CSS: &str =
    "body{font-family:'DejaVu Sans',Verdana,sans-serif;max-width:60rem;margin:2rem auto;\
padding:0 1rem;color:#222;line-height:1.45}h1{font-size:1.6rem;border-bottom:2px solid #ccc;\
padding-bottom:.3rem}h2{font-size:1.2rem;margin-top:2rem}table{border-collapse:collapse;width:100%}\
th,td{border:1px solid #ccc;padding:.3rem .6rem;text-align:left;vertical-align:top}\
th{background:#f2f2f2}td.v{font-family:monospace;white-space:nowrap}figure{margin:1.5rem 0}\
figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9rem;color:#555}\
pre{background:#f7f7f7;border:1px solid #ddd;padding:.8rem;overflow-x:auto;font-size:.85rem}\
.missing{color:#a00}";

/// Renders a symbol written with `_sub` / `^sup` (optionally `{…}`-grouped)
/// as escaped HTML with `<sub>`/`<sup>`.
pub fn symbol_html(symbol: &str) -> String {
    let mut out = String::new();
    let mut chars = symbol.chars().peekable();
    while let Some(c) = chars.next() {
        let tag = match c {
            '_' => "sub",
            '^' => "sup",
            c => {
                out.push_str(&escape_xml(c.encode_utf8(&mut [0; 4])));
                continue;
            }
        };
        let mut group = String::new();
        if chars.peek() == Some(&'{') {
            chars.next();
            for c in chars.by_ref() {
                if c == '}' {
                    break;
                }
                group.push(c);
            }
        } else {
            while let Some(&c) = chars.peek() {
                if c == '_' || c == '^' || c.is_whitespace() || c == '/' || c == ',' || c == ')' {
                    break;
                }
                group.push(c);
                chars.next();
            }
        }
        if group.is_empty() {
            out.push(c);
        } else {
            out.push_str(&format!("<{tag}>{}</{tag}>", escape_xml(&group)));
        }
    }
    out
}

/// Whether `file` is a plain relative path that stays below the report.
fn is_plain_relative(file: &str) -> bool {
    !file.is_empty()
        && !file.starts_with('/')
        && !file.contains('\\')
        && !file.contains(':')
        && !file.split('/').any(|part| part == ".." || part.is_empty())
        && !file.chars().any(char::is_control)
}

/// The report as one self-contained HTML page.
pub fn report_html(r: &Report) -> String {
    let mut h = String::with_capacity(4096 + r.case_text.len() * 2);
    let title = escape_xml(&r.title);
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str(&format!(
        "<title>{title}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{title}</h1>\n"
    ));
    for note in &r.notes {
        h.push_str(&format!("<p>{}</p>\n", escape_xml(note)));
    }
    if !r.summary.is_empty() {
        h.push_str("<h2>Summary</h2>\n<table>\n<tr><th>Symbol</th><th>Quantity</th><th>Value</th><th>Unit</th></tr>\n");
        for row in &r.summary {
            h.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td class=\"v\">{}</td><td>{}</td></tr>\n",
                symbol_html(&row.symbol),
                escape_xml(&row.description),
                escape_xml(&row.value),
                escape_xml(&row.unit)
            ));
        }
        h.push_str("</table>\n");
    }
    if !r.figures.is_empty() {
        h.push_str("<h2>Figures</h2>\n");
        for f in &r.figures {
            let cap = escape_xml(&f.caption);
            if is_plain_relative(&f.file) {
                let file = escape_xml(&f.file);
                h.push_str(&format!(
                    "<figure>\n<img src=\"{file}\" alt=\"{cap}\">\n<figcaption>{cap} <code>({file})</code></figcaption>\n</figure>\n"
                ));
            } else {
                h.push_str(&format!(
                    "<figure>\n<p class=\"missing\">figure omitted: {:?} is not a relative file name</p>\n<figcaption>{cap}</figcaption>\n</figure>\n",
                    escape_xml(&f.file)
                ));
            }
        }
    }
    h.push_str("<h2>Case file</h2>\n<pre>");
    h.push_str(&escape_xml(&r.case_text));
    h.push_str("</pre>\n</body>\n</html>\n");
    h
}

/// Decodes the five entities [`report_html`] produces (and numeric ones).
fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        rest = &rest[i..];
        let Some(end) = rest.find(';') else { break };
        let ent = &rest[1..end];
        let decoded = match ent {
            "amp" => Some('&'),
            "lt" => Some('<'),
            "gt" => Some('>'),
            "quot" => Some('"'),
            "apos" => Some('\''),
            _ => ent
                .strip_prefix('#')
                .and_then(|n| match n.strip_prefix(['x', 'X']) {
                    Some(hex) => u32::from_str_radix(hex, 16).ok(),
                    None => n.parse().ok(),
                })
                .and_then(char::from_u32),
        };
        match decoded {
            Some(c) => {
                out.push(c);
                rest = &rest[end + 1..];
            }
            None => {
                out.push('&');
                rest = &rest[1..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// Every resource an HTML page references through `src="…"` or `href="…"`
/// attributes (double- or single-quoted), unescaped, in order, without
/// duplicates. Used to check that every file a report names exists.
pub fn referenced_files(html: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let lower = html.to_ascii_lowercase();
    for attr in ["src=", "href="] {
        let mut from = 0;
        while let Some(i) = lower[from..].find(attr) {
            let start = from + i + attr.len();
            from = start;
            // the attribute name must start a word (not e.g. "data-src=")
            let before = lower[..from - attr.len()].chars().next_back();
            if !before.is_some_and(char::is_whitespace) {
                continue;
            }
            let Some(q) = html[start..]
                .chars()
                .next()
                .filter(|c| *c == '"' || *c == '\'')
            else {
                continue;
            };
            let Some(len) = html[start + 1..].find(q) else {
                break;
            };
            let value = unescape(&html[start + 1..start + 1 + len]);
            from = start + 1 + len;
            if !out.contains(&value) {
                out.push(value);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbols_get_sub_and_superscripts() {
        assert_eq!(symbol_html("p̄_ss"), "p̄<sub>ss</sub>");
        assert_eq!(symbol_html("Ī_t^ss"), "Ī<sub>t</sub><sup>ss</sup>");
        assert_eq!(symbol_html("x_{t,0}"), "x<sub>t,0</sub>");
        assert_eq!(symbol_html("w/D"), "w/D");
        assert_eq!(symbol_html("a<b_c&d"), "a&lt;b<sub>c&amp;d</sub>");
        assert_eq!(symbol_html("_"), "_");
        assert_eq!(symbol_html("x_{unclosed"), "x<sub>unclosed</sub>");
    }

    #[test]
    fn unescape_inverts_escape() {
        let s = "a&b<c>\"d'e &unknown; &#x263A; &";
        assert_eq!(unescape(&escape_xml(s)), s);
        assert_eq!(unescape("&#9786;"), "☺");
    }

    #[test]
    fn relative_paths() {
        assert!(is_plain_relative("figures/p.png"));
        assert!(is_plain_relative("p.png"));
        for bad in [
            "",
            "/etc/passwd",
            "../x.png",
            "http://x/y.png",
            "a//b",
            "C:\\x",
            "a\\b",
        ] {
            assert!(!is_plain_relative(bad), "{bad}");
        }
    }
}
