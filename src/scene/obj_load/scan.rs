//! One pass over an OBJ's lines before `tobj` reads it: the counts the budget is checked
//! against (so a huge file is refused before anything is allocated for it), and the refusals
//! `tobj` would make late or not at all, each at its line: a face index past the vertices
//! defined above it (tobj finds it only when the object ends), a position, uv or normal that
//! is not a finite number (tobj reads `nan` as a number), a face of fewer than three corners.
//! It also notes the `mtllib` and `usemtl` lines, which messages about materials point at.

/// What the scan found.
#[derive(Debug, Default, PartialEq)]
pub struct Scan {
    pub positions: u64,
    pub triangles: u64,
    /// `mtllib NAME` lines: (line, name).
    pub mtllibs: Vec<(usize, String)>,
    /// `usemtl NAME` lines: (line, name).
    pub usemtls: Vec<(usize, String)>,
    /// Lines of `l` and `p` statements (lines and points are not surfaces).
    pub curves: Vec<usize>,
}

/// A refusal at a line of the file (1-based).
#[derive(Debug, PartialEq)]
pub struct Bad {
    pub line: usize,
    pub problem: String,
}

fn bad(line: usize, problem: impl Into<String>) -> Bad {
    Bad {
        line,
        problem: problem.into(),
    }
}

/// Counts of the elements defined so far, which face indices refer to.
#[derive(Default)]
struct Counts {
    v: u64,
    vt: u64,
    vn: u64,
}

/// Scans `text` line by line (`\n` ends a line; a trailing `\r` is ignored, as tobj does).
pub fn scan(text: &str) -> Result<Scan, Bad> {
    let mut s = Scan::default();
    let mut c = Counts::default();
    for (i, line) in text.split('\n').enumerate() {
        let n = i + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                numbers(n, "a vertex position (`v`)", words, 3)?;
                c.v += 1;
            }
            Some("vt") => {
                numbers(n, "a texture coordinate (`vt`)", words, 2)?;
                c.vt += 1;
            }
            Some("vn") => {
                numbers(n, "a normal (`vn`)", words, 3)?;
                c.vn += 1;
            }
            Some("f") => s.triangles += face(n, words, &c)?,
            Some("l" | "p") => s.curves.push(n),
            Some("mtllib") => s.mtllibs.push((n, rest(line))),
            Some("usemtl") => s.usemtls.push((n, rest(line))),
            _ => {}
        }
    }
    s.positions = c.v;
    Ok(s)
}

/// The text after the keyword (names may hold spaces).
fn rest(line: &str) -> String {
    line.trim()
        .split_once(char::is_whitespace)
        .map_or("", |(_, r)| r)
        .trim()
        .to_string()
}

/// The first `want` words are finite numbers; more (a `w`, a colour) are tobj's to read.
fn numbers<'a>(
    n: usize,
    what: &str,
    words: impl Iterator<Item = &'a str>,
    want: usize,
) -> Result<(), Bad> {
    let mut got = 0;
    for w in words.take(want) {
        match w.parse::<f32>() {
            Ok(x) if x.is_finite() => got += 1,
            Ok(_) => return Err(bad(n, format!("{what} is not a finite number: `{w}`"))),
            Err(_) => return Err(bad(n, format!("{what} has `{w}` where a number belongs"))),
        }
    }
    if got < want {
        return Err(bad(n, format!("{what} needs {want} numbers, found {got}")));
    }
    Ok(())
}

/// A face's triangles (a fan of `corners - 2`), every index checked against what is defined.
fn face<'a>(n: usize, words: impl Iterator<Item = &'a str>, c: &Counts) -> Result<u64, Bad> {
    let mut corners = 0u64;
    for w in words {
        let mut parts = w.split('/');
        let kinds = [
            (("vertex", "vertices"), c.v),
            (("texture coordinate", "texture coordinates"), c.vt),
            (("normal", "normals"), c.vn),
        ];
        for (k, (what, count)) in kinds.into_iter().enumerate() {
            match parts.next() {
                // `v//vn` leaves the uv empty; the vertex itself is never optional.
                Some("") | None if k > 0 => {}
                Some(p) => index(n, w, p, what, count)?,
                None => {}
            }
        }
        corners += 1;
    }
    if corners < 3 {
        return Err(bad(
            n,
            format!("a face needs at least 3 corners, this one has {corners}"),
        ));
    }
    Ok(corners - 2)
}

/// One index of a face corner: 1-based, or negative counting back from the last defined.
fn index(
    n: usize,
    corner: &str,
    p: &str,
    (what, whats): (&str, &str),
    count: u64,
) -> Result<(), Bad> {
    let Ok(i) = p.parse::<i64>() else {
        return Err(bad(
            n,
            format!("face corner `{corner}`: `{p}` is not a {what} index"),
        ));
    };
    if i != 0 && i.unsigned_abs() <= count {
        return Ok(());
    }
    let defined = match count {
        0 => format!("no {what} is defined above it"),
        1 => format!("only 1 {what} is defined above it"),
        n => format!("only {n} {whats} are defined above it"),
    };
    Err(bad(
        n,
        format!("face corner `{corner}`: {what} index {i} is out of range ({defined}; indices start at 1)"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_triangles_of_fans_and_notes_materials() {
        let s = scan(
            "mtllib a b.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nusemtl red\n\
             f 1/1 2/1 3/1 4/1\nf -1 -2 -3\nl 1 2\n",
        )
        .unwrap();
        assert_eq!(s.positions, 4);
        assert_eq!(s.triangles, 3);
        assert_eq!(s.mtllibs, vec![(1, "a b.mtl".to_string())]);
        assert_eq!(s.usemtls, vec![(7, "red".to_string())]);
        assert_eq!(s.curves, vec![10]);
    }

    #[test]
    fn refusals_name_their_line() {
        let v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        let cases = [
            (format!("{v3}f 1 2 4\n"), 4, "face corner `4`: vertex index 4 is out of range (only 3 vertices are defined above it; indices start at 1)"),
            (format!("{v3}f 1 2 -4\n"), 4, "face corner `-4`: vertex index -4 is out of range (only 3 vertices are defined above it; indices start at 1)"),
            (format!("{v3}f 1/1 2 3\n"), 4, "face corner `1/1`: texture coordinate index 1 is out of range (no texture coordinate is defined above it; indices start at 1)"),
            (format!("{v3}f 0 1 2\n"), 4, "face corner `0`: vertex index 0 is out of range (only 3 vertices are defined above it; indices start at 1)"),
            (format!("{v3}f 1 2\n"), 4, "a face needs at least 3 corners, this one has 2"),
            ("v 0 nan 0\n".into(), 1, "a vertex position (`v`) is not a finite number: `nan`"),
            ("v 0 0\n".into(), 1, "a vertex position (`v`) needs 3 numbers, found 2"),
            ("vn 0 x 1\n".into(), 1, "a normal (`vn`) has `x` where a number belongs"),
            ("vt 1e39 0\n".into(), 1, "a texture coordinate (`vt`) is not a finite number: `1e39`"),
        ];
        for (text, line, problem) in cases {
            assert_eq!(
                scan(&text),
                Err(Bad {
                    line,
                    problem: problem.to_string()
                }),
                "{text}"
            );
        }
    }
}
