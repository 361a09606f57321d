//! Independent reference for the whole car (docs/car.md), on the Newton solvers of
//! `reference.rs` (the corner), `reference_actuation.rs` (the rocker) and `reference_roll.rs` (the
//! axle rolled: s solved to the roll angle).
//!
//! Nothing here calls the product's car code: the car file is read with serde_yaml into plain
//! numbers, each corner's design (its points only) into the reference's types, and the formulas of
//! docs/car.md are evaluated on the reference's solutions. The derivatives are the reference's own:
//! d damper_compression / dφ by Richardson-extrapolated central differences in φ of re-solved roll
//! points (h = 0.2° and 0.1°: the h⁴ truncation term is about (3.5e-3)⁴ ≈ 1.5e-10 of the value and
//! the rounding, with poses solved to 1e-12 mm, below 1e-10 mm/rad·h⁻¹ ≈ 3e-8 mm/rad on a rate of
//! some 200 mm/rad, so the rates are good to about 1e-9 relative — far inside the 1e-6 the product is
//! held to); the motion ratio as `reference_actuation` differentiates it.

use crate::reference::{self, contact_point, design_pose, RefDesign, RefPose};
use crate::reference_actuation::{self as ract, RefActuation};
use crate::reference_roll::{roll_quantities, solve_roll, RefSides};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const G: f64 = 9.80665;

/// An anti-roll bar, read from the corner file's `actuation.anti_roll_bar` as plain numbers.
#[derive(Clone, Copy, Debug)]
pub struct RefBar {
    /// `rocker`, `lower_arm`, `upper_arm` or `knuckle`.
    pub driven_by: &'static str,
    pub link_outer: V3,
    pub axis: [V3; 2],
    pub lever_end: V3,
    /// N·m/deg.
    pub rate: f64,
}

/// One corner of the reference car.
pub struct RefCorner {
    pub d: RefDesign,
    pub a: RefActuation,
    pub spring: f64,
    pub tyre: f64,
    pub bar: Option<RefBar>,
}

type V3 = [f64; 3];

/// The rotation of `p` by `angle` about the axis through `o` along the unit `u` (Rodrigues).
fn turn(o: V3, u: V3, angle: f64, p: V3) -> V3 {
    use reference::{add, cross, dot, scale, sub};
    let v = sub(p, o);
    let (s, c) = angle.sin_cos();
    add(o, add(add(scale(v, c), scale(cross(u, v), s)), scale(u, dot(u, v) * (1.0 - c))))
}

/// The bar of a corner file, if it has one.
fn read_bar(v: &serde_yaml::Value) -> Option<RefBar> {
    let b = v.get("actuation")?.get("anti_roll_bar")?;
    let p = |x: &serde_yaml::Value| {
        let s: Vec<f64> = x.as_sequence().unwrap().iter().map(num).collect();
        [s[0], s[1], s[2]]
    };
    let rate = match b.get("rate_nm_per_deg") {
        Some(r) => num(r),
        None => {
            // G·J/L: GPa = 1e3 N/mm², J in mm⁴, L in mm give N·mm/rad.
            let s = &b["shaft"];
            let (d_o, d_i) = (num(&s["outer_diameter"]), s.get("inner_diameter").map_or(0.0, num));
            let j = PI * (d_o.powi(4) - d_i.powi(4)) / 32.0;
            num(&s["shear_modulus_gpa"]) * 1e3 * j / num(&s["length"]) * 1e-3 * PI / 180.0
        }
    };
    let driven_by = match b["driven_by"].as_str().unwrap() {
        "rocker" => "rocker",
        "lower_arm" => "lower_arm",
        "upper_arm" => "upper_arm",
        _ => "knuckle",
    };
    let axis = b["lever_axis"].as_sequence().unwrap();
    Some(RefBar { driven_by, link_outer: p(&b["link_outer"]), axis: [p(&axis[0]), p(&axis[1])], lever_end: p(&b["lever_end"]), rate })
}

/// The lever angle β (rad, right hand about lever_axis[0]→[1], from design) with the corner at
/// `pose`: Newton on the drop link's length |Q(β) − P|² = L², Q the lever end turned about the
/// bar's axis, P the link's outer joint carried by its part.
pub fn lever_angle(c: &RefCorner, bar: &RefBar, pose: &RefPose) -> f64 {
    use reference::{cross, dot, norm, sub, unit};
    let arm = |front: V3, rear: V3, ball0: V3, ball: V3| {
        let e = unit(sub(front, rear));
        let flat = |q: V3| {
            let v = sub(q, rear);
            sub(v, reference::scale(e, dot(v, e)))
        };
        let (v0, v) = (flat(ball0), flat(ball));
        turn(rear, e, dot(e, cross(v0, v)).atan2(dot(v0, v)), bar.link_outer)
    };
    let p = match bar.driven_by {
        "rocker" => {
            let r = c.a.rocker.expect("a bar on the rocker needs a rocker");
            let theta = ract::solve_rocker(&c.a, ract::part_joint(&c.d, &c.a, pose), 0.0).unwrap().theta.unwrap();
            turn(r.axis[0], unit(sub(r.axis[1], r.axis[0])), theta, bar.link_outer)
        }
        "lower_arm" => arm(c.d.lower_front, c.d.lower_rear, c.d.lower_ball, pose.lower_ball),
        "upper_arm" => arm(c.d.upper_front, c.d.upper_rear, c.d.upper_ball, pose.upper_ball),
        _ => pose.map_design_point(bar.link_outer),
    };
    let (o, e) = (bar.axis[0], unit(sub(bar.axis[1], bar.axis[0])));
    let length = norm(sub(bar.lever_end, bar.link_outer));
    let mut beta = 0.0;
    for _ in 0..60 {
        let q = turn(o, e, beta, bar.lever_end);
        let w = sub(q, p);
        let f = dot(w, w) - length * length;
        let df = 2.0 * dot(w, cross(e, sub(q, o)));
        let step = f / df;
        beta -= step;
        if step.abs() < 1e-16 {
            break;
        }
    }
    beta
}

/// The car file as plain numbers.
pub struct RefCar {
    pub front: RefCorner,
    pub rear: RefCorner,
    pub total: f64,
    pub cg: [f64; 3],
    pub unsprung_front: f64,
    pub unsprung_rear: f64,
    pub lateral_g: Vec<f64>,
}

fn num(v: &serde_yaml::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v:?}"))
}

fn corner(path: &Path) -> RefCorner {
    let (design, _) = crate::support::load(path);
    let d = crate::support::to_ref(&design);
    let a = ract::to_ref(&design).expect("a car's corner has an actuation");
    let v: serde_yaml::Value = serde_yaml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    RefCorner { spring: a.spring.unwrap(), tyre: a.tyre.unwrap(), d, a, bar: read_bar(&v) }
}

/// Reads a car file (its corners relative to it).
pub fn read_car(path: &Path) -> RefCar {
    let text = std::fs::read_to_string(path).unwrap();
    let v: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
    let base: PathBuf = path.parent().unwrap().to_path_buf();
    let m = &v["mass"];
    let cg: Vec<f64> = m["cg"].as_sequence().unwrap().iter().map(num).collect();
    RefCar {
        front: corner(&base.join(v["front"].as_str().unwrap())),
        rear: corner(&base.join(v["rear"].as_str().unwrap())),
        total: num(&m["total_kg"]),
        cg: [cg[0], cg[1], cg[2]],
        unsprung_front: num(&m["unsprung_front_kg"]),
        unsprung_rear: num(&m["unsprung_rear_kg"]),
        lateral_g: v["lateral_g"].as_sequence().map_or(vec![0.5, 1.0, 1.5], |s| s.iter().map(num).collect()),
    }
}

/// The damper's compression of one wheel of a rolled axle (`right`: the right wheel, posed
/// unmirrored as the left corner).
fn compression(c: &RefCorner, x: &RefSides, right: bool) -> f64 {
    let pose = if right { &x.right } else { &x.left };
    let s = ract::solve_rocker(&c.a, ract::part_joint(&c.d, &c.a, pose), 0.0).expect("the rocker closes");
    let end = |p: [f64; 3]| reference::norm(reference::sub(p, c.a.damper_chassis));
    end(c.a.rocker.map_or(c.a.joint, |r| r.damper)) - end(s.damper_end)
}

/// The bar's twist ψ = β_L − β_R (rad) of a rolled axle, each lever in its own (mirrored) sense:
/// the right wheel is posed unmirrored as the left corner, so its β is the left formula's.
pub fn twist(c: &RefCorner, bar: &RefBar, x: &RefSides) -> f64 {
    lever_angle(c, bar, &x.left) - lever_angle(c, bar, &x.right)
}

/// d/dφ at φ = 0 of the left and right dampers' compression (mm/rad) and of the bar's twist
/// (rad/rad, 0 without a bar), Richardson-extrapolated central differences.
fn roll_rates(c: &RefCorner) -> (f64, f64, f64) {
    let at = |phi: f64| {
        let x = solve_roll(&c.d, 0.0, phi).expect("the axle rolls");
        (x.phi, [compression(c, &x, false), compression(c, &x, true), c.bar.map_or(0.0, |b| twist(c, &b, &x))])
    };
    let cd = |h: f64| {
        let (pp, p) = at(h);
        let (pm, m) = at(-h);
        [0, 1, 2].map(|i| (p[i] - m[i]) / (pp - pm))
    };
    let (big, small) = (cd(0.2f64.to_radians()), cd(0.1f64.to_radians()));
    let r = [0, 1, 2].map(|i| (4.0 * small[i] - big[i]) / 3.0);
    (r[0], r[1], r[2])
}

/// One axle's reference values.
pub struct RefAxle {
    pub x: f64,
    pub track: f64,
    pub wz: f64,
    pub cz: f64,
    pub rc_z: f64,
    pub mr: f64,
    pub springs: f64,
    pub bar: f64,
    pub tyres: f64,
    pub k: f64,
}

fn axle(c: &RefCorner) -> RefAxle {
    let p = design_pose(&c.d);
    let contact = contact_point(p.wheel_center, p.spin_axis, c.d.radius);
    let q = reference::quantities(&c.d, 0.0, 0.0).expect("the design pose");
    let mr = ract::quantities(&c.d, &c.a, 0.0, 0.0).expect("the actuation")["motion_ratio"];
    let (dl, dr, dpsi) = roll_rates(c);
    let to_nm_per_deg = 1e-3 * PI / 180.0;
    let springs = c.spring * (dl * dl + dr * dr) * to_nm_per_deg;
    let track = 2.0 * contact[1];
    let tyres = c.tyre * track * track / 2.0 * to_nm_per_deg;
    let bar = c.bar.map_or(0.0, |b| b.rate * dpsi * dpsi);
    let sus = springs + bar;
    RefAxle {
        x: p.wheel_center[0],
        track,
        wz: p.wheel_center[2],
        cz: contact[2],
        rc_z: q["roll_center_z_mm"],
        mr,
        springs,
        bar,
        tyres,
        k: sus * tyres / (sus + tyres),
    }
}

/// Every docs/car.md quantity of the reference car, keyed by (quantity, axle, lateral_g as text).
pub fn car_quantities(car: &RefCar) -> BTreeMap<(String, String, String), f64> {
    let (f, r) = (axle(&car.front), axle(&car.rear));
    let mut m = BTreeMap::new();
    let mut put = |q: &str, a: &str, g: Option<f64>, v: f64| {
        m.insert((q.to_string(), a.to_string(), g.map_or(String::new(), |g| format!("{g}"))), v);
    };
    let l = f.x - r.x;
    let frac = (car.cg[0] - r.x) / l;
    put("wheelbase_mm", "car", None, l);
    put("front_mass_fraction", "car", None, frac);
    let (uf, ur) = (2.0 * car.unsprung_front, 2.0 * car.unsprung_rear);
    let ms = car.total - uf - ur;
    let xs = (car.total * car.cg[0] - uf * f.x - ur * r.x) / ms;
    let zs = (car.total * car.cg[2] - uf * f.wz - ur * r.wz) / ms;
    let zg = 0.5 * (f.cz + r.cz);
    put("sprung_mass_kg", "car", None, ms);
    put("sprung_cg_x_mm", "car", None, xs);
    put("sprung_cg_z_mm", "car", None, zs);
    put("ground_z_mm", "car", None, zg);
    let sprung_front = (xs - r.x) / l;
    let rc = |a: &RefAxle| a.rc_z + a.cz - zg;
    let axis = rc(&r) + sprung_front * (rc(&f) - rc(&r));
    let h = zs - zg - axis;
    let per_rad = 180.0 / PI;
    let (kf, kr) = (f.k * per_rad, r.k * per_rad);
    let moment = ms * G * h * 1e-3;
    let gradient = (moment / (kf + kr - moment)).to_degrees();
    let mut transfer = [0.0; 2];
    for (i, (name, a, c, mu, static_frac, share)) in [
        ("front", &f, &car.front, car.unsprung_front, frac, sprung_front),
        ("rear", &r, &car.rear, car.unsprung_rear, 1.0 - frac, 1.0 - sprung_front),
    ]
    .into_iter()
    .enumerate()
    {
        let wheel = c.spring * a.mr * a.mr;
        let ride = wheel * c.tyre / (wheel + c.tyre);
        let corner_mass = ms * share / 2.0;
        put("track_mm", name, None, a.track);
        put("static_load_n", name, None, car.total * G * static_frac / 2.0);
        put("sprung_corner_mass_kg", name, None, corner_mass);
        put("motion_ratio", name, None, a.mr);
        put("wheel_rate_n_per_mm", name, None, wheel);
        put("ride_rate_n_per_mm", name, None, ride);
        put("ride_frequency_hz", name, None, (1000.0 * ride / corner_mass).sqrt() / (2.0 * PI));
        put("roll_center_height_mm", name, None, rc(a));
        put("roll_stiffness_springs_nm_per_deg", name, None, a.springs);
        put("roll_stiffness_bar_nm_per_deg", name, None, a.bar);
        put("roll_stiffness_tyres_nm_per_deg", name, None, a.tyres);
        put("roll_stiffness_nm_per_deg", name, None, a.k);
        let k = a.k * per_rad;
        transfer[i] = ms * G / a.track * (h * k / (kf + kr - moment) + share * rc(a)) + 2.0 * mu * G * a.wz / a.track;
        put("lateral_load_transfer_n_per_g", name, None, transfer[i]);
    }
    put("roll_axis_height_mm", "car", None, axis);
    put("roll_moment_arm_mm", "car", None, h);
    put("roll_gradient_deg_per_g", "car", None, gradient);
    put("lltd_front_pct", "car", None, 100.0 * transfer[0] / (transfer[0] + transfer[1]));
    for &g in &car.lateral_g {
        let phi = g * gradient;
        put("body_roll_deg", "car", Some(g), phi);
        for (i, (name, a, c, static_frac)) in [("front", &f, &car.front, frac), ("rear", &r, &car.rear, 1.0 - frac)].into_iter().enumerate()
        {
            let phi_s = phi * a.k / (a.springs + a.bar);
            let q = roll_quantities(&c.d, phi_s, 0.0).expect("the axle rolls");
            let (outer, inner) = if g >= 0.0 { ("right", "left") } else { ("left", "right") };
            put("roll_deg", name, Some(g), phi_s);
            put("camber_ground_outer_deg", name, Some(g), q[format!("camber_ground_{outer}_deg").as_str()].unwrap());
            put("camber_ground_inner_deg", name, Some(g), q[format!("camber_ground_{inner}_deg").as_str()].unwrap());
            put("roll_steer_deg", name, Some(g), q["roll_steer_deg"].unwrap());
            if let Some(h) = q["roll_center_height_mm"] {
                put("roll_center_height_mm", name, Some(g), h);
            }
            let stat = car.total * G * static_frac / 2.0;
            put("load_outer_n", name, Some(g), stat + g.abs() * transfer[i]);
            put("load_inner_n", name, Some(g), stat - g.abs() * transfer[i]);
            put("wheel_lift", name, Some(g), if stat - g.abs() * transfer[i] <= 0.0 { 1.0 } else { 0.0 });
        }
    }
    m
}
