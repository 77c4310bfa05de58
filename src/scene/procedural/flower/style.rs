//! The forms of the flowers: one [`Form`] of shape numbers per [`Style`], after the paintings
//! of seed 002.
//!
//! - `canna` (*Red Canna*, 1924): five broad petals in two whorls, furling up round a tall
//!   pistil, their rims in slow irregular waves, folded along the mid-rib, the tips turned back.
//! - `iris` (*Black Iris*, 1926): three falls hanging over and down, three standards cupped
//!   upright, all with crinkled rolled-under rims; the dark throat between them, no stamens.
//! - `jimson` (*Jimson Weed*, 1936): one trumpet of five fused lobes, twisted like a pinwheel,
//!   pleated along each lobe's mid-rib and ending in a point, stamens deep in the tube.
//! - `poppy` (*Oriental Poppies*, 1927): two whorls of four wide crumpled petals forming a cup
//!   round a flat knob of a pistil and a ring of dark stamens.
//! - `plain`: the smooth fan petals of the first proxy flower (no ruffles, folds or stamens).
//!
//! Angles are degrees from the vertical, lengths are petal lengths.

/// The painting a flower is shaped after.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// The first proxy flower: smooth flat fan petals round a dome.
    #[default]
    Plain,
    Canna,
    Iris,
    Jimson,
    Poppy,
}

/// An ellipsoid of the flower's centre (a stamen or the pistil), placed by its lower end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bead {
    /// Distance of the lower end from the axis, and its height.
    pub radius: f32,
    pub height: f32,
    /// Tilt of the long axis from the vertical, outwards (degrees).
    pub tilt: f32,
    /// Length along the long axis and thickness across it.
    pub length: f32,
    pub thickness: f32,
}

/// The inner structure: `stamens` beads in a ring and one pistil on the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inner {
    pub stamens: u32,
    pub stamen: Bead,
    pub pistil: Option<Bead>,
}

/// The shape numbers of one style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Form {
    /// Petals per whorl and whorls when the command line does not say.
    pub petals: u32,
    pub whorls: u32,
    /// Half the opening angle of the petal's fan outline (degrees), its width and the half
    /// width of its base.
    pub fan: f32,
    pub width: f32,
    pub base: f32,
    /// Exponent of the outline's `cos^p` fall-off: small is broad and round, large is narrow.
    pub roundness: f32,
    /// A point at the tip (relative lengthening of the mid-rib's ray).
    pub point: f32,
    /// Spine angles `[start, end]` of the outer whorl, bud and open, and their change per
    /// whorl inwards.
    pub bud: [f32; 2],
    pub bud_step: [f32; 2],
    pub open: [f32; 2],
    pub open_step: [f32; 2],
    /// Cross-section curl (per petal length) and twist, bud and open.
    pub curl: [f32; 2],
    pub twist: [f32; 2],
    /// Shortening of each inner whorl.
    pub length_step: f32,
    /// The first flower's low wave along the rim.
    pub wave: f32,
    /// Ruffles: height of the rim's waves, their number along a petal's rim, and the share
    /// of irregular (noise) crumpling in them.
    pub ruffle: f32,
    pub ruffle_waves: f32,
    pub crumple: f32,
    /// In-plane waviness of the outline (relative), so ruffles show in the silhouette too.
    pub scallop: f32,
    /// A smooth V-fold along the mid-rib (rise per unit distance from it).
    pub fold: f32,
    /// The side edges rolled back (height at the edge of the open petal).
    pub roll: f32,
    /// The tip turned back (height at the tip of the open petal).
    pub tip_curl: f32,
    /// How much the rim band's width varies along the rim (log of the largest ratio).
    pub band: f32,
    /// Veins across one petal (the spacing of `uv1.x`).
    pub veins: f32,
    /// Petal to petal variation of length and azimuth (relative).
    pub jitter: f32,
    pub inner: Option<Inner>,
}

const PLAIN: Form = Form {
    petals: 6,
    whorls: 2,
    fan: 70.0,
    width: 0.55,
    base: 0.04,
    roundness: 0.6,
    point: 0.0,
    bud: [18.0, -15.0],
    bud_step: [-6.0, -5.0],
    open: [75.0, 100.0],
    open_step: [-22.0, -22.0],
    curl: [4.0, 0.6],
    twist: [0.35, 0.05],
    length_step: 0.2,
    wave: 0.025,
    ruffle: 0.0,
    ruffle_waves: 0.0,
    crumple: 0.0,
    scallop: 0.0,
    fold: 0.0,
    roll: 0.0,
    tip_curl: 0.0,
    band: 0.0,
    veins: 8.0,
    jitter: 0.0,
    inner: None,
};

const CANNA: Form = Form {
    petals: 5,
    whorls: 2,
    fan: 74.0,
    width: 0.72,
    base: 0.05,
    roundness: 0.45,
    open: [48.0, 98.0],
    open_step: [-20.0, -38.0],
    curl: [2.5, 0.9],
    twist: [0.3, 0.08],
    length_step: 0.12,
    wave: 0.0,
    ruffle: 0.035,
    ruffle_waves: 3.5,
    crumple: 0.7,
    scallop: 0.05,
    fold: 0.22,
    roll: 0.06,
    tip_curl: 0.12,
    band: 0.5,
    veins: 9.0,
    jitter: 0.12,
    inner: Some(Inner {
        stamens: 3,
        stamen: Bead {
            radius: 0.04,
            height: 0.08,
            tilt: 22.0,
            length: 0.3,
            thickness: 0.035,
        },
        pistil: Some(Bead {
            radius: 0.0,
            height: 0.08,
            tilt: 6.0,
            length: 0.42,
            thickness: 0.05,
        }),
    }),
    ..PLAIN
};

const IRIS: Form = Form {
    petals: 3,
    whorls: 2,
    fan: 68.0,
    width: 0.85,
    base: 0.05,
    roundness: 0.4,
    bud: [14.0, -10.0],
    bud_step: [-4.0, -6.0],
    open: [58.0, 135.0],
    open_step: [-40.0, -153.0],
    curl: [2.0, 0.8],
    twist: [0.3, 0.04],
    length_step: 0.12,
    wave: 0.0,
    ruffle: 0.03,
    ruffle_waves: 4.5,
    crumple: 0.8,
    scallop: 0.05,
    fold: 0.15,
    roll: 0.09,
    tip_curl: 0.0,
    band: 0.6,
    veins: 14.0,
    jitter: 0.08,
    inner: None,
    ..PLAIN
};

const JIMSON: Form = Form {
    petals: 5,
    whorls: 1,
    fan: 62.0,
    width: 0.8,
    base: 0.07,
    roundness: 0.35,
    point: 0.22,
    bud: [8.0, -6.0],
    open: [22.0, 105.0],
    curl: [2.5, 0.4],
    twist: [0.45, 0.3],
    wave: 0.0,
    ruffle: 0.015,
    ruffle_waves: 2.0,
    crumple: 0.5,
    scallop: 0.0,
    fold: 0.3,
    roll: 0.0,
    tip_curl: 0.1,
    band: 0.6,
    veins: 6.0,
    jitter: 0.05,
    inner: Some(Inner {
        stamens: 5,
        stamen: Bead {
            radius: 0.035,
            height: 0.08,
            tilt: 12.0,
            length: 0.34,
            thickness: 0.03,
        },
        pistil: Some(Bead {
            radius: 0.0,
            height: 0.08,
            tilt: 0.0,
            length: 0.4,
            thickness: 0.03,
        }),
    }),
    ..PLAIN
};

const POPPY: Form = Form {
    petals: 4,
    whorls: 2,
    fan: 64.0,
    width: 1.0,
    base: 0.06,
    roundness: 0.5,
    bud: [16.0, -12.0],
    open: [50.0, 84.0],
    open_step: [-14.0, -16.0],
    curl: [2.0, 1.4],
    twist: [0.3, 0.06],
    length_step: 0.1,
    wave: 0.0,
    ruffle: 0.022,
    ruffle_waves: 5.0,
    crumple: 1.0,
    scallop: 0.04,
    fold: 0.0,
    roll: 0.0,
    tip_curl: 0.06,
    band: 0.5,
    veins: 12.0,
    jitter: 0.1,
    inner: Some(Inner {
        stamens: 24,
        stamen: Bead {
            radius: 0.1,
            height: 0.1,
            tilt: 38.0,
            length: 0.12,
            thickness: 0.022,
        },
        pistil: Some(Bead {
            radius: 0.0,
            height: 0.1,
            tilt: 0.0,
            length: 0.14,
            thickness: 0.19,
        }),
    }),
    ..PLAIN
};

impl Style {
    /// Every style, with its command-line name.
    pub const ALL: [(Style, &'static str); 5] = [
        (Style::Plain, "plain"),
        (Style::Canna, "canna"),
        (Style::Iris, "iris"),
        (Style::Jimson, "jimson"),
        (Style::Poppy, "poppy"),
    ];

    pub fn form(self) -> &'static Form {
        match self {
            Style::Plain => &PLAIN,
            Style::Canna => &CANNA,
            Style::Iris => &IRIS,
            Style::Jimson => &JIMSON,
            Style::Poppy => &POPPY,
        }
    }

    /// The style called `name`, or a message listing the names.
    pub fn parse(name: &str) -> Result<Style, String> {
        Style::ALL
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(s, _)| *s)
            .ok_or_else(|| {
                let names: Vec<&str> = Style::ALL.iter().map(|(_, n)| *n).collect();
                format!("no flower style `{name}`: give one of {}", names.join(", "))
            })
    }

    pub fn name(self) -> &'static str {
        Style::ALL
            .iter()
            .find(|(s, _)| *s == self)
            .map_or("plain", |(_, n)| n)
    }
}
