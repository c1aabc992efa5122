//! The `paper31` landmark scheme: definitions, palpability, definition quality, the 11
//! growth-direction pairs, and their placement on a synthetic specimen.
//!
//! The paper (landmarks 1–3 on the midline, 4–17 on each side, pairs of its Figure 4) does
//! not publish its definitions; these are gnathos's own, written so that each pair follows
//! a direction of mandibular growth (body length along the lower border and the alveolar
//! arch, ramus height along its borders, the mandibular canal, the condylar reach). The
//! same text is in `docs/landmarks.md`.

use std::sync::OnceLock;

use gnathos_mesh::{SurfacePoint, TriMesh};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::shape::{Shape, Side};

/// How sharply a landmark is defined on the bone (Bookstein's types, loosely): it sets the
/// default marking error of simulated observers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DefinitionQuality {
    /// A point fixed by local structure (tip, foramen, midline crest): SD 0.5 mm.
    Good,
    /// Fixed along one direction only (extreme of a curve): SD 0.9 mm.
    Fair,
    /// Defined by a smooth curvature extreme or construction (gonion): SD 1.5 mm.
    Poor,
}

impl DefinitionQuality {
    /// Default per-session marking SD, mm.
    pub fn default_sd(self) -> f64 {
        match self {
            DefinitionQuality::Good => 0.5,
            DefinitionQuality::Fair => 0.9,
            DefinitionQuality::Poor => 1.5,
        }
    }
}

/// One landmark's definition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandmarkDefinition {
    /// Scheme id: `1`, `2`, `3`, `4L` … `17L`, `4R` … `17R`.
    pub id: &'static str,
    /// Anatomical name.
    pub name: &'static str,
    /// How the point is found (on the bone and in the generator).
    pub definition: &'static str,
    /// Palpable from outside the skin (usable on a patient simulator).
    pub palpable: bool,
    /// Definition quality (sets the default observer error).
    pub quality: DefinitionQuality,
}

/// The 11 landmark pairs per side of the paper's Figure 4, as base numbers; pair (1, 7) is
/// the reference. For a side X the pair (i, j) joins `i` (or `iX` when i ≥ 4) and `jX`.
pub const PAPER31_PAIRS: [(u8, u8); 11] = [
    (1, 9),
    (2, 8),
    (3, 7),
    (4, 17),
    (5, 16),
    (6, 14),
    (7, 13),
    (8, 12),
    (9, 11),
    (10, 15),
    (1, 7),
];

type Base = (u8, &'static str, &'static str, bool, DefinitionQuality);

const BASE: [Base; 17] = [
    (1, "menton", "Lowest point of the symphysis in the midsagittal plane (mandible resting on its lower border). Generator: lowest point of the profile outline at s = 0, mid-thickness.", true, DefinitionQuality::Good),
    (2, "pogonion", "Most anterior point of the chin (mental protuberance) in the midsagittal plane. Generator: maximum of y over the labial surface at s = 0.", true, DefinitionQuality::Fair),
    (3, "infradentale", "Highest point of the alveolar crest between the lower central incisors, in the midsagittal plane. Generator: highest point of the profile outline at s = 0.", false, DefinitionQuality::Good),
    (4, "mental foramen", "Centre of the mental foramen on the lateral body surface, below the second premolar. Generator: outer surface at arclength 0.30 s_go, 45 % of the body height above the lower border.", false, DefinitionQuality::Fair),
    (5, "mental tubercle", "Summit of the mental tubercle, the lateral prominence of the chin's lower border. Generator: outer surface at arclength 13 mm, 14 % of the symphysis height.", true, DefinitionQuality::Poor),
    (6, "canine alveolar point", "Alveolar crest at the canine. Generator: top of the profile at arclength 0.20 s_go, mid-thickness.", false, DefinitionQuality::Fair),
    (7, "gonion", "Point of the mandibular angle where the bisector of the angle between the tangents to the lower border and to the posterior ramus border meets the contour.", true, DefinitionQuality::Poor),
    (8, "condylion", "Most superior point of the condylar head. Generator: top of the condylar ellipsoid.", true, DefinitionQuality::Fair),
    (9, "coronion", "Tip (highest point) of the coronoid process.", false, DefinitionQuality::Good),
    (10, "sigmoid notch", "Lowest point of the mandibular (sigmoid) notch between coronoid and condyle.", false, DefinitionQuality::Fair),
    (11, "anterior ramus point", "Deepest (most posterior) point of the concavity of the anterior ramus border below the coronoid process.", false, DefinitionQuality::Poor),
    (12, "posterior ramus point", "Deepest (most anterior) point of the concavity of the posterior ramus border below the condylar neck.", true, DefinitionQuality::Poor),
    (13, "antegonial notch", "Highest point of the concavity of the lower border in front of the angle.", true, DefinitionQuality::Poor),
    (14, "molar alveolar point", "Alveolar crest at the distal end of the second molar. Generator: top of the profile at arclength 0.66 s_go.", false, DefinitionQuality::Fair),
    (15, "lingula", "Tip of the lingula on the medial ramus surface. Generator: medial surface at 55 % of the ramus breadth and 52 % of its height.", false, DefinitionQuality::Fair),
    (16, "condylion laterale", "Lateral pole of the condylar head. Generator: lateral end of the condylar ellipsoid's long axis.", true, DefinitionQuality::Good),
    (17, "mandibular foramen", "Centre of the mandibular foramen on the medial ramus surface, below and behind the lingula. Generator: medial surface at 45 % of the ramus breadth and 44 % of its height.", false, DefinitionQuality::Fair),
];

const IDS_L: [&str; 14] = [
    "4L", "5L", "6L", "7L", "8L", "9L", "10L", "11L", "12L", "13L", "14L", "15L", "16L", "17L",
];
const IDS_R: [&str; 14] = [
    "4R", "5R", "6R", "7R", "8R", "9R", "10R", "11R", "12R", "13R", "14R", "15R", "16R", "17R",
];
const IDS_MID: [&str; 3] = ["1", "2", "3"];

/// The 31 definitions in scheme order: `1`, `2`, `3`, `4L` … `17L`, `4R` … `17R`.
pub fn paper31_definitions() -> &'static [LandmarkDefinition] {
    static DEFS: OnceLock<Vec<LandmarkDefinition>> = OnceLock::new();
    DEFS.get_or_init(|| {
        let mut v = Vec::with_capacity(31);
        let make = |id: &'static str, b: &Base| LandmarkDefinition {
            id,
            name: b.1,
            definition: b.2,
            palpable: b.3,
            quality: b.4,
        };
        for (k, id) in IDS_MID.iter().enumerate() {
            v.push(make(id, &BASE[k]));
        }
        for ids in [IDS_L, IDS_R] {
            for (k, id) in ids.iter().enumerate() {
                v.push(make(id, &BASE[k + 3]));
            }
        }
        v
    })
}

/// Outline points of one side in (|s|, z).
fn side_outline(shape: &Shape, side: &Side) -> Vec<[f64; 2]> {
    shape
        .profile_points()
        .iter()
        .filter(|q| q[0] * side.sign >= 0.0)
        .map(|q| [q[0].abs(), q[1]])
        .collect()
}

/// Lowest and highest z of the outline at |s| on one side (crossings of the outline).
fn outline_span(shape: &Shape, side: &Side, s: f64) -> (f64, f64) {
    let pts = shape.profile_points();
    let target = s * side.sign;
    let n = pts.len();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        if (a[0] - target) * (b[0] - target) <= 0.0 && a[0] != b[0] {
            let t = (target - a[0]) / (b[0] - a[0]);
            let z = a[1] + t * (b[1] - a[1]);
            lo = lo.min(z);
            hi = hi.max(z);
        }
    }
    (lo, hi)
}

fn argbest(
    pts: &[[f64; 2]],
    keep: impl Fn(&[f64; 2]) -> bool,
    score: impl Fn(&[f64; 2]) -> f64,
) -> Option<[f64; 2]> {
    let mut best: Option<([f64; 2], f64)> = None;
    for q in pts.iter().filter(|q| keep(q)) {
        let sc = score(q);
        if best.is_none_or(|(_, b)| sc > b) {
            best = Some((*q, sc));
        }
    }
    best.map(|b| b.0)
}

/// The stretch of one side's outline (ordered, a contiguous run of the closed profile) from
/// the point nearest `coronion` to the point nearest `junction` that does not pass the point
/// nearest `notch`: the anterior border of the ramus.
fn anterior_border<'a>(
    pts: &'a [[f64; 2]],
    coronion: &[f64; 2],
    notch: &[f64; 2],
    junction: &[f64; 2],
) -> &'a [[f64; 2]] {
    let nearest = |t: &[f64; 2]| {
        (0..pts.len())
            .min_by(|&a, &b| {
                let d = |q: &[f64; 2]| (q[0] - t[0]).powi(2) + (q[1] - t[1]).powi(2);
                d(&pts[a]).total_cmp(&d(&pts[b]))
            })
            .unwrap_or(0)
    };
    let (ic, ij, inotch) = (nearest(coronion), nearest(junction), nearest(notch));
    let (lo, hi) = (ic.min(ij), ic.max(ij));
    if (lo..=hi).contains(&inotch) {
        // The run between them passes the notch: the border is the other way round, which
        // for one contiguous side run means the notch lies outside [lo, hi]; keep the run
        // from the coronion away from the notch instead.
        if inotch < ic {
            &pts[ic..]
        } else {
            &pts[..=ic]
        }
    } else {
        &pts[lo..=hi]
    }
}

/// Construction points (before snapping) of all 31 landmarks, scheme order.
pub(crate) fn construct(shape: &Shape) -> Vec<(&'static str, Point3<f64>)> {
    let mut out = Vec::with_capacity(31);
    let p = &shape.params;
    // Midline.
    let right = &shape.sides[0];
    let (z_me, z_id) = outline_span(shape, right, 0.0);
    out.push(("1", shape.sheet_point(0.0, z_me, 0.0)));
    let mut best = (z_me, f64::NEG_INFINITY);
    let steps = 400;
    for i in 1..steps {
        let z = z_me + (z_id - z_me) * i as f64 / steps as f64;
        if let Some((wo, _)) = shape.surface_offsets(0.0, z) {
            let y = shape.sheet_point(0.0, z, wo).y;
            if y > best.1 {
                best = (z, y);
            }
        }
    }
    let wo = shape.surface_offsets(0.0, best.0).map_or(0.0, |o| o.0);
    out.push(("2", shape.sheet_point(0.0, best.0, wo)));
    out.push(("3", shape.sheet_point(0.0, z_id, 0.0)));
    for (k, ids) in [(1usize, IDS_L), (0usize, IDS_R)] {
        let side = &shape.sides[k];
        let sg = side.s_gonion;
        let sgn = side.sign;
        let pts = side_outline(shape, side);
        let at = |s: f64, z: f64, w: f64| shape.sheet_point(sgn * s, z, w);
        let outer = |s: f64, z: f64| {
            let w = shape.surface_offsets(sgn * s, z).map_or(0.0, |o| o.0);
            at(s, z, w)
        };
        let inner = |s: f64, z: f64| {
            let w = shape.surface_offsets(sgn * s, z).map_or(0.0, |o| o.1);
            at(s, z, -w)
        };
        let rp = |a: f64, h: f64| {
            [
                side.g0[0] + a * side.e_ant[0] + h * side.e_post[0],
                side.g0[1] + a * side.e_ant[1] + h * side.e_post[1],
            ]
        };
        let ramus_a = |q: &[f64; 2]| {
            (q[0] - side.g0[0]) * side.e_ant[0] + (q[1] - side.g0[1]) * side.e_ant[1]
        };
        let head = &shape.heads[k];
        let mut v: Vec<Point3<f64>> = Vec::with_capacity(14);
        // 4 mental foramen
        let s4 = 0.30 * sg;
        let (lo4, hi4) = outline_span(shape, side, s4);
        v.push(outer(s4, lo4 + 0.45 * (hi4 - lo4)));
        // 5 mental tubercle
        let (lo5, _) = outline_span(shape, side, 13.0);
        v.push(outer(13.0, lo5 + 0.14 * p.symphysis_height));
        // 6 canine alveolar point
        let s6 = 0.20 * sg;
        v.push(at(s6, outline_span(shape, side, s6).1, 0.0));
        // 7 gonion: bisector from the angle's corner to the contour.
        let bis = {
            let b = [-1.0 + side.e_post[0], side.e_post[1]];
            let l = (b[0] * b[0] + b[1] * b[1]).sqrt();
            [b[0] / l, b[1] / l]
        };
        let mut go = side.gonion;
        for i in 0..4000 {
            let t = i as f64 * 0.005;
            let q = [side.g0[0] + t * bis[0], side.g0[1] + t * bis[1]];
            if shape.profile_distance(sgn * q[0], q[1]) <= 0.0 {
                go = q;
                break;
            }
        }
        v.push(at(go[0], go[1], 0.0));
        // 8 condylion
        v.push(head.center + head.axes[2] * head.radii[2]);
        // 9 coronion
        let k9 = side.coronion;
        let cor = argbest(
            &pts,
            |q| (q[0] - k9[0]).abs() < 8.0 && q[1] > side.notch[1],
            |q| q[1],
        )
        .unwrap_or(k9);
        v.push(at(cor[0], cor[1], 0.0));
        // 10 sigmoid notch
        let notch = argbest(
            &pts,
            |q| q[0] > cor[0] && q[0] < side.condylion[0] && q[1] > side.junction[1] + 3.0,
            |q| -q[1],
        )
        .unwrap_or(side.notch);
        v.push(at(notch[0], notch[1], 0.0));
        // 11 anterior ramus point: on the anterior border only, i.e. the outline walked from
        // the coronion to the junction with the body away from the notch (the notch's own
        // edge, between coronion and notch, lies in the same s and z window and is more
        // posterior, so a window alone would pick it).
        let anterior = anterior_border(&pts, &cor, &notch, &side.junction);
        let ra = argbest(
            anterior,
            |q| q[1] > side.junction[1] + 2.0 && q[1] < cor[1] - 6.0,
            |q| -ramus_a(q),
        )
        .unwrap_or(side.junction);
        v.push(at(ra[0], ra[1], 0.0));
        // 12 posterior ramus point
        let rp12 = argbest(
            &pts,
            |q| {
                q[0] > notch[0]
                    && q[1] > go[1] + 10.0
                    && q[1] < side.head_center[1] - 8.0
                    && ramus_a(q) < 6.0
            },
            |q| ramus_a(q),
        )
        .unwrap_or(go);
        v.push(at(rp12[0], rp12[1], 0.0));
        // 13 antegonial notch
        let ag = argbest(
            &pts,
            |q| q[0] > sg - 30.0 && q[0] < go[0] - 3.0 && q[1] < 8.0,
            |q| q[1],
        )
        .unwrap_or(go);
        v.push(at(ag[0], ag[1], 0.0));
        // 14 molar alveolar point
        let s14 = 0.66 * sg;
        v.push(at(s14, outline_span(shape, side, s14).1, 0.0));
        // 15 lingula, 16 condylion laterale, 17 mandibular foramen
        let li = rp(0.55 * p.ramus_breadth, 0.52 * side.ramus_height);
        v.push(inner(li[0], li[1]));
        v.push(head.center + head.axes[0] * head.radii[0]);
        let mf = rp(0.45 * p.ramus_breadth, 0.44 * side.ramus_height);
        v.push(inner(mf[0], mf[1]));
        for (id, q) in ids.iter().zip(v) {
            out.push((*id, q));
        }
    }
    // Scheme order: midline, left, right (already).
    out
}

/// Places the landmarks on `mesh` (the unscaled mesh of `shape`) as surface points.
pub(crate) fn place(shape: &Shape, mesh: &TriMesh) -> Vec<(String, SurfacePoint)> {
    construct(shape)
        .into_iter()
        .filter_map(|(id, q)| {
            mesh.bvh()
                .closest_point(&q)
                .map(|c| (id.to_string(), c.surface_point))
        })
        .collect()
}
