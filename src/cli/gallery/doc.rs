//! Text as HTML (`escape`), and a doc comment as HTML with its maths laid out: paragraphs split at blank lines, lines
//! indented past the paragraph's (a table of terms, a formula on its own) kept as they are
//! in a `<pre>`, `code` spans in `<code>`, and outside code the subscripts and superscripts
//! of names (`B_i`, `Y_{k-1}`, `x^2`) set as `<sub>` and `<sup>`.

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

/// The HTML of `lines` (each without its `///`, leading spaces kept).
pub fn html(lines: &[String]) -> String {
    let mut out = String::new();
    let mut para: Vec<&str> = Vec::new();
    let mut pre: Vec<&str> = Vec::new();
    for l in lines.iter().map(|l| l.strip_prefix(' ').unwrap_or(l)) {
        if l.trim().is_empty() {
            flush(&mut out, &mut para, &mut pre);
        } else if l.starts_with("  ") && !para.is_empty() || (!pre.is_empty() && l.starts_with(' '))
        {
            if !para.is_empty() {
                paragraph(&mut out, &para);
                para.clear();
            }
            pre.push(l);
        } else {
            if !pre.is_empty() {
                block(&mut out, &pre);
                pre.clear();
            }
            para.push(l.trim());
        }
    }
    flush(&mut out, &mut para, &mut pre);
    out
}

fn flush(out: &mut String, para: &mut Vec<&str>, pre: &mut Vec<&str>) {
    if !para.is_empty() {
        paragraph(out, para);
        para.clear();
    }
    if !pre.is_empty() {
        block(out, pre);
        pre.clear();
    }
}

fn paragraph(out: &mut String, lines: &[&str]) {
    out.push_str("<p>");
    out.push_str(&inline(&lines.join(" ")));
    out.push_str("</p>\n");
}

/// Indented lines, their common indent removed.
fn block(out: &mut String, lines: &[&str]) {
    let indent = lines
        .iter()
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    out.push_str("<pre class=\"math\">");
    let body: Vec<String> = lines.iter().map(|l| inline(&l[indent..])).collect();
    out.push_str(&body.join("\n"));
    out.push_str("</pre>\n");
}

/// `code` spans and sub/superscripts of one line of text.
fn inline(text: &str) -> String {
    let mut out = String::new();
    for (k, part) in text.split('`').enumerate() {
        if k % 2 == 1 {
            out.push_str("<code>");
            out.push_str(&escape(part));
            out.push_str("</code>");
        } else {
            out.push_str(&scripts(part));
        }
    }
    out
}

/// `a_b`, `a_{b c}`, `a^b`, `a^{b}` after a letter or digit or `)` set as sub/superscripts;
/// everything else escaped as it is.
fn scripts(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let after_name = i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == ')');
        if (c == '_' || c == '^') && after_name && i + 1 < chars.len() {
            let tag = if c == '_' { "sub" } else { "sup" };
            let (body, next) = if chars[i + 1] == '{' {
                match chars[i + 2..].iter().position(|&x| x == '}') {
                    Some(n) => (
                        chars[i + 2..i + 2 + n].iter().collect::<String>(),
                        i + 3 + n,
                    ),
                    None => (String::new(), i),
                }
            } else {
                let n = chars[i + 1..]
                    .iter()
                    .take_while(|x| x.is_alphanumeric())
                    .count();
                (chars[i + 1..i + 1 + n].iter().collect(), i + 1 + n)
            };
            // A snake_case name (`line_width`) is a name, not a subscript.
            let word = body.chars().count() > 1 && body.chars().all(char::is_alphabetic);
            if !body.is_empty() && next > i && !(c == '_' && word) {
                out.push_str(&format!("<{tag}>{}</{tag}>", escape(&body)));
                i = next;
                continue;
            }
        }
        out.push_str(&escape(&c.to_string()));
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(s: &str) -> Vec<String> {
        s.lines().map(String::from).collect()
    }

    #[test]
    fn markup_is_escaped() {
        assert_eq!(
            escape("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
    }

    #[test]
    fn paragraphs_tables_code_and_scripts() {
        let got = html(&lines(
            " C = sum_i B_i(t) T_i over `tones`,\n blended (Y_k = Y_{k-1} (1 - s_k)):\n   diffuse    the tone\n   shadow     in shadow\n\n x^2 and line_width <b>",
        ));
        assert_eq!(
            got,
            "<p>C = sum<sub>i</sub> B<sub>i</sub>(t) T<sub>i</sub> over <code>tones</code>, blended \
             (Y<sub>k</sub> = Y<sub>k-1</sub> (1 - s<sub>k</sub>)):</p>\n\
             <pre class=\"math\">diffuse    the tone\nshadow     in shadow</pre>\n\
             <p>x<sup>2</sup> and line_width &lt;b&gt;</p>\n"
        );
    }
}
