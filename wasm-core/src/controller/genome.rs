//! The BSR genome: a flat array of reals, rule by rule — lo[S], hi[S], θ⁰[J], τ — with
//! S = 2n + 2 senses and J = n − 1 joints (290 genes for Mr. Star-Man), and its
//! initialisation, mutation and crossover operators (MODEL.md §3 [default]s).

use super::RULES;
use crate::figure::{Figure, Topology};
use crate::rng::Rng;
use crate::search::Operators;
use serde::Serialize;

/// Range of a box bound: a little beyond [0, 1] so a box can cover the whole sense range.
pub const BOX_RANGE: (f64, f64) = (-0.1, 1.1);
/// Range of a rule's time constant τ, s.
pub const TAU_RANGE: (f64, f64) = (0.1, 1.0);
/// Probability that an initial box dimension is "don't care" (full range).
pub const DONT_CARE: f64 = 0.75;
/// Standard deviation of a box-bound mutation.
pub const BOX_SIGMA: f64 = 0.1;
/// Standard deviation of a target-angle mutation, rad (0.2π).
pub const ANGLE_SIGMA: f64 = 0.2 * core::f64::consts::PI;
/// Standard deviation of the log-normal τ mutation.
pub const TAU_LOG_SIGMA: f64 = 0.3;
/// Probability that a mutated gene is re-drawn from its initial distribution.
pub const REDRAW: f64 = 0.05;
/// Mean of the Poisson number of extra genes a mutation perturbs (1 + Poisson(1)).
pub const EXTRA_GENES_MEAN: f64 = 1.0;

/// What a gene is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "camelCase", tag = "kind")]
pub enum Gene {
    /// Lower bound of rule `rule`'s box on sense `sense`.
    Lo {
        /// Rule index.
        rule: usize,
        /// Sense index.
        sense: usize,
    },
    /// Upper bound of rule `rule`'s box on sense `sense`.
    Hi {
        /// Rule index.
        rule: usize,
        /// Sense index.
        sense: usize,
    },
    /// Target angle of joint `joint` in rule `rule`.
    Target {
        /// Rule index.
        rule: usize,
        /// Joint index.
        joint: usize,
    },
    /// Time constant of rule `rule`.
    Tau {
        /// Rule index.
        rule: usize,
    },
}

/// Offsets and ranges of the genome for one figure.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub struct GenomeLayout {
    /// Number of rules (10).
    pub rules: usize,
    /// Sense variables per rule box (2n + 2).
    pub senses: usize,
    /// Joint angles (n − 1).
    pub joints: usize,
    /// Rods of the figure.
    pub rods: usize,
    /// Rod of each joint.
    pub joint_rods: Vec<usize>,
    /// Joint limits, rad, per joint.
    pub joint_limits: Vec<(f64, f64)>,
    /// Genes per rule (2S + J + 1).
    pub rule_len: usize,
    /// Names of the sense variables, for display.
    pub sense_names: Vec<String>,
}

impl GenomeLayout {
    /// The layout for a validated figure.
    pub fn new(figure: &Figure, topo: &Topology) -> GenomeLayout {
        let n = figure.rods.len();
        let senses = 2 * n + 2;
        let joints = n - 1;
        let mut sense_names: Vec<String> = topo.joints.iter().map(|r| format!("angle of rod {r}")).collect();
        sense_names.extend((0..=n).map(|k| format!("force on node {k}")));
        sense_names.push("height of centre of mass".into());
        sense_names.push("vertical speed of centre of mass".into());
        GenomeLayout {
            rules: RULES,
            senses,
            joints,
            rods: n,
            joint_rods: topo.joints.clone(),
            joint_limits: topo.joints.iter().map(|&r| (figure.rods[r].min, figure.rods[r].max)).collect(),
            rule_len: 2 * senses + joints + 1,
            sense_names,
        }
    }

    /// Total number of genes.
    pub fn len(&self) -> usize {
        self.rules * self.rule_len
    }
    /// True for a layout without genes (never for a valid figure).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Offset of rule `rule`'s lower box bound on sense `k`.
    pub fn lo(&self, rule: usize, k: usize) -> usize {
        rule * self.rule_len + k
    }
    /// Offset of rule `rule`'s upper box bound on sense `k`.
    pub fn hi(&self, rule: usize, k: usize) -> usize {
        rule * self.rule_len + self.senses + k
    }
    /// Offset of rule `rule`'s target for joint `j`.
    pub fn target_offset(&self, rule: usize, j: usize) -> usize {
        rule * self.rule_len + 2 * self.senses + j
    }
    /// Offset of rule `rule`'s time constant.
    pub fn tau_offset(&self, rule: usize) -> usize {
        rule * self.rule_len + 2 * self.senses + self.joints
    }

    /// What gene `i` is.
    pub fn gene(&self, i: usize) -> Gene {
        let rule = i / self.rule_len;
        let k = i % self.rule_len;
        if k < self.senses {
            Gene::Lo { rule, sense: k }
        } else if k < 2 * self.senses {
            Gene::Hi { rule, sense: k - self.senses }
        } else if k < 2 * self.senses + self.joints {
            Gene::Target { rule, joint: k - 2 * self.senses }
        } else {
            Gene::Tau { rule }
        }
    }

    /// Allowed range of gene `i`.
    pub fn range(&self, i: usize) -> (f64, f64) {
        match self.gene(i) {
            Gene::Lo { .. } | Gene::Hi { .. } => BOX_RANGE,
            Gene::Target { joint, .. } => self.joint_limits[joint],
            Gene::Tau { .. } => TAU_RANGE,
        }
    }

    /// Box of rule `rule` on sense `k`, clipped and sorted.
    pub fn box_bounds(&self, g: &[f64], rule: usize, k: usize) -> (f64, f64) {
        let a = clip(g[self.lo(rule, k)], BOX_RANGE);
        let b = clip(g[self.hi(rule, k)], BOX_RANGE);
        if a <= b {
            (a, b)
        } else {
            (b, a)
        }
    }
    /// Target of joint `j` in rule `rule`, clipped to the joint limits.
    pub fn target(&self, g: &[f64], rule: usize, j: usize) -> f64 {
        clip(g[self.target_offset(rule, j)], self.joint_limits[j])
    }
    /// Time constant of rule `rule`, clipped.
    pub fn tau(&self, g: &[f64], rule: usize) -> f64 {
        clip(g[self.tau_offset(rule)], TAU_RANGE)
    }
}

#[inline]
fn clip(x: f64, (lo, hi): (f64, f64)) -> f64 {
    crate::math::clamp(x, lo, hi)
}

/// The genome operators of MODEL.md §3 for one layout.
#[derive(Clone, Debug)]
pub struct GenomeOps {
    /// The layout the operators work on.
    pub layout: GenomeLayout,
    /// Probability that an initial box dimension is "don't care" ([`DONT_CARE`] unless a
    /// search says otherwise).
    pub dont_care: f64,
}

impl GenomeOps {
    /// Operators for `layout`.
    pub fn new(layout: GenomeLayout) -> Self {
        GenomeOps { layout, dont_care: DONT_CARE }
    }

    /// Draw one box dimension from the initial distribution.
    fn init_box(&self, rng: &mut Rng, g: &mut [f64], rule: usize, k: usize) {
        let (lo, hi) = if rng.chance(self.dont_care) {
            BOX_RANGE
        } else {
            let (a, b) = (rng.uniform(), rng.uniform());
            if a <= b {
                (a, b)
            } else {
                (b, a)
            }
        };
        g[self.layout.lo(rule, k)] = lo;
        g[self.layout.hi(rule, k)] = hi;
    }

    fn init_target(&self, rng: &mut Rng, g: &mut [f64], rule: usize, j: usize) {
        let (lo, hi) = self.layout.joint_limits[j];
        g[self.layout.target_offset(rule, j)] = rng.range(lo, hi);
    }

    fn init_tau(&self, rng: &mut Rng, g: &mut [f64], rule: usize) {
        // Log-uniform in [0.1, 1.0] s.
        let (lo, hi) = TAU_RANGE;
        g[self.layout.tau_offset(rule)] = lo * libm::exp(rng.uniform() * libm::log(hi / lo));
    }

    /// Perturb gene `i` (MODEL.md §3): box bounds + N(0, 0.1), clipped and re-sorted;
    /// angles + N(0, 0.2π), clipped; τ × exp(N(0, 0.3)), clipped; or, with probability 0.05,
    /// a re-draw from the initial distribution.
    fn perturb(&self, rng: &mut Rng, g: &mut [f64], i: usize) {
        let l = &self.layout;
        let redraw = rng.chance(REDRAW);
        match l.gene(i) {
            Gene::Lo { rule, sense } | Gene::Hi { rule, sense } => {
                if redraw {
                    self.init_box(rng, g, rule, sense);
                } else {
                    g[i] = clip(g[i] + BOX_SIGMA * rng.normal(), BOX_RANGE);
                    let (a, b) = (l.lo(rule, sense), l.hi(rule, sense));
                    if g[a] > g[b] {
                        g.swap(a, b);
                    }
                }
            }
            Gene::Target { rule, joint } => {
                if redraw {
                    self.init_target(rng, g, rule, joint);
                } else {
                    g[i] = clip(g[i] + ANGLE_SIGMA * rng.normal(), l.joint_limits[joint]);
                }
            }
            Gene::Tau { rule } => {
                if redraw {
                    self.init_tau(rng, g, rule);
                } else {
                    g[i] = clip(g[i] * libm::exp(TAU_LOG_SIGMA * rng.normal()), TAU_RANGE);
                }
            }
        }
    }
}

impl Operators for GenomeOps {
    fn dim(&self) -> usize {
        self.layout.len()
    }

    fn init(&self, rng: &mut Rng, g: &mut [f64]) {
        for rule in 0..self.layout.rules {
            for k in 0..self.layout.senses {
                self.init_box(rng, g, rule, k);
            }
            for j in 0..self.layout.joints {
                self.init_target(rng, g, rule, j);
            }
            self.init_tau(rng, g, rule);
        }
    }

    fn mutate(&self, rng: &mut Rng, g: &mut [f64]) {
        let count = 1 + rng.poisson(EXTRA_GENES_MEAN) as usize;
        for _ in 0..count {
            let i = rng.below(g.len());
            self.perturb(rng, g, i);
        }
    }

    /// Two-point crossover with both cuts on rule boundaries: the rules between the
    /// cuts are swapped. Cuts c1 < c2 in 0..=N, never (0, N) (which swaps everything).
    fn crossover(&self, rng: &mut Rng, a: &mut [f64], b: &mut [f64]) {
        let n = self.layout.rules;
        let (c1, c2) = loop {
            let x = rng.below(n + 1);
            let y = rng.below(n + 1);
            let (lo, hi) = if x <= y { (x, y) } else { (y, x) };
            if lo < hi && !(lo == 0 && hi == n) {
                break (lo, hi);
            }
        };
        let (s, e) = (c1 * self.layout.rule_len, c2 * self.layout.rule_len);
        a[s..e].swap_with_slice(&mut b[s..e]);
    }

    fn bounds(&self, gene: usize) -> (f64, f64) {
        self.layout.range(gene)
    }

    fn repair(&self, g: &mut [f64]) {
        for (i, x) in g.iter_mut().enumerate() {
            *x = clip(*x, self.layout.range(i));
        }
        for rule in 0..self.layout.rules {
            for k in 0..self.layout.senses {
                let (a, b) = (self.layout.lo(rule, k), self.layout.hi(rule, k));
                if g[a] > g[b] {
                    g.swap(a, b);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::presets;

    fn ops() -> GenomeOps {
        let f = presets::star_man();
        let t = f.validate().unwrap();
        GenomeOps::new(GenomeLayout::new(&f, &t))
    }

    fn in_range(o: &GenomeOps, g: &[f64]) {
        for (i, &x) in g.iter().enumerate() {
            let (lo, hi) = o.layout.range(i);
            assert!(x >= lo && x <= hi, "gene {i} = {x} outside [{lo}, {hi}]");
        }
        for rule in 0..RULES {
            for k in 0..o.layout.senses {
                assert!(g[o.layout.lo(rule, k)] <= g[o.layout.hi(rule, k)]);
            }
        }
    }

    #[test]
    fn star_man_has_290_genes_in_named_places() {
        let o = ops();
        assert_eq!(o.layout.len(), 290);
        assert_eq!(o.layout.rule_len, 29);
        assert_eq!(o.layout.senses, 12);
        assert_eq!(o.layout.gene(29 + 12), Gene::Hi { rule: 1, sense: 0 });
        assert_eq!(o.layout.gene(28), Gene::Tau { rule: 0 });
        assert_eq!(o.layout.gene(24), Gene::Target { rule: 0, joint: 0 });
    }

    #[test]
    fn operators_keep_genomes_valid() {
        let o = ops();
        let mut rng = Rng::new(3);
        let mut a = vec![0.0; o.dim()];
        let mut b = vec![0.0; o.dim()];
        o.init(&mut rng, &mut a);
        o.init(&mut rng, &mut b);
        in_range(&o, &a);
        let dont_care = (0..RULES * 12).filter(|&i| a[o.layout.lo(i / 12, i % 12)] == -0.1).count();
        assert!(dont_care > 60 && dont_care < 115, "about 75% don't care, got {dont_care}/120");
        for _ in 0..2000 {
            o.mutate(&mut rng, &mut a);
            in_range(&o, &a);
        }
        let (a0, b0) = (a.clone(), b.clone());
        o.crossover(&mut rng, &mut a, &mut b);
        // Children swap whole rules: each rule of a child comes wholly from one parent.
        for rule in 0..RULES {
            let r = rule * 29..(rule + 1) * 29;
            assert!(a[r.clone()] == a0[r.clone()] || a[r.clone()] == b0[r.clone()]);
            assert!(
                a[r.clone()] == a0[r.clone()] && b[r.clone()] == b0[r.clone()]
                    || a[r.clone()] == b0[r.clone()] && b[r.clone()] == a0[r]
            );
        }
        assert!(a != a0, "crossover changed something");
    }

    #[test]
    fn mutation_touches_few_genes() {
        let o = ops();
        let mut rng = Rng::new(9);
        let mut a = vec![0.0; o.dim()];
        o.init(&mut rng, &mut a);
        let mut total = 0;
        for _ in 0..1000 {
            let before = a.clone();
            o.mutate(&mut rng, &mut a);
            total += a.iter().zip(&before).filter(|(x, y)| x != y).count();
        }
        let mean = total as f64 / 1000.0;
        assert!(mean > 1.0 && mean < 3.0, "mean genes changed {mean}");
    }
}
