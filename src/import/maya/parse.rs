//! MEL statements to a [`Scene`]: `createNode`, `setAttr`, `connectAttr` and `select -ne`
//! build it; every other command (`requires`, `fileInfo`, `currentUnit`, `rename`,
//! `relationship`, ...) is skipped. Attribute paths are made canonical as they are read.

use super::attrs;
use super::lex::{Tok, Token};
use super::scene::{Conn, Scene, Set, Val};
use super::Error;

/// The largest multi-attribute index or size accepted (Maya's own indices are 32-bit signed).
/// Nothing is allocated in proportion to an index: entries are kept by key.
pub const MAX_INDEX: u64 = (1 << 31) - 1;

pub fn scene(tokens: &[Token]) -> Result<Scene, Error> {
    let mut s = Scene::default();
    let mut current: Option<usize> = None;
    let mut rest = tokens;
    while !rest.is_empty() {
        let Some(end) = rest.iter().position(|t| t.tok == Tok::Semi) else {
            return Err(Error::new(
                rest[0].start,
                rest[0].end,
                "this statement never ends with `;`",
            )
            .hint("the file may be truncated"));
        };
        let stmt = &rest[..end];
        rest = &rest[end + 1..];
        let Some(first) = stmt.first() else { continue };
        match &first.tok {
            Tok::Word(w) if w == "createNode" => current = Some(create(&mut s, stmt)?),
            Tok::Word(w) if w == "select" => {
                if let Some(t) = stmt.iter().skip(1).find(|t| !is_flag(t)) {
                    let name = node_name(text(t));
                    current = Some(s.default_node(&name, (t.start, t.end)));
                }
            }
            Tok::Word(w) if w == "setAttr" => {
                let Some(node) = current else {
                    return Err(Error::new(
                        first.start,
                        first.end,
                        "`setAttr` before any `createNode` or `select`",
                    ));
                };
                set_attr(&mut s, node, stmt)?;
            }
            Tok::Word(w) if w == "connectAttr" => connect(&mut s, stmt)?,
            _ => {}
        }
    }
    Ok(s)
}

fn text(t: &Token) -> &str {
    match &t.tok {
        Tok::Word(w) | Tok::Str(w) => w,
        Tok::Semi => ";",
    }
}

/// `-n`, `-type`: a word starting with `-` and a letter (`-0.5` is a number).
fn is_flag(t: &Token) -> bool {
    matches!(&t.tok, Tok::Word(w) if w.starts_with('-') && w[1..].starts_with(|c: char| c.is_ascii_alphabetic()))
}

/// A node as named in a statement: the last part of a DAG path, without the root namespace.
fn node_name(s: &str) -> String {
    let leaf = s.rsplit('|').next().unwrap_or(s);
    leaf.trim_start_matches(':').to_string()
}

fn create(s: &mut Scene, stmt: &[Token]) -> Result<usize, Error> {
    let at = (stmt[0].start, stmt[0].end);
    let ty = stmt
        .get(1)
        .filter(|t| !is_flag(t))
        .ok_or_else(|| Error::new(at.0, at.1, "`createNode` without a node type"))?;
    let mut name = None;
    let mut i = 2;
    while i < stmt.len() {
        if is_flag(&stmt[i]) && matches!(text(&stmt[i]), "-n" | "-name") {
            name = stmt.get(i + 1).map(text);
            i += 1;
        } else if is_flag(&stmt[i]) && matches!(text(&stmt[i]), "-p" | "-parent") {
            i += 1;
        }
        i += 1;
    }
    let name = name
        .map(node_name)
        .unwrap_or_else(|| format!("{}1", text(ty)));
    Ok(s.add(&name, text(ty), (ty.start, ty.end)))
}

/// A path's segments `name` or `name[i]` or `name[a:b]` (a range, only in `setAttr`).
struct Segment<'a> {
    name: &'a str,
    range: Option<(u64, u64)>,
}

fn segments<'a>(path: &'a str, t: &Token) -> Result<Vec<Segment<'a>>, Error> {
    let bad = |m: String| Error::new(t.start, t.end, m);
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

fn set_attr(s: &mut Scene, node: usize, stmt: &[Token]) -> Result<(), Error> {
    let mut path = None;
    let mut vals = Vec::new();
    let mut i = 1;
    while i < stmt.len() {
        let t = &stmt[i];
        if is_flag(t) {
            let flag = text(t);
            let with_value = matches!(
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
            );
            if matches!(flag, "-s" | "-size") {
                if let Some(n) = stmt.get(i + 1).and_then(|v| text(v).parse::<u64>().ok()) {
                    if n > MAX_INDEX {
                        return Err(Error::new(
                            t.start,
                            stmt[i + 1].end,
                            format!("size {n} is over the limit of {MAX_INDEX}"),
                        ));
                    }
                }
            }
            i += 1 + usize::from(with_value);
            continue;
        }
        match (&t.tok, path) {
            (Tok::Str(p), None) => path = Some((p.as_str(), t)),
            _ => vals.push(value(t)),
        }
        i += 1;
    }
    let Some((path, at)) = path else {
        return Err(Error::new(
            stmt[0].start,
            stmt[0].end,
            "`setAttr` without an attribute",
        ));
    };
    let segs = segments(path, at)?;
    let ty = s.nodes[node].ty.clone();
    let span = (stmt[0].start, stmt.last().map_or(stmt[0].end, |t| t.end));
    let range = segs.iter().find_map(|g| g.range.filter(|r| r.0 != r.1));
    let Some((a, b)) = range else {
        s.nodes[node]
            .attrs
            .insert(key(&ty, &segs, 0), Set { vals, at: span });
        return Ok(());
    };
    let count = b - a + 1;
    if vals.is_empty() {
        return Ok(());
    }
    // Geometry data (`-type "polyFaces"`) has its own layout; only shading attributes matter.
    if vals.len() as u64 % count != 0 && attrs::tables(&ty).is_none() {
        return Ok(());
    }
    if vals.len() as u64 % count != 0 {
        return Err(Error::new(
            at.start,
            at.end,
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

fn value(t: &Token) -> Val {
    match &t.tok {
        Tok::Str(x) => Val::Str(x.clone()),
        Tok::Word(w) => match w.as_str() {
            "yes" | "on" | "true" => Val::Num(1.0),
            "no" | "off" | "false" => Val::Num(0.0),
            _ => w
                .parse()
                .map(Val::Num)
                .unwrap_or_else(|_| Val::Str(w.clone())),
        },
        Tok::Semi => Val::Str(String::new()),
    }
}

fn connect(s: &mut Scene, stmt: &[Token]) -> Result<(), Error> {
    let plugs: Vec<&Token> = stmt.iter().skip(1).filter(|t| !is_flag(t)).collect();
    let [src, dst] = plugs[..] else {
        return Err(Error::new(
            stmt[0].start,
            stmt[0].end,
            "`connectAttr` needs a source and a destination",
        ));
    };
    let plug = |s: &mut Scene, t: &Token| -> Result<(usize, String), Error> {
        let full = text(t);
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
        let segs = segments(path, t)?;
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
        at: (stmt[0].start, dst.end),
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::lex::tokens;
    use super::*;

    fn read(text: &str) -> Result<Scene, Error> {
        scene(&tokens(text)?)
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
