// The curved faces' wall tables (src/boundary/solids/curved.rs): a sphere's is the plane's
// (boundary/wall_table.wgsl) with each term scaled by the ratio of its integral over the ball to
// its integral over the half space, its samples laid out as the plane's, one table after another
// in `solid_curved_table`, one per distinct sphere (equal spheres share theirs). A solid numbers
// its own in `curved_table` (0: none, the tangent plane's). Without a sphere (no CURVED_SOLIDS)
// every solid reads the plane's table and this binds nothing.
// in:  wall_table, solid_curved_table

#if CURVED_SOLIDS
@group(0) @binding(auto) var<storage, read> solid_curved_table: array<WallSample>;
#endif

// Solid s's table at distance d from its surface.
fn solid_wall_sample(s: Solid, d: f32) -> WallSample {
#if CURVED_SOLIDS
    if (s.curved_table != 0u) {
        let at = table_point(d);
        if (!at.inside) {
            return no_wall();
        }
        let first = (s.curved_table - 1u) * (WALL_TABLE_LAST + 1u);
        return table_interpolate(solid_curved_table[first + at.k], solid_curved_table[first + at.k + 1u], at);
    }
#endif
    return wall_sample(d);
}
