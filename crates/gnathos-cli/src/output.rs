//! Printing helpers shared by the subcommands: results on stdout (every write checked, so a
//! closed pipe or a full disk is an error the caller sees, never a panic), JSON documents with
//! their `schema`, notes and progress on stderr.

use std::fmt;
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::Instant;

use serde::Serialize;

/// A write to standard output failed: the reader closed the pipe (`gnathos … | head -1`,
/// ended quietly with exit 0 by `main`) or the device is full (`> /dev/full`, exit 1).
#[derive(Debug)]
pub struct StdoutError(pub std::io::Error);

impl fmt::Display for StdoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "writing to standard output: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

impl StdoutError {
    /// The reader of stdout went away (not a failure of the command).
    pub fn is_broken_pipe(&self) -> bool {
        self.0.kind() == std::io::ErrorKind::BrokenPipe
    }
}

/// Set when a command's output file is `-`: standard output carries that file, so the
/// printed results (text or `--json`) go to stderr.
static RESULTS_TO_STDERR: AtomicBool = AtomicBool::new(false);

/// True when standard output carries an output file (`-o -`) and results go to stderr.
pub fn results_to_stderr() -> bool {
    RESULTS_TO_STDERR.load(Ordering::Relaxed)
}

/// Writes formatted text on stdout (stderr when stdout carries an output file); [`outln!`]
/// calls it.
pub fn write_stdout(args: fmt::Arguments<'_>) -> Result<(), StdoutError> {
    if results_to_stderr() {
        // stderr gone: nothing left to tell.
        let _ = std::io::stderr().lock().write_fmt(args);
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    out.write_fmt(args).map_err(StdoutError)
}

/// `-` on a command line: checks that at most one input (`inputs`: flag and path) and one
/// output is `-`, reads standard input for the pipeline when an input is `-` (its format
/// named by `input_format`), and sends the printed results to stderr when an output is `-`
/// (written in `output_format`; [`finish_streams`] writes it once the command is done).
pub fn streams(
    inputs: &[(&str, Option<&std::path::Path>)],
    outputs: &[(&str, Option<&std::path::Path>)],
    input_format: Option<&str>,
    output_format: Option<&str>,
) -> anyhow::Result<()> {
    let dashes = |list: &[(&str, Option<&std::path::Path>)]| -> Vec<String> {
        list.iter()
            .filter(|(_, p)| p.is_some_and(|p| p.as_os_str() == "-"))
            .map(|(flag, _)| flag.to_string())
            .collect()
    };
    let ins = dashes(inputs);
    if ins.len() > 1 {
        anyhow::bail!(
            "only one input can be standard input (`-`), but {} are: give the others as files",
            ins.join(" and ")
        );
    }
    let outs = dashes(outputs);
    if outs.len() > 1 {
        anyhow::bail!(
            "only one output can be standard output (`-`), but {} are: give the others as files",
            outs.join(" and ")
        );
    }
    if !ins.is_empty() {
        if std::io::stdin().is_terminal() {
            anyhow::bail!(
                "{} is `-` (standard input), but standard input is a terminal: pipe a file in (`cat FILE | gnathos ...`) or give its path",
                ins[0]
            );
        }
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut bytes)
            .map_err(|e| anyhow::anyhow!("reading standard input ({}): {e}", ins[0]))?;
        gnathos_pipeline::stdio::provide_input(bytes, input_format);
    }
    if !outs.is_empty() {
        gnathos_pipeline::stdio::set_output_format(output_format);
        RESULTS_TO_STDERR.store(true, Ordering::Relaxed);
    }
    Ok(())
}

/// Writes the output kept for `-` (if any) to standard output; `main` calls it after a
/// command succeeded.
pub fn finish_streams() -> Result<(), StdoutError> {
    match gnathos_pipeline::stdio::take_output() {
        Some(bytes) => write_stdout_bytes(&bytes),
        None => Ok(()),
    }
}

/// Writes raw bytes (a mesh) on stdout.
pub fn write_stdout_bytes(bytes: &[u8]) -> Result<(), StdoutError> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(StdoutError)
}

/// Reads all of standard input when `path` is `-` (the input is a stream, not a file).
pub fn read_stdin_if_dash(path: &std::path::Path) -> anyhow::Result<Option<Vec<u8>>> {
    if path.as_os_str() != "-" {
        return Ok(None);
    }
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut bytes)
        .map_err(|e| anyhow::anyhow!("reading standard input: {e}"))?;
    Ok(Some(bytes))
}

/// Flushes stdout (called once at the end, so buffered output cannot fail silently).
pub fn flush_stdout() -> Result<(), StdoutError> {
    std::io::stdout().lock().flush().map_err(StdoutError)
}

/// `println!` whose write error returns from the calling function (as an [`StdoutError`]
/// converted by `?`) instead of panicking.
macro_rules! outln {
    () => {
        $crate::output::write_stdout(format_args!("\n"))?
    };
    ($($arg:tt)*) => {
        $crate::output::write_stdout(format_args!("{}\n", format_args!($($arg)*)))?
    };
}
pub(crate) use outln;

/// A failure whose `--json` report is already on stdout (e.g. `landmarks check` finding
/// problems): the exit code is 1 and the message goes to stderr, with no second JSON document.
#[derive(Debug)]
pub struct Reported(pub String);

impl fmt::Display for Reported {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Reported {}

static COMMAND: OnceLock<String> = OnceLock::new();

/// Records the subcommand's name for the `schema` of JSON documents (`gnathos/<command>/1`).
pub fn set_command(name: &str) {
    let _ = COMMAND.set(name.to_string());
}

/// The schema name of this command's JSON documents: `gnathos/<command>/1`.
pub fn schema() -> String {
    format!(
        "gnathos/{}/1",
        COMMAND.get().map(String::as_str).unwrap_or("gnathos")
    )
}

#[derive(Serialize)]
struct WithSchema<'a, T: Serialize> {
    schema: String,
    #[serde(flatten)]
    value: &'a T,
}

/// Prints `value` as pretty JSON on stdout (keys in the order of the struct), with
/// `"schema": "gnathos/<command>/1"` first.
pub fn print_json<T: Serialize>(value: &T) -> anyhow::Result<()> {
    let with = WithSchema {
        schema: schema(),
        value,
    };
    // Only maps take a `schema` key; a bare list is printed as it is.
    let s = match serde_json::to_string_pretty(&with) {
        Ok(s) => s,
        Err(_) => serde_json::to_string_pretty(value)?,
    };
    outln!("{s}");
    Ok(())
}

/// Prints `value` as pretty JSON on stdout with every object's keys sorted (the form of the
/// commands whose JSON was always built as a `serde_json::Value`: compare, consensus, predict).
pub fn print_json_sorted<T: Serialize>(value: &T) -> anyhow::Result<()> {
    let mut v = serde_json::to_value(value)?;
    if let serde_json::Value::Object(map) = &mut v {
        map.insert("schema".into(), serde_json::Value::String(schema()));
    }
    let s = serde_json::to_string_pretty(&v)?;
    outln!("{s}");
    Ok(())
}

/// Prints the lines a pipeline function left for the user on stderr.
pub fn print_notes(notes: &[String]) {
    let mut err = std::io::stderr().lock();
    for n in notes {
        // stderr gone: nothing left to tell.
        let _ = writeln!(err, "{n}");
    }
}

/// A spinner with the elapsed time on stderr while one long pipeline call runs (`compare`,
/// `scale`, `register`), when stderr is a terminal and not `quiet`; cleared when dropped.
pub struct Spinner(Option<indicatif::ProgressBar>);

impl Spinner {
    /// Starts the spinner with `message` (nothing when quiet or stderr is not a terminal).
    pub fn start(message: &str, quiet: bool) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Spinner(None);
        }
        let bar = indicatif::ProgressBar::new_spinner();
        bar.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {msg} {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
        );
        bar.set_message(message.to_string());
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
        Spinner(Some(bar))
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        if let Some(bar) = self.0.take() {
            bar.finish_and_clear();
        }
    }
}

/// [`gnathos_pipeline::Progress`] on stderr: a `[i/n] stage (t s)` line per stage when there
/// are several stages, an indicatif bar when a stage counts steps; nothing when `quiet`.
pub struct CliProgress {
    quiet: bool,
    start: Instant,
    message: Mutex<String>,
    bar: Mutex<Option<indicatif::ProgressBar>>,
}

impl CliProgress {
    /// Progress shown unless `quiet` or stderr is not a terminal (logs and pipes stay clean).
    pub fn new(quiet: bool) -> Self {
        Self {
            quiet: quiet || !std::io::stderr().is_terminal(),
            start: Instant::now(),
            message: Mutex::new(String::new()),
            bar: Mutex::new(None),
        }
    }
}

impl gnathos_pipeline::Progress for CliProgress {
    fn stage(&self, index: usize, count: usize, message: &str) {
        if self.quiet {
            return;
        }
        if count > 1 {
            // A closed stderr only loses the progress line.
            let _ = writeln!(
                std::io::stderr().lock(),
                "[{index}/{count}] {message} ({:.1} s)",
                self.start.elapsed().as_secs_f64()
            );
        }
        if let Ok(mut m) = self.message.lock() {
            *m = message.to_string();
        }
    }

    fn set_len(&self, steps: u64) {
        if self.quiet {
            return;
        }
        let bar = indicatif::ProgressBar::new(steps);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{msg:28} [{bar:30}] {pos}/{len} {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        if let Ok(m) = self.message.lock() {
            bar.set_message(m.clone());
        }
        if let Ok(mut b) = self.bar.lock() {
            if let Some(old) = b.replace(bar) {
                old.finish_and_clear();
            }
        }
    }

    fn inc(&self, steps: u64) {
        if let Ok(b) = self.bar.lock() {
            if let Some(bar) = b.as_ref() {
                bar.inc(steps);
            }
        }
    }

    fn finish(&self) {
        if let Ok(mut b) = self.bar.lock() {
            if let Some(bar) = b.take() {
                bar.finish_and_clear();
            }
        }
    }
}
