//! The visible strokes as SVG: one Inkscape layer per line set, each stroke a filled outline
//! of its varying width (what the raster draws), carrying its centreline and widths in `data-`
//! attributes so tools and tests can read the strokes back exactly.

use std::collections::BTreeSet;
use std::fmt::Write;

use glam::Vec2;

use super::{Stroke, StrokePoint};

/// One line set's strokes, under its name.
#[derive(Clone, Copy, Debug)]
pub struct Group<'a> {
    pub name: &'a str,
    pub strokes: &'a [Stroke],
}

/// Why a document could not be read back.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SvgError {
    #[error("the document is {0} bytes, over the {MAX_BYTES} byte limit")]
    TooLarge(usize),
    #[error("the document has over {MAX_POINTS} stroke points")]
    TooManyPoints,
    #[error("no <svg> element: not a document this writer made")]
    NotSvg,
    #[error("a tag opened at byte {0} is never closed")]
    UnclosedTag(usize),
    #[error("malformed attribute in the tag at byte {0}")]
    BadAttribute(usize),
    #[error("unknown or malformed entity {0:?}")]
    BadEntity(String),
    #[error("a stroke outside any group, at byte {0}")]
    StrokeOutsideGroup(usize),
    #[error("a group closed at byte {0} was never opened, or one is never closed")]
    Unbalanced(usize),
    #[error("a group at byte {0} has no inkscape:label")]
    Unnamed(usize),
    #[error("bad number {text:?} in the stroke at byte {at}")]
    BadNumber { at: usize, text: String },
    #[error("the stroke at byte {at} has {points} points but {widths} widths")]
    WidthCount {
        at: usize,
        points: usize,
        widths: usize,
    },
}

/// The largest document `read` accepts.
pub const MAX_BYTES: usize = 256 << 20;
/// The most stroke points `read` accepts in one document.
pub const MAX_POINTS: usize = 10_000_000;

const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";

/// The SVG document of a `width x height` frame.
pub fn write(width: u32, height: u32, groups: &[Group]) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    // Writing into a String cannot fail.
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"{INKSCAPE_NS}\" \
         version=\"1.1\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\">"
    );
    let mut ids = BTreeSet::new();
    for g in groups {
        let id = unique_id(g.name, &mut ids);
        let _ = writeln!(
            out,
            "<g id=\"{id}\" inkscape:groupmode=\"layer\" inkscape:label=\"{}\">",
            escape(g.name)
        );
        for stroke in g.strokes {
            write_stroke(&mut out, stroke);
        }
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

/// Reads back what `write` wrote (for tests and tools): each group's name and strokes.
pub fn read(svg: &str) -> Result<Vec<(String, Vec<Stroke>)>, SvgError> {
    read_within(svg, MAX_BYTES, MAX_POINTS)
}

/// `read` under given limits (small ones let the tests reach them cheaply).
fn read_within(
    svg: &str,
    max_bytes: usize,
    max_points: usize,
) -> Result<Vec<(String, Vec<Stroke>)>, SvgError> {
    if svg.len() > max_bytes {
        return Err(SvgError::TooLarge(svg.len()));
    }
    let mut groups = Vec::new();
    // The group being read: what `write` nests is one level deep.
    let mut open: Option<(String, Vec<Stroke>)> = None;
    let mut seen_svg = false;
    let mut points = 0usize;
    for tag in tags(svg) {
        let tag = tag?;
        match tag.name {
            "svg" => seen_svg = true,
            "g" => {
                if open.is_some() {
                    return Err(SvgError::Unbalanced(tag.at));
                }
                let label = tag
                    .attr("inkscape:label")?
                    .ok_or(SvgError::Unnamed(tag.at))?;
                open = Some((unescape(label)?, Vec::new()));
                if tag.self_closing {
                    groups.extend(open.take());
                }
            }
            "/g" => groups.push(open.take().ok_or(SvgError::Unbalanced(tag.at))?),
            "path" => {
                let (Some(p), Some(w)) = (tag.attr("data-points")?, tag.attr("data-widths")?)
                else {
                    continue;
                };
                let (_, strokes) = open.as_mut().ok_or(SvgError::StrokeOutsideGroup(tag.at))?;
                // Counted before the stroke is allocated.
                points += p.split_ascii_whitespace().count();
                if points > max_points {
                    return Err(SvgError::TooManyPoints);
                }
                strokes.push(parse_stroke(tag.at, p, w)?);
            }
            _ => {}
        }
    }
    if open.is_some() {
        return Err(SvgError::Unbalanced(svg.len()));
    }
    if !seen_svg {
        return Err(SvgError::NotSvg);
    }
    Ok(groups)
}

/// `name` as an XML id (an NCName: a letter or `_`, then letters, digits, `-`, `_`, `.`),
/// unlike any id already used.
fn unique_id(name: &str, used: &mut BTreeSet<String>) -> String {
    let mut id: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !id.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        id.insert(0, '_');
    }
    let mut candidate = id.clone();
    let mut n = 2;
    while used.contains(&candidate) {
        candidate = format!("{id}-{n}");
        n += 1;
    }
    used.insert(candidate.clone());
    candidate
}

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // XML 1.0 cannot carry most control characters even as references.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push('\u{fffd}'),
            c if matches!(c, '\t' | '\n' | '\r') => {
                let _ = write!(out, "&#{};", c as u32);
            }
            c => out.push(c),
        }
    }
    out
}

fn unescape(s: &str) -> Result<String, SvgError> {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        rest = &rest[i..];
        let end = rest
            .find(';')
            .ok_or_else(|| SvgError::BadEntity(rest.chars().take(12).collect()))?;
        let entity = &rest[1..end];
        out.push(entity_char(entity).ok_or_else(|| SvgError::BadEntity(entity.to_string()))?);
        rest = &rest[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

fn entity_char(e: &str) -> Option<char> {
    match e {
        "amp" => Some('&'),
        "lt" => Some('<'),
        "gt" => Some('>'),
        "quot" => Some('"'),
        "apos" => Some('\''),
        _ => {
            let code = if let Some(hex) = e.strip_prefix("#x").or_else(|| e.strip_prefix("#X")) {
                u32::from_str_radix(hex, 16).ok()?
            } else {
                e.strip_prefix('#')?.parse().ok()?
            };
            char::from_u32(code)
        }
    }
}

/// The stroke's valid points: a NaN or infinity is never written.
fn finite_points(stroke: &Stroke) -> Vec<StrokePoint> {
    stroke
        .iter()
        .filter(|p| p.p.is_finite() && p.width.is_finite() && p.width >= 0.0)
        .copied()
        .collect()
}

fn write_stroke(out: &mut String, stroke: &Stroke) {
    let pts = finite_points(stroke);
    if pts.is_empty() {
        return;
    }
    out.push_str("<path d=\"");
    outline(out, &pts);
    out.push_str("\" fill=\"#000000\" stroke=\"none\" data-points=\"");
    for (i, p) in pts.iter().enumerate() {
        let sep = if i == 0 { "" } else { " " };
        let _ = write!(out, "{sep}{:.3},{:.3}", p.p.x, p.p.y);
    }
    out.push_str("\" data-widths=\"");
    for (i, p) in pts.iter().enumerate() {
        let sep = if i == 0 { "" } else { " " };
        let _ = write!(out, "{sep}{:.3}", p.width);
    }
    out.push_str("\"/>\n");
}

/// The path data of the stroke's outline: the left offset forward, a round cap, the right
/// offset back, a round cap. Points that repeat their predecessor give no direction and are
/// dropped; a stroke left with one point is a circle.
fn outline(out: &mut String, pts: &[StrokePoint]) {
    let mut path: Vec<StrokePoint> = Vec::with_capacity(pts.len());
    for p in pts {
        match path.last_mut() {
            Some(last) if last.p.distance(p.p) < 1e-4 => last.width = last.width.max(p.width),
            _ => path.push(*p),
        }
    }
    let [first, .., last] = path.as_slice() else {
        if let Some(p) = path.first() {
            circle(out, p.p, p.width * 0.5);
        }
        return;
    };
    let normals = vertex_normals(&path);
    let side = |sign: f32, i: usize| path[i].p + normals[i] * (sign * 0.5 * path[i].width);
    let n = path.len();
    let _ = write!(out, "M{}", xy(side(1.0, 0)));
    for i in 1..n {
        let _ = write!(out, " L{}", xy(side(1.0, i)));
    }
    let r = 0.5 * last.width;
    let _ = write!(out, " A{r:.3},{r:.3} 0 0 1 {}", xy(side(-1.0, n - 1)));
    for i in (0..n - 1).rev() {
        let _ = write!(out, " L{}", xy(side(-1.0, i)));
    }
    let r = 0.5 * first.width;
    let _ = write!(out, " A{r:.3},{r:.3} 0 0 1 {} Z", xy(side(1.0, 0)));
}

/// At each vertex, the left normal (up for a stroke going right on a y-down screen) scaled so
/// the offset keeps its distance from both segments at a join, up to a miter limit of 2.
fn vertex_normals(path: &[StrokePoint]) -> Vec<Vec2> {
    let left = |a: Vec2, b: Vec2| {
        let d = (b - a).normalize_or_zero();
        Vec2::new(d.y, -d.x)
    };
    let seg: Vec<Vec2> = path.windows(2).map(|w| left(w[0].p, w[1].p)).collect();
    (0..path.len())
        .map(|i| {
            let before = seg.get(i.wrapping_sub(1)).copied();
            let after = seg.get(i).copied();
            match (before, after) {
                (Some(a), Some(b)) => {
                    let m = (a + b).normalize_or(b);
                    m / m.dot(b).max(0.5)
                }
                (Some(a), None) => a,
                (None, Some(b)) => b,
                (None, None) => Vec2::ZERO,
            }
        })
        .collect()
}

fn circle(out: &mut String, c: Vec2, r: f32) {
    let (l, rt) = (c - Vec2::new(r, 0.0), c + Vec2::new(r, 0.0));
    let _ = write!(
        out,
        "M{} A{r:.3},{r:.3} 0 1 0 {} A{r:.3},{r:.3} 0 1 0 {} Z",
        xy(l),
        xy(rt),
        xy(l)
    );
}

fn xy(p: Vec2) -> String {
    format!("{:.3},{:.3}", p.x, p.y)
}

fn parse_stroke(at: usize, points: &str, widths: &str) -> Result<Stroke, SvgError> {
    let (np, nw) = (
        points.split_ascii_whitespace().count(),
        widths.split_ascii_whitespace().count(),
    );
    if np != nw {
        return Err(SvgError::WidthCount {
            at,
            points: np,
            widths: nw,
        });
    }
    let num = |text: &str| -> Result<f32, SvgError> {
        match text.parse::<f32>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(SvgError::BadNumber {
                at,
                text: text.to_string(),
            }),
        }
    };
    points
        .split_ascii_whitespace()
        .zip(widths.split_ascii_whitespace())
        .map(|(p, w)| {
            let (x, y) = p.split_once(',').ok_or_else(|| SvgError::BadNumber {
                at,
                text: p.to_string(),
            })?;
            Ok(StrokePoint {
                p: Vec2::new(num(x)?, num(y)?),
                width: num(w)?,
            })
        })
        .collect()
}

/// One start or end tag.
struct Tag<'a> {
    at: usize,
    /// The element name, `/name` for an end tag.
    name: &'a str,
    /// The text after the name, up to the closing `>` (or `/>`).
    attrs: &'a str,
    self_closing: bool,
}

impl<'a> Tag<'a> {
    /// The raw (still escaped) value of attribute `name`.
    fn attr(&self, name: &str) -> Result<Option<&'a str>, SvgError> {
        let bad = SvgError::BadAttribute(self.at);
        let mut rest = self.attrs.trim_start();
        while !rest.is_empty() {
            let eq = rest.find('=').ok_or(bad.clone())?;
            let key = rest[..eq].trim();
            let after = rest[eq + 1..].trim_start();
            let quote = after.chars().next().ok_or(bad.clone())?;
            if quote != '"' && quote != '\'' {
                return Err(bad);
            }
            let body = &after[1..];
            let end = body.find(quote).ok_or(bad.clone())?;
            if key == name {
                return Ok(Some(&body[..end]));
            }
            rest = body[end + 1..].trim_start();
        }
        Ok(None)
    }
}

/// The document's tags in order, skipping the XML declaration, comments and doctype.
fn tags(svg: &str) -> impl Iterator<Item = Result<Tag<'_>, SvgError>> {
    let mut pos = 0;
    std::iter::from_fn(move || loop {
        let start = pos + svg.get(pos..)?.find('<')?;
        let rest = &svg[start..];
        if rest.starts_with("<!--") {
            let Some(end) = rest.find("-->") else {
                pos = svg.len();
                return Some(Err(SvgError::UnclosedTag(start)));
            };
            pos = start + end + 3;
            continue;
        }
        let Some(end) = rest.find('>') else {
            pos = svg.len();
            return Some(Err(SvgError::UnclosedTag(start)));
        };
        pos = start + end + 1;
        if rest.starts_with("<?") || rest.starts_with("<!") {
            continue;
        }
        let inner = &rest[1..end];
        let (inner, self_closing) = match inner.strip_suffix('/') {
            Some(i) => (i, true),
            None => (inner, false),
        };
        let name_end = inner
            .find(|c: char| c.is_ascii_whitespace())
            .unwrap_or(inner.len());
        return Some(Ok(Tag {
            at: start,
            name: &inner[..name_end],
            attrs: &inner[name_end..],
            self_closing,
        }));
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f32, y: f32, width: f32) -> StrokePoint {
        StrokePoint {
            p: Vec2::new(x, y),
            width,
        }
    }

    fn sample() -> Vec<(String, Vec<Stroke>)> {
        vec![
            (
                "silhouette".to_string(),
                vec![
                    vec![
                        pt(1.25, 2.5, 1.5),
                        pt(30.125, 4.0, 2.0),
                        pt(60.0, 40.333, 0.0),
                    ],
                    vec![pt(10.0, 10.0, 4.0)],
                ],
            ),
            (
                "a <b> & \"c\" 'd'".to_string(),
                vec![vec![pt(-5.5, 1000.0009, 0.3), pt(1919.999, 0.001, 12.5)]],
            ),
            ("empty".to_string(), vec![]),
            ("a <b> & \"c\" 'd'".to_string(), vec![]),
        ]
    }

    fn write_all(groups: &[(String, Vec<Stroke>)]) -> String {
        let gs: Vec<Group> = groups
            .iter()
            .map(|(name, strokes)| Group { name, strokes })
            .collect();
        write(1920, 1080, &gs)
    }

    /// Balanced tags, quoted attributes, entity-only `&`, no text outside tags but spaces.
    fn check_well_formed(svg: &str) {
        let mut stack: Vec<&str> = Vec::new();
        let mut pos = 0;
        let mut roots = 0;
        while let Some(i) = svg[pos..].find('<') {
            assert!(svg[pos..pos + i].trim().is_empty(), "text at {pos}");
            let start = pos + i;
            let end = start + svg[start..].find('>').expect("tag closed");
            pos = end + 1;
            let inner = &svg[start + 1..end];
            if inner.starts_with('?') {
                assert_eq!(start, 0, "the declaration comes first");
                continue;
            }
            let tag = tags(&svg[start..]).next().expect("a tag").expect("parses");
            let mut rest = tag.attrs.trim();
            let mut keys = BTreeSet::new();
            while !rest.is_empty() {
                let eq = rest.find('=').expect("key=value");
                let key = rest[..eq].trim();
                assert!(keys.insert(key), "attribute {key} repeated");
                let body = rest[eq + 1..].strip_prefix('"').expect("quoted value");
                let close = body.find('"').expect("value closed");
                let value = &body[..close];
                assert!(!value.contains('<'), "raw < in {value}");
                unescape(value).expect("entities in attribute");
                rest = body[close + 1..].trim_start();
            }
            if let Some(name) = tag.name.strip_prefix('/') {
                assert_eq!(stack.pop(), Some(name), "end tag at {start}");
            } else if !tag.self_closing {
                if stack.is_empty() {
                    roots += 1;
                }
                stack.push(tag.name);
            }
        }
        assert!(svg[pos..].trim().is_empty());
        assert!(stack.is_empty(), "unclosed {stack:?}");
        assert_eq!(roots, 1);
    }

    /// The real XML parser's word, where python3 is installed.
    fn check_with_python(svg: &str) {
        let Ok(dir) = tempfile::tempdir() else { return };
        let file = dir.path().join("lines.svg");
        std::fs::write(&file, svg).expect("temp file");
        let run = std::process::Command::new("python3")
            .arg("-c")
            .arg("import xml.dom.minidom,sys; xml.dom.minidom.parse(sys.argv[1])")
            .arg(&file)
            .output();
        if let Ok(out) = run {
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
    }

    #[test]
    fn round_trip_keeps_names_points_and_widths() {
        let groups = sample();
        let back = read(&write_all(&groups)).expect("reads back");
        assert_eq!(back.len(), groups.len());
        for ((name, strokes), (rname, rstrokes)) in groups.iter().zip(&back) {
            assert_eq!(name, rname);
            assert_eq!(strokes.len(), rstrokes.len());
            for (s, r) in strokes.iter().zip(rstrokes) {
                assert_eq!(s.len(), r.len());
                for (a, b) in s.iter().zip(r) {
                    assert!(a.p.distance(b.p) < 1e-3, "{a:?} vs {b:?}");
                    assert!((a.width - b.width).abs() < 1e-3, "{a:?} vs {b:?}");
                }
            }
        }
    }

    #[test]
    fn document_is_well_formed_svg() {
        let svg = write_all(&sample());
        check_well_formed(&svg);
        check_with_python(&svg);
        assert!(svg.contains("xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(svg.contains("viewBox=\"0 0 1920 1080\""));
        assert!(svg.contains("inkscape:groupmode=\"layer\""));
        assert!(svg.contains("inkscape:label=\"a &lt;b&gt; &amp; &quot;c&quot; &apos;d&apos;\""));
    }

    #[test]
    fn names_become_unique_valid_ids() {
        let mut used = BTreeSet::new();
        let ids: Vec<String> = ["crease", "a <b>", "a_b_", "1st", "", "crease", "é"]
            .iter()
            .map(|n| unique_id(n, &mut used))
            .collect();
        let want = ["crease", "a__b_", "a_b_", "_1st", "_", "crease-2", "_-2"];
        assert_eq!(ids, want);
    }

    #[test]
    fn empty_frame_is_a_valid_empty_document() {
        let svg = write(64, 32, &[]);
        check_well_formed(&svg);
        check_with_python(&svg);
        assert_eq!(read(&svg), Ok(vec![]));
        let one = write(
            64,
            32,
            &[Group {
                name: "crease",
                strokes: &[],
            }],
        );
        check_well_formed(&one);
        assert_eq!(read(&one), Ok(vec![("crease".to_string(), vec![])]));
    }

    #[test]
    fn bad_numbers_are_never_written() {
        let stroke = vec![
            pt(1.0, 2.0, 1.0),
            pt(f32::NAN, 2.0, 1.0),
            pt(3.0, f32::INFINITY, 1.0),
            pt(4.0, 2.0, f32::NAN),
            pt(5.0, 2.0, 1.0),
        ];
        let strokes = [stroke, vec![pt(f32::NAN, 0.0, 1.0)]];
        let svg = write(
            10,
            10,
            &[Group {
                name: "x",
                strokes: &strokes,
            }],
        );
        assert!(
            !svg.to_lowercase().contains("nan") && !svg.contains("inf"),
            "{svg}"
        );
        let back = read(&svg).expect("reads");
        assert_eq!(back[0].1, vec![vec![pt(1.0, 2.0, 1.0), pt(5.0, 2.0, 1.0)]]);
    }

    #[test]
    fn single_point_is_a_circle_and_lines_are_outlines() {
        let strokes = [
            vec![pt(10.0, 10.0, 4.0)],
            vec![pt(0.0, 5.0, 2.0), pt(10.0, 5.0, 2.0)],
        ];
        let svg = write(
            20,
            20,
            &[Group {
                name: "x",
                strokes: &strokes,
            }],
        );
        assert!(
            svg.contains("d=\"M8.000,10.000 A2.000,2.000 0 1 0 12.000,10.000"),
            "{svg}"
        );
        // Left (up) forward, cap, right (down) back, cap.
        assert!(
            svg.contains("d=\"M0.000,4.000 L10.000,4.000 A1.000,1.000 0 0 1 10.000,6.000 L0.000,6.000 A1.000,1.000 0 0 1 0.000,4.000 Z\""),
            "{svg}"
        );
        assert!(svg.contains("fill=\"#000000\" stroke=\"none\""));
    }

    #[test]
    fn malformed_input_is_an_error_not_a_panic() {
        let bad = [
            "",
            "hello",
            "<svg",
            "<svg><g id=\"a\"><path data-points=\"1,2\" data-widths=\"1\"/></svg>",
            "<svg></g></svg>",
            "<svg><g id=\"a\" inkscape:label=\"a\"><g inkscape:label=\"b\"></g></g></svg>",
            "<svg><path data-points=\"1,2\" data-widths=\"1\"/></svg>",
            "<svg><g inkscape:label=\"a\"><path data-points=\"1,2 3,4\" data-widths=\"1\"/></g></svg>",
            "<svg><g inkscape:label=\"a\"><path data-points=\"1;2\" data-widths=\"1\"/></g></svg>",
            "<svg><g inkscape:label=\"a\"><path data-points=\"1,NaN\" data-widths=\"1\"/></g></svg>",
            "<svg><g inkscape:label=\"a\"><path data-points=\"1,2\" data-widths=\"inf\"/></g></svg>",
            "<svg><g inkscape:label=\"&bogus;\"></g></svg>",
            "<svg><g inkscape:label=\"&#xD800;\"></g></svg>",
            "<svg><g inkscape:label=\"a &amp\"></g></svg>",
            "<svg><g inkscape:label=a></g></svg>",
            "<svg><g inkscape:label=\"a></g></svg>",
            "<svg><!-- never closed",
        ];
        for doc in bad {
            assert!(read(doc).is_err(), "{doc:?} read as {:?}", read(doc));
        }
        // Every cut of a real document reads or fails, never panics.
        let svg = write_all(&sample());
        for cut in (0..svg.len()).filter(|&i| svg.is_char_boundary(i)) {
            let _ = read(&svg[..cut]);
        }
        let err = read("<svg></g></svg>").expect_err("unbalanced");
        assert!(err.to_string().contains("never opened"), "{err}");
    }

    #[test]
    fn budgets_refuse_before_reading() {
        let svg = write_all(&sample());
        assert_eq!(
            read_within(&svg, 100, MAX_POINTS),
            Err(SvgError::TooLarge(svg.len()))
        );
        assert_eq!(
            read_within(&svg, MAX_BYTES, 5),
            Err(SvgError::TooManyPoints)
        );
        assert!(read_within(&svg, MAX_BYTES, 6).is_ok());
    }
}
