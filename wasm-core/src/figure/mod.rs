//! Figures: trees of rigid rods in the vertical plane, their validation and topology.
//!
//! A figure has `n` rods and `n + 1` nodes (rod endpoints). One rod is the reference
//! rod; every other rod carries one joint angle, its angle relative to its parent (the
//! neighbouring rod one step closer to the reference rod). The initial pose is given by
//! the reference rod's absolute angle and the joint angles; the figure is placed so that
//! its lowest node touches the ground (y = 0) and its centre of mass is at x = 0.

pub mod presets;

use crate::math::Vec2;
use serde::{Deserialize, Serialize};

/// Most rods a figure may have (the controller's genome grows with the rod count).
pub const MAX_RODS: usize = 16;

/// Accepted rod lengths, m. Below a centimetre a figure's motions are faster than the
/// default step resolves; above 100 m, slower than any simulated duration shows. Every
/// figure in this range stands still validly with its joints held (tests/physics.rs).
pub const ROD_LENGTH: (f64, f64) = (0.01, 100.0);
/// Accepted rod masses, kg: a 10⁵ ratio between the lightest and heaviest rod keeps the
/// figure's inertia well conditioned for the contact solve.
pub const ROD_MASS: (f64, f64) = (0.01, 1000.0);

/// One rigid rod: a uniform bar between two nodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Rod {
    /// First node index.
    pub a: usize,
    /// Second node index.
    pub b: usize,
    /// Length in metres (typical 0.3–1.0).
    pub length: f64,
    /// Mass in kilograms (typical 0.5–2).
    pub mass: f64,
    /// Initial angle in radians: absolute (from +x, counter-clockwise) for the reference
    /// rod, pointing from `a` to `b`; for every other rod its joint angle relative to the
    /// parent rod, pointing away from the node it shares with the parent.
    pub angle: f64,
    /// Lower joint limit in radians (ignored for the reference rod).
    #[serde(default = "default_min")]
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub min: f64,
    /// Upper joint limit in radians (ignored for the reference rod).
    #[serde(default = "default_max")]
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub max: f64,
}

fn default_min() -> f64 {
    -core::f64::consts::PI
}
fn default_max() -> f64 {
    core::f64::consts::PI
}

/// A figure as the user describes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Figure {
    /// Display name (rendered as text, never as markup).
    pub name: String,
    /// The rods; nodes are numbered 0..=rods.len().
    pub rods: Vec<Rod>,
    /// Index of the reference rod.
    pub reference: usize,
    /// Nodes that must not touch the ground (a head, say), for fitness penalties.
    #[serde(default)]
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub no_touch: Vec<usize>,
}

/// What is wrong with a figure; each error points at the offending rod or node.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub struct FigureError {
    /// Machine-readable kind, e.g. `"cycle"`, `"disconnected"`, `"length"`.
    pub kind: &'static str,
    /// The offending rod, if any.
    pub rod: Option<usize>,
    /// The offending node, if any.
    pub node: Option<usize>,
    /// A sentence for the user.
    pub message: String,
}

impl core::fmt::Display for FigureError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.message)
    }
}

fn err(kind: &'static str, rod: Option<usize>, node: Option<usize>, message: String) -> FigureError {
    FigureError { kind, rod, node, message }
}

/// The tree structure derived from a valid figure, ordered for kinematics.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    /// Rods in breadth-first order from the reference rod (reference first).
    pub order: Vec<usize>,
    /// Parent rod of each rod (the reference rod is its own parent).
    pub parent: Vec<usize>,
    /// Node each rod shares with its parent (for the reference rod: node `a`).
    pub base: Vec<usize>,
    /// The other node of each rod (for the reference rod: node `b`).
    pub tip: Vec<usize>,
    /// Rods that carry a joint angle, ascending rod index; joint `j` is rod `joints[j]`.
    pub joints: Vec<usize>,
}

impl Figure {
    /// Number of nodes (rods + 1).
    pub fn node_count(&self) -> usize {
        self.rods.len() + 1
    }

    /// Number of joint angles (rods − 1).
    pub fn joint_count(&self) -> usize {
        self.rods.len().saturating_sub(1)
    }

    /// Check the figure; all problems found are returned, most fundamental first.
    pub fn validate(&self) -> Result<Topology, Vec<FigureError>> {
        let n = self.rods.len();
        let mut errors = Vec::new();
        if n == 0 {
            return Err(vec![err("empty", None, None, "The figure has no rods; add at least one.".into())]);
        }
        if n > MAX_RODS {
            return Err(vec![err(
                "tooManyRods",
                None,
                None,
                format!("The figure has {n} rods; at most {MAX_RODS} are allowed."),
            )]);
        }
        let nodes = n + 1;
        if self.reference >= n {
            errors.push(err(
                "reference",
                None,
                None,
                format!("The reference rod {} does not exist (rods are 0 to {}).", self.reference, n - 1),
            ));
        }
        for (i, r) in self.rods.iter().enumerate() {
            for &k in &[r.a, r.b] {
                if k >= nodes {
                    errors.push(err(
                        "node",
                        Some(i),
                        None,
                        format!("Rod {i} uses node {k}, but a figure with {n} rods has nodes 0 to {n}."),
                    ));
                }
            }
            if r.a == r.b {
                errors.push(err("selfLoop", Some(i), Some(r.a), format!("Rod {i} joins node {} to itself.", r.a)));
            }
            let (lo, hi) = ROD_LENGTH;
            if !r.length.is_finite() || r.length <= 0.0 {
                errors.push(err(
                    "length",
                    Some(i),
                    None,
                    format!("Rod {i} has length {}; it must be a positive number of metres.", r.length),
                ));
            } else if r.length < lo || r.length > hi {
                errors.push(err(
                    "length",
                    Some(i),
                    None,
                    format!(
                        "Rod {i} is {} m long; rods are {lo}–{hi} m (the physics step is made for that range).",
                        r.length
                    ),
                ));
            }
            let (lo, hi) = ROD_MASS;
            if !r.mass.is_finite() || r.mass <= 0.0 {
                errors.push(err(
                    "mass",
                    Some(i),
                    None,
                    format!("Rod {i} has mass {}; it must be a positive number of kilograms.", r.mass),
                ));
            } else if r.mass < lo || r.mass > hi {
                errors.push(err(
                    "mass",
                    Some(i),
                    None,
                    format!("Rod {i} weighs {} kg; rods weigh {lo}–{hi} kg (wider mass ratios make the contact solve ill-conditioned).", r.mass),
                ));
            }
            if !r.angle.is_finite() || r.angle.abs() > 100.0 {
                errors.push(err(
                    "angle",
                    Some(i),
                    None,
                    format!("Rod {i} has initial angle {}; it must be a finite angle in radians.", r.angle),
                ));
            }
            if i != self.reference {
                if !r.min.is_finite() || !r.max.is_finite() {
                    errors.push(err("limits", Some(i), None, format!("Rod {i} has non-finite joint limits.")));
                } else if r.min > r.max {
                    errors.push(err(
                        "limits",
                        Some(i),
                        None,
                        format!("Rod {i} has inverted joint limits (min {:.3} > max {:.3} rad).", r.min, r.max),
                    ));
                } else if r.max - r.min > core::f64::consts::TAU {
                    errors.push(err(
                        "limits",
                        Some(i),
                        None,
                        format!("Rod {i}'s joint limits span more than a full turn."),
                    ));
                } else if r.angle.is_finite() && (r.angle < r.min || r.angle > r.max) {
                    errors.push(err(
                        "angle",
                        Some(i),
                        None,
                        format!(
                            "Rod {i}'s initial joint angle {:.3} rad lies outside its limits [{:.3}, {:.3}].",
                            r.angle, r.min, r.max
                        ),
                    ));
                }
            }
        }
        for &k in &self.no_touch {
            if k >= nodes {
                errors.push(err(
                    "noTouch",
                    None,
                    Some(k),
                    format!("Must-not-touch node {k} does not exist (nodes are 0 to {n})."),
                ));
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        // Cycles: union-find over the nodes; a rod whose ends are already joined closes one.
        let mut root: Vec<usize> = (0..nodes).collect();
        fn find(root: &mut [usize], mut k: usize) -> usize {
            while root[k] != k {
                root[k] = root[root[k]];
                k = root[k];
            }
            k
        }
        for (i, r) in self.rods.iter().enumerate() {
            let (x, y) = (find(&mut root, r.a), find(&mut root, r.b));
            if x == y {
                errors.push(err(
                    "cycle",
                    Some(i),
                    None,
                    format!(
                        "Rod {i} closes a loop: nodes {} and {} are already connected. Figures must be trees.",
                        r.a, r.b
                    ),
                ));
            } else {
                root[x] = y;
            }
        }
        // Breadth-first from the reference rod gives the kinematic order.
        let mut parent = vec![usize::MAX; n];
        let mut base = vec![usize::MAX; n];
        let mut tip = vec![usize::MAX; n];
        let mut node_parent = vec![usize::MAX; nodes]; // rod through which a node was reached
        let reference = self.reference;
        parent[reference] = reference;
        base[reference] = self.rods[reference].a;
        tip[reference] = self.rods[reference].b;
        node_parent[self.rods[reference].a] = reference;
        node_parent[self.rods[reference].b] = reference;
        let mut order = vec![reference];
        let mut head = 0;
        while head < order.len() {
            let p = order[head];
            head += 1;
            for (i, r) in self.rods.iter().enumerate() {
                if parent[i] != usize::MAX {
                    continue;
                }
                let shared = if r.a == tip[p] || r.a == base[p] && p == reference {
                    Some((r.a, r.b))
                } else if r.b == tip[p] || r.b == base[p] && p == reference {
                    Some((r.b, r.a))
                } else {
                    None
                };
                if let Some((s, t)) = shared {
                    if node_parent[t] != usize::MAX {
                        continue; // would close a cycle, reported above
                    }
                    parent[i] = node_parent[s];
                    base[i] = s;
                    tip[i] = t;
                    node_parent[t] = i;
                    order.push(i);
                }
            }
        }
        for (i, &p) in parent.iter().enumerate() {
            if p == usize::MAX && !errors.iter().any(|e| e.rod == Some(i)) {
                errors.push(err(
                    "disconnected",
                    Some(i),
                    None,
                    format!("Rod {i} is not connected to the reference rod {reference}."),
                ));
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        let joints = (0..n).filter(|&i| i != reference).collect();
        Ok(Topology { order, parent, base, tip, joints })
    }

    /// Node positions of the initial pose, standing: lowest node at y = 0, centre of
    /// mass at x = 0. The figure must be valid.
    pub fn initial_nodes(&self, topo: &Topology) -> Vec<Vec2> {
        let n = self.rods.len();
        let mut abs = vec![0.0; n];
        let mut q = vec![Vec2::ZERO; n + 1];
        for &r in &topo.order {
            let rod = &self.rods[r];
            abs[r] = if r == self.reference { rod.angle } else { abs[topo.parent[r]] + rod.angle };
            q[topo.tip[r]] = q[topo.base[r]] + Vec2::from_angle(abs[r]) * rod.length;
        }
        let mass: f64 = self.rods.iter().map(|r| r.mass).sum();
        let mut cx = 0.0;
        for (i, r) in self.rods.iter().enumerate() {
            cx += r.mass * 0.5 * (q[topo.base[i]].x + q[topo.tip[i]].x);
        }
        cx /= mass;
        let low = q.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
        q.iter().map(|p| Vec2::new(p.x - cx, p.y - low)).collect()
    }

    /// Largest extent of the figure: the longest path through the tree, in metres.
    /// Normalises the centre-of-mass height sense.
    pub fn extent(&self) -> f64 {
        let nodes = self.node_count();
        let mut best = 0.0f64;
        for start in 0..nodes {
            // Longest path from `start` in a tree = farthest node by walking.
            let mut dist = vec![-1.0f64; nodes];
            dist[start] = 0.0;
            let mut stack = vec![start];
            while let Some(k) = stack.pop() {
                for r in &self.rods {
                    let other = if r.a == k {
                        r.b
                    } else if r.b == k {
                        r.a
                    } else {
                        continue;
                    };
                    if dist[other] < 0.0 {
                        dist[other] = dist[k] + r.length;
                        best = best.max(dist[other]);
                        stack.push(other);
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rod(a: usize, b: usize) -> Rod {
        Rod { a, b, length: 0.5, mass: 1.0, angle: 0.0, min: -1.0, max: 1.0 }
    }
    fn fig(rods: Vec<Rod>) -> Figure {
        Figure { name: "t".into(), rods, reference: 0, no_touch: vec![] }
    }
    fn kinds(f: &Figure) -> Vec<&'static str> {
        f.validate().err().unwrap().iter().map(|e| e.kind).collect()
    }

    #[test]
    fn chain_is_valid_and_ordered() {
        let t = fig(vec![rod(0, 1), rod(2, 1), rod(2, 3)]).validate().unwrap();
        assert_eq!(t.order, vec![0, 1, 2]);
        assert_eq!(t.parent, vec![0, 0, 1]);
        assert_eq!(t.base, vec![0, 1, 2]);
        assert_eq!(t.tip, vec![1, 2, 3]);
        assert_eq!(t.joints, vec![1, 2]);
    }

    #[test]
    fn errors_are_specific() {
        assert_eq!(kinds(&fig(vec![])), vec!["empty"]);
        assert_eq!(kinds(&fig((0..17).map(|i| rod(i, i + 1)).collect())), vec!["tooManyRods"]);
        // A triangle plus a loose rod: nodes 0-1-2 form a cycle, rod 3 floats.
        let e = fig(vec![rod(0, 1), rod(1, 2), rod(2, 0), rod(3, 3)]).validate().unwrap_err();
        assert!(e.iter().any(|e| e.kind == "selfLoop" && e.rod == Some(3)));
        let e = fig(vec![rod(0, 1), rod(1, 2), rod(2, 0), rod(3, 4)]).validate().unwrap_err();
        assert_eq!(e[0].kind, "cycle");
        assert_eq!(e[0].rod, Some(2));
        assert!(e.iter().any(|e| e.kind == "disconnected" && e.rod == Some(3)));
        let mut r = rod(1, 2);
        r.length = 0.0;
        assert_eq!(kinds(&fig(vec![rod(0, 1), r])), vec!["length"]);
        let mut r = rod(1, 2);
        r.mass = -1.0;
        assert_eq!(kinds(&fig(vec![rod(0, 1), r])), vec!["mass"]);
        let mut r = rod(1, 2);
        r.min = 1.0;
        r.max = -1.0;
        assert_eq!(kinds(&fig(vec![rod(0, 1), r])), vec!["limits"]);
        let mut r = rod(1, 2);
        r.length = f64::NAN;
        assert_eq!(kinds(&fig(vec![rod(0, 1), r])), vec!["length"]);
        assert_eq!(kinds(&fig(vec![rod(0, 1), rod(1, 5)])), vec!["node"]);
    }

    #[test]
    fn messages_name_the_rod() {
        let e = fig(vec![rod(0, 1), rod(1, 2), rod(2, 0)]).validate().unwrap_err();
        assert!(e[0].message.contains("Rod 2"), "{}", e[0].message);
    }
}
