//! MEL statements to a [`Scene`]: `createNode`, `setAttr`, `connectAttr` and `select -ne`
//! build it; every other command (`requires`, `fileInfo`, `currentUnit`, `rename`,
//! `relationship`, ...) is skipped. Attribute paths are made canonical as they are read.

use super::attrs;
use super::lex::{Lexer, Tok, Token};
use super::scene::{Conn, Scene, Set, Val};
use super::{Error, Warning};

/// The largest multi-attribute index or size accepted (Maya's own indices are 32-bit signed).
/// Nothing is allocated in proportion to an index: entries are kept by key.
pub const MAX_INDEX: u64 = (1 << 31) - 1;

/// The most values one `setAttr` keeps. Shading attributes hold a few numbers each (a ramp
/// range of its 1,024 entries, four numbers each, stays far below); geometry data (a mesh's
/// vertices) can hold millions, which the importer never reads: past this count they are
/// dropped as they are read, on a node of a type it converts an error.
pub const MAX_VALUES: usize = 1 << 16;

/// The most values one range of mesh geometry keeps when a scene is imported: 4M vertices.
pub const MAX_GEOMETRY_VALUES: usize = 3 << 22;

/// The most words a `createNode` or `connectAttr` statement may have (they need a handful).
pub const MAX_WORDS: usize = 256;

/// The scene of a Maya ASCII text, read statement by statement from a [`Lexer`]: a statement
/// is never collected whole, so memory follows what is kept, not the statement's length.
pub fn scene(text: &str) -> Result<Scene, Error> {
    scene_of(text, false)
}

/// [`scene`], keeping the geometry of `mesh` nodes too when `geometry` is set (at most
/// [`MAX_GEOMETRY_VALUES`] values a range; more is an error there).
pub fn scene_of(text: &str, geometry: bool) -> Result<Scene, Error> {
    let mut s = Scene::default();
    s.keep_geometry = geometry;
    let mut current: Option<usize> = None;
    let mut lx = Lexer::new(text);
    while let Some(first) = lx.next_token()? {
        let mut st = Stmt {
            lx: &mut lx,
            first: (first.start, first.end),
            last_end: first.end,
        };
        match &first.tok {
            Tok::Semi => continue,
            Tok::Word("createNode") => {
                let words = st.collect("createNode")?;
                current = Some(create(&mut s, &first, &words)?);
            }
            Tok::Word("select") => {
                if let Some(t) = st.first_operand()? {
                    let name = node_name(t.text());
                    current = Some(s.default_node(&name, (t.start, t.end)));
                }
            }
            Tok::Word("setAttr") => {
                let Some(node) = current else {
                    return Err(Error::new(
                        first.start,
                        first.end,
                        "`setAttr` before any `createNode` or `select`",
                    ));
                };
                set_attr(&mut s, node, st)?;
            }
            Tok::Word("connectAttr") => {
                let words = st.collect("connectAttr")?;
                connect(&mut s, &first, &words)?;
            }
            _ => st.skip()?,
        }
    }
    Ok(s)
}

/// The rest of one statement, read from the lexer up to its `;`.
struct Stmt<'l, 'a> {
    lx: &'l mut Lexer<'a>,
    /// The statement's first token (what an error about the whole statement points at).
    first: (usize, usize),
    last_end: usize,
}

impl<'a> Stmt<'_, 'a> {
    /// The next token before the `;`, `None` at the `;`; the end of the text is an error.
    fn next(&mut self) -> Result<Option<Token<'a>>, Error> {
        match self.lx.next_token()? {
            Some(Token { tok: Tok::Semi, .. }) => Ok(None),
            Some(t) => {
                self.last_end = t.end;
                Ok(Some(t))
            }
            None => Err(Error::new(
                self.first.0,
                self.first.1,
                "this statement never ends with `;`",
            )
            .hint("the file may be truncated")),
        }
    }

    fn skip(&mut self) -> Result<(), Error> {
        while self.next()?.is_some() {}
        Ok(())
    }

    /// The statement's words after the command, at most [`MAX_WORDS`].
    fn collect(&mut self, command: &str) -> Result<Vec<Token<'a>>, Error> {
        let mut out = Vec::new();
        while let Some(t) = self.next()? {
            if out.len() == MAX_WORDS {
                return Err(Error::new(
                    self.first.0,
                    self.first.1,
                    format!("this `{command}` has more than {MAX_WORDS} words"),
                )
                .hint("it names a node and its flags; the file may be damaged"));
            }
            out.push(t);
        }
        Ok(out)
    }

    /// The first word that is not a flag (the rest of the statement skipped).
    fn first_operand(&mut self) -> Result<Option<Token<'a>>, Error> {
        let mut found = None;
        while let Some(t) = self.next()? {
            if found.is_none() && !is_flag(&t) {
                found = Some(t);
            }
        }
        Ok(found)
    }
}

/// `-n`, `-type`: a word starting with `-` and a letter. `-0.5` is a number, and so are
/// `-inf` and `-nan` (how a non-finite value is written).
fn is_flag(t: &Token) -> bool {
    matches!(&t.tok, Tok::Word(w) if w.starts_with('-')
        && w[1..].starts_with(|c: char| c.is_ascii_alphabetic())
        && w.parse::<f64>().is_err())
}

/// A node as named in a statement: the last part of a DAG path, without the root namespace.
fn node_name(s: &str) -> String {
    let leaf = s.rsplit('|').next().unwrap_or(s);
    leaf.trim_start_matches(':').to_string()
}

fn create(s: &mut Scene, first: &Token, words: &[Token]) -> Result<usize, Error> {
    let at = (first.start, first.end);
    let ty = words
        .first()
        .filter(|t| !is_flag(t))
        .ok_or_else(|| Error::new(at.0, at.1, "`createNode` without a node type"))?;
    let mut name = None;
    let mut parent = None;
    let mut i = 1;
    while i < words.len() {
        if is_flag(&words[i]) && matches!(words[i].text(), "-n" | "-name") {
            name = words.get(i + 1).map(Token::text);
            i += 1;
        } else if is_flag(&words[i]) && matches!(words[i].text(), "-p" | "-parent") {
            parent = words.get(i + 1).and_then(|p| s.find(&node_name(p.text())));
            i += 1;
        }
        i += 1;
    }
    let name = name
        .map(node_name)
        .unwrap_or_else(|| format!("{}1", ty.text()));
    let id = s.add(&name, ty.text(), (ty.start, ty.end));
    s.nodes[id].parent = parent;
    Ok(id)
}

/// A path's segments `name` or `name[i]` or `name[a:b]` (a range, only in `setAttr`).
struct Segment<'a> {
    name: &'a str,
    range: Option<(u64, u64)>,
}

fn segments(path: &str, at: (usize, usize)) -> Result<Vec<Segment<'_>>, Error> {
    let bad = |m: String| Error::new(at.0, at.1, m);
    path.split('.')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let Some(open) = p.find('[') else {
                return Ok(Segment {
                    name: p,
                    range: None,
                });
            };
            let inner = p[open + 1..]
                .strip_suffix(']')
                .ok_or_else(|| bad(format!("`{p}`: `[` without `]`")))?;
            let num = |x: &str| -> Result<u64, Error> {
                let n: u64 = x
                    .trim()
                    .parse()
                    .map_err(|_| bad(format!("`{p}`: `{x}` is not an index")))?;
                if n > MAX_INDEX {
                    return Err(bad(format!(
                        "`{p}`: index {n} is over the limit of {MAX_INDEX}"
                    )));
                }
                Ok(n)
            };
            let range = match inner.split_once(':') {
                Some((a, b)) => (num(a)?, num(b)?),
                None => (num(inner)?, num(inner)?),
            };
            if range.1 < range.0 {
                return Err(bad(format!("`{p}`: the range runs backwards")));
            }
            Ok(Segment {
                name: &p[..open],
                range: Some(range),
            })
        })
        .collect()
}

/// The canonical key of `segs` on a node of type `ty`, with `index` in place of a range.
fn key(ty: &str, segs: &[Segment], index: u64) -> String {
    let mut out = String::new();
    for (k, seg) in segs.iter().enumerate() {
        // An unindexed compound parent gives way to its child.
        if seg.range.is_none() && k + 1 < segs.len() {
            continue;
        }
        if !out.is_empty() {
            out.push('.');
        }
        out.push_str(&attrs::long_name(ty, seg.name));
        if let Some((a, b)) = seg.range {
            let i = if a == b { a } else { index };
            out.push_str(&format!("[{i}]"));
        }
    }
    out
}

/// Flags of `setAttr` that take a value (skipped with it).
fn takes_value(flag: &str) -> bool {
    matches!(
        flag,
        "-s" | "-size"
            | "-type"
            | "-k"
            | "-keyable"
            | "-l"
            | "-lock"
            | "-cb"
            | "-channelBox"
            | "-ch"
            | "-ca"
            | "-caching"
    )
}

/// Values read as they come: at most [`MAX_VALUES`] kept, and the first value that is not a
/// finite 32-bit number remembered for a warning.
#[derive(Default)]
struct Values {
    vals: Vec<Val>,
    seen: usize,
    /// How many values were not finite, and the first of them as written.
    not_finite: Option<(String, usize)>,
}

impl Values {
    /// Adds `t`'s value; `Err(())` when it is one past `cap` (the caller decides).
    fn push(&mut self, t: &Token, cap: usize) -> Result<(), ()> {
        self.seen += 1;
        if self.seen > cap {
            return Err(());
        }
        let v = value(t);
        let v = match v {
            Val::Num(x) if !x.is_finite() || x.abs() > f64::from(f32::MAX) => {
                match &mut self.not_finite {
                    Some((_, n)) => *n += 1,
                    None => self.not_finite = Some((t.text().to_string(), 1)),
                }
                Val::Num(0.0)
            }
            v => v,
        };
        self.vals.push(v);
        Ok(())
    }
}

fn set_attr(s: &mut Scene, node: usize, mut st: Stmt) -> Result<(), Error> {
    let ty = s.nodes[node].ty.clone();
    let shading = attrs::tables(&ty).is_some();
    let geometry = s.keep_geometry && ty == "mesh";
    let cap = if geometry {
        MAX_GEOMETRY_VALUES
    } else {
        MAX_VALUES
    };
    let mut path: Option<(String, (usize, usize))> = None;
    let mut values = Values::default();
    // Geometry data past the cap: read on to the `;`, nothing kept.
    let mut dropped = false;
    let mut after_flag: Option<Token> = None;
    while let Some(t) = st.next()? {
        if let Some(flag) = after_flag.take() {
            if matches!(flag.text(), "-s" | "-size") {
                if let Ok(n) = t.text().parse::<u64>() {
                    if n > MAX_INDEX {
                        return Err(Error::new(
                            flag.start,
                            t.end,
                            format!("size {n} is over the limit of {MAX_INDEX}"),
                        ));
                    }
                }
            }
            continue;
        }
        if is_flag(&t) {
            if takes_value(t.text()) {
                after_flag = Some(t);
            }
            continue;
        }
        match (&t.tok, &path) {
            (Tok::Str(p), None) => path = Some((p.to_string(), (t.start, t.end))),
            _ if dropped => {}
            _ => {
                if values.push(&t, cap).is_err() {
                    if shading || geometry {
                        return Err(Error::new(
                            st.first.0,
                            st.first.1,
                            format!("this `setAttr` on a {ty} node has more than {cap} values"),
                        )
                        .hint("a shading attribute holds a few numbers; the file may be damaged"));
                    }
                    dropped = true;
                    values.vals = Vec::new();
                }
            }
        }
    }
    let Some((path, at)) = path else {
        return Err(Error::new(
            st.first.0,
            st.first.1,
            "`setAttr` without an attribute",
        ));
    };
    if dropped {
        return Ok(());
    }
    let segs = segments(&path, at)?;
    let span = (st.first.0, st.last_end);
    let range = segs.iter().find_map(|g| g.range.filter(|r| r.0 != r.1));
    if let Some((written, n)) = &values.not_finite {
        let attr = key(&ty, &segs, range.map_or(0, |r| r.0));
        let more = match n - 1 {
            0 => String::new(),
            1 => " (and 1 more value)".to_string(),
            m => format!(" (and {m} more values)"),
        };
        s.warnings.push(Warning {
            at: span,
            message: format!(
                "`{}.{attr}`: `{written}`{more} is not a finite number; 0 is used in its place",
                s.nodes[node].name
            ),
        });
    }
    let mut vals = values.vals;
    // Mesh geometry keeps its range whole, one element (`.fc[0]`) included.
    if let Some((a, b)) = segs.iter().rev().find_map(|g| g.range).filter(|_| geometry) {
        keep_geometry(s, node, &segs, (a, b - a + 1), vals, span);
        return Ok(());
    }
    let Some((a, b)) = range else {
        // Kept for the whole import, one per attribute set: no spare capacity.
        vals.shrink_to_fit();
        let mut k = key(&ty, &segs, 0);
        k.shrink_to_fit();
        s.nodes[node].attrs.insert(k, Set { vals, at: span });
        return Ok(());
    };
    let count = b - a + 1;
    // A range on a node the importer does not convert is geometry data (a mesh's vertices,
    // `-type "polyFaces"`), never read: kept, it would cost an entry per element.
    if vals.is_empty() || !shading {
        return Ok(());
    }
    if !(vals.len() as u64).is_multiple_of(count) {
        return Err(Error::new(
            at.0,
            at.1,
            format!("{} values for the {count} elements of `{path}`", vals.len()),
        )
        .hint("each element of a range takes the same number of values"));
    }
    let per = vals.len() / count as usize;
    for (k, chunk) in vals.chunks(per).enumerate() {
        let set = Set {
            vals: chunk.to_vec(),
            at: span,
        };
        s.nodes[node]
            .attrs
            .insert(key(&ty, &segs, a + k as u64), set);
    }
    Ok(())
}

/// A mesh range kept whole (one entry, not one per element): the vertices, edges, faces,
/// tweaks and the first uv set's coordinates; the other uv sets and per-vertex data are not.
fn keep_geometry(
    s: &mut Scene,
    node: usize,
    segs: &[Segment],
    (start, count): (u64, u64),
    mut vals: Vec<Val>,
    at: (usize, usize),
) {
    let names: Vec<&str> = segs.iter().map(|g| g.name).collect();
    let attr = match names.as_slice() {
        [a @ ("vt" | "vrts" | "ed" | "edge" | "fc" | "face" | "pt" | "pnts")] => *a,
        ["uvst" | "uvSet", b @ ("uvsp" | "uvSetPoints")] if segs[0].range == Some((0, 0)) => *b,
        _ => return,
    };
    let attr = match attr {
        "vrts" => "vt",
        "edge" => "ed",
        "face" => "fc",
        "pnts" => "pt",
        "uvSetPoints" => "uvsp",
        a => a,
    };
    vals.shrink_to_fit();
    s.geometry.push(super::scene::Geometry {
        node,
        attr: attr.to_string(),
        start,
        count,
        vals,
        at,
    });
}

fn value(t: &Token) -> Val {
    match &t.tok {
        Tok::Str(x) => Val::Str(x.to_string()),
        Tok::Word(w) => match *w {
            "yes" | "on" | "true" => Val::Num(1.0),
            "no" | "off" | "false" => Val::Num(0.0),
            _ => w
                .parse()
                .map(Val::Num)
                .unwrap_or_else(|_| Val::Str(w.to_string())),
        },
        Tok::Semi => Val::Str(String::new()),
    }
}

fn connect(s: &mut Scene, first: &Token, words: &[Token]) -> Result<(), Error> {
    let plugs: Vec<&Token> = words.iter().filter(|t| !is_flag(t)).collect();
    let [src, dst] = plugs[..] else {
        return Err(Error::new(
            first.start,
            first.end,
            "`connectAttr` needs a source and a destination",
        ));
    };
    let plug = |s: &mut Scene, t: &Token| -> Result<(usize, String), Error> {
        let full = t.text();
        let Some((node, path)) = full.split_once('.') else {
            return Err(Error::new(
                t.start,
                t.end,
                format!("`{full}` is not node.attribute"),
            ));
        };
        let name = node_name(node);
        let id = match s.find(&name) {
            Some(id) => id,
            // Maya's default nodes (`:renderPartition`) exist without a createNode.
            None if node.starts_with(':') => s.default_node(&name, (t.start, t.end)),
            None => {
                return Err(Error::new(
                    t.start,
                    t.end,
                    format!("`connectAttr` names `{name}`, a node never created"),
                )
                .hint("create it with `createNode` earlier in the file"))
            }
        };
        let segs = segments(path, (t.start, t.end))?;
        if segs.iter().any(|g| g.range.is_some_and(|r| r.0 != r.1)) {
            return Err(Error::new(
                t.start,
                t.end,
                format!("`{full}`: a range cannot be connected"),
            ));
        }
        Ok((id, key(&s.nodes[id].ty, &segs, 0)))
    };
    let (src_node, src_attr) = plug(s, src)?;
    let (dst_node, dst_attr) = plug(s, dst)?;
    s.connect(Conn {
        src: src_node,
        src_attr,
        dst: dst_node,
        dst_attr,
        at: (first.start, dst.end),
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Scene, Error> {
        scene(text)
    }

    #[test]
    fn set_attr_ranges_and_connections() {
        let s = read(
            "createNode ramp -n \"r1\";\n setAttr -s 2 \".cel\";\n\
             setAttr \".cel[0:1].ep\" 0.25 0.75;\n setAttr \".cel[1].ec\" -type \"float3\" 1 0 0.5;\n\
             createNode samplerInfo -n \"s\";\n connectAttr \"s.fr\" \"r1.uv.v\";",
        )
        .unwrap();
        let r = &s.nodes[0];
        assert_eq!(r.attrs["colorEntryList[1].position"].nums(), vec![0.75]);
        assert_eq!(
            r.attrs["colorEntryList[1].color"].nums(),
            vec![1.0, 0.0, 0.5]
        );
        assert_eq!(
            s.input(0, "vCoord").map(|c| c.src_attr.as_str()),
            Some("facingRatio")
        );
        assert_eq!(s.indices(0, "colorEntryList"), vec![0, 1]);
    }

    #[test]
    fn bad_statements_are_errors() {
        assert!(read("createNode ramp -n \"r\"")
            .unwrap_err()
            .message
            .contains("never ends"));
        let e = read("createNode ramp -n \"r\";\nconnectAttr \"x.oc\" \"r.uv\";").unwrap_err();
        assert_eq!(e.message, "`connectAttr` names `x`, a node never created");
        let e = read("createNode ramp -n \"r\";\nsetAttr \".cel[2147483648].ep\" 0;").unwrap_err();
        assert!(e.message.contains("over the limit"), "{}", e.message);
        assert!(read("createNode ramp;\nsetAttr \".cel[0:2].ep\" 0 1;").is_err());
    }
}
