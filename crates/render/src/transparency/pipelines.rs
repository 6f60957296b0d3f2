//! Object pipelines of the transparent passes, made on first use: a scene without
//! transparency never compiles them, and each (kind, pass, face) is built once.

use super::targets::{
    OPACITY_FORMAT, PEEL_COLOR_FORMAT, PEEL_DEPTH_FORMAT, WBOIT_ACCUM_FORMAT, WBOIT_REVEAL_FORMAT,
};
use crate::error::Result;
use crate::objects::{self, Kind, Layouts, PipelineSpec};
use crate::shader;
use crate::target::COLOR_FORMAT;
use std::collections::HashMap;

/// Which pass an object pipeline serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pass {
    /// Back faces at full opacity in the opaque pass (backfaces "opaque").
    OpaqueBack,
    /// Plain alpha blending.
    Blended,
    /// Weighted blended accumulation.
    Wboit,
    /// One dual depth peeling iteration.
    Dpoit,
    /// The nearest transparent layer's depth and opacity.
    Layer,
}

/// Which surface of a primitive a pipeline draws (the shaders' `FACE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Face {
    /// The nearest surface, front- or back-facing.
    Nearest = 0,
    /// Front faces (the entry side of impostors).
    Front = 1,
    /// Back faces (the exit side of impostors).
    Back = 2,
}

impl Pass {
    fn define(self) -> Option<&'static str> {
        match self {
            Pass::OpaqueBack | Pass::Blended => None,
            Pass::Wboit => Some("OUT_WBOIT"),
            Pass::Dpoit => Some("OUT_DPOIT"),
            Pass::Layer => Some("OUT_TDEPTH"),
        }
    }

    fn targets(self) -> Vec<Option<wgpu::ColorTargetState>> {
        let t = |format, blend| {
            Some(wgpu::ColorTargetState {
                format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let both = |c: wgpu::BlendComponent| Some(wgpu::BlendState { color: c, alpha: c });
        let comp = |src_factor, dst_factor, operation| wgpu::BlendComponent {
            src_factor,
            dst_factor,
            operation,
        };
        use wgpu::{BlendFactor as F, BlendOperation as O};
        let max = both(comp(F::One, F::One, O::Max));
        match self {
            Pass::OpaqueBack => vec![t(COLOR_FORMAT, None)],
            Pass::Blended => vec![t(COLOR_FORMAT, Some(wgpu::BlendState::ALPHA_BLENDING))],
            Pass::Wboit => vec![
                t(WBOIT_ACCUM_FORMAT, both(comp(F::One, F::One, O::Add))),
                // Revealage: the product of (1 − α) over all layers.
                t(
                    WBOIT_REVEAL_FORMAT,
                    both(comp(F::Zero, F::OneMinusSrc, O::Add)),
                ),
            ],
            Pass::Dpoit => vec![
                t(PEEL_COLOR_FORMAT, max),
                t(PEEL_COLOR_FORMAT, max),
                t(PEEL_DEPTH_FORMAT, max),
            ],
            Pass::Layer => vec![t(OPACITY_FORMAT, None)],
        }
    }

    fn depth_write(self) -> bool {
        matches!(self, Pass::OpaqueBack | Pass::Layer)
    }
}

/// The cache of transparent-pass object pipelines.
pub struct ObjectPipelines {
    layout: wgpu::PipelineLayout,
    peel_layout: wgpu::PipelineLayout,
    /// Group 2 of the peeling pipelines: the previous peel's depth and front colour.
    pub peel_group: wgpu::BindGroupLayout,
    conservative: bool,
    modules: HashMap<(Kind, Pass), wgpu::ShaderModule>,
    pipelines: HashMap<(Kind, Pass, Face), wgpu::RenderPipeline>,
}

/// A bind group layout of `n` unfilterable float textures at bindings 0..n.
pub fn textures_layout(device: &wgpu::Device, label: &str, n: u32) -> wgpu::BindGroupLayout {
    let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
    let entries: Vec<_> = (0..n)
        .map(|b| crate::layout::texture_entry(b, unfilterable))
        .collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &entries,
    })
}

impl ObjectPipelines {
    /// An empty cache over the renderer's layouts.
    pub fn new(device: &wgpu::Device, layouts: &Layouts, conservative: bool) -> ObjectPipelines {
        let peel_group = textures_layout(device, "peel", 2);
        let peel_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("peel"),
            bind_group_layouts: &[
                Some(&layouts.frame),
                Some(&layouts.object),
                Some(&peel_group),
            ],
            immediate_size: 0,
        });
        ObjectPipelines {
            layout: layouts.pipeline.clone(),
            peel_layout,
            peel_group,
            conservative,
            modules: HashMap::new(),
            pipelines: HashMap::new(),
        }
    }

    /// The pipeline drawing `face` of `kind` in `pass`, built on first use.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        kind: Kind,
        pass: Pass,
        face: Face,
    ) -> Result<wgpu::RenderPipeline> {
        if let Some(p) = self.pipelines.get(&(kind, pass, face)) {
            return Ok(p.clone());
        }
        if !self.modules.contains_key(&(kind, pass)) {
            let variant = kind.variant(self.conservative);
            let extra: Vec<&str> = pass.define().into_iter().collect();
            let m = shader::create_module_with(device, &variant, &extra)?;
            self.modules.insert((kind, pass), m);
        }
        let module = &self.modules[&(kind, pass)];
        let targets = pass.targets();
        let mut constants = vec![("FACE", face as u32 as f64)];
        if pass == Pass::OpaqueBack {
            constants.push(("OPAQUE_OUT", 1.0));
        }
        let p = objects::object_pipeline(
            device,
            kind,
            &PipelineSpec {
                module,
                layout: if pass == Pass::Dpoit {
                    &self.peel_layout
                } else {
                    &self.layout
                },
                fs: "fs_main",
                targets: &targets,
                depth_write: pass.depth_write(),
                constants: &constants,
            },
        );
        tracing::debug!(?kind, ?pass, ?face, "transparency pipeline built");
        self.pipelines.insert((kind, pass, face), p.clone());
        Ok(p)
    }
}
