//! The commands as functions: measure, compare, scale, register, transfer_landmarks, study,
//! validate, synth. Each converts its arguments, calls the one `gnathos-pipeline` function the CLI
//! calls (with the GIL released), and returns the pipeline's report serialised to Python
//! objects — the keys of the command's `--json` output.

// Python argument names follow the V/F convention of potpourri3d and pygeodesic
// (`V`, `F`, `target_V`, ...): PyO3 takes them from the Rust parameter names.
#![allow(non_snake_case)]

use std::path::{Path, PathBuf};

use gnathos_mesh::TriMesh;
use gnathos_morpho::scheme::Scheme;
use gnathos_pipeline::measure::DistanceMethod;
use gnathos_pipeline::register::{RegisterInputs, RegisterMethod};
use gnathos_pipeline::scale::{ScaleInputs, ScaleMethod, ThirdDirection};
use gnathos_pipeline::validate::{LandmarkSource, Registration, ValidateOptions};
use gnathos_pipeline::PipelineError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert;
use crate::errors::{input, warn_notes, IntoPy};
use crate::progress::Reporter;

fn distance_method(py: Python<'_>, name: &str) -> PyResult<DistanceMethod> {
    Ok(match name.trim().to_ascii_lowercase().as_str() {
        "exact" => DistanceMethod::Exact,
        "heat" => DistanceMethod::Heat,
        "graph" => DistanceMethod::Graph,
        "euclidean" => DistanceMethod::Euclidean,
        _ => {
            return Err(input(
                py,
                format!("method={name:?}: use exact, heat, graph or euclidean"),
            ))
        }
    })
}

fn optional_mesh(
    v: Option<&Bound<'_, PyAny>>,
    f: Option<&Bound<'_, PyAny>>,
    names: [&str; 2],
) -> PyResult<Option<TriMesh>> {
    match (v, f) {
        (Some(v), Some(f)) => Ok(Some(convert::mesh(v, f, names)?)),
        (None, None) => Ok(None),
        _ => Err(input(
            v.or(f).map(|o| o.py()).expect("one is given"),
            format!("give both {} and {}, or neither", names[0], names[1]),
        )),
    }
}

/// Pair lengths and local ratios of a landmark scheme on one mandible, as
/// ``gnathos measure --json`` prints them: one dict per pair and side (keys ``pair``,
/// ``side``, ``ids``, ``length``, ``geodesic``, ``euclidean``, ``local_ratio``, ...).
///
/// ``landmarks``: a landmark file path, a dict {id: (x, y, z)} or an (ids, X) pair.
/// Landmarks are snapped to the surface first (a GnathosWarning beyond ``warn_offset`` mm,
/// a GeometryError beyond ``max_offset`` mm). ``method``: exact, heat, graph, euclidean.
///
/// >>> rows = gnathos.measure(V, F, "jaw.mrk.json")              # doctest: +SKIP
/// >>> {(r["pair"][0], r["pair"][1], r["side"]): r["length"] for r in rows}  # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (V, F, landmarks, scheme = "paper31", method = "exact", warn_offset = 1.0, max_offset = 5.0))]
pub fn measure<'py>(
    py: Python<'py>,
    V: &Bound<'py, PyAny>,
    F: &Bound<'py, PyAny>,
    landmarks: &Bound<'py, PyAny>,
    scheme: &str,
    method: &str,
    warn_offset: f64,
    max_offset: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(V, F, ["V", "F"])?;
    let (set, notes) = convert::landmarks_in(landmarks, "landmarks")?;
    warn_notes(py, &notes)?;
    let method = distance_method(py, method)?;
    let context = convert::as_path(landmarks)?
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "landmarks".into());
    let measured = py
        .detach(|| {
            let scheme = Scheme::resolve(scheme, Path::new("."))?;
            gnathos_pipeline::measure::measure_set(
                &mesh,
                &set,
                &scheme,
                method,
                warn_offset,
                max_offset,
                &context,
            )
        })
        .py_err(py)?;
    warn_notes(py, &measured.notes)?;
    convert::to_python(py, &measured.measurements.pairs)
}

/// Signed closest-point distances between two surfaces, both ways, as
/// ``gnathos compare --json`` reports them (``a_to_b`` and ``b_to_a`` with ``mean``, ``sd``,
/// ``rms``, ``max``, ``p50``, ``p90``, ``p95``, ``within_tolerance`` (%), ...; ``hausdorff``),
/// plus the per-vertex distances: ``a_to_b["values"]`` (one per vertex of A) and
/// ``b_to_a["values"]`` (one per vertex of B). Signed by the other surface's outward normal
/// (positive outside) unless ``signed=False``.
///
/// >>> c = gnathos.compare(VA, FA, VB, FB)                        # doctest: +SKIP
/// >>> c["a_to_b"]["rms"], c["a_to_b"]["values"].shape            # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (VA, FA, VB, FB, tolerance = 3.0, signed = true))]
pub fn compare<'py>(
    py: Python<'py>,
    VA: &Bound<'py, PyAny>,
    FA: &Bound<'py, PyAny>,
    VB: &Bound<'py, PyAny>,
    FB: &Bound<'py, PyAny>,
    tolerance: f64,
    signed: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let a = convert::mesh(VA, FA, ["VA", "FA"])?;
    let b = convert::mesh(VB, FB, ["VB", "FB"])?;
    let (mut c, seconds) = py
        .detach(|| gnathos_pipeline::compare::compare_loaded(&a, &b, ["A", "B"], tolerance, signed))
        .py_err(py)?;
    let a_values = std::mem::take(&mut c.a_to_b.values);
    let b_values = std::mem::take(&mut c.b_to_a.values);
    let out = convert::to_python_doc(py, &c, "compare")?;
    let d = out.cast::<PyDict>()?;
    d.get_item("a_to_b")?
        .ok_or_else(|| input(py, "internal: no a_to_b"))?
        .set_item("values", convert::vector_out(py, a_values))?;
    d.get_item("b_to_a")?
        .ok_or_else(|| input(py, "internal: no b_to_a"))?
        .set_item("values", convert::vector_out(py, b_values))?;
    d.set_item("signed", signed)?;
    d.set_item("tolerance", tolerance)?;
    d.set_item("seconds", seconds)?;
    Ok(out)
}

/// Adds the mesh and landmarks of a result as ``V``, ``F``, ``landmarks``.
fn with_mesh<'py>(
    py: Python<'py>,
    out: &Bound<'py, PyAny>,
    mesh: &TriMesh,
    set: &gnathos_mesh::LandmarkSet,
) -> PyResult<()> {
    let d = out.cast::<PyDict>()?;
    d.set_item("V", convert::vertices_out(py, mesh)?)?;
    d.set_item("F", convert::faces_out(py, mesh)?)?;
    d.set_item("landmarks", convert::landmarks_out(py, set)?)?;
    Ok(())
}

/// Scales a mandible to a target (paper §4.3; ``gnathos scale``): ``method`` uniform
/// (geodesic reference lengths of ``reference_pair``), growth, similarity, affine or tps.
///
/// Landmarks (paths, dicts or (ids, X) pairs) are snapped to their meshes. Every method
/// but uniform needs ``target_landmarks``; uniform needs ``reference_length`` (mm) or the
/// target mesh ``target_V``, ``target_F`` with its landmarks. Returns the keys of
/// ``gnathos scale --json`` (``scale``, ``source_reference``, ``target_reference``,
/// ``growth``, ``landmark_rms``, ``left_out``, ``transform``, ...) plus ``V``, ``F`` (the
/// scaled mesh) and ``landmarks`` (the scaled source landmarks). Sets that do not match (a
/// landmark placed in one only, a reference or masseter side absent) are an error unless
/// ``allow_missing=True``: then what is left out is listed in ``left_out`` ({what, reason}).
///
/// >>> s = gnathos.scale(V, F, "a.json", method="similarity", target_landmarks="b.json")  # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (V, F, source_landmarks, *, method, target_landmarks = None, target_V = None, target_F = None, reference_length = None, reference_pair = ("1".to_string(), "7".to_string()), growth_third = "geometric-mean", tps_lambda = 0.0, allow_missing = false))]
pub fn scale<'py>(
    py: Python<'py>,
    V: &Bound<'py, PyAny>,
    F: &Bound<'py, PyAny>,
    source_landmarks: &Bound<'py, PyAny>,
    method: &str,
    target_landmarks: Option<&Bound<'py, PyAny>>,
    target_V: Option<&Bound<'py, PyAny>>,
    target_F: Option<&Bound<'py, PyAny>>,
    reference_length: Option<f64>,
    reference_pair: (String, String),
    growth_third: &str,
    tps_lambda: f64,
    allow_missing: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(V, F, ["V", "F"])?;
    let (source, notes) = convert::landmarks_in(source_landmarks, "source_landmarks")?;
    warn_notes(py, &notes)?;
    let target = match target_landmarks {
        Some(t) => {
            let (t, notes) = convert::landmarks_in(t, "target_landmarks")?;
            warn_notes(py, &notes)?;
            Some(t)
        }
        None => None,
    };
    let target_mesh = optional_mesh(target_V, target_F, ["target_V", "target_F"])?;
    let method = ScaleMethod::from_name(method).ok_or_else(|| {
        input(
            py,
            format!("method={method:?}: use unscaled, uniform, growth, growth-two-factor, similarity, affine or tps"),
        )
    })?;
    let third = match growth_third.trim() {
        "geometric-mean" | "geometric_mean" => ThirdDirection::GeometricMean,
        "one" => ThirdDirection::One,
        other => {
            return Err(input(
                py,
                format!("growth_third={other:?}: use geometric-mean or one"),
            ))
        }
    };
    let pair = [reference_pair.0, reference_pair.1];
    let outcome = py
        .detach(|| {
            gnathos_pipeline::scale::scale_loaded(&ScaleInputs {
                mesh: &mesh,
                source_landmarks: &source,
                target_landmarks: target.as_ref(),
                target_mesh: target_mesh.as_ref(),
                method,
                reference_length,
                reference_pair: &pair,
                growth_third: third,
                tps_lambda,
                allow_missing,
            })
        })
        .py_err(py)?;
    warn_notes(py, &outcome.notes)?;
    let out = convert::to_python_doc(py, &outcome, "scale")?;
    with_mesh(py, &out, &outcome.scaled.mesh, &outcome.scaled.landmarks)?;
    Ok(out)
}

/// Rigid registration of a mandible onto a target (``gnathos register``): ``method``
/// kabsch (on ``landmarks``, default every common one), chin-axis (the paper's protocol:
/// 1, 2, 3 in coincidence, then the rotation about the chin axis minimising 7L/7R), or icp
/// (chin-axis then trimmed point-to-plane ICP onto ``target_V``, ``target_F``).
///
/// Returns the keys of ``gnathos register --json`` (``fre``, ``tre``, ``chin_axis_angle_deg``,
/// ``icp_*``, ``transform``) plus ``V``, ``F`` (the moved mesh) and ``landmarks`` (moved).
#[pyfunction]
#[pyo3(signature = (V, F, source_landmarks, target_landmarks, *, method = "chin-axis", target_V = None, target_F = None, landmarks = None, icp_trim = 0.9, icp_iterations = 50))]
pub fn register<'py>(
    py: Python<'py>,
    V: &Bound<'py, PyAny>,
    F: &Bound<'py, PyAny>,
    source_landmarks: &Bound<'py, PyAny>,
    target_landmarks: &Bound<'py, PyAny>,
    method: &str,
    target_V: Option<&Bound<'py, PyAny>>,
    target_F: Option<&Bound<'py, PyAny>>,
    landmarks: Option<Vec<String>>,
    icp_trim: f64,
    icp_iterations: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(V, F, ["V", "F"])?;
    let (source, notes) = convert::landmarks_in(source_landmarks, "source_landmarks")?;
    warn_notes(py, &notes)?;
    let (target, notes) = convert::landmarks_in(target_landmarks, "target_landmarks")?;
    warn_notes(py, &notes)?;
    let target_mesh = optional_mesh(target_V, target_F, ["target_V", "target_F"])?;
    let method = match method.trim().replace('_', "-").as_str() {
        "kabsch" => RegisterMethod::Kabsch,
        "chin-axis" => RegisterMethod::ChinAxis,
        "icp" => RegisterMethod::Icp,
        _ => {
            return Err(input(
                py,
                format!("method={method:?}: use kabsch, chin-axis or icp"),
            ))
        }
    };
    let outcome = py
        .detach(|| {
            gnathos_pipeline::register::register_loaded(&RegisterInputs {
                mesh: &mesh,
                source_landmarks: &source,
                target_landmarks: &target,
                target_mesh: target_mesh.as_ref(),
                method,
                landmarks: landmarks.as_deref(),
                icp_trim,
                icp_iterations,
            })
        })
        .py_err(py)?;
    warn_notes(py, &outcome.notes)?;
    let out = convert::to_python_doc(py, &outcome, "register")?;
    with_mesh(py, &out, &outcome.moved, &outcome.moved_landmarks)?;
    Ok(out)
}

/// Places a template's landmarks on a new mesh (``gnathos transfer-landmarks``, the engine of
/// ``gnathos landmark`` with one template): FPFH features + RANSAC on ``samples`` area-uniform
/// samples per surface, scaled point-to-plane ICP, coherent-point-drift deformation and
/// normal-matching refinement (``no_affine=True``: the similarity only), landmarks projected
/// onto the surface. Returns the keys of ``gnathos transfer-landmarks --json``
/// (``method``, ``deformed``, ``similarity_rms``, ``final_rms``, ``deformation_rms``,
/// ``residual_rms``, ``side_check``, ``warnings``, ``landmarks``: a list of {id, position,
/// residual}, ...) plus ``positions``: {id: array([x, y, z])}.
#[pyfunction]
#[pyo3(signature = (template_V, template_F, template_landmarks, V, F, *, no_affine = false, samples = 1500, progress = None))]
pub fn transfer_landmarks<'py>(
    py: Python<'py>,
    template_V: &Bound<'py, PyAny>,
    template_F: &Bound<'py, PyAny>,
    template_landmarks: &Bound<'py, PyAny>,
    V: &Bound<'py, PyAny>,
    F: &Bound<'py, PyAny>,
    no_affine: bool,
    samples: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let template = convert::mesh(template_V, template_F, ["template_V", "template_F"])?;
    let (set, notes) = convert::landmarks_in(template_landmarks, "template_landmarks")?;
    warn_notes(py, &notes)?;
    let target = convert::mesh(V, F, ["V", "F"])?;
    let reporter = Reporter::new(progress);
    let outcome = py
        .detach(|| {
            gnathos_pipeline::transfer::transfer_loaded(
                &template,
                &set,
                &target,
                "the target mesh",
                no_affine,
                samples,
                reporter.as_dyn(),
            )
        })
        .py_err(py)?;
    let out = convert::to_python_doc(py, &outcome, "transfer-landmarks")?;
    out.cast::<PyDict>()?
        .set_item("positions", convert::landmarks_out(py, &outcome.set)?)?;
    Ok(out)
}

/// Runs a study (``gnathos study``): observer precision (SD, TEM, ICC), the reference-pair
/// choice, local and global ratio tables and summaries, asymmetry, EDMA mean forms.
/// Returns the structure of ``results.json``. With ``out`` the tables and figures are also
/// written there (as the command does). ``progress``: a callable(message, done, total).
/// ``allow_missing``: the files may lack scheme ids; the pairs needing one are skipped and
/// listed in ``skipped_pairs`` (as those of a landmark marked missing always are).
///
/// >>> r = gnathos.study("class/study.toml")                      # doctest: +SKIP
/// >>> r["reference_pair"], [s["scope"] for s in r["summaries"]]   # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (manifest, *, method = "exact", geodesic_edma = true, allow_missing = false, out = None, progress = None))]
pub fn study<'py>(
    py: Python<'py>,
    manifest: PathBuf,
    method: &str,
    geodesic_edma: bool,
    allow_missing: bool,
    out: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let method = distance_method(py, method)?;
    let reporter = Reporter::new(progress);
    let (results, notes) = py
        .detach(|| {
            let results = gnathos_pipeline::study::compute_with(
                &manifest,
                method,
                geodesic_edma,
                allow_missing,
                reporter.as_dyn(),
            )?;
            let notes = match &out {
                Some(dir) => gnathos_pipeline::study::write_outputs(&results, dir)?.1,
                None => Vec::new(),
            };
            Ok::<_, PipelineError>((results, notes))
        })
        .py_err(py)?;
    warn_notes(py, &notes)?;
    convert::to_python_doc(py, &results, "study")
}

/// Validates scaling over every ordered pair of a study's specimens (``gnathos validate``):
/// scale by each of ``methods`` (default: unscaled, uniform, growth, similarity, affine, tps;
/// ``growth-two-factor`` on request), register (``registration``: ``paper`` = the chin-axis
/// protocol, ``fit`` = each method's own pose, ``icp`` = the protocol then ICP; ``icp=True``
/// is the same as ``registration="icp"``), compare with the target. Returns what
/// ``gnathos validate --json`` prints (with its ``schema``): ``rows`` (one per pair × method:
/// max, mean, sd, rms, within_tolerance, fre, tre, loo_tre, hausdorff, scale, ...),
/// ``summary`` (per method), ``best``, ``warnings``. With ``out`` the four tables are written
/// there. ``landmarks``: consensus or truth. ``allow_missing``: partial landmark sets (each
/// row's ``left_out`` lists what that pair × method could not use).
#[pyfunction]
#[pyo3(signature = (manifest, *, methods = None, tolerance = 3.0, icp = false, landmarks = "consensus", registration = "paper", allow_missing = false, out = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn validate<'py>(
    py: Python<'py>,
    manifest: PathBuf,
    methods: Option<Vec<String>>,
    tolerance: f64,
    icp: bool,
    landmarks: &str,
    registration: &str,
    allow_missing: bool,
    out: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut options = ValidateOptions::new(manifest);
    if let Some(names) = methods {
        let mut list = Vec::new();
        for n in &names {
            let m = ScaleMethod::from_name(n).ok_or_else(|| {
                input(py, format!("methods: unknown method {n:?}; choose from unscaled, uniform, growth, growth-two-factor, similarity, affine, tps"))
            })?;
            if !list.contains(&m) {
                list.push(m);
            }
        }
        options.methods = list;
    }
    options.tolerance = tolerance;
    options.icp = icp;
    options.allow_missing = allow_missing;
    options.registration = Registration::from_name(registration).ok_or_else(|| {
        input(
            py,
            format!("registration={registration:?}: use paper, fit or icp"),
        )
    })?;
    options.landmarks = match landmarks.trim() {
        "consensus" => LandmarkSource::Consensus,
        "truth" => LandmarkSource::Truth,
        other => {
            return Err(input(
                py,
                format!("landmarks={other:?}: use consensus or truth"),
            ))
        }
    };
    let reporter = Reporter::new(progress);
    let report = py
        .detach(|| match &out {
            Some(dir) => gnathos_pipeline::validate::validate(&options, dir, reporter.as_dyn()),
            None => gnathos_pipeline::validate::validate_report(&options, reporter.as_dyn()),
        })
        .py_err(py)?;
    convert::to_python_doc(py, &report, "validate")
}

/// The ids of a landmark scheme in order ("paper31" or a scheme TOML path).
#[pyfunction]
#[pyo3(signature = (scheme = "paper31"))]
pub fn scheme_ids<'py>(py: Python<'py>, scheme: &str) -> PyResult<Bound<'py, PyList>> {
    let s = Scheme::resolve(scheme, Path::new("."))
        .map_err(PipelineError::from)
        .py_err(py)?;
    PyList::new(py, s.ids())
}

/// Writes a synthetic class (``gnathos synth``): PLY meshes, truth and observer
/// landmarks, parameters and ``study.toml``; same seed, same bytes. Returns what
/// ``gnathos synth --json`` prints (``manifest``, ``specimens``: id, mesh, vertices, faces,
/// size).
///
/// >>> c = gnathos.synth("class", seed=1, specimens=3)             # doctest: +SKIP
/// >>> r = gnathos.study(c["manifest"])                            # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (out, *, seed = None, specimens = None, observers = None, sessions = None, vertices = None, progress = None))]
pub fn synth<'py>(
    py: Python<'py>,
    out: PathBuf,
    seed: Option<u64>,
    specimens: Option<usize>,
    observers: Option<usize>,
    sessions: Option<u32>,
    vertices: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut options = gnathos_pipeline::synth::SynthOptions::new(out);
    if let Some(s) = seed {
        options.seed = s;
    }
    if let Some(n) = specimens {
        options.specimens = n;
    }
    if let Some(n) = observers {
        options.observers = n;
    }
    if let Some(n) = sessions {
        options.sessions = n;
    }
    if let Some(n) = vertices {
        options.vertices = n;
    }
    let reporter = Reporter::new(progress);
    let report = py
        .detach(|| gnathos_pipeline::synth::write_class(&options, reporter.as_dyn()))
        .py_err(py)?;
    convert::to_python_doc(py, &report, "synth")
}
