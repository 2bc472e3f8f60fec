//! Every render pipeline is built here: a [`PipelineSpec`] names what differs between them
//! (shader, bind groups, vertex buffers, culling, depth, blending, target and samples) and
//! [`PipelineSpec::build`] fills in the rest the same way for all.

use super::DEPTH_FORMAT;

/// Shared WGSL prelude of the scene shaders: colour helpers, globals, lighting.
const SCENE_PRELUDE: [&str; 2] = [
    include_str!("../../shaders/color.wgsl"),
    include_str!("../../shaders/common.wgsl"),
];

/// A compiled shader and the override constants its pipelines pass to both stages.
pub(super) struct Shader {
    module: wgpu::ShaderModule,
    constants: Vec<(&'static str, f64)>,
}

impl Shader {
    /// Compiles `parts` joined in order (preludes first).
    pub(super) fn new(
        device: &wgpu::Device,
        label: &str,
        parts: &[&str],
        constants: Vec<(&'static str, f64)>,
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(parts.join("\n").into()),
        });
        Self { module, constants }
    }
}

/// The depth test of a pipeline that has one.
#[derive(Clone, Copy)]
pub(super) struct Depth {
    pub write: bool,
    pub compare: wgpu::CompareFunction,
}

/// What one pipeline is: see the module doc. Scene pipelines start from
/// [`PipelineContext::spec`] and change only what is theirs.
pub(super) struct PipelineSpec<'a> {
    pub label: &'a str,
    pub shader: &'a Shader,
    pub bind_groups: &'a [Option<&'a wgpu::BindGroupLayout>],
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub fragment_entry: &'a str,
    pub cull_mode: Option<wgpu::Face>,
    /// `None`: the pass has no depth attachment.
    pub depth: Option<Depth>,
    pub blend: Option<wgpu::BlendState>,
    pub format: wgpu::TextureFormat,
    pub sample_count: u32,
}

impl PipelineSpec<'_> {
    pub(super) fn build(&self, device: &wgpu::Device) -> wgpu::RenderPipeline {
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(self.label),
            bind_group_layouts: self.bind_groups,
            immediate_size: 0,
        });
        let options = || wgpu::PipelineCompilationOptions {
            constants: &self.shader.constants,
            ..Default::default()
        };
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &self.shader.module,
                entry_point: Some("vs_main"),
                compilation_options: options(),
                buffers: self.buffers,
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: self.cull_mode,
                ..Default::default()
            },
            depth_stencil: self.depth.map(|d| wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(d.write),
                depth_compare: Some(d.compare),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: self.sample_count,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &self.shader.module,
                entry_point: Some(self.fragment_entry),
                compilation_options: options(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend: self.blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// The layout of a vertex buffer holding `T`s, stepped per vertex or per instance.
pub(super) fn buffer_layout<T>(
    step_mode: wgpu::VertexStepMode,
    attributes: &[wgpu::VertexAttribute],
) -> Option<wgpu::VertexBufferLayout<'_>> {
    Some(wgpu::VertexBufferLayout {
        array_stride: size_of::<T>() as u64,
        step_mode,
        attributes,
    })
}

/// What every scene pipeline shares: the device, the globals' bind group (group 0), the
/// colour target and the sample count.
pub(super) struct PipelineContext<'a> {
    pub device: &'a wgpu::Device,
    pub globals: [Option<&'a wgpu::BindGroupLayout>; 1],
    pub color_format: wgpu::TextureFormat,
    pub sample_count: u32,
}

impl PipelineContext<'_> {
    /// Compiles `source` after the scene prelude. A linear colour target gets sRGB-encoded
    /// values from the shader (`ENCODE_SRGB`), so the stored image looks the same as with an
    /// sRGB target.
    pub(super) fn shader(&self, label: &str, source: &str) -> Shader {
        let encode = if self.color_format.is_srgb() {
            0.0
        } else {
            1.0
        };
        let [color, common] = SCENE_PRELUDE;
        Shader::new(
            self.device,
            label,
            &[color, common, source],
            vec![("ENCODE_SRGB", encode)],
        )
    }

    /// A scene pipeline drawing `shader` with no vertex buffers, culling, depth or blending:
    /// callers set what they need.
    pub(super) fn spec<'s>(&'s self, label: &'s str, shader: &'s Shader) -> PipelineSpec<'s> {
        PipelineSpec {
            label,
            shader,
            bind_groups: &self.globals,
            buffers: &[],
            fragment_entry: "fs_main",
            cull_mode: None,
            depth: None,
            blend: None,
            format: self.color_format,
            sample_count: self.sample_count,
        }
    }

    /// The opaque and the blended pipeline of a lit instanced mesh (fragment entries
    /// `entries`), both culling back faces and testing depth. The blended one does not write
    /// depth, so translucent instances behind one another still blend in, and with back faces
    /// culled each blends over the scene once, not twice.
    pub(super) fn opaque_and_blended(
        &self,
        what: &str,
        shader: &Shader,
        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
        entries: [&str; 2],
    ) -> [wgpu::RenderPipeline; 2] {
        let build = |label: String, fragment_entry: &str, write: bool, blend| {
            PipelineSpec {
                buffers,
                fragment_entry,
                cull_mode: Some(wgpu::Face::Back),
                depth: Some(Depth {
                    write,
                    compare: wgpu::CompareFunction::Less,
                }),
                blend,
                ..self.spec(&label, shader)
            }
            .build(self.device)
        };
        [
            build(format!("opaque {what}"), entries[0], true, None),
            build(
                format!("transparent {what}"),
                entries[1],
                false,
                Some(wgpu::BlendState::ALPHA_BLENDING),
            ),
        ]
    }
}
