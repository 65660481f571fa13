//! Closest-hit ray throughput of `babinet::accel::Bvh` on a mesh and rays read from raw files;
//! driven by benches/bvh_vs_embree.py, which runs Embree 4 on the same data.
//!
//! Usage: bvh_throughput VERTICES INDICES RAYS THREADS OUT [REPEATS]
//! - VERTICES: little-endian f32 x,y,z per vertex; INDICES: u32 triple per triangle;
//! - RAYS: f32 ox,oy,oz,dx,dy,dz per ray; OUT: per ray f32 t (∞ for a miss) then i32 prim (−1);
//! - THREADS: rayon threads for both the build and the trace; REPEATS (default 3): the best of
//!   this many timed passes is reported.
//!
//! Prints one line of `key=value` pairs.

use babinet::accel::{Bvh, Ray};
use babinet::geometry::{EdgeAdjacency, TriangleMesh};
use glam::Vec3;
use rayon::prelude::*;
use std::time::Instant;

/// Ball-query radius, in mesh units (the benchmark mesh has radius ~1 and ~5·10⁻³ edges).
const BALL_RADIUS: f32 = 2e-3;
/// Offset of the "empty" ball centres from the surface (along +x), ten radii.
const BALL_OFFSET: f32 = 10.0 * BALL_RADIUS;

/// Single-threaded ball queries at `centres + offset·x̂`: (Mqueries/s, mean triangles found).
fn time_balls(bvh: &Bvh, centres: &[Vec3], offset: f32) -> (f64, f64) {
    let mut out = Vec::new();
    let mut found = 0usize;
    let t0 = Instant::now();
    for c in centres {
        out.clear();
        bvh.ball_query(*c + Vec3::X * offset, BALL_RADIUS, &mut out);
        found += out.len();
    }
    let dt = t0.elapsed().as_secs_f64();
    (
        centres.len() as f64 / dt / 1e6,
        found as f64 / centres.len().max(1) as f64,
    )
}

/// Rays per rayon task: large enough to amortise scheduling, small enough to balance 2 threads.
const CHUNK: usize = 4096;

/// CPU seconds used by this process (all threads). The benchmark machines are shared, so besides
/// the best wall time we report rays per CPU-second, which load on other cores barely affects.
#[cfg(target_os = "linux")]
fn cpu_seconds() -> f64 {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    /// CLOCK_PROCESS_CPUTIME_ID in <time.h> on Linux.
    const CLOCK_PROCESS_CPUTIME_ID: i32 = 2;
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: clock_gettime writes one timespec (two longs on 64-bit Linux) through the pointer.
    unsafe { clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.sec as f64 + 1e-9 * ts.nsec as f64
}

#[cfg(not(target_os = "linux"))]
fn cpu_seconds() -> f64 {
    f64::NAN
}

fn read_f32(path: &str) -> Vec<f32> {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    b.chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 6 {
        eprintln!("usage: bvh_throughput VERTICES INDICES RAYS THREADS OUT [REPEATS]");
        std::process::exit(2);
    }
    let threads: usize = args[4].parse().expect("THREADS");
    let repeats: usize = args.get(6).map_or(3, |s| s.parse().expect("REPEATS"));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");

    let v = read_f32(&args[1]);
    let idx: Vec<u32> = read_f32(&args[2]).into_iter().map(f32::to_bits).collect();
    let r = read_f32(&args[3]);
    let verts: Vec<Vec3> = v
        .chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect();
    let tris: Vec<[Vec3; 3]> = idx
        .chunks_exact(3)
        .map(|t| {
            [
                verts[t[0] as usize],
                verts[t[1] as usize],
                verts[t[2] as usize],
            ]
        })
        .collect();
    let rays: Vec<Ray> = r
        .chunks_exact(6)
        .map(|c| Ray {
            origin: Vec3::new(c[0], c[1], c[2]),
            dir: Vec3::new(c[3], c[4], c[5]),
        })
        .collect();

    let t0 = Instant::now();
    let bvh = pool.install(|| Bvh::build_with(&tris, threads > 1));
    let build_s = t0.elapsed().as_secs_f64();
    let stats = bvh.stats();

    let mut hits: Vec<(f32, i32)> = vec![(f32::INFINITY, -1); rays.len()];
    let mut best = f64::INFINITY;
    let mut best_cpu = f64::INFINITY;
    for _ in 0..repeats {
        let t0 = Instant::now();
        let c0 = cpu_seconds();
        pool.install(|| {
            hits.par_chunks_mut(CHUNK)
                .zip(rays.par_chunks(CHUNK))
                .for_each(|(h, r)| {
                    for (h, ray) in h.iter_mut().zip(r) {
                        *h = bvh
                            .intersect(ray, f32::INFINITY)
                            .map_or((f32::INFINITY, -1), |x| (x.t, x.prim as i32));
                    }
                })
        });
        best = best.min(t0.elapsed().as_secs_f64());
        best_cpu = best_cpu.min(cpu_seconds() - c0);
    }
    // Ball queries at the hit points (the FSD BSDF's use: "which triangles are near this hit"),
    // and at points BALL_OFFSET off the surface, where the answer is usually "none".
    let centres: Vec<Vec3> = rays
        .iter()
        .zip(&hits)
        .filter(|(_, h)| h.1 >= 0)
        .map(|(r, h)| r.origin + r.dir * h.0)
        .collect();
    let (ball_hit, found_hit) = time_balls(&bvh, &centres, 0.0);
    let (ball_off, found_off) = time_balls(&bvh, &centres, BALL_OFFSET);

    // Edge adjacency of the same mesh (welding + edge table), built once per mesh by the engine.
    let mesh = TriangleMesh {
        positions: verts.clone(),
        indices: idx.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        ..Default::default()
    };
    let t0 = Instant::now();
    let adjacency = EdgeAdjacency::new(&mesh);
    let adjacency_s = t0.elapsed().as_secs_f64();

    let mut out = Vec::with_capacity(rays.len() * 8);
    for (t, p) in &hits {
        out.extend_from_slice(&t.to_le_bytes());
        out.extend_from_slice(&p.to_le_bytes());
    }
    std::fs::write(&args[5], out).unwrap_or_else(|e| panic!("{}: {e}", args[5]));
    println!(
        "threads={threads} triangles={} rays={} build_s={build_s:.3} trace_s={best:.4} mrays_per_s={:.3} \
         mrays_per_cpu_s={:.3} \
         nodes={} leaves={} depth={} sah={:.1} memory_mb={:.1} \
         ball_mq_per_s={ball_hit:.3} ball_found={found_hit:.2} ball_off_mq_per_s={ball_off:.3} \
         ball_off_found={found_off:.3} adjacency_s={adjacency_s:.3} edges={} boundary_edges={}",
        tris.len(),
        rays.len(),
        rays.len() as f64 / best / 1e6,
        rays.len() as f64 / best_cpu / 1e6,
        stats.nodes,
        stats.leaves,
        stats.depth,
        stats.sah_cost,
        stats.memory_bytes as f64 / 1e6,
        adjacency.edge_count(),
        adjacency.boundary_edges().count(),
    );
}
