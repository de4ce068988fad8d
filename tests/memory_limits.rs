//! A scene larger than the adapter can hold is refused before any allocation, with the memory
//! needed and the limit it exceeds, never a device-lost crash.

mod common;

use tamshy::scene::MAX_PARTICLES;
use tamshy::sim::{MemoryEstimate, SimError, World};

#[test]
fn the_estimate_refuses_buffers_over_the_binding_limit() {
    let scene = common::load_scene("dam_break.toml");
    let limits = wgpu::Limits { max_storage_buffer_binding_size: 64 << 20, ..wgpu::Limits::default() };
    let estimate = MemoryEstimate::new(&scene, 5_000_000).unwrap();
    let error = estimate.check(&limits).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("5000000 particles") && message.contains("76.3 MiB"), "{message}");
    assert!(message.contains("at most 64.0 MiB") && message.contains("--particles"), "{message}");
    assert!(MemoryEstimate::new(&scene, 1_000_000).unwrap().check(&limits).is_ok());
    assert!(estimate.per_particle_bytes <= 150, "memory per particle {} B", estimate.per_particle_bytes);
}

#[test]
fn the_adapter_refuses_a_scene_over_its_limits() {
    let ctx = common::gpu();
    let binding_limit = ctx.limits.max_storage_buffer_binding_size.min(ctx.limits.max_buffer_size);
    let too_many = (binding_limit / 16 + 50_000) as usize;
    let scene = common::load_scene("dam_break.toml");
    if too_many > MAX_PARTICLES {
        // A large adapter: the scene's own particle cap refuses first, naming the count.
        let error = scene.with_particle_count(too_many).unwrap_err();
        assert!(error.to_string().contains("particles"), "{error}");
        return;
    }
    let scene = scene.with_particle_count(too_many).unwrap();
    match World::new(ctx, &scene) {
        Err(SimError::TooLarge { buffer, .. }) => assert_eq!(buffer, "position"),
        Err(other) => panic!("unexpected error: {other}"),
        Ok(world) => panic!("{} particles were accepted", world.particle_count()),
    }
}
