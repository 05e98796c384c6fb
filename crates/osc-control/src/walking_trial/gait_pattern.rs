//! The designed walking pattern of the built-in trial: the pelvis coordinates and both feet's
//! poses as functions of time on a treadmill, periodic in the stride.
//!
//! Stance (phase `s ∈ [0, duty]` of the stride, heel strike at 0): the foot rolls down about its
//! heel (pitch `strike_pitch → 0`), stays flat, then rolls up about its toe points (pitch `0 →
//! toe_off_pitch`); the pivot is a point on the belt and moves with it, so a rigid foot neither
//! slides nor sinks. Swing: the foot pose goes from toe-off to the next heel strike by quintic
//! Hermite interpolation that matches the stance ends' velocity (the belt's) and zero
//! acceleration, lifted by a clearance bump that is flat to second order at both ends. The feet
//! are rigid (MTP angle 0), as the tracker's optimal feet assume. The left foot is the right one
//! half a stride later, mirrored.

use osc_core::spatial::{exp3, Matrix3, Se3, Vector3};

/// The pattern's parameters (SI units, radians; phases as fractions of the stride).
#[derive(Clone, Debug, PartialEq)]
pub struct GaitPattern {
    /// Stride duration \[s\].
    pub stride_time: f64,
    /// Belt speed \[m/s\]; the belt moves along −x.
    pub belt_speed: f64,
    /// Stance as a fraction of the stride.
    pub duty: f64,
    /// End of the heel roll (foot flat from here).
    pub foot_flat: f64,
    /// Heel off (the toe roll starts here).
    pub heel_off: f64,
    /// Foot pitch at heel strike (toes up, positive) \[rad\].
    pub strike_pitch: f64,
    /// Foot pitch at toe-off (heel up, negative) \[rad\].
    pub toe_off_pitch: f64,
    /// Where the foot is in the middle of foot-flat, ahead of its neutral standing place \[m\]
    /// (negative: behind; it sets how far the foot reaches forward at heel strike).
    pub flat_offset: f64,
    /// Height of the swing's clearance bump at mid-swing \[m\].
    pub clearance: f64,
    /// Vertical pelvis excursion: peak to mean \[m\] (highest at mid-stance).
    pub pelvis_bob: f64,
    /// Fore-aft pelvis excursion \[m\]: slowest at mid-stance (the inverted pendulum's vault),
    /// so that the ground brakes the body in early stance and propels it late.
    pub pelvis_surge: f64,
    /// Lateral pelvis sway towards the stance foot \[m\].
    pub pelvis_sway: f64,
    /// Pelvis list amplitude \[rad\].
    pub pelvis_list: f64,
    /// Pelvis rotation amplitude \[rad\] (right side forward at right heel strike).
    pub pelvis_rotation: f64,
}

impl Default for GaitPattern {
    /// A moderate treadmill walk (1.1 m/s, 1.1 s strides of 1.21 m, 62 % stance), figures typical of
    /// healthy adults (Perry's and Winter's gait descriptions).
    fn default() -> Self {
        GaitPattern {
            stride_time: 1.1,
            belt_speed: 1.1,
            duty: 0.62,
            foot_flat: 0.10,
            heel_off: 0.40,
            strike_pitch: 20f64.to_radians(),
            toe_off_pitch: -35f64.to_radians(),
            flat_offset: -0.03,
            clearance: 0.05,
            pelvis_bob: 0.02,
            pelvis_surge: 0.02,
            pelvis_sway: 0.02,
            pelvis_list: 3f64.to_radians(),
            pelvis_rotation: 4f64.to_radians(),
        }
    }
}

/// A foot's geometry for the pattern: its flat pose at the middle of foot-flat and its two
/// pivots, in the foot frame.
#[derive(Clone, Debug)]
pub struct FootGeometry {
    /// The foot frame's pose in the middle of foot-flat (world).
    pub flat: Se3,
    /// Heel pivot (rearmost sole point), foot frame \[m\].
    pub heel: Vector3<f64>,
    /// Toe pivot (midpoint of the front sole points), foot frame \[m\].
    pub toe: Vector3<f64>,
    /// Lateral extent of the sole, foot frame z \[m\].
    pub z_range: (f64, f64),
    /// Phase offset of this foot's heel strike (0 right, 0.5 left).
    pub phase: f64,
}

/// Quintic smoothstep: 0 → 1 on [0, 1] with zero first and second derivatives at both ends.
pub(super) fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
}

/// Quintic Hermite on σ ∈ [0, 1] between values `p0`, `p1` with rates `d0`, `d1` (per unit σ)
/// and zero second derivatives at both ends.
fn hermite(p0: f64, d0: f64, p1: f64, d1: f64, s: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 1.0 - 10.0 * s3 + 15.0 * s3 * s - 6.0 * s3 * s2;
    let h10 = s - 6.0 * s3 + 8.0 * s3 * s - 3.0 * s3 * s2;
    let h01 = 10.0 * s3 - 15.0 * s3 * s + 6.0 * s3 * s2;
    let h11 = -4.0 * s3 + 7.0 * s3 * s - 3.0 * s3 * s2;
    h00 * p0 + h10 * d0 + h01 * p1 + h11 * d1
}

fn rot_z(angle: f64) -> Matrix3<f64> {
    exp3(&Vector3::new(0.0, 0.0, angle))
}

impl GaitPattern {
    /// Phase in [0, 1) of time `t` for a foot whose heel strikes at `phase`.
    fn phase_of(&self, t: f64, phase: f64) -> f64 {
        (t / self.stride_time - phase).rem_euclid(1.0)
    }

    /// Stance pose at phase `s ∈ [0, duty]`: pitch and pivot on the belt.
    fn stance_pose(&self, foot: &FootGeometry, s: f64) -> Se3 {
        let mid = 0.5 * (self.foot_flat + self.heel_off);
        // Belt displacement since mid foot-flat (the belt moves along −x).
        let shift = Vector3::new(self.flat_offset - self.belt_speed * self.stride_time * (s - mid), 0.0, 0.0);
        let (pitch, pivot) = if s < self.foot_flat {
            (self.strike_pitch * (1.0 - smoothstep(s / self.foot_flat)), foot.heel)
        } else if s > self.heel_off {
            (self.toe_off_pitch * smoothstep((s - self.heel_off) / (self.duty - self.heel_off)), foot.toe)
        } else {
            (0.0, foot.heel)
        };
        let p_world = foot.flat.transform_point(&pivot) + shift;
        let r = rot_z(pitch);
        let rot = r * foot.flat.rot;
        // The pivot stays put on the belt: origin = pivot − R·pivot_local.
        Se3 { rot, trans: p_world - rot * pivot }
    }

    /// The pose of `foot` at time `t` \[s\].
    pub fn foot_pose(&self, foot: &FootGeometry, t: f64) -> Se3 {
        let s = self.phase_of(t, foot.phase);
        if s <= self.duty {
            return self.stance_pose(foot, s);
        }
        let span = 1.0 - self.duty;
        let sigma = (s - self.duty) / span;
        let (a, b) = (self.stance_pose(foot, self.duty), self.stance_pose(foot, 0.0));
        // Belt velocity per unit σ at both ends (the stance ends have zero pitch rate).
        let d = -self.belt_speed * self.stride_time * span;
        let x = hermite(a.trans.x, d, b.trans.x, d, sigma);
        // σ²(1 − σ)³ peaks at σ = 0.4: the foot lifts early in swing (as the knee flexes) and
        // lands flat to second order; 1 / 0.03456 scales the peak to `clearance`.
        let bump = self.clearance * sigma * sigma * (1.0 - sigma).powi(3) / 0.03456;
        let y = hermite(a.trans.y, 0.0, b.trans.y, 0.0, sigma) + bump;
        let z = a.trans.z;
        let pitch = self.toe_off_pitch + (self.strike_pitch - self.toe_off_pitch) * smoothstep(sigma);
        Se3 { rot: rot_z(pitch) * foot.flat.rot, trans: Vector3::new(x, y, z) }
    }

    /// Pelvis coordinates `[tilt, list, rotation, tx, ty, tz]` at time `t` around the mean
    /// height `ty0`, in gait2392's conventions (list about +x: positive lowers the right side;
    /// rotation about +y: positive brings the right side forward; z points right): highest at
    /// each mid-stance and slowest there, swaying towards the stance foot, the swing side dropping.
    pub fn pelvis(&self, t: f64, ty0: f64) -> [f64; 6] {
        use std::f64::consts::TAU;
        let s = t / self.stride_time;
        let mid = 0.5 * (self.foot_flat + self.heel_off);
        let bob = self.pelvis_bob * (2.0 * TAU * (s - mid)).cos();
        let sway = self.pelvis_sway * (TAU * (s - mid)).cos();
        let list = -self.pelvis_list * (TAU * (s - mid)).cos();
        let rotation = self.pelvis_rotation * (TAU * s).cos();
        // x = −A sin(4π(s − mid)): velocity lowest at mid-stance, highest in double support.
        let surge = -self.pelvis_surge * (2.0 * TAU * (s - mid)).sin();
        [0.0, list, rotation, surge, ty0 + bob, sway]
    }
}
