//! The 3D view's wgpu renderer: the scene as a shaded triangle mesh (limb capsules, physical
//! springs and rigid parts as tubes, the virtual spring as a dashed tube) drawn with a depth
//! buffer into an offscreen texture, then put into egui's pass as a textured quad through an
//! egui_wgpu paint callback. The mesh is plain data built from the scene; this module only draws.

use std::sync::Arc;

use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor, wgpu};

use nalgebra::Vector3;

type V3 = Vector3<f64>;

const MESH_SHADER: &str = r#"
struct U { view_proj: mat4x4<f32>, light: vec4<f32> };
@group(0) @binding(0) var<uniform> u: U;
struct VIn { @location(0) pos: vec3<f32>, @location(1) normal: vec3<f32>, @location(2) color: vec4<f32> };
struct VOut { @builtin(position) clip: vec4<f32>, @location(0) normal: vec3<f32>, @location(1) color: vec4<f32> };
@vertex fn vs(v: VIn) -> VOut {
    var o: VOut;
    o.clip = u.view_proj * vec4<f32>(v.pos, 1.0);
    o.normal = v.normal;
    o.color = v.color;
    return o;
}
@fragment fn fs(i: VOut) -> @location(0) vec4<f32> {
    let n = normalize(i.normal);
    let d = abs(dot(n, normalize(u.light.xyz)));
    return vec4<f32>(i.color.rgb * (0.45 + 0.55 * d), i.color.a);
}
"#;

const BLIT_SHADER: &str = r#"
@group(0) @binding(0) var t: texture_2d<f32>;
@group(0) @binding(1) var s: sampler;
struct O { @builtin(position) p: vec4<f32>, @location(0) uv: vec2<f32> };
@vertex fn vs(@builtin(vertex_index) i: u32) -> O {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var o: O;
    o.p = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    o.uv = uv;
    return o;
}
@fragment fn fs(i: O) -> @location(0) vec4<f32> { return textureSample(t, s, i.uv); }
"#;

const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Bytes per vertex: position, normal (3 × f32 each), colour (4 × f32).
const VERTEX_BYTES: u64 = 40;

/// A triangle mesh in world coordinates (m), one colour per vertex (sRGB-encoded, 0..1). The
/// indices from `translucent_from` on are drawn after the rest, without writing depth (the limb,
/// so that a spring through it still shows).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub colors: Vec<[f32; 4]>,
    pub indices: Vec<u32>,
    pub translucent_from: Option<usize>,
}

/// An sRGB-encoded colour in linear light (alpha as it is), for an sRGB render target.
fn to_linear(c: [f32; 4]) -> [f32; 4] {
    let l = |v: f32| if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) };
    [l(c[0]), l(c[1]), l(c[2]), c[3]]
}

fn f32s(a: [f64; 3]) -> [f32; 3] {
    [a[0] as f32, a[1] as f32, a[2] as f32]
}

impl Mesh {
    fn vertex(&mut self, p: [f64; 3], n: [f64; 3], c: [f32; 4]) -> u32 {
        self.positions.push(f32s(p));
        self.normals.push(f32s(n));
        self.colors.push(c);
        (self.positions.len() - 1) as u32
    }

    /// A tube of radius `r` from `a` to `b` (open ends), `segments` around.
    pub fn tube(&mut self, a: [f64; 3], b: [f64; 3], r: f64, color: [f32; 4], segments: usize) {
        let (a, b) = (V3::from(a), V3::from(b));
        let d = b - a;
        let len = d.norm();
        if len <= 0.0 || r <= 0.0 || !len.is_finite() {
            return;
        }
        let axis = d / len;
        let helper = if axis.z.abs() < 0.9 { V3::z() } else { V3::x() };
        let e1 = axis.cross(&helper).try_normalize(0.0).unwrap_or_else(V3::x);
        let e2 = axis.cross(&e1);
        let base = self.positions.len() as u32;
        for i in 0..segments {
            let t = std::f64::consts::TAU * i as f64 / segments as f64;
            let n = e1 * t.cos() + e2 * t.sin();
            self.vertex((a + n * r).into(), n.into(), color);
            self.vertex((b + n * r).into(), n.into(), color);
        }
        let s = segments as u32;
        for i in 0..s {
            let j = (i + 1) % s;
            let (a0, b0, a1, b1) = (base + 2 * i, base + 2 * i + 1, base + 2 * j, base + 2 * j + 1);
            self.indices.extend_from_slice(&[a0, b0, a1, a1, b0, b1]);
        }
    }

    /// A sphere of radius `r` at `c`.
    pub fn sphere(&mut self, c: [f64; 3], r: f64, color: [f32; 4], rings: usize, segments: usize) {
        if r <= 0.0 || !r.is_finite() {
            return;
        }
        let base = self.positions.len() as u32;
        for i in 0..=rings {
            let phi = std::f64::consts::PI * i as f64 / rings as f64;
            for j in 0..=segments {
                let th = std::f64::consts::TAU * j as f64 / segments as f64;
                let n = V3::new(phi.sin() * th.cos(), phi.cos(), phi.sin() * th.sin());
                self.vertex((V3::from(c) + n * r).into(), n.into(), color);
            }
        }
        let w = segments as u32 + 1;
        for i in 0..rings as u32 {
            for j in 0..segments as u32 {
                let (a, b) = (base + i * w + j, base + (i + 1) * w + j);
                self.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
            }
        }
    }

    /// A capsule: a tube with a sphere at each end.
    pub fn capsule(&mut self, a: [f64; 3], b: [f64; 3], r: f64, color: [f32; 4]) {
        self.tube(a, b, r, color, 24);
        self.sphere(a, r, color, 10, 24);
        self.sphere(b, r, color, 10, 24);
    }

    /// A dashed tube: `dashes` pieces with gaps between.
    pub fn dashed(&mut self, a: [f64; 3], b: [f64; 3], r: f64, color: [f32; 4], dashes: usize) {
        let (a, b) = (V3::from(a), V3::from(b));
        for i in 0..dashes {
            let (t0, t1) = (i as f64 / dashes as f64, (i as f64 + 0.6) / dashes as f64);
            self.tube(a.lerp(&b, t0).into(), a.lerp(&b, t1).into(), r, color, 8);
        }
    }

    /// What is added from now on is drawn translucent, after the opaque part.
    pub fn begin_translucent(&mut self) {
        self.translucent_from.get_or_insert(self.indices.len());
    }

    fn vertex_bytes(&self, linear: bool) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.positions.len() * VERTEX_BYTES as usize);
        for ((p, n), c) in self.positions.iter().zip(&self.normals).zip(&self.colors) {
            let c = if linear { to_linear(*c) } else { *c };
            for v in p.iter().chain(n).chain(&c) {
                out.extend_from_slice(&v.to_ne_bytes());
            }
        }
        out
    }

    fn index_bytes(&self) -> Vec<u8> {
        self.indices.iter().flat_map(|i| i.to_ne_bytes()).collect()
    }
}

/// The pipelines, installed once per renderer into its callback resources.
struct Resources {
    mesh_pipeline: wgpu::RenderPipeline,
    translucent_pipeline: wgpu::RenderPipeline,
    mesh_layout: wgpu::BindGroupLayout,
    blit_pipeline: wgpu::RenderPipeline,
    blit_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    format: wgpu::TextureFormat,
    /// What `paint` draws: the last prepared picture.
    blit: Option<wgpu::BindGroup>,
    /// The offscreen colour and depth views and their size in pixels.
    target: Option<([u32; 2], wgpu::TextureView, wgpu::TextureView)>,
}

/// Installs the 3D renderer into an egui_wgpu render state (the window's or a headless one).
pub fn install(rs: &egui_wgpu::RenderState) {
    let device = &rs.device;
    let format = rs.target_format;
    let mesh_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("poise 3d uniforms"),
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
    let mesh_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("poise 3d mesh"),
        source: wgpu::ShaderSource::Wgsl(MESH_SHADER.into()),
    });
    let mesh_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("poise 3d mesh"),
        bind_group_layouts: &[Some(&mesh_layout)],
        immediate_size: 0,
    });
    let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
    let mesh_pipeline_with = |depth_write: bool| {
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("poise 3d mesh"),
            layout: Some(&mesh_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &mesh_module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: VERTEX_BYTES,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
            },
            fragment: Some(wgpu::FragmentState {
                module: &mesh_module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(depth_write),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            multiview_mask: None,
            cache: None,
        })
    };
    let mesh_pipeline = mesh_pipeline_with(true);
    let translucent_pipeline = mesh_pipeline_with(false);
    let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("poise 3d blit"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    });
    let blit_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("poise 3d blit"),
        source: wgpu::ShaderSource::Wgsl(BLIT_SHADER.into()),
    });
    let blit_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("poise 3d blit"),
        bind_group_layouts: &[Some(&blit_layout)],
        immediate_size: 0,
    });
    let blit_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("poise 3d blit"),
        layout: Some(&blit_pipeline_layout),
        vertex: wgpu::VertexState {
            module: &blit_module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &blit_module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        multiview_mask: None,
        cache: None,
    });
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("poise 3d"),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    rs.renderer.write().callback_resources.insert(Resources {
        mesh_pipeline,
        translucent_pipeline,
        mesh_layout,
        blit_pipeline,
        blit_layout,
        sampler,
        format,
        blit: None,
        target: None,
    });
}

/// One frame of the 3D view: the mesh, the camera and the picture's size in pixels.
#[derive(Debug)]
pub struct View3dCallback {
    pub mesh: Arc<Mesh>,
    /// Column-major view-projection matrix (world to clip).
    pub view_proj: [[f32; 4]; 4],
    /// Direction towards the light (world).
    pub light: [f32; 3],
    pub size_px: [u32; 2],
    /// Background colour (sRGB, 0..1).
    pub background: [f32; 4],
}

impl CallbackTrait for View3dCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = resources.get_mut::<Resources>() else { return Vec::new() };
        let [w, h] = [self.size_px[0].max(1), self.size_px[1].max(1)];
        // The offscreen picture and its depth buffer, kept while the view keeps its size.
        if res.target.as_ref().is_none_or(|t| t.0 != [w, h]) {
            let extent = wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 };
            let texture = |label, format, usage| {
                device
                    .create_texture(&wgpu::TextureDescriptor {
                        label: Some(label),
                        size: extent,
                        mip_level_count: 1,
                        sample_count: 1,
                        dimension: wgpu::TextureDimension::D2,
                        format,
                        usage,
                        view_formats: &[],
                    })
                    .create_view(&Default::default())
            };
            let color_usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
            res.target = Some((
                [w, h],
                texture("poise 3d colour", res.format, color_usage),
                texture("poise 3d depth", DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT),
            ));
        }
        let Some((_, color_view, depth_view)) = res.target.clone() else { return Vec::new() };
        let linear = res.format.is_srgb();
        let mut uniform = Vec::with_capacity(80);
        for col in &self.view_proj {
            for v in col {
                uniform.extend_from_slice(&v.to_ne_bytes());
            }
        }
        for v in [self.light[0], self.light[1], self.light[2], 0.0] {
            uniform.extend_from_slice(&v.to_ne_bytes());
        }
        let ubuf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("poise 3d uniforms"),
            size: uniform.len() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&ubuf, 0, &uniform);
        let ubind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("poise 3d uniforms"),
            layout: &res.mesh_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: ubuf.as_entire_binding() }],
        });
        let bg = self.background;
        let clear = if linear { to_linear(bg) } else { bg };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("poise 3d"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &color_view,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: clear[0] as f64,
                            g: clear[1] as f64,
                            b: clear[2] as f64,
                            a: clear[3] as f64,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            if !self.mesh.indices.is_empty() {
                let vbytes = self.mesh.vertex_bytes(linear);
                let ibytes = self.mesh.index_bytes();
                let vbuf = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("poise 3d vertices"),
                    size: vbytes.len() as u64,
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                queue.write_buffer(&vbuf, 0, &vbytes);
                let ibuf = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("poise 3d indices"),
                    size: ibytes.len() as u64,
                    usage: wgpu::BufferUsages::INDEX | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                queue.write_buffer(&ibuf, 0, &ibytes);
                let n = self.mesh.indices.len() as u32;
                let split = self.mesh.translucent_from.map_or(n, |t| (t as u32).min(n));
                pass.set_bind_group(0, &ubind, &[]);
                pass.set_vertex_buffer(0, vbuf.slice(..));
                pass.set_index_buffer(ibuf.slice(..), wgpu::IndexFormat::Uint32);
                pass.set_pipeline(&res.mesh_pipeline);
                pass.draw_indexed(0..split, 0, 0..1);
                if split < n {
                    pass.set_pipeline(&res.translucent_pipeline);
                    pass.draw_indexed(split..n, 0, 0..1);
                }
            }
        }
        res.blit = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("poise 3d blit"),
            layout: &res.blit_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&color_view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&res.sampler) },
            ],
        }));
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        let Some(res) = resources.get::<Resources>() else { return };
        let Some(bind) = &res.blit else { return };
        render_pass.set_pipeline(&res.blit_pipeline);
        render_pass.set_bind_group(0, bind, &[]);
        render_pass.draw(0..3, 0..1);
    }
}

/// The 3D views' orbit camera: turned about the vertical, then tilted, and zoomed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub yaw_rad: f64,
    pub pitch_rad: f64,
    /// Pixels per metre relative to the fitted view.
    pub zoom: f64,
}

impl Default for Orbit {
    fn default() -> Self {
        Orbit { yaw_rad: 0.9, pitch_rad: 0.45, zoom: 1.0 }
    }
}

impl Orbit {
    /// Turned by a drag, zoomed by the wheel over the view, reset by a double click.
    pub fn follow(&mut self, ui: &egui::Ui, response: &egui::Response) {
        if response.dragged() {
            let d = response.drag_delta();
            self.yaw_rad += 0.01 * d.x as f64;
            self.pitch_rad = (self.pitch_rad + 0.01 * d.y as f64).clamp(-1.5, 1.5);
        }
        if response.double_clicked() {
            *self = Orbit::default();
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.zoom = (self.zoom * (1.0 + 0.002 * scroll as f64)).clamp(0.05, 50.0);
            }
        }
    }

    /// The corner axes (x, y, z) and the hint, over a view drawn with `cam` in `rect`.
    pub fn decorate(painter: &egui::Painter, cam: &Camera, rect: egui::Rect, ink: egui::Color32) {
        use egui::{Align2, Color32, FontId, Stroke, Vec2};
        let small = FontId::proportional(11.0);
        let o = rect.left_bottom() + Vec2::new(34.0, -30.0);
        for (axis, name, color) in [
            ([1.0, 0.0, 0.0], "x", Color32::from_rgb(200, 60, 60)),
            ([0.0, 1.0, 0.0], "y", Color32::from_rgb(60, 160, 60)),
            ([0.0, 0.0, 1.0], "z", Color32::from_rgb(60, 90, 210)),
        ] {
            let c = cam.centre;
            let (a, _) = cam.project(c);
            let (b, _) = cam.project((Vector3::from(c) + Vector3::from(axis)).into());
            let d = (b - a).normalized() * 20.0;
            painter.arrow(o, d, Stroke::new(1.5, color));
            painter.text(o + d * 1.2, Align2::CENTER_CENTER, name, small.clone(), color);
        }
        // Wrapped to the view's width: a narrow view keeps the whole hint.
        let hint = painter.layout(
            "drag to turn · wheel to zoom · double-click to reset".to_string(),
            small,
            ink.gamma_multiply(0.7),
            (rect.width() - 12.0).max(40.0),
        );
        painter.galley(rect.left_top() + Vec2::new(6.0, 4.0), hint, ink);
    }
}

/// An sRGB colour as the renderer takes it (0..1).
pub fn rgba(c: egui::Color32) -> [f32; 4] {
    let [r, g, b, a] = c.to_srgba_unmultiplied();
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, a as f32 / 255.0]
}

/// An orbit camera fitted to a scene in a rectangle: world y up, turned about it (yaw), then
/// tilted (pitch); orthographic.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    pub centre: [f64; 3],
    pub px_per_m: f64,
    /// Half the depth range (m).
    depth_m: f64,
    yaw: (f64, f64),
    pitch: (f64, f64),
    rect: egui::Rect,
}

impl Camera {
    /// Fitted on `pts` (at least one), with `extra` points and their radii taken into the depth
    /// only (what may reach out of view).
    pub fn fit(pts: &[[f64; 3]], extra: &[([f64; 3], f64)], orbit: &Orbit, rect: egui::Rect) -> Camera {
        let n = pts.len().max(1) as f64;
        let centre: [f64; 3] = (pts.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / n).into();
        let dist = |p: &[f64; 3]| (Vector3::from(*p) - Vector3::from(centre)).norm();
        let size = pts.iter().map(dist).fold(0.05f64, f64::max);
        let reach = extra.iter().map(|(p, r)| dist(p) + r).fold(size, f64::max);
        Camera {
            centre,
            px_per_m: orbit.zoom * 0.42 * rect.width().min(rect.height()) as f64 / size,
            depth_m: 1.2 * reach,
            yaw: (orbit.yaw_rad.cos(), orbit.yaw_rad.sin()),
            pitch: (orbit.pitch_rad.cos(), orbit.pitch_rad.sin()),
            rect,
        }
    }

    /// The view axes: rows taking world offsets to (right, up, towards the viewer).
    pub fn rows(&self) -> [[f64; 3]; 3] {
        let ((cy, sy), (cp, sp)) = (self.yaw, self.pitch);
        [[cy, 0.0, sy], [sp * sy, cp, -sp * cy], [-cp * sy, sp, cp * cy]]
    }

    /// Screen point and depth (larger is nearer).
    pub fn project(&self, p: [f64; 3]) -> (egui::Pos2, f64) {
        let d = [p[0] - self.centre[0], p[1] - self.centre[1], p[2] - self.centre[2]];
        let r = self.rows();
        let v = |k: usize| r[k][0] * d[0] + r[k][1] * d[1] + r[k][2] * d[2];
        (self.rect.center() + egui::Vec2::new((v(0) * self.px_per_m) as f32, -(v(1) * self.px_per_m) as f32), v(2))
    }

    /// World to clip (column-major) for the wgpu renderer: x and y as [`Camera::project`], depth
    /// 0 (near) to 1 (far).
    pub fn view_proj(&self) -> [[f32; 4]; 4] {
        let r = self.rows();
        let sx = self.px_per_m / (0.5 * self.rect.width() as f64);
        let sy = self.px_per_m / (0.5 * self.rect.height() as f64);
        let sz = -0.5 / self.depth_m;
        let rows = [
            [r[0][0] * sx, r[0][1] * sx, r[0][2] * sx],
            [r[1][0] * sy, r[1][1] * sy, r[1][2] * sy],
            [r[2][0] * sz, r[2][1] * sz, r[2][2] * sz],
        ];
        let t = |k: usize, off: f64| {
            off - (rows[k][0] * self.centre[0] + rows[k][1] * self.centre[1] + rows[k][2] * self.centre[2])
        };
        let c = |v: f64| v as f32;
        [
            [c(rows[0][0]), c(rows[1][0]), c(rows[2][0]), 0.0],
            [c(rows[0][1]), c(rows[1][1]), c(rows[2][1]), 0.0],
            [c(rows[0][2]), c(rows[1][2]), c(rows[2][2]), 0.0],
            [c(t(0, 0.0)), c(t(1, 0.0)), c(t(2, 0.5)), 1.0],
        ]
    }

    /// Direction towards the light (world): from over the viewer's right shoulder.
    pub fn light(&self) -> [f32; 3] {
        let r = self.rows();
        let v = [0.4, 0.6, 1.0];
        let w = |k: usize| (r[0][k] * v[0] + r[1][k] * v[1] + r[2][k] * v[2]) as f32;
        [w(0), w(1), w(2)]
    }
}
