//! Multi-file outputs that are complete or visibly incomplete (issue 17): the output folder is
//! checked before any computing ([`prepare_output_dir`]: created, writable, leftovers of killed
//! runs removed, the old `manifest.json` deleted), and `manifest.json` is written last
//! ([`write_manifest`]) listing every file with its size and SHA-256. A folder without a
//! `manifest.json`, or whose files do not match it, holds an interrupted run.

use std::path::{Path, PathBuf};

use serde::Serialize;
use sha2::{Digest, Sha256};

use crate::error::{PipelineError, Result};

/// The manifest's name inside an output folder.
pub const MANIFEST: &str = "manifest.json";

/// Makes `dir` ready before the first expensive step: creates it, proves it writable (a
/// probe file created and removed), removes `.tmp-PID` files of dead writers and the previous
/// `manifest.json` (so a run killed from here on leaves a folder without a manifest).
/// Returns the stale temp files removed.
pub fn prepare_output_dir(dir: &Path) -> Result<Vec<PathBuf>> {
    if dir.exists() && !dir.is_dir() {
        return Err(PipelineError::input(format!(
            "output folder {} exists and is not a folder; give a folder path (it is created when missing)",
            dir.display()
        ))
        .with_file(dir));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| PipelineError::io("cannot create the output folder", dir, &e))?;
    let probe = dir.join(format!(".gnathos-probe-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .map_err(|e| PipelineError::io("cannot write into the output folder", dir, &e))?;
    let _ = std::fs::remove_file(&probe);
    let removed = gnathos_io::remove_stale_temp_files(dir)?;
    let manifest = dir.join(MANIFEST);
    if manifest.exists() {
        std::fs::remove_file(&manifest)
            .map_err(|e| PipelineError::io("cannot remove the old", &manifest, &e))?;
    }
    Ok(removed)
}

/// Checks, before any computing, that an output file can be written: its folder exists and
/// takes new files (a probe file created and removed) and the path is not a folder. `flag`
/// names the option in the message (`--out`). `-` (standard output) and `None` pass.
pub fn check_output_file(path: Option<&Path>, flag: &str) -> Result<()> {
    let Some(path) = path else {
        return Ok(());
    };
    if crate::stdio::is_stream(path) {
        return Ok(());
    }
    if path.is_dir() {
        return Err(PipelineError::input(format!(
            "{flag} {} is a folder: give a file path",
            path.display()
        ))
        .with_file(path));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(PipelineError::input(format!(
            "{flag} {}: the folder {} does not exist (or is not a folder): create it first",
            path.display(),
            parent.display()
        ))
        .with_file(path));
    }
    let probe = parent.join(format!(".gnathos-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| {
        PipelineError::io(
            &format!("{flag}: cannot write into the folder of"),
            path,
            &e,
        )
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Checks, before any computing, that every named output file can be written
/// ([`check_output_file`]).
pub fn check_output_files(outputs: &[(&str, Option<&Path>)]) -> Result<()> {
    for (flag, path) in outputs {
        check_output_file(*path, flag)?;
    }
    Ok(())
}

/// One file of an output folder as `manifest.json` lists it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ManifestEntry {
    /// Path relative to the folder, `/`-separated.
    pub path: String,
    /// Size in bytes.
    pub bytes: u64,
    /// SHA-256 of the content, lowercase hex.
    pub sha256: String,
    /// The schema of a JSON file: its own `"schema"` key, or for the files that are bare
    /// arrays (kept so for the scripts that read them) the name in [`ARRAY_SCHEMAS`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub schema: Option<String>,
}

/// Output files that are top-level JSON arrays (as they have been since they were first
/// written, so scripts indexing them keep working) and the schema `manifest.json` records
/// for each: a reader checks the manifest entry instead of a key in the file.
pub const ARRAY_SCHEMAS: [(&str, &str); 3] = [
    ("validation.json", "gnathos/validation-rows/1"),
    ("summary.json", "gnathos/validation-summary/1"),
    ("table2.json", "gnathos/table2/1"),
];

/// The schema of a JSON output file (see [`ManifestEntry::schema`]).
fn schema_of(name: &str, bytes: &[u8]) -> Option<String> {
    if !name.ends_with(".json") {
        return None;
    }
    if let Some((_, schema)) = ARRAY_SCHEMAS.iter().find(|(n, _)| *n == name) {
        return Some((*schema).to_string());
    }
    #[derive(serde::Deserialize)]
    struct Head {
        schema: Option<String>,
    }
    serde_json::from_slice::<Head>(bytes).ok()?.schema
}

/// The `manifest.json` of an output folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct OutputManifest {
    /// `gnathos/manifest/1`.
    pub schema: String,
    /// The command that wrote the folder (`study`, `demo`, `validate`).
    pub command: String,
    /// Every file written, sorted by path (the manifest itself excluded).
    pub files: Vec<ManifestEntry>,
}

/// SHA-256 of `bytes` as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in digest {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// Writes `dir/manifest.json` last, listing every regular file under `dir` (recursively,
/// hidden files and the manifest excluded) with its size and SHA-256.
pub fn write_manifest(dir: &Path, command: &str) -> Result<OutputManifest> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries =
            std::fs::read_dir(&d).map_err(|e| PipelineError::io("cannot list", &d, &e))?;
        for entry in entries {
            let entry = entry.map_err(|e| PipelineError::io("cannot list", &d, &e))?;
            let path = entry.path();
            let name = entry.file_name();
            let name = name.to_string_lossy();
            if name.starts_with('.') {
                continue;
            }
            let kind = entry
                .file_type()
                .map_err(|e| PipelineError::io("cannot inspect", &path, &e))?;
            if kind.is_dir() {
                stack.push(path);
                continue;
            }
            if !kind.is_file() || (d == dir && name == MANIFEST) {
                continue;
            }
            let bytes =
                std::fs::read(&path).map_err(|e| PipelineError::io("cannot read", &path, &e))?;
            let rel = path
                .strip_prefix(dir)
                .unwrap_or(&path)
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join("/");
            files.push(ManifestEntry {
                path: rel,
                bytes: bytes.len() as u64,
                sha256: sha256_hex(&bytes),
                schema: schema_of(&name, &bytes),
            });
        }
    }
    files.sort_by(|a, b| a.path.cmp(&b.path));
    let manifest = OutputManifest {
        schema: "gnathos/manifest/1".into(),
        command: command.into(),
        files,
    };
    let text = serde_json::to_string_pretty(&manifest)
        .map_err(|e| PipelineError::input(format!("cannot encode {MANIFEST}: {e}")))?;
    gnathos_io::write_atomic(&dir.join(MANIFEST), format!("{text}\n").as_bytes())?;
    Ok(manifest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_manifest_carries_the_schema_of_json_files_arrays_included() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("validation.json"), b"[{\"method\": \"tps\"}]\n").unwrap();
        std::fs::write(
            d.join("results.json"),
            b"{\"schema\": \"gnathos/study/1\", \"x\": 1}\n",
        )
        .unwrap();
        std::fs::write(d.join("other.json"), b"[1, 2]\n").unwrap();
        std::fs::write(d.join("summary.csv"), b"a,b\n").unwrap();
        let m = write_manifest(d, "validate").unwrap();
        let schema = |p: &str| m.files.iter().find(|f| f.path == p).unwrap().schema.clone();
        assert_eq!(
            schema("validation.json").as_deref(),
            Some("gnathos/validation-rows/1")
        );
        assert_eq!(schema("results.json").as_deref(), Some("gnathos/study/1"));
        assert_eq!(schema("other.json"), None);
        assert_eq!(schema("summary.csv"), None);
        // The file itself keeps its shape: still a bare array.
        let text = std::fs::read_to_string(d.join("manifest.json")).unwrap();
        assert!(
            text.contains("\"schema\": \"gnathos/validation-rows/1\""),
            "{text}"
        );
        assert!(std::fs::read_to_string(d.join("validation.json"))
            .unwrap()
            .starts_with('['));
    }
}
