//! `--specimen NAME|INDEX`, `--ids-in-scheme-order` and `--scheme` for the commands that
//! read landmark files without checking them against a scheme (register, scale,
//! transfer-landmarks, geodesic `FILE#ID`).

use gnathos_pipeline::inputs::FileChoice;

/// Which set of a landmark file, and how a file without ids is named.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct FileChoiceArgs {
    /// Which specimen of a multi-specimen landmark file (TPS, Morphologika, wide CSV): its
    /// name or 1-based index. Required when the file holds several.
    #[arg(long, value_name = "NAME|INDEX")]
    pub specimen: Option<String>,
    /// Name the landmarks of a file that stores no ids (TPS, Morphologika, geomorph arrays,
    /// Morpho's `S0000` names) with the scheme's ids, in file order. Without it such a file
    /// is refused: its numbers are not landmark ids.
    #[arg(long)]
    pub ids_in_scheme_order: bool,
    /// The scheme whose ids --ids-in-scheme-order assigns: `paper31` or a scheme TOML file.
    #[arg(long, value_name = "SCHEME", requires = "ids_in_scheme_order")]
    pub scheme: Option<String>,
}

impl FileChoiceArgs {
    /// The pipeline's choice; `specimen` overrides `--specimen` when given.
    pub fn choice(&self, specimen: Option<&String>) -> FileChoice {
        FileChoice {
            specimen: specimen.or(self.specimen.as_ref()).cloned(),
            ids_in_scheme_order: self.ids_in_scheme_order,
            scheme: self.scheme.clone(),
        }
    }
}
