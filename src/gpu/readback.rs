//! Copying GPU buffers back to the host: blocking reads for tests and exports, and a non-blocking
//! reader for statistics that the host polls once per frame without stalling the queue.

use std::sync::{Arc, Mutex};

/// Reads `size` bytes of `source` from `offset`, waiting for the GPU.
pub fn read_buffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    source: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Vec<u8> {
    if size == 0 {
        return Vec::new();
    }
    let staging = staging_buffer(device, size);
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(source, offset, &staging, 0, size);
    queue.submit([encoder.finish()]);
    map_blocking(device, &staging)
}

pub fn read_pod<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    source: &wgpu::Buffer,
    count: usize,
) -> Vec<T> {
    let bytes = read_buffer(device, queue, source, 0, (count * std::mem::size_of::<T>()) as u64);
    bytemuck::pod_collect_to_vec(&bytes)
}

fn staging_buffer(device: &wgpu::Device, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback staging"),
        size: size.next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Waits until `ready` holds the map callback's result. Polling alone is not enough when other
/// threads poll the same device: the callback runs on whichever thread's poll finds the work
/// done, possibly just after this thread's poll returned.
fn wait_until_set(device: &wgpu::Device, ready: &Mutex<Option<bool>>) -> bool {
    loop {
        if let Some(ok) = *ready.lock().unwrap() {
            return ok;
        }
        device.poll(wgpu::PollType::wait_indefinitely()).expect("GPU device lost while waiting for a readback");
        if ready.lock().unwrap().is_none() {
            std::thread::yield_now();
        }
    }
}

/// Maps a MAP_READ buffer whose copy has been submitted and returns its bytes.
pub fn map_blocking(device: &wgpu::Device, staging: &wgpu::Buffer) -> Vec<u8> {
    let ready = Arc::new(Mutex::new(None));
    let flag = Arc::clone(&ready);
    staging.map_async(wgpu::MapMode::Read, .., move |result| *flag.lock().unwrap() = Some(result.is_ok()));
    assert!(wait_until_set(device, &ready), "mapping a readback buffer failed");
    let bytes = staging.get_mapped_range(..).expect("mapped readback range").to_vec();
    staging.unmap();
    bytes
}

/// A staging buffer that is filled by a copy recorded in the caller's encoder and mapped after
/// the submit; `try_take` returns the bytes once the GPU has finished, without waiting.
pub struct AsyncReadback {
    staging: wgpu::Buffer,
    size: u64,
    ready: Arc<Mutex<Option<bool>>>,
    in_flight: bool,
}

impl AsyncReadback {
    pub fn new(device: &wgpu::Device, size: u64) -> Self {
        let size = size.max(4).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        Self { staging: staging_buffer(device, size), size, ready: Arc::new(Mutex::new(None)), in_flight: false }
    }

    pub fn is_in_flight(&self) -> bool {
        self.in_flight
    }

    /// Records a copy of `size` bytes of `source` to `staging_offset`; call `start` after submitting
    /// the encoder. Must not be called while a read is in flight.
    pub fn record_copy(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        source: &wgpu::Buffer,
        size: u64,
        staging_offset: u64,
    ) {
        assert!(!self.in_flight && staging_offset + size <= self.size, "readback copy out of range or in flight");
        encoder.copy_buffer_to_buffer(source, 0, &self.staging, staging_offset, size);
    }

    pub fn start(&mut self) {
        let ready = Arc::clone(&self.ready);
        *ready.lock().unwrap() = None;
        self.staging.map_async(wgpu::MapMode::Read, .., move |result| {
            *ready.lock().unwrap() = Some(result.is_ok());
        });
        self.in_flight = true;
    }

    /// The bytes, if the GPU has delivered them (polls the device without blocking).
    pub fn try_take(&mut self, device: &wgpu::Device) -> Option<Vec<u8>> {
        if !self.in_flight {
            return None;
        }
        let _ = device.poll(wgpu::PollType::Poll);
        let state = *self.ready.lock().unwrap();
        let ok = state?;
        self.in_flight = false;
        assert!(ok, "mapping a statistics buffer failed");
        let bytes = self.staging.get_mapped_range(..).expect("mapped readback range").to_vec();
        self.staging.unmap();
        Some(bytes)
    }

    /// Waits for the bytes of the read in flight.
    pub fn wait(&mut self, device: &wgpu::Device) -> Option<Vec<u8>> {
        if !self.in_flight {
            return None;
        }
        wait_until_set(device, &self.ready);
        self.try_take(device)
    }
}
