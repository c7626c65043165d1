//! The IK benchmark protocol, natively: random configurations inside the limits, their FK poses
//! as targets, solved from the default start. `cargo run --release --example ik_protocol -- ur5 10000`.
use screwkit::ik::IkOptions;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("ur5", String::as_str);
    let count: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let robot = screwkit::model::load(name).expect("a built-in robot");
    let n = robot.dof();
    let mut state = 12345u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (lo, hi) = (robot.lower().to_vec(), robot.upper().to_vec());
    let targets: Vec<_> = (0..count)
        .map(|_| {
            let q: Vec<f64> = (0..n)
                .map(|i| {
                    let (a, b) = if lo[i].is_finite() {
                        (lo[i], hi[i])
                    } else {
                        (-std::f64::consts::PI, std::f64::consts::PI)
                    };
                    a + uniform() * (b - a)
                })
                .collect();
            robot.fk(&q).unwrap()
        })
        .collect();
    let opts = IkOptions::default();
    let mut times = Vec::with_capacity(count);
    let (mut ok, mut iters, mut attempts) = (0, 0, 0);
    for t in &targets {
        let start = Instant::now();
        let sol = robot.ik(t, None, &opts).unwrap();
        times.push(start.elapsed().as_secs_f64() * 1e6);
        ok += usize::from(sol.converged);
        iters += sol.iterations;
        attempts += sol.attempts;
        assert!(sol.q.iter().zip(&lo).zip(&hi).all(|((q, l), h)| q >= l && q <= h));
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{name}: {ok}/{count} converged ({:.3}%), mean iterations {:.1}, mean attempts {:.2}, median {:.1} µs, p95 {:.1} µs",
        100.0 * ok as f64 / count as f64,
        iters as f64 / count as f64,
        attempts as f64 / count as f64,
        times[count / 2],
        times[count * 95 / 100]
    );
}
