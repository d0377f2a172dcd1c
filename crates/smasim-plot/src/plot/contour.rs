//! Contour lines by marching squares on a rectangular grid with missing values.

use std::collections::{HashMap, VecDeque};

/// Where a contour crosses: a horizontal grid edge from node (ix, iy) to (ix+1, iy), or a vertical
/// one from (ix, iy) to (ix, iy+1). Cells sharing an edge share its crossing, which links segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Edge {
    H(usize, usize),
    V(usize, usize),
}

/// Contour lines of `z` (node values at `x`, `y`) at `level`, by marching squares, joined into
/// polylines. Cells with a missing corner are skipped; saddles are resolved by the cell mean.
pub(super) fn contour_lines(
    x: &[f64],
    y: &[f64],
    z: &[Vec<Option<f64>>],
    level: f64,
) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (x.len(), y.len());
    let val = |ix: usize, iy: usize| z[iy][ix].filter(|v| v.is_finite());
    let mut points: HashMap<Edge, (f64, f64)> = HashMap::new();
    let mut segments: Vec<(Edge, Edge)> = Vec::new();
    let mut crossing = |e: Edge, va: f64, vb: f64| {
        points.entry(e).or_insert_with(|| {
            let t = (level - va) / (vb - va);
            match e {
                Edge::H(ix, iy) => (x[ix] + t * (x[ix + 1] - x[ix]), y[iy]),
                Edge::V(ix, iy) => (x[ix], y[iy] + t * (y[iy + 1] - y[iy])),
            }
        });
        e
    };
    for iy in 0..ny.saturating_sub(1) {
        for ix in 0..nx.saturating_sub(1) {
            let (Some(a), Some(b), Some(c), Some(d)) = (
                val(ix, iy),
                val(ix + 1, iy),
                val(ix + 1, iy + 1),
                val(ix, iy + 1),
            ) else {
                continue;
            };
            let above = |v: f64| v >= level;
            let (ua, ub, uc, ud) = (above(a), above(b), above(c), above(d));
            let bottom = (ua != ub).then(|| crossing(Edge::H(ix, iy), a, b));
            let right = (ub != uc).then(|| crossing(Edge::V(ix + 1, iy), b, c));
            let top = (ud != uc).then(|| crossing(Edge::H(ix, iy + 1), d, c));
            let left = (ua != ud).then(|| crossing(Edge::V(ix, iy), a, d));
            match (bottom, right, top, left) {
                (Some(bo), Some(r), Some(t), Some(l)) => {
                    let centre_above = above((a + b + c + d) / 4.0);
                    // Corners a and c on the same side: the centre decides whether they connect.
                    if centre_above == ua {
                        segments.push((bo, r));
                        segments.push((t, l));
                    } else {
                        segments.push((l, bo));
                        segments.push((r, t));
                    }
                }
                (p, q, r, s) => {
                    let ends: Vec<Edge> = [p, q, r, s].into_iter().flatten().collect();
                    if let [e0, e1] = ends[..] {
                        segments.push((e0, e1));
                    }
                }
            }
        }
    }
    join_segments(&segments)
        .into_iter()
        .map(|chain| chain.iter().map(|e| points[e]).collect())
        .collect()
}

/// Joins segments that share an end into chains (each edge is shared by at most two segments).
fn join_segments(segments: &[(Edge, Edge)]) -> Vec<Vec<Edge>> {
    let mut at: HashMap<Edge, Vec<usize>> = HashMap::new();
    for (i, (a, b)) in segments.iter().enumerate() {
        at.entry(*a).or_default().push(i);
        at.entry(*b).or_default().push(i);
    }
    let mut used = vec![false; segments.len()];
    let mut chains = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let (a, b) = segments[start];
        let mut chain = VecDeque::from([a, b]);
        // Forward from b, then backward from a.
        for forward in [true, false] {
            loop {
                let end = if forward {
                    chain[chain.len() - 1]
                } else {
                    chain[0]
                };
                let next = at[&end].iter().copied().find(|&j| !used[j]);
                let Some(j) = next else { break };
                used[j] = true;
                let (p, q) = segments[j];
                let other = if p == end { q } else { p };
                if forward {
                    chain.push_back(other);
                } else {
                    chain.push_front(other);
                }
            }
        }
        chains.push(chain.into_iter().collect());
    }
    chains
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_of_a_cone_is_one_closed_loop() {
        let g: Vec<f64> = (0..21).map(|i| i as f64 / 10.0 - 1.0).collect();
        let z: Vec<Vec<Option<f64>>> = g
            .iter()
            .map(|y| g.iter().map(|x| Some((x * x + y * y).sqrt())).collect())
            .collect();
        let lines = contour_lines(&g, &g, &z, 0.5);
        assert_eq!(lines.len(), 1);
        let line = &lines[0];
        assert_eq!(line.first(), line.last(), "closed");
        for (x, y) in line {
            assert!(((x * x + y * y).sqrt() - 0.5).abs() < 0.02);
        }
    }
}
