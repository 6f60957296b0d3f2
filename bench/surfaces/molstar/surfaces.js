// Mol*'s CPU Gaussian surface and molecular surface (SES) of a structure's first model, with
// the triangle count, area and enclosed volume of each mesh, and the time of each stage.
//
// Usage: node surfaces.js [--runs N] [--wall] CASE...   where CASE is KIND:RESOLUTION:FILE, KIND is
// `gaussian` or `ses` (e.g. ses:0.5:../../../testdata/structures/adk_open.pdb), or
// `mc128` for marching cubes of a 128³ gyroid field. Prints one JSON object per case, with
// the median CPU time (or wall time with --wall) of each stage over the runs.
//
// What is computed, stated so that ferromol's side can match it:
// - atoms: every atom of the first model (no hydrogen, water or ligand filter), radii from
//   Mol*'s `VdwRadius(type_symbol)` table;
// - Gaussian: `GaussianDensityCPU` with radiusOffset 0, smoothness 1.5 over the atoms' bounding
//   box, then marching cubes at exp(-1.5) (what `GaussianSurfaceMeshVisual` does for a unit);
// - SES: `calcMolecularSurface` with probeRadius 1.4, probePositions 30, radii vdW + probe and
//   maxRadius the largest vdW radius (as `computeUnitMolecularSurface` passes), then marching
//   cubes at the probe radius (as `MolecularSurfaceMeshVisual`);
// - no `includeParent` edge smoothing, no floodfill; one "unit" holding all the atoms (the
//   representation would surface each chain unit on its own).
'use strict';

const fs = require('fs');
const path = require('path');
const M = (p) => require(`molstar/lib/commonjs/${p}.js`);

const { parsePDB } = M('mol-io/reader/pdb/parser');
const { trajectoryFromPDB } = M('mol-model-formats/structure/pdb');
const { CIF } = M('mol-io/reader/cif');
const { trajectoryFromMmCIF } = M('mol-model-formats/structure/mmcif');
const { Task } = M('mol-task/task');
const { SyncRuntimeContext } = M('mol-task/execution/synchronous');
const { OrderedSet } = M('mol-data/int');
const { getBoundary } = M('mol-math/geometry/boundary');
const { GaussianDensityCPU } = M('mol-math/geometry/gaussian-density/cpu');
const { calcMolecularSurface } = M('mol-math/geometry/molecular-surface');
const { computeMarchingCubesMesh } = M('mol-geo/util/marching-cubes/algorithm');
const { Mesh } = M('mol-geo/geometry/mesh/mesh');
const { Tensor } = M('mol-math/linear-algebra');
const { VdwRadius } = M('mol-model/structure/model/properties/atomic/measures');

async function firstModel(file) {
    const text = fs.readFileSync(file, 'utf8');
    let traj;
    if (/\.cif$/i.test(file)) {
        const parsed = await CIF.parse(text).run();
        if (parsed.isError) throw new Error(`${file}: ${parsed.message}`);
        traj = await trajectoryFromMmCIF(parsed.result.blocks[0]).run();
    } else {
        const parsed = await parsePDB(text, path.basename(file)).run();
        if (parsed.isError) throw new Error(`${file}: ${parsed.message}`);
        traj = await trajectoryFromPDB(parsed.result).run();
    }
    const frame = traj.getFrameAtIndex(0);
    return typeof frame.run === 'function' ? await frame.run() : await frame;
}

function atomsOf(model) {
    const n = model.atomicHierarchy.atoms._rowCount;
    const { x, y, z } = model.atomicConformation;
    const type = model.atomicHierarchy.atoms.type_symbol;
    const vdw = new Float32Array(n);
    for (let i = 0; i < n; i++) vdw[i] = VdwRadius(type.value(i));
    const id = new Int32Array(n);
    for (let i = 0; i < n; i++) id[i] = i;
    return { n, x, y, z, vdw, id, indices: OrderedSet.ofBounds(0, n) };
}

function measures(mesh) {
    const v = mesh.vertexBuffer.ref.value;
    const t = mesh.indexBuffer.ref.value;
    let area = 0, volume = 0;
    for (let i = 0; i < mesh.triangleCount; i++) {
        const a = 3 * t[3 * i], b = 3 * t[3 * i + 1], c = 3 * t[3 * i + 2];
        const ux = v[b] - v[a], uy = v[b + 1] - v[a + 1], uz = v[b + 2] - v[a + 2];
        const wx = v[c] - v[a], wy = v[c + 1] - v[a + 1], wz = v[c + 2] - v[a + 2];
        const cx = uy * wz - uz * wy, cy = uz * wx - ux * wz, cz = ux * wy - uy * wx;
        area += 0.5 * Math.sqrt(cx * cx + cy * cy + cz * cz);
        volume += (v[a] * cx + v[a + 1] * cy + v[a + 2] * cz) / 6;
    }
    return { triangles: mesh.triangleCount, vertices: mesh.vertexCount, area, volume: Math.abs(volume) };
}

const ctx = SyncRuntimeContext;
// CPU time of this (single-threaded) process in ms: on a shared machine wall time mostly
// measures the other processes.
const cpu = () => { const u = process.cpuUsage(); return (u.user + u.system) / 1e3; };
const wall = () => Number(process.hrtime.bigint()) / 1e6;
let now = cpu;

async function gaussian(a, resolution) {
    const position = { indices: a.indices, x: a.x, y: a.y, z: a.z, id: a.id };
    const box = getBoundary(position).box;
    const props = { resolution, radiusOffset: 0, smoothness: 1.5 };
    const t0 = now();
    const d = await GaussianDensityCPU(ctx, position, box, (i) => a.vdw[i], props);
    const t1 = now();
    const mesh = await computeMarchingCubesMesh({ isoLevel: Math.exp(-1.5) / d.radiusFactor, scalarField: d.field, idField: d.idField }).run();
    Mesh.transform(mesh, d.transform);
    const t2 = now();
    return { field_ms: t1 - t0, mc_ms: t2 - t1, dims: Array.from(d.field.space.dimensions), mesh };
}

async function ses(a, resolution) {
    const probeRadius = 1.4;
    const radius = new Float32Array(a.n);
    let maxRadius = 0;
    for (let i = 0; i < a.n; i++) {
        maxRadius = Math.max(maxRadius, a.vdw[i]);
        radius[i] = a.vdw[i] + probeRadius;
    }
    const position = { indices: a.indices, x: a.x, y: a.y, z: a.z, id: a.id, radius };
    const boundary = getBoundary(position);
    const props = { resolution, probeRadius, probePositions: 30 };
    const t0 = now();
    const s = await calcMolecularSurface(ctx, position, boundary, maxRadius, boundary.box, props);
    const t1 = now();
    const mesh = await computeMarchingCubesMesh({ isoLevel: probeRadius, scalarField: s.field, idField: s.idField }).run();
    Mesh.transform(mesh, s.transform);
    const t2 = now();
    return { field_ms: t1 - t0, mc_ms: t2 - t1, dims: Array.from(s.field.space.dimensions), mesh };
}

/// sin x cos y + sin y cos z + sin z cos x over four periods per axis, n³ samples (as
/// ferromol's bench), marched at 0.
async function gyroid(n) {
    const space = Tensor.Space([n, n, n], [0, 1, 2], Float32Array);
    const data = space.create();
    const w = 4 * 2 * Math.PI / (n - 1);
    for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) for (let k = 0; k < n; k++) {
        const x = i * w, y = j * w, z = k * w;
        data[space.dataOffset(i, j, k)] = Math.sin(x) * Math.cos(y) + Math.sin(y) * Math.cos(z) + Math.sin(z) * Math.cos(x);
    }
    const field = Tensor.create(space, data);
    const t0 = now();
    const mesh = await computeMarchingCubesMesh({ isoLevel: 0, scalarField: field }).run();
    return { field_ms: 0, mc_ms: now() - t0, dims: [n, n, n], mesh };
}

function median(v) {
    const s = [...v].sort((a, b) => a - b);
    return s[Math.floor(s.length / 2)];
}

async function main() {
    const args = process.argv.slice(2);
    let runs = 3;
    if (args.includes('--wall')) now = wall;
    const cases = [];
    for (let i = 0; i < args.length; i++) {
        if (args[i] === '--runs') runs = Number(args[++i]);
        else if (args[i] === '--wall') continue;
        else cases.push(args[i]);
    }
    const models = new Map();
    for (const c of cases) {
        const [kind, res, ...rest] = c.split(':');
        const file = rest.join(':');
        let compute;
        let atoms = 0;
        if (kind === 'mc128') {
            compute = () => gyroid(128);
        } else {
            if (!models.has(file)) models.set(file, atomsOf(await firstModel(file)));
            const a = models.get(file);
            atoms = a.n;
            const r = Number(res);
            if (kind === 'gaussian') compute = () => gaussian(a, r);
            else if (kind === 'ses') compute = () => ses(a, r);
            else throw new Error(`unknown kind ${kind}`);
        }
        const field = [], mc = [];
        let last;
        for (let k = 0; k < runs; k++) {
            last = await compute();
            field.push(last.field_ms);
            mc.push(last.mc_ms);
        }
        const m = measures(last.mesh);
        console.log(JSON.stringify({
            kind, resolution: kind === 'mc128' ? null : Number(res), file: kind === 'mc128' ? null : path.basename(file),
            atoms, dims: last.dims, ...m, field_ms: median(field), mc_ms: median(mc), clock: now === cpu ? 'cpu' : 'wall', runs,
        }));
    }
}

main().catch((e) => { console.error(e); process.exit(1); });
