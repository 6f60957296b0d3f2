//! Mesh post-processing: Laplacian smoothing and volumetric colour smoothing.

use ferromol_data::Mesh;
use rayon::prelude::*;

/// Vertex adjacency in compressed rows: neighbours of `v` are `adj[start[v]..start[v + 1]]`.
pub struct Adjacency {
    /// Row starts, one per vertex plus one.
    pub start: Vec<u32>,
    /// Neighbour indices, sorted and unique per vertex.
    pub adj: Vec<u32>,
}

impl Adjacency {
    /// Builds the vertex adjacency of a mesh's triangles.
    pub fn of(mesh: &Mesh) -> Adjacency {
        let n = mesh.positions.len();
        let mut deg = vec![0u32; n + 1];
        for t in &mesh.triangles {
            for &i in t {
                deg[i as usize] += 2;
            }
        }
        let mut start = vec![0u32; n + 1];
        for v in 0..n {
            start[v + 1] = start[v] + deg[v];
        }
        let mut fill = start.clone();
        let mut adj = vec![0u32; start[n] as usize];
        for t in &mesh.triangles {
            for k in 0..3 {
                let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
                let f = &mut fill[a as usize];
                adj[*f as usize] = b;
                adj[*f as usize + 1] = c;
                *f += 2;
            }
        }
        // Each edge was listed from both of its triangles: sort and drop the repeats.
        let mut out = Vec::with_capacity(adj.len() / 2 + 1);
        let mut new_start = vec![0u32; n + 1];
        for v in 0..n {
            let row = &mut adj[start[v] as usize..start[v + 1] as usize];
            row.sort_unstable();
            let mut last = u32::MAX;
            for &x in row.iter() {
                if x != last {
                    out.push(x);
                    last = x;
                }
            }
            new_start[v + 1] = out.len() as u32;
        }
        Adjacency {
            start: new_start,
            adj: out,
        }
    }

    /// Neighbours of vertex `v`.
    pub fn neighbours(&self, v: usize) -> &[u32] {
        &self.adj[self.start[v] as usize..self.start[v + 1] as usize]
    }
}

/// Laplacian smoothing: each iteration moves every vertex by `lambda` towards the mean of its
/// neighbours. Triangles and groups are kept; normals are recomputed from the triangles when
/// the mesh had them.
pub fn laplacian_smooth(mesh: &mut Mesh, iterations: usize, lambda: f32) {
    if iterations == 0 || mesh.positions.is_empty() {
        return;
    }
    let adj = Adjacency::of(mesh);
    let mut cur = std::mem::take(&mut mesh.positions);
    let mut next = cur.clone();
    for _ in 0..iterations {
        next.par_iter_mut().enumerate().for_each(|(v, out)| {
            let nb = adj.neighbours(v);
            let p = cur[v];
            if nb.is_empty() {
                *out = p;
                return;
            }
            let mut m = [0.0f32; 3];
            for &u in nb {
                let q = cur[u as usize];
                for k in 0..3 {
                    m[k] += q[k];
                }
            }
            let inv = 1.0 / nb.len() as f32;
            *out = std::array::from_fn(|k| p[k] + lambda * (m[k] * inv - p[k]));
        });
        std::mem::swap(&mut cur, &mut next);
    }
    mesh.positions = cur;
    if mesh.normals.is_some() {
        recompute_normals(mesh);
    }
}

/// Recomputes area-weighted vertex normals from the triangles, in parallel.
pub fn recompute_normals(mesh: &mut Mesh) {
    let n = mesh.positions.len();
    let pos = &mesh.positions;
    // Per-triangle normals (length = twice the area, so large triangles weigh more).
    let face: Vec<[f32; 3]> = mesh
        .triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| pos[i as usize]);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ]
        })
        .collect();
    let mut acc = vec![[0.0f32; 3]; n];
    for (t, f) in mesh.triangles.iter().zip(&face) {
        for &i in t {
            let a = &mut acc[i as usize];
            for k in 0..3 {
                a[k] += f[k];
            }
        }
    }
    acc.par_iter_mut().for_each(|a| {
        let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if l > 0.0 {
            *a = a.map(|c| c / l);
        }
    });
    mesh.normals = Some(acc);
}

/// Mol*-style volumetric colour smoothing: every `stride`-th vertex splats its colour into a
/// grid of spacing `resolution` Å with a Gaussian kernel (σ = resolution, cut at 2 cells);
/// each vertex then reads the weighted mean back by trilinear interpolation.
///
/// `colors` has one RGBA per vertex (any range); a vertex whose neighbourhood got no weight
/// keeps its own colour. Returns one colour per entry of `colors`. A resolution so fine that
/// the grid would exceed about two million cells is coarsened.
pub fn smooth_colors(
    mesh: &Mesh,
    colors: &[[f32; 4]],
    resolution: f32,
    stride: usize,
) -> Vec<[f32; 4]> {
    let n = mesh.positions.len().min(colors.len());
    let Some((lo, hi)) = ferromol_data::structure::bounds_of(&mesh.positions[..n]) else {
        return colors.to_vec();
    };
    let stride = stride.max(1);
    const REACH: i64 = 2;
    // Each worker holds a grid: keep it to a few million cells by coarsening if needed.
    const MAX_CELLS: f64 = (1 << 21) as f64;
    let size = |res: f32| -> [usize; 3] {
        let pad = (REACH + 1) as f32 * res;
        std::array::from_fn(|k| ((hi[k] - lo[k] + 2.0 * pad) / res).ceil() as usize + 1)
    };
    let mut res = resolution.max(1e-3);
    while size(res).iter().map(|&d| d as f64).product::<f64>() > MAX_CELLS {
        res *= 1.25;
    }
    let pad = (REACH + 1) as f32 * res;
    let min = lo.map(|v| v - pad);
    let dims = size(res);
    let cells = dims[0] * dims[1] * dims[2];
    let inv = 1.0 / res;
    // Accumulated (r, g, b, a, weight), one grid per worker, summed afterwards.
    // One grid per worker at most: split the samples into as many runs as there are threads.
    let samples = n.div_ceil(stride);
    let per_task = samples.div_ceil(rayon::current_num_threads().max(1)).max(1);
    let grid = (0..samples)
        .into_par_iter()
        .with_min_len(per_task)
        .map(|s| s * stride)
        .fold(
            || vec![[0.0f32; 5]; cells],
            |mut g, v| {
                let p = mesh.positions[v];
                let c = colors[v];
                let f: [f32; 3] = std::array::from_fn(|k| (p[k] - min[k]) * inv);
                let base: [i64; 3] = f.map(|x| x.round() as i64);
                for dz in -REACH..=REACH {
                    for dy in -REACH..=REACH {
                        for dx in -REACH..=REACH {
                            let q = [base[0] + dx, base[1] + dy, base[2] + dz];
                            let d2: f32 = (0..3).map(|k| (q[k] as f32 - f[k]).powi(2)).sum();
                            if d2 > (REACH * REACH) as f32 {
                                continue;
                            }
                            let w = (-0.5 * d2).exp();
                            let idx =
                                q[0] as usize + dims[0] * (q[1] as usize + dims[1] * q[2] as usize);
                            let cell = &mut g[idx];
                            for k in 0..4 {
                                cell[k] += w * c[k];
                            }
                            cell[4] += w;
                        }
                    }
                }
                g
            },
        )
        .reduce_with(|mut a, b| {
            a.iter_mut().zip(&b).for_each(|(x, y)| {
                for k in 0..5 {
                    x[k] += y[k];
                }
            });
            a
        })
        .unwrap_or_else(|| vec![[0.0f32; 5]; cells]);
    (0..colors.len())
        .into_par_iter()
        .map(|v| {
            if v >= n {
                return colors[v];
            }
            let p = mesh.positions[v];
            let f: [f32; 3] = std::array::from_fn(|k| (p[k] - min[k]) * inv);
            let i0: [usize; 3] = f.map(|x| x.floor() as usize);
            let t: [f32; 3] = std::array::from_fn(|k| f[k] - i0[k] as f32);
            let mut acc = [0.0f32; 5];
            for corner in 0..8 {
                let o = [corner & 1, (corner >> 1) & 1, corner >> 2];
                let w: f32 = (0..3)
                    .map(|k| if o[k] == 1 { t[k] } else { 1.0 - t[k] })
                    .product();
                let idx = (i0[0] + o[0]) + dims[0] * ((i0[1] + o[1]) + dims[1] * (i0[2] + o[2]));
                let cell = &grid[idx];
                for k in 0..5 {
                    acc[k] += w * cell[k];
                }
            }
            if acc[4] > 1e-12 {
                std::array::from_fn(|k| acc[k] / acc[4])
            } else {
                colors[v]
            }
        })
        .collect()
}
