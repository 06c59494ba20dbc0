//! The built-in scenes, by name.

use crate::camera::CameraDesc;
use crate::color::Rgb;
use crate::light::Environment;
use crate::material::{Material, Texture};
use crate::mesh::{TriangleMesh, transform_shape, unit_cube_faces};
use crate::params::{Kind, Param, ParamError, Params, Style};
use crate::scene::{
    Emission, MaterialId, Placement, PlacementError, RenderDefaults, Scene, SceneBuilder,
};
use crate::shape::Shape;
use crate::sky::{Sky, SkyParams};
use glam::{Affine3A, Quat, Vec3};

/// A built-in scene: its name, what it is for, its parameters and its constructor.
#[derive(Clone, Copy, Debug)]
pub struct Builtin {
    /// The name `--scene` takes.
    pub name: &'static str,
    /// What the scene is for, in one line.
    pub summary: &'static str,
    /// Its parameters (`name:key=value,...`), with their defaults.
    pub params: &'static [Param],
    /// Makes the scene from checked parameters.
    pub build: fn(&Params) -> Scene,
}

/// Every built-in scene, in the order `pt scenes` lists them.
pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "cornell",
        summary: "Mitsuba 3's cornell_box(): two boxes, one area light; the benchmark scene",
        params: &[],
        build: |_| cornell(),
    },
    Builtin {
        name: "cornell-spheres",
        summary: "the cornell box with a mirror and a glass sphere: its light seen in a mirror, through glass, and a caustic",
        params: &[],
        build: |_| cornell_spheres(),
    },
    Builtin {
        name: "cornell-ceiling",
        summary: "cornell with its light turned to face the ceiling, 20 cm below it: light samples from the room see the lamp's black back, the room is lit by the bright patch of ceiling above it",
        params: &[],
        build: |_| cornell_ceiling(),
    },
    Builtin {
        name: "two-rooms",
        summary: "the camera's room lit only through a slit from a second room whose light faces away from it: light sampling finds nothing in view",
        params: &[],
        build: |_| two_rooms(),
    },
    Builtin {
        name: "furnace",
        summary: "a sphere under a constant environment of radiance 1: diffuse (albedo 0.8: 0.8 on it), a mirror (0.9) or glass (1: it absorbs nothing)",
        params: &[Param {
            name: "material",
            kind: Kind::Choice(&["diffuse", "mirror", "glass"]),
            default: "diffuse",
            help: "the sphere: diffuse of albedo 0.8, a mirror of reflectance 0.9, or glass of index 1.5",
        }],
        build: |p| match p.text("material") {
            "mirror" => furnace_with(Material::Mirror {
                reflectance: Rgb::splat(0.9),
            }),
            "glass" => furnace_with(Material::Dielectric { eta: 1.5 }),
            _ => furnace(),
        },
    },
    Builtin {
        name: "furnace-closed",
        summary: "camera inside a closed emitting diffuse sphere (albedo 0.5, Le 1): sum of albedo^k for k <= depth",
        params: &[
            Param {
                name: "albedo",
                kind: Kind::Number { min: 0.0, max: 1.0 },
                default: "0.5",
                help: "diffuse albedo of the sphere",
            },
            Param {
                name: "le",
                kind: Kind::Number { min: 0.0, max: 1e6 },
                default: "1",
                help: "radiance the sphere emits",
            },
        ],
        build: |p| furnace_closed(p.number("albedo") as f32, p.number("le") as f32),
    },
    Builtin {
        name: "plane-light",
        summary: "diffuse floor under a small square light: closed-form irradiance below the light's centre",
        params: &[],
        build: |_| plane_light(),
    },
    Builtin {
        name: "whitted",
        summary: "after Whitted 1980: glass and mirror spheres over a checkerboard, a point light, sky background; suggests Whitted's ambient term (--ambient constant)",
        params: &[],
        build: |_| whitted(),
    },
    Builtin {
        name: "env-sun",
        summary: "diffuse and glossy objects under a procedural sky with a sun: peaked environment lighting",
        params: &[],
        build: |_| env_sun(),
    },
    Builtin {
        name: "glossy-lights",
        summary: "Veach's MIS scene: four glossy plates of increasing roughness, four sphere lights of increasing size",
        params: &[],
        build: |_| glossy_lights(),
    },
    Builtin {
        name: "mirrors",
        summary: "three mirror spheres reflecting each other over a checkerboard: the Whitted depth sequence",
        params: &[],
        build: |_| mirrors(),
    },
    Builtin {
        name: "glass",
        summary: "a glass sphere and a glass slab before a checkerboard wall: refraction and internal reflection by depth",
        params: &[],
        build: |_| glass(),
    },
    Builtin {
        name: "many-lights",
        summary: "one bright light among 24 dim ones over a diffuse floor: light selection by power vs uniform",
        params: &[],
        build: |_| many_lights(),
    },
];

/// Why a built-in scene specification was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuiltinError {
    /// No built-in scene has this name.
    #[error("unknown scene '{name}'; built-in scenes are: {}", names().join(", "))]
    UnknownScene {
        /// The name asked for.
        name: String,
    },
    /// A parameter was refused.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The scene could not be moved where `scale`, `dx`, `dy` and `dz` say.
    #[error(transparent)]
    Placement(#[from] PlacementError),
    /// The parameter list is not `key=value,...`.
    #[error("scene '{scene}': expected key=value, got '{text}'")]
    Syntax {
        /// The scene.
        scene: String,
        /// The malformed part.
        text: String,
    },
}

/// The parameters every built-in scene takes besides its own: a [`Placement`] that scales
/// the whole scene about the origin, then moves it (`cornell:scale=1e3,dx=1e4`). The image
/// stays the same, up to f32 rounding; a scene too far from the origin for f32 is refused
/// (see [`crate::scene::placement`]).
pub const PLACEMENT: &[Param] = &[
    Param {
        name: "scale",
        kind: Kind::Number {
            min: 1e-6,
            max: 1e6,
        },
        default: "1",
        help: "every length of the scene, camera included, multiplied by this",
    },
    Param {
        name: "dx",
        kind: Kind::Number {
            min: -1e30,
            max: 1e30,
        },
        default: "0",
        help: "then the scene moved by this along x",
    },
    Param {
        name: "dy",
        kind: Kind::Number {
            min: -1e30,
            max: 1e30,
        },
        default: "0",
        help: "and along y",
    },
    Param {
        name: "dz",
        kind: Kind::Number {
            min: -1e30,
            max: 1e30,
        },
        default: "0",
        help: "and along z",
    },
];

/// The names of the built-in scenes, in listing order.
pub fn names() -> Vec<&'static str> {
    BUILTINS.iter().map(|b| b.name).collect()
}

/// The built-in scene called `name`, if there is one.
pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

/// The built-in scene given by `spec`: a name, optionally followed by parameters as
/// `name:key=value,key=value` (e.g. `furnace-closed:albedo=0.9,le=2`): its own, and those
/// of [`PLACEMENT`].
pub fn load(spec: &str) -> Result<Scene, BuiltinError> {
    let (name, list) = spec.split_once(':').unwrap_or((spec, ""));
    let builtin = find(name).ok_or_else(|| BuiltinError::UnknownScene {
        name: name.to_string(),
    })?;
    let mut given = Vec::new();
    for kv in list.split(',').filter(|kv| !kv.is_empty()) {
        let (k, v) = kv.split_once('=').ok_or_else(|| BuiltinError::Syntax {
            scene: name.to_string(),
            text: kv.to_string(),
        })?;
        given.push((k.to_string(), v.to_string()));
    }
    let owner = format!("scene '{name}'");
    let table: Vec<Param> = builtin.params.iter().chain(PLACEMENT).copied().collect();
    let params = Params::parse(&owner, &table, &given, &[], Style::KeyValue)?;
    let scene = (builtin.build)(&params);
    let placement = Placement {
        scale: params.number("scale") as f32,
        offset: Vec3::new(
            params.number("dx") as f32,
            params.number("dy") as f32,
            params.number("dz") as f32,
        ),
    };
    if placement == Placement::IDENTITY {
        Ok(scene)
    } else {
        Ok(scene.placed(placement)?)
    }
}

fn look_at(from: [f32; 3], to: [f32; 3], fov_deg: f32) -> CameraDesc {
    CameraDesc {
        from: Vec3::from(from),
        to: Vec3::from(to),
        up: Vec3::Y,
        fov_deg,
        lens_radius: 0.0,
        focus_distance: 1.0,
    }
}

fn rect(p0: [f32; 3], e1: [f32; 3], e2: [f32; 3]) -> Shape {
    Shape::Parallelogram {
        p0: Vec3::from(p0),
        e1: Vec3::from(e1),
        e2: Vec3::from(e2),
    }
}

/// Adds the cube `[-1, 1]^3` mapped by `t`.
fn add_box(b: &mut SceneBuilder, t: Affine3A, material: MaterialId) {
    for face in unit_cube_faces() {
        let shape = transform_shape(&face, &t).expect("built-in box transforms are regular");
        b.shape(shape, material, None);
    }
}

/// Mitsuba 3's `cornell_box()`: walls are faces of `[-1, 1]^3` without the `+z` side, all
/// one-sided diffuse, a one-sided area light just below the ceiling, and two boxes.
pub fn cornell() -> Scene {
    let (mut b, white) = cornell_shell("cornell");
    cornell_boxes(&mut b, white);
    b.build()
}

/// The walls and the light of [`cornell`] around a sphere of `2 rings^2` triangles (a UV
/// sphere of radius 0.55 with a 5% bump) instead of the boxes: the large-mesh scene of the
/// ray-tracing benchmarks (`cargo bench -p pt-core --bench rays`, `just bvh-compare`), named
/// `name`. Not a built-in scene.
pub fn cornell_sphere_mesh(name: &str, rings: u32) -> Scene {
    let (mut b, white) = cornell_shell(name);
    let mesh = TriangleMesh::uv_sphere(rings, rings, 0.05).transformed(
        &Affine3A::from_scale_rotation_translation(
            Vec3::splat(0.55),
            Quat::from_rotation_y(0.4),
            Vec3::new(0.0, -0.4, 0.0),
        ),
    );
    b.mesh(&mesh, white, None);
    b.build()
}

/// The tall and the short box of Mitsuba 3's `cornell_box()`, of the white material.
fn cornell_boxes(b: &mut SceneBuilder, white: MaterialId) {
    let tall = Affine3A::from_translation(Vec3::new(-0.33, -0.4, -0.28))
        * Affine3A::from_rotation_y(18.25f32.to_radians())
        * Affine3A::from_scale(Vec3::new(0.3, 0.61, 0.3));
    let short = Affine3A::from_translation(Vec3::new(0.335, -0.7, 0.38))
        * Affine3A::from_rotation_y(-17f32.to_radians())
        * Affine3A::from_scale(Vec3::splat(0.3));
    add_box(b, tall, white);
    add_box(b, short, white);
}

/// The cornell box with a mirror sphere at the back left and a glass sphere at the front
/// right instead of the two boxes: the light is seen in the mirror and through the glass,
/// and the glass focuses it into a caustic on the floor. Light reaches the eye there only
/// along paths whose last bounce is specular, which light sampling cannot find.
pub fn cornell_spheres() -> Scene {
    let (mut b, _) = cornell_shell("cornell-spheres");
    let mirror = b.material(Material::Mirror {
        reflectance: Rgb::splat(0.95),
    });
    let glass = b.material(Material::Dielectric { eta: 1.5 });
    b.shape(
        Shape::Sphere {
            center: Vec3::new(-0.42, -0.62, -0.35),
            radius: 0.38,
        },
        mirror,
        None,
    );
    b.shape(
        Shape::Sphere {
            center: Vec3::new(0.42, -0.62, 0.3),
            radius: 0.38,
        },
        glass,
        None,
    );
    b.build()
}

/// `cornell` with its light turned over to face the ceiling and lowered to 20 cm below it:
/// light samples from the room see only the lamp's black back (only the ceiling and the top
/// of the walls see its front), and the room is lit by the bright patch of ceiling above the
/// lamp, which only a path that bounces there finds. (Left 1 cm below the ceiling, as in
/// `cornell`, the lamp would hide that patch and let light out only through the 1 cm gap:
/// a scene of fireflies for any path tracer.) A hard scene for light sampling (path
/// guiding's lecture).
pub fn cornell_ceiling() -> Scene {
    let lamp = rect([-0.23, 0.8, -0.18], [0.0, 0.0, 0.38], [0.46, 0.0, 0.0]);
    let (mut b, white) = cornell_shell_with("cornell-ceiling", lamp);
    cornell_boxes(&mut b, white);
    b.build()
}

/// Two rooms side by side along `z`, diffuse of albedo 0.7 throughout: the camera's room
/// `[0, 4] x [0, 3] x [0, 4]` and a second one `z` in `[4, 7]` behind a wall at `z = 4`
/// with a slit (`x` in `[1.9, 2.1]`, `y` in `[0, 2.4]`). The only light, a one-sided
/// 1 x 1 emitter of radiance 50 in the second room, faces away from the slit (`+z`): every
/// light sample from the camera's room sees its black back, so all light there arrives
/// through the slit after bouncing off the second room's walls (the layout of
/// `path-guiding-and-rr.md`).
pub fn two_rooms() -> Scene {
    let mut b = SceneBuilder::new("two-rooms", look_at([2.0, 1.5, 0.3], [2.0, 1.2, 4.0], 60.0));
    let wall = b.material(Material::Diffuse {
        albedo: Texture::Constant(Rgb::splat(0.7)),
        two_sided: true,
    });
    let black = b.material(Material::diffuse(Rgb::BLACK));
    let (w, h, d) = (4.0, 3.0, 7.0);
    b.shape(
        rect([0.0, 0.0, 0.0], [0.0, 0.0, d], [w, 0.0, 0.0]),
        wall,
        None,
    ); // floor
    b.shape(
        rect([0.0, h, 0.0], [w, 0.0, 0.0], [0.0, 0.0, d]),
        wall,
        None,
    ); // ceiling
    b.shape(
        rect([0.0, 0.0, 0.0], [0.0, h, 0.0], [0.0, 0.0, d]),
        wall,
        None,
    ); // left
    b.shape(
        rect([w, 0.0, 0.0], [0.0, 0.0, d], [0.0, h, 0.0]),
        wall,
        None,
    ); // right
    b.shape(
        rect([0.0, 0.0, 0.0], [w, 0.0, 0.0], [0.0, h, 0.0]),
        wall,
        None,
    ); // behind the camera
    b.shape(
        rect([0.0, 0.0, d], [0.0, h, 0.0], [w, 0.0, 0.0]),
        wall,
        None,
    ); // far wall
    // The wall between the rooms, around the slit.
    let (x0, x1, top) = (1.9, 2.1, 2.4);
    b.shape(
        rect([0.0, 0.0, 4.0], [x0, 0.0, 0.0], [0.0, h, 0.0]),
        wall,
        None,
    );
    b.shape(
        rect([x1, 0.0, 4.0], [w - x1, 0.0, 0.0], [0.0, h, 0.0]),
        wall,
        None,
    );
    b.shape(
        rect([x0, top, 4.0], [x1 - x0, 0.0, 0.0], [0.0, h - top, 0.0]),
        wall,
        None,
    );
    b.shape(
        rect([2.5, 1.0, 4.3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        black,
        Some(Emission {
            le: Rgb::splat(50.0),
            two_sided: false,
        }),
    );
    b.build()
}

/// The five walls and the light of Mitsuba 3's `cornell_box()`, with its camera and
/// defaults; returns the builder and the white wall material.
fn cornell_shell(name: &str) -> (SceneBuilder, MaterialId) {
    let lamp = rect([-0.23, 0.99, -0.18], [0.46, 0.0, 0.0], [0.0, 0.0, 0.38]);
    cornell_shell_with(name, lamp)
}

/// The five walls of Mitsuba 3's `cornell_box()` with its camera and light, the light's
/// shape being `lamp` (a one-sided emitter facing along its normal, of the white material).
fn cornell_shell_with(name: &str, lamp: Shape) -> (SceneBuilder, MaterialId) {
    let mut b = SceneBuilder::new(name, look_at([0.0, 0.0, 3.9], [0.0, 0.0, 0.0], 39.3077));
    let white = b.material(Material::diffuse(Rgb::new(0.885809, 0.698859, 0.666422)));
    let red = b.material(Material::diffuse(Rgb::new(0.570068, 0.0430135, 0.0443706)));
    let green = b.material(Material::diffuse(Rgb::new(0.105421, 0.37798, 0.076425)));
    // Normals point into the box.
    b.shape(
        rect([-1.0, -1.0, -1.0], [0.0, 0.0, 2.0], [2.0, 0.0, 0.0]),
        white,
        None,
    ); // floor
    b.shape(
        rect([-1.0, 1.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
        white,
        None,
    ); // ceiling
    b.shape(
        rect([-1.0, -1.0, -1.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]),
        white,
        None,
    ); // back
    b.shape(
        rect([-1.0, -1.0, -1.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]),
        red,
        None,
    ); // left
    b.shape(
        rect([1.0, -1.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
        green,
        None,
    ); // right
    let light = Emission {
        le: Rgb::new(18.387, 13.9873, 6.75357),
        two_sided: false,
    };
    b.shape(lamp, white, Some(light));
    (b, white)
}

/// A unit diffuse sphere of albedo 0.8 in a constant environment of radiance 1.
pub fn furnace() -> Scene {
    furnace_with(Material::diffuse(Rgb::splat(0.8)))
}

/// The `furnace` scene with the sphere made of `material`: the white-furnace test of any
/// material (a lossless one must render 1 everywhere).
pub fn furnace_with(material: Material) -> Scene {
    let mut b = SceneBuilder::new("furnace", look_at([0.0, 0.0, 4.0], [0.0, 0.0, 0.0], 40.0));
    b.defaults(RenderDefaults {
        width: 64,
        height: 64,
        ..RenderDefaults::default()
    });
    let m = b.material(material);
    b.shape(
        Shape::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        },
        m,
        None,
    );
    b.environment(Environment::Constant { le: Rgb::WHITE });
    b.build()
}

/// The camera inside a closed two-sided diffuse sphere of albedo `albedo` that emits `le`
/// everywhere. With at most `d` bounces every pixel's expected value is
/// `le (1 - albedo^(d+1)) / (1 - albedo)`.
pub fn furnace_closed(albedo: f32, le: f32) -> Scene {
    let mut b = SceneBuilder::new(
        "furnace-closed",
        look_at([0.0, 0.0, 0.0], [0.0, 0.0, -1.0], 60.0),
    );
    b.defaults(RenderDefaults {
        width: 32,
        height: 32,
        ..RenderDefaults::default()
    });
    let m = b.material(Material::Diffuse {
        albedo: Texture::Constant(Rgb::splat(albedo)),
        two_sided: true,
    });
    b.shape(
        Shape::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        },
        m,
        Some(Emission {
            le: Rgb::splat(le),
            two_sided: true,
        }),
    );
    b.build()
}

/// Half the side of the `plane-light` square light.
pub const PLANE_LIGHT_HALF_SIDE: f32 = 0.25;
/// Height of the `plane-light` light above the floor.
pub const PLANE_LIGHT_HEIGHT: f32 = 1.0;
/// Radiance of the `plane-light` light.
pub const PLANE_LIGHT_LE: f32 = 10.0;
/// Albedo of the `plane-light` floor.
pub const PLANE_LIGHT_ALBEDO: f32 = 0.5;

/// Irradiance at the floor point straight below the centre of the `plane-light` light.
///
/// Lambert's polygon formula `E = (Le / 2) sum_i gamma_i cos(beta_i)` over the square's four
/// edges (each subtending `gamma = 2 atan(s)` with `cos(beta) = s`, `s = a / sqrt(a^2 + h^2)`,
/// `a` the half side, `h` the height) gives `E = 4 Le s atan(s)`. The floor there reflects
/// `Lo = albedo E / pi`.
pub fn plane_light_irradiance() -> f32 {
    let (a, h) = (PLANE_LIGHT_HALF_SIDE, PLANE_LIGHT_HEIGHT);
    let s = a / (a * a + h * h).sqrt();
    4.0 * PLANE_LIGHT_LE * s * s.atan()
}

/// A 10 x 10 diffuse floor at `y = 0` under a one-sided square light facing down.
pub fn plane_light() -> Scene {
    let mut b = SceneBuilder::new(
        "plane-light",
        look_at([0.0, 2.5, 3.0], [0.0, 0.0, 0.0], 50.0),
    );
    b.defaults(RenderDefaults {
        width: 64,
        height: 64,
        ..RenderDefaults::default()
    });
    let floor = b.material(Material::diffuse(Rgb::splat(PLANE_LIGHT_ALBEDO)));
    let black = b.material(Material::diffuse(Rgb::BLACK));
    b.shape(
        rect([-5.0, 0.0, -5.0], [0.0, 0.0, 10.0], [10.0, 0.0, 0.0]),
        floor,
        None,
    );
    let (a, h) = (PLANE_LIGHT_HALF_SIDE, PLANE_LIGHT_HEIGHT);
    b.shape(
        rect([-a, h, -a], [2.0 * a, 0.0, 0.0], [0.0, 0.0, 2.0 * a]),
        black,
        Some(Emission {
            le: Rgb::splat(PLANE_LIGHT_LE),
            two_sided: false,
        }),
    );
    b.build()
}

/// Whitted's 1980 picture: a glass and a mirror sphere over a red-and-yellow checkerboard,
/// lit by a point light under a sky-blue background. It suggests Whitted's model: the sky as
/// an ambient term (`--ambient constant`) rather than a light to sample.
pub fn whitted() -> Scene {
    let mut b = SceneBuilder::new("whitted", look_at([0.0, 1.6, 5.0], [0.0, 0.7, 0.0], 45.0));
    b.defaults(RenderDefaults {
        width: 320,
        height: 240,
        spp: 16,
        max_depth: Some(10),
        rr_min_depth: None,
        params: &[("ambient", "constant")],
    });
    whitted_stage(&mut b);
    let glass = b.material(Material::Dielectric { eta: 1.5 });
    let mirror = b.material(Material::Mirror {
        reflectance: Rgb::splat(0.9),
    });
    b.shape(
        Shape::Sphere {
            center: Vec3::new(0.5, 1.0, 0.8),
            radius: 0.6,
        },
        glass,
        None,
    );
    b.shape(
        Shape::Sphere {
            center: Vec3::new(-0.9, 0.75, -0.8),
            radius: 0.75,
        },
        mirror,
        None,
    );
    b.build()
}

/// A diffuse sphere, a rough aluminium sphere and a diffuse box on a floor, under the
/// procedural sky with a sun.
pub fn env_sun() -> Scene {
    let mut b = SceneBuilder::new("env-sun", look_at([0.0, 2.0, 6.0], [0.0, 0.8, 0.0], 50.0));
    b.defaults(RenderDefaults {
        height: 192,
        ..RenderDefaults::default()
    });
    let ground = b.material(Material::diffuse(Rgb::splat(0.5)));
    let clay = b.material(Material::diffuse(Rgb::new(0.7, 0.3, 0.2)));
    let metal = b.material(Material::aluminium(0.1));
    let paint = b.material(Material::diffuse(Rgb::new(0.3, 0.5, 0.7)));
    b.shape(
        rect([-10.0, 0.0, -10.0], [0.0, 0.0, 20.0], [20.0, 0.0, 0.0]),
        ground,
        None,
    );
    b.shape(
        Shape::Sphere {
            center: Vec3::new(-1.1, 1.0, 0.0),
            radius: 1.0,
        },
        clay,
        None,
    );
    b.shape(
        Shape::Sphere {
            center: Vec3::new(1.1, 1.0, 0.0),
            radius: 1.0,
        },
        metal,
        None,
    );
    let t = Affine3A::from_scale_rotation_translation(
        Vec3::splat(0.4),
        Quat::from_rotation_y(0.6),
        Vec3::new(0.0, 0.4, 1.6),
    );
    add_box(&mut b, t, paint);
    b.environment(Environment::Sky(Box::new(Sky::new(SkyParams::default()))));
    b.build()
}

/// Veach's multiple-importance-sampling scene (thesis figure 9.2): four rough-metal plates,
/// each turned to reflect the row of four sphere lights into the camera. Plate roughness
/// grows from the farthest plate to the nearest; the lights grow in radius while their power
/// stays equal.
pub fn glossy_lights() -> Scene {
    let camera = look_at([0.0, 2.0, 15.0], [0.0, -2.0, 2.5], 32.0);
    let mut b = SceneBuilder::new("glossy-lights", camera);
    b.defaults(RenderDefaults {
        width: 384,
        ..RenderDefaults::default()
    });
    let backdrop = b.material(Material::diffuse(Rgb::splat(0.4)));
    let lamp = b.material(Material::diffuse(Rgb::BLACK));
    b.shape(
        rect([-10.0, -4.0, -4.0], [0.0, 0.0, 24.0], [20.0, 0.0, 0.0]),
        backdrop,
        None,
    );
    b.shape(
        rect([-10.0, -4.0, -2.0], [20.0, 0.0, 0.0], [0.0, 14.0, 0.0]),
        backdrop,
        None,
    );
    let light_row = Vec3::new(0.0, -0.5, -0.5);
    for (k, (x, radius)) in [(-3.0f32, 0.03f32), (-1.0, 0.1), (1.0, 0.3), (3.0, 0.9)]
        .into_iter()
        .enumerate()
    {
        let le = 0.8 / (radius * radius);
        let tint = [
            Rgb::new(1.0, 0.85, 0.7),
            Rgb::new(0.9, 1.0, 0.8),
            Rgb::new(0.8, 0.9, 1.0),
            Rgb::new(1.0, 0.8, 1.0),
        ][k];
        b.shape(
            Shape::Sphere {
                center: light_row + Vec3::X * x,
                radius,
            },
            lamp,
            Some(Emission {
                le: tint * le,
                two_sided: false,
            }),
        );
    }
    for (k, alpha) in [0.005f32, 0.02, 0.05, 0.15].into_iter().enumerate() {
        let c = Vec3::new(0.0, -1.25 - 0.55 * k as f32, 1.0 + 1.1 * k as f32);
        let to_cam = (camera.from - c).normalize();
        let to_light = (light_row - c).normalize();
        let n = (to_cam + to_light).normalize();
        let along = n.cross(Vec3::X).normalize();
        let (half_w, half_d) = (4.0, 0.45);
        let p0 = c - Vec3::X * half_w - along * half_d;
        let plate = b.material(Material::aluminium(alpha));
        // Order the edges so that the front side faces n.
        let (e1, e2) = (along * (2.0 * half_d), Vec3::X * (2.0 * half_w));
        let (e1, e2) = if e1.cross(e2).dot(n) > 0.0 {
            (e1, e2)
        } else {
            (e2, e1)
        };
        b.shape(Shape::Parallelogram { p0, e1, e2 }, plate, None);
    }
    b.build()
}

/// The checkerboard floor, point light and sky of the Whitted scenes.
fn whitted_stage(b: &mut SceneBuilder) {
    let checker = b.material(Material::Diffuse {
        albedo: Texture::Checker {
            a: Rgb::new(0.8, 0.1, 0.05),
            b: Rgb::new(0.85, 0.75, 0.1),
            scale: 8.0,
        },
        two_sided: false,
    });
    b.shape(
        rect([-4.0, 0.0, -4.0], [0.0, 0.0, 8.0], [8.0, 0.0, 0.0]),
        checker,
        None,
    );
    b.point_light(Vec3::new(2.0, 5.0, 3.0), Rgb::splat(60.0));
    b.environment(Environment::Constant {
        le: Rgb::new(0.25, 0.4, 0.65),
    });
}

/// A black-and-white checkerboard wall facing `+z` at `z`, behind the Whitted stage.
fn checker_wall(b: &mut SceneBuilder, z: f32) {
    let checker = b.material(Material::Diffuse {
        albedo: Texture::Checker {
            a: Rgb::splat(0.85),
            b: Rgb::splat(0.1),
            scale: 10.0,
        },
        two_sided: false,
    });
    b.shape(
        rect([-4.0, 0.0, z], [8.0, 0.0, 0.0], [0.0, 5.0, 0.0]),
        checker,
        None,
    );
}

/// Three nearly touching mirror spheres between a checkerboard wall and two coloured balls:
/// every extra depth adds a generation of reflections of reflections.
pub fn mirrors() -> Scene {
    let mut b = SceneBuilder::new("mirrors", look_at([0.0, 1.4, 4.0], [0.0, 0.6, 0.0], 45.0));
    b.defaults(RenderDefaults {
        height: 192,
        spp: 16,
        max_depth: Some(10),
        ..RenderDefaults::default()
    });
    whitted_stage(&mut b);
    checker_wall(&mut b, -1.8);
    let mirror = b.material(Material::Mirror {
        reflectance: Rgb::splat(0.85),
    });
    for k in 0..3 {
        let a = 2.0 * std::f32::consts::PI * k as f32 / 3.0 + 0.3;
        b.shape(
            Shape::Sphere {
                center: Vec3::new(0.62 * a.cos(), 0.5, 0.62 * a.sin()),
                radius: 0.5,
            },
            mirror,
            None,
        );
    }
    for (x, colour) in [
        (-1.4f32, Rgb::new(0.8, 0.15, 0.1)),
        (1.4, Rgb::new(0.1, 0.3, 0.8)),
    ] {
        let m = b.material(Material::diffuse(colour));
        b.shape(
            Shape::Sphere {
                center: Vec3::new(x, 0.3, 1.0),
                radius: 0.3,
            },
            m,
            None,
        );
    }
    b.build()
}

/// A glass sphere and a tilted glass slab in front of a checkerboard wall: depth 1 shows
/// only the outer reflection, depth 2 the first view through, depth 3 and on the internal
/// reflections.
pub fn glass() -> Scene {
    let mut b = SceneBuilder::new("glass", look_at([0.0, 1.2, 4.5], [0.0, 0.8, 0.0], 45.0));
    b.defaults(RenderDefaults {
        height: 192,
        spp: 16,
        max_depth: Some(10),
        ..RenderDefaults::default()
    });
    whitted_stage(&mut b);
    checker_wall(&mut b, -1.5);
    let glass = b.material(Material::Dielectric { eta: 1.5 });
    b.shape(
        Shape::Sphere {
            center: Vec3::new(-0.7, 0.8, 0.5),
            radius: 0.7,
        },
        glass,
        None,
    );
    let slab = Affine3A::from_scale_rotation_translation(
        Vec3::new(0.5, 0.7, 0.12),
        Quat::from_rotation_y(-0.5),
        Vec3::new(0.9, 0.7, 0.4),
    );
    add_box(&mut b, slab, glass);
    b.build()
}

/// A diffuse floor and back wall lit by one bright square light and a 6 x 4 grid of dim
/// ones (each 1/200 of its power): choosing lights by power puts almost every sample where
/// the light is.
pub fn many_lights() -> Scene {
    let mut b = SceneBuilder::new(
        "many-lights",
        look_at([0.0, 3.0, 6.0], [0.0, 0.3, 0.0], 50.0),
    );
    b.defaults(RenderDefaults {
        width: 192,
        height: 128,
        ..RenderDefaults::default()
    });
    let floor = b.material(Material::diffuse(Rgb::splat(0.6)));
    let lamp = b.material(Material::diffuse(Rgb::BLACK));
    b.shape(
        rect([-6.0, 0.0, -4.0], [0.0, 0.0, 8.0], [12.0, 0.0, 0.0]),
        floor,
        None,
    );
    b.shape(
        rect([-6.0, 0.0, -4.0], [12.0, 0.0, 0.0], [0.0, 6.0, 0.0]),
        floor,
        None,
    );
    let down = |x: f32, z: f32, half: f32, le: Rgb| {
        (
            rect(
                [x - half, 2.0, z - half],
                [2.0 * half, 0.0, 0.0],
                [0.0, 0.0, 2.0 * half],
            ),
            Emission {
                le,
                two_sided: false,
            },
        )
    };
    let (bright, e) = down(1.5, 0.5, 0.2, Rgb::new(150.0, 135.0, 112.0));
    b.shape(bright, lamp, Some(e));
    for i in 0..6 {
        for j in 0..4 {
            let (x, z) = (-4.5 + 1.8 * i as f32, -3.0 + 1.8 * j as f32);
            let (dim, e) = down(x, z, 0.2, Rgb::new(0.75, 0.675, 0.56));
            b.shape(dim, lamp, Some(e));
        }
    }
    b.build()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_scene_loads() {
        for name in names() {
            let s = load(name).expect("listed scenes exist");
            assert_eq!(s.name, name);
            assert!(!s.prims.is_empty());
            assert!(s.features.has_emitters(), "{name} has no light");
        }
        assert!(matches!(
            load("no-such-scene"),
            Err(BuiltinError::UnknownScene { .. })
        ));
    }

    #[test]
    fn parameters_are_parsed_and_checked() {
        assert!(load("furnace-closed:albedo=0.9").is_ok());
        let message = |spec: &str| load(spec).expect_err(spec).to_string();
        assert_eq!(
            message("furnace-closed:albedo=1.5"),
            "scene 'furnace-closed': albedo 1.5: must lie in [0, 1]"
        );
        assert_eq!(
            message("furnace-closed:colour=1"),
            "scene 'furnace-closed' takes no colour; it takes albedo, le, scale, dx, dy, dz"
        );
        assert_eq!(
            message("cornell:x=1"),
            "scene 'cornell' takes no x; it takes scale, dx, dy, dz"
        );
        assert_eq!(
            message("cornell:x"),
            "scene 'cornell': expected key=value, got 'x'"
        );
    }

    #[test]
    fn cornell_features() {
        let s = cornell();
        assert_eq!(s.prims.len(), 5 + 1 + 12);
        assert_eq!(s.features.area_lights, 1);
        assert!(!s.features.environment && !s.features.delta_bsdfs);
    }

    #[test]
    fn plane_light_closed_form_limits() {
        // A tiny light approaches the point-source law E = Le A / h^2.
        let (a, h) = (PLANE_LIGHT_HALF_SIDE, PLANE_LIGHT_HEIGHT);
        let e = plane_light_irradiance();
        let point_law = PLANE_LIGHT_LE * 4.0 * a * a / (h * h);
        assert!(e < point_law && e > 0.8 * point_law, "{e} vs {point_law}");
    }
}
