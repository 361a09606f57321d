//! The page's shape (issue 25, item 6): a table of contents that names every section once, by a
//! heading no other section has, each link landing on its section; the 50-row table of every
//! quantity in an appendix, last; and a page that says each thing once (a rear corner's page said
//! "a rear corner has no rack" for each of ten charts).

use crate::support::{html_text, root, stderr};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// `wishbone report ARGS --no-3d --quiet -o DIR/r`'s page.
fn page(dir: &Path, args: &[&str]) -> String {
    let out = dir.join("r");
    let o = Command::new(env!("CARGO_BIN_EXE_wishbone"))
        .arg("report")
        .args(args)
        .args(["--no-3d", "--quiet", "-o", out.to_str().unwrap()])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::read_to_string(out.join("index.html")).unwrap()
}

/// Each `<tag …>…</tag>` element's inner HTML, in page order.
fn elements<'a>(html: &'a str, tag: &str) -> Vec<&'a str> {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find(&open) {
        let after = &rest[i + open.len()..];
        // `<p` must not match `<path`, `<section` not `<sectionx`.
        if !after.starts_with(['>', ' ']) {
            rest = after;
            continue;
        }
        let body = &after[after.find('>').unwrap() + 1..];
        let end = body.find(&close).unwrap_or_else(|| panic!("an unclosed <{tag}>"));
        out.push(&body[..end]);
        rest = &body[end..];
    }
    out
}

/// The value of attribute `name` in the first tag of `html` that has it.
fn attr<'a>(html: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let i = html.find(&key)? + key.len();
    Some(&html[i..i + html[i..].find('"')?])
}

/// (id, h2 text) of every `<section>`, in page order.
fn sections(html: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("<section ") {
        let tag_end = i + rest[i..].find('>').unwrap();
        let id = attr(&rest[i..=tag_end], "id").unwrap_or_else(|| panic!("a section without an id: {}", &rest[i..=tag_end])).to_string();
        let body = &rest[tag_end..];
        let end = body.find("</section>").unwrap();
        let h2 = elements(&body[..end], "h2");
        assert_eq!(h2.len(), 1, "section {id} has {} h2 headings", h2.len());
        out.push((id, html_text(h2[0])));
        rest = &body[end..];
    }
    out
}

/// (href, text) of the table of contents' links.
fn toc(html: &str) -> Vec<(String, String)> {
    let nav = elements(html, "nav");
    assert_eq!(nav.len(), 1, "one table of contents");
    elements(nav[0], "a")
        .into_iter()
        .zip(nav[0].match_indices("<a ").map(|(i, _)| attr(&nav[0][i..], "href").unwrap().to_string()))
        .map(|(a, href)| (href, html_text(a)))
        .collect()
}

fn assert_toc_is_the_sections(html: &str, what: &str) {
    let secs = sections(html);
    let links = toc(html);
    // Every section once, in page order, under its own heading; each link lands on it.
    let want: Vec<(String, String)> = secs.iter().map(|(id, h)| (format!("#{id}"), h.clone())).collect();
    assert_eq!(links, want, "{what}: the table of contents is not the sections' headings");
    let mut seen = BTreeMap::new();
    for (_, h) in &secs {
        *seen.entry(h.to_lowercase()).or_insert(0) += 1;
    }
    assert!(seen.values().all(|&n| n == 1), "{what}: a heading names two sections: {seen:?}");
    // No heading is another's first word (as "Roll" was "Roll and anti-geometry"'s).
    for (_, a) in &secs {
        for (_, b) in &secs {
            assert!(a == b || !b.starts_with(&format!("{a} ")), "{what}: `{a}` and `{b}` read alike");
        }
    }
    // Every id of the page is one element's.
    let mut ids = BTreeMap::new();
    for (i, _) in html.match_indices(" id=\"") {
        *ids.entry(attr(&html[i..], "id").unwrap()).or_insert(0) += 1;
    }
    assert!(ids.values().all(|&n| n == 1), "{what}: repeated ids {ids:?}");
    // Every in-page link resolves.
    for (i, _) in html.match_indices(" href=\"#") {
        let id = &attr(&html[i..], "href").unwrap()[1..];
        assert!(ids.contains_key(id), "{what}: a link to #{id}, which is no element's id");
    }
    // The appendix, the table of every quantity, is the last section.
    let (last_id, last) = secs.last().unwrap();
    assert_eq!((last_id.as_str(), last.as_str()), ("appendix", "Appendix: every quantity"), "{what}");
    let appendix = &html[html.find("<section id=\"appendix\"").unwrap()..];
    let rows = elements(&appendix[..appendix.find("</section>").unwrap()], "tbody")[0].matches("<tr>").count();
    assert!(rows >= 40, "{what}: the appendix has {rows} rows");
    let metrics = &html[html.find("<section id=\"metrics\"").unwrap()..];
    let metrics = &metrics[..metrics.find("</section>").unwrap()];
    assert!(metrics.matches("<tr>").count() < 20 && metrics.contains("href=\"#appendix\""), "{what}: the key metrics hold the long table");
}

#[test]
fn the_table_of_contents_names_every_section_once_and_the_appendix_is_last() {
    let t = tempfile::tempdir().unwrap();
    // With a baseline (the hardpoints section) and load cases, and a rear corner without either.
    let front = page(t.path(), &["designs/fsae-front.yaml", "--baseline", "designs/road-front.yaml"]);
    assert_toc_is_the_sections(&front, "fsae-front vs road-front");
    let secs: Vec<String> = sections(&front).into_iter().map(|(_, h)| h).collect();
    for h in ["Hardpoints against the baseline", "Loads", "Roll centre and anti-geometry", "Axle in roll", "Spring and damper"] {
        assert!(secs.iter().any(|s| s == h), "no `{h}` in {secs:?}");
    }
    let t2 = tempfile::tempdir().unwrap();
    assert_toc_is_the_sections(&page(t2.path(), &["designs/fsae-rear.yaml"]), "fsae-rear");
}

/// The sentences of the page's prose (paragraphs, list items, captions), as a reader reads them.
fn sentences(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for tag in ["p", "li", "figcaption"] {
        for e in elements(html, tag) {
            let t = html_text(e).split_whitespace().collect::<Vec<_>>().join(" ");
            // Sentences, and the clauses after a colon (`chart: reason` said once a chart is the
            // reason said again); short ones (`the axle in roll`) are names, not statements.
            for s in t.split_inclusive(". ").flat_map(|s| s.split(": ")) {
                let s = s.trim().trim_end_matches('.').to_string();
                if s.split(' ').count() >= 6 {
                    out.push(s);
                }
            }
        }
    }
    out
}

fn assert_no_sentence_repeats(html: &str, what: &str) {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for s in sentences(html) {
        *seen.entry(s).or_insert(0) += 1;
    }
    let repeated: Vec<String> = seen.into_iter().filter(|(_, n)| *n > 1).map(|(s, n)| format!("{n}× {s}")).collect();
    assert!(repeated.is_empty(), "{what} repeats itself:\n  {}", repeated.join("\n  "));
}

#[test]
fn the_rear_page_says_each_thing_once() {
    let t = tempfile::tempdir().unwrap();
    let rear = page(t.path(), &["designs/fsae-rear.yaml"]);
    assert_no_sentence_repeats(&rear, "fsae-rear's page");
    // The charts that do not apply, each reason once with its charts.
    let no_rack = "a rear corner has no rack, so there is no steering sweep or (λ, rack) surface";
    assert_eq!(html_text(&rear).matches(no_rack).count(), 1);
    let item = elements(&rear, "li").into_iter().map(html_text).find(|l| l.contains(no_rack)).unwrap();
    for chart in ["steer-angle", "ackermann", "steer-ratio", "camber-steer", "caster-steer", "surface-camber", "surface-wz"] {
        assert!(item.contains(chart), "`{chart}` is not listed with its reason: {item}");
    }
    // The committed page too (with its views; committed_reports_are_current holds it to the code).
    let committed = root().join("reports/fsae-rear/index.html");
    if committed.is_file() {
        assert_no_sentence_repeats(&std::fs::read_to_string(committed).unwrap(), "reports/fsae-rear/index.html");
    }
    // Green bands are explained only where a chart draws one, naming the charts.
    let front = page(t.path(), &["designs/fsae-front.yaml"]);
    assert_no_sentence_repeats(&front, "fsae-front's page");
    for sec in elements(&front, "section") {
        let lead = elements(sec, "p").first().map(|p| html_text(p)).unwrap_or_default();
        let charts: Vec<&str> =
            sec.match_indices("alt=\"chart ").map(|(i, _)| &sec[i + 11..i + 11 + sec[i + 11..].find('"').unwrap()]).collect();
        if let Some(at) = lead.find("Green bands") {
            let named = &lead[at..];
            assert!(charts.iter().any(|c| named.contains(c)), "a band sentence naming no chart of its section: {lead}");
        }
    }
    // fsae-front's toe (over travel) and camber-gain (at design) targets are drawn in Ride and bump.
    let ride = elements(&front, "section").into_iter().find(|s| s.contains("<h2>Ride and bump</h2>")).unwrap();
    assert!(html_text(ride).contains("Green bands are the design's targets, on toe and camber-gain."), "{}", html_text(ride));
}
