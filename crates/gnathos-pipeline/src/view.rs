//! `gnathos view MESH… [--landmarks L…] [--field F] [--compare A B] [-o view.html]`: one
//! self-contained HTML page with an interactive 3D view of meshes, a distance map with its
//! colour bar, landmark labels, the exact geodesic paths of the scheme's measured pairs, a
//! superimposition toggle, and AR on phones (`<model-viewer ar>` with the metre-scaled GLB,
//! also written beside the page).
//!
//! The scene is built by [`scene`] (also used by the demo for S1 → S2): one `GltfScene` of
//! gnathos-io (metres and Y up in the node transforms, the map unlit with its `_distance`
//! attribute), and an `InteractiveView` of gnathos-report around it.

use std::path::{Path, PathBuf};

use gnathos_geodesic::exact::ExactSolver;
use gnathos_io::gltf::{GltfScene, ScenePart, ScenePath};
use gnathos_mesh::{LandmarkSet, SurfacePoint, TriMesh};
use gnathos_morpho::scheme::{Scheme, Side};
use gnathos_report::view::InteractiveView;
use gnathos_report::{colors_for, ColorBar, ColorMap};
use serde::Serialize;

use crate::error::{PipelineError, Result};
use crate::inputs::{load_landmarks, load_mesh, shown, LoadOptions};
use crate::progress::Progress;

/// What to show.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewOptions {
    /// Meshes shown as they are (lit), one part each, named by file stem.
    pub meshes: Vec<PathBuf>,
    /// Landmark files, matched to the meshes in order (then to `--compare`'s A).
    pub landmarks: Vec<PathBuf>,
    /// A mesh with a per-vertex field (the `distance` scalar written by `compare --colored`,
    /// or its only scalar), shown as a colour map with its colour bar.
    pub field: Option<PathBuf>,
    /// Compare A to B: A coloured by its distance to B, B as the superimposition target.
    pub compare: Option<(PathBuf, PathBuf)>,
    /// Signed distances for `compare` (diverging map); default unsigned (the paper's Figure 9).
    pub signed: bool,
    /// Landmark scheme whose measured pairs get geodesic paths (`paper31` or a TOML file).
    pub scheme: String,
    /// Draw the geodesic paths of the measured pairs.
    pub paths: bool,
    /// The page to write; the GLB goes beside it as `<stem>.glb`.
    pub output: PathBuf,
    /// Page title (default from the inputs).
    pub title: Option<String>,
}

impl ViewOptions {
    /// Defaults: no inputs yet, paper31 paths, `view.html`.
    pub fn new(output: impl Into<PathBuf>) -> Self {
        ViewOptions {
            meshes: Vec::new(),
            landmarks: Vec::new(),
            field: None,
            compare: None,
            signed: false,
            scheme: "paper31".into(),
            paths: true,
            output: output.into(),
            title: None,
        }
    }
}

/// One part of the scene, as `gnathos view --json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewPart {
    /// Node name in the GLB.
    pub name: String,
    /// Its role: `mesh`, `map` or `target`.
    pub role: String,
    /// Vertices.
    pub vertices: usize,
    /// Triangles.
    pub faces: usize,
    /// Landmarks drawn on it.
    pub landmarks: usize,
    /// Geodesic paths drawn on it.
    pub paths: usize,
}

/// What `gnathos view --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewReport {
    /// The page written.
    pub output: String,
    /// The GLB written beside it (metres, Y up; the one AR opens).
    pub glb: String,
    /// Parts of the scene.
    pub parts: Vec<ViewPart>,
    /// Colour map range `[low, high]` (mm) when a map is shown.
    pub map_range: Option<[f64; 2]>,
    /// Size of the page, bytes.
    pub html_bytes: usize,
    /// Size of the GLB, bytes.
    pub glb_bytes: usize,
    /// Lines for the user (warnings).
    pub notes: Vec<String>,
}

/// A colour-mapped part: the mesh, one value per vertex, and the map.
#[derive(Debug, Clone)]
pub struct MapPart<'a> {
    /// Node name.
    pub name: String,
    /// The mesh.
    pub mesh: &'a TriMesh,
    /// One value per vertex (mm).
    pub values: Vec<f64>,
    /// Diverging (signed) or sequential map.
    pub signed: bool,
    /// Colour bar title.
    pub title: String,
}

/// A scene to build: meshes with their landmarks and paths, at most one colour-mapped part,
/// at most one superimposition target.
#[derive(Debug, Clone, Default)]
pub struct SceneSpec<'a> {
    /// Page title.
    pub title: String,
    /// The colour-mapped part, with its landmarks and paths.
    pub map: Option<(MapPart<'a>, Option<LandmarkSet>, Vec<ScenePath>)>,
    /// The superimposition target (drawn translucent; the map part goes over it).
    pub target: Option<(String, &'a TriMesh)>,
    /// Other meshes (lit), with landmarks and paths.
    pub meshes: Vec<(String, &'a TriMesh, Option<LandmarkSet>, Vec<ScenePath>)>,
}

/// Builds the GLB and the interactive view of a scene.
pub fn scene(spec: &SceneSpec<'_>) -> Result<(Vec<u8>, InteractiveView, Option<[f64; 2]>)> {
    let mut gltf = GltfScene::new();
    let mut layers: Vec<(String, String)> = Vec::new();
    let mut bar = None;
    let mut mapped;
    let mut map_name = None;
    if let Some((map, set, paths)) = &spec.map {
        if map.values.len() != map.mesh.vertex_count() {
            return Err(PipelineError::input(format!(
                "{}: {} values for {} vertices",
                map.name,
                map.values.len(),
                map.mesh.vertex_count()
            )));
        }
        let finite = map.values.iter().copied().filter(|v| v.is_finite());
        let (cmap, range) = if map.signed {
            let (lo, hi) = finite.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
            (ColorMap::Diverging, (lo, hi))
        } else {
            (
                ColorMap::Sequential,
                (0.0, finite.fold(0.0f64, |m, v| m.max(v.abs()))),
            )
        };
        let shown_values: Vec<f64> = if map.signed {
            map.values.clone()
        } else {
            map.values.iter().map(|v| v.abs()).collect()
        };
        mapped = map.mesh.clone();
        mapped.clear_scalars();
        mapped.set_colors(Some(colors_for(&shown_values, cmap, range)))?;
        mapped.set_scalar("distance", shown_values)?;
        let b = ColorBar::new(cmap, range, map.title.clone());
        let shown_range = cmap.display_range(range);
        bar = Some((b, [shown_range.0, shown_range.1]));
        map_name = Some(map.name.clone());
        let mut part = ScenePart::new(map.name.clone(), &mapped).unlit();
        if let Some(set) = set {
            part = part.with_landmarks(set);
        }
        for p in paths {
            part = part.with_path(p.clone());
        }
        // `mapped` lives until the end of this function; the scene borrows it below.
        gltf.push(part);
        layers.push((map.name.clone(), format!("{} (colour map)", map.name)));
    }
    for (name, mesh, set, paths) in &spec.meshes {
        let mut part = ScenePart::new(name.clone(), mesh).with_color([225, 215, 195, 255]);
        part.vertex_colors = mesh.colors().is_some();
        if let Some(set) = set {
            part = part.with_landmarks(set);
        }
        for p in paths {
            part = part.with_path(p.clone());
        }
        gltf.push(part);
        layers.push((name.clone(), name.clone()));
    }
    if let Some((name, mesh)) = &spec.target {
        let mut part = ScenePart::new(name.clone(), mesh).with_color([140, 165, 200, 120]);
        part.vertex_colors = false;
        part.scalars = false;
        gltf.push(part);
        layers.push((name.clone(), format!("{name} (target)")));
    }
    if gltf.parts.is_empty() {
        return Err(PipelineError::input(
            "nothing to show: give meshes, --field F or --compare A B",
        ));
    }
    let glb = gltf.to_glb()?;
    let mut view = InteractiveView::new(spec.title.clone(), glb.clone());
    let target_name = spec.target.as_ref().map(|(n, _)| n.clone());
    for (node, label) in &layers {
        let visible = Some(node) != target_name.as_ref();
        view.layer(node.clone(), label.clone(), visible);
    }
    let others: Vec<&str> = spec.meshes.iter().map(|(n, ..)| n.as_str()).collect();
    if let Some(m) = &map_name {
        let mut shown: Vec<&str> = vec![m.as_str()];
        shown.extend(others.iter().copied());
        view.preset("Distance map", &shown, false);
        if let Some(t) = &target_name {
            view.preset("Superimposition", &[m.as_str(), t.as_str()], true);
        }
    }
    let mut range = None;
    if let (Some((b, r)), Some(m)) = (&bar, &map_name) {
        view.color_bar(b, m.clone(), "distance")?;
        range = Some(*r);
    }
    Ok((glb, view, range))
}

/// Colours of the paths, one per pair (dark, readable over the green → red map).
const PATH_COLORS: [[u8; 3]; 6] = [
    [20, 40, 120],
    [90, 20, 110],
    [10, 10, 10],
    [0, 90, 100],
    [110, 50, 0],
    [60, 60, 60],
];

/// The exact geodesic path of every measured pair of `scheme` (both sides) whose landmarks
/// `set` has, on `mesh` (landmarks snapped to the surface first). Names `path 1-7L`.
pub fn geodesic_paths(
    mesh: &TriMesh,
    set: &LandmarkSet,
    scheme: &Scheme,
    context: &str,
    progress: &dyn Progress,
) -> Result<(Vec<ScenePath>, Vec<String>)> {
    let snapped = crate::inputs::snap(mesh, set, context)?;
    let mut notes = snapped.warning_notes(context);
    let (paths, more) = geodesic_paths_at(mesh, &snapped.points, scheme, context, progress);
    notes.extend(more);
    Ok((paths, notes))
}

/// [`geodesic_paths`] between surface points already on `mesh` (a pair that cannot be traced
/// is left out with a note).
pub fn geodesic_paths_at(
    mesh: &TriMesh,
    points: &[(String, SurfacePoint)],
    scheme: &Scheme,
    context: &str,
    progress: &dyn Progress,
) -> (Vec<ScenePath>, Vec<String>) {
    let at = |id: &str| points.iter().find(|(i, _)| i == id).map(|(_, p)| *p);
    let solver = ExactSolver::new(mesh);
    let mut jobs = Vec::new();
    for (k, pair) in scheme.pairs.iter().enumerate() {
        for side in Side::BOTH {
            if let Some([a, b]) = scheme.pair_ids(pair, side) {
                if !jobs
                    .iter()
                    .any(|(_, x, y): &(usize, String, String)| *x == a && *y == b)
                {
                    jobs.push((k, a, b));
                }
            }
        }
    }
    progress.set_len(jobs.len() as u64);
    // Pairs sharing an end are traced from one propagation from that end (the end in more
    // pairs first), the groups in parallel; paths come back in job order, each from a to b.
    use rayon::prelude::*;
    let mut count = std::collections::HashMap::new();
    for (_, a, b) in &jobs {
        *count.entry(a.as_str()).or_insert(0usize) += 1;
        *count.entry(b.as_str()).or_insert(0usize) += 1;
    }
    // (source id, [(job index, target id, reversed)])
    type Group<'a> = (&'a str, Vec<(usize, &'a str, bool)>);
    let mut groups: Vec<Group<'_>> = Vec::new();
    for (j, (_, a, b)) in jobs.iter().enumerate() {
        let (src, dst, rev) = if count[b.as_str()] > count[a.as_str()] {
            (b.as_str(), a.as_str(), true)
        } else {
            (a.as_str(), b.as_str(), false)
        };
        match groups.iter_mut().find(|g| g.0 == src) {
            Some(g) => g.1.push((j, dst, rev)),
            None => groups.push((src, vec![(j, dst, rev)])),
        }
    }
    type Traced = (
        usize,
        std::result::Result<Vec<gnathos_mesh::nalgebra::Point3<f64>>, String>,
    );
    let traced: Vec<Vec<Traced>> = groups
        .par_iter()
        .map(|(src, members)| {
            let Some(ps) = at(src) else {
                return Vec::new();
            };
            let members: Vec<(usize, SurfacePoint, bool)> = members
                .iter()
                .filter_map(|&(j, dst, rev)| Some((j, at(dst)?, rev)))
                .collect();
            let targets: Vec<SurfacePoint> = members.iter().map(|m| m.1).collect();
            let found = gnathos_geodesic::path::paths_from(&solver, &ps, &targets);
            members
                .iter()
                .zip(found)
                .map(|(&(j, _, rev), p)| {
                    progress.inc(1);
                    let (_, a, b) = &jobs[j];
                    let p = p
                        .map(|p| {
                            let mut pts = p.points;
                            if rev {
                                pts.reverse();
                            }
                            pts
                        })
                        .map_err(|e| format!("warning: {context}: no geodesic path {a}-{b}: {e}"));
                    (j, p)
                })
                .collect()
        })
        .collect();
    let mut traced: Vec<Traced> = traced.into_iter().flatten().collect();
    traced.sort_by_key(|t| t.0);
    let traced = traced.into_iter().map(|(j, p)| {
        let (k, a, b) = &jobs[j];
        Some(p.map(|points| ScenePath {
            name: format!("path {a}-{b}"),
            points,
            color: PATH_COLORS[k % PATH_COLORS.len()],
        }))
    });
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for t in traced.flatten() {
        match t {
            Ok(p) => out.push(p),
            Err(n) => notes.push(n),
        }
    }
    progress.finish();
    (out, notes)
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mesh".into())
}

/// Reads the inputs, computes the comparison and the paths, writes the page and the GLB.
pub fn view(options: &ViewOptions, progress: &dyn Progress) -> Result<ViewReport> {
    if options.meshes.is_empty() && options.field.is_none() && options.compare.is_none() {
        return Err(PipelineError::input(
            "nothing to show: give MESH files, --field F or --compare A B",
        ));
    }
    let scheme = Scheme::resolve(&options.scheme, Path::new("."))?;
    let mut notes = Vec::new();
    let stages = 3;
    progress.stage(1, stages, "reading meshes and landmarks");
    let meshes: Vec<(String, TriMesh)> = options
        .meshes
        .iter()
        .map(|p| Ok((stem(p), load_mesh(p, "a mesh")?)))
        .collect::<Result<_>>()?;
    let compare = match &options.compare {
        Some((a, b)) => Some((
            stem(a),
            load_mesh(a, "--compare A")?,
            stem(b),
            load_mesh(b, "--compare B")?,
        )),
        None => None,
    };
    let field = match &options.field {
        Some(f) => {
            let file = gnathos_io::read_mesh(f)
                .map_err(|e| PipelineError::from(e).context("reading --field"))?;
            Some((stem(f), file.mesh))
        }
        None => None,
    };
    // Landmark files: the meshes in order, then the compared A, then the field mesh.
    let mut targets_for_landmarks: Vec<&TriMesh> = meshes.iter().map(|(_, m)| m).collect();
    if let Some((_, a, _, _)) = &compare {
        targets_for_landmarks.push(a);
    }
    if let Some((_, m)) = &field {
        targets_for_landmarks.push(m);
    }
    if options.landmarks.len() > targets_for_landmarks.len() {
        return Err(PipelineError::input(format!(
            "{} landmark files for {} meshes: give at most one per mesh, in the same order",
            options.landmarks.len(),
            targets_for_landmarks.len()
        )));
    }
    let mut sets: Vec<Option<LandmarkSet>> = vec![None; targets_for_landmarks.len()];
    for (i, path) in options.landmarks.iter().enumerate() {
        let loaded = load_landmarks(
            path,
            Some(targets_for_landmarks[i]),
            None,
            &LoadOptions {
                role: Some("--landmarks".into()),
                ..LoadOptions::default()
            },
        )?;
        notes.extend(loaded.notes);
        sets[i] = Some(loaded.set);
    }
    progress.stage(2, stages, "comparing surfaces and tracing geodesic paths");
    let mut paths: Vec<Vec<ScenePath>> = vec![Vec::new(); targets_for_landmarks.len()];
    if options.paths {
        for (i, set) in sets.iter().enumerate() {
            if let Some(set) = set {
                let context = options.landmarks[i].display().to_string();
                let (p, n) =
                    geodesic_paths(targets_for_landmarks[i], set, &scheme, &context, progress)?;
                paths[i] = p;
                notes.extend(n);
            }
        }
    }
    let mut parts = Vec::new();
    let mut spec = SceneSpec {
        title: options.title.clone().unwrap_or_default(),
        ..SceneSpec::default()
    };
    let nm = meshes.len();
    if let Some((an, a, bn, b)) = &compare {
        let c = gnathos_fit::compare_meshes(
            a,
            b,
            &gnathos_fit::CompareOptions {
                tolerance: 3.0,
                signed: options.signed,
            },
        );
        let title = if options.signed {
            "Signed distance"
        } else {
            "Distance"
        };
        spec.map = Some((
            MapPart {
                name: format!("{an}_to_{bn}"),
                mesh: a,
                values: c.a_to_b.values.clone(),
                signed: options.signed,
                title: format!("{title} to {bn}"),
            },
            sets[nm].clone(),
            std::mem::take(&mut paths[nm]),
        ));
        spec.target = Some((bn.clone(), b));
        if spec.title.is_empty() {
            spec.title = format!("{an} compared with {bn}");
        }
    } else if let Some((fname, fmesh)) = &field {
        let k = nm + usize::from(compare.is_some());
        let values = fmesh
            .scalar("distance")
            .map(|v| v.to_vec())
            .or_else(|| fmesh.scalars().first().map(|s| s.values.clone()));
        match values {
            Some(values) => {
                let signed = values.iter().any(|v| *v < 0.0);
                spec.map = Some((
                    MapPart {
                        name: fname.clone(),
                        mesh: fmesh,
                        values,
                        signed,
                        title: if signed {
                            "Signed distance".into()
                        } else {
                            "Distance".into()
                        },
                    },
                    sets[k].clone(),
                    std::mem::take(&mut paths[k]),
                ));
            }
            None => {
                notes.push(format!(
                    "warning: {}: no scalar field; shown with its own colours, without a colour bar",
                    shown(options.field.as_ref().expect("field given"))
                ));
                spec.meshes.push((
                    fname.clone(),
                    fmesh,
                    sets[k].clone(),
                    std::mem::take(&mut paths[k]),
                ));
            }
        }
        if spec.title.is_empty() {
            spec.title = format!("{fname}: colour map");
        }
    }
    for (i, (name, mesh)) in meshes.iter().enumerate() {
        spec.meshes.push((
            name.clone(),
            mesh,
            sets[i].clone(),
            std::mem::take(&mut paths[i]),
        ));
    }
    if spec.title.is_empty() {
        spec.title = meshes
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(", ");
    }
    if let Some((m, set, p)) = &spec.map {
        parts.push(ViewPart {
            name: m.name.clone(),
            role: "map".into(),
            vertices: m.mesh.vertex_count(),
            faces: m.mesh.face_count(),
            landmarks: set.as_ref().map_or(0, |s| {
                s.landmarks.iter().filter(|l| l.position.is_some()).count()
            }),
            paths: p.len(),
        });
    }
    for (name, mesh, set, p) in &spec.meshes {
        parts.push(ViewPart {
            name: name.clone(),
            role: "mesh".into(),
            vertices: mesh.vertex_count(),
            faces: mesh.face_count(),
            landmarks: set.as_ref().map_or(0, |s| {
                s.landmarks.iter().filter(|l| l.position.is_some()).count()
            }),
            paths: p.len(),
        });
    }
    if let Some((name, mesh)) = &spec.target {
        parts.push(ViewPart {
            name: name.clone(),
            role: "target".into(),
            vertices: mesh.vertex_count(),
            faces: mesh.face_count(),
            landmarks: 0,
            paths: 0,
        });
    }
    progress.stage(3, stages, "writing the page and the GLB");
    let (glb, mut view, map_range) = scene(&spec)?;
    let glb_path = options.output.with_extension("glb");
    let glb_name = glb_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "view.glb".into());
    view.download_name(glb_name);
    let html = view.to_html()?;
    gnathos_io::write_atomic(&glb_path, &glb)?;
    gnathos_io::write_atomic(&options.output, html.as_bytes())?;
    Ok(ViewReport {
        output: shown(&options.output),
        glb: shown(&glb_path),
        parts,
        map_range,
        html_bytes: html.len(),
        glb_bytes: glb.len(),
        notes,
    })
}
