//! `shadetree completions SHELL` and `shadetree man`: the shell's completion script and the
//! man page (roff), both generated from the one clap tree, so they list exactly the commands
//! and flags the parser takes, with the same help text.

use std::io::Write;

use clap::CommandFactory;

use super::Cli;

/// The shells `completions` writes a script for.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Shell {
    Bash,
    Zsh,
    Fish,
    Powershell,
}

/// Prints the completion script of `shell` on stdout.
pub fn completions(shell: Shell) -> u8 {
    use clap_complete::Shell as S;
    let shell = match shell {
        Shell::Bash => S::Bash,
        Shell::Zsh => S::Zsh,
        Shell::Fish => S::Fish,
        Shell::Powershell => S::PowerShell,
    };
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "shadetree", &mut out);
    emit(&out)
}

/// Prints the man page of `shadetree` as roff: the program's sections, then one section per
/// command (`shadetree gen sunset`, ...) with its synopsis, description and options.
pub fn man() -> u8 {
    match man_page() {
        Ok(out) => emit(&out),
        Err(e) => super::exit::usage(format!("the man page: {e}")),
    }
}

fn man_page() -> std::io::Result<Vec<u8>> {
    let mut cmd = Cli::command().disable_help_subcommand(true);
    cmd.build();
    let mut out = Vec::new();
    clap_mangen::Man::new(cmd.clone()).render(&mut out)?;
    let in_order = |c: &clap::Command| -> Vec<clap::Command> {
        let mut subs: Vec<clap::Command> = c.get_subcommands().cloned().collect();
        subs.reverse();
        subs
    };
    let mut stack = in_order(&cmd);
    while let Some(sub) = stack.pop() {
        let name = sub.get_bin_name().unwrap_or(sub.get_name()).to_string();
        writeln!(out, ".SH \"{}\"", name.to_uppercase().replace('-', "\\-"))?;
        let page = clap_mangen::Man::new(sub.clone());
        let mut part = Vec::new();
        page.render_synopsis_section(&mut part)?;
        page.render_description_section(&mut part)?;
        if sub.get_arguments().any(|a| !a.is_hide_set()) {
            page.render_options_section(&mut part)?;
        }
        // The command's own sections become subsections of its section.
        for line in String::from_utf8_lossy(&part).lines() {
            match line.strip_prefix(".SH ") {
                Some(title) => writeln!(out, ".SS {title}")?,
                None => writeln!(out, "{line}")?,
            }
        }
        stack.extend(in_order(&sub));
    }
    Ok(out)
}

/// Writes `bytes` to stdout (a closed pipe is the pipe guard's: the write still succeeds).
fn emit(bytes: &[u8]) -> u8 {
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(bytes).and_then(|()| stdout.flush()) {
        Ok(()) => 0,
        Err(e) => super::exit::CliError::Render(format!("stdout: {e}")).exit(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every argument of every command, as `shadetree gen sunset <input>`, that has no help.
    fn args_without_help(cmd: &clap::Command) -> Vec<String> {
        let mut missing = Vec::new();
        let mut stack = vec![(cmd.get_name().to_string(), cmd.clone())];
        while let Some((path, c)) = stack.pop() {
            for a in c.get_arguments() {
                if a.get_help().is_none() && a.get_long_help().is_none() && !a.is_hide_set() {
                    missing.push(format!("{path} {}", a.get_id()));
                }
            }
            for s in c.get_subcommands() {
                stack.push((format!("{path} {}", s.get_name()), s.clone()));
            }
        }
        missing.sort();
        missing
    }

    #[test]
    fn every_option_and_positional_has_help() {
        let mut cmd = Cli::command();
        cmd.build();
        assert_eq!(args_without_help(&cmd), Vec::<String>::new());
    }

    #[test]
    fn the_walk_finds_an_argument_without_help() {
        let cmd = clap::Command::new("x")
            .subcommand(clap::Command::new("y").arg(clap::Arg::new("bare").long("bare")));
        assert_eq!(args_without_help(&cmd), vec!["x y bare".to_string()]);
    }

    #[test]
    fn the_man_page_has_a_section_per_command() {
        let page = String::from_utf8(man_page().unwrap()).unwrap();
        for section in [
            ".SH \"SHADETREE RENDER\"",
            ".SH \"SHADETREE GEN SUNSET\"",
            ".SH \"SHADETREE FARM SLURM\"",
        ] {
            assert!(page.contains(section), "{section} missing");
        }
    }
}
