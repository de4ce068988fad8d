// The box walls' position and velocity correction after integration (src/boundary/box_walls.rs):
// a particle past a wall is put back on it, its normal velocity reversed and scaled by the
// restitution if it still points outward, its tangential velocity reduced by the friction. A
// periodic axis has no walls. The integration hook (boundary_correct); returns whether the
// particle had to be put back.
// in:  params, box_walls (restitution, friction; src/boundary/box_walls.rs `BoxWallParams`)

struct BoxWallParams {
    restitution: f32,
    friction: f32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(auto) var<uniform> box_walls: BoxWallParams;

fn box_walls_correct(moved: vec3<f32>, span: f32, x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    var corrected = false;
    for (var k = 0; k < 3; k++) {
        if (params.inv_period[k] > 0.0) {
            continue;
        }
        var outward = 0.0;
        if ((*x)[k] < params.domain_min[k]) {
            (*x)[k] = params.domain_min[k];
            outward = -1.0;
        } else if ((*x)[k] > params.domain_max[k]) {
            (*x)[k] = params.domain_max[k];
            outward = 1.0;
        }
        if (outward != 0.0) {
            corrected = true;
            let normal_speed = (*v)[k];
            *v *= 1.0 - box_walls.friction;
            (*v)[k] = normal_speed;
            if (normal_speed * outward > 0.0) {
                (*v)[k] = -box_walls.restitution * normal_speed;
            }
        }
    }
    return corrected;
}
