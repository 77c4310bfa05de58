//! The gallery's static `index.html`: a card per entry with its swatch (or its error), doc
//! comment, parameters and defaults, and the command that renders it.

use std::fmt::Write;

use super::entry::Entry;
use super::find::Kind;

/// Text safe inside HTML elements and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

const STYLE: &str =
    "body{margin:24px;font:14px/1.45 system-ui,sans-serif;background:#1e1e22;color:#ddd}
h1{font-size:20px;margin:0 0 16px}
main{display:grid;grid-template-columns:repeat(auto-fill,minmax(300px,1fr));gap:16px}
article{background:#26262b;border:1px solid #333;border-radius:6px;padding:12px}
img{display:block;max-width:100%;border-radius:4px}
h2{font-size:15px;margin:10px 0 2px}
.kind{color:#8a8a93;font-size:12px}
p{margin:6px 0;color:#c8c8cf}
table{border-collapse:collapse;font-size:12px;margin:6px 0}
td{padding:1px 8px 1px 0;vertical-align:top}
td:first-child{color:#e6c07b}
code,pre{font:12px ui-monospace,monospace}
code{display:block;background:#1b1b1f;padding:6px;border-radius:4px;word-break:break-all}
pre{white-space:pre-wrap;color:#f2c4c4;background:#2a1517;padding:6px;border-radius:4px}";

/// The page; `image` gives an entry's swatch file (relative to the page) if it has one.
pub fn index(entries: &[Entry], image: impl Fn(&Entry) -> Option<String>) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>shadetree gallery</title>\n<style>\n{STYLE}\n</style>\n</head>\n<body>\n\
         <h1>shadetree gallery: {} swatches</h1>\n<main>\n",
        entries.len()
    );
    for e in entries {
        card(&mut s, e, image(e));
    }
    s.push_str("</main>\n</body>\n</html>\n");
    s
}

fn card(s: &mut String, e: &Entry, image: Option<String>) {
    let kind = match e.kind {
        Kind::Shader => "shader",
        Kind::Preset => "preset",
    };
    let _ = writeln!(
        s,
        "<article id=\"{}\">",
        escape(&e.path.display().to_string())
    );
    match (&image, &e.body) {
        (Some(src), _) => {
            let _ = writeln!(
                s,
                "<a href=\"{0}\"><img src=\"{0}\" alt=\"swatch of {1}\"></a>",
                escape(src),
                escape(&e.title)
            );
        }
        (None, Err(err)) => {
            let _ = writeln!(s, "<pre>{}</pre>", escape(err));
        }
        (None, Ok(_)) => {}
    }
    let _ = writeln!(
        s,
        "<h2>{}</h2>\n<div class=\"kind\">{kind} · {}</div>",
        escape(&e.title),
        escape(&e.path.display().to_string())
    );
    // Blank doc lines separate paragraphs.
    for para in e.doc.split(|l| l.is_empty()).filter(|p| !p.is_empty()) {
        let _ = writeln!(s, "<p>{}</p>", escape(&para.join(" ")));
    }
    if !e.params.is_empty() {
        s.push_str("<table>\n");
        for (name, ty, default, set) in &e.params {
            let value = match set {
                Some(v) => format!(
                    "{} <span class=\"kind\">(default {})</span>",
                    escape(v),
                    escape(default)
                ),
                None => escape(default),
            };
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td class=\"kind\">{}</td><td>{value}</td></tr>",
                escape(name),
                escape(ty)
            );
        }
        s.push_str("</table>\n");
    }
    let _ = writeln!(s, "<code>{}</code>\n</article>", escape(&e.command));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_is_escaped() {
        assert_eq!(
            escape("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
    }
}
