//! `gnathos demo`: the whole paper on the built-in synthetic class.

use std::path::PathBuf;

/// Arguments of `gnathos demo`.
#[derive(clap::Args)]
pub struct Args {
    /// Folder for the report and everything it shows.
    #[arg(long, default_value = "gnathos-demo")]
    pub out: PathBuf,
    /// Seed of the synthetic class (same seed, same bytes).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Runs the demo.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!(
        "the demo is not built yet (it needs the synthetic mandibles and the report); \
         meanwhile try `gnathos inspect MESH`"
    )
}
