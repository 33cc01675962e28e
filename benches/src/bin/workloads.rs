//! Runs the anchor workloads of `../shared/anchors/WORKLOADS.md` that knotwork implements
//! and prints one JSON line each, in the form of `../shared/anchors/occ/run.sh`.
//!
//! Usage: `workloads [reps] [--check]`: best of at least `reps` runs (default 5, at least
//! 3; short workloads run for about half a second);
//! `--check` exits 1 when a checksum differs from OCCT's.

use knotwork::math::{DVec3, DVec4};
use knotwork::tessellate;
use knotwork::topology::mass;
use knotwork::topology::primitives;
use knotwork::Direction;
use knotwork_tests::workloads::{unit_params, workload_curve, workload_surface};
use std::hint::black_box;
use std::time::Instant;

/// Best time of at least `reps` runs; short workloads repeat until about half a second
/// has been spent (at most 500 runs), so one slow moment of a shared machine does not
/// decide their figure. Every run does the whole work.
fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    let mut best = f64::INFINITY;
    let mut runs = 0;
    while runs < reps || (start.elapsed().as_secs_f64() < 0.5 && runs < 500) {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
        runs += 1;
    }
    best
}

/// OCCT's checksums for the same workloads, as `../shared/anchors/occ/run.sh` printed
/// them (OCCT 7.6, Debian): `--check` fails when a checksum leaves 1e-9 relative of these.
const OCCT_CHECKSUMS: &[(&str, f64)] = &[
    ("curve_eval", 1143183.6105823456),
    ("curve_d2", 166255407.86635625),
    ("knot_refine", 21578.213528906686),
    ("surface_eval", 10000134.334102843),
    ("surface_normals", 819345.5263385056),
    ("degree_elevate", 89100.26822587021),
    ("step_read", 1486902.664470805),
];

static FAILED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// The system allocator, counting the bytes live and their peak: how much memory reading
/// a STEP file takes is measured, not estimated.
struct Counting;

static LIVE: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
/// Counting is on only for the untimed memory run (its atomics would slow timed ones).
static COUNTING: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
static PEAK: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

// SAFETY: every call forwards to the system allocator unchanged; the counters are
// bookkeeping only.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: std::alloc::Layout) -> *mut u8 {
        use std::sync::atomic::Ordering::Relaxed;
        let p = unsafe { std::alloc::System.alloc(l) };
        if !p.is_null() && COUNTING.load(Relaxed) {
            let now = LIVE.fetch_add(l.size(), Relaxed) + l.size();
            PEAK.fetch_max(now, Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: std::alloc::Layout) {
        use std::sync::atomic::Ordering::Relaxed;
        if COUNTING.load(Relaxed) {
            // blocks allocated before counting began may be freed now: saturate at 0
            let _ = LIVE.fetch_update(Relaxed, Relaxed, |x| Some(x.saturating_sub(l.size())));
        }
        unsafe { std::alloc::System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: std::alloc::Layout, new: usize) -> *mut u8 {
        use std::sync::atomic::Ordering::Relaxed;
        let q = unsafe { std::alloc::System.realloc(p, l, new) };
        if !q.is_null() && COUNTING.load(Relaxed) {
            if new >= l.size() {
                let now = LIVE.fetch_add(new - l.size(), Relaxed) + new - l.size();
                PEAK.fetch_max(now, Relaxed);
            } else {
                let d = l.size() - new;
                let _ = LIVE.fetch_update(Relaxed, Relaxed, |x| Some(x.saturating_sub(d)));
            }
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn emit(workload: &str, seconds: f64, checksum: f64, extra: &str) {
    if let Some((_, want)) = OCCT_CHECKSUMS.iter().find(|(w, _)| *w == workload) {
        if (checksum - want).abs() > 1e-9 * want.abs().max(1.0) {
            eprintln!("{workload}: checksum {checksum:.17e} differs from OCCT's {want:.17e}");
            FAILED.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    }
    println!(
        "{{\"workload\":\"{workload}\",\"impl\":\"knotwork\",\"seconds\":{seconds:.6e},\"checksum\":{checksum:.17e}{extra}}}"
    );
}

fn cartesian_sum(h: &DVec4) -> f64 {
    (h.x + h.y + h.z) / h.w + h.w
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let check = args.iter().any(|a| a == "--check");
    let reps = args
        .iter()
        .find_map(|s| s.parse().ok())
        .unwrap_or(5usize)
        .max(3);
    let curve = workload_curve();
    let n = 1_000_000;
    let inv = 1.0 / (n - 1) as f64;

    let mut sum = 0.0;
    // Parameters are generated and evaluated in chunks, as an application streaming
    // them would; each chunk goes through the batch evaluator.
    const CHUNK: usize = 512;
    let mut us = [0.0; CHUNK];
    let mut pts = [DVec3::ZERO; CHUNK];
    let s = best_of(reps, || {
        let mut ev = curve.evaluator();
        sum = 0.0;
        for start in (0..n).step_by(CHUNK) {
            let m = CHUNK.min(n - start);
            for (i, u) in us[..m].iter_mut().enumerate() {
                *u = (start + i) as f64 * inv;
            }
            ev.points_into(&us[..m], &mut pts[..m]);
            for p in &pts[..m] {
                sum += p.x + p.y + p.z;
            }
        }
        black_box(sum);
    });
    emit("curve_eval", s, sum, "");

    let mut ders = [[DVec3::ZERO; 3]; CHUNK];
    let s = best_of(reps, || {
        let mut ev = curve.evaluator();
        sum = 0.0;
        for start in (0..n).step_by(CHUNK) {
            let m = CHUNK.min(n - start);
            for (i, u) in us[..m].iter_mut().enumerate() {
                *u = (start + i) as f64 * inv;
            }
            ev.d2_into(&us[..m], &mut ders[..m]);
            for [_, d1, d2] in &ders[..m] {
                sum += d1.x + d1.y + d1.z + d2.x + d2.y + d2.z;
            }
        }
        black_box(sum);
    });
    emit("curve_d2", s, sum, "");

    let ins: Vec<f64> = (0..10_000).map(|k| (k as f64 + 0.5) / 10_000.0).collect();
    let mut refined = curve.clone();
    let s = best_of(reps, || {
        refined = curve
            .refine_knots(&ins)
            .expect("workload knots lie in the domain");
    });
    let sum: f64 = refined.homogeneous_points().iter().map(cartesian_sum).sum();
    emit(
        "knot_refine",
        s,
        sum,
        &format!(",\"control_points\":{}", refined.homogeneous_points().len()),
    );

    let surface = workload_surface();
    let grid = unit_params(1000);
    let mut sum = 0.0;
    let s = best_of(reps, || {
        sum = 0.0;
        surface
            .for_each_grid_point(&grid, &grid, |_, _, p| sum += p.x + p.y + p.z)
            .expect("grid lies in the domain");
        black_box(sum);
    });
    emit("surface_eval", s, sum, "");

    let s = best_of(reps, || {
        sum = 0.0;
        surface
            .for_each_grid_normal(&grid, &grid, |_, _, _, nrm| sum += nrm.x + nrm.y + nrm.z)
            .expect("grid lies in the domain");
        black_box(sum);
    });
    emit("surface_normals", s, sum, "");

    let mut elevated = surface.clone();
    let s = best_of(reps, || {
        elevated = surface
            .elevate_degree(Direction::U, 2)
            .and_then(|e| e.elevate_degree(Direction::V, 2))
            .expect("the workload surface is clamped");
    });
    let sum: f64 = elevated
        .homogeneous_points()
        .iter()
        .map(cartesian_sum)
        .sum();
    emit(
        "degree_elevate",
        s,
        sum,
        &format!(
            ",\"control_points\":\"{}x{}\"",
            elevated.count_u(),
            elevated.count_v()
        ),
    );
    step_read(reps);
    booleans(reps);
    // meshing runs on one thread, as the anchors do
    match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
        Ok(pool) => pool.install(|| {
            mesh_workloads(reps);
            implicit_workloads(reps);
        }),
        Err(e) => {
            eprintln!("mesh workloads: no thread pool: {e}");
            FAILED.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    }
    if check && FAILED.load(std::sync::atomic::Ordering::Relaxed) {
        std::process::exit(1);
    }
}

/// `boolean`: each workload's operation timed whole (operands built outside the timing,
/// as OCCT's are); checksum the result's volume, which must be the closed form's. A
/// case the Booleans refuse with a typed error is reported and left out, not failed.
fn booleans(reps: usize) {
    use knotwork::topology::{check, Model};
    let workloads = match knotwork_tests::workloads::boolean_workloads() {
        Ok(w) => w,
        Err(e) => return fail(&format!("boolean: {e}")),
    };
    for w in workloads {
        let operands: Vec<(&Model, Vec<knotwork::topology::SolidId>)> =
            w.operands.iter().map(|m| (m, m.solids())).collect();
        let refs: Vec<(&Model, &[knotwork::topology::SolidId])> =
            operands.iter().map(|(m, s)| (*m, &s[..])).collect();
        let mut result = None;
        let s = best_of(reps, || {
            result = Some(knotwork::boolean::boolean(w.op, &refs));
        });
        let m = match result {
            Some(Ok(m)) => m,
            Some(Err(e)) => {
                eprintln!("boolean {} left out: {e}", w.name);
                continue;
            }
            None => continue,
        };
        let (mut volume, mut valid, mut faces) = (0.0, true, 0);
        for sid in m.solids() {
            let Ok(solid) = m.solid(sid) else { continue };
            for &sh in &solid.shells {
                valid &= check::check_closed_shell(&m, sh).is_ok_and(|p| p.is_empty());
                volume += mass::shell_volume(&m, sh).unwrap_or(f64::NAN);
                faces += m.shell(sh).map_or(0, |x| x.faces.len());
            }
        }
        let err = (volume - w.volume).abs() / w.volume;
        if err.is_nan() || err > 1e-9 || !valid {
            fail(&format!(
                "boolean {}: volume {volume} (exact {}), valid {valid}",
                w.name, w.volume
            ));
        }
        emit(
            "boolean",
            s,
            volume,
            &format!(
                ",\"op\":\"{}\",\"faces\":{faces},\"valid\":{valid},\"volume_rel_error\":{err:.3e}",
                w.name
            ),
        );
    }
}

/// `implicit_cut_box_cylinder`: the part's field meshed by dual contouring at depths 6,
/// 7 and 8, on one thread (as fidget runs); checksum the mesh volume.
fn implicit_workloads(reps: usize) {
    use knotwork::implicit::{mesh, Grid, Method};
    let (field, exact, centre, side) = knotwork_tests::workloads::implicit_cut_box_cylinder();
    for depth in [6u32, 7, 8] {
        let grid = match Grid::centred(centre, side, depth) {
            Ok(g) => g,
            Err(e) => return fail(&format!("implicit_cut_box_cylinder: {e}")),
        };
        let mut out = None;
        let s = best_of(reps, || {
            out = Some(mesh(&field, &grid, Method::DUAL_CONTOURING))
        });
        let m = match out {
            Some(Ok(m)) => m,
            Some(Err(e)) => return fail(&format!("implicit_cut_box_cylinder d{depth}: {e}")),
            None => return,
        };
        let r = m.mesh.measures();
        let err = (r.volume - exact).abs() / exact;
        if r.edges_used_once + r.edges_used_more > 0 {
            fail(&format!(
                "implicit_cut_box_cylinder d{depth}: not watertight"
            ));
        }
        emit(
            "implicit_cut_box_cylinder",
            s,
            r.volume,
            &format!(
                ",\"depth\":{depth},\"cell\":{:.4},\"triangles\":{},\"edges_used_once\":{},\"edges_used_more\":{},\"volume_rel_error\":{err:.3e},\"sampling_seconds\":{:.4e},\"extraction_seconds\":{:.4e}",
                grid.cell(),
                r.triangles,
                r.edges_used_once,
                r.edges_used_more,
                m.sampling_seconds,
                m.extraction_seconds
            ),
        );
    }
}

/// Fails the run (for `--check`) with a message.
fn fail(what: &str) {
    eprintln!("{what}");
    FAILED.store(true, std::sync::atomic::Ordering::Relaxed);
}

fn mesh_line(
    workload: &str,
    seconds: f64,
    deflection: f64,
    r: &knotwork::tessellate::MeshReport,
    extra: &str,
) {
    if r.max_deviation > deflection {
        fail(&format!(
            "{workload}{extra}: max deviation {} above the deflection {deflection}",
            r.max_deviation
        ));
    }
    emit(
        workload,
        seconds,
        r.triangles as f64,
        &format!(
            "{extra},\"deflection\":{deflection},\"triangles\":{},\"nodes\":{},\"max_deviation\":{:.3e},\"edges_used_once\":{},\"edges_used_more\":{}",
            r.triangles, r.vertices, r.max_deviation, r.edges_used_once, r.edges_used_more
        ),
    );
}

fn mesh_workloads(reps: usize) {
    use knotwork::geometry::Frame;
    use knotwork::math::{DVec3, Tolerance};
    use knotwork::tessellate::{Mesh, MeshOptions};
    use knotwork::topology::Model;

    let options = |d: f64| MeshOptions::new(d, 0.5).expect("the workload tolerances are valid");
    let run = |reps: usize, f: &dyn Fn() -> knotwork::Result<Mesh>| -> Option<(f64, Mesh)> {
        let mut mesh = None;
        let s = best_of(reps, || match f() {
            Ok(m) => mesh = Some(m),
            Err(e) => fail(&format!("meshing failed: {e}")),
        });
        mesh.map(|m| (s, m))
    };

    match knotwork_tests::workloads::workload_trimmed_face() {
        Ok((model, face)) => {
            for d in [0.01, 0.001] {
                let o = options(d);
                if let Some((s, mesh)) = run(reps, &|| tessellate::mesh_faces(&model, &[face], &o))
                {
                    match mesh.report(&model) {
                        Ok(r) => mesh_line("mesh_trimmed", s, d, &r, ""),
                        Err(e) => fail(&format!("mesh_trimmed: {e}")),
                    }
                }
            }
        }
        Err(e) => fail(&format!("mesh_trimmed: {e}")),
    }

    let teapot =
        std::env::var("KNOTWORK_TEAPOT").unwrap_or_else(|_| "../shared/data/teapot.bpt".into());
    match std::fs::read_to_string(&teapot) {
        Ok(text) => match knotwork_tests::workloads::teapot_model(&text) {
            Ok((model, sewn)) => {
                let o = options(0.001);
                if let Some((s, mesh)) =
                    run(reps, &|| tessellate::mesh_shell(&model, sewn.shell, &o))
                {
                    match mesh.report(&model) {
                        Ok(r) => {
                            if r.edges_used_more > 0 {
                                fail("mesh_teapot: mesh edges used more than twice");
                            }
                            mesh_line(
                                "mesh_teapot",
                                s,
                                0.001,
                                &r,
                                &format!(",\"free_brep_edges\":{}", sewn.free_edges.len()),
                            )
                        }
                        Err(e) => fail(&format!("mesh_teapot: {e}")),
                    }
                }
            }
            Err(e) => fail(&format!("mesh_teapot: {e}")),
        },
        Err(e) => eprintln!("mesh_teapot skipped: {teapot}: {e}"),
    }

    let pi = std::f64::consts::PI;
    let mut model = match Tolerance::new(1e-7) {
        Ok(t) => Model::new(t),
        Err(e) => return fail(&format!("mesh_solids: {e}")),
    };
    let solids = [
        (
            "sphere_r10",
            primitives::add_sphere(&mut model, Frame::WORLD, 10.0),
            400.0 * pi,
            4000.0 * pi / 3.0,
        ),
        (
            "torus_R10_r3",
            primitives::add_torus(&mut model, Frame::WORLD, 10.0, 3.0),
            120.0 * pi * pi,
            180.0 * pi * pi,
        ),
        (
            "cylinder_r5_h20",
            primitives::add_cylinder(&mut model, Frame::WORLD, 5.0, 20.0),
            250.0 * pi,
            500.0 * pi,
        ),
        (
            "box_10_20_30",
            primitives::add_box(&mut model, DVec3::ZERO, DVec3::new(10.0, 20.0, 30.0)),
            2200.0,
            6000.0,
        ),
    ];
    let o = options(0.01);
    for (name, solid, area, volume) in solids {
        let solid = match solid {
            Ok(s) => s,
            Err(e) => {
                fail(&format!("mesh_solids {name}: {e}"));
                continue;
            }
        };
        if let Some((s, mesh)) = run(reps, &|| tessellate::mesh_solid(&model, solid, &o)) {
            match mesh.report(&model) {
                Ok(r) => {
                    if r.edges_used_once + r.edges_used_more > 0 {
                        fail(&format!("mesh_solids {name}: not watertight and manifold"));
                    }
                    mesh_line(
                        "mesh_solids",
                        s,
                        0.01,
                        &r,
                        &format!(
                            ",\"solid\":\"{name}\",\"area_rel_error\":{:.3e},\"volume_rel_error\":{:.3e}",
                            (r.area - area).abs() / area,
                            (r.volume - volume).abs() / volume
                        ),
                    )
                }
                Err(e) => fail(&format!("mesh_solids {name}: {e}")),
            }
        }
    }
}

/// `step_write`: the 400 parts (as read by `step_read`: planes and cylinders, like
/// OCCT's) written to a STEP file in the temp directory, text and file write timed
/// (no fsync, as OCCT's writer does not); checksum the file's size. The file is read
/// back, untimed, and must hold the same volume.
fn step_write(reps: usize, r: &knotwork_io::step::StepModel) {
    use knotwork_io::step::{write_step, Bodies, WriteOptions};
    let path = std::env::temp_dir().join(format!("knotwork-plates-{}.step", std::process::id()));
    let bodies = Bodies {
        solids: r.solids.clone(),
        shells: Vec::new(),
    };
    let options = WriteOptions::default();
    let mut bytes = 0usize;
    let s = best_of(reps, || {
        match write_step(&r.model, &bodies, &options)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                std::fs::write(&path, &t)
                    .map(|_| t.len())
                    .map_err(|e| e.to_string())
            }) {
            Ok(n) => bytes = n,
            Err(e) => fail(&format!("step_write: {e}")),
        }
    });
    let back = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|t| knotwork_io::step::read_step("plates.step", &t).map_err(|e| e.to_string()));
    let _ = std::fs::remove_file(&path);
    match back {
        Ok(b) if b.solids.len() == 400 => {
            let v: f64 = b
                .solids
                .iter()
                .filter_map(|&so| b.model.solid(so).ok())
                .flat_map(|so| so.shells.clone())
                .map(|sh| mass::shell_volume(&b.model, sh).unwrap_or(f64::NAN))
                .sum();
            let exact = 400.0 * (4000.0 - 90.0 * std::f64::consts::PI);
            if (v - exact).abs() > 1e-9 * exact {
                fail(&format!(
                    "step_write: the file read back holds volume {v}, not {exact}"
                ));
            }
        }
        Ok(b) => fail(&format!("step_write: {} solids read back", b.solids.len())),
        Err(e) => fail(&format!("step_write: reading the file back: {e}")),
    }
    emit(
        "step_write",
        s,
        bytes as f64,
        &format!(",\"solids\":400,\"bytes\":{bytes}"),
    );
}

/// `mesh_step`: the 400 parts as read by `step_read`, meshed whole at deflection 0.01
/// (angle 0.5 rad), on a rayon pool of one thread and of two; checksum the triangles.
fn mesh_step(reps: usize, r: &knotwork_io::step::StepModel) {
    use knotwork::tessellate::{mesh_faces, MeshOptions};
    use knotwork::topology::FaceId;
    let deflection = 0.01;
    let options = MeshOptions::new(deflection, 0.5).expect("the workload tolerances are valid");
    let faces: Vec<FaceId> = (0..r.model.counts().faces)
        .map(FaceId::from_index)
        .collect();
    for threads in [1, 2] {
        let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
            Ok(p) => p,
            Err(e) => return fail(&format!("mesh_step: a pool of {threads}: {e}")),
        };
        let mut mesh = None;
        let s = pool.install(|| {
            best_of(reps, || match mesh_faces(&r.model, &faces, &options) {
                Ok(m) => mesh = Some(m),
                Err(e) => fail(&format!("mesh_step: {e}")),
            })
        });
        let Some(mesh) = mesh else { return };
        match mesh.report(&r.model) {
            Ok(rep) => {
                if rep.edges_used_once != 0 || rep.edges_used_more != 0 {
                    fail(&format!(
                        "mesh_step (threads {threads}): not watertight and manifold"
                    ));
                }
                let extra = format!(",\"threads\":{threads},\"solids\":{}", r.solids.len());
                mesh_line("mesh_step", s, deflection, &rep, &extra);
            }
            Err(e) => fail(&format!("mesh_step: {e}")),
        }
    }
}

/// `step_read`: the 400-part file (built from the OCCT-written part in `tests/data`) read
/// into a B-rep; checksum the total volume; the heap's peak above what was live before
/// reading, against the file's size.
fn step_read(reps: usize) {
    let path = "tests/data/step/cut_box_cylinder.step";
    let Ok(single) = std::fs::read_to_string(path) else {
        eprintln!("step_read skipped: {path} not found (run from the project root)");
        return;
    };
    let Some(text) = knotwork_tests::workloads::step_read_file(&single) else {
        return fail("step_read: the part file has no data section");
    };
    // read and build, timed; the volume of what was read is the checksum, computed after
    let mut last = None;
    let s = best_of(reps, || {
        match knotwork_io::step::read_step("plates.step", &text) {
            Ok(r) => last = Some(r),
            Err(e) => fail(&format!("step_read: {e}")),
        }
    });
    let Some(r) = last else { return };
    step_write(reps, &r);
    mesh_step(reps, &r);
    let solids = r.solids.len();
    let mut volume = 0.0;
    for &so in &r.solids {
        for &sh in &r
            .model
            .solid(so)
            .map(|x| x.shells.clone())
            .unwrap_or_default()
        {
            volume += mass::shell_volume(&r.model, sh).unwrap_or(f64::NAN);
        }
    }
    drop(r);
    // one more, untimed read with the allocator counting: the heap's peak while reading
    let peak = {
        use std::sync::atomic::Ordering::Relaxed;
        LIVE.store(0, Relaxed);
        PEAK.store(0, Relaxed);
        COUNTING.store(true, Relaxed);
        let r = knotwork_io::step::read_step("plates.step", &text);
        let peak = PEAK.load(Relaxed);
        drop(r);
        COUNTING.store(false, Relaxed);
        peak
    };
    let exact = 400.0 * (4000.0 - 90.0 * std::f64::consts::PI);
    if (volume - exact).abs() > 1e-9 * exact {
        fail(&format!("step_read: volume {volume} differs from {exact}"));
    }
    emit(
        "step_read",
        s,
        volume,
        &format!(
            ",\"solids\":{solids},\"bytes\":{},\"peak_heap_bytes\":{peak},\"memory_over_file\":{:.2}",
            text.len(),
            peak as f64 / text.len() as f64
        ),
    );
}
