//! Windowed-MSD benchmark driver for `benches/freud/msd_bench.py`: reads `tracks x frames x 2`
//! little-endian f64 positions, computes the particle-averaged windowed MSD at every lag (FFT,
//! rayon over tracks) `repeats` times, writes the curve as little-endian f64 and prints the
//! timings. Usage: `msd_bench IN.f64 TRACKS FRAMES OUT.f64 [REPEATS]`.

use linkbots_analysis::msd::mean_msd_all_lags;
use std::time::Instant;

fn main() -> Result<(), String> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 5 {
        return Err("usage: msd_bench IN.f64 TRACKS FRAMES OUT.f64 [REPEATS]".into());
    }
    let parse = |s: &str, what: &str| {
        s.parse::<usize>()
            .map_err(|_| format!("{what} = {s:?} is not a count"))
    };
    let (tracks, frames) = (parse(&a[2], "TRACKS")?, parse(&a[3], "FRAMES")?);
    let repeats = a.get(5).map_or(Ok(3), |s| parse(s, "REPEATS"))?.max(1);
    let bytes = std::fs::read(&a[1]).map_err(|e| format!("{}: {e}", a[1]))?;
    if bytes.len() != tracks * frames * 2 * 8 {
        return Err(format!(
            "{}: {} bytes, expected {tracks} x {frames} x 2 f64",
            a[1],
            bytes.len()
        ));
    }
    let vals: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect();
    let data: Vec<Vec<f64>> = vals.chunks_exact(frames * 2).map(|c| c.to_vec()).collect();
    let mut times = Vec::new();
    let mut out = Vec::new();
    for _ in 0..repeats {
        let t = Instant::now();
        out = mean_msd_all_lags(&data);
        times.push(t.elapsed().as_secs_f64());
    }
    let bytes: Vec<u8> = out.iter().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::write(&a[4], bytes).map_err(|e| format!("{}: {e}", a[4]))?;
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    println!(
        "{{\"threads\": {}, \"times_s\": {:?}, \"median_s\": {}}}",
        rayon::current_num_threads(),
        times,
        sorted[sorted.len() / 2]
    );
    Ok(())
}
