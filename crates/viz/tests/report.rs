//! The HTML report escapes everything and references only the given files.

use viz::{referenced_files, report_html, FigureRef, Report, SummaryRow};

fn sample() -> Report {
    Report {
        title: "Run <A> & \"friends\"".into(),
        notes: vec!["quick scale: W = 100 D <b>not bold</b>".into()],
        summary: vec![
            SummaryRow {
                symbol: "p̄_ss".into(),
                description: "steady pressure, mean over 2000 ≤ t̄ ≤ 4000".into(),
                value: "1.21".into(),
                unit: "–".into(),
            },
            SummaryRow {
                symbol: "Ī_t^ss".into(),
                description: "<script>alert(1)</script>".into(),
                value: "1 < 2".into(),
                unit: "N s/m".into(),
            },
        ],
        figures: vec![
            FigureRef {
                file: "figures/pressure.png".into(),
                caption: "p̄ vs t̄ (Fig. 5b)".into(),
            },
            FigureRef {
                file: "figures/a&b \"q\".png".into(),
                caption: "odd name".into(),
            },
            FigureRef {
                file: "https://example.com/x.png".into(),
                caption: "not allowed".into(),
            },
            FigureRef {
                file: "../outside.png".into(),
                caption: "not allowed either".into(),
            },
        ],
        case_text: "[case]\nname = \"a<b>&c\"\n</pre><img src=\"evil.png\">\n".into(),
    }
}

#[test]
fn report_escapes_and_references_only_given_files() {
    let html = report_html(&sample());
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<title>Run &lt;A&gt; &amp; &quot;friends&quot;</title>"));
    assert!(html.contains("p̄<sub>ss</sub>"));
    assert!(html.contains("Ī<sub>t</sub><sup>ss</sup>"));
    assert!(!html.contains("<script>"));
    assert!(!html.contains("<b>not bold</b>"));
    assert!(html.contains("1 &lt; 2"));
    assert!(html.contains("<pre>[case]\nname = &quot;a&lt;b&gt;&amp;c&quot;\n&lt;/pre&gt;&lt;img src=&quot;evil.png&quot;&gt;\n</pre>"));
    assert_eq!(html.matches("<pre>").count(), 1);
    assert!(html.contains("<figcaption>p̄ vs t̄ (Fig. 5b)"));

    let refs = referenced_files(&html);
    assert_eq!(
        refs,
        vec![
            "figures/pressure.png".to_string(),
            "figures/a&b \"q\".png".to_string()
        ]
    );
    // self-contained: no links, stylesheets, scripts or absolute/remote references
    assert!(!html.contains("<link") && !html.contains("<script") && !html.contains("url("));
    assert!(html.contains("figure omitted"));
}

#[test]
fn referenced_files_parser() {
    let html = r#"<img src="a.png"><img SRC='b.png'><a href="c.html">x</a><img data-src="no.png"><img src="a.png"><img src=bare.png>"#;
    assert_eq!(referenced_files(html), vec!["a.png", "b.png", "c.html"]);
    assert!(referenced_files("").is_empty());
    assert!(referenced_files("<img src=\"unterminated").is_empty());
    assert!(referenced_files(" src=").is_empty());
}

#[test]
fn empty_report_is_valid_html() {
    let html = report_html(&Report::default());
    assert!(html.contains("<pre></pre>"));
    assert!(referenced_files(&html).is_empty());
}
