//! The GPU counting sort and prefix scan against CPU results, on ordinary and adversarial inputs.

mod common;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use tamshy::sim::neighbours::sort::{scan_on_gpu, sort_on_gpu};

/// Cells of at most this many particles keep their input order (shaders/sort_place.wgsl).
const MAX_STABLE_CELL: usize = 256;

/// Checks the GPU sort against the CPU truth: every cell's start, and each cell's particles in
/// input order (a stable sort), or for a cell over MAX_STABLE_CELL in some order.
fn check(keys: &[u32], key_count: u32) {
    let (order, cell_start) = sort_on_gpu(common::gpu(), keys, key_count);
    let n = keys.len();
    let mut counts = vec![0u32; key_count as usize + 1];
    for &k in keys {
        counts[k as usize] += 1;
    }
    let mut expected_start = 0u32;
    for (k, (&count, &start)) in counts.iter().zip(&cell_start).enumerate() {
        assert_eq!(start, expected_start, "n={n} key_count={key_count}: cell_start[{k}]");
        expected_start += count;
    }
    let mut stable: Vec<u32> = (0..n as u32).collect();
    stable.sort_by_key(|&i| keys[i as usize]);
    for (k, &count) in counts.iter().enumerate().filter(|(_, &c)| c > 0) {
        let cell = cell_start[k] as usize..cell_start[k] as usize + count as usize;
        let (gpu, cpu) = (&order[cell.clone()], &stable[cell]);
        if count as usize <= MAX_STABLE_CELL {
            assert_eq!(gpu, cpu, "n={n} key_count={key_count}: cell {k} is not in input order");
        } else {
            let mut gpu = gpu.to_vec();
            gpu.sort();
            let mut cpu = cpu.to_vec();
            cpu.sort();
            assert_eq!(gpu, cpu, "n={n} key_count={key_count}: cell {k} holds the wrong particles");
        }
    }
}

fn random_keys(n: usize, key_count: u32, seed: u64) -> Vec<u32> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n).map(|_| rng.random_range(0..key_count)).collect()
}

#[test]
fn random_keys_match_a_stable_cpu_sort() {
    for (n, key_count) in [(1000, 50), (4096, 4096), (10_007, 1 << 18), (65_536, 1 << 24)] {
        check(&random_keys(n, key_count, n as u64), key_count);
    }
}

#[test]
fn sorted_and_reversed_inputs() {
    let sorted: Vec<u32> = (0..20_000).map(|i| i / 3).collect();
    check(&sorted, 20_000);
    let reversed: Vec<u32> = sorted.iter().rev().copied().collect();
    check(&reversed, 20_000);
}

#[test]
fn all_particles_in_one_cell() {
    check(&vec![777; 50_000], 1 << 20);
    check(&vec![0; 3000], 1);
}

#[test]
fn crowded_cells_at_and_past_the_stable_bound() {
    // Cells of exactly MAX_STABLE_CELL particles are stable; one more and the cell may be in
    // arrival order, but its particles and every start are still right.
    let mut keys: Vec<u32> = (0..MAX_STABLE_CELL as u32 * 3).map(|i| i % 3).collect();
    keys.extend(std::iter::repeat_n(9, MAX_STABLE_CELL + 1));
    keys.extend(std::iter::repeat_n(4, MAX_STABLE_CELL - 1));
    check(&keys, 10);
}

#[test]
fn mostly_empty_cells() {
    // Two occupied cells out of 2^24, far apart: every other cell is empty.
    let keys: Vec<u32> = (0..9999).map(|i| if i % 2 == 0 { 5 } else { (1 << 24) - 1 }).collect();
    check(&keys, 1 << 24);
}

#[test]
fn tiny_and_ragged_sizes() {
    check(&[], 100);
    check(&[42], 100);
    for n in [2, 255, 256, 257, 511, 513, 1023] {
        check(&random_keys(n, 300, 7 + n as u64), 300);
    }
}

#[test]
fn more_than_a_million_particles() {
    check(&random_keys(1_100_003, 1 << 20, 99), 1 << 20);
}

#[test]
fn prefix_scan_is_exact_at_every_level() {
    for n in [0usize, 1, 511, 512, 513, 262_144, 262_145, (1 << 24) + 3] {
        let data: Vec<u32> = (0..n as u32).map(|i| i.wrapping_mul(2_654_435_761) >> 29).collect();
        let gpu = scan_on_gpu(common::gpu(), &data);
        let mut running = 0u32;
        for (i, (&value, &scanned)) in data.iter().zip(&gpu).enumerate() {
            assert_eq!(scanned, running, "n={n}: exclusive sum wrong at {i}");
            running = running.wrapping_add(value);
        }
    }
}
