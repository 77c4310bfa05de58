//! `shadetree info IMAGE`: a PNG's size, channels, bit depth, colour space and the text the
//! product wrote into it (version, command line, graph hash).

use std::path::Path;

use super::exit::input;

pub fn run(path: &Path) -> u8 {
    let info = match crate::io::read_png_info(path) {
        Ok(i) => i,
        Err(e) => return input(e),
    };
    println!("{}", path.display());
    println!("  size      {}x{}", info.width, info.height);
    println!("  channels  {} ({})", info.channels, info.color);
    println!("  bit depth {}", info.bit_depth);
    println!(
        "  sRGB      {}",
        info.srgb
            .map_or("no sRGB chunk".into(), |i| format!("yes ({i} intent)"))
    );
    for (key, text) in &info.text {
        let shown = crate::io::escape_line(text);
        println!("  {key}: {shown}");
    }
    0
}
