//! Trajectories: frames of positions (plus optional box, velocities and forces) and the
//! random-access source trait that streaming readers implement.

/// A periodic simulation box as three box vectors in Å (rows: a, b, c; triclinic allowed).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimBox {
    /// Box vectors a, b, c in Å, each as Cartesian `[x, y, z]`.
    pub vectors: [[f32; 3]; 3],
}

impl SimBox {
    /// A box from its three vectors in Å.
    pub fn from_vectors(vectors: [[f32; 3]; 3]) -> Self {
        Self { vectors }
    }

    /// A box from lengths a, b, c (Å) and angles α, β, γ (degrees), in the GROMACS/MDAnalysis
    /// convention: a along x, b in the xy plane.
    pub fn from_lengths_angles(lengths: [f32; 3], angles: [f32; 3]) -> Self {
        let [a, b, c] = lengths.map(f64::from);
        let [al, be, ga] = angles.map(|x| f64::from(x).to_radians());
        // Right angles are common; exact zeros keep orthorhombic boxes free of round-off.
        let cos = |x: f64, deg: f32| if deg == 90.0 { 0.0 } else { x.cos() };
        let (ca, cb, cg) = (cos(al, angles[0]), cos(be, angles[1]), cos(ga, angles[2]));
        let sg = if angles[2] == 90.0 { 1.0 } else { ga.sin() };
        let bx = b * cg;
        let by = b * sg;
        let cx = c * cb;
        let cy = if sg.abs() > 0.0 {
            c * (ca - cb * cg) / sg
        } else {
            0.0
        };
        let cz = (c * c - cx * cx - cy * cy).max(0.0).sqrt();
        Self {
            vectors: [
                [a as f32, 0.0, 0.0],
                [bx as f32, by as f32, 0.0],
                [cx as f32, cy as f32, cz as f32],
            ],
        }
    }

    /// Lengths a, b, c (Å) and angles α, β, γ (degrees) of the box.
    pub fn lengths_angles(&self) -> ([f32; 3], [f32; 3]) {
        let v = self.vectors.map(|r| r.map(f64::from));
        let len = |x: &[f64; 3]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let l = [len(&v[0]), len(&v[1]), len(&v[2])];
        let angle = |x: &[f64; 3], y: &[f64; 3], lx: f64, ly: f64| {
            if lx == 0.0 || ly == 0.0 {
                90.0
            } else {
                let d = (x[0] * y[0] + x[1] * y[1] + x[2] * y[2]) / (lx * ly);
                d.clamp(-1.0, 1.0).acos().to_degrees()
            }
        };
        let al = angle(&v[1], &v[2], l[1], l[2]);
        let be = angle(&v[0], &v[2], l[0], l[2]);
        let ga = angle(&v[0], &v[1], l[0], l[1]);
        (l.map(|x| x as f32), [al as f32, be as f32, ga as f32])
    }

    /// Whether all three vectors lie along the axes (an orthorhombic box).
    pub fn is_orthorhombic(&self) -> bool {
        let v = &self.vectors;
        v[0][1] == 0.0
            && v[0][2] == 0.0
            && v[1][0] == 0.0
            && v[1][2] == 0.0
            && v[2][0] == 0.0
            && v[2][1] == 0.0
    }

    /// Box volume in Å³.
    pub fn volume(&self) -> f32 {
        let [a, b, c] = self.vectors;
        let cross = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        (cross[0] * c[0] + cross[1] * c[1] + cross[2] * c[2]).abs()
    }
}

/// One trajectory frame: positions in Å plus whatever else the file records.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Frame {
    /// Atom positions in Å.
    pub positions: Vec<[f32; 3]>,
    /// Periodic box, if the file records one.
    pub sim_box: Option<SimBox>,
    /// Simulation time in ps.
    pub time: Option<f32>,
    /// Integration step number.
    pub step: Option<i64>,
    /// Velocities in Å/ps.
    pub velocities: Option<Vec<[f32; 3]>>,
    /// Forces in kJ/(mol·Å).
    pub forces: Option<Vec<[f32; 3]>>,
}

impl Frame {
    /// Number of atoms in the frame.
    pub fn atom_count(&self) -> usize {
        self.positions.len()
    }
}

/// Random access to the frames of a trajectory without loading them all.
pub trait TrajectorySource: Send {
    /// The error a frame read can fail with.
    type Error: std::error::Error + Send + Sync + 'static;

    /// Number of atoms per frame.
    fn atom_count(&self) -> usize;

    /// Number of frames.
    fn frame_count(&self) -> usize;

    /// Reads frame `i` (0-based).
    fn read_frame(&mut self, i: usize) -> Result<Frame, Self::Error>;
}

/// A trajectory held entirely in memory (e.g. the frames of a multi-frame GRO file).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// All frames, in file order.
    pub frames: Vec<Frame>,
}

/// The error of reading a frame index past the end of an in-memory trajectory.
#[derive(Debug, thiserror::Error)]
#[error("frame {index} out of range ({count} frames)")]
pub struct FrameOutOfRange {
    /// The index asked for.
    pub index: usize,
    /// How many frames exist.
    pub count: usize,
}

impl TrajectorySource for Trajectory {
    type Error = FrameOutOfRange;

    fn atom_count(&self) -> usize {
        self.frames.first().map_or(0, Frame::atom_count)
    }

    fn frame_count(&self) -> usize {
        self.frames.len()
    }

    fn read_frame(&mut self, i: usize) -> Result<Frame, Self::Error> {
        self.frames.get(i).cloned().ok_or(FrameOutOfRange {
            index: i,
            count: self.frames.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_round_trip() {
        let b = SimBox::from_lengths_angles([80.02, 80.02, 80.02], [60.0, 60.0, 90.0]);
        let (l, a) = b.lengths_angles();
        assert!(l.iter().all(|x| (x - 80.02).abs() < 1e-3));
        assert!(
            (a[0] - 60.0).abs() < 1e-3 && (a[1] - 60.0).abs() < 1e-3 && (a[2] - 90.0).abs() < 1e-3
        );
        let o = SimBox::from_lengths_angles([10.0, 20.0, 30.0], [90.0, 90.0, 90.0]);
        assert!(o.is_orthorhombic());
        assert!((o.volume() - 6000.0).abs() < 1e-2);
    }
}
