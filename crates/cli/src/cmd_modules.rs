//! `ferromol modules`: the registry, as text or JSON.

use crate::failure::CmdResult;

/// Arguments of `ferromol modules`.
#[derive(clap::Args)]
pub struct ModulesArgs {
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// Prints every module and call type.
pub fn run(args: ModulesArgs) -> CmdResult {
    let registry = ferromol_modules::registry();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&registry.to_json())?);
    } else {
        print!("{}", registry.to_text());
    }
    Ok(())
}
