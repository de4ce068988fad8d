//! The step's time at several workgroup sizes of the particle passes on one adapter, to choose
//! the size for that adapter (`tamshy bench-step --workgroup-sweep`). One World per size, all
//! built from the same respaced scene; their timed batches are interleaved (size 1, size 2, …,
//! then again), so a shared machine's changing load falls on every size alike.

use super::gpu_step::run_steps;
use super::statistics::median;
use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::World;
use anyhow::{Context, Result};
use serde::Serialize;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRow {
    pub workgroup_size: u32,
    /// ms per step of each batch, in the order they ran.
    pub batch_ms_per_step: Vec<f64>,
    pub ms_per_step: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorkgroupSweep {
    pub scene: String,
    pub particles: u32,
    pub steps_per_batch: u32,
    pub rows: Vec<SweepRow>,
}

impl WorkgroupSweep {
    /// The row with the lowest median ms per step.
    pub fn fastest(&self) -> Option<&SweepRow> {
        self.rows.iter().min_by(|a, b| a.ms_per_step.total_cmp(&b.ms_per_step))
    }

    pub fn text(&self) -> String {
        let mut out = format!(
            "{}: {} particles, workgroup sizes interleaved, {} batches of {} steps each\n",
            self.scene,
            self.particles,
            self.rows.first().map_or(0, |r| r.batch_ms_per_step.len()),
            self.steps_per_batch
        );
        let best = self.fastest().map_or(f64::NAN, |r| r.ms_per_step);
        out.push_str("  workgroup   ms/step   vs fastest   batches (ms/step)\n");
        for row in &self.rows {
            let batches: Vec<String> = row.batch_ms_per_step.iter().map(|ms| format!("{ms:.3}")).collect();
            out.push_str(&format!(
                "  {:>9} {:>9.3} {:>11.2}x   {}\n",
                row.workgroup_size,
                row.ms_per_step,
                row.ms_per_step / best,
                batches.join(" ")
            ));
        }
        if let Some(row) = self.fastest() {
            out.push_str(&format!(
                "  fastest: {} (run with --workgroup-size {})\n",
                row.workgroup_size, row.workgroup_size
            ));
        }
        out
    }
}

/// Times `scene` respaced to about `particles` at each of `sizes`: `warmup` untimed steps per
/// World, then `batches` rounds of one batch of `steps` steps per size.
pub fn sweep_workgroup_sizes(
    ctx: &mut GpuContext,
    scene: &Scene,
    particles: usize,
    sizes: &[u32],
    (warmup, steps, batches): (u32, u32, u32),
) -> Result<WorkgroupSweep> {
    let scene = scene.with_particle_count(particles)?;
    let chosen = ctx.workgroup_size;
    let worlds: Result<Vec<World>> = sizes
        .iter()
        .map(|&size| {
            ctx.set_workgroup_size(size)?;
            let mut world = World::new(ctx, &scene).with_context(|| format!("workgroup size {size}"))?;
            world.clear_target_time();
            for _ in 0..warmup {
                run_steps(&mut world, 1)?;
            }
            Ok(world)
        })
        .collect();
    ctx.set_workgroup_size(chosen)?;
    let mut worlds = worlds?;
    let mut batch_ms = vec![Vec::new(); worlds.len()];
    for _ in 0..batches {
        for (world, samples) in worlds.iter_mut().zip(&mut batch_ms) {
            samples.push(1e3 * run_steps(world, steps)? / steps as f64);
        }
    }
    let rows = sizes
        .iter()
        .zip(batch_ms)
        .map(|(&workgroup_size, batch_ms_per_step)| SweepRow {
            workgroup_size,
            ms_per_step: median(&batch_ms_per_step),
            batch_ms_per_step,
        })
        .collect();
    Ok(WorkgroupSweep {
        scene: scene.name.clone(),
        particles: worlds.first().map_or(0, World::particle_count),
        steps_per_batch: steps,
        rows,
    })
}
