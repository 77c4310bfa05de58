//! `shadetree rig`: from a painting to a moving painting, the workflow of the time-lapse
//! paintings (seed 001) started from an existing painting rather than a render. Given the
//! painting and a depth image of it (hand-painted or from any depth estimator: white near,
//! black far), it writes a folder ready to render and composite:
//!
//! - `rig.toml`: a `[[projector]]` at the painting's viewpoint (at the origin looking down
//!   -Z, its frame exactly the painting's, with the depth as what it saw), the render camera
//!   there too, a `depthmesh` proxy from the depth, a `water` surface where the water mask
//!   says (a plane at the median height of the water's depths, with subtle waves and a
//!   mirror), and a sun keyed from high behind the viewer at noon to low on one side at
//!   sunset;
//! - the four control paintings: the painting itself as T11 and three derived from it by
//!   [`super::sunset`]'s shifts and glazes, region by region through the masks;
//! - `timelapse.shade` (the project's own), `composite.shade` and `make.sh`, which renders
//!   the frames with their layers and composites them again.
//!
//! Masks are grey PNGs of the painting's size in the masks folder, each optional: `sky.png`
//! (not shaded by the sun: its shade paintings are its sun paintings), `water.png`, `land.png`
//! (default: neither sky nor water) and `sunlit.png` (where the painting shows sunlight;
//! default: everywhere). Any other PNG there is refused, so a misspelt mask is not ignored.
//!
//! Everything is written into a temporary folder beside the output and renamed into place at
//! the end, so a failure leaves nothing behind; a non-empty output folder is refused unless
//! `force` (then it is replaced whole).

use super::sunset::{mask_weights, shift_image, Shift};
use super::{load_image, Image, SynthError};
use glam::{Vec2, Vec3};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The masks a rig reads, by file name in the masks folder.
pub const MASKS: [&str; 4] = ["sky.png", "water.png", "land.png", "sunlit.png"];

/// What `shadetree rig` is asked for.
#[derive(Clone, Debug)]
pub struct RigRequest {
    pub painting: PathBuf,
    pub depth: PathBuf,
    pub masks: Option<PathBuf>,
    pub out: PathBuf,
    pub force: bool,
    /// Distances along the viewing axis of grey 1 (white) and grey 0 (black).
    pub near: f32,
    pub far: f32,
    /// The painting's vertical field of view, degrees.
    pub fov: f32,
    /// Frames from noon (the first) to sunset (the last).
    pub frames: u32,
    /// Where the sun sets, seen from the painter: the left (-X) or the right.
    pub sunset_left: bool,
}

/// Why a rig could not be made; each names the file and what to do.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    #[error(transparent)]
    Synth(#[from] SynthError),
    #[error(transparent)]
    Image(#[from] crate::io::ImageError),
    #[error(
        "depth `{}` is {}x{} px but the painting is {}x{} px; the depth must cover the painting \
         pixel for pixel (resize it to the painting's size)",
        path.display(), got.0, got.1, want.0, want.1
    )]
    DepthSize {
        path: PathBuf,
        got: (u32, u32),
        want: (u32, u32),
    },
    #[error(
        "depth `{}` has alpha and {count} pixels are not opaque; a depth has no transparency \
         (an opaque alpha channel is ignored): flatten it or save it as grey",
        path.display()
    )]
    DepthAlpha { path: PathBuf, count: usize },
    #[error(
        "depth `{}` is a colour image (pixel {x},{y} is not grey); save the depth as grey, \
         white near and black far (8- or 16-bit PNG, or EXR), not a colour-mapped preview",
        path.display()
    )]
    DepthColour { path: PathBuf, x: u32, y: u32 },
    #[error(
        "depth `{}`: pixel {x},{y} is {value}; a depth grey is a number from 0 (far) to 1 (near)",
        path.display()
    )]
    DepthValue {
        path: PathBuf,
        x: u32,
        y: u32,
        value: f32,
    },
    #[error("depth `{}`: {message}", path.display())]
    DepthRead { path: PathBuf, message: String },
    #[error(
        "mask `{}` is {}x{} px but the painting is {}x{} px; a mask covers the painting pixel \
         for pixel",
        path.display(), got.0, got.1, want.0, want.1
    )]
    MaskSize {
        path: PathBuf,
        got: (u32, u32),
        want: (u32, u32),
    },
    #[error(
        "`{}` is not a mask a rig reads; name masks {} (each optional)",
        path.display(), MASKS.join(", ")
    )]
    UnknownMask { path: PathBuf },
    #[error("the masks folder `{}` cannot be read: {source}", path.display())]
    MasksDir {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "`{}` is not empty; give an empty or new folder, or --force to replace it",
        path.display()
    )]
    NotEmpty { path: PathBuf },
    #[error("`{}` is a file; give a folder to write the rig into", path.display())]
    NotAFolder { path: PathBuf },
    #[error("{0}")]
    Usage(String),
    #[error("cannot {action} `{}`: {source}", path.display())]
    Io {
        action: &'static str,
        path: PathBuf,
        source: std::io::Error,
    },
}

impl RigError {
    /// A request that cannot be met whatever the files hold (exit 2), not a bad input (1).
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            RigError::Usage(_) | RigError::NotEmpty { .. } | RigError::NotAFolder { .. }
        )
    }
}

/// A grey depth image: row 0 the top, grey 1 near.
pub struct Depth {
    pub greys: Vec<f32>,
    pub width: u32,
    pub height: u32,
}

/// Reads a depth image: 8- or 16-bit grey PNG (16-bit keeps its precision), grey JPEG, or a
/// one-value-per-pixel EXR; an alpha channel only when every pixel is opaque; never a colour.
pub fn read_depth(path: &Path) -> Result<Depth, RigError> {
    let bytes_are_exr = std::fs::File::open(path)
        .and_then(|mut f| {
            let mut magic = [0u8; 4];
            std::io::Read::read_exact(&mut f, &mut magic).map(|()| magic)
        })
        .is_ok_and(|m| m == [0x76, 0x2f, 0x31, 0x01]);
    let (width, height, texels) = if bytes_are_exr {
        let t = crate::texture::Texture::load(path, crate::texture::ColorSpace::Linear).map_err(
            |e| RigError::DepthRead {
                path: path.to_path_buf(),
                message: e.to_string(),
            },
        )?;
        let (w, h) = (t.width(), t.height());
        let mut px = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                px.push(t.texel(0, x, y).unwrap_or(glam::Vec4::ZERO).to_array());
            }
        }
        (w, h, px)
    } else {
        let img = crate::io::read_image(path)?;
        let has_alpha = img.color().has_alpha();
        let rgba = img.into_rgba32f();
        let (w, h) = rgba.dimensions();
        if has_alpha {
            let count = rgba.pixels().filter(|p| p.0[3] < 1.0).count();
            if count > 0 {
                return Err(RigError::DepthAlpha {
                    path: path.to_path_buf(),
                    count,
                });
            }
        }
        (w, h, rgba.pixels().map(|p| p.0).collect())
    };
    let mut greys = Vec::with_capacity(texels.len());
    for (i, [r, g, b, _]) in texels.into_iter().enumerate() {
        let (x, y) = (i as u32 % width, i as u32 / width);
        let grey = (r + g + b) / 3.0;
        if !(0.0..=1.0).contains(&grey) {
            let value = [r, g, b]
                .into_iter()
                .find(|v| !v.is_finite())
                .unwrap_or(grey);
            return Err(RigError::DepthValue {
                path: path.to_path_buf(),
                x,
                y,
                value,
            });
        }
        // A JPEG of a grey image keeps a little chroma noise: 3 levels of 255 are grey.
        if r.max(g).max(b) - r.min(g).min(b) > 3.0 / 255.0 {
            return Err(RigError::DepthColour {
                path: path.to_path_buf(),
                x,
                y,
            });
        }
        greys.push(grey);
    }
    Ok(Depth {
        greys,
        width,
        height,
    })
}

/// The masks of a painting, one weight per pixel each (luma times alpha).
pub struct Masks {
    pub sky: Vec<f32>,
    pub water: Vec<f32>,
    pub land: Vec<f32>,
    pub sunlit: Vec<f32>,
}

/// Reads the masks folder: each of [`MASKS`] that is there, of the painting's size.
pub fn read_masks(dir: Option<&Path>, size: (u32, u32)) -> Result<Masks, RigError> {
    let n = (size.0 * size.1) as usize;
    let mut found: [Option<Vec<f32>>; 4] = Default::default();
    if let Some(dir) = dir {
        let listing = std::fs::read_dir(dir).map_err(|source| RigError::MasksDir {
            path: dir.to_path_buf(),
            source,
        })?;
        let mut names: Vec<PathBuf> = listing.flatten().map(|e| e.path()).collect();
        names.sort();
        for path in names {
            let is_png = path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("png"));
            if !is_png {
                continue;
            }
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let Some(slot) = MASKS.iter().position(|m| *m == name) else {
                return Err(RigError::UnknownMask { path });
            };
            let mask = load_image(&path)?;
            if mask.dimensions() != size {
                return Err(RigError::MaskSize {
                    path,
                    got: mask.dimensions(),
                    want: size,
                });
            }
            found[slot] = Some(mask_weights(&mask));
        }
    }
    let [sky, water, land, sunlit] = found;
    let sky = sky.unwrap_or_else(|| vec![0.0; n]);
    let water = water.unwrap_or_else(|| vec![0.0; n]);
    let land = land.unwrap_or_else(|| {
        sky.iter()
            .zip(&water)
            .map(|(s, w)| 1.0 - s.max(*w))
            .collect()
    });
    let sunlit = sunlit.unwrap_or_else(|| vec![1.0; n]);
    Ok(Masks {
        sky,
        water,
        land,
        sunlit,
    })
}

/// Pixel-wise product of weights.
fn times(a: &[f32], b: &[f32]) -> Vec<f32> {
    a.iter().zip(b).map(|(x, y)| x * y).collect()
}

fn inverse(a: &[f32]) -> Vec<f32> {
    a.iter().map(|x| 1.0 - x).collect()
}

fn shift(hue: f32, saturation: f32, value: f32, glaze: Option<[f32; 3]>) -> Shift {
    Shift {
        mask: None,
        hue,
        saturation,
        value,
        glaze: glaze.map(Vec3::from),
        light: None,
    }
}

/// `#rrggbb` as the encoded colour a glaze multiplies by.
fn hex(rgb: u32) -> Option<[f32; 3]> {
    let c = |s: u32| ((rgb >> s) & 0xff) as f32 / 255.0;
    Some([c(16), c(8), c(0)])
}

/// The three derived control paintings, in the order T01 (noon shade), T10 (sunset sun),
/// T00 (sunset shade). Each shift covers one mask only, so a pixel no mask of a painting
/// covers keeps the painting's colour there:
///
/// - T01: the sunlit land and water cooled and darkened into shade (the painting's own
///   shade is already shade, the sky is not shaded);
/// - T10: the sky turned to a warm evening light, the water glazed violet-gold, the sunlit
///   land taking a golden glaze (warmer, more saturated), the land in shade a softer one;
/// - T00: land and water darker under a cool violet glaze, the sky as in T10 (a sky has no
///   shade).
pub fn derive(painting: &Image, m: &Masks) -> [Image; 3] {
    let lit_land = times(&m.land, &m.sunlit);
    let lit_water = times(&m.water, &m.sunlit);
    let shade_land = times(&m.land, &inverse(&m.sunlit));
    let sky_evening = shift(-10.0, 0.25, -0.05, hex(0xffb27a));
    let noon_shade = painting_with(
        painting,
        vec![
            (shift(-12.0, -0.1, -0.35, None), lit_land.clone()),
            (shift(8.0, 0.0, -0.25, None), lit_water),
        ],
    );
    let sunset_sun = painting_with(
        painting,
        vec![
            (sky_evening.clone(), m.sky.clone()),
            (shift(25.0, 0.1, -0.1, hex(0xffb890)), m.water.clone()),
            (shift(0.0, 0.3, 0.05, hex(0xffc080)), lit_land),
            (shift(0.0, 0.1, -0.1, hex(0xffd0b0)), shade_land),
        ],
    );
    let sunset_shade = painting_with(
        painting,
        vec![
            (sky_evening, m.sky.clone()),
            (shift(-20.0, 0.1, -0.5, hex(0xc8b8ff)), m.land.clone()),
            (shift(30.0, 0.1, -0.45, hex(0xc0b0ff)), m.water.clone()),
        ],
    );
    [noon_shade, sunset_sun, sunset_shade]
}

fn painting_with(painting: &Image, shifts: Vec<(Shift, Vec<f32>)>) -> Image {
    let resolved: Vec<(Shift, Option<Vec<f32>>)> =
        shifts.into_iter().map(|(s, w)| (s, Some(w))).collect();
    shift_image(painting, &resolved)
}

/// The painting's viewpoint: at the origin looking down -Z, +Y up; `tan_v` is
/// `tan(fov / 2)`, the frame `aspect` wide per unit of height.
#[derive(Clone, Copy)]
struct View {
    tan_v: f32,
    aspect: f32,
    width: u32,
    height: u32,
}

impl View {
    /// The direction (z = -1) through the centre of pixel `(x, y)`, row 0 the top.
    fn ray(&self, x: u32, y: u32) -> Vec3 {
        let u = (x as f32 + 0.5) / self.width as f32;
        let v = 1.0 - (y as f32 + 0.5) / self.height as f32;
        Vec3::new(
            (2.0 * u - 1.0) * self.tan_v * self.aspect,
            (2.0 * v - 1.0) * self.tan_v,
            -1.0,
        )
    }
}

/// The water's plane and extent, from the depths of the pixels its mask covers.
struct Sea {
    level: f32,
    min: Vec2,
    max: Vec2,
    /// The median distance of the water from the viewpoint (scales its waves).
    distance: f32,
}

fn distance(grey: f32, near: f32, far: f32) -> f32 {
    far + (near - far) * grey
}

fn grey_of(d: f32, near: f32, far: f32) -> f32 {
    ((d - far) / (near - far)).clamp(0.0, 1.0)
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

/// The sea where at least a pixel is more water than not, below the horizon.
fn sea(depth: &Depth, water: &[f32], view: View, near: f32, far: f32) -> Option<Sea> {
    let mut points = Vec::new();
    for (i, (&g, &w)) in depth.greys.iter().zip(water).enumerate() {
        let (x, y) = (i as u32 % depth.width, i as u32 / depth.width);
        let ray = view.ray(x, y);
        if w > 0.5 && ray.y < 0.0 {
            points.push(ray * distance(g, near, far));
        }
    }
    if points.is_empty() {
        return None;
    }
    let level = median(points.iter().map(|p| p.y).collect());
    let dist = median(points.iter().map(|p| -p.z).collect());
    let (mut min, mut max) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
    for p in &points {
        min = min.min(Vec2::new(p.x, p.z));
        max = max.max(Vec2::new(p.x, p.z));
    }
    // A margin, so the waves' edge never shows inside the frame.
    let pad = (max - min) * 0.1 + Vec2::splat(0.01 * far);
    Some(Sea {
        level,
        min: min - pad,
        max: max + pad,
        distance: dist,
    })
}

/// The projector's view (the water at its plane's distance, land never under it) and the
/// proxy mesh's depth (the water pushed to `far`, behind the sea, so the mesh and the water
/// never fight).
fn depths(
    depth: &Depth,
    m: &Masks,
    sea: Option<&Sea>,
    view: View,
    near: f32,
    far: f32,
) -> [Vec<f32>; 2] {
    let mut seen = depth.greys.clone();
    let mut proxy = depth.greys.clone();
    if let Some(sea) = sea {
        for (i, w) in m.water.iter().enumerate() {
            let (x, y) = (i as u32 % depth.width, i as u32 / depth.width);
            let ray = view.ray(x, y);
            if *w <= 0.5 {
                // Land the depth puts under the sea would be hidden by the water: it comes
                // up to the shore instead.
                let shore = sea.level / ray.y * 0.98;
                if ray.y < 0.0 && distance(seen[i], near, far) > shore {
                    seen[i] = grey_of(shore, near, far);
                    proxy[i] = seen[i];
                }
                continue;
            }
            if ray.y < 0.0 {
                // The ray meets the plane y = level at distance level / ray.y along the axis.
                seen[i] = grey_of(sea.level / ray.y, near, far);
            }
            proxy[i] = 0.0;
        }
    }
    [seen, proxy]
}

/// The backdrop behind the proxy: each pixel at the farthest depth of its 3 x 3 neighbours,
/// a little farther still, so the far side of every depth step reaches a pixel under the
/// near side and no ray slips through the crack the proxy has there.
fn backdrop(proxy: &[f32], width: u32, height: u32) -> Vec<f32> {
    let (w, h) = (width as i64, height as i64);
    let at = |x: i64, y: i64| proxy[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize];
    let mut out = Vec::with_capacity(proxy.len());
    for y in 0..h {
        for x in 0..w {
            let mut far = f32::MAX;
            for dy in -1..=1 {
                for dx in -1..=1 {
                    far = far.min(at(x + dx, y + dy));
                }
            }
            out.push((far - 0.002).max(0.0));
        }
    }
    out
}

/// 16-bit grey PNG bytes (the product's PNG encoder writes 8-bit sRGB colour; a depth is
/// neither).
fn grey16_png(greys: &[f32], width: u32, height: u32, path: &Path) -> Result<Vec<u8>, RigError> {
    use image::ImageEncoder;
    let samples: Vec<u8> = greys
        .iter()
        .flat_map(|g| ((g.clamp(0.0, 1.0) * 65535.0).round() as u16).to_ne_bytes())
        .collect();
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&samples, width, height, image::ExtendedColorType::L16)
        .map_err(|e| RigError::Io {
            action: "encode",
            path: path.to_path_buf(),
            source: std::io::Error::other(e),
        })?;
    Ok(out)
}

/// The mean colour of a painting, linear, as a `rgb(...)` literal: the colour the graph shows
/// where a painting does not reach.
fn mean_literal(img: &Image) -> String {
    let mut sum = [0.0f64; 3];
    for p in img.pixels() {
        for (s, c) in sum.iter_mut().zip(p.0) {
            *s += f64::from(crate::math::srgb_to_linear(c));
        }
    }
    let n = f64::from(img.width() * img.height()).max(1.0);
    format!(
        "rgb({:.3}, {:.3}, {:.3})",
        sum[0] / n,
        sum[1] / n,
        sum[2] / n
    )
}

/// The frame numbers the sun is keyed at: noon, late afternoon, sunset.
fn sun_keys(frames: u32, left: bool) -> String {
    let last = frames.saturating_sub(1).max(1);
    let side = if left { 1.0 } else { -1.0 };
    // The direction the light travels: at noon from behind the painter, a little above the
    // view, so the proxy's shadows fall behind what casts them, out of sight, as the
    // painting has none but its own; at sunset low from the side the sun sets on
    // (travelling towards the other), a little from behind.
    let late = (last * 2) / 3;
    format!(
        "[[0, [0.0, -0.35, -1.0]], [{late}, [{:.2}, -0.4, -0.7]], [{last}, [{:.2}, -0.18, -0.3]]]",
        0.55 * side,
        0.92 * side
    )
}

/// The project's time-lapse graph, its projections sampled nearest: the paintings are the
/// render's size and seen from their own viewpoint, so a pixel's sample, wherever it falls
/// in the pixel, lies in the pixel's own texel, where a bilinear lookup would blend in the
/// neighbours by the sample's offset and a mip level blur them all.
fn timelapse_graph() -> String {
    include_str!("../../graphs/timelapse.shade").replace(
        "wrap: constant,",
        "wrap: constant,\n        filter: nearest,",
    )
}

const COMPOSITE: &str = "\
/// The rig's frames composited again from their layers (seed 001's equation (1)): T00..T11 and
/// S bound per frame to the EXRs a render of rig.toml wrote (`--exr`), F from time() as the
/// render has it. `hold` below 1 keeps the noon colours longer; above 1 the evening comes early.
shader composite(
    color T00 = rgb(0.3, 0.1, 0.3),
    color T01 = rgb(0.2, 0.3, 0.6),
    color T10 = rgb(1.0, 0.4, 0.1),
    color T11 = rgb(0.9, 0.8, 0.5),
    float S = 1.0,
    float duration = 2.0,
    float hold = 1.0,
) {
    let F = pow(clamp(1.0 - time() / duration, 0.0, 1.0), hold)
    out color Ci = bilinear(S, F, T00, T01, T10, T11)
}
";

/// The recipe a rig writes.
fn recipe(r: &RigRequest, size: (u32, u32), means: &[String; 4], sea: Option<&Sea>) -> String {
    let (w, h) = size;
    // Where a ray meets nothing: the painting's mean colour, never a black hole.
    let background = means[0].replace("rgb(", "[").replace(')', "]");
    let last = r.frames.saturating_sub(1).max(1);
    let fps = last as f32 / 2.0;
    let paintings = |extra: &str| {
        format!(
            "{{ T11 = \"painting.png\", T01 = \"noon_shade.png\", T10 = \"sunset_sun.png\", \
             T00 = \"sunset_shade.png\", duration = 2.0, sunNoon = \"{}\", shadeNoon = \"{}\", \
             sunSunset = \"{}\", shadeSunset = \"{}\"{extra} }}",
            means[0], means[1], means[2], means[3]
        )
    };
    let mut t = String::new();
    let _ = write!(
        t,
        "# Made by `shadetree rig` from a {w}x{h} painting and its depth: the painting thrown from\n\
         # its own viewpoint onto a proxy made from the depth, four control paintings (the\n\
         # painting and three derived from it), a sun from noon (frame 0) to sunset (frame {last}).\n\
         # make.sh renders it and composites it again.\n\
         width = {w}\nheight = {h}\nspp = 1\ndepth = 1\n\
         background = {background}\n\
         output = \"frames/rig_####.png\"\n\n\
         [animation]\nframes = [0, {last}]\nfps = {fps}                          # frame {last} is t = 2 s: sunset\n\n\
         # Every surface: the control paintings from the projector; their mean colours where a\n\
         # painting does not reach (or disagrees with the proxy).\n\
         [shading]\ngraph = \"timelapse.shade\"\nset = {}\n\n",
        paintings("")
    );
    if sea.is_some() {
        let _ = write!(
            t,
            "# The water mixes a little of what it mirrors into the painted water (the hill and sky).\n\
             [[shading.assign]]\nobject = \"sea\"\ngraph = \"timelapse.shade\"\nset = {}\n\n",
            paintings(", mirror = 0.15")
        );
    }
    let _ = write!(
        t,
        "# The painting's viewpoint: its frame is exactly the painting's; `depth` is what it saw,\n\
         # so a hit the painting does not show (a proxy edge off the painted one) takes the\n\
         # nearest texel painted at its distance, not its neighbour's.\n\
         [[projector]]\nname = \"painting\"\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.0, 0.0, -1.0]\n\
         fov = {fov}\naspect = {aspect}\ndepth = \"depth.png\"\nnear = {near}\nfar = {far}\n\n\
         [camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.0, 0.0, -1.0]\nfov = {fov}\n\n\
         # The sun: from behind the painter at noon to low on the {side} at sunset.\n\
         [[light]]\nname = \"sun\"\ntype = \"directional\"\ndirection = [0.0, -0.35, -1.0]\nintensity = 4.0\n\n\
         [[animate]]\ntarget = \"light.sun.direction\"\nkeys = {keys}\ninterpolation = \"smooth\"\n\n\
         # Strong at noon (the painting's light on every face that turns to it), weaker low.\n\
         [[animate]]\ntarget = \"light.sun.intensity\"\nkeys = [[0, 4.0], [{last}, 2.0]]\n\
         interpolation = \"smooth\"\n\n\
         # The proxy: one vertex per pixel of the depth (the water pushed behind the sea), cut\n\
         # at depth steps; the backdrop, its far side of every step a pixel wider, just behind\n\
         # it, so no ray slips through a cut to the background.\n\
         [[object]]\nname = \"proxy\"\nshape = \"depthmesh\"\nimage = \"proxy.png\"\n\
         projector = \"painting\"\nnear = {near}\nfar = {far}\ndiscontinuity = 0.05\n\n\
         [[object]]\nname = \"backdrop\"\nshape = \"depthmesh\"\nimage = \"backdrop.png\"\n\
         projector = \"painting\"\nnear = {near}\nfar = {far}\ndiscontinuity = 0.05\n",
        fov = r.fov,
        aspect = w as f32 / h as f32,
        near = r.near,
        far = r.far,
        side = if r.sunset_left { "left" } else { "right" },
        keys = sun_keys(r.frames, r.sunset_left),
    );
    if let Some(s) = sea {
        let centre = (s.min + s.max) * 0.5;
        let size = s.max - s.min;
        // Waves sized to the water's distance (the harbour's, at 8 units, scaled).
        let k = s.distance / 8.0;
        let _ = write!(
            t,
            "\n# The water: where the water mask is, at the median height of its depths; slow, low,\n\
             # broad waves, reflections smeared up and down as painted ones are.\n\
             [[object]]\nname = \"sea\"\nshape = \"water\"\nsize = [{:.3}, {:.3}]\nresolution = 160\n\
             translate = [{:.3}, {:.4}, {:.3}]\nwaves = [\n    \
             {{ amplitude = {:.4}, wavelength = {:.3}, direction = [1.0, 0.4], speed = {:.3} }},\n    \
             {{ amplitude = {:.4}, wavelength = {:.3}, direction = [-0.3, 1.0], speed = {:.3}, phase = 1.0 }},\n\
             ]\nspeed = 0.4\namplitude = 0.7\nwavelength = 1.5\nsmear = 0.8\n",
            size.x,
            size.y,
            centre.x,
            s.level,
            centre.y,
            0.012 * k,
            1.1 * k,
            0.6 * k,
            0.007 * k,
            0.55 * k,
            0.4 * k,
        );
    }
    t
}

const MAKE: &str = "\
#!/bin/sh
# Renders the moving painting `shadetree rig` set up in this folder (every frame with its
# layers), composites it again from the layers, and joins the frames into a GIF.
# Run from anywhere: sh make.sh (SHADETREE=path/to/shadetree to use another build).
set -e
B=${SHADETREE:-shadetree}
case $B in */*) B=$(cd \"$(dirname \"$B\")\" && pwd)/$(basename \"$B\") ;; esac
cd \"$(dirname \"$0\")\"
mkdir -p frames
$B render rig.toml --exr frames/layers_####.exr --quiet
L=frames/layers_####.exr
$B composite composite.shade --layer T00=$L:T00 --layer T01=$L:T01 --layer T10=$L:T10 \\
    --layer T11=$L:T11 --layer S=$L:sunlight --frames 0..LAST --fps FPS \\
    -o frames/composite_####.png --quiet
$B gif frames/rig_*.png -o rig.gif --fps 12
";

/// The files of a rig, by name, before any is written.
struct Files {
    images: Vec<(&'static str, Image)>,
    bytes: Vec<(&'static str, Vec<u8>)>,
}

/// Makes the rig `r` asks for; returns the files written, by name.
pub fn rig(r: &RigRequest) -> Result<Vec<String>, RigError> {
    if !(r.near > 0.0 && r.far > r.near && r.far.is_finite()) {
        return Err(RigError::Usage(format!(
            "--near {} --far {}: give distances with 0 < near < far",
            r.near, r.far
        )));
    }
    if !(r.fov > 0.0 && r.fov < 180.0) {
        return Err(RigError::Usage(format!(
            "--fov {}: the painting's vertical field of view is between 0 and 180 degrees",
            r.fov
        )));
    }
    if r.frames < 2 {
        return Err(RigError::Usage(format!(
            "--frames {}: a time-lapse has at least 2 frames (noon and sunset)",
            r.frames
        )));
    }
    check_out(&r.out, r.force)?;
    let files = make(r)?;
    write(&r.out, r.force, &files)
}

/// An output folder is new, empty, or replaced with `force`.
fn check_out(out: &Path, force: bool) -> Result<(), RigError> {
    if out.is_file() {
        return Err(RigError::NotAFolder {
            path: out.to_path_buf(),
        });
    }
    let non_empty = std::fs::read_dir(out).is_ok_and(|mut d| d.next().is_some());
    if non_empty && !force {
        return Err(RigError::NotEmpty {
            path: out.to_path_buf(),
        });
    }
    Ok(())
}

/// Every file of the rig, in memory.
fn make(r: &RigRequest) -> Result<Files, RigError> {
    let painting = load_image(&r.painting)?;
    let size = painting.dimensions();
    let depth = read_depth(&r.depth)?;
    if (depth.width, depth.height) != size {
        return Err(RigError::DepthSize {
            path: r.depth.clone(),
            got: (depth.width, depth.height),
            want: size,
        });
    }
    let masks = read_masks(r.masks.as_deref(), size)?;
    let view = View {
        tan_v: (r.fov.to_radians() * 0.5).tan(),
        aspect: size.0 as f32 / size.1 as f32,
        width: size.0,
        height: size.1,
    };
    let sea = sea(&depth, &masks.water, view, r.near, r.far);
    let [seen, proxy] = depths(&depth, &masks, sea.as_ref(), view, r.near, r.far);
    let [noon_shade, sunset_sun, sunset_shade] = derive(&painting, &masks);
    let means = [&painting, &noon_shade, &sunset_sun, &sunset_shade].map(mean_literal);
    let last = r.frames - 1;
    let make_sh = MAKE
        .replace("LAST", &last.to_string())
        .replace("FPS", &(last as f32 / 2.0).to_string());
    let bytes = vec![
        ("depth.png", grey16_png(&seen, size.0, size.1, &r.out)?),
        ("proxy.png", grey16_png(&proxy, size.0, size.1, &r.out)?),
        (
            "backdrop.png",
            grey16_png(&backdrop(&proxy, size.0, size.1), size.0, size.1, &r.out)?,
        ),
        (
            "rig.toml",
            recipe(r, size, &means, sea.as_ref()).into_bytes(),
        ),
        ("timelapse.shade", timelapse_graph().into_bytes()),
        ("composite.shade", COMPOSITE.as_bytes().to_vec()),
        ("make.sh", make_sh.into_bytes()),
    ];
    Ok(Files {
        images: vec![
            ("painting.png", painting),
            ("noon_shade.png", noon_shade),
            ("sunset_sun.png", sunset_sun),
            ("sunset_shade.png", sunset_shade),
        ],
        bytes,
    })
}

/// Writes every file into `dir`.
fn fill(dir: &Path, files: &Files) -> Result<(), RigError> {
    for (file, img) in &files.images {
        super::save_png(&dir.join(file), img)?;
    }
    for (file, bytes) in &files.bytes {
        let path = dir.join(file);
        crate::io::write_atomic(&path, |w| w.write_all(bytes)).map_err(|e| RigError::Io {
            action: "write",
            path: path.clone(),
            source: std::io::Error::other(e),
        })?;
    }
    Ok(())
}

/// Writes the files into a temporary folder beside `out`, then puts it in `out`'s place.
fn write(out: &Path, force: bool, files: &Files) -> Result<Vec<String>, RigError> {
    let io = |action: &'static str, path: &Path| {
        let path = path.to_path_buf();
        move |source| RigError::Io {
            action,
            path,
            source,
        }
    };
    let name = out
        .file_name()
        .ok_or_else(|| RigError::Usage(format!("`{}` names no folder", out.display())))?
        .to_string_lossy()
        .into_owned();
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(io("make the folder", &parent))?;
    let tmp = parent.join(format!(".{name}.rig-{}.tmp", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir(&tmp).map_err(io("make the folder", &tmp))?;
    let filled = fill(&tmp, files);
    if let Err(e) = filled {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    let old = parent.join(format!(".{name}.rig-{}.old", std::process::id()));
    if out.exists() {
        // Checked empty (or forced) before anything was made; out of the way until the new
        // folder is in place.
        std::fs::rename(out, &old).map_err(io("move aside", out))?;
    }
    if let Err(source) = std::fs::rename(&tmp, out) {
        let _ = std::fs::rename(&old, out);
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(RigError::Io {
            action: "rename into place",
            path: out.to_path_buf(),
            source,
        });
    }
    if force {
        let _ = std::fs::remove_dir_all(&old);
    } else {
        let _ = std::fs::remove_dir(&old);
    }
    let mut names: Vec<String> = files
        .images
        .iter()
        .map(|(n, _)| n.to_string())
        .chain(files.bytes.iter().map(|(n, _)| n.to_string()))
        .collect();
    names.sort();
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(w: u32, h: u32, c: [f32; 4]) -> Image {
        Image::from_pixel(w, h, image::Rgba(c))
    }

    #[test]
    fn a_derived_painting_keeps_what_no_mask_covers() {
        // 4 pixels: sky, water, sunlit land, a pixel no mask covers.
        let painting = flat(4, 1, [0.8, 0.6, 0.2, 1.0]);
        let m = Masks {
            sky: vec![1.0, 0.0, 0.0, 0.0],
            water: vec![0.0, 1.0, 0.0, 0.0],
            land: vec![0.0, 0.0, 1.0, 0.0],
            sunlit: vec![0.0, 1.0, 1.0, 0.0],
        };
        let [t01, t10, t00] = derive(&painting, &m);
        for img in [&t01, &t10, &t00] {
            assert_eq!(img.get_pixel(3, 0).0, painting.get_pixel(3, 0).0);
        }
        // The noon shade leaves the sky alone and darkens the sunlit land and water.
        assert_eq!(t01.get_pixel(0, 0).0, painting.get_pixel(0, 0).0);
        assert!(t01.get_pixel(2, 0).0[0] < 0.8 * 0.66);
        // The sky has no shade: at sunset its sun and shade paintings are one.
        assert_eq!(t10.get_pixel(0, 0).0, t00.get_pixel(0, 0).0);
    }

    #[test]
    fn the_sea_sits_at_the_median_height_of_its_depths() {
        // 1 x 4, fov 90 (tan 1): rows from the top at v = 0.875, 0.625, 0.375, 0.125, so ray
        // y = 0.75, 0.25, -0.25, -0.75. The lower two are water at distances 8 and 8/3, both
        // 2 below the eye: y = -0.25 * 8 = -2, -0.75 * 8/3 = -2.
        let view = View {
            tan_v: 1.0,
            aspect: 0.25,
            width: 1,
            height: 4,
        };
        let (near, far) = (1.0, 11.0);
        let g = |d: f32| grey_of(d, near, far);
        let depth = Depth {
            greys: vec![0.0, 0.0, g(8.0), g(8.0 / 3.0)],
            width: 1,
            height: 4,
        };
        let water = [0.0, 0.0, 1.0, 1.0];
        let s = sea(&depth, &water, view, near, far).unwrap();
        assert!((s.level + 2.0).abs() < 1e-4, "{}", s.level);
        let masks = Masks {
            sky: vec![0.0; 4],
            water: water.to_vec(),
            land: vec![1.0, 1.0, 0.0, 0.0],
            sunlit: vec![1.0; 4],
        };
        let [seen, proxy] = depths(&depth, &masks, Some(&s), view, near, far);
        // The projector sees the plane where the depth said; the proxy drops the water.
        assert!((seen[2] - g(8.0)).abs() < 1e-5 && (seen[3] - g(8.0 / 3.0)).abs() < 1e-5);
        assert_eq!(proxy, vec![0.0, 0.0, 0.0, 0.0]);
    }
}
