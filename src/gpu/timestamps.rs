//! GPU timestamp queries for timing compute passes: a query set with one begin/end pair per span,
//! the `timestamp_writes` a pass needs to fill a span, and the read-back of the span durations.
//!
//! Only the pass-boundary writes are used, which need just `Features::TIMESTAMP_QUERY` (not the
//! `*_INSIDE_ENCODERS` / `*_INSIDE_PASSES` extensions), so every adapter with timestamps can time.

use super::readback::read_pod;

/// Timestamps a pass boundary takes: begin and end.
const QUERIES_PER_SPAN: u32 = 2;

/// `spans` begin/end timestamp pairs and the buffer they are resolved into.
pub struct TimestampSpans {
    queries: wgpu::QuerySet,
    resolved: wgpu::Buffer,
    spans: u32,
}

impl TimestampSpans {
    /// Room for `spans` timed passes. The device must have `Features::TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device, spans: u32) -> Self {
        let count = (spans * QUERIES_PER_SPAN).max(QUERIES_PER_SPAN);
        assert!(count <= wgpu::QUERY_SET_MAX_QUERIES, "{spans} timed spans exceed one query set");
        let queries = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("pass timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count,
        });
        let resolved = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("resolved timestamps"),
            size: count as u64 * wgpu::QUERY_SIZE as u64,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Self { queries, resolved, spans }
    }

    /// The `timestamp_writes` of the compute pass that span `span` times, from its start to its end.
    pub fn pass_writes(&self, span: u32) -> wgpu::ComputePassTimestampWrites<'_> {
        assert!(span < self.spans, "span {span} of {}", self.spans);
        wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(span * QUERIES_PER_SPAN),
            end_of_pass_write_index: Some(span * QUERIES_PER_SPAN + 1),
        }
    }

    /// Records the copy of every timestamp into the resolve buffer, after the timed passes.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.queries, 0..self.spans * QUERIES_PER_SPAN, &self.resolved, 0);
    }

    /// The duration of each span in seconds, waiting for the GPU (call after submitting the
    /// encoder `resolve` recorded into).
    pub fn read_seconds(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Vec<f64> {
        let ticks: Vec<u64> = read_pod(device, queue, &self.resolved, (self.spans * QUERIES_PER_SPAN) as usize);
        let nanoseconds_per_tick = queue.get_timestamp_period() as f64;
        // An end before its begin is not a duration; drivers are allowed such readings for
        // passes that do no work, so they count as zero time rather than wrapping around.
        ticks.chunks_exact(2).map(|pair| pair[1].saturating_sub(pair[0]) as f64 * nanoseconds_per_tick * 1e-9).collect()
    }
}
