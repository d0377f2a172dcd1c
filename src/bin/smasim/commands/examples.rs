//! `smasim examples`: the embedded example configurations.

use clap::Args;

#[derive(Debug, Args)]
pub struct ExamplesArgs {
    /// Print the TOML of this example (to start a configuration of your own)
    #[arg(value_name = "NAME")]
    pub name: Option<String>,
}

pub fn exec(args: ExamplesArgs) -> anyhow::Result<u8> {
    match args.name {
        Some(name) => {
            let ex = smasim::examples::example(&name).ok_or_else(|| {
                smasim::Error::Input(format!(
                    "no example `{name}`; known: {}",
                    smasim::examples::EXAMPLES
                        .iter()
                        .map(|e| e.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
            print!("{}", ex.text);
        }
        None => {
            for e in smasim::examples::EXAMPLES {
                println!("{:<16} {}", e.name, e.description);
            }
            eprintln!("run one with e.g. `smasim simulate --example prototype`; print its TOML with `smasim examples NAME`");
        }
    }
    Ok(0)
}
