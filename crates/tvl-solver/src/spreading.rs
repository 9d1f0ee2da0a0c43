//! Load spreading (the paper's §2.1): the depth of every node below the `spread`
//! statement, the area there, and the footprint on the rock.

use tvl_ir::{Spread, Track};

use crate::kinds::{rock::Rock, KindExt};

use crate::error::SolveError;

/// Depths and areas of a track's nodes, and its footprint.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    spread: Option<Spread>,
    /// Depth of each node in metres, `None` above the `spread`.
    pub node_depth: Vec<Option<f64>>,
    /// Area of each node, A(depth) in m², `None` above the `spread`.
    pub node_area: Vec<Option<f64>>,
    /// Depth of the top of each component (`None` above the `spread`).
    pub component_depth: Vec<Option<f64>>,
    /// A_t: the area at the rock node's depth (the bottom of the last component
    /// above the rock); `None` when the track has no `spread`.
    pub footprint: Option<f64>,
}

impl Geometry {
    /// Walks the chain from the top: depth 0 is the node current at
    /// `spread.before_component`, and depth grows with the thickness of each
    /// component (its kind's [`KindExt::thickness`]). A component that adds
    /// nodes (a layer with `sublayers = n` adds n) puts them at equal steps.
    pub fn of(track: &Track) -> Result<Geometry, SolveError> {
        let n_nodes = track.nodes.len();
        let invalid = |message: String| SolveError::InvalidModel { track: track.name.clone(), message };
        let mut node_depth = vec![None; n_nodes];
        let mut component_depth = vec![None; track.components.len()];
        let start = track.spread.map(|s| s.before_component);
        if let Some(s) = start {
            if s >= track.components.len() {
                return Err(invalid(format!("the spread stands before component {s}, past the end of the chain")));
            }
        }
        let mut node = 0usize;
        let mut z: Option<f64> = None;
        for (i, c) in track.components.iter().enumerate() {
            if c.node != node {
                return Err(invalid(format!(
                    "component `{}` is recorded on node {} but the chain reaches it at node {node}",
                    c.name, c.node
                )));
            }
            if start == Some(i) {
                z = Some(0.0);
            }
            let added = c.kind.added_nodes();
            if node + added >= n_nodes {
                return Err(invalid(format!(
                    "component `{}` needs node {} but the track lists {n_nodes} nodes",
                    c.name,
                    node + added
                )));
            }
            if let Some(z0) = z {
                component_depth[i] = Some(z0);
                if node_depth[node].is_none() {
                    node_depth[node] = Some(z0);
                }
                let t = c.kind.thickness();
                // The added nodes at equal steps of the thickness, the last
                // at its bottom.
                if added > 0 {
                    let h = t / added as f64;
                    for k in 1..added {
                        node_depth[node + k] = Some(z0 + k as f64 * h);
                    }
                    node_depth[node + added] = Some(z0 + t);
                }
                z = Some(z0 + t);
            }
            node += added;
        }
        if node + 1 != n_nodes {
            return Err(invalid(format!("the chain has {} nodes but the track lists {n_nodes}", node + 1)));
        }
        if !track.components.last().is_some_and(|c| c.kind.is::<Rock>()) {
            return Err(invalid("the chain does not end with a rock".into()));
        }
        let node_area = node_depth.iter().map(|d| d.and_then(|d| track.spread.map(|s| s.area_at(d)))).collect();
        let footprint = match (track.spread, node_depth[n_nodes - 1]) {
            (Some(s), Some(d)) => Some(s.area_at(d)),
            _ => None,
        };
        Ok(Geometry { spread: track.spread, node_depth, node_area, component_depth, footprint })
    }

    /// A(z) of the track's spread, `None` when the track has none.
    pub fn area_at(&self, depth: f64) -> Option<f64> {
        self.spread.map(|s| s.area_at(depth))
    }
}
