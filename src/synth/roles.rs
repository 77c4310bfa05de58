//! Colour roles from a painting (seed 002's "analysis of given paintings", which the paper names
//! its bottleneck): every colour parameter a graph declares a role for gets its colour from the
//! painting, not only the four of a `--map`.
//!
//! A graph declares its roles in its doc comment, one line:
//!
//! ```text
//! /// palette: diffuse color10 color11 color12 color13, highlight color21, shadow shadowColor1
//! ///   shadowColor2, border borderColor, edge colorEdge
//! ```
//!
//! (the line may continue on the next doc lines until a blank one). Each comma-separated group
//! is a role word and the parameters it fills, in order. Roles: `diffuse` (dark to lit),
//! `shadow` (turned away from the light, then facing it), `highlight`, `border`, `edge`, and
//! for the time-lapse's constants `sun`, `shade` (the lit and dark ends of the dominant hue) and
//! `sunset-sun`, `sunset-shade` (those two under the sunset light of [`super::sunset`]).
//!
//! The analysis, in Oklab:
//! 1. Clusters: k-means (12) over the painting's colours, then centres closer than
//!    [`MERGE`] merged (so a flat colour split by k-means is one colour again).
//! 2. Background: `auto` is, of the clusters holding a quarter of the pixels on the image
//!    border and a quarter more than their share of the picture, or a twentieth and four
//!    times their share, the one most over-represented on the border (none when no cluster qualifies); its pixels are
//!    dropped and step 1 runs again on the rest. A given colour drops the pixels within [`MERGE`] of it; `none` drops nothing.
//! 3. The dominant hue: the hue with the most chromatic weight within 30 degrees. Clusters more
//!    than [`RELATED`] degrees from it are an unrelated hue and fill no role (greys, with no hue
//!    to clash, are related to every hue).
//! 4. By lightness among the related clusters: the lightest is the highlight, the darkest the
//!    border, the next darkest the shadows (darker first); of the rest, the edge is the one
//!    whose hue departs most from the dominant one (a rim of a neighbouring hue), and the
//!    others are the diffuse colours, merged (nearest neighbours in lightness first) or
//!    interpolated to as many as asked, dark to lit. A role with no colour left shares its
//!    neighbour's (said in the report).

use super::palette::{kmeans, nearest_centre, oklab, srgb_from_oklab, Region};
use super::sunset::Shift;
use glam::Vec3;
use image::RgbaImage;

/// Cluster centres closer than this (Oklab distance) are one colour; about twice the just
/// noticeable difference.
pub const MERGE: f32 = 0.04;
/// Clusters whose hue is further than this (degrees) from the dominant hue are unrelated.
pub const RELATED: f32 = 75.0;
/// Below this Oklab chroma a colour is a grey and has no hue of its own.
const GREY: f32 = 0.025;
/// Clusters of the first pass.
const CLUSTERS: usize = 12;

/// What a colour does in the graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Diffuse,
    Shadow,
    Highlight,
    Border,
    Edge,
    Sun,
    Shade,
    SunsetSun,
    SunsetShade,
}

impl Role {
    const ALL: [(&'static str, Role); 9] = [
        ("diffuse", Role::Diffuse),
        ("shadow", Role::Shadow),
        ("highlight", Role::Highlight),
        ("border", Role::Border),
        ("edge", Role::Edge),
        ("sun", Role::Sun),
        ("shade", Role::Shade),
        ("sunset-sun", Role::SunsetSun),
        ("sunset-shade", Role::SunsetShade),
    ];

    pub fn name(self) -> &'static str {
        Role::ALL
            .iter()
            .find(|(_, r)| *r == self)
            .map_or("?", |(n, _)| n)
    }

    fn parse(word: &str) -> Option<Role> {
        Role::ALL.iter().find(|(n, _)| *n == word).map(|(_, r)| *r)
    }
}

/// A role and the parameters it fills, in the doc's order.
#[derive(Clone, Debug, PartialEq)]
pub struct RoleGroup {
    pub role: Role,
    pub params: Vec<String>,
}

/// Why the roles could not be read or filled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoleError {
    #[error("`palette:` group `{group}`: unknown role `{word}`; roles are {known}")]
    UnknownRole {
        group: String,
        word: String,
        known: String,
    },
    #[error("`palette:` group `{0}` names no parameter")]
    NoParams(String),
    #[error("`palette:` names role `{0}` twice")]
    Twice(String),
    #[error("the painting has no opaque pixels{0}")]
    Empty(&'static str),
    #[error(
        "the painting has {have} distinct colour(s){after}; colour roles need at least 2 \
         (a painting, not a flat fill)"
    )]
    OneColour { have: usize, after: &'static str },
}

/// The `palette:` line of a shader's doc comment, continued on the following lines up to a
/// blank one; `None` when there is none.
pub fn parse_roles(doc: &[String]) -> Result<Option<Vec<RoleGroup>>, RoleError> {
    let Some(start) = doc.iter().position(|l| l.trim().starts_with("palette:")) else {
        return Ok(None);
    };
    let mut text = doc[start].trim()["palette:".len()..].to_string();
    for l in doc[start + 1..].iter().take_while(|l| !l.trim().is_empty()) {
        if l.trim().contains(':') {
            break;
        }
        text.push(' ');
        text.push_str(l.trim());
    }
    let mut groups: Vec<RoleGroup> = Vec::new();
    for group in text.split(',').map(str::trim).filter(|g| !g.is_empty()) {
        let mut words = group.split_whitespace();
        let word = words.next().unwrap_or_default();
        let role = Role::parse(word).ok_or_else(|| RoleError::UnknownRole {
            group: group.into(),
            word: word.into(),
            known: Role::ALL.map(|r| r.0).join(", "),
        })?;
        let params: Vec<String> = words.map(String::from).collect();
        if params.is_empty() {
            return Err(RoleError::NoParams(group.into()));
        }
        if groups.iter().any(|g| g.role == role) {
            return Err(RoleError::Twice(word.into()));
        }
        groups.push(RoleGroup { role, params });
    }
    Ok(Some(groups))
}

/// Which pixels are the background.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Background {
    /// The cluster the image border holds most of (see [`analyse`]), if any.
    Auto,
    None,
    /// Pixels near this sRGB colour.
    Colour(Vec3),
}

/// One colour of the analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Colour {
    pub lab: Vec3,
    /// Share of the subject's pixels (the background's share of the whole for it).
    pub share: f32,
}

impl Colour {
    pub fn srgb(&self) -> Vec3 {
        srgb_from_oklab(self.lab)
    }
    fn chroma(&self) -> f32 {
        self.lab.y.hypot(self.lab.z)
    }
    fn hue(&self) -> f32 {
        self.lab.z.atan2(self.lab.y).to_degrees().rem_euclid(360.0)
    }
}

/// A parameter's colour and how it was found.
#[derive(Clone, Debug, PartialEq)]
pub struct Filled {
    pub param: String,
    pub role: Role,
    pub srgb: Vec3,
    /// Share of the subject's pixels nearest it (0 for a derived colour).
    pub share: f32,
    /// How the colour came when the painting had none of its own for the role.
    pub note: Option<&'static str>,
}

/// What the analysis found: the background (if any) and every role's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    pub background: Option<Colour>,
    pub filled: Vec<Filled>,
    /// Clusters of an unrelated hue, left out.
    pub unrelated: Vec<Colour>,
}

fn hue_distance(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// k-means then merging of near centres (share-weighted means), largest share first.
fn clusters(points: &[(Vec3, f32)], seed: u64) -> Vec<Colour> {
    let k = CLUSTERS.min(points.len());
    let mut cs: Vec<Colour> = kmeans(points, k, seed)
        .into_iter()
        .filter(|(_, s)| *s > 0.0)
        .map(|(lab, share)| Colour { lab, share })
        .collect();
    loop {
        let mut best: Option<(usize, usize, f32)> = None;
        for i in 0..cs.len() {
            for j in i + 1..cs.len() {
                let d = (cs[i].lab - cs[j].lab).length();
                if d < MERGE && best.is_none_or(|b| d < b.2) {
                    best = Some((i, j, d));
                }
            }
        }
        let Some((i, j, _)) = best else { break };
        let b = cs.remove(j);
        let a = &mut cs[i];
        let share = a.share + b.share;
        a.lab = (a.lab * a.share + b.lab * b.share) / share;
        a.share = share;
    }
    cs.sort_by(|a, b| b.share.total_cmp(&a.share));
    cs
}

/// The Oklab colours of the pixels on the edge of `region`.
fn border_pixels(img: &RgbaImage, r: Region) -> Vec<Vec3> {
    let mut out = Vec::new();
    for y in r.y..r.y + r.h {
        for x in r.x..r.x + r.w {
            let edge = y == r.y || y + 1 == r.y + r.h || x == r.x || x + 1 == r.x + r.w;
            let p = img.get_pixel(x, y).0;
            if edge && p[3] >= 128 {
                out.push(oklab(
                    Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0,
                ));
            }
        }
    }
    out
}

/// The background cluster of `auto`: of the clusters holding a quarter of the border's
/// pixels and a quarter more than their share of the whole picture, or a twentieth and four
/// times their share (the corners a close-up leaves), the one the border holds most over its
/// share of the picture. A subject that overflows the frame touches the border too, but no
/// more than it fills the picture.
fn auto_background(cs: &[Colour], border: &[Vec3]) -> Option<usize> {
    if border.is_empty() {
        return None;
    }
    let centres: Vec<Vec3> = cs.iter().map(|c| c.lab).collect();
    let mut on_border = vec![0usize; cs.len()];
    for p in border {
        on_border[nearest_centre(*p, &centres)] += 1;
    }
    let border_share = |i: usize| on_border[i] as f32 / border.len() as f32;
    let over = |i: usize| border_share(i) / cs[i].share.max(f32::MIN_POSITIVE);
    (0..cs.len())
        .filter(|&i| {
            (border_share(i) >= 0.25 && over(i) >= 1.25)
                || (border_share(i) >= 0.05 && over(i) >= 4.0)
        })
        .max_by(|&a, &b| over(a).total_cmp(&over(b)))
}

/// The dominant hue: the chromatic cluster whose 30-degree neighbourhood holds the most
/// chroma-weighted share, as the weighted mean hue of that neighbourhood.
fn dominant_hue(cs: &[Colour]) -> Option<f32> {
    let chromatic: Vec<&Colour> = cs.iter().filter(|c| c.chroma() >= GREY).collect();
    let weight = |c: &Colour| c.share * c.chroma();
    let near = |h: f32| {
        chromatic
            .iter()
            .filter(move |c| hue_distance(c.hue(), h) <= 30.0)
    };
    let best = chromatic
        .iter()
        .map(|c| (c.hue(), near(c.hue()).map(|d| weight(d)).sum::<f32>()))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let (mut x, mut y) = (0.0f32, 0.0f32);
    for c in near(best.0) {
        x += weight(c) * c.hue().to_radians().cos();
        y += weight(c) * c.hue().to_radians().sin();
    }
    Some(y.atan2(x).to_degrees().rem_euclid(360.0))
}

/// How many colours each role asks for.
fn wanted(groups: &[RoleGroup], role: Role) -> usize {
    groups
        .iter()
        .find(|g| g.role == role)
        .map_or(0, |g| g.params.len())
}

/// `cs` (sorted dark to light) merged or interpolated to `n` colours, dark to light.
fn to_count(mut cs: Vec<Colour>, n: usize) -> (Vec<Colour>, bool) {
    if cs.is_empty() || n == 0 {
        return (Vec::new(), false);
    }
    while cs.len() > n {
        // Merge the neighbours in lightness that are closest in colour.
        let i = (0..cs.len() - 1)
            .min_by(|&a, &b| {
                let da = (cs[a].lab - cs[a + 1].lab).length();
                let db = (cs[b].lab - cs[b + 1].lab).length();
                da.total_cmp(&db)
            })
            .expect("two or more colours");
        let b = cs.remove(i + 1);
        let a = &mut cs[i];
        let share = a.share + b.share;
        a.lab = (a.lab * a.share + b.lab * b.share) / share;
        a.share = share;
    }
    if cs.len() == n {
        return (cs, false);
    }
    // Fewer colours than asked: evenly spaced along the polyline through them.
    let m = cs.len();
    let out = (0..n)
        .map(|k| {
            let t = if n == 1 {
                0.0
            } else {
                k as f32 * (m - 1) as f32 / (n - 1) as f32
            };
            let i = (t.floor() as usize).min(m - 1);
            let j = (i + 1).min(m - 1);
            let f = t - i as f32;
            let exact = f == 0.0;
            Colour {
                lab: cs[i].lab.lerp(cs[j].lab, f),
                share: if exact { cs[i].share } else { 0.0 },
            }
        })
        .collect();
    (out, true)
}

/// The sunset light's shifts of a sun or shade colour (what `sunset-sun` and `sunset-shade`
/// derive from `sun` and `shade`).
fn under_sunset(srgb: Vec3, role: Role) -> Vec3 {
    let shift = if role == Role::SunsetSun {
        Shift::sunset_sun()
    } else {
        Shift::sunset_shade()
    };
    shift.apply(srgb)
}

/// Assigns every role of `groups` from the painting (`region` of it).
pub fn analyse(
    img: &RgbaImage,
    region: Region,
    groups: &[RoleGroup],
    background: Background,
    seed: u64,
) -> Result<Analysis, RoleError> {
    let mut points = super::palette::histogram(img, region);
    if points.is_empty() {
        return Err(RoleError::Empty(""));
    }
    let mut bg = None;
    match background {
        Background::None => {}
        Background::Colour(c) => {
            let lab = oklab(c);
            let total: f32 = points.iter().map(|p| p.1).sum();
            let dropped: f32 = points
                .iter()
                .filter(|p| (p.0 - lab).length() < MERGE)
                .map(|p| p.1)
                .sum();
            points.retain(|p| (p.0 - lab).length() >= MERGE);
            bg = Some(Colour {
                lab,
                share: dropped / total,
            });
        }
        Background::Auto => {
            let cs = clusters(&points, seed);
            if let Some(i) = auto_background(&cs, &border_pixels(img, region)) {
                let centres: Vec<Vec3> = cs.iter().map(|c| c.lab).collect();
                points.retain(|p| nearest_centre(p.0, &centres) != i);
                bg = Some(cs[i]);
            }
        }
    }
    let after = if bg.is_some() {
        " besides the background"
    } else {
        ""
    };
    if points.is_empty() {
        return Err(RoleError::Empty(" besides the background"));
    }
    let cs = clusters(&points, seed);
    if cs.len() < 2 {
        return Err(RoleError::OneColour {
            have: cs.len(),
            after,
        });
    }
    let hue = dominant_hue(&cs);
    let related =
        |c: &Colour| c.chroma() < GREY || hue.is_none_or(|h| hue_distance(c.hue(), h) <= RELATED);
    let (mut kept, unrelated): (Vec<Colour>, Vec<Colour>) = cs.into_iter().partition(related);
    kept.sort_by(|a, b| a.lab.x.total_cmp(&b.lab.x));
    let picks = pick(kept, groups, hue);
    Ok(Analysis {
        background: bg,
        filled: fill(groups, &picks),
        unrelated,
    })
}

/// The colours of each role, before they are matched to parameters.
#[derive(Default)]
struct Picks {
    highlight: Option<Colour>,
    border: Option<Colour>,
    shadows: Vec<Colour>,
    edge: Option<Colour>,
    diffuse: Vec<Colour>,
    diffuse_interpolated: bool,
}

/// Step 4 of the module doc over the related clusters, dark to light.
fn pick(mut rest: Vec<Colour>, groups: &[RoleGroup], hue: Option<f32>) -> Picks {
    let mut p = Picks::default();
    // The diffuse run keeps at least two colours (a dark and a lit end) before other roles
    // take theirs.
    let keep = 2;
    if wanted(groups, Role::Highlight) > 0 && rest.len() > keep {
        p.highlight = rest.pop();
    }
    if wanted(groups, Role::Border) > 0 && rest.len() > keep {
        p.border = Some(rest.remove(0));
    }
    for _ in 0..wanted(groups, Role::Shadow) {
        if rest.len() > keep {
            p.shadows.push(rest.remove(0));
        }
    }
    if wanted(groups, Role::Edge) > 0 && rest.len() > keep {
        let off = |c: &Colour| match hue {
            Some(h) if c.chroma() >= GREY => hue_distance(c.hue(), h),
            _ => 0.0,
        };
        let i = (0..rest.len())
            .max_by(|&a, &b| off(&rest[a]).total_cmp(&off(&rest[b])))
            .expect("colours are left");
        p.edge = Some(rest.remove(i));
    }
    let n = wanted(groups, Role::Diffuse)
        .max((wanted(groups, Role::Sun) + wanted(groups, Role::Shade) > 0) as usize * 2);
    (p.diffuse, p.diffuse_interpolated) = to_count(rest, n);
    p
}

/// Matches the picks to the parameters, sharing a neighbour's colour where a role has none.
fn fill(groups: &[RoleGroup], p: &Picks) -> Vec<Filled> {
    let dark = p.diffuse.first().copied();
    let lit = p.diffuse.last().copied();
    let mut out = Vec::new();
    for g in groups {
        for (k, param) in g.params.iter().enumerate() {
            let (colour, note): (Option<Colour>, Option<&'static str>) = match g.role {
                Role::Diffuse => (
                    p.diffuse.get(k).copied(),
                    p.diffuse_interpolated
                        .then_some("interpolated between the painting's"),
                ),
                Role::Highlight => match p.highlight {
                    Some(c) => (Some(c), None),
                    None => (lit, Some("shares the lit diffuse colour")),
                },
                Role::Border => match p.border {
                    Some(c) => (Some(c), None),
                    None => (dark, Some("shares the darkest diffuse colour")),
                },
                Role::Edge => match p.edge {
                    Some(c) => (Some(c), None),
                    None => (lit, Some("shares the lit diffuse colour")),
                },
                Role::Shadow => match p.shadows.get(k).or(p.shadows.last()) {
                    Some(c) => (Some(*c), None),
                    None => (dark, Some("shares the darkest diffuse colour")),
                },
                Role::Sun | Role::SunsetSun => (lit, None),
                Role::Shade | Role::SunsetShade => (dark, None),
            };
            let Some(c) = colour else { continue };
            let mut srgb = c.srgb();
            let mut note = note;
            let mut share = c.share;
            if matches!(g.role, Role::SunsetSun | Role::SunsetShade) {
                srgb = under_sunset(srgb, g.role);
                note = Some("the painting's colour under the sunset light");
                share = 0.0;
            }
            out.push(Filled {
                param: param.clone(),
                role: g.role,
                srgb,
                share,
                note,
            });
        }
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
    fn the_palette_line_names_roles_and_params_and_may_continue() {
        let doc = lines(
            "Some shader.\n palette: diffuse a b c d, highlight h,\n   shadow s1 s2, border b\n\nMore.",
        );
        let g = parse_roles(&doc).unwrap().unwrap();
        assert_eq!(g.len(), 4);
        assert_eq!(g[0].role, Role::Diffuse);
        assert_eq!(g[0].params, ["a", "b", "c", "d"]);
        assert_eq!(g[2].params, ["s1", "s2"]);
        assert_eq!(g[3].role, Role::Border);
        assert_eq!(parse_roles(&lines("no roles")).unwrap(), None);
    }

    #[test]
    fn bad_palette_lines_are_refused() {
        let e = parse_roles(&lines("palette: glow a")).unwrap_err();
        assert!(e.to_string().contains("unknown role `glow`"), "{e}");
        assert_eq!(
            parse_roles(&lines("palette: edge")).unwrap_err(),
            RoleError::NoParams("edge".into())
        );
        assert_eq!(
            parse_roles(&lines("palette: edge a, edge b")).unwrap_err(),
            RoleError::Twice("edge".into())
        );
    }

    #[test]
    fn few_colours_are_interpolated_and_many_merged() {
        let c = |l: f32, share: f32| Colour {
            lab: Vec3::new(l, 0.1, 0.05),
            share,
        };
        let (two, interp) = to_count(vec![c(0.2, 0.5), c(0.8, 0.5)], 4);
        assert!(interp);
        let l: Vec<f32> = two.iter().map(|c| c.lab.x).collect();
        for (a, b) in l.iter().zip([0.2, 0.4, 0.6, 0.8]) {
            assert!((a - b).abs() < 1e-6, "{l:?}");
        }
        let (merged, interp) = to_count(vec![c(0.2, 0.25), c(0.25, 0.25), c(0.8, 0.5)], 2);
        assert!(!interp);
        assert!((merged[0].lab.x - 0.225).abs() < 1e-6);
        assert_eq!(merged[0].share, 0.5);
    }

    #[test]
    fn hue_distance_wraps() {
        assert_eq!(hue_distance(350.0, 10.0), 20.0);
        assert_eq!(hue_distance(10.0, 190.0), 180.0);
    }

    #[test]
    fn the_background_is_what_the_border_holds_more_of_than_the_picture() {
        let (petal, throat, ground) = (
            Vec3::new(0.6, 0.15, 0.1),
            Vec3::new(0.3, 0.1, 0.0),
            Vec3::new(0.8, 0.0, 0.0),
        );
        let cs = |shares: [f32; 3]| -> Vec<Colour> {
            [petal, throat, ground]
                .iter()
                .zip(shares)
                .map(|(&lab, share)| Colour { lab, share })
                .collect()
        };
        let border = |n: [usize; 3]| -> Vec<Vec3> {
            [petal, throat, ground]
                .iter()
                .zip(n)
                .flat_map(|(&c, k)| std::iter::repeat_n(c, k))
                .collect()
        };
        // A close-up: the petals fill the border as they fill the picture, the ground is 1 %
        // of the picture and a tenth of the border (the corners).
        let close = auto_background(&cs([0.6, 0.39, 0.01]), &border([30, 60, 10]));
        assert_eq!(close, Some(2));
        // A flower on a plain ground: the ground is most of both.
        let plain = auto_background(&cs([0.2, 0.13, 0.67]), &border([0, 0, 100]));
        assert_eq!(plain, Some(2));
        // A subject cropped on every side: nothing is over-represented on the border.
        let cropped = auto_background(&cs([0.6, 0.4, 0.0]), &border([60, 40, 0]));
        assert_eq!(cropped, None);
    }
}
