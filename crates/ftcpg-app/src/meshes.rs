//! Unit meshes with normals: cube of side 1, sphere of radius 1, cylinder of radius 1 and
//! length 1 along z, all centred on the origin.

use core::f32::consts::{PI, TAU};

/// (positions, normals, triangle indices).
pub type MeshData = (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u32>);

pub fn cube() -> MeshData {
    let (mut p, mut n, mut i) = (Vec::new(), Vec::new(), Vec::new());
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut normal = [0.0; 3];
            normal[axis] = sign;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = p.len() as u32;
            for (a, b) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                let mut q = [0.0; 3];
                q[axis] = 0.5 * sign;
                q[u] = a;
                q[v] = b;
                p.push(q);
                n.push(normal);
            }
            i.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    (p, n, i)
}

pub fn sphere(segments: u32, rings: u32) -> MeshData {
    let (mut p, mut n, mut i) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..=rings {
        let phi = PI * r as f32 / rings as f32;
        for s in 0..=segments {
            let theta = TAU * s as f32 / segments as f32;
            let q = [phi.sin() * theta.cos(), phi.sin() * theta.sin(), phi.cos()];
            p.push(q);
            n.push(q);
        }
    }
    let w = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * w + s;
            i.extend_from_slice(&[a, a + w, a + 1, a + 1, a + w, a + w + 1]);
        }
    }
    (p, n, i)
}

pub fn cylinder(segments: u32) -> MeshData {
    let (mut p, mut n, mut i) = (Vec::new(), Vec::new(), Vec::new());
    for s in 0..=segments {
        let theta = TAU * s as f32 / segments as f32;
        let (x, y) = (theta.cos(), theta.sin());
        p.push([x, y, -0.5]);
        n.push([x, y, 0.0]);
        p.push([x, y, 0.5]);
        n.push([x, y, 0.0]);
    }
    for s in 0..segments {
        let a = 2 * s;
        i.extend_from_slice(&[a, a + 2, a + 1, a + 1, a + 2, a + 3]);
    }
    for z in [-0.5f32, 0.5] {
        let centre = p.len() as u32;
        p.push([0.0, 0.0, z]);
        n.push([0.0, 0.0, z.signum()]);
        for s in 0..=segments {
            let theta = TAU * s as f32 / segments as f32;
            p.push([theta.cos(), theta.sin(), z]);
            n.push([0.0, 0.0, z.signum()]);
        }
        for s in 0..segments {
            i.extend_from_slice(&[centre, centre + 1 + s, centre + 2 + s]);
        }
    }
    (p, n, i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_are_unit_sized_and_indexed_in_range() {
        for (p, n, i) in [cube(), sphere(8, 6), cylinder(8)] {
            assert_eq!(p.len(), n.len());
            assert!(i.iter().all(|&k| (k as usize) < p.len()));
            assert_eq!(i.len() % 3, 0);
            let extent = p.iter().flatten().fold(0.0f32, |m, v| m.max(v.abs()));
            assert!(extent <= 1.0 + 1e-6);
        }
    }
}
