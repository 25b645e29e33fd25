//! A closed, outward-oriented triangle mesh of a spherical product with a proven Hausdorff
//! bound (the interference check of [`crate::planning::collision`] widens its verdicts by it).
//!
//! # The patches are bicubic Bézier patches
//! On a profile segment `i` (local `s ∈ [0, 1]`) and a section segment `j` (local `t`), with the
//! Bézier points `F_k = (F1_k, F2_k)` of `f` and `G_l = (G1_l, G2_l)` of `g` (restricted by de
//! Casteljau to a sub-interval), `s(u, v) = (f1 g1, f1 g2, f2)` is the tensor-product Bézier
//! patch `Σ_kl B_k(s) B_l(t) P_kl` with control net
//!
//! `P_kl = (F1_k G1_l, F1_k G2_l, F2_k)`, `k, l = 0..3`,
//!
//! because a product of Bernstein expansions is the tensor-product expansion, and `f2` does not
//! depend on `t` (`Σ_l B_l = 1`).
//!
//! # The bound
//! A cell `[s0, s1] × [t0, t1]` becomes two triangles over the parameter triangles `s ≥ t` and
//! `t ≥ s` (after rescaling the cell to `[0, 1]²`), with the mesh vertices `A = V(s0, t0)`,
//! `B = V(s1, t0)`, `C = V(s1, t1)`, `D = V(s0, t1)`. Let `L_T` be the affine map of the
//! parameter triangle onto its mesh triangle, extended affinely to the whole square. An affine
//! function has the tensor Bernstein coefficients `L_T(k/3, l/3)` (linear precision), so
//! `S − L_T = Σ B_k B_l (P_kl − L_T(k/3, l/3))` and, the Bernstein weights being a partition of
//! unity and the norm convex,
//!
//! `|S(s, t) − L_T(s, t)| ≤ δ_T = max_kl |P_kl − L_T(k/3, l/3)|` on the whole square.
//!
//! Every surface point `S(s, t)` of the parameter triangle `T` is then within `δ_T` of the mesh
//! point `L_T(s, t)`, and every mesh point `L_T(s, t)` within `δ_T` of the surface point
//! `S(s, t)`: the Hausdorff distance of mesh and surface is at most `max δ_T`. Cells are
//! bisected (in `s` where the control net's second differences along `s` are at least half the
//! largest, likewise in `t`; both when the twist dominates) until `δ_T ≤ tol`. The splits are
//! made on a global tensor grid (one list of breakpoints per profile segment and one per section
//! segment), so the mesh has no T-junction: it is closed. `δ_T` is computed in floating point
//! and reported widened by `1e-12` relatively and `4ε` of the object's size.
//!
//! # Poles
//! At `u = 0` and `u = m` the profile meets the axis: every vertex of that grid row is the
//! pole. A cell touching a pole has two equal corners, so one of its triangles degenerates to a
//! segment; it is left out of the mesh (no zero-area triangle reaches parry), and the bound stays
//! valid: its `L_T` maps into the edge the cell's other triangle shares with it. The pole is one
//! vertex with a fan of triangles around it.
//!
//! # Orientation
//! With `σ` the sign relating `s_u × s_v` to the outward normal ([`SphericalProduct::normal_at`]),
//! the triangles `(A, B, C)`, `(A, C, D)` have normals along `s_u × s_v`; they are reversed when
//! `σ < 0`, so every triangle is counter-clockwise seen from outside.
use nalgebra::{Vector2, Vector3};

use crate::error::Result;
use crate::geometry::bspline::restrict_points;
use crate::geometry::mesh::refine::{
    bisect, check_tolerance, split_directions, too_fine, widen, MAX_MESH_VERTICES,
};
use crate::geometry::mesh::tessellation::{Tessellate, TriangleMesh};
use crate::geometry::spherical_product::SphericalProduct;

/// The control net `P_kl` of the patch over profile Bézier points `f` and section points `g`.
pub fn patch_net(f: &[Vector2<f64>; 4], g: &[Vector2<f64>; 4]) -> [[Vector3<f64>; 4]; 4] {
    let mut p = [[Vector3::zeros(); 4]; 4];
    for k in 0..4 {
        for l in 0..4 {
            p[k][l] = Vector3::new(f[k].x * g[l].x, f[k].x * g[l].y, f[k].y);
        }
    }
    p
}

/// `δ` of the two triangles `(A, B, C)` over `s ≥ t` and `(A, C, D)` over `t ≥ s` against the
/// control net (module docs), and the net's largest second differences along `s` and `t`.
pub fn cell_deviation(p: &[[Vector3<f64>; 4]; 4], corners: &[Vector3<f64>; 4]) -> (f64, f64, f64) {
    let [a, b, c, d] = corners;
    let mut dev: f64 = 0.0;
    for k in 0..4 {
        for l in 0..4 {
            let (s, t) = (k as f64 / 3.0, l as f64 / 3.0);
            let l1 = a + (b - a) * s + (c - b) * t;
            let l2 = a + (c - d) * s + (d - a) * t;
            dev = dev.max((p[k][l] - l1).norm()).max((p[k][l] - l2).norm());
        }
    }
    let (mut ds, mut dt): (f64, f64) = (0.0, 0.0);
    for k in 1..3 {
        for l in 0..4 {
            ds = ds.max((p[k - 1][l] - p[k][l] * 2.0 + p[k + 1][l]).norm());
            dt = dt.max((p[l][k - 1] - p[l][k] * 2.0 + p[l][k + 1]).norm());
        }
    }
    (dev, ds, dt)
}

/// A grid node of one curve: segment and local parameter.
#[derive(Clone, Copy)]
struct Node {
    seg: usize,
    t: f64,
}

/// The nodes of a curve with per-segment breakpoints (`0` … `1` each); consecutive segments
/// share their joint, listed once (as the start of the later segment).
fn nodes(breaks: &[Vec<f64>]) -> Vec<Node> {
    let mut out = Vec::new();
    for (i, b) in breaks.iter().enumerate() {
        for &t in &b[..b.len() - 1] {
            out.push(Node { seg: i, t });
        }
    }
    let last = breaks.len() - 1;
    out.push(Node { seg: last, t: 1.0 });
    out
}

impl Tessellate for SphericalProduct {
    type Output = TriangleMesh;

    /// The mesh of the module docs, with `error_bound ≤ tol`.
    fn tessellate(&self, tol: f64) -> Result<TriangleMesh> {
        let size = crate::geometry::surface::Surface::scale(self);
        check_tolerance(tol, size)?;
        let prof = self.profile();
        let sec = self.section();
        let (m, n) = (prof.n_segments(), sec.n_segments());
        let mut ub: Vec<Vec<f64>> = vec![vec![0.0, 0.5, 1.0]; m];
        let mut vb: Vec<Vec<f64>> = vec![vec![0.0, 0.5, 1.0]; n];
        loop {
            let nu: usize = ub.iter().map(|b| b.len() - 1).sum();
            let nv: usize = vb.iter().map(|b| b.len() - 1).sum();
            if (nu + 1) * nv > MAX_MESH_VERTICES {
                return Err(too_fine(tol));
            }
            let un = nodes(&ub);
            let vn = nodes(&vb);
            // profile and section values at the nodes (the mesh vertices are their products)
            let fv: Vec<Vector2<f64>> = un.iter().map(|q| prof.segment(q.seg).eval(q.t)).collect();
            let gv: Vec<Vector2<f64>> = vn[..nv]
                .iter()
                .map(|q| sec.segment(q.seg).eval(q.t))
                .collect();
            let vert = |a: usize, b: usize| -> Vector3<f64> {
                if a == 0 || a == nu {
                    Vector3::new(0.0, 0.0, fv[a].y)
                } else {
                    let (f, g) = (fv[a], gv[b % nv]);
                    Vector3::new(f.x * g.x, f.x * g.y, f.y)
                }
            };
            let mut split_u: Vec<Vec<bool>> = ub.iter().map(|b| vec![false; b.len() - 1]).collect();
            let mut split_v: Vec<Vec<bool>> = vb.iter().map(|b| vec![false; b.len() - 1]).collect();
            let mut worst: f64 = 0.0;
            let mut any = false;
            let mut a = 0;
            for (i, bi) in ub.iter().enumerate() {
                for ki in 0..bi.len() - 1 {
                    let fnet = restrict_points(&prof.segment(i).bezier, bi[ki], bi[ki + 1]);
                    let mut b = 0;
                    for (j, bj) in vb.iter().enumerate() {
                        for kj in 0..bj.len() - 1 {
                            let gnet = restrict_points(&sec.segment(j).bezier, bj[kj], bj[kj + 1]);
                            let net = patch_net(&fnet, &gnet);
                            let corners = [
                                vert(a, b),
                                vert(a + 1, b),
                                vert(a + 1, b + 1),
                                vert(a, b + 1),
                            ];
                            let (dev, ds, dt) = cell_deviation(&net, &corners);
                            let dev = widen(dev, size);
                            worst = worst.max(dev);
                            if dev > tol {
                                any = true;
                                let (su, sv) = split_directions(ds, dt);
                                split_u[i][ki] |= su;
                                split_v[j][kj] |= sv;
                            }
                            b += 1;
                        }
                    }
                    a += 1;
                }
            }
            if !any {
                return Ok(assemble(self, nu, nv, &vert, worst));
            }
            for (b, split) in ub.iter_mut().zip(&split_u) {
                bisect(b, split, tol)?;
            }
            for (b, split) in vb.iter_mut().zip(&split_v) {
                bisect(b, split, tol)?;
            }
        }
    }
}

/// The vertices and oriented triangles of a `nu × nv` grid with the two pole rows collapsed.
fn assemble(
    s: &SphericalProduct,
    nu: usize,
    nv: usize,
    vert: &dyn Fn(usize, usize) -> Vector3<f64>,
    error_bound: f64,
) -> TriangleMesh {
    // vertex 0: north pole; then rows 1..nu-1 of nv vertices; last: south pole
    let mut vertices = vec![vert(0, 0)];
    for a in 1..nu {
        for b in 0..nv {
            vertices.push(vert(a, b));
        }
    }
    let south = vertices.len() as u32;
    vertices.push(vert(nu, 0));
    let id = |a: usize, b: usize| -> u32 {
        if a == 0 {
            0
        } else if a == nu {
            south
        } else {
            (1 + (a - 1) * nv + b % nv) as u32
        }
    };
    // σ from the surface: is s_u × s_v outward?
    let m = s.m() as f64;
    let d = s.derivatives(0.5 * m, 0.0);
    let flip = d.su.cross(&d.sv).dot(&s.normal_at(0.5 * m, 0.0)) < 0.0;
    let mut triangles = Vec::with_capacity(2 * nu * nv);
    let mut push = |t: [u32; 3]| {
        if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
            triangles.push(if flip { [t[0], t[2], t[1]] } else { t });
        }
    };
    for a in 0..nu {
        for b in 0..nv {
            let (pa, pb, pc, pd) = (id(a, b), id(a + 1, b), id(a + 1, b + 1), id(a, b + 1));
            push([pa, pb, pc]);
            push([pa, pc, pd]);
        }
    }
    TriangleMesh {
        vertices,
        triangles,
        error_bound,
    }
}
