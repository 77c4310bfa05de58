//! `shadetree rig PAINTING --depth DEPTH [--masks DIR] -o DIR`: a folder that turns a painting
//! into a moving painting (the recipe, the four control paintings, the graphs and `make.sh`);
//! the work is `synth::rig`'s.

use std::path::PathBuf;

use crate::synth::{rig, RigRequest};

/// `shadetree rig`'s arguments.
#[derive(clap::Args, Debug)]
pub struct RigArgs {
    /// The painting (PNG/JPEG): the noon sunlit control painting, T11
    pub painting: PathBuf,
    /// Its depth, of the painting's size: grey, white near and black far (8- or 16-bit PNG,
    /// 16-bit kept as more precise depth; grey JPEG; EXR). Alpha only when opaque
    #[arg(long)]
    pub depth: PathBuf,
    /// A folder of grey masks of the painting's size, each optional: sky.png, water.png,
    /// land.png (default: neither sky nor water), sunlit.png (default: everywhere)
    #[arg(long, value_name = "DIR")]
    pub masks: Option<PathBuf>,
    /// The folder to write the rig into (new or empty, unless --force)
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: PathBuf,
    /// Replace a folder that is not empty
    #[arg(long)]
    pub force: bool,
    /// The distance along the view of depth grey 1 (white)
    #[arg(long, default_value_t = 2.0)]
    pub near: f32,
    /// The distance along the view of depth grey 0 (black: the sky)
    #[arg(long, default_value_t = 60.0)]
    pub far: f32,
    /// The painting's vertical field of view, degrees
    #[arg(long, default_value_t = 40.0)]
    pub fov: f32,
    /// Frames from noon (the first) to sunset (the last)
    #[arg(long, default_value_t = 48)]
    pub frames: u32,
    /// Where the sun sets, seen from the painter
    #[arg(long, value_enum, default_value_t = Side::Left)]
    pub sunset: Side,
}

/// A side of the painting.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Side {
    /// The sun goes down on the left: its light travels to the right
    Left,
    /// The sun goes down on the right
    Right,
}

impl RigArgs {
    /// The files named on the command line (the masks folder's files are read under it).
    pub fn files(&self) -> Vec<PathBuf> {
        let mut f = vec![self.painting.clone(), self.depth.clone()];
        f.extend(self.masks.iter().map(|m| m.join("sky.png")));
        f
    }
}

pub fn run(a: &RigArgs) -> u8 {
    let request = RigRequest {
        painting: a.painting.clone(),
        depth: a.depth.clone(),
        masks: a.masks.clone(),
        out: a.out.clone(),
        force: a.force,
        near: a.near,
        far: a.far,
        fov: a.fov,
        frames: a.frames,
        sunset_left: matches!(a.sunset, Side::Left),
    };
    match rig(&request) {
        Ok(files) => {
            println!("wrote {}: {}", a.out.display(), files.join(", "));
            println!(
                "render and composite it: sh {}",
                a.out.join("make.sh").display()
            );
            0
        }
        Err(e) => {
            crate::cli::colour::eprint_error(&format!("rig: {e}"));
            if e.is_usage() {
                2
            } else {
                1
            }
        }
    }
}
