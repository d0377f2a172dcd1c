//! `smasim examples`: the embedded example configurations.

use super::common::print_json;
use clap::Args;

#[derive(Debug, Args)]
pub struct ExamplesArgs {
    /// Print the TOML of this example (to start a configuration of your own)
    #[arg(value_name = "NAME")]
    pub name: Option<String>,
    /// Print the list (or the one example, with its TOML text) as JSON on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn exec(args: ExamplesArgs) -> anyhow::Result<u8> {
    let entry = |e: &smasim::examples::Example, text: bool| {
        let mut o = serde_json::json!({ "name": e.name, "description": e.description });
        if text {
            o["toml"] = e.text.into();
        }
        o
    };
    match args.name {
        Some(name) => {
            let ex = smasim::examples::example(&name).ok_or_else(|| {
                smasim::Error::Input(smasim::examples::unknown_example_message(&name))
            })?;
            if args.json {
                print_json(&entry(ex, true))?;
            } else {
                out!("{}", ex.text);
            }
        }
        None if args.json => {
            let list: Vec<_> = smasim::examples::EXAMPLES
                .iter()
                .map(|e| entry(e, false))
                .collect();
            print_json(&serde_json::json!({ "examples": list }))?;
        }
        None => {
            let width = smasim::examples::EXAMPLES
                .iter()
                .map(|e| e.name.chars().count())
                .max()
                .unwrap_or(0);
            for e in smasim::examples::EXAMPLES {
                outln!("{:<width$}  {}", e.name, e.description);
            }
            eprintln!("run one with e.g. `smasim simulate --example prototype`; print its TOML with `smasim examples NAME`");
        }
    }
    Ok(0)
}
