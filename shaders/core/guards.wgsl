// Fault recording, shared by the passes that write the step state: the first non-finite quantity
// of a run, with its particle and step. Once a fault is recorded the time step is 0 and every
// later step leaves the state as it was (timestep.wgsl, integrate.wgsl).
// in/out: state.fault, state.fault_step (common.wgsl declares `state`)

fn record_fault(index: u32, code: u32, step: u32) {
    atomicMin(&state.fault, (index << 4u) | code);
    atomicMin(&state.fault_step, step);
}

fn has_fault() -> bool {
    return atomicLoad(&state.fault) != NO_FAULT;
}
