//! `shadetree preview SCENE [--graph FILE] [--set NAME=VALUE]... [--port N] [--host H]`: a
//! local page that re-renders whenever a file the scene uses changes (the scene, its graphs,
//! imports, presets and textures) or a control on the page moves, progressively, pushing each
//! pass over server-sent events. A scene that fails shows its diagnostics on the page and the
//! last good image dimmed; the next good save recovers.
//!
//! One job per file: `scene` (load everything afresh, the focus graph with the page's
//! choices), `params` (the signature as controls, presets), `passes` (progressive render),
//! `session` (the queue and the worker), `events` (server-sent events), `watch` (files),
//! `http` and `server` (the page's routes).

use super::exit::usage;
mod clock;
mod edits;
mod events;
/// Public for the fuzz targets, which read arbitrary bytes as a request.
pub mod http;
pub(super) mod params;
mod passes;
mod scene;
mod server;
mod session;
mod watch;

use std::io::Write;
use std::net::{IpAddr, SocketAddr, TcpListener};
use std::path::PathBuf;
use std::sync::Arc;

use server::Origin;
use session::Session;

/// Flags of `preview`.
#[derive(clap::Args, Clone, Debug)]
pub struct PreviewArgs {
    /// A recipe .toml or a glTF (.gltf/.glb)
    pub scene: PathBuf,
    /// One .shade graph (or preset, or JSON graph) for every material; the page's controls
    /// work on it (default: the recipe's first graph, else the built-in one)
    #[arg(long)]
    pub graph: Option<PathBuf>,
    #[command(flatten)]
    pub sets: crate::cli::flags::SetArgs,
    #[command(flatten)]
    pub allow: crate::cli::flags::PathArgs,
    /// Port to serve on (0: any free port; the address is printed)
    #[arg(long, default_value_t = 8737)]
    pub port: u16,
    /// Address to bind; the default serves only this machine
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    #[command(flatten)]
    pub size: crate::cli::flags::SizeArgs,
    /// The time shown follows the wall clock: the scene's animation is one day (UTC midnight
    /// to midnight), or one `--day`
    #[arg(long)]
    pub clock: bool,
    /// With --clock: the day's length in seconds (the animation plays once per day)
    #[arg(long, value_name = "SECONDS", requires = "clock")]
    pub day: Option<f64>,
}

impl PreviewArgs {
    /// The files named on the command line (their folders may be read).
    pub fn files(&self) -> Vec<PathBuf> {
        std::iter::once(self.scene.clone())
            .chain(self.graph.clone())
            .collect()
    }
}

pub fn run(args: &PreviewArgs) -> u8 {
    let sets = match args.sets.pairs() {
        Ok(s) => s,
        Err(e) => return e.exit(),
    };
    if let Some(day) = args.day.filter(|d| !(d.is_finite() && *d >= 0.1)) {
        return usage(format!(
            "--day {day}: a day lasts a positive number of seconds, at least 0.1"
        ));
    }
    let addr = SocketAddr::new(args.host, args.port);
    let listener = match TcpListener::bind(addr) {
        Ok(l) => l,
        Err(e) if e.kind() == std::io::ErrorKind::AddrInUse => {
            return usage(format!(
                "port {} on {} is in use (another preview?); pick another with --port, or --port 0 for any free one",
                args.port, args.host
            ))
        }
        Err(e) => return usage(format!("cannot listen on {addr}: {e}")),
    };
    let bound = match listener.local_addr() {
        Ok(a) => a,
        Err(e) => return usage(format!("cannot listen on {addr}: {e}")),
    };
    let spec = scene::Spec {
        scene: args.scene.clone(),
        graph: args.graph.clone(),
        sets,
        env: args.allow.env(args.graph.as_deref(), &args.scene),
        width: args.size.width,
        height: args.size.height,
        spp: args.size.spp,
    };
    let (session, tasks) = Session::new(spec);
    let s = session.clone();
    let watch = match watch::Watch::start(move || {
        s.request(passes::Change::Reload);
    }) {
        Ok(w) => w,
        Err(e) => {
            crate::cli::colour::eprint_error(&e.to_string());
            return 3;
        }
    };
    let worker = session.clone();
    std::thread::spawn(move || worker.work(tasks, Box::new(move |f| watch.follow(f))));
    if args.clock {
        session.set_clock(Some(args.day.unwrap_or(clock::REAL_DAY)));
    }
    // The clock's ticks, for as long as the process runs.
    let ticked = session.clone();
    std::thread::spawn(move || loop {
        std::thread::sleep(clock::TICK);
        ticked.tick();
    });
    session.request(passes::Change::Reload);
    println!("preview: http://{bound}/");
    let _ = std::io::stdout().flush();
    server::serve(listener, session, Arc::new(origin_of(bound)));
    0
}

/// The names a page may use for this server.
fn origin_of(bound: SocketAddr) -> Origin {
    let port = bound.port();
    let mut hosts = vec![format!("{bound}")];
    if bound.ip().is_loopback() {
        hosts.push(format!("localhost:{port}"));
        hosts.push(format!("127.0.0.1:{port}"));
    }
    Origin { hosts }
}
