//! Where the contact points sit: explicit points on named bodies, or the default sole layout of
//! 8 points per foot (6 on the heel body, 2 on the toes body), computed from the model.

use crate::error::{ContactError, Result};
use osc_core::spatial::Vector3;
use osc_core::{forward_kinematics, get_frame_placement, Data, Model};

/// A contact point: a position in the frame of a named body (or any frame of the model).
/// For the sphere law the position is the sphere's centre.
#[derive(Clone, Debug, PartialEq)]
pub struct PointSpec {
    /// A frame name of the model (an .osim body such as `calcn_r`, a URDF link).
    pub frame: String,
    /// Position in that frame \[m\].
    pub position: Vector3<f64>,
}

impl PointSpec {
    pub fn new(frame: &str, position: [f64; 3]) -> Self {
        PointSpec { frame: frame.to_string(), position: position.into() }
    }
}

/// One medial–lateral pair of sole points: `forward`, `lateral`, `half_width` and `lift` are
/// fractions of the heel-to-MTP length `L` (see [`SoleLayout`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolePair {
    /// Distance ahead of the heel origin, as a fraction of `L`.
    pub forward: f64,
    /// Offset of the pair's centre towards the foot's lateral side, as a fraction of `L` (the
    /// forefoot's centre lies lateral of the calcaneus axis: subject01's markers on the first
    /// and fifth metatarsal heads are 35 mm medial and 73 mm lateral of it).
    pub lateral: f64,
    /// Half the distance between the two points, as a fraction of `L`.
    pub half_width: f64,
    /// Height of the pair above the sole plane, as a fraction of `L` (0 for a flat sole): points
    /// on the rounded back of the heel or the upturned toes, which touch only when the foot
    /// pitches onto them, so that the contact rolls instead of pivoting on one pair.
    pub lift: f64,
    /// The pair belongs to the toes body (else to the heel body).
    pub on_toes: bool,
}

impl SolePair {
    /// A pair centred on the heel body's forward axis, on the sole plane.
    pub const fn flat(forward: f64, half_width: f64, on_toes: bool) -> Self {
        SolePair { forward, lateral: 0.0, half_width, lift: 0.0, on_toes }
    }

    /// The first value that makes no pair: a non-finite `forward`, `lateral` or `lift`, or a
    /// half width that is not finite and ≥ 0.
    pub fn invalid_value(&self) -> Option<f64> {
        [self.forward, self.lateral, self.lift]
            .into_iter()
            .find(|x| !x.is_finite())
            .or(Some(self.half_width).filter(|w| !(w.is_finite() && *w >= 0.0)))
    }
}

/// The default sole layout: 4 pairs of points (8 per foot; 16 for two feet, as the paper).
///
/// Computed from the model alone, at its neutral configuration: `up` is `−g/|g|` expressed in
/// the heel body's frame, `m` the toes body's origin (the MTP joint) in the heel frame,
/// `forward = (m − (m·up) up)/L` with `L = |m − (m·up) up|`, `lateral = forward × up`. Point
/// `k` of a pair is at
///
/// `forward_k L · forward + (s lateral_k ± half_width_k) L · lateral + (lift_k L − sole_depth) · up`
/// (heel frame), with `s = 1` for a right foot and `−1` for a left one ([`SoleLayout::left`]),
///
/// then, for pairs on the toes, expressed in the toes frame (at the neutral MTP angle). The
/// sole plane thus lies `sole_depth` below the heel-body origin, parallel to the ground of the
/// neutral pose. Order: the pairs in order, each `−lateral` first.
///
/// Defaults (fractions of `L`): heel (0.10, ±0.12), midfoot (0.50, ±0.15), metatarsal heads
/// (0.90, ±0.20) on the heel body; toes (1.22, ±0.15) on the toes body; all flat (`lift = 0`);
/// `sole_depth = 0`. For OpenSim's gait2392 (`calcn_*`, `toes_*`: x forward, y up, z right; origin of the calcaneus
/// at the heel, of the toes at the MTP joint) `up = y`, `forward ≈ x`, `lateral = z`. In
/// subject01's `calcn_r`, L = 0.1836 m and the points are, in mm, (18, 0, ∓22), (92, 0, ∓28),
/// (165, 0, ∓37), and on `toes_r` (40, 2, ∓28) (the MTP is 2 mm below the heel origin).
///
/// `sole_depth` depends on the subject's feet and shoes. In the subject01 treadmill trial the
/// `calcn` origin is 52–60 mm above the belt (y = −0.0075 m) in foot-flat, so its loaded sole
/// is that far below the origin: set `sole_depth` accordingly (minus the penetration the law
/// needs under load) rather than rely on the default.
///
/// The default sole is 206 mm long in subject01 (heel pair 18 mm ahead of the calcaneus origin,
/// toe pair 224 mm), shorter than the foot its markers outline (`R.Heel` 20 mm behind the
/// origin, `R.Toe.Tip` 271 mm ahead) and flat, so it pivots where a foot rolls: over a stance its
/// COP can cover at most 206 mm of belt, the measured one covers 368 mm (`BENCHMARKS.md`,
/// issue 5). [`SoleLayout::with_pairs`] gives other soles, e.g. a rounded heel (a lifted pair
/// behind the heel pair) and toe-tip points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoleLayout {
    pub pairs: [SolePair; 4],
    /// Distance of the sole plane below the heel-body origin, along `up` \[m\].
    pub sole_depth: f64,
    /// `+1` (right foot): the pairs' `lateral` offsets point along `forward × up`; `−1` (left).
    pub lateral_sign: f64,
}

impl Default for SoleLayout {
    fn default() -> Self {
        SoleLayout {
            pairs: [
                SolePair::flat(0.10, 0.12, false),
                SolePair::flat(0.50, 0.15, false),
                SolePair::flat(0.90, 0.20, false),
                SolePair::flat(1.22, 0.15, true),
            ],
            sole_depth: 0.0,
            lateral_sign: 1.0,
        }
    }
}

impl SoleLayout {
    /// The default layout with another sole depth \[m\].
    pub fn with_sole_depth(mut self, sole_depth: f64) -> Self {
        self.sole_depth = sole_depth;
        self
    }

    /// The layout for a left foot: its pairs' lateral offsets mirrored (`forward × up` points
    /// medially on a left foot).
    pub fn left(mut self) -> Self {
        self.lateral_sign = -1.0;
        self
    }

    /// The layout with other pairs (checked when the points are made).
    pub fn with_pairs(mut self, pairs: [SolePair; 4]) -> Self {
        self.pairs = pairs;
        self
    }

    /// The 8 points of one foot, `lift` \[m\] above the sole plane (the sphere radius for the
    /// sphere law, so that the spheres touch it; 0 for point laws).
    pub fn points(&self, model: &Model, foot: &str, heel: &str, toes: &str, lift: f64) -> Result<Vec<PointSpec>> {
        let err = |reason: String| ContactError::Layout { foot: foot.to_string(), reason };
        if !self.sole_depth.is_finite() || !lift.is_finite() {
            return Err(err(format!("sole depth {} and lift {} must be finite", self.sole_depth, lift)));
        }
        if self.lateral_sign != 1.0 && self.lateral_sign != -1.0 {
            return Err(err(format!("lateral sign {} must be 1 (right foot) or −1 (left)", self.lateral_sign)));
        }
        for (k, p) in self.pairs.iter().enumerate() {
            if p.invalid_value().is_some() {
                return Err(err(format!(
                    "pair {k}: forward {}, lateral {} and lift {} must be finite, half width {} finite and ≥ 0",
                    p.forward, p.lateral, p.lift, p.half_width
                )));
            }
        }
        let frame = |name: &str| {
            model
                .frame_id(name)
                .map_err(|_| ContactError::UnknownBody { name: name.to_string(), model: model.name().to_string() })
        };
        let (fh, ft) = (frame(heel)?, frame(toes)?);
        let g = model.gravity();
        let gn = g.norm();
        if gn.is_nan() || gn <= 0.0 {
            return Err(err("the model has no gravity, so the layout has no 'up'".into()));
        }
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &model.neutral())?;
        let o_h = get_frame_placement(model, &data, fh)?;
        let o_t = get_frame_placement(model, &data, ft)?;
        let up = o_h.rot.transpose() * (-g / gn);
        let h_t = o_h.inverse() * o_t;
        let m = h_t.trans;
        let along = m - up * m.dot(&up);
        let l = along.norm();
        if l.is_nan() || l <= 1e-4 {
            return Err(err(format!(
                "the toes origin of '{toes}' is not ahead of the heel origin of '{heel}' (distance along the sole {l} m)"
            )));
        }
        let fwd = along / l;
        let lat = fwd.cross(&up);
        let t_h = h_t.inverse();
        let mut out = Vec::with_capacity(8);
        for p in &self.pairs {
            for side in [-1.0, 1.0] {
                let across = self.lateral_sign * p.lateral + side * p.half_width;
                let x = fwd * (p.forward * l) + lat * (across * l) + up * (lift + p.lift * l - self.sole_depth);
                if p.on_toes {
                    out.push(PointSpec { frame: toes.to_string(), position: t_h.transform_point(&x) });
                } else {
                    out.push(PointSpec { frame: heel.to_string(), position: x });
                }
            }
        }
        Ok(out)
    }
}
