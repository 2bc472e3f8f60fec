//! Instanced spheres: opaque ones in the opaque pass, transparent ones sorted back to front
//! after all opaque geometry.

use std::collections::HashMap;

use glam::Vec3;

use super::buffers::{InstancedMesh, OpaqueThenBlended};
use super::frame::SphereInstance;
use super::pipeline::{PipelineContext, buffer_layout};

/// Icosahedron subdivisions: 3 gives 1280 triangles, smooth at full-screen size.
const SUBDIVISIONS: u32 = 3;

/// A unit-sphere vertex: its position, which is also its normal.
const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];
/// `center`, `radius` and `color` of a [`SphereInstance`].
const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![1 => Float32x3, 2 => Float32, 3 => Float32x4];

pub(super) struct SphereRenderer(OpaqueThenBlended<SphereInstance>);

impl SphereRenderer {
    pub(super) fn new(ctx: &PipelineContext) -> Self {
        let (verts, idx) = icosphere(SUBDIVISIONS);
        let shader = ctx.shader("spheres.wgsl", include_str!("../../shaders/spheres.wgsl"));
        let buffers = [
            buffer_layout::<[f32; 3]>(wgpu::VertexStepMode::Vertex, &MESH_ATTRIBUTES),
            buffer_layout::<SphereInstance>(wgpu::VertexStepMode::Instance, &INSTANCE_ATTRIBUTES),
        ];
        let [opaque, blended] = ctx.opaque_and_blended(
            "spheres",
            &shader,
            &buffers,
            ["fs_opaque", "fs_transparent"],
        );
        Self(OpaqueThenBlended::new(
            opaque,
            blended,
            InstancedMesh::new(ctx.device, "sphere", &verts, &idx),
        ))
    }

    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        spheres: &[SphereInstance],
        eye: Vec3,
    ) {
        let opaque = spheres.iter().filter(|s| !s.is_transparent()).copied();
        let transparent = spheres.iter().filter(|s| s.is_transparent()).copied();
        self.0
            .prepare(device, queue, opaque, transparent, depth_from(eye));
    }

    pub(super) fn paint_opaque(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.0.paint_opaque(pass);
    }

    pub(super) fn paint_transparent(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.0.paint_transparent(pass);
    }
}

/// Distance of a ball's centre from the eye (squared): farthest first, each ball blends over
/// everything behind it.
fn depth_from(eye: Vec3) -> impl Fn(&SphereInstance) -> f32 {
    move |s| s.center.distance_squared(eye)
}

/// Unit icosphere, counter-clockwise seen from outside.
fn icosphere(subdivisions: u32) -> (Vec<[f32; 3]>, Vec<u16>) {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut verts: Vec<Vec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .into_iter()
    .map(|p| Vec3::from(p).normalize())
    .collect();
    let mut faces: Vec<[u16; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        // Shared edge midpoints keep the mesh watertight.
        let mut midpoints: HashMap<(u16, u16), u16> = HashMap::new();
        let mut midpoint = |a: u16, b: u16, verts: &mut Vec<Vec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                verts.push((verts[a as usize] + verts[b as usize]).normalize());
                (verts.len() - 1) as u16
            })
        };
        faces = faces
            .iter()
            .flat_map(|&[a, b, c]| {
                let ab = midpoint(a, b, &mut verts);
                let bc = midpoint(b, c, &mut verts);
                let ca = midpoint(c, a, &mut verts);
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    let verts = verts.into_iter().map(|v| v.to_array()).collect();
    (verts, faces.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::buffers::sort_farthest_first;

    #[test]
    fn icosphere_is_unit_and_faces_outwards() {
        let (verts, idx) = icosphere(SUBDIVISIONS);
        assert_eq!(idx.len(), 20 * 4usize.pow(SUBDIVISIONS) * 3);
        for v in &verts {
            assert!((Vec3::from(*v).length() - 1.0).abs() < 1e-5);
        }
        for tri in idx.chunks(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| Vec3::from(verts[i as usize]));
            assert!(
                (b - a).cross(c - a).dot(a + b + c) > 0.0,
                "{tri:?} winds inwards"
            );
        }
    }

    #[test]
    fn transparent_spheres_sort_far_to_near() {
        let eye = Vec3::new(0.0, -5.0, 0.0);
        let mut balls: Vec<SphereInstance> = [0.0, 3.0, -2.0, 1.0]
            .map(|y| SphereInstance::new(Vec3::new(0.0, y, 0.0), 0.2, [1.0, 1.0, 1.0, 0.5]))
            .to_vec();
        sort_farthest_first(&mut balls, depth_from(eye));
        let ys: Vec<f32> = balls.iter().map(|s| s.center.y).collect();
        assert_eq!(ys, [3.0, 1.0, 0.0, -2.0]);
    }
}
