//! Instanced cylinders (robot links, axes rods): opaque ones in the opaque pass, translucent
//! ones (ghost arms) sorted back to front after all opaque geometry.

use std::f32::consts::TAU;

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use super::buffers::{InstancedMesh, OpaqueThenBlended};
use super::frame::{AxesInstance, CylinderInstance, palette};
use super::pipeline::{PipelineContext, buffer_layout};

/// Facets around the circumference: enough for smooth silhouettes at typical link sizes.
const SEGMENTS: u32 = 32;

/// Rod radius of coordinate axes, relative to their length.
const AXIS_RADIUS: f32 = 0.035;

/// Position and normal of a [`MeshVertex`].
const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
/// `p0`, `radius`, `p1` and `color` of a [`CylinderInstance`].
const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![2 => Float32x3, 3 => Float32, 4 => Float32x3, 5 => Float32x4];

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
}

/// Opaque cylinders and axes rods, then the translucent cylinders.
pub(super) struct CylinderRenderer(OpaqueThenBlended<CylinderInstance>);

impl CylinderRenderer {
    pub(super) fn new(ctx: &PipelineContext) -> Self {
        let (verts, idx) = unit_cylinder();
        let shader = ctx.shader(
            "cylinders.wgsl",
            include_str!("../../shaders/cylinders.wgsl"),
        );
        let buffers = [
            buffer_layout::<MeshVertex>(wgpu::VertexStepMode::Vertex, &MESH_ATTRIBUTES),
            buffer_layout::<CylinderInstance>(wgpu::VertexStepMode::Instance, &INSTANCE_ATTRIBUTES),
        ];
        let [opaque, blended] = ctx.opaque_and_blended(
            "cylinders",
            &shader,
            &buffers,
            ["fs_main", "fs_transparent"],
        );
        Self(OpaqueThenBlended::new(
            opaque,
            blended,
            InstancedMesh::new(ctx.device, "cylinder", &verts, &idx),
        ))
    }

    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        cylinders: &[CylinderInstance],
        axes: &[AxesInstance],
        eye: Vec3,
    ) {
        let opaque = cylinders
            .iter()
            .filter(|c| !c.is_transparent())
            .copied()
            .chain(axes.iter().flat_map(axes_rods));
        let translucent = cylinders.iter().filter(|c| c.is_transparent()).copied();
        self.0
            .prepare(device, queue, opaque, translucent, depth_from(eye));
    }

    pub(super) fn paint_opaque(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.0.paint_opaque(pass);
    }

    pub(super) fn paint_transparent(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.0.paint_transparent(pass);
    }
}

/// Distance of a cylinder's midpoint from the eye (squared), for drawing farthest first: exact
/// for cylinders apart from each other, and for the short links of an arm an overlap is drawn
/// in a plausible order.
fn depth_from(eye: Vec3) -> impl Fn(&CylinderInstance) -> f32 {
    move |c| ((c.p0 + c.p1) * 0.5).distance_squared(eye)
}

/// The three coloured rods of a coordinate frame.
fn axes_rods(axes: &AxesInstance) -> [CylinderInstance; 3] {
    let origin = axes.pose.transform_point3(Vec3::ZERO);
    let radius = axes.length * AXIS_RADIUS;
    let rod = |dir: Vec3, color| {
        CylinderInstance::new(
            origin,
            axes.pose.transform_point3(dir * axes.length),
            radius,
            color,
        )
    };
    [
        rod(Vec3::X, palette::AXIS_X),
        rod(Vec3::Y, palette::AXIS_Y),
        rod(Vec3::Z, palette::AXIS_Z),
    ]
}

/// Radius 1, from z = 0 to z = 1, with flat caps; counter-clockwise seen from outside.
/// Sides and caps have separate vertices so the rim edge stays sharp.
fn unit_cylinder() -> (Vec<MeshVertex>, Vec<u16>) {
    let mut verts = Vec::new();
    let mut idx: Vec<u16> = Vec::new();
    let ring = |i: u32| {
        let (s, c) = (i as f32 / SEGMENTS as f32 * TAU).sin_cos();
        [c, s]
    };
    // Sides: SEGMENTS + 1 columns so the seam gets its own (identical) vertices.
    for i in 0..=SEGMENTS {
        let [c, s] = ring(i);
        for z in [0.0, 1.0] {
            verts.push(MeshVertex {
                position: [c, s, z],
                normal: [c, s, 0.0],
            });
        }
    }
    for i in 0..SEGMENTS as u16 {
        let (a0, b0, a1, b1) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
        idx.extend_from_slice(&[a0, a1, b1, a0, b1, b0]);
    }
    for (z, nz) in [(0.0, -1.0), (1.0, 1.0)] {
        let centre = verts.len() as u16;
        verts.push(MeshVertex {
            position: [0.0, 0.0, z],
            normal: [0.0, 0.0, nz],
        });
        for i in 0..SEGMENTS {
            let [c, s] = ring(i);
            verts.push(MeshVertex {
                position: [c, s, z],
                normal: [0.0, 0.0, nz],
            });
        }
        for i in 0..SEGMENTS as u16 {
            let a = centre + 1 + i;
            let b = centre + 1 + (i + 1) % SEGMENTS as u16;
            if nz > 0.0 {
                idx.extend_from_slice(&[centre, a, b]);
            } else {
                idx.extend_from_slice(&[centre, b, a]);
            }
        }
    }
    (verts, idx)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::buffers::sort_farthest_first;

    #[test]
    fn unit_cylinder_faces_outwards() {
        let (verts, idx) = unit_cylinder();
        for tri in idx.chunks(3) {
            let p = [tri[0], tri[1], tri[2]].map(|i| Vec3::from(verts[i as usize].position));
            let face_normal = (p[1] - p[0]).cross(p[2] - p[0]);
            let n = Vec3::from(verts[tri[0] as usize].normal);
            assert!(face_normal.dot(n) > 0.0, "triangle {tri:?} winds inwards");
        }
    }

    #[test]
    fn translucent_cylinders_sort_far_to_near() {
        let eye = Vec3::new(0.0, -5.0, 0.0);
        let mut rods: Vec<CylinderInstance> = [0.0, 3.0, -2.0, 1.0]
            .map(|y| {
                let p = Vec3::new(0.0, y, 0.0);
                CylinderInstance::new(p - Vec3::Z, p + Vec3::Z, 0.1, [1.0, 1.0, 1.0, 0.5])
            })
            .to_vec();
        sort_farthest_first(&mut rods, depth_from(eye));
        let ys: Vec<f32> = rods.iter().map(|c| c.p0.y).collect();
        assert_eq!(ys, [3.0, 1.0, 0.0, -2.0]);
    }
}
