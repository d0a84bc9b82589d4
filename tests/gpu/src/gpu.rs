//! The runtime's WGSL batch kernel (`bssrdf_batch`) on a wgpu device.

use bssrdf_runtime::shader::WGSL;
use std::time::{Duration, Instant};

/// One query record of the batch kernel (`BssrdfQuery` in the shader): an op and fifteen
/// arguments as raw f32 bits.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Query {
    /// `BSSRDF_OP_*`, plus [`ABSORPTION`] when the albedo argument is 1 − α'.
    pub op: u32,
    /// Arguments (f32 bits).
    pub args: [u32; 15],
}

/// The shader's op codes.
pub mod op {
    /// (α') → ρ_eff
    pub const RHO_EFF: u32 = 0;
    /// (α', r) → pdf
    pub const PDF: u32 = 1;
    /// (α', r) → profile
    pub const PROFILE: u32 = 2;
    /// (α', r) → cdf
    pub const CDF: u32 = 3;
    /// (α', u) → sample
    pub const SAMPLE: u32 = 4;
    /// (α', q) → r_max
    pub const R_MAX: u32 = 5;
    /// (ρ) → (α', 1 − α')
    pub const ALBEDO_FROM_RHO_EFF: u32 = 6;
    /// (α') → r_end
    pub const R_END: u32 = 7;
    /// (α' ×3, σ't ×3, u) → (radius, channel)
    pub const SAMPLE_RADIUS: u32 = 8;
    /// (α' ×3, σ't ×3, r) → pdf_radius
    pub const PDF_RADIUS: u32 = 9;
    /// (α' ×3, σ't ×3, frame normal ×3, p ×3, u_axis, u_disk ×2) → (origin ×3, direction ×3,
    /// length, radius)
    pub const SAMPLE_PROBE: u32 = 10;
    /// The same arguments → (channel, axis)
    pub const PROBE_INDICES: u32 = 11;
    /// (α' ×3, σ't ×3, frame normal ×3, offset ×3, hit normal ×3) → probe_pdf
    pub const PROBE_PDF: u32 = 12;
}

/// Op flag: the albedo argument is the absorption fraction.
pub const ABSORPTION: u32 = 256;

impl Query {
    /// A query with arguments given as f32.
    pub fn new(op: u32, args: &[f32]) -> Query {
        let mut a = [0u32; 15];
        for (d, s) in a.iter_mut().zip(args) {
            *d = s.to_bits();
        }
        Query { op, args: a }
    }
}

/// Whether a SPIR-V module declares an entry point called `name` (OpEntryPoint's literal).
fn spirv_has_entry(words: &[u32], name: &str) -> bool {
    let mut i = 5;
    while i < words.len() {
        let (count, opcode) = ((words[i] >> 16) as usize, words[i] & 0xffff);
        if count == 0 {
            return false;
        }
        if opcode == 15 && i + 3 < words.len() {
            let end = (i + count).min(words.len());
            let bytes: Vec<u8> = words[i + 3..end]
                .iter()
                .flat_map(|w| w.to_le_bytes())
                .collect();
            let lit = bytes.split(|&b| b == 0).next().unwrap_or(&[]);
            if lit == name.as_bytes() {
                return true;
            }
        }
        i += count;
    }
    false
}

/// The first Vulkan adapter's device and queue (lavapipe on a machine without a GPU), its
/// description and limits (the device is created with the adapter's own limits).
///
/// # Errors
///
/// Why no adapter or device could be had.
pub fn open_device() -> Result<(wgpu::Device, wgpu::Queue, wgpu::AdapterInfo, wgpu::Limits), String>
{
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        ..Default::default()
    }))
    .map_err(|e| format!("no Vulkan adapter: {e}"))?;
    let info = adapter.get_info();
    let limits = adapter.limits();
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("bssrdf"),
        required_features: wgpu::Features::empty(),
        required_limits: limits.clone(),
        ..Default::default()
    }))
    .map_err(|e| format!("no device: {e}"))?;
    Ok((device, queue, info, limits))
}

/// A device with the batch pipeline built.
#[derive(Debug)]
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::ComputePipeline,
    /// What wgpu says the adapter is.
    pub info: wgpu::AdapterInfo,
    max_binding: u64,
}

/// A batch's results and how long the device took.
#[derive(Debug)]
pub struct Answers {
    /// Per query: the eight result words (f32 bits; unused ones 0).
    pub values: Vec<[u32; 8]>,
    /// Wall time from submit to the results being mapped (excludes upload and pipeline build).
    pub gpu_time: Duration,
}

impl Gpu {
    /// The first Vulkan adapter (lavapipe on a machine without a GPU), with the pipeline built
    /// from the runtime's WGSL.
    ///
    /// # Errors
    ///
    /// Why no adapter, device or pipeline could be had.
    pub fn new() -> Result<Gpu, String> {
        Gpu::with_source(wgpu::ShaderSource::Wgsl(WGSL.into()), "bssrdf.wgsl")
    }

    /// The same with the kernel from a SPIR-V module (a translation: naga's `bssrdf.spv`, or
    /// glslang's compilation of the GLSL or HLSL translation). wgpu reads it with naga's
    /// SPIR-V front end; its entry point must be `bssrdf_batch`, or `main` (glslang's name for
    /// a GLSL entry point).
    ///
    /// # Errors
    ///
    /// As [`new`](Self::new), and a module that is not SPIR-V.
    pub fn with_spirv(bytes: &[u8], label: &str) -> Result<Gpu, String> {
        if !bytes.len().is_multiple_of(4) {
            return Err(format!("{label}: not whole SPIR-V words"));
        }
        let words: Vec<u32> = bytes
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        Gpu::with_source(wgpu::ShaderSource::SpirV(words.into()), label)
    }

    fn with_source(source: wgpu::ShaderSource<'_>, label: &str) -> Result<Gpu, String> {
        let (device, queue, info, limits) = open_device()?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let entry = match &source {
            wgpu::ShaderSource::SpirV(words) if spirv_has_entry(words, "main") => "main",
            _ => "bssrdf_batch",
        };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("bssrdf_batch"),
            layout: None,
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(format!("pipeline: {e}"));
        }
        let max_binding = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        Ok(Gpu {
            device,
            queue,
            pipeline,
            info,
            max_binding,
        })
    }

    /// Runs `queries` against `table` (the file's bytes, uploaded unchanged, zero padded to a
    /// multiple of four). Splits into batches that fit the binding limits.
    ///
    /// # Errors
    ///
    /// A device or mapping failure.
    pub fn run(&self, table: &[u8], queries: &[Query]) -> Result<Answers, String> {
        use wgpu::util::DeviceExt;
        let mut words = table.to_vec();
        words.resize(table.len().div_ceil(4) * 4, 0);
        let table_buf = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("table"),
                contents: &words,
                usage: wgpu::BufferUsages::STORAGE,
            });
        let per_batch = ((self.max_binding / 64) as usize).clamp(1, 1 << 20);
        let mut values = Vec::with_capacity(queries.len());
        let mut gpu_time = Duration::ZERO;
        for chunk in queries.chunks(per_batch) {
            let n = chunk.len() as u64;
            let q_buf = self
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("queries"),
                    contents: bytemuck::cast_slice(chunk),
                    usage: wgpu::BufferUsages::STORAGE,
                });
            let out = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("results"),
                size: 32 * n,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            let read = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: 32 * n,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &self.pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: table_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: q_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: out.as_entire_binding(),
                    },
                ],
            });
            let mut enc = self.device.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &bind, &[]);
                // Sixteen queries per invocation (the kernel loops with a grid stride), so the
                // header is read once per sixteen.
                pass.dispatch_workgroups(n.div_ceil(64 * 16).min(65_535) as u32, 1, 1);
            }
            enc.copy_buffer_to_buffer(&out, 0, &read, 0, 32 * n);
            let start = Instant::now();
            self.queue.submit([enc.finish()]);
            let slice = read.slice(..);
            let (tx, rx) = std::sync::mpsc::channel();
            slice.map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
            self.device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| format!("poll: {e}"))?;
            rx.recv()
                .map_err(|e| e.to_string())?
                .map_err(|e| format!("map: {e}"))?;
            gpu_time += start.elapsed();
            let data = slice
                .get_mapped_range()
                .map_err(|e| format!("mapped range: {e}"))?;
            let w: &[u32] = bytemuck::cast_slice(&data);
            values.extend(w.chunks_exact(8).map(|p| std::array::from_fn(|k| p[k])));
            drop(data);
            read.unmap();
        }
        Ok(Answers { values, gpu_time })
    }
}
