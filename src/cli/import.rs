//! `shadetree import maya SCENE.ma [-o OUT.shade | -o DIR/] [--material NAME]... [--strict]
//! [--scene]`

use super::exit::{bad_input, bad_usage, CliError};
use super::input::report;
use crate::import::maya::stage::{self, Staged};
use crate::import::maya::{self, Request, Shader};
use crate::io::escape_line;
use crate::lang::Severity;
use std::path::{Path, PathBuf};

#[derive(clap::Subcommand)]
pub enum Import {
    /// Maya ASCII (.ma): one shader per material, with its network upstream of the colour
    Maya {
        /// The Maya ASCII scene (.ma)
        scene: PathBuf,
        /// A .shade file (every material in it) or a folder ending in `/` (one file per
        /// material); default: print to stdout
        #[arg(short = 'o', long = "out")]
        out: Option<PathBuf>,
        /// Import only this material (repeatable)
        #[arg(long = "material", value_name = "NAME")]
        material: Vec<String>,
        /// Treat every warning as an error
        #[arg(long)]
        strict: bool,
        /// Also the scene's meshes, camera and lights: `scene.toml` (and `scene.obj`) beside
        /// the shaders, in the folder -o names
        #[arg(long = "scene")]
        with_scene: bool,
    },
}

impl Import {
    pub fn scene(&self) -> &PathBuf {
        match self {
            Import::Maya { scene, .. } => scene,
        }
    }
}

pub fn run(cmd: &Import) -> Result<(), CliError> {
    let Import::Maya {
        scene,
        out,
        material,
        strict,
        with_scene: stage,
    } = cmd;
    let to_dir = out
        .as_ref()
        .is_some_and(|o| o.to_string_lossy().ends_with('/') || o.is_dir());
    let out_dir = match out {
        Some(o) if to_dir => o.clone(),
        Some(o) => crate::io::folder(o),
        None => PathBuf::from("."),
    };
    if *stage && !to_dir {
        return Err(bad_usage(
            "--scene writes a folder (the shaders, scene.toml and scene.obj): give -o DIR/",
        ));
    }
    // An output that cannot be replaced is a usage error, found before any work.
    if let Some(o) = out.as_ref().filter(|_| !to_dir) {
        crate::io::check_output_apart(o, [scene.as_path()]).map_err(bad_usage)?;
    }
    let req = Request {
        scene,
        materials: material,
        out_dir: &out_dir,
        stage: *stage,
    };
    let mut result = maya::import(&req).map_err(bad_input)?;
    if *strict {
        for d in &mut result.diagnostics.0 {
            d.severity = Severity::Error;
        }
    }
    if report(&result.diagnostics, &result.sources) {
        return Err(CliError::Diagnosed);
    }
    if result.shaders.is_empty() && result.staged.is_none() {
        return Err(bad_input(format!(
            "`{}` has no material the importer can convert",
            scene.display()
        )));
    }
    match out {
        None => {
            let texts: Vec<&str> = result.shaders.iter().map(|s| s.text.as_str()).collect();
            print!("{}", texts.join("\n"));
        }
        Some(_) if to_dir => write_each(&out_dir, &result.shaders, result.staged.as_ref())?,
        Some(o) => {
            let dir = crate::io::folder(o);
            std::fs::create_dir_all(&dir)
                .map_err(|e| bad_input(format!("cannot create `{}`: {e}", dir.display())))?;
            write(o, &join(&result.shaders))?;
        }
    }
    let names: Vec<_> = result
        .shaders
        .iter()
        .map(|s| escape_line(&s.material))
        .collect();
    eprintln!(
        "imported {} material{}: {}",
        names.len(),
        if names.len() == 1 { "" } else { "s" },
        names.join(", ")
    );
    Ok(())
}

fn join(shaders: &[Shader]) -> String {
    shaders
        .iter()
        .map(|s| s.text.as_str())
        .collect::<Vec<_>>()
        .join("\n")
}

fn write_each(dir: &Path, shaders: &[Shader], staged: Option<&Staged>) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| bad_input(format!("cannot create `{}`: {e}", dir.display())))?;
    let mut files: Vec<(PathBuf, &str)> = shaders
        .iter()
        .map(|s| (dir.join(format!("{}.shade", s.name)), s.text.as_str()))
        .collect();
    if let Some(st) = staged {
        files.push((dir.join(SCENE_RECIPE), st.recipe.as_str()));
        if let Some(obj) = &st.obj {
            files.push((dir.join(stage::OBJ_NAME), obj.as_str()));
        }
    }
    // Every file checked before the first is written, so a refusal leaves nothing half done.
    for (path, _) in &files {
        crate::io::check_output(path).map_err(bad_usage)?;
    }
    for (path, text) in &files {
        write(path, text)?;
    }
    if let Some(st) = staged {
        eprintln!(
            "wrote {}{}: shadetree render {} -o scene.png",
            SCENE_RECIPE,
            if st.obj.is_some() {
                " and scene.obj"
            } else {
                ""
            },
            dir.join(SCENE_RECIPE).display()
        );
    }
    Ok(())
}

/// The recipe `--scene` writes beside the shaders.
const SCENE_RECIPE: &str = "scene.toml";

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    crate::io::write_atomic(path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| CliError::Render(e.to_string()))
}
