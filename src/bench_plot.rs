//! `fulcrum plot-bench`: the figure of BENCHMARKS.md, the cost of a voice against the
//! number of voices, drawn from the CSV that the `blocks` benchmark writes
//! (`FULCRUM_BENCH_CSV=voices.csv cargo bench -p fulcrum-core --bench blocks`).

use std::path::Path;

use crate::figures::plot::{self, Figure, PALETTE, Panel, Series};

/// The header the `blocks` benchmark writes, column for column.
const HEADER: &str = "voices,ns_per_voice_sample,ns_per_sample,peer_ns_per_sample";

/// The target of BENCHMARKS.md for many voices: a voice-sample in this share of the time
/// the `pink-trombone` crate takes for one voice's sample in the same run.
const TARGET_SHARE_OF_PEER: f64 = 0.13;

/// One row of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepRow {
    /// Voices sounding.
    pub voices: u32,
    /// Cost per voice and output sample, ns.
    pub ns_per_voice_sample: f64,
    /// The peer's one voice in the same run, ns per sample.
    pub peer_ns_per_sample: f64,
}

/// Reads the benchmark's CSV; `Err` is a one-line message naming the line at fault.
pub fn parse_sweep(text: &str) -> Result<Vec<SweepRow>, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    match lines.next() {
        Some((_, h)) if h.trim() == HEADER => {}
        _ => return Err(format!("the first line is not the header `{HEADER}`")),
    }
    let mut rows = Vec::new();
    for (i, line) in lines {
        let bad = || format!("line {}: expected four numbers, got `{}`", i + 1, line.trim());
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let [voices, per_voice, _per_sample, peer] = fields[..] else { return Err(bad()) };
        let voices: u32 = voices.parse().map_err(|_| bad())?;
        let per_voice: f64 = per_voice.parse().map_err(|_| bad())?;
        let peer: f64 = peer.parse().map_err(|_| bad())?;
        let cost = |x: f64| x.is_finite() && x >= 0.0;
        if voices == 0 || !cost(per_voice) || !cost(peer) {
            return Err(format!("line {}: voices must be ≥ 1 and the costs finite and ≥ 0", i + 1));
        }
        rows.push(SweepRow { voices, ns_per_voice_sample: per_voice, peer_ns_per_sample: peer });
    }
    if rows.is_empty() {
        return Err("no rows after the header".into());
    }
    Ok(rows)
}

/// The figure of `rows`: Fulcrum's cost per voice-sample against voices, the peer's one
/// voice in the same run, and the target, a share of the peer's.
pub fn figure(rows: &[SweepRow]) -> Figure {
    let points: Vec<(f64, f64)> =
        rows.iter().map(|r| (f64::from(r.voices), r.ns_per_voice_sample)).collect();
    let max_voices = points.iter().map(|p| p.0).fold(1.0, f64::max);
    let peer = rows.iter().map(|r| r.peer_ns_per_sample).sum::<f64>() / rows.len() as f64;
    let target = TARGET_SHARE_OF_PEER * peer;
    let top = points.iter().map(|p| p.1).fold(peer, f64::max);
    let level = |y: f64| vec![(0.0, y), (max_voices, y)];
    let mut panel = Panel::new(
        "128-sample blocks at 48 kHz, default quality",
        "voices sounding",
        "ns per voice-sample",
        vec![
            Series { label: "Fulcrum".into(), colour: PALETTE[0], points },
            Series {
                label: format!("pink-trombone, one voice ({peer:.0} ns)"),
                colour: PALETTE[2],
                points: level(peer),
            },
            Series {
                label: format!("target: {TARGET_SHARE_OF_PEER} of it ({target:.0} ns)"),
                colour: PALETTE[1],
                points: level(target),
            },
        ],
    );
    panel.x_range = Some(0.0..max_voices);
    panel.y_range = Some(0.0..1.1 * top);
    Figure {
        size_px: (1200, 600),
        ..Figure::stacked("Cost of a voice against the number of voices", vec![panel])
    }
}

/// Reads `csv` and writes its figure to `out` (whole or not at all).
pub fn run(csv: &Path, out: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(csv).map_err(|e| format!("{}: {e}", csv.display()))?;
    let rows = parse_sweep(&text).map_err(|e| format!("{}: {e}", csv.display()))?;
    plot::register_embedded_font().map_err(|e| e.to_string())?;
    plot::write_png(out, &figure(&rows)).map_err(|e| format!("{}: {e}", out.display()))?;
    println!("{}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_benchmarks_csv_parses() {
        let text = format!("{HEADER}\n1,1000.00,1000.00,180.00\n64,975.50,62432.00,180.00\n");
        let rows = parse_sweep(&text).unwrap();
        assert_eq!(rows.len(), 2);
        let want = SweepRow { voices: 64, ns_per_voice_sample: 975.5, peer_ns_per_sample: 180.0 };
        assert_eq!(rows[1], want);
    }

    #[test]
    fn malformed_csv_names_the_problem() {
        assert!(parse_sweep("").unwrap_err().contains("header"));
        assert!(parse_sweep("a,b,c\n1,2,3").unwrap_err().contains("header"));
        assert!(parse_sweep(HEADER).unwrap_err().contains("no rows"));
        assert!(parse_sweep(&format!("{HEADER}\n1,x,3,4")).unwrap_err().contains("line 2"));
        assert!(parse_sweep(&format!("{HEADER}\n1,2,3")).unwrap_err().contains("line 2"));
        assert!(parse_sweep(&format!("{HEADER}\n0,2,3,4")).unwrap_err().contains("voices"));
        assert!(parse_sweep(&format!("{HEADER}\n1,NaN,3,4")).unwrap_err().contains("finite"));
        assert!(parse_sweep(&format!("{HEADER}\n1,2,3,-4")).unwrap_err().contains("finite"));
    }
}
