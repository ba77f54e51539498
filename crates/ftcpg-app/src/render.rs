//! The 3D view's GPU side: unit meshes drawn instanced inside egui's render pass, through a
//! paint callback. Only WebGL2-compatible features (vertex-buffer instancing, one uniform
//! buffer) are used, so the same code runs on WebGL2, WebGPU, Vulkan and Metal.

use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, RenderState};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

use crate::scene::{Instance, Mesh};

/// f32s per instance (see [`Instance::to_gpu`]).
const INSTANCE_FLOATS: usize = 14;

/// The per-frame uniforms.
#[derive(Clone, Copy, Debug)]
pub struct Globals {
    pub view_proj: Mat4,
    pub light_dir: Vec3,
    pub shadow_plane: f32,
    pub eye: Vec3,
}

impl Globals {
    fn to_gpu(self) -> [f32; 28] {
        let mut out = [0.0; 28];
        out[..16].copy_from_slice(&self.view_proj.to_cols_array());
        out[16..19].copy_from_slice(&self.light_dir.to_array());
        out[20] = self.shadow_plane;
        out[24..27].copy_from_slice(&self.eye.to_array());
        out
    }
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

/// Everything created once; lives in egui's callback resources.
struct SceneResources {
    pipeline: wgpu::RenderPipeline,
    shadow_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    meshes: [GpuMesh; 3],
    ground: Option<(u64, GpuMesh)>,
    instances: wgpu::Buffer,
    instance_capacity: usize,
    /// Robot instance ranges per mesh, then the ground's single instance.
    ranges: [std::ops::Range<u32>; 3],
    ground_instance: u32,
}

fn upload(
    device: &wgpu::Device,
    positions: &[[f32; 3]],
    normals: &[[f32; 3]],
    indices: &[u32],
) -> GpuMesh {
    let interleaved: Vec<[f32; 6]> = positions
        .iter()
        .zip(normals)
        .map(|(p, n)| [p[0], p[1], p[2], n[0], n[1], n[2]])
        .collect();
    GpuMesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh vertices"),
            contents: bytemuck::cast_slice(&interleaved),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh indices"),
            contents: bytemuck::cast_slice(indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        count: indices.len() as u32,
    }
}

fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    depth: Option<wgpu::TextureFormat>,
    shadow: bool,
) -> wgpu::RenderPipeline {
    let vertex_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
    let instance_attributes =
        wgpu::vertex_attr_array![2 => Float32x3, 3 => Float32x3, 4 => Float32x4, 5 => Float32x4];
    let buffers = [
        Some(wgpu::VertexBufferLayout {
            array_stride: 24,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &vertex_attributes,
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: (INSTANCE_FLOATS * 4) as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &instance_attributes,
        }),
    ];
    let (vs, fs, blend) = if shadow {
        (
            "vs_shadow",
            "fs_shadow",
            Some(wgpu::BlendState::ALPHA_BLENDING),
        )
    } else {
        ("vs_main", "fs_main", None)
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(if shadow {
            "shadow pipeline"
        } else {
            "scene pipeline"
        }),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(vs),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: depth.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(!shadow),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(fs),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Creates the pipelines and unit meshes; call once with eframe's render state.
pub fn init(render_state: &RenderState, depth: Option<wgpu::TextureFormat>) {
    let device = &render_state.device;
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("scene shader"),
        source: wgpu::ShaderSource::Wgsl(include_str!("scene.wgsl").into()),
    });
    let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("scene globals"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("scene layout"),
        bind_group_layouts: &[Some(&bind_layout)],
        immediate_size: 0,
    });
    let globals = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("scene globals"),
        size: 28 * 4,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("scene globals"),
        layout: &bind_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: globals.as_entire_binding(),
        }],
    });
    let format = render_state.target_format;
    let meshes = [
        crate::meshes::cube(),
        crate::meshes::sphere(16, 10),
        crate::meshes::cylinder(20),
    ]
    .map(|(p, n, i)| upload(device, &p, &n, &i));
    let instance_capacity = 256;
    let resources = SceneResources {
        pipeline: create_pipeline(device, &layout, &shader, format, depth, false),
        shadow_pipeline: create_pipeline(device, &layout, &shader, format, depth, true),
        globals,
        bind_group,
        meshes,
        ground: None,
        instances: instance_buffer(device, instance_capacity),
        instance_capacity,
        ranges: [0..0, 0..0, 0..0],
        ground_instance: 0,
    };
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(resources);
}

fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("scene instances"),
        size: (capacity * INSTANCE_FLOATS * 4) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The terrain mesh for one version of the ground (a new one after a reset).
pub type GroundMesh = Arc<(u64, Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u32>)>;

/// What the 3D view's callback cost on the CPU last frame (its uploads and draw calls, which
/// run in eframe's paint after the app), for the app's frame profile.
#[derive(Debug, Default)]
pub struct SceneTiming {
    nanos: AtomicU64,
}

impl SceneTiming {
    fn add(&self, since: web_time::Instant) {
        let nanos = u64::try_from(since.elapsed().as_nanos()).unwrap_or(u64::MAX);
        self.nanos.fetch_add(nanos, Ordering::Relaxed);
    }

    /// The time since the last call, ms.
    pub fn take_ms(&self) -> f32 {
        self.nanos.swap(0, Ordering::Relaxed) as f32 * 1e-6
    }
}

/// One frame of the 3D view.
#[derive(Debug)]
pub struct SceneFrame {
    pub globals: Globals,
    pub instances: Vec<Instance>,
    pub ground: GroundMesh,
    pub timing: Arc<SceneTiming>,
}

impl CallbackTrait for SceneFrame {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let start = web_time::Instant::now();
        self.write_buffers(device, queue, resources);
        self.timing.add(start);
        Vec::new()
    }

    fn paint(
        &self,
        info: eframe::egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        let start = web_time::Instant::now();
        self.draw(info, pass, resources);
        self.timing.add(start);
    }
}

impl SceneFrame {
    fn write_buffers(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        resources: &mut CallbackResources,
    ) {
        let Some(r) = resources.get_mut::<SceneResources>() else {
            return;
        };
        queue.write_buffer(&r.globals, 0, bytemuck::cast_slice(&self.globals.to_gpu()));
        let version = self.ground.0;
        if r.ground.as_ref().is_none_or(|(v, _)| *v != version) {
            let (_, p, n, i) = self.ground.as_ref();
            r.ground = Some((version, upload(device, p, n, i)));
        }
        let mut data: Vec<[f32; INSTANCE_FLOATS]> = Vec::with_capacity(self.instances.len() + 1);
        for (k, mesh) in [Mesh::Cube, Mesh::Sphere, Mesh::Cylinder]
            .into_iter()
            .enumerate()
        {
            let start = data.len() as u32;
            data.extend(
                self.instances
                    .iter()
                    .filter(|i| i.mesh == mesh)
                    .map(Instance::to_gpu),
            );
            r.ranges[k] = start..data.len() as u32;
        }
        r.ground_instance = data.len() as u32;
        data.push([
            0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0,
        ]);
        if data.len() > r.instance_capacity {
            r.instance_capacity = data.len().next_power_of_two();
            r.instances = instance_buffer(device, r.instance_capacity);
        }
        queue.write_buffer(&r.instances, 0, bytemuck::cast_slice(&data));
    }

    fn draw(
        &self,
        _info: eframe::egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        let Some(r) = resources.get::<SceneResources>() else {
            return;
        };
        pass.set_bind_group(0, &r.bind_group, &[]);
        pass.set_vertex_buffer(1, r.instances.slice(..));
        let draw =
            |pass: &mut wgpu::RenderPass<'static>, mesh: &GpuMesh, range: std::ops::Range<u32>| {
                if range.is_empty() {
                    return;
                }
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.count, 0, range);
            };
        pass.set_pipeline(&r.pipeline);
        if let Some((_, ground)) = &r.ground {
            draw(pass, ground, r.ground_instance..r.ground_instance + 1);
        }
        for (mesh, range) in r.meshes.iter().zip(&r.ranges) {
            draw(pass, mesh, range.clone());
        }
        pass.set_pipeline(&r.shadow_pipeline);
        for (mesh, range) in r.meshes.iter().zip(&r.ranges) {
            draw(pass, mesh, range.clone());
        }
    }
}
