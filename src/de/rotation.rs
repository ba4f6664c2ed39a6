//! Rotation of the DEs, Eq. (1): I omega_dot = sum r_in x f_in + K_i. The rotary inertia is
//! isotropic (a sphere), so there is no gyroscopic term; the orientation is advanced by the
//! exact exponential of the half-step angular velocity, which keeps it a rotation.

use crate::{Mat3, Vec3};
use nalgebra::{Quaternion, UnitQuaternion};

/// Below this rotation angle per step (rad) the exponential's sin and cos are their Taylor
/// series: with x = theta / 2 < 5e-3 the first omitted terms, x^9 / 9! and x^8 / 8!, are below
/// 1e-25, far under the rounding of the result, so the series is the exponential itself at a
/// fraction of the cost of sin and cos (a step turns a DE by 1e-6 rad or less in every preset).
const SERIES_ANGLE: f64 = 1e-2;

/// The unit quaternion exp(rotation vector `w` / 2): (cos(|w|/2), sin(|w|/2) w / |w|).
#[inline(always)]
pub fn exp(w: &Vec3) -> UnitQuaternion<f64> {
    let t2 = w.norm_squared();
    if t2 < SERIES_ANGLE * SERIES_ANGLE {
        // x = |w| / 2: cos x and sin(x) / x as series in x^2
        let x2 = 0.25 * t2;
        let cos = 1.0 - x2 * (0.5 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0 - x2 * (1.0 / 40320.0))));
        let sinc = 1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0)));
        let v = w * (0.5 * sinc);
        UnitQuaternion::new_unchecked(Quaternion::new(cos, v.x, v.y, v.z))
    } else {
        UnitQuaternion::from_scaled_axis(*w)
    }
}

/// Advances `q` by the rotation vector `omega * dt` and returns the new rotation matrix.
#[inline(always)]
pub fn advance(q: &mut UnitQuaternion<f64>, omega: &Vec3, dt: f64) -> Mat3 {
    let dq = exp(&(omega * dt));
    *q = dq * *q;
    q.renormalize_fast();
    q.to_rotation_matrix().into_inner()
}
