//! Per-stage GPU time of one step, from timestamp queries.
//!
//! The normal step records all its dispatches into one compute pass, which a timestamp can only
//! bracket as a whole. The profiled step records the same stages in the same order, each in its
//! own compute pass with begin/end timestamps, so it is a real step that the state advances by,
//! at the cost of a few pass boundaries; the normal path is left untouched.
//!
//! On lavapipe, profile on a device that has not rendered: after a render pass, its compute-pass
//! timestamps no longer bracket their passes (src/bench/render_fps.rs renders on its own device).

use crate::gpu::timestamps::TimestampSpans;
use serde::Serialize;

/// One stage of the step, as the profiler records it: its name (the label of its dispatches, as
/// `World::step_dispatches` lists them) and what it records into a compute pass.
pub(crate) struct Stage<'a> {
    pub name: &'a str,
    pub encode: Box<dyn Fn(&mut wgpu::ComputePass<'_>) + 'a>,
}

/// GPU time of one stage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageTime {
    pub stage: String,
    pub seconds: f64,
}

/// GPU time of each stage of one step, in the step's order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassTimings {
    pub stages: Vec<StageTime>,
}

impl PassTimings {
    /// The stages' times added up: the step's GPU time without the gaps between passes.
    pub fn total_seconds(&self) -> f64 {
        self.stages.iter().map(|s| s.seconds).sum()
    }

    pub fn seconds_of(&self, stage: &str) -> Option<f64> {
        self.stages.iter().find(|s| s.stage == stage).map(|s| s.seconds)
    }
}

/// Records `stages` once, each in its own timed compute pass, submits them and waits for their
/// timestamps. `None` when the device has no timestamp queries.
pub(crate) fn time_stages(device: &wgpu::Device, queue: &wgpu::Queue, stages: &[Stage<'_>]) -> Option<PassTimings> {
    if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
        return None;
    }
    let spans = TimestampSpans::new(device, stages.len() as u32);
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("profiled step") });
    for (index, stage) in stages.iter().enumerate() {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(stage.name),
            timestamp_writes: Some(spans.pass_writes(index as u32)),
        });
        (stage.encode)(&mut pass);
    }
    spans.resolve(&mut encoder);
    queue.submit([encoder.finish()]);
    let seconds = spans.read_seconds(device, queue);
    let stages = stages.iter().zip(seconds).map(|(stage, seconds)| StageTime { stage: stage.name.into(), seconds });
    Some(PassTimings { stages: stages.collect() })
}
