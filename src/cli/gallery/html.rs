//! The gallery's static `index.html`: a dense grid of cards, one per entry, each its swatch
//! (or its error), title, colour chips of its colour parameters and buttons that copy the
//! command rendering it and the one previewing it live; its doc comment (maths laid out),
//! parameters and commands fold out. A search box and tag and node filters narrow the grid.

use std::collections::BTreeSet;
use std::fmt::Write;

use super::doc::escape;
use super::entry::Entry;
use super::find::Kind;

const STYLE: &str = "body{margin:0;font:13px/1.4 system-ui,sans-serif;background:#1e1e22;color:#ddd}
header{position:sticky;top:0;z-index:1;display:flex;flex-wrap:wrap;gap:8px;align-items:center;
padding:10px 16px;background:#19191c;border-bottom:1px solid #333}
h1{font-size:16px;margin:0 12px 0 0}
input,select,button{font:inherit;background:#26262b;color:#ddd;border:1px solid #444;border-radius:4px;padding:4px 6px}
#search{width:240px}
#count{color:#8a8a93}
main{display:grid;grid-template-columns:repeat(auto-fill,minmax(150px,1fr));gap:8px;padding:12px 16px}
article{background:#26262b;border:1px solid #333;border-radius:5px;padding:6px;min-width:0}
article[hidden]{display:none}
img{display:block;width:100%;aspect-ratio:1;object-fit:cover;border-radius:3px}
h2{font-size:13px;margin:4px 0 0;overflow:hidden;text-overflow:ellipsis;white-space:nowrap}
.kind{color:#8a8a93;font-size:11px;overflow:hidden;text-overflow:ellipsis;white-space:nowrap}
.chips{display:flex;flex-wrap:wrap;gap:3px;margin:4px 0}
.chip{display:inline-block;width:12px;height:12px;border-radius:2px;border:1px solid #0006;vertical-align:-2px}
.actions{display:flex;gap:4px;margin-top:4px}
.actions button{flex:1;font-size:11px;padding:2px 4px;cursor:pointer}
details{margin-top:4px}
summary{cursor:pointer;color:#aab;font-size:12px}
article:has(details[open]){grid-column:span 2}
p{margin:6px 0;color:#c8c8cf}
table{border-collapse:collapse;font-size:11px;margin:6px 0}
td{padding:1px 6px 1px 0;vertical-align:top}
td:first-child{color:#e6c07b}
code,pre{font:11px ui-monospace,monospace}
p code{background:#1b1b1f;padding:0 3px;border-radius:3px}
pre.math{background:#1b1b1f;padding:6px;border-radius:4px;white-space:pre;overflow-x:auto;color:#d7d7e0}
code.cmd{display:block;background:#1b1b1f;padding:4px;border-radius:4px;word-break:break-all}
pre.error{white-space:pre-wrap;color:#f2c4c4;background:#2a1517;padding:6px;border-radius:4px;max-height:10em;overflow:auto}";

/// Filters the grid as the search text, the tag and the node change; copies a command on
/// click (the clipboard API, else — refused, or waiting on a permission that never comes, as
/// on a page opened from a file — a selected text area).
const SCRIPT: &str = "const cards=[...document.querySelectorAll('main article')];
const q=document.getElementById('search'),tag=document.getElementById('tag'),node=document.getElementById('node');
const count=document.getElementById('count');
function filter(){const words=q.value.toLowerCase().split(/\\s+/).filter(w=>w);let shown=0;
for(const c of cards){const hay=(c.dataset.name+' '+c.dataset.tags+' '+c.dataset.nodes).toLowerCase();
const ok=words.every(w=>hay.includes(w))&&(!tag.value||c.dataset.tags.split(' ').includes(tag.value))
&&(!node.value||c.dataset.nodes.split(' ').includes(node.value));c.hidden=!ok;if(ok)shown++;}
count.textContent=shown+' of '+cards.length;}
for(const el of [q,tag,node])el.addEventListener('input',filter);
document.addEventListener('click',async e=>{const b=e.target.closest('button[data-copy]');if(!b)return;
const text=b.dataset.copy;const late=new Promise((_,no)=>setTimeout(no,400));
try{await Promise.race([navigator.clipboard.writeText(text),late]);}catch(_){const t=document.createElement('textarea');
t.value=text;document.body.appendChild(t);t.select();document.execCommand('copy');t.remove();}
const was=b.textContent;b.textContent='copied';setTimeout(()=>b.textContent=was,1200);});
filter();";

/// The page; `image` gives an entry's swatch file (relative to the page) if it has one.
pub fn index(entries: &[Entry], image: impl Fn(&Entry) -> Option<String>) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>shadetree gallery</title>\n<style>\n{STYLE}\n</style>\n</head>\n<body>\n\
         <header>\n<h1>shadetree gallery: {} swatches</h1>\n\
         <input id=\"search\" type=\"search\" placeholder=\"search name, tag or node\" autofocus>\n",
        entries.len()
    );
    let tags: BTreeSet<&str> = entries
        .iter()
        .flat_map(|e| e.tags.iter().map(String::as_str))
        .collect();
    let nodes: BTreeSet<&str> = entries
        .iter()
        .flat_map(|e| e.nodes.iter().map(String::as_str))
        .collect();
    select(&mut s, "tag", "every tag", &tags);
    select(&mut s, "node", "every node", &nodes);
    let _ = write!(
        s,
        "<span id=\"count\">{0} of {0}</span>\n</header>\n<main>\n",
        entries.len()
    );
    for e in entries {
        card(&mut s, e, image(e));
    }
    let _ = write!(
        s,
        "</main>\n<script>\n{SCRIPT}\n</script>\n</body>\n</html>\n"
    );
    s
}

fn select(s: &mut String, id: &str, all: &str, items: &BTreeSet<&str>) {
    let _ = writeln!(s, "<select id=\"{id}\"><option value=\"\">{all}</option>");
    for i in items {
        let _ = writeln!(s, "<option>{}</option>", escape(i));
    }
    s.push_str("</select>\n");
}

/// A colour chip for a `#rrggbb` value.
fn chip(value: &str) -> String {
    let hex = value.len() == 7
        && value.starts_with('#')
        && value[1..].bytes().all(|b| b.is_ascii_hexdigit());
    if hex {
        format!(
            "<span class=\"chip\" style=\"background:{0}\" title=\"{0}\"></span> ",
            escape(value)
        )
    } else {
        String::new()
    }
}

fn card(s: &mut String, e: &Entry, image: Option<String>) {
    let kind = match e.kind {
        Kind::Shader => "shader",
        Kind::Preset => "preset",
    };
    let _ = writeln!(
        s,
        "<article id=\"{}\" data-name=\"{}\" data-tags=\"{}\" data-nodes=\"{}\">",
        escape(&format!("{}#{}", e.path.display(), e.title)),
        escape(&e.title),
        escape(&e.tags.join(" ")),
        escape(&e.nodes.join(" "))
    );
    match (&image, &e.body) {
        (Some(src), _) => {
            let _ = writeln!(
                s,
                "<img src=\"{0}\" alt=\"swatch of {1}\" loading=\"lazy\">",
                escape(src),
                escape(&e.title)
            );
        }
        (None, Err(err)) => {
            let _ = writeln!(s, "<pre class=\"error\">{}</pre>", escape(err));
        }
        (None, Ok(_)) => {}
    }
    let _ = writeln!(
        s,
        "<h2 title=\"{0}\">{0}</h2>\n<div class=\"kind\">{kind} · {1}</div>",
        escape(&e.title),
        escape(&e.path.display().to_string())
    );
    let chips: String = e
        .params
        .iter()
        .filter(|p| p.1 == "color")
        .map(|p| chip(p.3.as_deref().unwrap_or(&p.2)))
        .collect();
    if !chips.is_empty() {
        let _ = writeln!(s, "<div class=\"chips\">{chips}</div>");
    }
    let _ = writeln!(
        s,
        "<div class=\"actions\"><button data-copy=\"{}\">copy command</button>\
         <button data-copy=\"{}\">copy preview</button></div>",
        escape(&e.command),
        escape(&e.preview)
    );
    s.push_str("<details><summary>docs and parameters</summary>\n");
    s.push_str(&super::doc::html(&e.doc));
    params(s, e);
    let _ = writeln!(
        s,
        "<code class=\"cmd\">{}</code>\n<code class=\"cmd\">{}</code>\n</details>\n</article>",
        escape(&e.command),
        escape(&e.preview)
    );
}

fn params(s: &mut String, e: &Entry) {
    if e.params.is_empty() {
        return;
    }
    s.push_str("<table>\n");
    for (name, ty, default, set) in &e.params {
        let value = match set {
            Some(v) => format!(
                "{}{} <span class=\"kind\">(default {})</span>",
                chip_if(ty, v),
                escape(v),
                escape(default)
            ),
            None => format!("{}{}", chip_if(ty, default), escape(default)),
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

fn chip_if(ty: &str, value: &str) -> String {
    if ty == "color" {
        chip(value)
    } else {
        String::new()
    }
}
