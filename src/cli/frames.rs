//! `render` and `swatch` hand their job to the job's frame loop ([`crate::job::Job::run`]):
//! the flags read into a [`Request`](crate::job::Request), notes and progress to the terminal.

use std::path::Path;

use crate::job::{FrameRange, Job};

use super::exit::{code, CliError};
use super::progress::Terminal;
use super::render::{job_of, request, RenderArgs};

/// `shadetree render SCENE [flags]`.
pub fn render(scene: &Path, args: &RenderArgs) -> u8 {
    code(job_of(scene, args).and_then(|job| run_job(&job, args, "render")))
}

/// Renders the frames of `job` this call asks for and writes their outputs; `command` names
/// the command in the inputs' digest. Returns the exit code.
pub(crate) fn run(job: &Job, args: &RenderArgs, command: &str) -> u8 {
    code(run_job(job, args, command))
}

fn run_job(job: &Job, args: &RenderArgs, command: &str) -> Result<(), CliError> {
    let req = request(args, command)?;
    let report = Terminal { quiet: args.quiet };
    Ok(job.run(&req, &report)?)
}

/// The frame sequence of a job for these flags (see [`Job::sequence`]).
pub(crate) fn sequence_of(job: &Job, args: &RenderArgs) -> Result<Option<FrameRange>, CliError> {
    Ok(job.sequence(&request(args, "render")?)?)
}
