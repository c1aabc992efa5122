//! The implicit mandible: a curved, thick "sheet" with a lateral profile, plus two
//! ellipsoidal condylar heads, smoothly united, plus a smooth random perturbation.
//!
//! ```text
//!   plan view (z up out of the page)         lateral profile Ω in (s, z), right half
//!
//!           chin  +y                          z  condylion   coronion
//!         .-~~~~~-.                           ^     o  notch  /\
//!        /  arch   \   s = arclength           |    (_)\_____/  \   ramus
//!       |  C(s)     |  along C from the        |     |           \________ alveolar crest
//!       |           |  midline (s<0 left)      |     |  ramus            `----------.
//!       |           |                          |  go  \_____ lower border __________|  menton
//!      /             \                         +----------------------------------------> s
//!   condyles  -y                                  s_go                                0
//! ```
//!
//! A point `p = (x, y, z)` maps to sheet coordinates `(s, w, z)`: `s` is the arclength
//! of the closest point of the plan curve `C` (the mid-thickness line of the body and
//! rami, in the occlusal plane), `w` the signed distance to `C` (positive outwards: labial
//! and buccal side). With `d` the signed distance of `(s, z)` to the outline of the lateral
//! profile Ω (negative inside) the sheet's field is
//!
//! ```text
//!   F = max(w − T_out(s,z)·ρ, −w − T_in(s,z)·ρ),  ρ = sqrt(t (2 − t)), t = min(−d/r, 1)   (d ≤ 0)
//!   F = hypot(d, w)                                                                      (d > 0)
//! ```
//!
//! so the cross-section is the outer/inner thickness `T_out`, `T_in` rounded off to zero
//! over a rim of width `r` (a bull-nose edge). The condylar heads are ellipsoids
//! (field `(|q| − 1)·min radius`), joined with the polynomial smooth minimum (Quilez 2013),
//! and the perturbation `δ(p)` (a sum of 8 plane sinusoids with seeded directions,
//! wavelengths 35–80 mm and phases; RMS `A/2`, |δ| ≤ 2A) is subtracted: `F_total = smin − δ`.
//! Inside is `F < 0`. Coordinates are RAS millimetres: +x subject's right, +y anterior,
//! +z superior; the lower border rests near `z = 0` (mandible on a table).

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::dmath;
use crate::params::MandibleParams;
use crate::rng::Pcg32;

const CHUNK: usize = 16;

/// A polyline with per-chunk bounding boxes for fast closest-point queries.
#[derive(Debug, Clone)]
struct Polyline {
    pts: Vec<[f64; 2]>,
    closed: bool,
    /// Segment i joins pts[i] and pts[(i + 1) % n].
    seg_count: usize,
    chunks: Vec<([f64; 2], [f64; 2], usize, usize)>,
    /// Outward (right-hand) unit normal of each segment.
    seg_normal: Vec<[f64; 2]>,
    seg_len: Vec<f64>,
    /// Arclength at each point.
    cum: Vec<f64>,
}

impl Polyline {
    fn new(pts: Vec<[f64; 2]>, closed: bool) -> Self {
        let n = pts.len();
        let seg_count = if closed { n } else { n - 1 };
        let mut seg_normal = Vec::with_capacity(seg_count);
        let mut seg_len = Vec::with_capacity(seg_count);
        for i in 0..seg_count {
            let a = pts[i];
            let b = pts[(i + 1) % n];
            let d = [b[0] - a[0], b[1] - a[1]];
            let l = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-300);
            seg_len.push(l);
            seg_normal.push([d[1] / l, -d[0] / l]);
        }
        let mut cum = vec![0.0; n];
        for i in 1..n {
            cum[i] = cum[i - 1] + seg_len[i - 1];
        }
        let mut chunks = Vec::new();
        let mut start = 0;
        while start < seg_count {
            let end = (start + CHUNK).min(seg_count);
            let mut lo = [f64::INFINITY; 2];
            let mut hi = [f64::NEG_INFINITY; 2];
            for i in start..end {
                for p in [pts[i], pts[(i + 1) % n]] {
                    for k in 0..2 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
            }
            chunks.push((lo, hi, start, end));
            start = end;
        }
        Self {
            pts,
            closed,
            seg_count,
            chunks,
            seg_normal,
            seg_len,
            cum,
        }
    }

    /// Closest point: (segment, parameter t in [0,1], squared distance).
    fn closest(&self, q: [f64; 2]) -> (usize, f64, f64) {
        let n = self.pts.len();
        let mut best = (0usize, 0.0f64, f64::INFINITY);
        let box_d2 = |c: &([f64; 2], [f64; 2], usize, usize)| {
            let (lo, hi) = (c.0, c.1);
            let dx = (lo[0] - q[0]).max(0.0).max(q[0] - hi[0]);
            let dy = (lo[1] - q[1]).max(0.0).max(q[1] - hi[1]);
            dx * dx + dy * dy
        };
        let scan = |s: usize, e: usize, best: &mut (usize, f64, f64)| {
            for i in s..e {
                let a = self.pts[i];
                let b = self.pts[(i + 1) % n];
                let d = [b[0] - a[0], b[1] - a[1]];
                let l2 = d[0] * d[0] + d[1] * d[1];
                let t = if l2 > 0.0 {
                    (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let c = [a[0] + t * d[0], a[1] + t * d[1]];
                let e2 = (q[0] - c[0]) * (q[0] - c[0]) + (q[1] - c[1]) * (q[1] - c[1]);
                if e2 < best.2 {
                    *best = (i, t, e2);
                }
            }
        };
        // Nearest box first for a good bound, then every other box with pruning; ties are
        // resolved by segment order, so the result does not depend on the visiting order.
        let mut first = 0;
        let mut first_d = f64::INFINITY;
        for (ci, c) in self.chunks.iter().enumerate() {
            let d = box_d2(c);
            if d < first_d {
                first_d = d;
                first = ci;
            }
        }
        let (_, _, s0, e0) = self.chunks[first];
        scan(s0, e0, &mut best);
        for (ci, c) in self.chunks.iter().enumerate() {
            if ci != first && box_d2(c) <= best.2 {
                let mut cand = (0usize, 0.0f64, f64::INFINITY);
                scan(c.2, c.3, &mut cand);
                if cand.2 < best.2 || (cand.2 == best.2 && cand.0 < best.0) {
                    best = cand;
                }
            }
        }
        best
    }

    /// Signed distance (positive on the right-hand side of the direction of travel).
    fn signed_distance(&self, q: [f64; 2]) -> (f64, usize, f64) {
        let (i, t, d2) = self.closest(q);
        let n = self.pts.len();
        let a = self.pts[i];
        let b = self.pts[(i + 1) % n];
        let c = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        let v = [q[0] - c[0], q[1] - c[1]];
        let mut nrm = self.seg_normal[i];
        // At a corner, use the mean of the two adjacent segment normals.
        if t <= 0.0 && (self.closed || i > 0) {
            let j = (i + self.seg_count - 1) % self.seg_count;
            let m = self.seg_normal[j];
            nrm = [nrm[0] + m[0], nrm[1] + m[1]];
        } else if t >= 1.0 && (self.closed || i + 1 < self.seg_count) {
            let j = (i + 1) % self.seg_count;
            let m = self.seg_normal[j];
            nrm = [nrm[0] + m[0], nrm[1] + m[1]];
        }
        let side = v[0] * nrm[0] + v[1] * nrm[1];
        let d = d2.sqrt();
        (if side >= 0.0 { d } else { -d }, i, t)
    }
}

/// Values tabulated on a regular 2D raster, bilinearly interpolated.
#[derive(Debug, Clone)]
struct Raster<const K: usize> {
    origin: [f64; 2],
    h: f64,
    n: [usize; 2],
    data: Vec<[f64; K]>,
}

impl<const K: usize> Raster<K> {
    fn build(lo: [f64; 2], hi: [f64; 2], h: f64, f: impl Fn(f64, f64) -> [f64; K] + Sync) -> Self {
        let n = [
            ((hi[0] - lo[0]) / h).ceil() as usize + 2,
            ((hi[1] - lo[1]) / h).ceil() as usize + 2,
        ];
        let data = (0..n[0] * n[1])
            .into_par_iter()
            .map(|i| f(lo[0] + (i % n[0]) as f64 * h, lo[1] + (i / n[0]) as f64 * h))
            .collect();
        Self {
            origin: lo,
            h,
            n,
            data,
        }
    }

    /// Bilinear interpolation; `None` outside the raster.
    fn get(&self, x: f64, y: f64) -> Option<[f64; K]> {
        let u = (x - self.origin[0]) / self.h;
        let v = (y - self.origin[1]) / self.h;
        if !(u >= 0.0 && v >= 0.0) {
            return None;
        }
        let (i, j) = (u.floor() as usize, v.floor() as usize);
        if i + 1 >= self.n[0] || j + 1 >= self.n[1] {
            return None;
        }
        let (fu, fv) = (u - i as f64, v - j as f64);
        let a = &self.data[j * self.n[0] + i];
        let b = &self.data[j * self.n[0] + i + 1];
        let c = &self.data[(j + 1) * self.n[0] + i];
        let d = &self.data[(j + 1) * self.n[0] + i + 1];
        let mut out = [0.0; K];
        for k in 0..K {
            out[k] =
                (a[k] * (1.0 - fu) + b[k] * fu) * (1.0 - fv) + (c[k] * (1.0 - fu) + d[k] * fu) * fv;
        }
        Some(out)
    }
}

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Compact C1 bump: 1 at `c`, 0 beyond `c ± w`.
fn bump(x: f64, c: f64, w: f64) -> f64 {
    let u = (x - c) / w;
    let v = (1.0 - u * u).max(0.0);
    v * v
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

/// Polynomial smooth minimum with blend width `k` (Quilez 2013).
fn smin(a: f64, b: f64, k: f64) -> f64 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// An ellipsoid with orthonormal axes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ellipsoid {
    pub center: Point3<f64>,
    pub axes: [Vector3<f64>; 3],
    pub radii: [f64; 3],
}

impl Ellipsoid {
    fn field(&self, p: &Point3<f64>) -> f64 {
        let d = [
            p.x - self.center.x,
            p.y - self.center.y,
            p.z - self.center.z,
        ];
        let mut q2 = 0.0;
        for k in 0..3 {
            let a = &self.axes[k];
            let c = (d[0] * a.x + d[1] * a.y + d[2] * a.z) / self.radii[k];
            q2 += c * c;
        }
        let rmin = self.radii[0].min(self.radii[1]).min(self.radii[2]);
        (q2.sqrt() - 1.0) * rmin
    }
}

/// Per-side construction values.
#[allow(dead_code)] // kept for diagnostics and future landmarks
#[derive(Debug, Clone, Copy)]
pub(crate) struct Side {
    /// +1 right, −1 left.
    pub sign: f64,
    pub half_bigonial: f64,
    pub ramus_height: f64,
    pub half_bicondylar: f64,
    /// Arclength of the gonial plan point (u = 1).
    pub s_gonion: f64,
    /// Ramus frame origin (corner of the gonial angle) in (|s|, z).
    pub g0: [f64; 2],
    pub e_post: [f64; 2],
    pub e_ant: [f64; 2],
    /// Estimated gonion in (|s|, z).
    pub gonion: [f64; 2],
    /// Condylion in the profile, (|s|, z).
    pub condylion: [f64; 2],
    pub head_center: [f64; 2],
    pub notch: [f64; 2],
    pub coronion: [f64; 2],
    /// Where the anterior ramus border meets the alveolar crest, (|s|, z).
    pub junction: [f64; 2],
    pub flare: f64,
}

/// The complete implicit model of one specimen (before the size factor).
#[derive(Debug, Clone)]
pub(crate) struct Shape {
    pub params: MandibleParams,
    pub sides: [Side; 2],
    plan: Polyline,
    /// Arclength at the plan point for u = 0 (the midline).
    plan_s0: f64,
    profile: Polyline,
    pub heads: [Ellipsoid; 2],
    waves: Vec<([f64; 3], f64, f64)>,
    wave_amp: f64,
    wmax: f64,
    plan_raster: Raster<2>,
    profile_raster: Raster<3>,
    profile_box: ([f64; 2], [f64; 2]),
    pub bounds: ([f64; 3], [f64; 3]),
}

const ARCH_A: f64 = 0.5;
/// Smooth-union width between the sheet and the condylar heads, mm.
const HEAD_BLEND: f64 = 5.0;
/// Medial rotation of the condylar long axes (medial poles posterior), degrees.
const CONDYLE_AXIS_DEG: f64 = 15.0;

fn plan_xy(u: f64, xg: f64, yc: f64, flare: f64, a: f64) -> [f64; 2] {
    let e = (u - 1.0).max(0.0);
    let u2 = u * u;
    [
        xg * u + flare * e * e,
        yc * (1.0 - a * u2 - (1.0 - a) * u2 * u2),
    ]
}

/// Samples one side of the plan curve from u = 0 until arclength `s_end`: points
/// (unsigned x) and the arclength where u = 1.
fn plan_side(xg: f64, yc: f64, flare: f64, s_end: f64) -> (Vec<[f64; 2]>, f64) {
    let du = 0.8 / xg;
    let mut pts = vec![plan_xy(0.0, xg, yc, flare, ARCH_A)];
    let mut s = 0.0;
    let mut s_one = 0.0;
    let mut k = 0usize;
    loop {
        k += 1;
        let u = k as f64 * du;
        let p = plan_xy(u, xg, yc, flare, ARCH_A);
        let q = pts[pts.len() - 1];
        s += ((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1])).sqrt();
        pts.push(p);
        if (u - 1.0).abs() < 0.5 * du {
            s_one = s;
        }
        if (u > 1.0 && s >= s_end) || k > 100_000 {
            break;
        }
    }
    (pts, s_one)
}

/// Point and unit outward normal of a plan side polyline at arclength s (unsigned x).
fn plan_side_at(pts: &[[f64; 2]], s: f64) -> ([f64; 2], [f64; 2]) {
    let mut acc = 0.0;
    for i in 0..pts.len() - 1 {
        let a = pts[i];
        let b = pts[i + 1];
        let l = ((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1])).sqrt();
        if acc + l >= s || i + 2 == pts.len() {
            let t = ((s - acc) / l).clamp(0.0, 1.0);
            let d = [(b[0] - a[0]) / l, (b[1] - a[1]) / l];
            // Travelling with increasing x (right side), outward is to the left: (-dy, dx)
            // points to +y at the chin and +x laterally.
            return (
                [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])],
                [-d[1], d[0]],
            );
        }
        acc += l;
    }
    (pts[0], [0.0, 1.0])
}

impl Shape {
    /// Builds the model. Parameters must have been validated.
    pub fn new(params: &MandibleParams) -> Self {
        let p = params;
        let hs = p.symphysis_height;
        let theta = dmath::radians(p.gonial_angle_deg);
        let (ct, st) = (dmath::cos(theta), dmath::sin(theta));
        // Labial offset at the pogonion height; the plan curve's chin point sits this far
        // behind pogonion.
        let t_out_pog = 0.36 * p.symphysis_thickness + p.chin_prominence;
        let yc = p.body_length - t_out_pog;
        let phi = dmath::radians(CONDYLE_AXIS_DEG);
        let (cphi, sphi) = (dmath::cos(phi), dmath::sin(phi));

        let mut sides = [None, None];
        let mut heads = [None, None];
        let mut side_pts: [Vec<[f64; 2]>; 2] = [Vec::new(), Vec::new()];
        for (k, sign) in [(0usize, 1.0f64), (1, -1.0)] {
            let f = 1.0 + sign * p.asymmetry * 0.5;
            let xg = 0.5 * p.bigonial_breadth * f;
            let h = p.ramus_height * f;
            let half_bicondylar = 0.5 * p.bicondylar_breadth * f;
            let (_, s_g) = plan_side(xg, yc, 0.0, 0.0);
            let e_post = [-ct, st];
            let e_ant = [-st, -ct];
            let g0 = [s_g + 3.0, 0.8];
            let bis = {
                let v = [-1.0 + e_post[0], e_post[1]];
                let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
                [v[0] / l, v[1] / l]
            };
            let gonion = [g0[0] + 3.0 * bis[0], g0[1] + 3.0 * bis[1]];
            let dir = {
                let v = [e_post[0] + 0.07 * e_ant[0], e_post[1] + 0.07 * e_ant[1]];
                let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
                [v[0] / l, v[1] / l]
            };
            let condylion = [gonion[0] + h * dir[0], gonion[1] + h * dir[1]];
            let c_si = 0.6 * p.condyle_width;
            let head_center = [condylion[0], condylion[1] - c_si];
            let dck = p.ramus_breadth + 2.0;
            let notch = [condylion[0] - 0.45 * dck, condylion[1] - p.notch_depth];
            let coronion = [condylion[0] - dck, condylion[1] + p.coronoid_rise];
            // Solve the ramus flare so the lateral condylar pole lands at half the
            // bicondylar breadth (bisection; the pole's x grows with the flare).
            let radii = [0.5 * p.condyle_length, 0.5 * p.condyle_width, c_si];
            let axes = [
                Vector3::new(sign * cphi, sphi, 0.0),
                Vector3::new(-sign * sphi, cphi, 0.0),
                Vector3::new(0.0, 0.0, 1.0),
            ];
            // Place the head so that its lateral pole lands at half the bicondylar breadth:
            // first shift it along the sheet normal (heads project medially, w in
            // [-9, 3] mm), then, if that is not enough, flare the ramus (bisections; the
            // pole's x grows with both).
            let head_at = |flare: f64, w: f64| {
                let (pts, _) = plan_side(xg, yc, flare, head_center[0] + 1.0);
                let (c, nrm) = plan_side_at(&pts, head_center[0]);
                Point3::new(
                    sign * (c[0] + w * nrm[0]),
                    c[1] + w * nrm[1],
                    head_center[1],
                )
            };
            let pole_x = |c: Point3<f64>| c.x.abs() + radii[0] * cphi;
            let bisect = |mut lo: f64, mut hi: f64, f: &dyn Fn(f64) -> f64| {
                for _ in 0..50 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid) < half_bicondylar {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            };
            let (w_lo, w_hi) = (-9.0, 3.0);
            let mut flare = 0.0;
            let mut w = bisect(w_lo, w_hi, &|w| pole_x(head_at(0.0, w)));
            if (pole_x(head_at(0.0, w)) - half_bicondylar).abs() > 1e-6 {
                w = if pole_x(head_at(0.0, w_lo)) > half_bicondylar {
                    w_lo
                } else {
                    w_hi
                };
                flare = bisect(-80.0, 200.0, &|f| pole_x(head_at(f, w)));
            }
            let center = head_at(flare, w);
            let s_end = condylion[0] + 30.0;
            let (pts, s_one) = plan_side(xg, yc, flare, s_end);
            side_pts[k] = pts;
            heads[k] = Some(Ellipsoid {
                center,
                axes,
                radii,
            });
            sides[k] = Some(Side {
                sign,
                half_bigonial: xg,
                ramus_height: h,
                half_bicondylar,
                s_gonion: s_one,
                g0,
                e_post,
                e_ant,
                gonion,
                condylion,
                head_center,
                notch,
                coronion,
                junction: [
                    g0[0] + (p.ramus_breadth + 9.0) * e_ant[0] + 0.2 * h * e_post[0],
                    g0[1] + (p.ramus_breadth + 9.0) * e_ant[1] + 0.2 * h * e_post[1],
                ],
                flare,
            });
        }
        let sides = [
            sides[0].unwrap_or_else(unreachable_side),
            sides[1].unwrap_or_else(unreachable_side),
        ];
        let heads = [
            heads[0].unwrap_or_else(unreachable_head),
            heads[1].unwrap_or_else(unreachable_head),
        ];

        // The whole plan curve, left end to right end (x from − to +).
        let mut plan_pts: Vec<[f64; 2]> = side_pts[1].iter().rev().map(|q| [-q[0], q[1]]).collect();
        let plan_s0_index = plan_pts.len() - 1;
        plan_pts.extend(side_pts[0].iter().skip(1).copied());
        // Travelling with increasing x the right-hand normal points inwards (−y at the
        // chin); the map flips the sign so that w > 0 is outward.
        let plan = Polyline::new(plan_pts, false);
        let plan_s0 = plan.cum[plan_s0_index];

        // The lateral profile: right half menton → infradentale, left half mirrored.
        let right = profile_half(p, &sides[0], hs);
        let left = profile_half(p, &sides[1], hs);
        let mut ctrl: Vec<[f64; 2]> = right.clone();
        for q in left.iter().rev().skip(1).take(left.len() - 2) {
            ctrl.push([-q[0], q[1]]);
        }
        let mut poly = ctrl;
        for _ in 0..3 {
            let n = poly.len();
            let mut next = Vec::with_capacity(2 * n);
            for i in 0..n {
                let a = poly[i];
                let b = poly[(i + 1) % n];
                next.push([0.75 * a[0] + 0.25 * b[0], 0.75 * a[1] + 0.25 * b[1]]);
                next.push([0.25 * a[0] + 0.75 * b[0], 0.25 * a[1] + 0.75 * b[1]]);
            }
            poly = next;
        }
        let profile = Polyline::new(poly, true);

        // Perturbation waves.
        let mut rng = Pcg32::new(p.perturbation_seed, 0xD15_7AB);
        let mut waves = Vec::new();
        for _ in 0..8 {
            let mut d = [rng.normal(), rng.normal(), rng.normal()];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-9);
            let wavelength = rng.range(35.0, 80.0);
            let k = 2.0 * std::f64::consts::PI / wavelength;
            for c in &mut d {
                *c *= k / l;
            }
            let phase = rng.range(0.0, 2.0 * std::f64::consts::PI);
            waves.push((d, phase, 0.0));
        }
        let wave_amp = p.perturbation_amplitude / 4.0;

        let wmax = 0.6 * p.symphysis_thickness + p.chin_prominence + 0.6 * p.body_thickness + 4.0;
        // Bounds.
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for q in &plan.pts {
            lo[0] = lo[0].min(q[0]);
            hi[0] = hi[0].max(q[0]);
            lo[1] = lo[1].min(q[1]);
            hi[1] = hi[1].max(q[1]);
        }
        for q in &profile.pts {
            lo[2] = lo[2].min(q[1]);
            hi[2] = hi[2].max(q[1]);
        }
        for hd in &heads {
            for k in 0..3 {
                let ext = hd.radii.iter().fold(0.0f64, |m, r| m.max(*r));
                lo[k] = lo[k].min(hd.center[k] - ext);
                hi[k] = hi[k].max(hd.center[k] + ext);
            }
        }
        let margin = wmax + 2.0 * p.perturbation_amplitude + 3.0;
        for k in 0..2 {
            lo[k] -= margin;
            hi[k] += margin;
        }
        lo[2] -= 3.0 + 2.0 * p.perturbation_amplitude;
        hi[2] += 3.0 + 2.0 * p.perturbation_amplitude;
        let mut shape = Self {
            params: p.clone(),
            sides,
            plan,
            plan_s0,
            profile,
            heads,
            waves,
            wave_amp,
            wmax,
            plan_raster: Raster {
                origin: [0.0; 2],
                h: 1.0,
                n: [0, 0],
                data: Vec::new(),
            },
            profile_raster: Raster {
                origin: [0.0; 2],
                h: 1.0,
                n: [0, 0],
                data: Vec::new(),
            },
            profile_box: ([0.0; 2], [0.0; 2]),
            bounds: (lo, hi),
        };
        // Tabulate the plan map and the profile (distance, thicknesses) on 0.25 mm rasters:
        // the field then costs a few interpolations instead of polyline searches.
        let raster_h = 0.25;
        shape.plan_raster = Raster::build(
            [lo[0] - 1.0, lo[1] - 1.0],
            [hi[0] + 1.0, hi[1] + 1.0],
            raster_h,
            |x, y| {
                let (s, w) = shape.plan_map(x, y);
                [s, w]
            },
        );
        let mut plo = [f64::INFINITY; 2];
        let mut phi = [f64::NEG_INFINITY; 2];
        for q in &shape.profile.pts {
            for k in 0..2 {
                plo[k] = plo[k].min(q[k]);
                phi[k] = phi[k].max(q[k]);
            }
        }
        let pad = 4.0;
        let (plo, phi) = ([plo[0] - pad, plo[1] - pad], [phi[0] + pad, phi[1] + pad]);
        shape.profile_box = (plo, phi);
        shape.profile_raster = Raster::build(plo, phi, raster_h, |s, z| {
            let d = shape.profile_distance(s, z);
            let (to, ti) = shape.thickness(s, z);
            [d, to, ti]
        });
        let mut tmax = 0.0f64;
        for v in &shape.profile_raster.data {
            if v[0] < 0.0 {
                tmax = tmax.max(v[1]).max(v[2]);
            }
        }
        shape.wmax = tmax;
        shape
    }

    /// Side record for a signed arclength.
    fn side_of(&self, s: f64) -> &Side {
        if s >= 0.0 {
            &self.sides[0]
        } else {
            &self.sides[1]
        }
    }

    /// Plan map: (x, y) → (s, w), s signed arclength from the midline (left < 0), w > 0 outward.
    pub fn plan_map(&self, x: f64, y: f64) -> (f64, f64) {
        let (d, i, t) = self.plan.signed_distance([x, y]);
        let s = self.plan.cum[i] + t * self.plan.seg_len[i] - self.plan_s0;
        (s, -d)
    }

    /// Tabulated plan map (outside the raster: far away, w = 1e3).
    pub fn plan_map_fast(&self, x: f64, y: f64) -> (f64, f64) {
        match self.plan_raster.get(x, y) {
            Some([s, w]) => (s, w),
            None => (0.0, 1e3),
        }
    }

    /// The 3D point at sheet coordinates (s, z, w).
    pub fn sheet_point(&self, s: f64, z: f64, w: f64) -> Point3<f64> {
        let target = s + self.plan_s0;
        let cum = &self.plan.cum;
        let i = match cum.binary_search_by(|c| c.total_cmp(&target)) {
            Ok(i) => i.min(self.plan.seg_count - 1),
            Err(i) => i.saturating_sub(1).min(self.plan.seg_count - 1),
        };
        let t = ((target - cum[i]) / self.plan.seg_len[i]).clamp(0.0, 1.0);
        let a = self.plan.pts[i];
        let b = self.plan.pts[i + 1];
        let nrm = self.plan.seg_normal[i];
        // Outward is minus the right-hand normal (see `plan_map`).
        Point3::new(
            a[0] + t * (b[0] - a[0]) - w * nrm[0],
            a[1] + t * (b[1] - a[1]) - w * nrm[1],
            z,
        )
    }

    /// Signed distance of (s, z) to the profile outline (negative inside).
    pub fn profile_distance(&self, s: f64, z: f64) -> f64 {
        self.profile.signed_distance([s, z]).0
    }

    /// Area enclosed by the profile outline (shoelace formula), mm².
    pub fn profile_area(&self) -> f64 {
        let p = &self.profile.pts;
        let n = p.len();
        let mut a = 0.0;
        for i in 0..n {
            let (u, v) = (p[i], p[(i + 1) % n]);
            a += u[0] * v[1] - v[0] * u[1];
        }
        0.5 * a.abs()
    }

    /// The smoothed profile outline, counter-clockwise in (s, z).
    pub fn profile_points(&self) -> &[[f64; 2]] {
        &self.profile.pts
    }

    /// Outer and inner half-thickness at (s, z).
    pub fn thickness(&self, s: f64, z: f64) -> (f64, f64) {
        let p = &self.params;
        let side = self.side_of(s);
        let a = s.abs();
        let sg = side.s_gonion;
        let hs = p.symphysis_height;
        let zeta = (z / hs).clamp(0.0, 1.2);
        // Symphysis and chin.
        let ts = p.symphysis_thickness;
        let chin_width = 9.0 + 9.0 * (1.0 - zeta).max(0.0);
        let sym_out = lerp(0.36 * ts, 0.27 * ts, zeta)
            + p.chin_prominence * bump(zeta, 0.28, 0.32) * bump(a, 0.0, chin_width)
            - 0.6 * bump(zeta, 0.74, 0.16) * bump(a, 0.0, 14.0);
        let sym_in = lerp(0.52 * ts, 0.30 * ts, smoothstep(0.15, 1.0, zeta));
        // Body.
        let tb = p.body_thickness;
        let zb = (z / p.body_height).clamp(0.0, 1.2);
        let body_out =
            0.5 * tb * (1.0 + 0.08 * (1.0 - zb)) + 1.0 * bump(a, 13.0, 8.0) * bump(zeta, 0.14, 0.2);
        let body_in = 0.5 * tb * (1.0 + 0.05 * (1.0 - zb))
            + 0.6 * bump(zb, 0.75, 0.3) * bump(a, 0.62 * sg, 18.0);
        // Ramus: thinner coronoid, thicker condylar neck.
        let half_rt = 0.5 * p.ramus_thickness;
        let zn = side.notch[1];
        let coronoid = smoothstep(zn - 12.0, side.coronion[1], z)
            * (1.0 - smoothstep(side.notch[0] - 6.0, side.notch[0] + 2.0, a));
        let neck = smoothstep(zn - 14.0, zn, z) * smoothstep(side.notch[0], side.notch[0] + 8.0, a);
        let ram = half_rt * (1.0 - 0.42 * coronoid + 0.25 * neck);
        let w_sym = 1.0 - smoothstep(6.0, 28.0, a);
        let w_ram = smoothstep(sg - 34.0, sg - 8.0, a).max(
            smoothstep(p.body_height + 2.0, p.body_height + 12.0, z)
                * smoothstep(0.6 * sg, sg - 14.0, a),
        );
        let out = lerp(lerp(body_out, sym_out, w_sym), ram, w_ram);
        let inn = lerp(lerp(body_in, sym_in, w_sym), ram, w_ram);
        (out.max(1.0), inn.max(1.0))
    }

    /// Outer and inner surface offsets `(W_out, W_in)` of the sheet at (s, z), or `None`
    /// outside the profile.
    pub fn surface_offsets(&self, s: f64, z: f64) -> Option<(f64, f64)> {
        let d = self.profile_distance(s, z);
        if d > 0.0 {
            return None;
        }
        let (to, ti) = self.thickness(s, z);
        let r = (0.5 * (to + ti)).clamp(1.5, 7.0);
        let t = (-d / r).min(1.0);
        let rho = (t * (2.0 - t)).sqrt();
        Some((to * rho, ti * rho))
    }

    /// Field of the sheet alone at sheet coordinates (tabulated profile).
    fn sheet_field(&self, s: f64, w: f64, z: f64) -> f64 {
        if w.abs() > self.wmax + 3.0 {
            return w.abs() - self.wmax;
        }
        let Some([d, to, ti]) = self.profile_raster.get(s, z) else {
            // Outside the padded profile box: at least `pad` away from the outline.
            let (lo, hi) = self.profile_box;
            let ds = (lo[0] - s).max(s - hi[0]).max(0.0);
            let dz = (lo[1] - z).max(z - hi[1]).max(0.0);
            return (ds * ds + dz * dz + w * w).sqrt().max(1.0);
        };
        if d >= 0.0 {
            return (d * d + w * w).sqrt();
        }
        let r = (0.5 * (to + ti)).clamp(1.5, 7.0);
        let t = (-d / r).min(1.0);
        let rho = (t * (2.0 - t)).sqrt();
        (w - to * rho).max(-w - ti * rho)
    }

    /// Perturbation δ(p).
    fn perturbation(&self, p: &Point3<f64>) -> f64 {
        if self.wave_amp == 0.0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for (k, phase, _) in &self.waves {
            sum += dmath::sin(k[0] * p.x + k[1] * p.y + k[2] * p.z + phase);
        }
        self.wave_amp * sum
    }

    /// The field with a precomputed plan map (for grid columns).
    pub fn field_with_plan(&self, p: &Point3<f64>, s: f64, w: f64) -> f64 {
        let mut f = self.sheet_field(s, w, p.z);
        for hd in &self.heads {
            f = smin(f, hd.field(p), HEAD_BLEND);
        }
        // Far outside, the perturbation cannot change the sign: skip it.
        if f > 2.0 * self.params.perturbation_amplitude + 2.0 {
            return f;
        }
        f - self.perturbation(p)
    }

    /// The implicit field (negative inside), mm-like.
    pub fn field(&self, p: &Point3<f64>) -> f64 {
        let (s, w) = self.plan_map_fast(p.x, p.y);
        self.field_with_plan(p, s, w)
    }

    /// Forward-difference gradient (step 0.005 mm) given `f = field(p)`.
    pub fn gradient(&self, p: &Point3<f64>, f: f64) -> Vector3<f64> {
        let h = 0.005;
        let mut g = Vector3::zeros();
        for k in 0..3 {
            let mut a = *p;
            a[k] += h;
            g[k] = (self.field(&a) - f) / h;
        }
        g
    }

    /// Projects a point onto the zero set with a few Newton steps along the gradient.
    pub fn project(&self, p: &Point3<f64>) -> Point3<f64> {
        let mut q = *p;
        for _ in 0..4 {
            let f = self.field(&q);
            if f.abs() < 1e-5 {
                break;
            }
            let g = self.gradient(&q, f);
            let g2 = g.norm_squared();
            if g2 < 1e-12 {
                break;
            }
            let mut step = g * (f / g2);
            let l = step.norm();
            if l > 1.0 {
                step *= 1.0 / l;
            }
            q -= step;
        }
        q
    }
}

fn unreachable_side() -> Side {
    // Both sides are always built in `Shape::new`; this only satisfies the type checker
    // without `unwrap`.
    Side {
        sign: 1.0,
        half_bigonial: 0.0,
        ramus_height: 0.0,
        half_bicondylar: 0.0,
        s_gonion: 0.0,
        g0: [0.0; 2],
        e_post: [0.0; 2],
        e_ant: [0.0; 2],
        gonion: [0.0; 2],
        condylion: [0.0; 2],
        head_center: [0.0; 2],
        notch: [0.0; 2],
        coronion: [0.0; 2],
        junction: [0.0; 2],
        flare: 0.0,
    }
}

fn unreachable_head() -> Ellipsoid {
    Ellipsoid {
        center: Point3::origin(),
        axes: [Vector3::x(), Vector3::y(), Vector3::z()],
        radii: [1.0; 3],
    }
}

/// Control points of one half of the profile, menton (0, 0) to infradentale (0, hs), in
/// (|s|, z), counter-clockwise.
fn profile_half(p: &MandibleParams, side: &Side, hs: f64) -> Vec<[f64; 2]> {
    let sg = side.s_gonion;
    let h = side.ramus_height;
    let br = p.ramus_breadth;
    let rp = |a: f64, hh: f64| {
        [
            side.g0[0] + a * side.e_ant[0] + hh * side.e_post[0],
            side.g0[1] + a * side.e_ant[1] + hh * side.e_post[1],
        ]
    };
    let lower =
        |s: f64| -> f64 { 1.6 * smoothstep(0.0, 0.6 * sg, s) + 0.8 * bump(s, sg - 15.0, 9.0) };
    let mut v = vec![
        [0.0, 0.0],
        [0.12 * sg, lower(0.12 * sg)],
        [0.3 * sg, lower(0.3 * sg)],
        [0.5 * sg, lower(0.5 * sg)],
        [sg - 26.0, lower(sg - 26.0)],
        [sg - 15.0, lower(sg - 15.0)],
        side.g0,
        rp(0.0, 18.0),
        rp(0.9, 0.40 * h),
        rp(1.6, 0.70 * h),
    ];
    let hc = side.head_center;
    let cw = 0.5 * p.condyle_width;
    let cz = 0.6 * p.condyle_width;
    v.push([hc[0] + 0.85 * cw, hc[1] - 0.9 * cz]);
    v.push([hc[0] + 0.9 * cw, hc[1] + 0.1 * cz]);
    v.push([hc[0] + 0.5 * cw, hc[1] + 0.6 * cz]);
    v.push([hc[0] - 0.5 * cw, hc[1] + 0.6 * cz]);
    v.push([hc[0] - 0.9 * cw, hc[1] + 0.1 * cz]);
    let neck_front = [hc[0] - 1.1 * cw - 1.5, hc[1] - 1.3 * cz - 1.5];
    v.push(neck_front);
    let n = side.notch;
    let k = side.coronion;
    v.push([
        n[0] + 0.45 * (neck_front[0] - n[0]),
        n[1] + 0.22 * (neck_front[1] - n[1]),
    ]);
    v.push(n);
    v.push([n[0] - 0.4 * (n[0] - k[0]), n[1] + 0.18 * (k[1] - n[1])]);
    v.push([k[0] + 0.18 * (n[0] - k[0]), k[1] - 0.45 * (k[1] - n[1])]);
    v.push([k[0] + 0.3, k[1] - 0.2]);
    v.push([k[0] - 0.6, k[1] - 0.4]);
    v.push([k[0] - 1.8, k[1] - 4.0]);
    v.push([k[0] - 2.8, k[1] - 10.0]);
    v.push(rp(br - 1.0, 0.47 * h));
    let alveolar = |s: f64| lower(s) + lerp(hs, p.body_height, smoothstep(0.05 * sg, 0.55 * sg, s));
    let junction = rp(br + 9.0, 0.2 * h);
    v.push(junction);
    v.push([0.55 * sg, alveolar(0.55 * sg)]);
    v.push([0.38 * sg, alveolar(0.38 * sg)]);
    v.push([0.22 * sg, alveolar(0.22 * sg)]);
    v.push([0.1 * sg, alveolar(0.1 * sg)]);
    v.push([0.0, hs]);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lateral_condylar_pole_matches_bicondylar_breadth() {
        let p = MandibleParams::default();
        let shape = Shape::new(&p);
        for (k, hd) in shape.heads.iter().enumerate() {
            let pole = hd.center + hd.axes[0] * hd.radii[0];
            assert!(
                (pole.x.abs() - 0.5 * p.bicondylar_breadth).abs() < 0.05,
                "side {k}: pole x {} flare {} center {:?}",
                pole.x,
                shape.sides[k].flare,
                hd.center
            );
        }
    }
}
