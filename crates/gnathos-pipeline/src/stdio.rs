//! `-` as a path: standard input and output, handed over by the caller.
//!
//! The pipeline never touches the process's streams itself. A caller that accepts `-` (the
//! `gnathos` command) reads standard input to its end and gives the bytes here with
//! [`provide_input`] before calling a pipeline function; every reader of a mesh or landmark
//! file then takes `-` from those bytes ([`crate::inputs::load_mesh`],
//! [`crate::inputs::load_landmarks`]). An output path `-` is encoded in the format given to
//! [`set_output_format`] and kept in memory; the caller takes it with [`take_output`] and
//! writes it to standard output. This is the one piece of process-wide state in the crate;
//! callers that never pass `-` (the Python package) never see it.
//!
//! Formats: a stream has no extension, so its format is named (`stl`, `ply`, `obj`, `off`,
//! `glb` for meshes; `json`, `mrk-json`, `fcsv`, `csv`, `csv-wide`, `pts`, `morphologika`,
//! `tps` for landmarks). Landmark JSON on standard input without a named format is
//! recognised by its first character (gnathos JSON or Slicer markups by content).

use std::path::Path;
use std::sync::Mutex;

use gnathos_io::landmarks::{
    detect_format, format_landmarks, parse_landmarks, LandmarkFormat, NamedLandmarkSet,
};
use gnathos_io::{MeshFormat, WriteOptions};
use gnathos_mesh::TriMesh;

use crate::error::{ErrorKind, PipelineError, Result};

/// The name standard input and output go by in messages and reports.
pub const STDIN_NAME: &str = "<stdin>";

#[derive(Default)]
struct Streams {
    input: Option<Vec<u8>>,
    input_format: Option<String>,
    output_format: Option<String>,
    output: Option<Vec<u8>>,
}

static STREAMS: Mutex<Streams> = Mutex::new(Streams {
    input: None,
    input_format: None,
    output_format: None,
    output: None,
});

fn streams() -> std::sync::MutexGuard<'static, Streams> {
    // A panic elsewhere cannot leave the plain data here inconsistent.
    STREAMS.lock().unwrap_or_else(|e| e.into_inner())
}

/// `-`: standard input or output instead of a file.
pub fn is_stream(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Gives the pipeline the bytes of standard input and their format's name (`--format`), for
/// every input path `-` of the next call.
pub fn provide_input(bytes: Vec<u8>, format: Option<&str>) {
    let mut s = streams();
    s.input = Some(bytes);
    s.input_format = format.map(str::to_string);
}

/// The format (by name) an output path `-` is written in.
pub fn set_output_format(format: Option<&str>) {
    streams().output_format = format.map(str::to_string);
}

/// The encoded output of a path `-`, once (None when nothing went to `-`).
pub fn take_output() -> Option<Vec<u8>> {
    streams().output.take()
}

fn input_bytes(what: &str) -> Result<(Vec<u8>, Option<String>)> {
    let s = streams();
    match &s.input {
        Some(b) => Ok((b.clone(), s.input_format.clone())),
        None => Err(PipelineError::input(format!(
            "{what} is `-` but standard input was not provided to the pipeline"
        ))),
    }
}

fn mesh_format(name: Option<&str>, direction: &str) -> Result<MeshFormat> {
    let name = name.ok_or_else(|| {
        PipelineError::input(format!(
            "a mesh on standard {direction} (`-`) has no extension: give its format (--format stl|ply|obj|off|glb)"
        ))
    })?;
    name.parse::<MeshFormat>().map_err(|_| {
        PipelineError::input(format!(
            "--format {name} is not a mesh format, but the mesh is on standard {direction} (`-`): give stl, ply, obj, off or glb"
        ))
    })
}

fn landmark_format(name: Option<&str>, direction: &str) -> Result<Option<LandmarkFormat>> {
    match name {
        None => Ok(None),
        Some(name) => LandmarkFormat::from_name(name).map(Some).ok_or_else(|| {
            PipelineError::input(format!(
                "--format {name} is not a landmark format, but the landmark file is on standard {direction} (`-`): give json, mrk-json, fcsv, csv, csv-wide, pts, morphologika or tps"
            ))
        }),
    }
}

/// Reads the mesh on standard input (see [`provide_input`]).
pub fn read_mesh_input() -> Result<gnathos_io::MeshFile> {
    let (bytes, format) = input_bytes("a mesh")?;
    let format = mesh_format(format.as_deref(), "input")?;
    Ok(gnathos_io::read_mesh_bytes(
        &bytes,
        format,
        Path::new(STDIN_NAME),
    )?)
}

/// The landmark format of the text on standard input: the named one, else JSON recognised
/// by its first character (gnathos or Slicer markups, by content).
pub fn input_landmark_format(text: &str) -> Result<LandmarkFormat> {
    let named = {
        let s = streams();
        s.input_format.clone()
    };
    if let Some(f) = landmark_format(named.as_deref(), "input")? {
        return Ok(f);
    }
    let body = text.trim_start_matches('\u{feff}').trim_start();
    if body.starts_with('{') {
        if let Some(f) = detect_format(Path::new("stdin.json"), body) {
            return Ok(f);
        }
    }
    Err(PipelineError::input(
        "a landmark file on standard input (`-`) has no extension: give its format (--format json|mrk-json|fcsv|csv|csv-wide|pts|morphologika|tps)",
    ))
}

/// Reads every landmark set on standard input (see [`provide_input`]).
pub fn read_landmarks_input() -> Result<(Vec<NamedLandmarkSet>, LandmarkFormat)> {
    let (bytes, _) = input_bytes("a landmark file")?;
    let name = Path::new(STDIN_NAME);
    let text = String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        PipelineError::new(
            ErrorKind::LandmarkFormat,
            format!("{STDIN_NAME}: expected UTF-8 text, found an invalid byte at offset {offset}"),
        )
        .with_file(name)
        .with_place(format!("byte {offset}"))
    })?;
    let format = input_landmark_format(&text)?;
    Ok((parse_landmarks(&text, format, name)?, format))
}

fn keep_output(bytes: Vec<u8>) -> Result<()> {
    let mut s = streams();
    if s.output.is_some() {
        return Err(PipelineError::input(
            "only one output can be standard output (`-`)",
        ));
    }
    s.output = Some(bytes);
    Ok(())
}

/// Writes a mesh to `path` atomically, or keeps it for standard output when `path` is `-`
/// (in the format named by [`set_output_format`]; `opts.format` and the extension otherwise).
pub fn write_mesh(path: &Path, mesh: &TriMesh, opts: &WriteOptions) -> Result<()> {
    if !is_stream(path) {
        gnathos_io::write_mesh(path, mesh, opts)?;
        return Ok(());
    }
    let named = streams().output_format.clone();
    let format = match (named, opts.format) {
        (Some(name), _) => mesh_format(Some(&name), "output")?,
        (None, Some(f)) => f,
        (None, None) => mesh_format(None, "output")?,
    };
    if format == MeshFormat::Gltf {
        return Err(PipelineError::input(
            "a .gltf needs a companion .bin file and cannot go to standard output: use --format glb",
        ));
    }
    keep_output(gnathos_io::encode_mesh(mesh, format, opts)?)
}

/// The landmark format an output path is written in: for `-` the one named by
/// [`set_output_format`] (`default` when none is named), else `default`.
pub fn output_landmark_format(path: &Path, default: LandmarkFormat) -> Result<LandmarkFormat> {
    if !is_stream(path) {
        return Ok(default);
    }
    let named = streams().output_format.clone();
    Ok(landmark_format(named.as_deref(), "output")?.unwrap_or(default))
}

/// The landmark format `path` is written in: its extension's, or for `-` the one named by
/// [`set_output_format`] (gnathos JSON when none is named); None when the name tells none.
pub fn landmark_output_format(path: &Path) -> Result<Option<LandmarkFormat>> {
    if is_stream(path) {
        return output_landmark_format(path, LandmarkFormat::GnathosJson).map(Some);
    }
    Ok(LandmarkFormat::from_path(path))
}

/// Writes landmark sets to `path` atomically, or keeps them for standard output when `path`
/// is `-`.
pub fn write_landmarks(
    path: &Path,
    sets: &[NamedLandmarkSet],
    format: LandmarkFormat,
) -> Result<()> {
    if !is_stream(path) {
        gnathos_io::landmarks::write_landmarks(path, sets, format)?;
        return Ok(());
    }
    let text = format_landmarks(sets, format).map_err(|problem| {
        PipelineError::new(
            ErrorKind::LandmarkFormat,
            format!("cannot write standard output: {problem}"),
        )
    })?;
    keep_output(text.into_bytes())
}

/// Writes bytes (a transform, a CSV) to `path` atomically, or keeps them for standard output
/// when `path` is `-`.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    if !is_stream(path) {
        gnathos_io::write_atomic(path, bytes)?;
        return Ok(());
    }
    keep_output(bytes.to_vec())
}
