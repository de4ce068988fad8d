// The counting sort's configuration (src/sim/neighbours/sort.rs `SortConfig`), shared by its
// passes (sort_count.wgsl, sort_place.wgsl): the number of keys and the key range. Composed
// after core/common.

struct SortConfig {
    n: u32,
    key_count: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(auto) var<uniform> sort_config: SortConfig;

// The keys sorted: sort_config.n, or with open flow the live particles (the slots past them
// hold none).
fn sort_items() -> u32 {
#if OPEN_FLOW
    return live_count();
#else
    return sort_config.n;
#endif
}
