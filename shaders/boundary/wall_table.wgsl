// The mirrored-lattice table of the plane-wall models (src/boundary/box_walls.rs `WallTable`): a
// wall plane at distance d from a particle, with the particle lattice continued beyond it, as 256
// samples over q = d/h in [0, 1] of [Phi, h Gamma, h^2 Lambda, Pi] and [Sigma, 0, 0, 0] (the
// virtual lattice's sums of V W, V |grad W|, beta V L, and the normal and lateral moments of the
// hydrostatic extrapolation). The box walls sample it per wall, the solids per solid at the
// distance from its surface. Shared by both, uploaded once.
// in:  params, wall_table

struct WallSample {
    terms: vec4<f32>,
    hydrostatic: vec4<f32>,
}

@group(0) @binding(auto) var<storage, read> wall_table: array<WallSample>;

const WALL_TABLE_LAST: u32 = 255u;

// Where distance d falls in a table: the sample below it and the fraction to the next, and
// whether it is inside the support at all (q < 1; from h on every term is zero).
struct TablePoint {
    inside: bool,
    k: u32,
    f: f32,
}

fn table_point(d: f32) -> TablePoint {
    let q = d * params.inv_h;
    let t = max(q, 0.0) * f32(WALL_TABLE_LAST);
    let k = min(u32(t), WALL_TABLE_LAST - 1u);
    return TablePoint(q < 1.0, k, t - f32(k));
}

fn no_wall() -> WallSample {
    return WallSample(vec4<f32>(0.0), vec4<f32>(0.0));
}

fn table_interpolate(a: WallSample, b: WallSample, at: TablePoint) -> WallSample {
    return WallSample(mix(a.terms, b.terms, at.f), mix(a.hydrostatic, b.hydrostatic, at.f));
}

// The table at distance d from a wall (zero from h on; a point past the wall reads d = 0).
fn wall_sample(d: f32) -> WallSample {
    let at = table_point(d);
    if (!at.inside) {
        return no_wall();
    }
    return table_interpolate(wall_table[at.k], wall_table[at.k + 1u], at);
}
