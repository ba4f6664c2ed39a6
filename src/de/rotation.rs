//! Rotation of the DEs, Eq. (1): I omega_dot = sum r_in x f_in + K_i. The rotary inertia is
//! isotropic (a sphere), so there is no gyroscopic term; the orientation is advanced by the
//! exact exponential of the half-step angular velocity, which keeps it a rotation.

use crate::{Mat3, Vec3};
use nalgebra::UnitQuaternion;

/// Advances `q` by the rotation vector `omega * dt` and returns the new rotation matrix.
#[inline(always)]
pub fn advance(q: &mut UnitQuaternion<f64>, omega: &Vec3, dt: f64) -> Mat3 {
    let dq = UnitQuaternion::from_scaled_axis(omega * dt);
    *q = dq * *q;
    q.renormalize_fast();
    q.to_rotation_matrix().into_inner()
}
