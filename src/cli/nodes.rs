//! `shadetree nodes [NAME]`: the node reference, generated from the registry.

use crate::graph::reference::reference;
use crate::graph::{did_you_mean, node_names, signature};
use crate::nodes;

pub fn run(name: Option<&str>) -> u8 {
    match name {
        None => {
            let mut cat = "";
            for d in nodes::registry() {
                if d.category != cat {
                    cat = d.category;
                    println!("\n{cat}");
                }
                println!("  {:<18} {}", d.name, d.summary);
                println!(
                    "  {:<18} {}",
                    "",
                    signature(d).trim_start_matches("usage: ")
                );
            }
            0
        }
        Some(n) => match nodes::find(n) {
            Some(d) => {
                print!("{}", reference(d));
                0
            }
            None => {
                let hint = did_you_mean(n, node_names())
                    .map(|s| format!("; {s}"))
                    .unwrap_or_default();
                crate::cli::colour::eprint_error(&format!("no node `{n}`{hint}"));
                1
            }
        },
    }
}
