//! Screenshot regression tests: fixed scenes at fixed simulated times, rendered offscreen at small
//! sizes and compared with golden PNGs in tests/golden/<name>.png. A pixel differs when any
//! channel differs by more than 8/255; a shot fails when more than 0.5 % of its pixels differ. On
//! failure the test writes target/screenshot-failures/<name>.actual.png and <name>.diff.png
//! (differing pixels in red over a dimmed copy of the frame).
//!
//! The goldens were rendered on the adapter named in tests/golden/ADAPTER.txt. Other adapters
//! (another driver, a real GPU) step and rasterise with slightly different floating point, so
//! there the same shots are held to a looser bound (5 % of pixels) and the test says so.
//!
//! After an intended change to the renderer or the simulation, regenerate the goldens with
//!
//! ```sh
//! TAMSHY_UPDATE_GOLDENS=1 cargo test --release --test screenshots
//! ```
//!
//! and look at every changed PNG before committing it.
//!
//! Also here: rendering is deterministic, a frame is not blank, the WGSL colour maps equal their
//! CPU mirror, and the readback of a frame whose rows need padding (100 px) is exact.

mod common;

use common::{gpu, load_scene};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use tamshy::gpu::binding::{BufferKind, BufferShape, DataLayout, NamedBuffer};
use tamshy::gpu::compute::storage_buffer;
use tamshy::gpu::readback::read_pod;
use tamshy::gpu::shader::{compose_texts, embedded, Flags, ModuleText};
use tamshy::gpu::ComputeKernel;
use tamshy::render::colour::{cool_warm, viridis};
use tamshy::render::{
    camera_for, read_png, render_frame, write_png, CameraOrbit, ColourMode, FluidView, OffscreenTarget, OrbitCamera,
    SceneRenderer,
};
use tamshy::scene::Scene;
use tamshy::sim::World;

const SIZE: (u32, u32) = (256, 144);
/// A channel difference above this (of 255) makes a pixel count as different.
const CHANNEL_TOLERANCE: u8 = 8;
/// Largest fraction of differing pixels on the goldens' own adapter, and on any other.
const SAME_ADAPTER_FRACTION: f64 = 0.005;
const OTHER_ADAPTER_FRACTION: f64 = 0.05;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn golden_dir() -> PathBuf {
    root().join("tests/golden")
}

fn updating() -> bool {
    std::env::var_os("TAMSHY_UPDATE_GOLDENS").is_some_and(|v| !v.is_empty() && v != "0")
}

/// A scene respaced to about `particles` particles, so the shots stay fast on lavapipe.
fn scene(name: &str, particles: usize) -> Scene {
    load_scene(&format!("{name}.toml")).with_particle_count(particles).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders `scene` at simulated time `time` as sprites.
fn shot(scene: &Scene, time: f64, camera: OrbitCamera, mode: ColourMode, size: (u32, u32)) -> Vec<u8> {
    shot_in(FluidView::Sprites, scene, time, camera, mode, size)
}

/// Renders `scene` at simulated time `time` in `view`.
fn shot_in(
    view: FluidView,
    scene: &Scene,
    time: f64,
    camera: OrbitCamera,
    mode: ColourMode,
    size: (u32, u32),
) -> Vec<u8> {
    shot_of_world(view, scene, time, camera, mode, size).1
}

/// As `shot_in`, with the World it drew, for checks of the frame against the particles.
fn shot_of_world(
    view: FluidView,
    scene: &Scene,
    time: f64,
    camera: OrbitCamera,
    mode: ColourMode,
    size: (u32, u32),
) -> (World, Vec<u8>) {
    let mut world = World::new(gpu(), scene).unwrap_or_else(|e| panic!("{e}"));
    if time > 0.0 {
        world.advance_to(time);
    }
    let frame = shot_of(&world, view, camera, mode, size);
    (world, frame)
}

/// Renders `world` as it is in `view`.
fn shot_of(world: &World, view: FluidView, camera: OrbitCamera, mode: ColourMode, size: (u32, u32)) -> Vec<u8> {
    let ctx = gpu();
    let mut renderer = SceneRenderer::with_view(&ctx.device, OffscreenTarget::FORMAT, world, view);
    let target = OffscreenTarget::new(&ctx.device, size.0, size.1);
    render_frame(&ctx.device, &ctx.queue, world, &mut renderer, &target, &camera, mode)
}

/// The dam break respaced to 1 000 particles at t = 0.3 s, its surge: simulated once for all the
/// shots of it (each draws it with a renderer of its own; nothing steps it after).
fn surge() -> &'static (Scene, World) {
    static SURGE: OnceLock<(Scene, World)> = OnceLock::new();
    SURGE.get_or_init(|| {
        let scene = scene("dam_break", 1000);
        let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
        world.advance_to(0.3);
        (scene, world)
    })
}

/// The surge in `view`, from the default camera.
fn surge_shot(view: FluidView, mode: ColourMode, size: (u32, u32)) -> Vec<u8> {
    let (scene, world) = surge();
    shot_of(world, view, default_camera(scene), mode, size)
}

fn default_camera(scene: &Scene) -> OrbitCamera {
    camera_for(scene, None, None)
}

/// Pixels whose largest channel difference exceeds the tolerance, and the diff image.
fn compare(actual: &[u8], expected: &[u8]) -> (usize, Vec<u8>) {
    let mut differing = 0;
    let mut diff = Vec::with_capacity(actual.len());
    for (a, e) in actual.chunks_exact(4).zip(expected.chunks_exact(4)) {
        let worst = a.iter().zip(e).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
        if worst > CHANNEL_TOLERANCE {
            differing += 1;
            diff.extend_from_slice(&[255, 0, 0, 255]);
        } else {
            let grey = ((a[0] as u32 + a[1] as u32 + a[2] as u32) / 9) as u8;
            diff.extend_from_slice(&[grey, grey, grey, 255]);
        }
    }
    (differing, diff)
}

fn golden_adapter() -> Option<String> {
    std::fs::read_to_string(golden_dir().join("ADAPTER.txt")).ok().map(|s| s.trim().to_string())
}

fn check_golden(name: &str, rgba: &[u8]) {
    let (width, height) = SIZE;
    let golden = golden_dir().join(format!("{name}.png"));
    if updating() {
        std::fs::create_dir_all(golden_dir()).unwrap();
        write_png(&golden, width, height, rgba).unwrap();
        std::fs::write(golden_dir().join("ADAPTER.txt"), format!("{}\n", gpu().describe())).unwrap();
        eprintln!("updated {}", golden.display());
        return;
    }
    let (w, h, expected) = read_png(&golden).unwrap_or_else(|e| {
        panic!("{e:#}\nno usable golden for `{name}`: create it with TAMSHY_UPDATE_GOLDENS=1 cargo test --release --test screenshots")
    });
    assert_eq!((w, h), SIZE, "golden {} has the wrong size", golden.display());
    let (differing, diff) = compare(rgba, &expected);
    let same_adapter = golden_adapter().as_deref() == Some(gpu().describe().as_str());
    let allowed = if same_adapter { SAME_ADAPTER_FRACTION } else { OTHER_ADAPTER_FRACTION };
    let fraction = differing as f64 / (width * height) as f64;
    if !same_adapter {
        eprintln!("{name}: goldens come from another adapter, allowing {:.0} % differing pixels", 100.0 * allowed);
    }
    if fraction > allowed {
        let failures = root().join("target/screenshot-failures");
        std::fs::create_dir_all(&failures).unwrap();
        let actual_path = failures.join(format!("{name}.actual.png"));
        let diff_path = failures.join(format!("{name}.diff.png"));
        write_png(&actual_path, width, height, rgba).unwrap();
        write_png(&diff_path, width, height, &diff).unwrap();
        panic!(
            "{name}: {differing} of {} pixels ({:.2} %) differ from {} by more than {CHANNEL_TOLERANCE}/255 \
             (allowed {:.1} %); wrote {} and {}. If the change is intended, regenerate the goldens with \
             TAMSHY_UPDATE_GOLDENS=1 cargo test --release --test screenshots",
            width * height,
            100.0 * fraction,
            golden.display(),
            100.0 * allowed,
            actual_path.display(),
            diff_path.display()
        );
    }
}

#[test]
fn dam_break_at_rest_coloured_by_speed() {
    let scene = scene("dam_break", 1000);
    check_golden("dam_break_t0_speed", &shot(&scene, 0.0, default_camera(&scene), ColourMode::Speed, SIZE));
}

#[test]
fn dam_break_surge_coloured_by_speed() {
    check_golden("dam_break_t0.3_speed", &surge_shot(FluidView::Sprites, ColourMode::Speed, SIZE));
}

#[test]
fn hydrostatic_tank_coloured_by_pressure() {
    let scene = scene("hydrostatic", 1000);
    check_golden("hydrostatic_t0.2_pressure", &shot(&scene, 0.2, default_camera(&scene), ColourMode::Pressure, SIZE));
}

#[test]
fn drop_impact_coloured_by_density_error() {
    let scene = scene("drop", 1500);
    let orbit = CameraOrbit { yaw_degrees: 35.0, pitch_degrees: 28.0, distance: 1.45 };
    let camera = camera_for(&scene, Some(orbit), Some(glam::Vec3::new(0.3, 0.2, 0.3)));
    check_golden("drop_t0.21_density_error", &shot(&scene, 0.21, camera, ColourMode::DensityError, SIZE));
}

#[test]
fn dam_break_surge_as_a_liquid_surface() {
    check_golden("dam_break_t0.3_surface", &surge_shot(FluidView::Surface, ColourMode::Water, SIZE));
}

#[test]
fn dam_break_surge_coloured_by_vorticity() {
    check_golden("dam_break_t0.3_vorticity", &surge_shot(FluidView::Sprites, ColourMode::Vorticity, SIZE));
}

#[test]
fn dam_break_surge_as_points() {
    check_golden("dam_break_t0.3_points", &surge_shot(FluidView::Points, ColourMode::Speed, SIZE));
}

#[test]
fn the_vorticity_mode_colours_each_particle_by_its_measured_vorticity() {
    let ctx = gpu();
    let (scene, world) = surge();
    let camera = default_camera(scene);
    let size = (640, 360);
    let frame = shot_of(world, FluidView::Points, camera, ColourMode::Vorticity, size);
    let vorticity = tamshy::sim::Vorticity::new(&ctx.device, world).unwrap().measure(&ctx.device, &ctx.queue);
    let particles = world.read_particles();
    // How many particles' pixels (a nearer one may cover a pixel) show `mode`'s colour of `value`.
    let shown = |mode: ColourMode, value: &dyn Fn(usize) -> f32| {
        let range = mode.range(scene);
        (0..particles.position.len())
            .filter(|&i| {
                let p = particles.position[i];
                let expected = mode.colour_at(range.fraction(value(i))).map(|c| (c * 255.0).round() as u8);
                let pixel = pixel_at(&frame, size, &camera, glam::Vec3::new(p[0], p[1], p[2]));
                (0..3).all(|c| pixel[c].abs_diff(expected[c]) <= 2)
            })
            .count()
    };
    let by_vorticity = shown(ColourMode::Vorticity, &|i| vorticity[i][3]);
    let speed = |i: usize| glam::Vec3::from_slice(&particles.velocity[i][..3]).length();
    let by_speed = shown(ColourMode::Speed, &speed);
    eprintln!("vorticity colours: {by_vorticity}, speed colours: {by_speed}");
    let spread = vorticity.iter().filter(|w| w[3] > 0.5 * ColourMode::Vorticity.range(scene).max).count();
    assert!(spread > 10, "only {spread} particles in the upper half of the vorticity range: nothing swirls");
    assert!(by_vorticity > 800, "{by_vorticity} of 1000 particles show their vorticity's colour");
    assert!(by_speed < by_vorticity / 4, "{by_speed} show their speed's colour, {by_vorticity} their vorticity's");
}

/// The pixel at `point` (simulation coordinates) of a `size` frame seen by `camera`.
fn pixel_at(rgba: &[u8], size: (u32, u32), camera: &OrbitCamera, point: glam::Vec3) -> [u8; 3] {
    let at = camera.project(point, glam::Vec2::new(size.0 as f32, size.1 as f32)).unwrap();
    let i = 4 * (at.y as u32 * size.0 + at.x as u32) as usize;
    [rgba[i], rgba[i + 1], rgba[i + 2]]
}

#[test]
fn the_surface_shows_water_over_the_background_at_full_and_half_resolution() {
    // 256 × 144 draws the surface's images at the frame's resolution, 960 × 540 at half of it.
    let scene = scene("dam_break", 1000);
    let camera = default_camera(&scene);
    for size in [SIZE, (960, 540)] {
        let surface = shot_in(FluidView::Surface, &scene, 0.0, camera, ColourMode::Water, size);
        let sprites = shot_in(FluidView::Sprites, &scene, 0.0, camera, ColourMode::Water, size);
        let [r, g, b] = pixel_at(&surface, size, &camera, glam::Vec3::new(0.15, 0.3, 0.15));
        assert!(b > 80 && b > r + 30 && b > g, "{size:?}: no water at the column's centre: {:?}", [r, g, b]);
        let background = tamshy::render::BACKGROUND_SRGB.map(|c| (c * 255.0).round() as i32);
        let corner = [surface[0], surface[1], surface[2]].map(|c| c as i32);
        assert!(corner.iter().zip(background).all(|(a, e)| (a - e).abs() <= 1), "{size:?}: corner {corner:?}");
        let (differing, _) = compare(&surface, &sprites);
        let share = differing as f64 / (size.0 * size.1) as f64;
        assert!(
            share > 0.02,
            "{size:?}: the surface differs from the sprites in only {:.2} % of pixels",
            100.0 * share
        );
        // Beyond the column's silhouette the two views agree: the box and the background.
        let outside = pixel_at(&surface, size, &camera, glam::Vec3::new(1.2, 0.55, 0.15));
        assert_eq!(outside, pixel_at(&sprites, size, &camera, glam::Vec3::new(1.2, 0.55, 0.15)), "{size:?}");
    }
}

#[test]
fn the_surface_is_deterministic_survives_resizes_and_draws_nothing_without_particles() {
    let ctx = gpu();
    let scene = scene("dam_break", 1000);
    let camera = default_camera(&scene);
    let world = World::new(ctx, &scene).unwrap();
    let format = OffscreenTarget::FORMAT;
    let (small, large) =
        (OffscreenTarget::new(&ctx.device, SIZE.0, SIZE.1), OffscreenTarget::new(&ctx.device, 960, 540));
    let mut renderer = SceneRenderer::with_view(&ctx.device, format, &world, FluidView::Surface);
    let first = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &small, &camera, ColourMode::Water);
    // Larger, then back: images regrown and then reused at the smaller size leave nothing behind.
    render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &large, &camera, ColourMode::Water);
    let again = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &small, &camera, ColourMode::Water);
    let mut fresh = SceneRenderer::with_view(&ctx.device, format, &world, FluidView::Surface);
    let other = render_frame(&ctx.device, &ctx.queue, &world, &mut fresh, &small, &camera, ColourMode::Water);
    assert!(first == again && first == other, "the same state drew differently");
    // Switching the view of a built renderer gives what a renderer built for that view draws.
    let mut switched = SceneRenderer::new(&ctx.device, format, &world);
    switched.set_view(&ctx.device, &world, FluidView::Surface);
    let via_switch = render_frame(&ctx.device, &ctx.queue, &world, &mut switched, &small, &camera, ColourMode::Water);
    assert!(via_switch == first, "set_view(Surface) draws otherwise than a surface renderer");

    let empty = tamshy::scene::InitialParticles { positions: Vec::new(), velocities: Vec::new() };
    let none = World::with_particles(ctx, &scene, &empty).unwrap();
    let mut surface = SceneRenderer::with_view(&ctx.device, format, &none, FluidView::Surface);
    let mut sprites = SceneRenderer::new(&ctx.device, format, &none);
    let drawn = render_frame(&ctx.device, &ctx.queue, &none, &mut surface, &small, &camera, ColourMode::Water);
    let box_only = render_frame(&ctx.device, &ctx.queue, &none, &mut sprites, &small, &camera, ColourMode::Water);
    assert!(drawn == box_only, "with no particles the surface view must draw the box alone");
}

#[test]
fn the_surface_draws_spray_as_drops_over_it() {
    let scene = scene("dam_break_pbf", 2000);
    let camera = default_camera(&scene);
    let size = (480, 270);
    let (world, frame) = shot_of_world(FluidView::Surface, &scene, 0.5, camera, ColourMode::Water, size);
    let particles = world.read_particles();
    // Foam white where a spray particle's centre is, the water's blue elsewhere in the fluid.
    let whitish = |[r, g, b]: [u8; 3]| r > 150 && g > 150 && b > 150 && b.abs_diff(r) < 60;
    let (mut spray, mut spray_white, mut water, mut water_white) = (0, 0, 0, 0);
    for i in 0..particles.position.len() {
        let p = particles.position[i];
        let speed = glam::Vec3::from_slice(&particles.velocity[i][..3]).length();
        let pixel = pixel_at(&frame, size, &camera, glam::Vec3::new(p[0], p[1], p[2]));
        if tamshy::render::views::surface::is_spray(&scene, particles.density[i], speed) {
            spray += 1;
            spray_white += whitish(pixel) as usize;
        } else {
            water += 1;
            water_white += whitish(pixel) as usize;
        }
    }
    eprintln!("spray: {spray_white} of {spray} white; the rest: {water_white} of {water} white");
    assert!(spray >= 20, "only {spray} spray particles at 0.5 s");
    assert!(spray_white * 2 > spray, "{spray_white} of {spray} spray particles are drawn white");
    // A few lie behind a drop or under the surface's highlight.
    assert!(water_white * 10 < water, "{water_white} of {water} other particles are drawn white");
}

/// Whether any pixel of the `region` (x, y, width, height) of a `width`-wide frame is within 3 of
/// `colour` in every channel.
fn has_colour(rgba: &[u8], width: u32, region: (u32, u32, u32, u32), colour: [u8; 3]) -> bool {
    let (x0, y0, w, h) = region;
    (y0..y0 + h).flat_map(|y| (x0..x0 + w).map(move |x| (x, y))).any(|(x, y)| {
        let i = 4 * (y * width + x) as usize;
        (0..3).all(|c| rgba[i + c].abs_diff(colour[c]) <= 3)
    })
}

#[test]
fn the_points_view_draws_one_coloured_pixel_per_particle() {
    let scene = scene("dam_break", 1000);
    let camera = default_camera(&scene);
    let size = (640, 360);
    let points = shot_in(FluidView::Points, &scene, 0.0, camera, ColourMode::Speed, size);
    let sprites = shot_in(FluidView::Sprites, &scene, 0.0, camera, ColourMode::Speed, size);
    // At rest every particle is viridis' first colour, unshaded: the points show it exactly.
    let slow = viridis(0.0).map(|v| (v * 255.0).round() as u8);
    let count = |rgba: &[u8]| rgba.chunks_exact(4).filter(|p| (0..3).all(|c| p[c].abs_diff(slow[c]) <= 1)).count();
    let (lit, particles) = (count(&points), 1000);
    // A point may hide another behind it, and the legend's bar holds a few such pixels too.
    assert!(lit > particles / 3 && lit < 3 * particles, "{lit} pixels of the points' colour");
    assert!(count(&sprites) < lit, "the shaded sprites show the flat colour less often than the points");
    assert!(points == shot_in(FluidView::Points, &scene, 0.0, camera, ColourMode::Speed, size), "not deterministic");
}

#[test]
fn a_coloured_frame_has_its_legend_and_a_caption_is_drawn_where_set() {
    let ctx = gpu();
    let scene = scene("dam_break", 1000);
    let world = World::new(ctx, &scene).unwrap();
    let camera = default_camera(&scene);
    let (width, height) = (640, 360);
    let target = OffscreenTarget::new(&ctx.device, width, height);
    let mut renderer = SceneRenderer::new(&ctx.device, OffscreenTarget::FORMAT, &world);
    let speed = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &target, &camera, ColourMode::Speed);
    let water = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &target, &camera, ColourMode::Water);
    // The legend's bar, top right, runs from viridis' first sample to its last.
    let corner = (width - 260, 0, 260, 90);
    let ends = [viridis(0.0), viridis(1.0)].map(|c| c.map(|v| (v * 255.0).round() as u8));
    for end in ends {
        assert!(has_colour(&speed, width, corner, end), "no {end:?} in the speed legend");
        assert!(!has_colour(&water, width, corner, end), "a legend in the water mode");
    }
    // The caption, bottom left: light text on its panel, and nothing there without one.
    let bottom_left = (0, height - 50, 300, 50);
    let ink = tamshy::render::overlays::text::INK;
    assert!(!has_colour(&water, width, bottom_left, ink), "text without a caption");
    renderer.set_caption(Some("t = 1.000 s  ·  1000 particles".into()));
    let captioned = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &target, &camera, ColourMode::Water);
    assert!(has_colour(&captioned, width, bottom_left, ink), "no caption text");
    // The surface view colours nothing, so it shows no legend either.
    renderer.set_view(&ctx.device, &world, FluidView::Surface);
    let surface = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &target, &camera, ColourMode::Speed);
    assert!(!has_colour(&surface, width, corner, ends[1]), "a legend over the surface view");
}

#[test]
fn rendering_the_same_state_twice_gives_identical_bytes() {
    let ctx = gpu();
    let scene = scene("dam_break", 1000);
    let world = World::new(ctx, &scene).unwrap();
    let camera = default_camera(&scene);
    let target = OffscreenTarget::new(&ctx.device, SIZE.0, SIZE.1);
    let mut renderer = SceneRenderer::new(&ctx.device, OffscreenTarget::FORMAT, &world);
    let first = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &target, &camera, ColourMode::Water);
    // A different mode in between must leave nothing behind.
    render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &target, &camera, ColourMode::Pressure);
    let mut other = SceneRenderer::new(&ctx.device, OffscreenTarget::FORMAT, &world);
    let second = render_frame(&ctx.device, &ctx.queue, &world, &mut other, &target, &camera, ColourMode::Water);
    assert!(first == second, "two renders of one state differ");
}

#[test]
fn a_frame_shows_the_fluid_the_box_and_the_background() {
    let scene = scene("dam_break", 1000);
    let camera = default_camera(&scene);
    let (width, height) = SIZE;
    let rgba = shot(&scene, 0.0, camera, ColourMode::Water, SIZE);
    let pixel = |x: u32, y: u32| -> [u8; 3] {
        let i = 4 * (y * width + x) as usize;
        [rgba[i], rgba[i + 1], rgba[i + 2]]
    };
    let mut colours: Vec<[u8; 3]> = rgba.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 50, "only {} distinct colours: a blank or flat frame", colours.len());
    // The water column's centre lies inside its silhouette: that pixel is water, blue above all.
    let centre =
        camera.project(glam::Vec3::new(0.15, 0.3, 0.15), glam::Vec2::new(width as f32, height as f32)).unwrap();
    let [r, g, b] = pixel(centre.x as u32, centre.y as u32);
    assert!(b > 80 && b > r + 30 && b > g, "no water at the column's centre {centre}: {:?}", [r, g, b]);
    // A corner of the frame sees nothing but the background.
    let background = tamshy::render::BACKGROUND_SRGB.map(|c| (c * 255.0).round() as i32);
    let corner = pixel(0, 0).map(|c| c as i32);
    assert!(corner.iter().zip(background).all(|(a, e)| (a - e).abs() <= 1), "corner {corner:?} vs {background:?}");
    // The box's far top edge is drawn: light pixels in the top half, away from the fluid.
    let light = (0..height / 2).flat_map(|y| (0..width).map(move |x| (x, y))).filter(|&(x, y)| {
        let [r, g, b] = pixel(x, y);
        r > 100 && g > 100 && b > 100
    });
    assert!(light.count() > 50, "no box lines in the upper half of the frame");
}

#[test]
fn frames_whose_rows_need_padding_read_back_exactly() {
    // 100 px = 400 bytes per row, padded to 512 in the copy: the readback must drop the padding.
    let scene = scene("hydrostatic", 400);
    let camera = default_camera(&scene);
    let narrow = shot(&scene, 0.0, camera, ColourMode::Water, (100, 60));
    assert_eq!(narrow.len(), 100 * 60 * 4);
    // Every row starts on the background (the box is framed with a margin) and alpha is opaque.
    let background = tamshy::render::BACKGROUND_SRGB.map(|c| (c * 255.0).round() as i32);
    for row in narrow.chunks_exact(400) {
        let first = [row[0], row[1], row[2]].map(|c| c as i32);
        assert!(first.iter().zip(background).all(|(a, e)| (a - e).abs() <= 1), "row starts with {first:?}");
        assert!(row.chunks_exact(4).all(|p| p[3] == 255));
    }
    // Same frame through a PNG: the round trip is lossless.
    let path = std::env::temp_dir().join(format!("tamshy-narrow-{}.png", std::process::id()));
    write_png(&path, 100, 60, &narrow).unwrap();
    assert_eq!(read_png(&path).unwrap(), (100, 60, narrow));
    let _ = std::fs::remove_file(&path);
}

#[test]
fn wgsl_colour_maps_equal_their_cpu_mirror() {
    const SAMPLES: u32 = 101;
    let ctx = gpu();
    let probe = "
@group(0) @binding(auto) var<storage, read_write> colours: array<vec4<f32>>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= 101u) { return; }
    let t = f32(id.x) / 100.0;
    colours[2u * id.x] = vec4<f32>(viridis(t), 0.0);
    colours[2u * id.x + 1u] = vec4<f32>(cool_warm(t), 0.0);
}
";
    let mut modules = embedded(&["render/colour_maps"]).unwrap();
    modules.push(ModuleText { name: "probe", text: probe });
    let source = compose_texts(&modules, &Flags::new()).unwrap();
    let kernel = ComputeKernel::new(&ctx.device, "colour map probe", &source, "main", 64).unwrap();
    let buffer = storage_buffer(&ctx.device, "colours", SAMPLES as u64 * 2 * 16);
    let shape = BufferShape { kind: BufferKind::Storage, layout: DataLayout::Array { stride: 16 } };
    let group =
        kernel.bind(&ctx.device, |name| (name == "colours").then_some(NamedBuffer { buffer: &buffer, shape })).unwrap();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        kernel.dispatch(&mut pass, &group, tamshy::gpu::Workgroups::for_items(SAMPLES, 64));
    }
    ctx.queue.submit([encoder.finish()]);
    let colours: Vec<[f32; 4]> = read_pod(&ctx.device, &ctx.queue, &buffer, SAMPLES as usize * 2);
    for i in 0..SAMPLES as usize {
        let t = i as f32 / 100.0;
        for (gpu_colour, cpu_colour) in [(colours[2 * i], viridis(t)), (colours[2 * i + 1], cool_warm(t))] {
            for c in 0..3 {
                assert!((gpu_colour[c] - cpu_colour[c]).abs() < 1e-5, "t = {t}: {gpu_colour:?} vs {cpu_colour:?}");
            }
        }
    }
}
