//! [`PipelineError`]: one error type for every pipeline function, with a stable
//! [`ErrorKind`], the file it concerns and the place in that file when the underlying error
//! knows it (line, byte offset, JSON path).
//!
//! The message is complete on its own (the context of each step is prefixed, `reading the
//! source mesh: jaw.stl:line 3: ...`), so printing `error: {message}` says what went wrong,
//! where, and what was expected. `kind`, `file` and `place` repeat the machine-readable parts
//! for `--json` error objects and the Python exceptions.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Serialize;

/// What kind of failure; [`ErrorKind::as_str`] gives the stable snake_case name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorKind {
    /// The operating system could not read or write a file.
    Io,
    /// A mesh file is malformed or of an unknown type.
    MeshFormat,
    /// A landmark file is malformed or of an unknown type.
    LandmarkFormat,
    /// A transform file (4×4 JSON or TPS coefficients) is malformed.
    TransformFormat,
    /// A study manifest is malformed or inconsistent.
    Manifest,
    /// A saved study result (`results.json`) or another JSON input is malformed.
    JsonFormat,
    /// A landmark scheme is malformed, or a landmark set does not match it.
    Scheme,
    /// Frames (RAS/LPS) or units (mm/cm/m) of two inputs disagree.
    FrameOrUnits,
    /// The request itself is impossible: a bad option value, a missing input, too few
    /// landmarks, an unknown name.
    Input,
    /// The geometry defeats the computation: landmarks off the surface, degenerate fits,
    /// disconnected surfaces, non-finite results.
    Geometry,
    /// A picture, plot or report could not be drawn.
    Render,
    /// A shard part file (`gnathos study|validate --shard`) is malformed, or a set of parts
    /// given to `gnathos merge` is incomplete, duplicated or mixed.
    Part,
}

impl ErrorKind {
    /// The stable snake_case name (`io`, `mesh_format`, `landmark_format`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            ErrorKind::Io => "io",
            ErrorKind::MeshFormat => "mesh_format",
            ErrorKind::LandmarkFormat => "landmark_format",
            ErrorKind::TransformFormat => "transform_format",
            ErrorKind::Manifest => "manifest",
            ErrorKind::JsonFormat => "json_format",
            ErrorKind::Scheme => "scheme",
            ErrorKind::FrameOrUnits => "frame_or_units",
            ErrorKind::Input => "input",
            ErrorKind::Geometry => "geometry",
            ErrorKind::Render => "render",
            ErrorKind::Part => "part",
        }
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why a pipeline function failed: kind, complete message, file and place.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineError {
    kind: ErrorKind,
    message: String,
    file: Option<PathBuf>,
    place: Option<String>,
}

/// Result of the pipeline functions.
pub type Result<T, E = PipelineError> = std::result::Result<T, E>;

impl PipelineError {
    /// An error of `kind` with a complete message.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
            file: None,
            place: None,
        }
    }

    /// An impossible request ([`ErrorKind::Input`]).
    pub fn input(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Input, message)
    }

    /// A geometric failure ([`ErrorKind::Geometry`]).
    pub fn geometry(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Geometry, message)
    }

    /// An operating-system failure on `path` while `action` (e.g. `creating`).
    pub fn io(action: &str, path: &Path, error: &std::io::Error) -> Self {
        Self::new(
            ErrorKind::Io,
            format!("{action} {}: {error}", path.display()),
        )
        .with_file(path)
    }

    /// A JSON document at `path` that does not parse; `expected` says what it should be.
    pub fn json(path: &Path, error: &serde_json::Error, expected: &str) -> Self {
        Self::new(
            ErrorKind::JsonFormat,
            format!(
                "{}: line {} column {}: {error}; expected {expected}",
                path.display(),
                error.line(),
                error.column()
            ),
        )
        .with_file(path)
        .with_place(format!("line {}, column {}", error.line(), error.column()))
    }

    /// Sets the file the error concerns (kept when one is already known).
    pub fn with_file(mut self, path: impl AsRef<Path>) -> Self {
        if self.file.is_none() {
            self.file = Some(path.as_ref().to_path_buf());
        }
        self
    }

    /// Sets the place in the file (line, byte offset, JSON path).
    pub fn with_place(mut self, place: impl Into<String>) -> Self {
        self.place = Some(place.into());
        self
    }

    /// Changes the kind.
    pub fn with_kind(mut self, kind: ErrorKind) -> Self {
        self.kind = kind;
        self
    }

    /// Prefixes the message with what was being done: `context: message`.
    pub fn context(mut self, context: impl fmt::Display) -> Self {
        self.message = format!("{context}: {}", self.message);
        self
    }

    /// The stable snake_case kind name (see [`ErrorKind::as_str`]).
    pub fn kind(&self) -> &'static str {
        self.kind.as_str()
    }

    /// The kind as an enum.
    pub fn error_kind(&self) -> ErrorKind {
        self.kind
    }

    /// The complete message (the same text as `Display`).
    pub fn message(&self) -> &str {
        &self.message
    }

    /// The file the error concerns, when known.
    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
    }

    /// The place in [`PipelineError::file`] (`line 3`, `byte 84`, `line 2, column 7`,
    /// `at markups[0].controlPoints[3]`), when the underlying error knows it.
    pub fn place(&self) -> Option<String> {
        self.place.clone()
    }
}

impl fmt::Display for PipelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for PipelineError {}

/// Adds context to results whose error converts into a [`PipelineError`].
pub trait Context<T> {
    /// Prefixes the error message with `context`.
    fn context(self, context: impl fmt::Display) -> Result<T>;
    /// Prefixes the error message with the lazily built `context`.
    fn with_context<C: fmt::Display>(self, context: impl FnOnce() -> C) -> Result<T>;
}

impl<T, E: Into<PipelineError>> Context<T> for std::result::Result<T, E> {
    fn context(self, context: impl fmt::Display) -> Result<T> {
        self.map_err(|e| e.into().context(context))
    }
    fn with_context<C: fmt::Display>(self, context: impl FnOnce() -> C) -> Result<T> {
        self.map_err(|e| e.into().context(context()))
    }
}

/// `ok_or` for options with an [`ErrorKind::Input`] message.
pub(crate) trait OrInput<T> {
    /// `Some(v)` → `Ok(v)`, `None` → an input error with `message`.
    fn or_input(self, message: impl FnOnce() -> String) -> Result<T>;
}

impl<T> OrInput<T> for Option<T> {
    fn or_input(self, message: impl FnOnce() -> String) -> Result<T> {
        self.ok_or_else(|| PipelineError::input(message()))
    }
}

fn display_error(kind: ErrorKind, e: &impl fmt::Display) -> PipelineError {
    PipelineError::new(kind, e.to_string())
}

impl From<gnathos_io::ReadError> for PipelineError {
    fn from(e: gnathos_io::ReadError) -> Self {
        let kind = match e.kind {
            gnathos_io::ReadErrorKind::Io { .. } => ErrorKind::Io,
            _ => ErrorKind::MeshFormat,
        };
        let place = e.location.to_string();
        display_error(kind, &e).with_file(&e.path).with_place(place)
    }
}

impl From<gnathos_io::WriteError> for PipelineError {
    fn from(e: gnathos_io::WriteError) -> Self {
        use gnathos_io::WriteError as W;
        match &e {
            W::Io { path, .. } => display_error(ErrorKind::Io, &e).with_file(path),
            W::UnknownFormat { path } => display_error(ErrorKind::Input, &e).with_file(path),
            W::InvalidScalarName { .. } => display_error(ErrorKind::Input, &e),
            _ => display_error(ErrorKind::Geometry, &e),
        }
    }
}

impl From<gnathos_io::landmarks::LandmarkReadError> for PipelineError {
    fn from(e: gnathos_io::landmarks::LandmarkReadError) -> Self {
        use gnathos_io::landmarks::LandmarkReadError as L;
        match &e {
            L::Io { path, .. } => display_error(ErrorKind::Io, &e).with_file(path),
            L::UnknownFormat { path } | L::Empty { path, .. } => {
                display_error(ErrorKind::LandmarkFormat, &e).with_file(path)
            }
            L::Syntax { path, place, .. }
            | L::CountMismatch { path, place, .. }
            | L::CountTooLarge { path, place, .. } => display_error(ErrorKind::LandmarkFormat, &e)
                .with_file(path)
                .with_place(place.to_string()),
        }
    }
}

impl From<gnathos_io::landmarks::LandmarkWriteError> for PipelineError {
    fn from(e: gnathos_io::landmarks::LandmarkWriteError) -> Self {
        use gnathos_io::landmarks::LandmarkWriteError as L;
        match e {
            L::Unrepresentable { ref path, .. } => {
                display_error(ErrorKind::Input, &e).with_file(path)
            }
            L::Write(w) => w.into(),
        }
    }
}

impl From<gnathos_mesh::MeshError> for PipelineError {
    fn from(e: gnathos_mesh::MeshError) -> Self {
        display_error(ErrorKind::Geometry, &e)
    }
}

impl From<gnathos_geodesic::GeodesicError> for PipelineError {
    fn from(e: gnathos_geodesic::GeodesicError) -> Self {
        display_error(ErrorKind::Geometry, &e)
    }
}

impl From<gnathos_morpho::SchemeError> for PipelineError {
    fn from(e: gnathos_morpho::SchemeError) -> Self {
        use gnathos_morpho::SchemeError as S;
        match &e {
            S::Io { path, .. } => display_error(ErrorKind::Io, &e).with_file(path),
            S::Toml { path, message } => {
                let err = display_error(ErrorKind::Scheme, &e).with_file(path);
                match toml_place(message) {
                    Some(p) => err.with_place(p),
                    None => err,
                }
            }
            _ => display_error(ErrorKind::Scheme, &e),
        }
    }
}

impl From<gnathos_morpho::SnapError> for PipelineError {
    fn from(e: gnathos_morpho::SnapError) -> Self {
        use gnathos_morpho::SnapError as S;
        let kind = match &e {
            S::FrameMismatch { .. } | S::UnitsMismatch { .. } | S::ScaleMismatch { .. } => {
                ErrorKind::FrameOrUnits
            }
            _ => ErrorKind::Geometry,
        };
        display_error(kind, &e)
    }
}

impl From<gnathos_morpho::MeasureError> for PipelineError {
    fn from(e: gnathos_morpho::MeasureError) -> Self {
        use gnathos_morpho::MeasureError as M;
        match e {
            M::Snap(s) => s.into(),
            M::Geodesic { .. } => display_error(ErrorKind::Geometry, &e),
            M::BadReference { .. } => display_error(ErrorKind::Scheme, &e),
        }
    }
}

impl From<gnathos_morpho::study::StudyError> for PipelineError {
    fn from(e: gnathos_morpho::study::StudyError) -> Self {
        use gnathos_morpho::study::StudyError as S;
        match e {
            S::Io { ref path, .. } => display_error(ErrorKind::Io, &e).with_file(path),
            S::Toml {
                ref path,
                ref message,
            } => {
                let place = toml_place(message);
                let err = display_error(ErrorKind::Manifest, &e).with_file(path);
                match place {
                    Some(p) => err.with_place(p),
                    None => err,
                }
            }
            S::Invalid { ref path, .. } => display_error(ErrorKind::Manifest, &e).with_file(path),
            S::Mesh { ref path, .. } => display_error(ErrorKind::MeshFormat, &e).with_file(path),
            S::Snap(s) => s.into(),
            S::Measure(m) => m.into(),
        }
    }
}

impl From<gnathos_morpho::study::ResultsReadError> for PipelineError {
    fn from(e: gnathos_morpho::study::ResultsReadError) -> Self {
        use gnathos_morpho::study::ResultsReadError as R;
        match &e {
            R::Io { path, .. } => display_error(ErrorKind::Io, &e).with_file(path),
            R::Json {
                path, line, column, ..
            } => display_error(ErrorKind::JsonFormat, &e)
                .with_file(path)
                .with_place(format!("line {line}, column {column}")),
        }
    }
}

impl From<gnathos_morpho::predict::PredictError> for PipelineError {
    fn from(e: gnathos_morpho::predict::PredictError) -> Self {
        display_error(ErrorKind::Input, &e)
    }
}

impl From<gnathos_morpho::edma::EdmaError> for PipelineError {
    fn from(e: gnathos_morpho::edma::EdmaError) -> Self {
        display_error(ErrorKind::Geometry, &e)
    }
}

impl From<gnathos_fit::CorrespondenceError> for PipelineError {
    fn from(e: gnathos_fit::CorrespondenceError) -> Self {
        use gnathos_fit::CorrespondenceError as C;
        let kind = match &e {
            C::FrameMismatch { .. } | C::UnitsMismatch { .. } => ErrorKind::FrameOrUnits,
            _ => ErrorKind::Input,
        };
        display_error(kind, &e)
    }
}

impl From<gnathos_fit::FitError> for PipelineError {
    fn from(e: gnathos_fit::FitError) -> Self {
        match e {
            gnathos_fit::FitError::Correspondence(c) => c.into(),
            _ => display_error(ErrorKind::Geometry, &e),
        }
    }
}

impl From<gnathos_fit::TpsError> for PipelineError {
    fn from(e: gnathos_fit::TpsError) -> Self {
        use gnathos_fit::TpsError as T;
        match e {
            T::Points(f) => f.into(),
            T::Json {
                ref origin,
                line,
                column,
                ..
            } => display_error(ErrorKind::TransformFormat, &e)
                .with_file(origin)
                .with_place(format!("line {line}, column {column}")),
            T::BadLambda(_) => display_error(ErrorKind::Input, &e),
            _ => display_error(ErrorKind::Geometry, &e),
        }
    }
}

impl From<gnathos_fit::TransformError> for PipelineError {
    fn from(e: gnathos_fit::TransformError) -> Self {
        use gnathos_fit::TransformError as T;
        match e {
            T::Json {
                ref origin,
                line,
                column,
                ..
            } => display_error(ErrorKind::TransformFormat, &e)
                .with_file(origin)
                .with_place(format!("line {line}, column {column}")),
            T::InvalidMatrix { ref origin, .. } => {
                display_error(ErrorKind::TransformFormat, &e).with_file(origin)
            }
            T::Mesh(_) => display_error(ErrorKind::Geometry, &e),
        }
    }
}

impl From<gnathos_fit::ScalingError> for PipelineError {
    fn from(e: gnathos_fit::ScalingError) -> Self {
        use gnathos_fit::ScalingError as S;
        match e {
            S::MissingInput { .. } | S::BadValue { .. } => display_error(ErrorKind::Input, &e),
            S::DegenerateDirections(_) => display_error(ErrorKind::Geometry, &e),
            S::Correspondence(c) => c.into(),
            S::Fit(f) => f.into(),
            S::Tps(t) => t.into(),
            S::Transform(t) => t.into(),
        }
    }
}

impl From<gnathos_fit::IcpError> for PipelineError {
    fn from(e: gnathos_fit::IcpError) -> Self {
        let kind = match e {
            gnathos_fit::IcpError::BadOption { .. } => ErrorKind::Input,
            _ => ErrorKind::Geometry,
        };
        display_error(kind, &e)
    }
}

impl From<gnathos_fit::TransferError> for PipelineError {
    fn from(e: gnathos_fit::TransferError) -> Self {
        use gnathos_fit::TransferError as T;
        match e {
            T::Options(_) | T::NoLandmarks => display_error(ErrorKind::Input, &e),
            T::Fit(f) => f.into(),
            _ => display_error(ErrorKind::Geometry, &e),
        }
    }
}

impl From<gnathos_fit::LandmarkError> for PipelineError {
    fn from(e: gnathos_fit::LandmarkError) -> Self {
        use gnathos_fit::LandmarkError as L;
        let kind = match e {
            L::Options(_) | L::NoTemplates | L::NoLandmarks { .. } | L::MixedUnits { .. } => {
                ErrorKind::Input
            }
            _ => ErrorKind::Geometry,
        };
        display_error(kind, &e)
    }
}

impl From<gnathos_synth::SynthError> for PipelineError {
    fn from(e: gnathos_synth::SynthError) -> Self {
        let kind = match e {
            gnathos_synth::SynthError::Meshing(_) => ErrorKind::Geometry,
            _ => ErrorKind::Input,
        };
        display_error(kind, &e)
    }
}

macro_rules! render_errors {
    ($($t:ty),*) => {$(
        impl From<$t> for PipelineError {
            fn from(e: $t) -> Self {
                display_error(ErrorKind::Render, &e)
            }
        }
    )*};
}

render_errors!(
    gnathos_report::raster::RenderError,
    gnathos_report::plot::PlotError,
    gnathos_report::colormap::ColorBarError,
    gnathos_report::html::ReportError,
    gnathos_report::image::PngError
);

impl From<serde_json::Error> for PipelineError {
    fn from(e: serde_json::Error) -> Self {
        display_error(ErrorKind::JsonFormat, &e)
    }
}

impl From<std::fmt::Error> for PipelineError {
    fn from(e: std::fmt::Error) -> Self {
        display_error(ErrorKind::Input, &e)
    }
}

/// `line L, column C` from a TOML parser message (`TOML parse error at line 3, column 5`).
fn toml_place(message: &str) -> Option<String> {
    let at = message.find("line ")?;
    let rest = &message[at..];
    let end = rest.find(['\n', '|']).unwrap_or(rest.len());
    let place = rest[..end].trim().trim_end_matches(':').to_string();
    (!place.is_empty()).then_some(place)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kind_names_are_snake_case() {
        assert_eq!(ErrorKind::MeshFormat.as_str(), "mesh_format");
        assert_eq!(ErrorKind::FrameOrUnits.as_str(), "frame_or_units");
        assert_eq!(
            serde_json::to_value(ErrorKind::LandmarkFormat).unwrap(),
            "landmark_format"
        );
    }

    #[test]
    fn context_prefixes_and_keeps_file() {
        let e = PipelineError::input("bad")
            .with_file("a.ply")
            .context("reading A");
        assert_eq!(e.to_string(), "reading A: bad");
        assert_eq!(e.file(), Some(Path::new("a.ply")));
    }

    #[test]
    fn toml_place_is_found() {
        assert_eq!(
            toml_place("TOML parse error at line 3, column 5\n  |\n3 | x = \n"),
            Some("line 3, column 5".into())
        );
        assert_eq!(toml_place("no place here"), None);
    }
}
