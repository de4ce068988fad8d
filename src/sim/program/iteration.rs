//! Iteration loops decided on the GPU, for the solvers that iterate to a tolerance (the
//! pressure solves of DFSPH or PBF). An entry with `Repeat::Until(convergence)` is recorded as
//!
//! ```text
//! begin_loop; { body stages (indirect); end_iteration } × max_iterations
//! ```
//!
//! `begin_loop` writes the body's full workgroup counts into `{name}_dispatch`; each body stage
//! is dispatched indirectly from its slot there; the body's last stage reports each workgroup's
//! error sum (shaders/core/iteration_error.wgsl); `end_iteration` totals it in a fixed order,
//! divides by `error_items` and, once at least `min_iterations` have run and the mean is at most
//! `tolerance` (or `max_iterations` have run), writes zero counts, so the remaining iterations do
//! nothing. The host never waits on the loop: `{name}_state` holds the iterations run, whether
//! the tolerance was met and the last mean error, for statistics to read when they are read.
//!
//! The loop's buffers: `{name}_control` (the uniform above, written when the program is built),
//! `{name}_state`, `{name}_dispatch` (indirect arguments) and `{name}_error` (the partial sums).
//!
//! With open flow (`StepProgram::open_flow`), `begin_loop` sizes the body's particle stages to
//! the live particles and `end_iteration` takes the mean over them (shaders/core/iteration.wgsl,
//! OPEN_FLOW).

use super::{Dispatch, Stage};
use crate::gpu::shader::{compose, Flags};
use crate::gpu::Workgroups;
use crate::sim::buffers::{BufferSpec, Extent};
use bytemuck::{Pod, Zeroable};

/// Most stages a loop body may have (`MAX_LOOP_DISPATCHES` in shaders/core/iteration.wgsl).
pub const MAX_LOOP_DISPATCHES: usize = 8;

/// What ends an iteration loop.
#[derive(Clone, Debug, PartialEq)]
pub struct Convergence {
    /// The prefix of the loop's buffers.
    pub name: String,
    pub max_iterations: u32,
    pub min_iterations: u32,
    /// The loop stops once the mean error is at most this.
    pub tolerance: f32,
    /// The mean error is the body's reported sum divided by this many items.
    pub error_items: u32,
}

/// Host mirror of `LoopControl` in shaders/core/iteration.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LoopControl {
    pub max_iterations: u32,
    pub min_iterations: u32,
    pub tolerance: f32,
    pub error_items: u32,
    pub partial_count: u32,
    pub dispatch_count: u32,
    pub _pad: [u32; 2],
    pub sizes: [[u32; 4]; MAX_LOOP_DISPATCHES],
}

/// Host mirror of `LoopState` in shaders/core/iteration.wgsl: the loop of the last step.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LoopState {
    /// Iterations the body ran.
    pub iterations: u32,
    /// 1 once the loop stopped (converged or at its maximum).
    pub done: u32,
    /// 1 if it stopped because the tolerance was met.
    pub converged: u32,
    /// The mean error after the last iteration that ran.
    pub error: f32,
    /// Iterations over every step since the program was built.
    pub total_iterations: u32,
    /// The largest final error of any step since the statistics last reset it.
    pub max_error: f32,
}

impl Convergence {
    pub fn control_buffer(&self) -> String {
        format!("{}_control", self.name)
    }

    pub fn state_buffer(&self) -> String {
        format!("{}_state", self.name)
    }

    pub fn dispatch_buffer(&self) -> String {
        format!("{}_dispatch", self.name)
    }

    pub fn error_buffer(&self) -> String {
        format!("{}_error", self.name)
    }

    /// Entries of `{name}_error`: one per workgroup of a particle pass over `error_items`.
    pub fn partial_capacity(&self, workgroup_size: u32) -> u32 {
        let size = Workgroups::for_items(self.error_items, workgroup_size);
        size.x * size.y
    }

    /// The loop's four buffers.
    pub fn buffers(&self, workgroup_size: u32) -> Vec<BufferSpec> {
        let mut dispatch = BufferSpec::array(self.dispatch_buffer(), 4, 3 * MAX_LOOP_DISPATCHES as u64, Extent::Fixed);
        dispatch.indirect = true;
        vec![
            BufferSpec::uniform(self.control_buffer(), &LoopControl::default()),
            BufferSpec::storage_value(self.state_buffer(), &LoopState::default()),
            dispatch,
            BufferSpec::array(self.error_buffer(), 4, self.partial_capacity(workgroup_size) as u64, Extent::Workgroups),
        ]
    }

    /// The control block for a body whose dispatches have these sizes, each with its workgroup
    /// size where it is a pass over the particles (0 otherwise); the last one reports the error.
    pub fn control(&self, body: &[(Workgroups, u32)]) -> LoopControl {
        let mut sizes = [[0; 4]; MAX_LOOP_DISPATCHES];
        for (slot, (size, per_particle)) in sizes.iter_mut().zip(body) {
            *slot = [size.x, size.y, 1, *per_particle];
        }
        let reporting = body.last().map_or(0, |(size, _)| size.x * size.y);
        LoopControl {
            max_iterations: self.max_iterations,
            min_iterations: self.min_iterations,
            tolerance: self.tolerance,
            error_items: self.error_items,
            partial_count: reporting,
            dispatch_count: body.len() as u32,
            _pad: [0; 2],
            sizes,
        }
    }

    /// Whether a body of these dispatch sizes fits the loop: at most `MAX_LOOP_DISPATCHES` stages,
    /// and a last (error-reporting) stage in workgroups of the particle passes' size (the
    /// reduction in iteration_error.wgsl is that wide) whose workgroups `{name}_error` can hold.
    pub fn check_body(&self, body: &[(Workgroups, u32)], workgroup_size: u32) -> Result<(), String> {
        if body.len() > MAX_LOOP_DISPATCHES {
            return Err(format!(
                "{}: a loop body has at most {MAX_LOOP_DISPATCHES} stages, not {}",
                self.name,
                body.len()
            ));
        }
        let Some(&(size, reporting)) = body.last() else {
            return Err(format!("{}: a loop needs a body", self.name));
        };
        if reporting != workgroup_size {
            return Err(format!(
                "{}: the body's last stage reports the error with workgroups of {reporting}, not the \
                 particle passes' {workgroup_size} (declare @workgroup_size(WORKGROUP_SIZE))",
                self.name
            ));
        }
        let capacity = self.partial_capacity(workgroup_size);
        if size.x * size.y > capacity {
            return Err(format!(
                "{}: the body's last stage has {} workgroups, more than {} holds ({capacity}): error_items is too small",
                self.name,
                size.x * size.y,
                self.error_buffer()
            ));
        }
        Ok(())
    }

    /// `begin_loop` and `end_iteration`, bound to this loop's buffers. In a program with open
    /// flow (`StepProgram::open_flow`) they size the body's particle stages to the live
    /// particles and take the mean over them, reading the population.
    pub fn control_stages(&self, open_flow: bool) -> Vec<Stage> {
        // The population is declared by core/common.
        let mut flags = Flags::new();
        let modules: &[&str] = if open_flow { &["core/common", "core/iteration"] } else { &["core/iteration"] };
        crate::sim::flow::closed(&mut flags).set("OPEN_FLOW", open_flow);
        let source = compose(modules, &flags).expect("core/iteration composes on its own");
        let bind = |stage: Stage| {
            stage
                .alias("loop_control", self.control_buffer())
                .alias("loop_state", self.state_buffer())
                .alias("loop_dispatch", self.dispatch_buffer())
                .alias("loop_error", self.error_buffer())
        };
        vec![
            bind(Stage::new(format!("{}: begin", self.name), source.clone(), "begin_loop", Dispatch::Workgroups(1))),
            bind(Stage::new(format!("{}: check", self.name), source, "end_iteration", Dispatch::Workgroups(1))),
        ]
    }

    /// A body stage, reporting into this loop's error partials.
    pub fn alias_body(&self, stage: Stage) -> Stage {
        stage.alias("loop_error", self.error_buffer())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_loop_structs_match_the_wgsl() {
        let control = host_layout!(LoopControl {
            max_iterations,
            min_iterations,
            tolerance,
            error_items,
            partial_count,
            dispatch_count,
            sizes
        });
        assert_layout(&["core/iteration"], "LoopControl", control);
        assert_layout(
            &["core/iteration"],
            "LoopState",
            host_layout!(LoopState { iterations, done, converged, error, total_iterations, max_error }),
        );
    }

    #[test]
    fn the_control_block_holds_the_body_sizes() {
        let loop_ = Convergence {
            name: "test".into(),
            max_iterations: 9,
            min_iterations: 2,
            tolerance: 0.5,
            error_items: 1000,
        };
        let control = loop_.control(&[(Workgroups { x: 4, y: 1 }, 256), (Workgroups { x: 3, y: 2 }, 0)]);
        assert_eq!(control.sizes[..3], [[4, 1, 1, 256], [3, 2, 1, 0], [0; 4]]);
        assert_eq!((control.dispatch_count, control.partial_count), (2, 6));
        assert_eq!(loop_.partial_capacity(256), 4);
        let names: Vec<String> = loop_.buffers(256).into_iter().map(|b| b.name).collect();
        assert_eq!(names, ["test_control", "test_state", "test_dispatch", "test_error"]);
    }
}
