//! Automatic landmarks: several templates (meshes with landmarks) registered onto a target
//! mesh in any pose, deformed onto it, and their landmark predictions combined.
//!
//! Per template (after ALPACA / MALPACA, Porto et al. 2021, Zhang et al. 2022):
//!
//! 1. **Samples.** Both surfaces are reduced to about `registration_points` area-uniform samples
//!    with normals ([`cloud`]).
//! 2. **Global alignment, no initial pose.** FPFH descriptors ([`features`], radius a multiple of
//!    each cloud's own voxel, so they are scale-free) are matched template → target and
//!    target → template; RANSAC over those matches ([`ransac`]) proposes similarities, scale
//!    hinted by the ratio of the RMS radii (a rotation-invariant number; no principal axes are
//!    used).
//! 3. **Similarity refinement.** Symmetric trimmed point-to-plane ICP with scale
//!    ([`scaled_icp`]) on each of the best hypotheses (a short run), then a full run on the one
//!    with the lowest symmetric RMS.
//! 4. **Deformation.** Non-rigid Coherent Point Drift of the template samples onto the target
//!    samples ([`deform`]); each template landmark is mapped by the similarity, moved by the
//!    displacement field and projected onto the target surface (closest point). With
//!    [`LandmarkOptions::backward`] (default) the target samples are also deformed onto the
//!    template's (inverse similarity, same stages), the target point carried onto the template
//!    landmark is found from its nearest backward images, and the prediction is the midpoint of
//!    the two directions' points, projected; then the normal-matching refinement ([`refine`]).
//!
//! Then per landmark id ([`multi`]): the geometric median of the templates' projected
//! predictions, projected onto the surface again, with the spread between templates as the
//! confidence; landmarks whose spread exceeds `spread_warning` are flagged. A template whose
//! deformed surface RMS is more than `reject_factor` × the median over templates is left out
//! (a failed registration) and reported.
//!
//! Conventions: millimetres; transforms are `target_from_template`; the output landmarks are
//! in the target mesh's own frame (its frame is not declared: it is unknown), in the templates'
//! units. Deterministic: every random draw is seeded, and parallel work is merged in a fixed
//! order.

pub mod cloud;
pub mod deform;
pub mod evaluate;
pub mod features;
pub mod multi;
pub mod ransac;
pub mod refine;
pub mod scaled_icp;

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::{LandmarkSet, SurfacePoint, TriMesh};
use rayon::prelude::*;
use serde::Serialize;

use crate::transform::Transform;
use cloud::SurfaceCloud;
use deform::{cpd_nonrigid, CpdOptions, LowRankKernel};
use features::{fpfh, nearest_descriptors, Fpfh};
use ransac::{ransac_similarity, RansacOptions};
use refine::{local_rotation, normal_at, refine_point, RefineOptions, RefineSurface};
use scaled_icp::{scaled_icp, SampledSurface, ScaledIcpOptions};

/// Why automatic landmarking failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LandmarkError {
    /// A mesh has no surface to sample.
    #[error("{which}: the mesh has no faces of positive area (or too few to sample); landmarking needs a surface")]
    EmptySurface {
        /// Which mesh (template name or `target`).
        which: String,
    },
    /// A mesh has NaN or infinite coordinates.
    #[error("{which}: the mesh has non-finite vertex coordinates")]
    NonFinite {
        /// Which mesh.
        which: String,
    },
    /// A template has no placed landmark.
    #[error("template {template}: its landmark set has no placed landmark")]
    NoLandmarks {
        /// Template name.
        template: String,
    },
    /// No template given.
    #[error("no templates: automatic landmarking needs at least one mesh with landmarks")]
    NoTemplates,
    /// Templates declare different units.
    #[error("template {template} is in {units} but the first template in {expected}; convert the templates to one unit")]
    MixedUnits {
        /// Template name.
        template: String,
        /// Its units.
        units: String,
        /// The first template's units.
        expected: String,
    },
    /// An option is out of range.
    #[error("invalid landmarking option: {0}")]
    Options(String),
    /// No global alignment hypothesis survived for a template.
    #[error("template {template}: no global alignment found (the feature matches gave no consistent similarity); is the target a mandible of similar size?")]
    NoAlignment {
        /// Template name.
        template: String,
    },
}

/// Settings of [`place_landmarks`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandmarkOptions {
    /// Samples per surface for features, RANSAC, ICP and CPD (default 1500).
    pub registration_points: usize,
    /// FPFH radius in voxels of each cloud (default 5).
    pub feature_radius: f64,
    /// RANSAC inlier distance in voxels of the target cloud (default 2).
    pub inlier_voxels: f64,
    /// RANSAC settings (its `inlier_distance` is set from `inlier_voxels`).
    pub ransac: RansacOptions,
    /// ICP settings of the final similarity refinement.
    pub icp: ScaledIcpOptions,
    /// Iterations of the short ICP run on each RANSAC hypothesis (default 5).
    pub screening_iterations: usize,
    /// CPD deformation; `None`: similarity only.
    pub cpd: Option<CpdOptions>,
    /// A second, finer CPD stage run on the result of the first (`None`: one stage).
    pub cpd_refine: Option<CpdOptions>,
    /// Normal-matching refinement of each prediction after the deformation ([`refine`];
    /// `None`: the projected deformed landmark is the prediction).
    pub refine: Option<RefineOptions>,
    /// Flag a landmark whose spread between templates exceeds this, mm (default 3).
    pub spread_warning: f64,
    /// Leave out a template whose deformed surface RMS exceeds this × the median (default 2.5).
    pub reject_factor: f64,
    /// Also deform the target onto each template (the inverse similarity, then the same CPD
    /// stages with the roles swapped) and take, per landmark, the midpoint of the forward
    /// prediction and the target point that the backward field carries onto the template
    /// landmark, before the refinement. CPD is not symmetric (the template is the mixture, the
    /// target the data); the two directions' biases differ, so their midpoint is closer to the
    /// correspondence on smooth borders where points slide (default true; measured in
    /// docs/landmarks.md).
    pub backward: bool,
    /// Do not deform (nor refine) a template when every vertex of it, mapped by the similarity,
    /// lies within this fraction of the target's sample spacing of the target surface (default
    /// 0.05): the surfaces already coincide, and CPD between two samplings of one surface would
    /// only slide points along it.
    pub coincide_fraction: f64,
}

impl Default for LandmarkOptions {
    fn default() -> Self {
        Self {
            registration_points: 1500,
            feature_radius: 5.0,
            inlier_voxels: 2.0,
            ransac: RansacOptions::default(),
            icp: ScaledIcpOptions::default(),
            screening_iterations: 5,
            cpd: Some(CpdOptions::default()),
            cpd_refine: Some(CpdOptions {
                beta: 0.5,
                initial_sigma: Some(0.02),
                ..CpdOptions::default()
            }),
            refine: Some(RefineOptions::default()),
            spread_warning: 3.0,
            reject_factor: 2.5,
            coincide_fraction: 0.05,
            backward: true,
        }
    }
}

impl LandmarkOptions {
    fn validate(&self) -> Result<(), LandmarkError> {
        let bad = |s: String| Err(LandmarkError::Options(s));
        if !(100..=100_000).contains(&self.registration_points) {
            return bad(format!(
                "registration_points must be in 100..=100000, got {}",
                self.registration_points
            ));
        }
        if !(self.feature_radius > 1.0 && self.feature_radius < 50.0) {
            return bad(format!(
                "feature_radius must be in (1, 50) voxels, got {}",
                self.feature_radius
            ));
        }
        if !(self.inlier_voxels > 0.0 && self.inlier_voxels < 50.0) {
            return bad(format!(
                "inlier_voxels must be in (0, 50), got {}",
                self.inlier_voxels
            ));
        }
        if !(self.icp.trim_fraction > 0.0 && self.icp.trim_fraction <= 1.0) {
            return bad(format!(
                "ICP trim_fraction must be in (0, 1], got {}",
                self.icp.trim_fraction
            ));
        }
        for c in self.cpd.iter().chain(&self.cpd_refine) {
            if !(c.beta > 0.0 && c.lambda > 0.0 && (0.0..1.0).contains(&c.outlier_weight))
                || c.rank == 0
            {
                return bad(format!(
                    "CPD needs beta > 0, lambda > 0, 0 <= outlier_weight < 1, rank > 0 (got beta {}, lambda {}, w {}, rank {})",
                    c.beta, c.lambda, c.outlier_weight, c.rank
                ));
            }
        }
        if let Some(r) = &self.refine {
            r.validate().map_err(LandmarkError::Options)?;
        }
        if !(0.0..1.0).contains(&self.coincide_fraction) {
            return bad(format!(
                "coincide_fraction must be in [0, 1), got {}",
                self.coincide_fraction
            ));
        }
        if self.reject_factor.is_nan() || self.reject_factor <= 1.0 {
            return bad(format!(
                "reject_factor must exceed 1, got {}",
                self.reject_factor
            ));
        }
        Ok(())
    }
}

/// A surface prepared once for registration: samples, descriptors, normals, size.
#[derive(Debug)]
pub struct PreparedSurface {
    /// The samples.
    pub cloud: SurfaceCloud,
    /// FPFH descriptor of each sample.
    pub features: Vec<Fpfh>,
    /// Angle-weighted unit vertex normals of the mesh.
    pub vertex_normals: Vec<Vector3<f64>>,
    /// Centroid of the samples.
    pub centroid: Point3<f64>,
    /// RMS distance of the samples from their centroid, mm (a rotation-invariant size).
    pub rms_radius: f64,
    /// Vertex areas and smoothed normals for the refinement.
    pub refine: RefineSurface,
    /// CPD kernels over the samples alone, one per CPD stage, built when first needed (the
    /// backward registration, [`LandmarkOptions::backward`], deforms this surface onto each
    /// template).
    reverse_kernels: std::sync::OnceLock<Vec<LowRankKernel>>,
}

impl PreparedSurface {
    /// Samples `mesh` and computes its descriptors. `which` names it in errors.
    pub fn new(
        mesh: &TriMesh,
        options: &LandmarkOptions,
        which: &str,
    ) -> Result<Self, LandmarkError> {
        if !mesh
            .positions()
            .iter()
            .all(|p| p.iter().all(|v| v.is_finite()))
        {
            return Err(LandmarkError::NonFinite {
                which: which.to_string(),
            });
        }
        let cloud = SurfaceCloud::from_mesh(mesh, options.registration_points, which)?;
        let features = fpfh(&cloud, options.feature_radius * cloud.voxel);
        let n = cloud.len() as f64;
        let centroid =
            Point3::from(cloud.points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n);
        let rms_radius = (cloud
            .points
            .iter()
            .map(|p| (p - centroid).norm_squared())
            .sum::<f64>()
            / n)
            .sqrt();
        let normal_radius = options.refine.unwrap_or_default().normal_radius * rms_radius;
        Ok(Self {
            cloud,
            features,
            vertex_normals: mesh.vertex_normals(),
            centroid,
            rms_radius,
            refine: RefineSurface::new(mesh, normal_radius),
            reverse_kernels: std::sync::OnceLock::new(),
        })
    }

    /// The CPD kernels over the samples alone (one per stage of `options`), built once.
    fn reverse_kernels(&self, options: &LandmarkOptions) -> &[LowRankKernel] {
        self.reverse_kernels.get_or_init(|| {
            options
                .cpd
                .iter()
                .chain(options.cpd.as_ref().and(options.cpd_refine.as_ref()))
                .map(|c| {
                    LowRankKernel::new(
                        &self.cloud.points,
                        c.beta * self.rms_radius,
                        c.rank,
                        options.ransac.seed,
                    )
                })
                .collect()
        })
    }

    fn sampled<'a>(&'a self, mesh: &'a TriMesh) -> SampledSurface<'a> {
        SampledSurface {
            mesh,
            vertex_normals: &self.vertex_normals,
            samples: &self.cloud.points,
        }
    }
}

/// A template: a mesh with landmarks, prepared once and reused for every target.
#[derive(Debug)]
pub struct Template {
    /// Name (reported with its predictions).
    pub name: String,
    /// The mesh.
    pub mesh: TriMesh,
    /// Its landmarks (in the mesh's frame).
    pub landmarks: LandmarkSet,
    /// Samples and descriptors.
    pub surface: PreparedSurface,
    /// Low-rank CPD kernels over the samples followed by the placed landmarks, one per CPD stage.
    pub kernels: Vec<LowRankKernel>,
    /// Ids and positions of the placed landmarks, sorted by id (the passive rows of the kernels).
    pub placed: Vec<(String, Point3<f64>)>,
    /// Smoothed surface normal of the template at each placed landmark (same order).
    pub placed_normals: Vec<Vector3<f64>>,
}

impl Template {
    /// Prepares a template.
    pub fn new(
        name: impl Into<String>,
        mesh: TriMesh,
        landmarks: LandmarkSet,
        options: &LandmarkOptions,
    ) -> Result<Self, LandmarkError> {
        let name = name.into();
        options.validate()?;
        if !landmarks.landmarks.iter().any(|l| l.position.is_some()) {
            return Err(LandmarkError::NoLandmarks { template: name });
        }
        let surface = PreparedSurface::new(&mesh, options, &name)?;
        // Sorted by id: the kernel's random start matrix is drawn row by row, so the order of
        // the passive rows would otherwise change the result (the same landmarks read from a
        // file in another order must give the same placement).
        let mut placed: Vec<(String, Point3<f64>)> = landmarks
            .landmarks
            .iter()
            .filter_map(|l| l.position.map(|p| (l.id.clone(), p)))
            .collect();
        placed.sort_by(|a, b| a.0.cmp(&b.0));
        let rows: Vec<Point3<f64>> = surface
            .cloud
            .points
            .iter()
            .copied()
            .chain(placed.iter().map(|(_, p)| *p))
            .collect();
        let kernels = options
            .cpd
            .iter()
            .chain(options.cpd.as_ref().and(options.cpd_refine.as_ref()))
            .map(|c| {
                LowRankKernel::new(
                    &rows,
                    c.beta * surface.rms_radius,
                    c.rank,
                    options.ransac.seed,
                )
            })
            .collect();
        let placed_normals = placed
            .iter()
            .map(|(_, p)| {
                normal_at(&mesh, &surface.refine.normals, p).unwrap_or_else(Vector3::zeros)
            })
            .collect();
        Ok(Self {
            name,
            mesh,
            landmarks,
            surface,
            kernels,
            placed,
            placed_normals,
        })
    }
}

impl Template {
    /// The mirror image of this template (reflected through the plane `x = 0` of its frame,
    /// faces re-wound so normals stay outward), with every landmark id passed through
    /// `relabel` (e.g. `4L` ↔ `4R`). A mandible's mirror image is a plausible other mandible,
    /// so this doubles the templates without using the target.
    pub fn mirrored(
        &self,
        name: impl Into<String>,
        relabel: impl Fn(&str) -> String,
        options: &LandmarkOptions,
    ) -> Result<Template, LandmarkError> {
        let name = name.into();
        let reflect = |p: &Point3<f64>| Point3::new(-p.x, p.y, p.z);
        let faces: Vec<[u32; 3]> = self
            .mesh
            .faces()
            .iter()
            .map(|f| [f[0], f[2], f[1]])
            .collect();
        let mesh = TriMesh::new(self.mesh.positions().iter().map(reflect).collect(), faces)
            .map_err(|_| LandmarkError::EmptySurface {
                which: name.clone(),
            })?;
        let mut landmarks = LandmarkSet {
            landmarks: Vec::with_capacity(self.landmarks.len()),
            frame: self.landmarks.frame,
            units: self.landmarks.units,
            positional: self.landmarks.positional,
        };
        for l in &self.landmarks.landmarks {
            landmarks.push(relabel(&l.id), l.position.as_ref().map(reflect));
        }
        Template::new(name, mesh, landmarks, options)
    }
}

/// Swaps a paper31-style side suffix: `4L` ↔ `4R`; ids without one are kept.
pub fn swap_side_suffix(id: &str) -> String {
    if let Some(stem) = id.strip_suffix('L') {
        format!("{stem}R")
    } else if let Some(stem) = id.strip_suffix('R') {
        format!("{stem}L")
    } else {
        id.to_string()
    }
}

/// One template's landmark prediction on the target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prediction {
    /// Landmark id.
    pub id: String,
    /// After the similarity only, snapped to the target surface.
    pub rigid: [f64; 3],
    /// After the similarity and the deformation, before projection.
    pub mapped: [f64; 3],
    /// `mapped` projected onto the target surface; with [`LandmarkOptions::backward`], the
    /// projected midpoint of that and the backward registration's point.
    pub deformed: [f64; 3],
    /// The prediction: `deformed` refined by normal matching (or `deformed` without refinement).
    pub position: [f64; 3],
    /// Distance `mapped` → `position`, mm.
    pub residual: f64,
}

/// How one template registered onto the target.
#[derive(Debug, Clone, Serialize)]
pub struct TemplateFit {
    /// Template name.
    pub template: String,
    /// `target_from_template` similarity.
    #[serde(skip)]
    pub similarity: Transform,
    /// Its scale.
    pub scale: f64,
    /// Index of the chosen RANSAC hypothesis (lowest RMS after the short ICP run).
    pub chosen_hypothesis: usize,
    /// Fitness of the chosen RANSAC hypothesis (fraction of samples with a target sample near).
    pub ransac_fitness: f64,
    /// Feature matches used by RANSAC.
    pub matches: usize,
    /// Symmetric trimmed RMS after the similarity ICP, mm.
    pub similarity_rms: f64,
    /// Runner-up hypothesis RMS after screening ÷ the winner's (≫ 1: unambiguous).
    pub runner_up_ratio: f64,
    /// Trimmed (90 %) RMS from the deformed template samples to the target surface, mm.
    pub deformed_rms: f64,
    /// CPD's final σ, mm (0 without CPD).
    pub cpd_sigma: f64,
    /// CPD iterations.
    pub cpd_iterations: usize,
    /// RMS displacement of the template samples by the deformation, mm.
    pub cpd_rms_displacement: f64,
    /// Left out of the combination (registration failed, see [`LandmarkOptions::reject_factor`]).
    pub rejected: bool,
    /// Its landmark predictions.
    pub predictions: Vec<Prediction>,
}

fn arr(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

fn trimmed_rms(mut d: Vec<f64>, fraction: f64) -> f64 {
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    let k = ((d.len() as f64 * fraction).ceil() as usize).clamp(1, d.len());
    (d[..k].iter().map(|x| x * x).sum::<f64>() / k as f64).sqrt()
}

/// Registers one template onto the target and predicts its landmarks (module docs, steps 1–4).
pub fn fit_template(
    template: &Template,
    target_mesh: &TriMesh,
    target: &PreparedSurface,
    options: &LandmarkOptions,
) -> Result<TemplateFit, LandmarkError> {
    options.validate()?;
    let ts = &template.surface;
    // Feature matches both ways, deduplicated, in a fixed order.
    let forward = nearest_descriptors(&ts.features, &target.features);
    let backward = nearest_descriptors(&target.features, &ts.features);
    let mut matches: Vec<(usize, usize)> = forward.into_iter().enumerate().collect();
    matches.extend(backward.into_iter().enumerate().map(|(j, i)| (i, j)));
    matches.sort_unstable();
    matches.dedup();
    let ransac = RansacOptions {
        inlier_distance: options.inlier_voxels * target.cloud.voxel,
        ..options.ransac
    };
    let scale_hint = target.rms_radius / ts.rms_radius;
    let hypotheses = ransac_similarity(&ts.cloud, &target.cloud, &matches, scale_hint, &ransac);
    if hypotheses.is_empty() {
        return Err(LandmarkError::NoAlignment {
            template: template.name.clone(),
        });
    }
    let tpl = ts.sampled(&template.mesh);
    let tgt = target.sampled(target_mesh);
    let screening = ScaledIcpOptions {
        max_iterations: options.screening_iterations,
        ..options.icp
    };
    let screened: Vec<Option<(f64, Transform)>> = hypotheses
        .par_iter()
        .map(|h| scaled_icp(&tpl, &tgt, &h.transform, &screening).map(|r| (r.rms, r.transform)))
        .collect();
    let mut order: Vec<(usize, f64)> = screened
        .iter()
        .enumerate()
        .filter_map(|(i, s)| s.as_ref().map(|(rms, _)| (i, *rms)))
        .collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    let Some(&(best, best_rms)) = order.first() else {
        return Err(LandmarkError::NoAlignment {
            template: template.name.clone(),
        });
    };
    let runner_up_ratio = order
        .iter()
        .skip(1)
        .find(|(i, _)| {
            // A distinct pose: the hypotheses converged apart (> 2 voxels at the samples' RMS radius).
            let a = &screened[best].as_ref().map(|s| s.1.clone());
            let b = &screened[*i].as_ref().map(|s| s.1.clone());
            match (a, b) {
                (Some(a), Some(b)) => {
                    let probe = [
                        ts.centroid,
                        ts.centroid + Vector3::x() * ts.rms_radius,
                        ts.centroid + Vector3::y() * ts.rms_radius,
                        ts.centroid + Vector3::z() * ts.rms_radius,
                    ];
                    probe
                        .iter()
                        .map(|p| (a.apply_point(p) - b.apply_point(p)).norm())
                        .fold(0.0, f64::max)
                        > 2.0 * target.cloud.voxel
                }
                _ => false,
            }
        })
        .map(|(_, r)| r / best_rms.max(f64::MIN_POSITIVE))
        .unwrap_or(f64::INFINITY);
    let start = screened[best]
        .as_ref()
        .map(|s| s.1.clone())
        .unwrap_or_else(|| hypotheses[best].transform.clone());
    let refined =
        scaled_icp(&tpl, &tgt, &start, &options.icp).ok_or_else(|| LandmarkError::NoAlignment {
            template: template.name.clone(),
        })?;
    let similarity = refined.transform;
    let scale = similarity
        .scale
        .unwrap_or_else(|| similarity.linear().determinant().cbrt());
    let active = ts.cloud.len();
    let mapped: Vec<Point3<f64>> = ts
        .cloud
        .points
        .iter()
        .chain(template.placed.iter().map(|(_, p)| p))
        .map(|p| similarity.apply_point(p))
        .collect();
    // Surfaces that already coincide are not deformed (see `coincide_fraction`): every template
    // vertex, mapped, within the tolerance of the target surface (a maximum, not a trimmed RMS,
    // so a local difference such as a bent coronoid still gets deformed; vertices, not the
    // voxel-averaged samples, which lie slightly off their own surface).
    let tolerance = options.coincide_fraction * target.cloud.voxel;
    let coincide = refined.rms < tolerance
        && template.mesh.positions().par_iter().all(|p| {
            target_mesh
                .bvh()
                .closest_point(&similarity.apply_point(p))
                .is_some_and(|c| c.distance < tolerance)
        });
    let stages: Vec<&CpdOptions> = options
        .cpd
        .iter()
        .chain(options.cpd.as_ref().and(options.cpd_refine.as_ref()))
        .filter(|_| !coincide)
        .collect();
    let mut current = mapped.clone();
    let (mut cpd_sigma, mut cpd_iterations) = (0.0, 0);
    for (c, k) in stages.iter().zip(&template.kernels) {
        let r = cpd_nonrigid(
            &current,
            active,
            &target.cloud.points,
            k,
            ts.rms_radius * scale,
            c,
        );
        current = r.moved;
        cpd_sigma = r.sigma;
        cpd_iterations += r.iterations;
    }
    let deformed_rms = trimmed_rms(
        current[..active]
            .par_iter()
            .map(|p| {
                target_mesh
                    .bvh()
                    .closest_point(p)
                    .map_or(f64::INFINITY, |c| c.distance)
            })
            .collect(),
        0.9,
    );
    let cpd_rms_displacement = (mapped[..active]
        .iter()
        .zip(&current[..active])
        .map(|(a, b)| (a - b).norm_squared())
        .sum::<f64>()
        / active.max(1) as f64)
        .sqrt();
    let global_rotation = similarity.linear() / scale;
    // Backward registration (see `LandmarkOptions::backward`): the target samples, mapped into
    // the template frame by the inverse similarity, deformed onto the template samples.
    let backward = match similarity.inverse() {
        Some(inverse) if options.backward && !stages.is_empty() => {
            let mut moved: Vec<Point3<f64>> = target
                .cloud
                .points
                .iter()
                .map(|p| inverse.apply_point(p))
                .collect();
            for (c, k) in stages.iter().zip(target.reverse_kernels(options)) {
                moved = cpd_nonrigid(
                    &moved,
                    target.cloud.len(),
                    &ts.cloud.points,
                    k,
                    target.rms_radius / scale,
                    c,
                )
                .moved;
            }
            Some(moved)
        }
        _ => None,
    };
    let linear = similarity.linear();
    let mut near = Vec::new();
    let mut predictions = Vec::with_capacity(template.placed.len());
    for (row, (id, at)) in template.placed.iter().enumerate() {
        let z = mapped[active + row];
        let moved = current[active + row];
        let (Some(rigid), Some(mut c)) = (
            target_mesh.bvh().closest_point(&z),
            target_mesh.bvh().closest_point(&moved),
        ) else {
            return Err(LandmarkError::EmptySurface {
                which: "target".into(),
            });
        };
        if let Some(back) = &backward {
            // The target point carried onto the template landmark: the 6 target samples whose
            // backward images are nearest to it, each corrected by its image's offset from the
            // landmark (mapped into the target frame), Gaussian-weighted by that offset.
            let mut nearest: Vec<(f64, usize)> = back
                .iter()
                .enumerate()
                .map(|(j, q)| ((q - at).norm_squared(), j))
                .collect();
            let k = nearest.len().min(6);
            nearest.select_nth_unstable_by(k.saturating_sub(1), |a, b| a.0.total_cmp(&b.0));
            let h2 = (ts.cloud.voxel * ts.cloud.voxel).max(f64::MIN_POSITIVE);
            let mut sum = Vector3::zeros();
            let mut weight = 0.0;
            for &(d2, j) in &nearest[..k] {
                let w = (-0.5 * d2 / h2).exp().max(1e-12);
                sum += (target.cloud.points[j].coords + linear * (at - back[j])) * w;
                weight += w;
            }
            if weight > 0.0 {
                let estimate = Point3::from(sum / weight);
                if let Some(b) = target_mesh.bvh().closest_point(&estimate) {
                    let mid = Point3::from((b.position.coords + c.position.coords) * 0.5);
                    if let Some(m) = target_mesh.bvh().closest_point(&mid) {
                        c = m;
                    }
                }
            }
        }

        let position = match (&options.refine, template.placed_normals[row]) {
            (Some(r), n) if n.norm_squared() > 0.0 && !coincide => {
                ts.cloud
                    .within(at, r.frame_radius * ts.rms_radius, &mut near);
                let from: Vec<Point3<f64>> = near.iter().map(|&i| ts.cloud.points[i]).collect();
                let to: Vec<Point3<f64>> = near.iter().map(|&i| current[i]).collect();
                let rotation = local_rotation(&from, &to).unwrap_or(global_rotation);
                let d = (rotation * n).normalize();
                refine_point(
                    target_mesh,
                    &target.refine,
                    &c.position,
                    &d,
                    r.search_radius * target.rms_radius,
                    r.distance_scale * target.rms_radius,
                    r.angle_tolerance_deg,
                )
                .unwrap_or(c.position)
            }
            _ => c.position,
        };
        predictions.push(Prediction {
            id: id.clone(),
            rigid: arr(&rigid.position),
            mapped: arr(&moved),
            deformed: arr(&c.position),
            position: arr(&position),
            residual: c.distance,
        });
    }
    Ok(TemplateFit {
        template: template.name.clone(),
        scale,
        chosen_hypothesis: best,
        ransac_fitness: hypotheses[best].fitness,
        matches: matches.len(),
        similarity_rms: refined.rms,
        runner_up_ratio,
        deformed_rms,
        cpd_sigma,
        cpd_iterations,
        cpd_rms_displacement,
        rejected: false,
        predictions,
        similarity,
    })
}

/// One combined landmark.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CombinedLandmark {
    /// Landmark id.
    pub id: String,
    /// On the target surface, target frame.
    pub position: [f64; 3],
    /// The same as a surface point (face + barycentric).
    #[serde(skip)]
    pub surface_point: SurfacePoint,
    /// Templates that predicted it (not rejected).
    pub templates: usize,
    /// Median distance of the predictions from `position`, mm (0 with one template).
    pub spread: f64,
    /// Largest distance of a prediction from `position`, mm.
    pub max_deviation: f64,
    /// `spread > spread_warning` (and at least two templates).
    pub warning: bool,
}

/// The result of [`place_landmarks`].
#[derive(Debug, Clone)]
pub struct AutoLandmarks {
    /// The landmarks on the target (ids sorted, as the templates' `placed`; frame unset; the
    /// templates' units).
    pub landmarks: LandmarkSet,
    /// Per landmark: position, spread, warning.
    pub combined: Vec<CombinedLandmark>,
    /// Per template: registration summary and predictions (including rejected ones).
    pub fits: Vec<TemplateFit>,
    /// Human-readable warnings (high spread, rejected templates).
    pub warnings: Vec<String>,
}

/// One-line description of the method, for provenance notes in landmark files.
pub const METHOD: &str = "gnathos automatic landmarks: FPFH + RANSAC similarity, symmetric scaled point-to-plane ICP, two-stage non-rigid CPD template to target and target to template (midpoint of the two predictions), projection onto the surface, normal-matching refinement, geometric median over templates";

impl AutoLandmarks {
    /// A provenance record (method, templates, per-template registration, per-landmark spread)
    /// as JSON, for a sidecar next to landmark formats that cannot hold a note.
    pub fn provenance(&self, options: &LandmarkOptions) -> serde_json::Value {
        serde_json::json!({
            "method": METHOD,
            "templates": self.fits.iter().map(|f| f.template.clone()).collect::<Vec<_>>(),
            "rejected_templates": self
                .fits
                .iter()
                .filter(|f| f.rejected)
                .map(|f| f.template.clone())
                .collect::<Vec<_>>(),
            "spread_warning_mm": options.spread_warning,
            "registration_points": options.registration_points,
            "backward": options.backward,
            "cpd": options.cpd.map(|c| serde_json::json!({"beta": c.beta, "lambda": c.lambda, "outlier_weight": c.outlier_weight})),
            "cpd_refine": options.cpd_refine.map(|c| serde_json::json!({"beta": c.beta, "lambda": c.lambda, "outlier_weight": c.outlier_weight})),
            "refine": options.refine.map(|r| serde_json::json!({"search_radius": r.search_radius, "distance_scale": r.distance_scale, "angle_tolerance_deg": r.angle_tolerance_deg, "normal_radius": r.normal_radius, "frame_radius": r.frame_radius})),
            "fits": self.fits.iter().map(|f| serde_json::json!({
                "template": f.template,
                "scale": f.scale,
                "similarity_rms": f.similarity_rms,
                "deformed_rms": f.deformed_rms,
                "ransac_fitness": f.ransac_fitness,
                "rejected": f.rejected,
            })).collect::<Vec<_>>(),
            "landmarks": self.combined,
            "warnings": self.warnings,
        })
    }
}

/// Prepares the target, fits every template (in parallel) and combines their predictions by
/// landmark id (module docs).
pub fn place_landmarks(
    templates: &[&Template],
    target: &TriMesh,
    options: &LandmarkOptions,
) -> Result<AutoLandmarks, LandmarkError> {
    options.validate()?;
    let prepared = PreparedSurface::new(target, options, "target")?;
    place_landmarks_on(templates, target, &prepared, options)
}

/// [`place_landmarks`] with the target already prepared.
pub fn place_landmarks_on(
    templates: &[&Template],
    target: &TriMesh,
    prepared: &PreparedSurface,
    options: &LandmarkOptions,
) -> Result<AutoLandmarks, LandmarkError> {
    options.validate()?;
    if templates.is_empty() {
        return Err(LandmarkError::NoTemplates);
    }
    let units = templates[0].landmarks.units;
    for t in &templates[1..] {
        if let (Some(a), Some(b)) = (units, t.landmarks.units) {
            if a != b {
                return Err(LandmarkError::MixedUnits {
                    template: t.name.clone(),
                    units: b.to_string(),
                    expected: a.to_string(),
                });
            }
        }
    }
    let fits: Result<Vec<TemplateFit>, LandmarkError> = templates
        .par_iter()
        .map(|t| fit_template(t, target, prepared, options))
        .collect();
    combine(fits?, target, units, options)
}

/// Combines template fits (module docs): rejects failed registrations, takes the geometric
/// median per id, projects it, measures the spread.
pub fn combine(
    mut fits: Vec<TemplateFit>,
    target: &TriMesh,
    units: Option<gnathos_mesh::Units>,
    options: &LandmarkOptions,
) -> Result<AutoLandmarks, LandmarkError> {
    let mut warnings = Vec::new();
    if fits.len() >= 3 {
        let mut r: Vec<f64> = fits.iter().map(|f| f.deformed_rms).collect();
        r.sort_by(f64::total_cmp);
        let median = r[r.len() / 2];
        for f in &mut fits {
            if f.deformed_rms > options.reject_factor * median {
                f.rejected = true;
                warnings.push(format!(
                    "template {} left out: its surface RMS {:.2} mm is over {}x the median {:.2} mm (registration failed?)",
                    f.template, f.deformed_rms, options.reject_factor, median
                ));
            }
        }
    }
    let mut ids: Vec<String> = Vec::new();
    for f in &fits {
        for p in &f.predictions {
            if !ids.contains(&p.id) {
                ids.push(p.id.clone());
            }
        }
    }
    let mut landmarks = LandmarkSet {
        landmarks: Vec::with_capacity(ids.len()),
        frame: None,
        units,
        positional: false,
    };
    let mut combined = Vec::with_capacity(ids.len());
    for id in ids {
        let points: Vec<Point3<f64>> = fits
            .iter()
            .filter(|f| !f.rejected)
            .filter_map(|f| f.predictions.iter().find(|p| p.id == id))
            .map(|p| Point3::from(p.position))
            .collect();
        let Some(median) = multi::geometric_median(&points) else {
            landmarks.push(id, None);
            continue;
        };
        let c = target
            .bvh()
            .closest_point(&median)
            .ok_or_else(|| LandmarkError::EmptySurface {
                which: "target".into(),
            })?;
        let (spread, max_deviation) = multi::spread(&points, &c.position);
        let warning = points.len() >= 2 && spread > options.spread_warning;
        if warning {
            warnings.push(format!(
                "landmark {id}: the templates disagree by {spread:.1} mm (median distance; max {max_deviation:.1} mm) — check it"
            ));
        }
        landmarks.push(id.clone(), Some(c.position));
        combined.push(CombinedLandmark {
            id,
            position: arr(&c.position),
            surface_point: c.surface_point,
            templates: points.len(),
            spread,
            max_deviation,
            warning,
        });
    }
    Ok(AutoLandmarks {
        landmarks,
        combined,
        fits,
        warnings,
    })
}
