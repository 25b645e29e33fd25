//! A closed, outward-oriented triangle mesh of a superquadric with a proven Hausdorff bound,
//! from convexity (no derivative bound is needed, and none would be finite on the coordinate
//! planes, where the curvature of a superquadric can be infinite).
//!
//! # The body is convex
//! With `p = 2/e1 > 1` and `q = 2/e2 > 1` (the exponents lie in `(0, 2)`),
//! `N(x) = (‖(x/a1, y/a2)‖_q^p + |z/a3|^p)^{1/p}` is a norm (an `ℓ_p` norm of the non-negative
//! pair `(‖·‖_q, |·|)`), and `F = N^p`; so the solid `K = {F ≤ 1}` is convex, symmetric about
//! the origin, and its boundary is `C¹` with outward normal `∇F/|∇F|` everywhere.
//!
//! # The mesh
//! The six cube-sphere charts share one grid per coordinate axis, `G_x, G_y, G_z ⊂ [−1, 1]`;
//! a mesh vertex is the surface point `t(d) d` ([`Superquadric::point_along`]) of a lattice
//! direction `d = (G_x[i], G_y[j], G_z[k])` with one coordinate `±1`, keyed by its integer
//! indices, so faces meet without cracks. Each grid cell gives two triangles, oriented so that their normal points away
//! from the origin (outward: the origin is inside `K`).
//!
//! # The bound, per triangle `T` with vertices `v_i = t_i d_i`
//! Let `τ` be the cone spanned by `d_1, d_2, d_3` and `Σ = ∂K ∩ τ` the surface over `T`. Each ray
//! `d ∈ τ` meets `T` at `y = λ d` and `Σ` at `x = t(d) d`; `T ⊂ K` (convexity) gives `λ ≤ t(d)`.
//! So `Σ` lies in the polyhedron
//!
//! `R = τ ∩ {ν·x ≥ c} ∩ ⋂_i {n_i · x ≤ n_i · v_i}`,
//!
//! `ν` the unit normal of `T`'s plane `ν·x = c`, `n_i` the outward normals at the vertices (`K`
//! lies below every tangent plane). The radial distance of `x` to `y` is
//! `|x| − |y| = (ν·x − c) / cos∠(x, ν) ≤ h / cos_min` with `h = max_R (ν·x − c)` (a linear
//! programme, maximised at a vertex of `R`: all 35 triples of its 7 planes are tried) and
//! `cos_min = min_i ν·d_i/|d_i|` (the angle to `ν` is quasi-convex on `τ`, largest at an edge
//! ray). Every point of `Σ` is then within `h / cos_min` of `T` and every point of `T` within it
//! of `Σ`, along the same ray: this bounds the Hausdorff distance. When `R` is unbounded (a
//! recession ray among the cross products of two of its six homogeneous planes), or the bound
//! exceeds `tol`, the cell's grid interval(s) along the direction(s) whose edges sag most (the
//! distance of the surface point over an edge's middle direction from the edge's midpoint, at
//! least half the larger) are bisected, on every face they cross. Rounding: vertices
//! within `1e-10` (relative) of feasibility count as feasible, and the reported bound is widened
//! by `1e-12` relatively and `4ε` of the size.
use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};

use crate::error::Result;
use crate::geometry::mesh::refine::{
    bisect, check_tolerance, split_directions, too_fine, widen, MAX_MESH_VERTICES,
};
use crate::geometry::mesh::tessellation::{Tessellate, TriangleMesh};
use crate::geometry::superquadric::Superquadric;

/// The bound `h / cos_min` of the module docs for one triangle with grid directions `d`,
/// surface vertices `v` and outward unit normals `n` there; `∞` when `R` is unbounded.
pub fn convex_triangle_bound(
    d: &[Vector3<f64>; 3],
    v: &[Vector3<f64>; 3],
    n: &[Vector3<f64>; 3],
) -> f64 {
    let nu = (v[1] - v[0]).cross(&(v[2] - v[0]));
    let l = nu.norm();
    if !(l > 0.0 && l.is_finite()) {
        return f64::INFINITY;
    }
    let mut nu = nu / l;
    if nu.dot(&v[0]) < 0.0 {
        nu = -nu;
    }
    let c = v.iter().map(|p| nu.dot(p)).fold(f64::INFINITY, f64::min);
    // cone sides m·x ≥ 0 through the origin
    let side = |i: usize, j: usize, k: usize| {
        let m = d[i].cross(&d[j]);
        if m.dot(&d[k]) < 0.0 {
            -m
        } else {
            m
        }
    };
    let sides = [side(0, 1, 2), side(1, 2, 0), side(2, 0, 1)];
    // a·x ≤ b for all 7
    let mut cons: Vec<(Vector3<f64>, f64)> = vec![(-nu, -c)];
    for i in 0..3 {
        cons.push((n[i], n[i].dot(&v[i])));
    }
    for m in &sides {
        cons.push((-m, 0.0));
    }
    // recession: a non-zero ray y with n_i·y ≤ 0 and m·y ≥ 0
    let homo: Vec<Vector3<f64>> = cons[1..].iter().map(|(a, _)| *a).collect();
    for i in 0..homo.len() {
        for j in i + 1..homo.len() {
            let y = homo[i].cross(&homo[j]);
            let yl = y.norm();
            if yl == 0.0 {
                continue;
            }
            for y in [y / yl, -y / yl] {
                if homo.iter().all(|a| a.dot(&y) <= 1e-12 * a.norm()) {
                    return f64::INFINITY;
                }
            }
        }
    }
    let mut h: f64 = 0.0;
    let k = cons.len();
    for a in 0..k {
        for b in a + 1..k {
            for e in b + 1..k {
                let m = Matrix3::from_rows(&[
                    cons[a].0.transpose(),
                    cons[b].0.transpose(),
                    cons[e].0.transpose(),
                ]);
                let Some(inv) = m.try_inverse() else { continue };
                let x = inv * Vector3::new(cons[a].1, cons[b].1, cons[e].1);
                if !x.iter().all(|t| t.is_finite()) {
                    continue;
                }
                let feasible = cons
                    .iter()
                    .all(|(q, r)| q.dot(&x) <= r + 1e-10 * (q.norm() * x.norm() + r.abs()));
                if feasible {
                    h = h.max(nu.dot(&x) - c);
                }
            }
        }
    }
    let cos_min = d
        .iter()
        .map(|di| nu.dot(di) / di.norm())
        .fold(f64::INFINITY, f64::min);
    if cos_min <= 0.0 {
        return f64::INFINITY;
    }
    h / cos_min
}

fn others(axis: usize) -> [usize; 2] {
    [(axis + 1) % 3, (axis + 2) % 3]
}

impl Tessellate for Superquadric {
    type Output = TriangleMesh;

    /// The mesh of the module docs, with `error_bound ≤ tol`.
    fn tessellate(&self, tol: f64) -> Result<TriangleMesh> {
        let size = self.radii().iter().copied().fold(0.0, f64::max) * 3f64.sqrt();
        check_tolerance(tol, size)?;
        let mut grids: [Vec<f64>; 3] = std::array::from_fn(|_| vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        loop {
            let k3 = grids.clone().map(|g| g.len() - 1);
            let nvert = 2 * (k3[0] * k3[1] + k3[1] * k3[2] + k3[2] * k3[0]) + 2;
            if nvert > MAX_MESH_VERTICES {
                return Err(too_fine(tol));
            }
            let mut index: HashMap<[usize; 3], u32> = HashMap::new();
            let mut vertices = Vec::new();
            let mut dirs = Vec::new();
            let mut normals = Vec::new();
            let mut triangles = Vec::new();
            let mut split: [Vec<bool>; 3] = std::array::from_fn(|a| vec![false; k3[a]]);
            let mut worst: f64 = 0.0;
            let dir_of = |key: &[usize; 3]| {
                Vector3::new(grids[0][key[0]], grids[1][key[1]], grids[2][key[2]])
            };
            let mut id = |key: [usize; 3]| -> u32 {
                *index.entry(key).or_insert_with(|| {
                    let d = dir_of(&key);
                    let x = self.point_along(&d);
                    vertices.push(x);
                    dirs.push(d);
                    normals.push(self.normal_at_point(&x));
                    (vertices.len() - 1) as u32
                })
            };
            let mut cells = Vec::new();
            for axis in 0..3 {
                let o = others(axis);
                for side in [0, k3[axis]] {
                    for i in 0..k3[o[0]] {
                        for j in 0..k3[o[1]] {
                            let key = |a: usize, b: usize| {
                                let mut k = [0; 3];
                                k[axis] = side;
                                k[o[0]] = a;
                                k[o[1]] = b;
                                k
                            };
                            let q = [
                                id(key(i, j)),
                                id(key(i + 1, j)),
                                id(key(i + 1, j + 1)),
                                id(key(i, j + 1)),
                            ];
                            cells.push((o, i, j, q));
                        }
                    }
                }
            }
            for (o, i, j, q) in cells {
                let mut failed = false;
                for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                    let g = |k: usize| t[k] as usize;
                    let v = [vertices[g(0)], vertices[g(1)], vertices[g(2)]];
                    let dd = [dirs[g(0)], dirs[g(1)], dirs[g(2)]];
                    let nn = [normals[g(0)], normals[g(1)], normals[g(2)]];
                    let bound = widen(convex_triangle_bound(&dd, &v, &nn), size);
                    worst = worst.max(bound);
                    failed |= bound > tol;
                    let outward = (v[1] - v[0]).cross(&(v[2] - v[0])).dot(&v[0]) > 0.0;
                    triangles.push(if outward { t } else { [t[0], t[2], t[1]] });
                }
                if failed {
                    // split the direction(s) whose edges sag most (sagitta of the edge midpoint)
                    let sag = |a: u32, b: u32| {
                        let (a, b) = (a as usize, b as usize);
                        let mid = self.point_along(&((dirs[a] + dirs[b]) * 0.5));
                        (mid - (vertices[a] + vertices[b]) * 0.5).norm()
                    };
                    let sa = sag(q[0], q[1]).max(sag(q[3], q[2]));
                    let sb = sag(q[0], q[3]).max(sag(q[1], q[2]));
                    let (s0, s1) = split_directions(sa, sb);
                    split[o[0]][i] |= s0;
                    split[o[1]][j] |= s1;
                }
            }
            if !split.iter().flatten().any(|&s| s) {
                return Ok(TriangleMesh {
                    vertices,
                    triangles,
                    error_bound: worst,
                });
            }
            for (grid, split) in grids.iter_mut().zip(&split) {
                bisect(grid, split, tol)?;
            }
        }
    }
}
