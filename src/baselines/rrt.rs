//! RRT (LaValle 1998) with the paper's settings (§6.2): steps of 0.5 m towards a uniform sample
//! of the workspace, the goal sampled with probability 0.05, at most 10,000 iterations; the
//! nearest tree node from a k-d tree. An edge is added when the robot disc stays clear of every
//! obstacle pixel along it; the search ends when a node within one step of the goal sees it.

use kiddo::{KdTree, SquaredEuclidean};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::sampling::{Robot, SampledPath, uniform};
use crate::geometry::Point;

/// RRT's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtParams {
    /// Step, m.
    pub step: f64,
    pub goal_bias: f64,
    pub max_iterations: usize,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self {
            step: 0.5,
            goal_bias: 0.05,
            max_iterations: super::planner::DEFAULT_MAX_SAMPLES,
        }
    }
}

pub fn rrt(robot: &Robot, start: Point, goal: Point, seed: u64, params: &RrtParams) -> SampledPath {
    let mut out = SampledPath::default();
    let Some(area) = robot.workspace() else {
        return out;
    };
    if !robot.point_free(start) || !robot.point_free(goal) {
        return out;
    }
    if super::same_point(start, goal) {
        out.points = Some(vec![start]);
        return out;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut nodes = vec![start];
    let mut parent = vec![usize::MAX];
    let mut tree: KdTree<f64, 2> = KdTree::new();
    tree.add(&[start.x, start.y], 0);
    let mut reached = None;
    if start.distance(goal) <= params.step && robot.segment_free(start, goal) {
        reached = Some(0);
    }
    while reached.is_none() && out.samples < params.max_iterations {
        out.samples += 1;
        let q = if rng.random::<f64>() < params.goal_bias {
            goal
        } else {
            uniform(&mut rng, &area)
        };
        let near = tree.nearest_one::<SquaredEuclidean>(&[q.x, q.y]).item as usize;
        let from = nodes[near];
        let d = q.distance(from);
        if d < 1e-12 {
            continue;
        }
        let to = if d > params.step {
            from + (q - from) * (params.step / d)
        } else {
            q
        };
        out.edge_checks += 1;
        if !robot.segment_free(from, to) {
            continue;
        }
        let k = nodes.len();
        nodes.push(to);
        parent.push(near);
        tree.add(&[to.x, to.y], k as u64);
        out.tree.push((from, to));
        if to.distance(goal) <= params.step {
            out.edge_checks += 1;
            if robot.segment_free(to, goal) {
                reached = Some(k);
            }
        }
    }
    if let Some(last) = reached {
        let mut path = vec![goal];
        let mut at = last;
        while at != usize::MAX {
            path.push(nodes[at]);
            at = parent[at];
        }
        path.reverse();
        path.dedup();
        out.tree.push((nodes[last], goal));
        out.length = path.windows(2).map(|w| w[0].distance(w[1])).sum();
        out.points = Some(path);
    }
    out
}
