//! `shadetree gen sunset`: a sunset control painting derived from a noon one by per-mask hue,
//! saturation and value shifts and glazes — the Photoshop step of the time-lapse paintings
//! (seed 001), where the artist paints noon once and moves colours towards evening region by
//! region ("it is better to change colours of each individual object in slightly different
//! way").
//!
//! Shifts act on the file's encoded sRGB values (what the artist sees, as Photoshop's
//! Hue/Saturation does), in the hexcone HSV model: the hue turns by `hue` degrees and wraps,
//! saturation and value are scaled by a factor (`--saturation 1.2`) or a change in percent
//! (`--value -45%`), held as `1 + saturation` and `1 + value`, and clamped to [0, 1].
//! A glaze (`--glaze #rrggbb`) then multiplies the colour by a light's colour, as a
//! transparent glaze over the paint does: a golden glaze warms every hue towards the sunset
//! light (a blue wall greys and warms, where turning its hue would only make it another blue).
//! A mask's weight is its luma times its alpha: white takes the whole shift, black none, grey
//! blends the shifted colour with the unshifted one. `--sun S.png` in a group multiplies the
//! weight by the sunlit mask S (the noon render's `sunlight` layer, or a painted one) and
//! `--shade S.png` by 1 - S, so one painting can be warmed where the sun falls and cooled in
//! the shade, region by region. Shifts apply in the order given, each to the result of the one
//! before; a shift without a mask covers the whole image. Alpha is kept.

use super::{load_image, save_png, Image, SynthError};
use crate::math::{hsv_to_rgb, linear_to_srgb, rgb_to_hsv};
use crate::types::{parse_literal, Type, Value};
use glam::Vec3;
use std::path::{Path, PathBuf};

/// One hue/saturation/value shift, over the region a mask selects.
#[derive(Clone, Debug, PartialEq)]
pub struct Shift {
    /// A grey image of the painting's size; `None` is the whole image.
    pub mask: Option<PathBuf>,
    /// Degrees added to the hue.
    pub hue: f32,
    /// Saturation is multiplied by `1 + saturation` (−1 removes all colour).
    pub saturation: f32,
    /// Value is multiplied by `1 + value` (−1 is black).
    pub value: f32,
    /// The colour is then multiplied by this one (encoded sRGB), when given.
    pub glaze: Option<Vec3>,
    /// A sunlit mask and which side of it the shift covers.
    pub light: Option<(PathBuf, Side)>,
}

/// Which part of a sunlit mask a shift covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Weight times the mask: where the sun falls.
    Sun,
    /// Weight times one minus the mask: the shade.
    Shade,
}

impl Shift {
    fn whole() -> Shift {
        Shift {
            mask: None,
            hue: 0.0,
            saturation: 0.0,
            value: 0.0,
            glaze: None,
            light: None,
        }
    }

    /// The golden light of a low sun on a sunlit colour: a little more saturated, glazed
    /// with a warm orange (the colour `palette` gives a `sunset-sun` role).
    pub fn sunset_sun() -> Shift {
        Shift {
            saturation: 0.15,
            glaze: Some(Vec3::new(1.0, 0.72, 0.45)),
            ..Shift::whole()
        }
    }

    /// The evening shade: darker, a little greyer, glazed with a cool violet (the colour
    /// `palette` gives a `sunset-shade` role).
    pub fn sunset_shade() -> Shift {
        Shift {
            saturation: -0.1,
            value: -0.3,
            glaze: Some(Vec3::new(0.75, 0.7, 1.0)),
            ..Shift::whole()
        }
    }

    /// The files this shift reads: its mask and its sunlit mask.
    pub fn files(&self) -> impl Iterator<Item = &PathBuf> {
        self.mask.iter().chain(self.light.as_ref().map(|l| &l.0))
    }

    /// `rgb` (encoded, [0, 1]) with the full shift applied.
    pub fn apply(&self, rgb: Vec3) -> Vec3 {
        let hsv = rgb_to_hsv(rgb);
        let s = (hsv.y * (1.0 + self.saturation)).clamp(0.0, 1.0);
        let v = (hsv.z * (1.0 + self.value)).clamp(0.0, 1.0);
        let c = hsv_to_rgb(Vec3::new(hsv.x + self.hue, s, v));
        self.glaze.map_or(c, |g| c * g)
    }
}

const SHIFT_SYNTAX: &str = "a shift is --mask FILE --sun|--shade SUNLIT.png --hue DEGREES \
                            --saturation FACTOR|+P% --value FACTOR|+P% --glaze #rrggbb";

/// `--glaze`'s colour, encoded sRGB.
fn glaze(value: &str) -> Result<Vec3, String> {
    match parse_literal(value, Some(Type::Color)) {
        Ok(Value::Color(c)) => Ok(c.to_array().map(linear_to_srgb).into()),
        _ => Err(format!(
            "`--glaze {value}`: give a colour, #rrggbb (the light's colour)"
        )),
    }
}

/// `--saturation` or `--value` as the change `c` the shift multiplies by `1 + c`: a factor
/// (`1.2`: times 1.2; `1` keeps it) or a signed percentage (`+20%`, `-45%`). A negative
/// bare number is the old reading (times 1 + S) and is refused with its two spellings now.
fn scale(
    flag: &str,
    value: &str,
    number: impl Fn(&str) -> Result<f32, String>,
) -> Result<f32, String> {
    if let Some(percent) = value.strip_suffix('%') {
        let p = number(percent)?;
        if p < -100.0 {
            return Err(format!("`{flag} {value}`: below -100% would go negative"));
        }
        return Ok(p / 100.0);
    }
    let factor = number(value)?;
    if factor < 0.0 {
        // Shown to four places: the old value as a decimal, not its float's digits.
        let short = |x: f64| {
            let t = format!("{x:.4}");
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        };
        let old = f64::from(factor);
        return Err(format!(
            "`{flag} {value}`: {flag} is a factor (1 keeps it, 1.2 is 20% more) or a change in \
             percent (+20%, -45%); the old reading, times 1 + ({value}), is `{flag} {}` or \
             `{flag} {}%`",
            short(1.0 + old),
            short(old * 100.0)
        ));
    }
    Ok(factor - 1.0)
}

/// Reads `--mask M --hue H --saturation S --value V` groups: each `--mask` opens a group, the
/// numbers set the open group's shift (before any `--mask` they shift the whole image).
pub fn parse_shifts(tokens: &[String]) -> Result<Vec<Shift>, String> {
    let mut shifts: Vec<Shift> = Vec::new();
    let mut it = tokens.iter();
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("`{flag}` needs a value"))?;
        if flag == "--mask" {
            shifts.push(Shift {
                mask: Some(PathBuf::from(value)),
                ..Shift::whole()
            });
            continue;
        }
        if shifts.is_empty() {
            shifts.push(Shift::whole());
        }
        let open = shifts.last_mut().expect("a group is open");
        if let Some(side) = match flag.as_str() {
            "--sun" => Some(Side::Sun),
            "--shade" => Some(Side::Shade),
            _ => None,
        } {
            if open.light.is_some() {
                return Err(format!(
                    "`{flag} {value}`: this group already has a sunlit mask; open another \
                     group with --mask"
                ));
            }
            open.light = Some((PathBuf::from(value), side));
            continue;
        }
        if flag == "--glaze" {
            open.glaze = Some(glaze(value)?);
            continue;
        }
        let number = |text: &str| -> Result<f32, String> {
            text.parse()
                .ok()
                .filter(|n: &f32| n.is_finite())
                .ok_or_else(|| format!("`{flag} {value}`: give a finite number"))
        };
        match flag.as_str() {
            "--hue" => open.hue = number(value)?,
            "--saturation" => open.saturation = scale(flag, value, number)?,
            "--value" => open.value = scale(flag, value, number)?,
            _ => return Err(format!("unknown `{flag}`; {SHIFT_SYNTAX}")),
        }
    }
    if shifts.is_empty() {
        return Err(
            "no shift given: add --hue, --saturation or --value (after --mask FILE to \
                    shift one region)"
                .into(),
        );
    }
    Ok(shifts)
}

/// The weight of each pixel of a mask: luma times alpha.
pub(crate) fn mask_weights(mask: &Image) -> Vec<f32> {
    mask.pixels()
        .map(|p| {
            let [r, g, b, a] = p.0;
            ((0.2126 * r + 0.7152 * g + 0.0722 * b) * a).clamp(0.0, 1.0)
        })
        .collect()
}

/// `img` with every shift applied in order; `weights[i]` is shift `i`'s per-pixel mask
/// (`None`: everywhere).
pub fn shift_image(img: &Image, shifts: &[(Shift, Option<Vec<f32>>)]) -> Image {
    let mut out = img.clone();
    for (shift, weights) in shifts {
        for (i, p) in out.pixels_mut().enumerate() {
            let w = weights.as_ref().map_or(1.0, |w| w[i]);
            if w <= 0.0 {
                continue;
            }
            let rgb = Vec3::new(p.0[0], p.0[1], p.0[2]);
            let c = rgb.lerp(shift.apply(rgb), w);
            p.0 = [c.x, c.y, c.z, p.0[3]];
        }
    }
    out
}

/// Reads the noon painting and the masks, writes the sunset painting atomically.
pub fn gen_sunset(input: &Path, output: &Path, shifts: &[Shift]) -> Result<(), SynthError> {
    let masks = shifts.iter().flat_map(|s| s.files()).map(PathBuf::as_path);
    crate::io::check_output_apart(output, std::iter::once(input).chain(masks))?;
    let img = load_image(input)?;
    let weights_of = |m: &PathBuf| -> Result<Vec<f32>, SynthError> {
        let mask = load_image(m)?;
        if mask.dimensions() != img.dimensions() {
            return Err(SynthError::SizeMismatch {
                path: m.clone(),
                got: mask.dimensions(),
                want: img.dimensions(),
            });
        }
        Ok(mask_weights(&mask))
    };
    let mut resolved = Vec::with_capacity(shifts.len());
    for s in shifts {
        let mut weights = s.mask.as_ref().map(weights_of).transpose()?;
        if let Some((m, side)) = &s.light {
            let lit = weights_of(m)?;
            let on = |l: f32| if *side == Side::Sun { l } else { 1.0 - l };
            let w = weights.get_or_insert_with(|| vec![1.0; lit.len()]);
            for (w, l) in w.iter_mut().zip(lit) {
                *w *= on(l);
            }
        }
        resolved.push((s.clone(), weights));
    }
    save_png(output, &shift_image(&img, &resolved))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(w: u32, h: u32, c: [f32; 4]) -> Image {
        Image::from_pixel(w, h, image::Rgba(c))
    }

    fn shift(hue: f32, saturation: f32, value: f32) -> Shift {
        Shift {
            hue,
            saturation,
            value,
            ..Shift::whole()
        }
    }

    fn close(a: [f32; 4], b: [f32; 4]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5)
    }

    // (0.8, 0.6, 0.2): v = 0.8, s = 0.6 / 0.8 = 0.75, h = 60 * (0.6 - 0.2) / 0.6 = 40 degrees.
    const ORANGE: [f32; 4] = [0.8, 0.6, 0.2, 1.0];

    #[test]
    fn no_shift_keeps_the_painting() {
        let img = flat(3, 2, ORANGE);
        let out = shift_image(&img, &[(shift(0.0, 0.0, 0.0), None)]);
        assert!(out.pixels().all(|p| close(p.0, ORANGE)));
    }

    #[test]
    fn hue_turns_towards_red() {
        // h = 40 - 30 = 10: chroma 0.6, x = 0.6 * 10/60 = 0.1, m = 0.2 -> (0.8, 0.3, 0.2).
        let out = shift_image(&flat(2, 2, ORANGE), &[(shift(-30.0, 0.0, 0.0), None)]);
        assert!(out.pixels().all(|p| close(p.0, [0.8, 0.3, 0.2, 1.0])));
    }

    #[test]
    fn value_darkens_and_saturation_scales() {
        // v = 0.8 * 0.75 = 0.6, chroma 0.45, x = 0.45 * 40/60 = 0.3, m = 0.15.
        let out = shift_image(&flat(1, 1, ORANGE), &[(shift(0.0, 0.0, -0.25), None)]);
        assert!(close(out.get_pixel(0, 0).0, [0.6, 0.45, 0.15, 1.0]));
        // s = 0.75 * (1 - 1) = 0: a grey of value 0.8.
        let out = shift_image(&flat(1, 1, ORANGE), &[(shift(0.0, -1.0, 0.0), None)]);
        assert!(close(out.get_pixel(0, 0).0, [0.8, 0.8, 0.8, 1.0]));
    }

    #[test]
    fn a_mask_limits_and_blends_the_shift() {
        let img = flat(3, 1, [0.8, 0.6, 0.2, 0.5]);
        // Left pixel white (full shift), middle half grey, right black (none).
        let weights = vec![1.0, 0.5, 0.0];
        let out = shift_image(&img, &[(shift(-30.0, 0.0, 0.0), Some(weights))]);
        assert!(close(out.get_pixel(0, 0).0, [0.8, 0.3, 0.2, 0.5]));
        assert!(close(out.get_pixel(1, 0).0, [0.8, 0.45, 0.2, 0.5]));
        assert!(close(out.get_pixel(2, 0).0, [0.8, 0.6, 0.2, 0.5]));
    }

    #[test]
    fn shifts_apply_in_order() {
        // Value first (0.6, 0.45, 0.15), then hue -30 -> h 10, chroma 0.45, x 0.075, m 0.15.
        let out = shift_image(
            &flat(1, 1, ORANGE),
            &[
                (shift(0.0, 0.0, -0.25), None),
                (shift(-30.0, 0.0, 0.0), None),
            ],
        );
        assert!(close(out.get_pixel(0, 0).0, [0.6, 0.225, 0.15, 1.0]));
    }

    #[test]
    fn mask_weight_is_luma_times_alpha() {
        let m = flat(1, 1, [1.0, 1.0, 1.0, 0.25]);
        assert!((mask_weights(&m)[0] - 0.25).abs() < 1e-6);
    }

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn groups_open_at_each_mask() {
        let got = parse_shifts(&words(
            "--value 0.8 --mask sky.png --hue -25 --saturation +30%",
        ))
        .unwrap();
        assert_eq!(
            got,
            vec![
                shift(0.0, 0.0, 0.8 - 1.0),
                Shift {
                    mask: Some("sky.png".into()),
                    ..shift(-25.0, 0.3, 0.0)
                }
            ]
        );
    }

    #[test]
    fn bad_shifts_are_refused_with_a_reason() {
        for (args, says) in [
            ("", "no shift"),
            ("--hue", "needs a value"),
            ("--hue nan", "finite"),
            ("--value -0.25", "`--value 0.75` or `--value -25%`"),
            ("--value -101%", "below -100%"),
            ("--saturation x%", "finite"),
            ("--gamma 2", "unknown `--gamma`"),
        ] {
            let e = parse_shifts(&words(args)).unwrap_err();
            assert!(e.contains(says), "{args}: {e}");
        }
    }
}
